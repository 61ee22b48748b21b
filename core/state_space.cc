#include "core/state_space.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace rcbench {
namespace {

// Characteristic polynomial det(zI - M) as ascending z^-1 coefficients (monic).
Poly CharPoly(const Eigen::MatrixXd& m) {
  if (m.rows() == 0) return {1.0};
  Eigen::EigenSolver<Eigen::MatrixXd> es(m, false);
  std::vector<Complex> roots(static_cast<size_t>(m.rows()));
  for (int i = 0; i < m.rows(); ++i) roots[i] = es.eigenvalues()(i);
  return PolyFromRoots(roots);
}

}  // namespace

Complex ContinuousStateSpace::AtS(Complex s) const {
  const int n = order();
  Eigen::MatrixXcd m = s * Eigen::MatrixXcd::Identity(n, n) - a.cast<Complex>();
  Eigen::VectorXcd x = m.partialPivLu().solve(b.cast<Complex>());
  return (c.cast<Complex>() * x)(0, 0) + d(0, 0);
}

Complex ContinuousStateSpace::AtHz(double f) const {
  return AtS(Complex(0.0, 2.0 * std::numbers::pi * f));
}

Complex StateSpace::AtZ(Complex z) const {
  const int n = order();
  if (n == 0) return d(0, 0);
  Eigen::MatrixXcd m = z * Eigen::MatrixXcd::Identity(n, n) - a.cast<Complex>();
  Eigen::VectorXcd x = m.partialPivLu().solve(b.cast<Complex>());
  return (c.cast<Complex>() * x)(0, 0) + d(0, 0);
}

Complex StateSpace::AtHz(double f) const {
  return AtZ(std::polar(1.0, 2.0 * std::numbers::pi * f * sample_period_s));
}

ContinuousStateSpace SecondOrderMode(double wn, double zeta, double k) {
  if (!(wn > 0.0) || !(zeta >= 0.0))
    throw std::invalid_argument("SecondOrderMode: need wn > 0, zeta >= 0");
  ContinuousStateSpace s;
  s.a.resize(2, 2);
  s.a << 0.0, 1.0, -wn * wn, -2.0 * zeta * wn;
  s.b.resize(2, 1);
  s.b << 0.0, k * wn * wn;
  s.c.resize(1, 2);
  s.c << 1.0, 0.0;
  s.d = Eigen::MatrixXd::Zero(1, 1);
  return s;
}

ContinuousStateSpace FirstOrderLowPass(double wc, double k) {
  if (!(wc > 0.0)) throw std::invalid_argument("FirstOrderLowPass: need wc > 0");
  ContinuousStateSpace s;
  s.a = Eigen::MatrixXd::Constant(1, 1, -wc);
  s.b = Eigen::MatrixXd::Constant(1, 1, wc * k);
  s.c = Eigen::MatrixXd::Constant(1, 1, 1.0);
  s.d = Eigen::MatrixXd::Zero(1, 1);
  return s;
}

ContinuousStateSpace SeriesCt(const ContinuousStateSpace& a, const ContinuousStateSpace& b) {
  const int na = a.order(), nb = b.order();
  ContinuousStateSpace s;
  s.a = Eigen::MatrixXd::Zero(na + nb, na + nb);
  s.a.topLeftCorner(na, na) = a.a;
  s.a.bottomLeftCorner(nb, na) = b.b * a.c;
  s.a.bottomRightCorner(nb, nb) = b.a;
  s.b.resize(na + nb, 1);
  s.b << a.b, b.b * a.d;
  s.c.resize(1, na + nb);
  s.c << b.d * a.c, b.c;
  s.d = b.d * a.d;
  return s;
}

ContinuousStateSpace ParallelCt(const ContinuousStateSpace& a, const ContinuousStateSpace& b) {
  const int na = a.order(), nb = b.order();
  ContinuousStateSpace s;
  s.a = Eigen::MatrixXd::Zero(na + nb, na + nb);
  s.a.topLeftCorner(na, na) = a.a;
  s.a.bottomRightCorner(nb, nb) = b.a;
  s.b.resize(na + nb, 1);
  s.b << a.b, b.b;
  s.c.resize(1, na + nb);
  s.c << a.c, b.c;
  s.d = a.d + b.d;
  return s;
}

StateSpace DiscretizeZoh(const ContinuousStateSpace& sys, double ts) {
  if (!(ts > 0.0)) throw std::invalid_argument("DiscretizeZoh: sample_period_s must be > 0");
  const int n = sys.order();
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + 1, n + 1);
  m.topLeftCorner(n, n) = sys.a * ts;
  m.topRightCorner(n, 1) = sys.b * ts;
  const Eigen::MatrixXd e = m.exp();
  StateSpace d;
  d.a = e.topLeftCorner(n, n);
  d.b = e.topRightCorner(n, 1);
  d.c = sys.c;
  d.d = sys.d;
  d.sample_period_s = ts;
  return d;
}

StateSpace AddInputDelay(const StateSpace& sys, int k) {
  if (k < 0) throw std::invalid_argument("AddInputDelay: samples must be >= 0");
  if (k == 0) return sys;
  const int n = sys.order();
  StateSpace s;
  s.sample_period_s = sys.sample_period_s;
  // States: plant x (n), then the delay chain w1..wk with w1[n+1] = u[n], w_{i+1}[n+1] = w_i[n].
  s.a = Eigen::MatrixXd::Zero(n + k, n + k);
  s.a.topLeftCorner(n, n) = sys.a;
  s.a.block(0, n + k - 1, n, 1) = sys.b;
  for (int i = 1; i < k; ++i) s.a(n + i, n + i - 1) = 1.0;
  s.b = Eigen::MatrixXd::Zero(n + k, 1);
  s.b(n, 0) = 1.0;
  s.c = Eigen::MatrixXd::Zero(1, n + k);
  s.c.leftCols(n) = sys.c;
  s.c(0, n + k - 1) = sys.d(0, 0);
  s.d = Eigen::MatrixXd::Zero(1, 1);
  return s;
}

TransferFunction ToTransferFunction(const StateSpace& sys) {
  const int n = sys.order();
  TransferFunction g;
  g.sample_period_s = sys.sample_period_s;
  const double dd = sys.d(0, 0);
  g.den = CharPoly(sys.a);
  // N(z^-1) = A(z^-1) H(z^-1) truncated at order n, with the Markov parameters
  // h_0 = D, h_k = C A^(k-1) B. Structural zeros (C B = 0 behind a delay) stay exactly 0,
  // which a difference of characteristic polynomials would not give.
  std::vector<double> h(static_cast<size_t>(n + 1), 0.0);
  h[0] = dd;
  Eigen::VectorXd v = sys.b.col(0);
  for (int k = 1; k <= n; ++k) {
    h[k] = sys.c.row(0).dot(v);
    v = sys.a * v;
  }
  Poly num(static_cast<size_t>(n + 1), 0.0);
  for (int k = 0; k <= n; ++k)
    for (int i = 0; i <= k; ++i) num[k] += g.den[i] * h[k - i];
  int lead = 0;
  while (lead < n && num[lead] == 0.0) ++lead;
  g.num = PolyTrim(Poly(num.begin() + lead, num.end()));
  g.den = PolyTrim(g.den);
  g.delay = lead;
  return g;
}

StateSpace ToStateSpace(const TransferFunction& g_in) {
  if (g_in.delay < 0) throw std::invalid_argument("ToStateSpace: negative delay is not causal");
  TransferFunction g = g_in.Normalized();
  Poly num = PolyShift(g.num, g.delay);
  Poly den = g.den;
  const size_t n = std::max(num.size(), den.size()) - 1;
  num.resize(n + 1, 0.0);
  den.resize(n + 1, 0.0);
  StateSpace s;
  s.sample_period_s = g.sample_period_s;
  // y = sum b_i z^-i / (1 + sum a_i z^-i): D = b0, C_i = b_i - a_i b0 (observer-friendly form).
  s.a = Eigen::MatrixXd::Zero(n, n);
  for (size_t j = 0; j < n; ++j) s.a(0, j) = -den[j + 1];
  for (size_t i = 1; i < n; ++i) s.a(i, i - 1) = 1.0;
  s.b = Eigen::MatrixXd::Zero(n, 1);
  if (n > 0) s.b(0, 0) = 1.0;
  s.c = Eigen::MatrixXd::Zero(1, n);
  for (size_t j = 0; j < n; ++j) s.c(0, j) = num[j + 1] - den[j + 1] * num[0];
  s.d = Eigen::MatrixXd::Constant(1, 1, num[0]);
  return s;
}

}  // namespace rcbench
