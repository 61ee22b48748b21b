// Dot-product kernel used by every FIR Step(). Runtime CPU dispatch lives here so
// that all filters get the fastest path the processor has.
//   double y = Dot(h.data(), x.data(), n);
#pragma once

#include <cstddef>

namespace rcbench {

// sum_{i<n} a[i] * b[i]. No alignment requirement.
double Dot(const double* a, const double* b, std::size_t n) noexcept;

// Plain strict-IEEE reference (one accumulator, in order): the anchor for benchmarks
// and the oracle for tests.
double DotReference(const double* a, const double* b, std::size_t n) noexcept;

}  // namespace rcbench
