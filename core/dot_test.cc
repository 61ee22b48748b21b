#include "core/dot.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

using namespace rcbench;

namespace {

// Any summation order of n products is within gamma_n * sum|a_i b_i| of the exact sum
// (Higham, Thm 3.1; gamma_n ~ n eps); the reference has the same bound, hence 2x.
template <typename T>
double DotBound(const T* a, const T* b, std::size_t n) {
  double abs_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) abs_sum += std::abs(double(a[i]) * double(b[i]));
  return 2.0 * double(n + 1) * std::numeric_limits<T>::epsilon() * abs_sum;
}

template <typename T>
std::vector<T> Noise(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> d;
  std::vector<T> x(n);
  for (T& v : x) v = T(d(rng));
  return x;
}

const Isa kAllIsas[] = {Isa::kScalar, Isa::kAvx2, Isa::kAvx512};

}  // namespace

TEST_CASE("Every double Dot kernel matches DotReference at every length and offset") {
  // Lengths cover each block size boundary (8, 32 for AVX-512; 4, 16 for AVX2) and the
  // masked remainder; offsets make both operands misaligned like a sliding window.
  const auto a = Noise<double>(1200, 1), b = Noise<double>(1200, 2);
  for (Isa isa : kAllIsas) {
    if (!IsaSupported(isa)) continue;
    const DotFn f = DotKernel(isa);
    for (std::size_t n : {0u,  1u,  2u,  3u,  4u,  5u,  7u,  8u,   9u,   15u,  16u,   17u,  31u,
                          32u, 33u, 34u, 40u, 63u, 64u, 65u, 100u, 250u, 251u, 1000u, 1001u}) {
      for (std::size_t off : {0u, 1u, 3u, 7u}) {
        CAPTURE(IsaName(isa), n, off);
        const double ref = DotReference(a.data() + off, b.data() + 2 * off, n);
        const double got = f(a.data() + off, b.data() + 2 * off, n);
        CHECK(std::abs(got - ref) <= DotBound(a.data() + off, b.data() + 2 * off, n));
      }
    }
  }
}

TEST_CASE("Dot kernels handle every relative alignment of the two operands") {
  // The AVX-512 kernel realigns the window against the taps for n >= 48: all 64
  // combinations of the operands' positions within a 64-byte line.
  const auto a = Noise<double>(1100, 21), b = Noise<double>(1100, 22);
  for (Isa isa : kAllIsas) {
    if (!IsaSupported(isa)) continue;
    for (std::size_t n : {47u, 48u, 49u, 55u, 56u, 63u, 64u, 65u, 79u, 100u, 257u, 1000u}) {
      for (std::size_t oa = 0; oa < 8; ++oa) {
        for (std::size_t ob = 0; ob < 8; ++ob) {
          CAPTURE(IsaName(isa), n, oa, ob);
          const double ref = DotReference(a.data() + oa, b.data() + ob, n);
          CHECK(std::abs(DotKernel(isa)(a.data() + oa, b.data() + ob, n) - ref) <=
                DotBound(a.data() + oa, b.data() + ob, n));
        }
      }
    }
  }
}

TEST_CASE("Every float Dot kernel matches the double-accumulated reference") {
  const auto a = Noise<float>(1200, 3), b = Noise<float>(1200, 4);
  for (Isa isa : kAllIsas) {
    if (!IsaSupported(isa)) continue;
    const DotFnF f = DotKernelF(isa);
    for (std::size_t n : {0u, 1u, 2u, 8u, 15u, 16u, 17u, 63u, 64u, 65u, 66u, 130u, 250u, 1000u}) {
      for (std::size_t off : {0u, 1u, 5u}) {
        CAPTURE(IsaName(isa), n, off);
        const double ref = DotReference(a.data() + off, b.data() + off, n);
        const float got = f(a.data() + off, b.data() + off, n);
        CHECK(std::abs(double(got) - ref) <= DotBound(a.data() + off, b.data() + off, n));
      }
    }
  }
}

TEST_CASE("Masked remainders never read past n") {
  // The operands end exactly at n; a poisoned element after them must not matter.
  for (Isa isa : kAllIsas) {
    if (!IsaSupported(isa)) continue;
    for (std::size_t n = 1; n < 100; ++n) {
      std::vector<double> a(n + 1, 1.0), b(n + 1, 2.0);
      a[n] = b[n] = std::numeric_limits<double>::quiet_NaN();
      CAPTURE(IsaName(isa), n);
      CHECK(DotKernel(isa)(a.data(), b.data(), n) == 2.0 * double(n));
      std::vector<float> af(n + 1, 1.0f), bf(n + 1, 2.0f);
      af[n] = bf[n] = std::numeric_limits<float>::quiet_NaN();
      CHECK(DotKernelF(isa)(af.data(), bf.data(), n) == 2.0f * float(n));
    }
  }
}

TEST_CASE("Dot dispatches to the active ISA's kernel") {
  const auto a = Noise<double>(77, 5), b = Noise<double>(77, 6);
  CHECK(Dot(a.data(), b.data(), 77) == DotKernel(ActiveIsa())(a.data(), b.data(), 77));
  CHECK(IsaSupported(Isa::kScalar));
}

TEST_CASE("ParseIsa round-trips names and rejects others") {
  for (Isa isa : kAllIsas) CHECK(ParseIsa(IsaName(isa)) == isa);
  CHECK_THROWS_AS(ParseIsa("sse9"), std::invalid_argument);
}
