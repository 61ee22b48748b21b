// Dot-product kernels used by every FIR Step(), with run-time CPU dispatch (AVX-512,
// AVX2+FMA, scalar; see core/simd_dispatch.h) in one portable build, double and float.
//   double y = Dot(h.data(), window, n);   // window[0] = newest sample, consumed last
//   DotFn avx2 = DotKernel(Isa::kAvx2);    // a specific ISA, for tests and benchmarks
#pragma once

#include <atomic>
#include <cstddef>

#include "core/simd_dispatch.h"

namespace rcbench {

using DotFn = double (*)(const double*, const double*, std::size_t) noexcept;
using DotFnF = float (*)(const float*, const float*, std::size_t) noexcept;

namespace internal {
// Resolved on first use to DotKernel(ActiveIsa()); constant-initialised, so Dot() is
// safe to call from static initialisers.
extern std::atomic<DotFn> g_dot;
extern std::atomic<DotFnF> g_dot_f;
}  // namespace internal

// sum_{i<n} a[i] * b[i]; no alignment requirement, n may be 0. Summation order: pairs
// are consumed from the high index down and a[0] * b[0] is added last. In a feedback
// loop pass the newest sample at index 0 (as MirroredWindow::Window() does): the
// processor then computes the older part while the newest sample is still being
// produced, overlapping consecutive samples. Not bit-identical across ISAs (different
// lane counts); error within the usual n * eps * sum|a_i b_i| bound.
inline double Dot(const double* a, const double* b, std::size_t n) noexcept {
  return internal::g_dot.load(std::memory_order_relaxed)(a, b, n);
}
// Float path: float products and float accumulators (16 lanes per AVX-512 register).
inline float Dot(const float* a, const float* b, std::size_t n) noexcept {
  return internal::g_dot_f.load(std::memory_order_relaxed)(a, b, n);
}

// Plain strict-IEEE reference (one accumulator, in order i = 0..n-1): the anchor for
// benchmarks and the oracle for tests.
double DotReference(const double* a, const double* b, std::size_t n) noexcept;
// Reference for the float path: in order, accumulated in double.
double DotReference(const float* a, const float* b, std::size_t n) noexcept;

// The kernel for a given ISA (the scalar kernel if the CPU lacks `isa`).
DotFn DotKernel(Isa isa) noexcept;
DotFnF DotKernelF(Isa isa) noexcept;
// The ISA Dot() dispatches to.
inline Isa DotIsa() noexcept { return ActiveIsa(); }

}  // namespace rcbench
