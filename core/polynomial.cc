#include "core/polynomial.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rcbench {

Poly PolyMul(std::span<const double> a, std::span<const double> b) {
  if (a.empty() || b.empty()) return {};
  Poly out(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) out[i + j] += a[i] * b[j];
  return out;
}

Poly PolyAdd(std::span<const double> a, std::span<const double> b) {
  Poly out(std::max(a.size(), b.size()), 0.0);
  for (size_t i = 0; i < a.size(); ++i) out[i] += a[i];
  for (size_t i = 0; i < b.size(); ++i) out[i] += b[i];
  return out;
}

Poly PolyScale(std::span<const double> a, double k) {
  Poly out(a.begin(), a.end());
  for (double& c : out) c *= k;
  return out;
}

Poly PolyShift(std::span<const double> a, int k) {
  if (k < 0) throw std::invalid_argument("PolyShift: k must be >= 0");
  Poly out(static_cast<size_t>(k), 0.0);
  out.insert(out.end(), a.begin(), a.end());
  return out;
}

Poly PolyTrim(std::span<const double> a, double rel_tol) {
  double mx = 0.0;
  for (double c : a) mx = std::max(mx, std::abs(c));
  size_t n = a.size();
  while (n > 1 && std::abs(a[n - 1]) <= rel_tol * mx) --n;
  return Poly(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(n));
}

Complex PolyEvalZinv(std::span<const double> p, Complex zinv) {
  Complex acc = 0.0;
  for (size_t i = p.size(); i-- > 0;) acc = acc * zinv + p[i];
  return acc;
}

std::vector<Complex> Roots(std::span<const double> p_in) {
  Poly p = PolyTrim(p_in, 0.0);
  // Leading zeros in z^-1 (p[0] == 0) are roots at infinity of z^n p(z^-1).
  size_t lead = 0;
  while (lead < p.size() && p[lead] == 0.0) ++lead;
  if (lead == p.size()) return {};
  std::vector<double> c(p.begin() + static_cast<std::ptrdiff_t>(lead), p.end());
  const int n = static_cast<int>(c.size()) - 1;
  std::vector<Complex> roots;
  if (n <= 0) return roots;
  // z^n c0 + z^(n-1) c1 + ... + cn: companion matrix of the monic polynomial.
  Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) comp(0, j) = -c[j + 1] / c[0];
  for (int i = 1; i < n; ++i) comp(i, i - 1) = 1.0;
  // Eigen 3.4's EigenSolver does not balance, so the companion matrix is solved as it is;
  // tests check the roots where it matters (the stage's lightly damped poles against the
  // matched notch zeros to 1e-9 in pid_notch_test.cc, the ZPETC factorisation).
  Eigen::EigenSolver<Eigen::MatrixXd> es(comp, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) {  // no roots to report: say so with NaN, not garbage
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return std::vector<Complex>(static_cast<size_t>(n), Complex(nan, nan));
  }
  for (int i = 0; i < n; ++i) roots.push_back(es.eigenvalues()(i));
  return roots;
}

Poly PolyFromRoots(std::span<const Complex> roots_z) {
  std::vector<Complex> acc{1.0};
  for (const Complex& r : roots_z) {
    std::vector<Complex> next(acc.size() + 1, 0.0);
    for (size_t i = 0; i < acc.size(); ++i) {
      next[i] += acc[i];
      next[i + 1] -= r * acc[i];
    }
    acc = std::move(next);
  }
  Poly out(acc.size());
  for (size_t i = 0; i < acc.size(); ++i) out[i] = acc[i].real();
  return out;
}

double SpectralRadius(std::span<const double> p) {
  double r = 0.0;
  for (const Complex& z : Roots(p)) {
    const double m = std::abs(z);
    // A NaN or infinite root (an overflowing coefficient ratio, or no convergence) must
    // not read as radius 0: std::max(0, NaN) is 0, which every "< 1" check would pass.
    if (!std::isfinite(m)) return std::numeric_limits<double>::infinity();
    r = std::max(r, m);
  }
  return r;
}

}  // namespace rcbench
