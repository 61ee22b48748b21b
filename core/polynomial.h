// Polynomials in z^-1, stored with ascending powers: p[0] + p[1] z^-1 + ... .
// Roots are reported in z (the roots of z^n p(z^-1)), so a stable denominator
// has every root strictly inside the unit circle.
//   Poly a{1.0, -0.5};            // 1 - 0.5 z^-1, root z = 0.5
//   auto r = Roots(a);            // {0.5}
#pragma once

#include <complex>
#include <span>
#include <vector>

namespace rcbench {

using Poly = std::vector<double>;
using Complex = std::complex<double>;

Poly PolyMul(std::span<const double> a, std::span<const double> b);
Poly PolyAdd(std::span<const double> a, std::span<const double> b);
Poly PolyScale(std::span<const double> a, double k);
// Multiplies by z^-k (prepends k zeros).
Poly PolyShift(std::span<const double> a, int k);
// Drops trailing coefficients with |c| <= tol * max|c|.
Poly PolyTrim(std::span<const double> a, double rel_tol = 0.0);

// Evaluates p at the point z^-1 = zinv (Horner, highest power first).
Complex PolyEvalZinv(std::span<const double> p, Complex zinv);

// Roots in z of z^n p(z^-1), n = p.size()-1 after trimming trailing zeros;
// leading zero coefficients (p[0] == 0) give roots at infinity and are not returned.
// If the eigenvalue iteration fails, all n roots are NaN.
std::vector<Complex> Roots(std::span<const double> p);

// Monic product of (1 - r z^-1) over the roots; complex roots must come in
// conjugate pairs (the imaginary residue is dropped).
Poly PolyFromRoots(std::span<const Complex> roots_z);

// Largest root magnitude in z (0 for a constant; +inf if any root is NaN or infinite, so
// that a "radius < 1" stability check fails on a polynomial it cannot resolve).
double SpectralRadius(std::span<const double> p);

}  // namespace rcbench
