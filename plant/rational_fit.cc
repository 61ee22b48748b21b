#include "plant/rational_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace rcbench {
namespace {

using C = std::complex<double>;

// The fitted points: omega (rad/sample), data value, weight.
struct Points {
  std::vector<double> omega;
  std::vector<C> g;
  std::vector<double> w;
  std::size_t size() const { return omega.size(); }
};

// A point's sigma below this fraction of |G| carries no noise information: it is below any
// sensor's resolution (a 24-bit converter resolves 6e-8 of full scale) and is what a
// simulated noise-free experiment leaves (transient residue, kept <= 1e-12 by the automatic
// P0, and round-off). Weighting by it would spread the weights over orders of magnitude
// at random.
constexpr double kNoiseFreeRelSigma = 1e-9;

Points SelectPoints(const FrequencyResponseData& d, const RationalFitOptions& o) {
  Points p;
  bool all_var = true;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (o.max_freq_hz > 0.0 && d.freq_hz[i] > o.max_freq_hz) continue;
    if (!std::isfinite(d.freq_hz[i]) || !std::isfinite(d.value[i].real()) ||
        !std::isfinite(d.value[i].imag()))
      throw std::invalid_argument("FitRational: non-finite data at point " + std::to_string(i));
    const double var = i < d.variance.size() ? d.variance[i] : 0.0;
    if (var < 0.0 || !std::isfinite(var))
      throw std::invalid_argument("FitRational: variance[" + std::to_string(i) +
                                  "] must be finite and >= 0");
    const double sigma_floor = kNoiseFreeRelSigma * std::abs(d.value[i]);
    if (!(var > sigma_floor * sigma_floor)) all_var = false;
    p.omega.push_back(2.0 * M_PI * d.freq_hz[i] * d.sample_period_s);
    p.g.push_back(d.value[i]);
    p.w.push_back(var);
  }
  FitWeighting wt = o.weighting;
  if (wt == FitWeighting::kInverseSigma && !all_var) wt = FitWeighting::kUniform;
  for (std::size_t i = 0; i < p.size(); ++i) {
    switch (wt) {
      case FitWeighting::kInverseSigma:
        p.w[i] = 1.0 / std::sqrt(p.w[i]);
        break;
      case FitWeighting::kUniform:
        p.w[i] = 1.0;
        break;
      case FitWeighting::kRelative:
        p.w[i] = std::abs(p.g[i]) > 0.0 ? 1.0 / std::abs(p.g[i]) : 1.0;
        break;
    }
  }
  return p;
}

C EvalZinv(const Poly& p, C zinv) { return PolyEvalZinv(p, zinv); }

// Weighted cost 1/2 sum |w (z^-d B/A - G)|^2.
double Cost(const Poly& b, const Poly& a, int d, const Points& pts) {
  double c = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const C zi = std::polar(1.0, -pts.omega[i]);
    const C gf = std::pow(zi, d) * EvalZinv(b, zi) / EvalZinv(a, zi);
    c += std::norm(pts.w[i] * (gf - pts.g[i]));
  }
  return 0.5 * c;
}

// Levy (first pass, A_prev = 1), then Sanathanan-Koerner iterations: minimise
// sum |w / A_prev (z^-d B - G A)|^2, linear in (b, a_1..a_n). The basis z^-k on the unit
// circle is the Fourier basis (orthogonal on a full uniform grid); columns are scaled to unit
// norm and solved by column-pivoting Householder QR, so band-limited grids stay well posed.
struct LinearFit {
  Poly b, a;
  bool ok = false;
  double condition = 0.0;  // of the last iteration's column-scaled matrix (pivoted QR estimate)
};

LinearFit LevySk(const Points& pts, int m, int n, int d, int sk_iterations) {
  const int k = static_cast<int>(pts.size()), np = m + 1 + n;
  std::vector<C> zi(k);
  for (int i = 0; i < k; ++i) zi[i] = std::polar(1.0, -pts.omega[i]);
  LinearFit f;
  f.a = Poly(n + 1, 0.0);
  f.a[0] = 1.0;
  f.b = Poly(m + 1, 0.0);
  Eigen::MatrixXd mat(2 * k, np);
  Eigen::VectorXd rhs(2 * k);
  Eigen::VectorXd prev = Eigen::VectorXd::Zero(np);
  for (int it = 0; it <= sk_iterations; ++it) {
    for (int i = 0; i < k; ++i) {
      const double wi = pts.w[i] / std::abs(EvalZinv(f.a, zi[i]));
      C zp = std::pow(zi[i], d);
      for (int j = 0; j <= m; ++j, zp *= zi[i]) {
        const C v = wi * zp;
        mat(2 * i, j) = v.real();
        mat(2 * i + 1, j) = v.imag();
      }
      zp = zi[i];
      for (int j = 1; j <= n; ++j, zp *= zi[i]) {
        const C v = -wi * pts.g[i] * zp;
        mat(2 * i, m + j) = v.real();
        mat(2 * i + 1, m + j) = v.imag();
      }
      const C r = wi * pts.g[i];
      rhs(2 * i) = r.real();
      rhs(2 * i + 1) = r.imag();
    }
    Eigen::VectorXd scale = mat.colwise().norm().transpose();
    for (int j = 0; j < np; ++j) scale(j) = scale(j) > 0.0 ? 1.0 / scale(j) : 1.0;
    const Eigen::MatrixXd ms = mat * scale.asDiagonal();
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(ms);
    const Eigen::VectorXd x = scale.asDiagonal() * qr.solve(rhs);
    if (!x.allFinite()) return f;
    // |R_00| / |R_pp| of the pivoted QR: within a small factor of the 2-norm condition
    // number, which it bounds from below.
    const double r_min = std::abs(qr.matrixR()(np - 1, np - 1));
    f.condition = r_min > 0.0 ? std::abs(qr.matrixR()(0, 0)) / r_min
                              : std::numeric_limits<double>::infinity();
    for (int j = 0; j <= m; ++j) f.b[j] = x(j);
    for (int j = 1; j <= n; ++j) f.a[j] = x(m + j);
    f.ok = true;
    // Converged once an iteration moves the solution by a few ulps of its norm.
    constexpr double kSkConvergenceRel = 1e-15;
    if (it > 0 && (x - prev).norm() <= kSkConvergenceRel * x.norm()) break;
    prev = x;
  }
  return f;
}

// Stable second-order-section parametrisation of A: a section 1 + c1 z^-1 + c2 z^-2 with
// c2 = tanh(t2), c1 = tanh(t1) (1 + c2) covers exactly the stability triangle; a first-order
// section 1 + c z^-1 has c = tanh(t).
struct SosLayout {
  int n = 0;
  int sections2() const { return n / 2; }
  bool has_first() const { return n % 2 == 1; }
};

constexpr double kMaxInitialRadius = 0.999999;  // keeps atanh finite for initial values
// Bound on |theta| during LM: |k| <= tanh(kMaxTheta) = 1 - 2e-9, so |pole| < 1 strictly.
const double kMaxTheta = std::atanh(1.0 - 2e-9);

// Pairs the roots (reflected into the unit disc) into sections and returns theta.
std::vector<double> ThetaFromPoles(std::vector<C> poles, int n) {
  for (C& r : poles) {
    if (std::abs(r) >= 1.0) r = 1.0 / std::conj(r);  // reflection keeps |A| shape
    if (std::abs(r) > kMaxInitialRadius) r *= kMaxInitialRadius / std::abs(r);
  }
  std::vector<C> cplx;
  std::vector<double> real;
  // A root with a relative imaginary part below this is real (the root finder's rounding).
  // Only the initial sections depend on it; filters.cc's kRealTol (1e-10) makes the same
  // call for SOS realisation, where a looser bound is harmless.
  constexpr double kRealRootRel = 1e-12;
  for (const C& r : poles) {
    if (std::abs(r.imag()) > kRealRootRel * std::max(1.0, std::abs(r))) {
      if (r.imag() > 0.0) cplx.push_back(r);
    } else {
      real.push_back(r.real());
    }
  }
  // Polynomial root count may differ from n if the leading coefficient vanished: pad zeros.
  while (static_cast<int>(2 * cplx.size() + real.size()) < n) real.push_back(0.0);
  std::sort(real.begin(), real.end());
  std::vector<std::pair<double, double>> sec;  // (c1, c2)
  for (const C& r : cplx) sec.push_back({-2.0 * r.real(), std::norm(r)});
  std::size_t i = 0;
  for (; i + 1 < real.size(); i += 2)
    sec.push_back({-(real[i] + real[i + 1]), real[i] * real[i + 1]});
  std::vector<double> theta;
  for (auto [c1, c2] : sec) {
    const double k1 = std::clamp(c1 / (1.0 + c2), -kMaxInitialRadius, kMaxInitialRadius);
    theta.push_back(std::atanh(k1));
    theta.push_back(std::atanh(std::clamp(c2, -kMaxInitialRadius, kMaxInitialRadius)));
  }
  if (i < real.size())
    theta.push_back(std::atanh(std::clamp(-real[i], -kMaxInitialRadius, kMaxInitialRadius)));
  theta.resize(n, 0.0);
  return theta;
}

Poly DenFromTheta(const std::vector<double>& t, int n, std::vector<C>* poles) {
  Poly a{1.0};
  if (poles) poles->clear();
  const SosLayout lay{n};
  for (int s = 0; s < lay.sections2(); ++s) {
    const double c2 = std::tanh(t[2 * s + 1]);
    const double c1 = std::tanh(t[2 * s]) * (1.0 + c2);
    a = PolyMul(a, Poly{1.0, c1, c2});
    if (poles) {  // roots of z^2 + c1 z + c2
      const C disc = std::sqrt(C(c1 * c1 - 4.0 * c2, 0.0));
      poles->push_back((-c1 + disc) / 2.0);
      poles->push_back((-c1 - disc) / 2.0);
    }
  }
  if (lay.has_first()) {
    const double c = std::tanh(t[n - 1]);
    a = PolyMul(a, Poly{1.0, c});
    if (poles) poles->push_back(-c);
  }
  return a;
}

// Every point's two real residuals w (Re, Im)(z^-d B / A - G) in one block, with the
// analytic Jacobian: dG/db_k = z^-(d+k) / A, and for a section S of A, dG/dt = -G S'(t) / S
// with S = 1 + q1 z^-1 + q2 z^-2, q2 = tanh(t2), q1 = tanh(t1) (1 + q2):
// dS/dt1 = sech^2(t1) (1 + q2) z^-1, dS/dt2 = sech^2(t2) (tanh(t1) z^-1 + z^-2); a
// first-order section 1 + tanh(t) z^-1 has dS/dt = sech^2(t) z^-1.
class FitCost final : public ceres::CostFunction {
 public:
  FitCost(const Points& pts, int m, int n, int d) : pts_(pts), m_(m), n_(n) {
    const std::size_t k = pts.size();
    zb_.resize(k * (m + 1));
    z1_.resize(k);
    for (std::size_t i = 0; i < k; ++i) {
      z1_[i] = std::polar(1.0, -pts.omega[i]);
      for (int q = 0; q <= m; ++q) zb_[i * (m + 1) + q] = std::polar(1.0, -(q + d) * pts.omega[i]);
    }
    set_num_residuals(static_cast<int>(2 * k));
    mutable_parameter_block_sizes()->push_back(m + 1);
    if (n > 0) mutable_parameter_block_sizes()->push_back(n);
  }

  bool Evaluate(double const* const* p, double* res, double** jac) const override {
    const double* b = p[0];
    const double* t = n_ > 0 ? p[1] : nullptr;
    const SosLayout lay{n_};
    const int ns = lay.sections2() + (lay.has_first() ? 1 : 0);
    std::vector<C> sec(ns);
    std::vector<double> q1(ns), q2(ns), th1(ns);
    for (int s = 0; s < lay.sections2(); ++s) {
      q2[s] = std::tanh(t[2 * s + 1]);
      th1[s] = std::tanh(t[2 * s]);
      q1[s] = th1[s] * (1.0 + q2[s]);
    }
    if (lay.has_first()) q1[ns - 1] = std::tanh(t[n_ - 1]), q2[ns - 1] = 0.0;
    const int mb = m_ + 1;
    for (std::size_t i = 0; i < pts_.size(); ++i) {
      const C z1 = z1_[i], z2 = z1 * z1;
      C bz(0.0, 0.0), a(1.0, 0.0);
      for (int q = 0; q < mb; ++q) bz += b[q] * zb_[i * mb + q];
      for (int s = 0; s < ns; ++s) a *= sec[s] = 1.0 + q1[s] * z1 + q2[s] * z2;
      const C g = bz / a, e = pts_.w[i] * (g - pts_.g[i]);
      res[2 * i] = e.real(), res[2 * i + 1] = e.imag();
      if (!jac) continue;
      if (jac[0]) {
        const C wa = pts_.w[i] / a;
        for (int q = 0; q < mb; ++q) {
          const C v = wa * zb_[i * mb + q];
          jac[0][2 * i * mb + q] = v.real(), jac[0][(2 * i + 1) * mb + q] = v.imag();
        }
      }
      if (n_ > 0 && jac[1]) {
        double* j_re = jac[1] + 2 * i * n_;
        double* j_im = j_re + n_;
        const C mg = -pts_.w[i] * g;
        for (int s = 0; s < lay.sections2(); ++s) {
          const C f = mg / sec[s];
          const C d1 = f * ((1.0 - th1[s] * th1[s]) * (1.0 + q2[s]) * z1);
          const C d2 = f * ((1.0 - q2[s] * q2[s]) * (th1[s] * z1 + z2));
          j_re[2 * s] = d1.real(), j_im[2 * s] = d1.imag();
          j_re[2 * s + 1] = d2.real(), j_im[2 * s + 1] = d2.imag();
        }
        if (lay.has_first()) {
          const C d1 = mg / sec[ns - 1] * ((1.0 - q1[ns - 1] * q1[ns - 1]) * z1);
          j_re[n_ - 1] = d1.real(), j_im[n_ - 1] = d1.imag();
        }
      }
    }
    return true;
  }

 private:
  const Points& pts_;
  int m_, n_;
  std::vector<C> zb_, z1_;  // z^-(d+q) per point and q; z^-1 per point
};

// Gauss-Newton steps after LM, on the same residuals and analytic Jacobian. LM accepts a
// step and stops by the change of the cost, which resolves the optimum only to about
// sqrt(eps) along its weakest direction: a displacement delta changes the cost by
// 1/2 |J delta|^2, below the cost's round-off (~4e-14 relative, measured) once delta is
// ~1e-8. A Gauss-Newton step -J^+ r (column-scaled, pivoted QR) is computed from the
// residuals, not from the cost's change, so the steps contract (linearly, at the rate the
// nonzero residual's curvature sets) down to round-off times J's conditioning
// (docs/identification.md). Steps are taken while their norm shrinks, at most
// kPolishSteps; a first step above kPolishMaxRelStep of the parameters' norm (LM stopped
// far from a stationary point: its iteration cap) or a step leaving the reflection bounds
// ends the polish. Returns the steps taken; b and theta are updated in place.
// The linear contraction measured on the four-convention test, 0.12 per step, takes 1e-8 to
// 1e-15 in 8 steps; 20 leaves room for a slower rate (a larger residual).
constexpr int kPolishSteps = 20;
// LM's stopping point is within ~sqrt(eps) = 1.5e-8 of the optimum relative to the
// parameters in a well-scaled direction; 1e-6 allows a weakest direction 100 x worse.
constexpr double kPolishMaxRelStep = 1e-6;
int PolishGaussNewton(const ceres::CostFunction& cf, int m, int n, Poly& b,
                      std::vector<double>& theta) {
  const int nr = cf.num_residuals(), mb = m + 1, np = mb + n;
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMajor jb(nr, mb), jt(nr, std::max(n, 1));
  Eigen::VectorXd res(nr);
  Eigen::MatrixXd j(nr, np);
  double x_norm = 0.0;
  for (double v : b) x_norm += v * v;
  for (double v : theta) x_norm += v * v;
  x_norm = std::sqrt(x_norm);
  double last_step = kPolishMaxRelStep * x_norm;
  int steps = 0;
  for (; steps < kPolishSteps; ++steps) {
    const double* params[2] = {b.data(), theta.data()};
    double* jac[2] = {jb.data(), jt.data()};
    if (!cf.Evaluate(params, res.data(), jac)) break;
    j.leftCols(mb) = jb;
    if (n > 0) j.rightCols(n) = jt.leftCols(n);
    Eigen::VectorXd scale = j.colwise().norm().transpose();
    for (int q = 0; q < np; ++q) scale(q) = scale(q) > 0.0 ? 1.0 / scale(q) : 1.0;
    const Eigen::MatrixXd js = j * scale.asDiagonal();
    const Eigen::VectorXd dx = -(scale.asDiagonal() * js.colPivHouseholderQr().solve(res));
    const double step = dx.norm();
    if (!dx.allFinite() || !(step < last_step)) break;
    bool inside = true;
    for (int q = 0; q < n; ++q) inside = inside && std::abs(theta[q] + dx(mb + q)) <= kMaxTheta;
    if (!inside) break;
    for (int q = 0; q < mb; ++q) b[q] += dx(q);
    for (int q = 0; q < n; ++q) theta[q] += dx(mb + q);
    last_step = step;
  }
  return steps;
}

const char* TerminationName(ceres::TerminationType t) { return ceres::TerminationTypeToString(t); }

struct Candidate {
  RationalFitResult r;
  double ssr = 0.0;
  std::vector<double> theta;  // A's reflection parameters (SosLayout), for a warm start
};

// Standard deviations of [b; a_1..a_n] from the analytic Jacobian at the optimum.
std::vector<double> ParameterStd(const Poly& b, const Poly& a, int d, const Points& pts,
                                 double final_cost) {
  const int k = static_cast<int>(pts.size()), m = static_cast<int>(b.size()) - 1,
            n = static_cast<int>(a.size()) - 1, np = m + 1 + n;
  if (2 * k <= np) return {};
  Eigen::MatrixXd j(2 * k, np);
  for (int i = 0; i < k; ++i) {
    const C zi = std::polar(1.0, -pts.omega[i]);
    const C ai = EvalZinv(a, zi);
    const C gf = std::pow(zi, d) * EvalZinv(b, zi) / ai;
    for (int q = 0; q <= m; ++q) {
      const C v = pts.w[i] * std::pow(zi, d + q) / ai;
      j(2 * i, q) = v.real(), j(2 * i + 1, q) = v.imag();
    }
    for (int q = 1; q <= n; ++q) {
      const C v = -pts.w[i] * gf * std::pow(zi, q) / ai;
      j(2 * i, m + q) = v.real(), j(2 * i + 1, m + q) = v.imag();
    }
  }
  const double s2 = 2.0 * final_cost / (2 * k - np);
  Eigen::MatrixXd jtj = j.transpose() * j;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(jtj);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return {};
  const Eigen::MatrixXd cov = s2 * ldlt.solve(Eigen::MatrixXd::Identity(np, np));
  std::vector<double> sd(np);
  for (int q = 0; q < np; ++q) {
    if (!(cov(q, q) >= 0.0) || !std::isfinite(cov(q, q))) return {};
    sd[q] = std::sqrt(cov(q, q));
  }
  return sd;
}

// Orders m/n from the linear fit, or from `warm` (the search's previous order, m - 1 or m
// over n - 1) extended by a pole and a zero at the origin when that starts LM at a lower
// cost: the extension is the same model, so the search's cost never rises with the order.
Candidate FitFixedOrders(const Points& pts, double ts, int m, int n, const RationalFitOptions& o,
                         const Candidate* warm = nullptr) {
  Candidate c;
  RationalFitResult& r = c.r;
  r.num_order = m, r.den_order = n;
  // Delay: the given one, or the best linear (SK) fit over the range.
  int d_lo = o.delay >= 0 ? o.delay : o.min_delay, d_hi = o.delay >= 0 ? o.delay : o.max_delay;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> theta;
  Poly b;
  int best_d = d_lo;
  for (int d = d_lo; d <= d_hi; ++d) {
    const LinearFit lf = LevySk(pts, m, n, d, o.sk_iterations);
    if (!lf.ok) continue;
    const std::vector<double> th = n > 0 ? ThetaFromPoles(Roots(lf.a), n) : std::vector<double>{};
    const Poly a = DenFromTheta(th, n, nullptr);
    // Refit B for the (possibly reflected) stable A: linear least squares in b.
    const int k = static_cast<int>(pts.size());
    Eigen::MatrixXd mat(2 * k, m + 1);
    Eigen::VectorXd rhs(2 * k);
    for (int i = 0; i < k; ++i) {
      const C zi = std::polar(1.0, -pts.omega[i]);
      const C ai = EvalZinv(a, zi);
      for (int q = 0; q <= m; ++q) {
        const C v = pts.w[i] * std::pow(zi, d + q) / ai;
        mat(2 * i, q) = v.real(), mat(2 * i + 1, q) = v.imag();
      }
      rhs(2 * i) = pts.w[i] * pts.g[i].real();
      rhs(2 * i + 1) = pts.w[i] * pts.g[i].imag();
    }
    const Eigen::VectorXd x = mat.colPivHouseholderQr().solve(rhs);
    if (!x.allFinite()) continue;
    const Poly bb(x.data(), x.data() + m + 1);
    const double cost = Cost(bb, a, d, pts);
    if (cost < best) best = cost, best_d = d, theta = th, b = bb, r.linear_condition = lf.condition;
  }
  std::ostringstream msg;
  if (warm && warm->r.success && warm->r.den_order == n - 1 && warm->r.num_order <= m &&
      (o.delay < 0 || warm->r.delay == o.delay)) {
    // theta + {0}: a first-order section c = 0 after an even n - 1, or the odd order's
    // first-order section c as the pair (c1 = c, c2 = 0); both are A_prev (1 + 0 z^-1).
    std::vector<double> th = warm->theta;
    th.push_back(0.0);
    Poly bb = warm->r.model.num;
    bb.resize(m + 1, 0.0);
    const double cost = Cost(bb, DenFromTheta(th, n, nullptr), warm->r.delay, pts);
    if (cost < best) {
      best = cost, best_d = warm->r.delay, theta = th, b = bb;
      msg << "warm start from " << warm->r.num_order << "/" << warm->r.den_order << "; ";
    }
  }
  if (!std::isfinite(best)) {
    r.termination = "FAILURE";
    r.message = "linear (Levy/SK) fit failed for every delay";
    c.ssr = std::numeric_limits<double>::infinity();
    return c;
  }
  r.delay = best_d;
  r.initial_cost = best;
  r.final_cost = best;
  r.termination = "LINEAR_ONLY";
  if (o.max_lm_iterations > 0) {
    ceres::Problem problem;
    auto* cf = new FitCost(pts, m, n, best_d);
    if (n > 0)
      problem.AddResidualBlock(cf, nullptr, b.data(), theta.data());
    else
      problem.AddResidualBlock(cf, nullptr, b.data());
    // Bounded reflection parameters: |k| <= kMaxRadius keeps every section strictly stable in
    // floating point (tanh saturates to 1 beyond |theta| ~ 19).
    for (int q = 0; q < n; ++q) {
      problem.SetParameterLowerBound(theta.data(), q, -kMaxTheta);
      problem.SetParameterUpperBound(theta.data(), q, kMaxTheta);
    }
    ceres::Solver::Options so;
    so.minimizer_type = ceres::TRUST_REGION;
    so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = o.max_lm_iterations;
    // Run to double precision: stop when the cost or the parameters change by less than
    // half an ulp (1e-16 relative); the gradient test is effectively off (1e-20), since a
    // lightly damped pole's gradient is tiny long before its position has converged.
    // max_lm_iterations bounds the run.
    constexpr double kLmFunctionTol = 1e-16, kLmGradientTol = 1e-20, kLmParameterTol = 1e-16;
    so.function_tolerance = kLmFunctionTol;
    so.gradient_tolerance = kLmGradientTol;
    so.parameter_tolerance = kLmParameterTol;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    so.num_threads = 1;
    ceres::Solver::Summary sum;
    const std::vector<double> b0 = b, t0 = theta;
    ceres::Solve(so, &problem, &sum);
    r.iterations = static_cast<int>(sum.iterations.size()) - 1;
    r.termination = TerminationName(sum.termination_type);
    if (!std::isfinite(sum.final_cost) || sum.final_cost > best) {
      b = b0, theta = t0;             // keep the linear fit if LM did not improve it
      r.termination = "LINEAR_ONLY";  // the result is the linear fit; the message says why
      msg << "LM did not improve the linear fit (" << sum.message << "); ";
    } else {
      r.final_cost = sum.final_cost;
      msg << "LM: " << sum.message << "; ";
      // The polish is kept unless the cost rose beyond its round-off: on the FRF test's 8/8
      // fit the cost's evaluations scatter by ~4e-14 relative while the parameters move by
      // 1e-14 to 1e-8 (measured), so a cost comparison cannot rank those points; 1e-12 is 25 x
      // that scatter. Where the evaluations scatter more (measured 1e-9 at order 15 of the
      // 8-mode data, linear condition 1e8) the polish is discarded and LM's result stands.
      constexpr double kCostRoundoffRel = 1e-12;
      const Poly b_lm = b;
      const std::vector<double> t_lm = theta;
      const double lm_cost = Cost(b, DenFromTheta(theta, n, nullptr), best_d, pts);
      const int steps = PolishGaussNewton(*cf, m, n, b, theta);
      if (steps > 0) {
        const double polished = Cost(b, DenFromTheta(theta, n, nullptr), best_d, pts);
        if (polished <= lm_cost * (1.0 + kCostRoundoffRel)) {
          msg << "Gauss-Newton polish: " << steps << " steps; ";
        } else {
          b = b_lm, theta = t_lm;
          msg << "Gauss-Newton polish discarded (cost rose); ";
        }
      }
    }
  }
  r.model.num = b;
  r.model.den = DenFromTheta(theta, n, &r.poles);
  r.model.delay = best_d;
  r.model.sample_period_s = ts;
  r.final_cost = Cost(r.model.num, r.model.den, best_d, pts);
  bool finite = true;
  for (double v : r.model.num) finite = finite && std::isfinite(v);
  for (double v : r.model.den) finite = finite && std::isfinite(v);
  double radius = 0.0;
  for (const C& p : r.poles) radius = std::max(radius, std::abs(p));
  r.success = finite && radius < 1.0;
  r.parameter_std = ParameterStd(r.model.num, r.model.den, best_d, pts, r.final_cost);
  // Fit percent (unweighted).
  C mean(0.0, 0.0);
  for (const C& g : pts.g) mean += g;
  mean /= static_cast<double>(pts.size());
  double num2 = 0.0, den2 = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const C gf = r.model.AtOmega(pts.omega[i]);
    num2 += std::norm(gf - pts.g[i]);
    den2 += std::norm(pts.g[i] - mean);
  }
  r.fit_percent = den2 > 0.0 ? 100.0 * (1.0 - std::sqrt(num2 / den2)) : 0.0;
  msg << "orders " << m << "/" << n << ", delay " << best_d << ", spectral radius " << radius;
  if (!r.success) msg << " (NOT a finite stable model)";
  // A pole pressed against the reflection bound usually follows noise or unmodelled
  // dynamics outside the data's information (e.g. bins with SNR_k < 0 dB): say so.
  // Within 1e-6 of the circle: a time constant above 1e6 samples (100 s at 10 kHz), no
  // stage mode. (The reflection bound itself is 1 - 2e-9, kMaxTheta.)
  constexpr double kAtBoundRadius = 1.0 - 1e-6;
  if (r.success && radius > kAtBoundRadius) msg << " (a pole is at the stability bound)";
  r.message = msg.str();
  c.ssr = 2.0 * r.final_cost;
  c.theta = theta;
  return c;
}

void CheckOptions(const RationalFitOptions& o) {
  auto bad = [](const std::string& s) { throw std::invalid_argument("FitRational: " + s); };
  const std::string hi = std::to_string(kMaxFitOrder);
  if (o.num_order < -1 || o.num_order > kMaxFitOrder)
    bad("num_order = " + std::to_string(o.num_order) + " outside [-1, " + hi + "]");
  if (o.den_order < -1 || o.den_order > kMaxFitOrder)
    bad("den_order = " + std::to_string(o.den_order) + " outside [-1, " + hi + "]");
  if (o.delay < -1 || o.delay > 1000)
    bad("delay = " + std::to_string(o.delay) + " outside [-1 (search), 1000]");
  if (o.min_delay < 0 || o.max_delay < o.min_delay || o.max_delay > 1000)
    bad("need 0 <= min_delay <= max_delay <= 1000");
  if (o.max_order < 1 || o.max_order > kMaxFitOrder)
    bad("max_order = " + std::to_string(o.max_order) + " outside [1, " + hi + "]");
  if (o.sk_iterations < 0) bad("sk_iterations must be >= 0");
  if (o.max_lm_iterations < 0) bad("max_lm_iterations must be >= 0");
  if (o.max_freq_hz < 0.0 || !std::isfinite(o.max_freq_hz)) bad("max_freq_hz must be >= 0");
}

}  // namespace

int MaxSearchDelay(int period_samples) { return (period_samples - 1) / 2; }

RationalFitResult FitRational(const FrequencyResponseData& data, const RationalFitOptions& o) {
  CheckOptions(o);
  if (!(data.sample_period_s > 0.0))
    throw std::invalid_argument("FitRational: data.sample_period_s must be > 0");
  if (data.value.size() != data.freq_hz.size())
    throw std::invalid_argument("FitRational: freq_hz and value sizes differ");
  if (const int m = data.period_samples; m > 0) {
    // On the M-bin grid z^-M = 1: delay d is d + M, and d > M/2 is the lead M - d.
    if (o.delay >= m)
      throw std::invalid_argument("FitRational: delay = " + std::to_string(o.delay) +
                                  " must be below the data's period_samples M = " +
                                  std::to_string(m) + " (z^-M = 1 on its grid)");
    if (o.delay < 0 && o.max_delay > MaxSearchDelay(m))
      throw std::invalid_argument("FitRational: max_delay = " + std::to_string(o.max_delay) +
                                  " must be at most " + std::to_string(MaxSearchDelay(m)) +
                                  " for the data's period_samples M = " + std::to_string(m) +
                                  " (on its grid a delay d is the lead M - d)");
  }
  const Points pts = SelectPoints(data, o);
  const int nr = 2 * static_cast<int>(pts.size());
  auto check_count = [&](int m, int n) {
    if (nr < m + 1 + n + 1)
      throw std::invalid_argument("FitRational: " + std::to_string(pts.size()) +
                                  " points are too few for orders " + std::to_string(m) + "/" +
                                  std::to_string(n));
  };
  auto criterion = [&](const Candidate& c) {
    const int p = c.r.num_order + 1 + c.r.den_order;
    const double ssr = std::max(c.ssr, 1e-300);
    const double penalty = o.criterion == OrderCriterion::kAic ? 2.0 * p : p * std::log(nr);
    return nr * std::log(ssr / nr) + penalty;
  };
  if (o.den_order >= 0) {
    const int m = o.num_order >= 0 ? o.num_order : o.den_order;
    check_count(m, o.den_order);
    Candidate c = FitFixedOrders(pts, data.sample_period_s, m, o.den_order, o);
    c.r.criterion_value = criterion(c);
    return c.r;
  }
  const char* name = o.criterion == OrderCriterion::kAic ? "AIC" : "BIC";
  Candidate best, prev;
  double best_ic = std::numeric_limits<double>::infinity();
  std::vector<OrderTrial> trials;
  std::ostringstream log;
  int since_best = 0, last_n = 0;
  bool stopped = false, out_of_points = false;
  for (int n = 1; n <= o.max_order; ++n) {
    const int m = o.num_order >= 0 ? o.num_order : n;
    if (nr < m + 1 + n + 1) {
      out_of_points = true;
      break;
    }
    Candidate c = FitFixedOrders(pts, data.sample_period_s, m, n, o, n > 1 ? &prev : nullptr);
    const double ic = criterion(c);
    c.r.criterion_value = ic;
    trials.push_back(
        {m, n, c.r.delay, ic, c.r.final_cost, c.r.fit_percent, c.r.linear_condition, c.r.success});
    log << " " << m << "/" << n << ":" << ic;
    last_n = n;
    if (c.r.success && ic < best_ic) {
      best_ic = ic, best = c, since_best = 0;
    } else if (++since_best >= kOrderSearchPatience) {
      stopped = true;
    }
    prev = std::move(c);
    if (stopped) break;
  }
  if (!std::isfinite(best_ic)) {
    best.r.success = false;
    best.r.termination = "FAILURE";
    best.r.message = "no stable candidate;";
  }
  best.r.criterion_value = best_ic;
  best.r.order_trials = std::move(trials);
  best.r.message += std::string("; ") + name + " over m/n:" + log.str();
  if (std::isfinite(best_ic)) {
    if (stopped) {
      best.r.message +=
          "; stopped after " + std::to_string(kOrderSearchPatience) + " orders without improvement";
    } else {
      best.r.order_cap_reached = true;
      std::ostringstream w;
      w << name << " was still improving when the order search ended at n = " << last_n << " (best "
        << best.r.num_order << "/" << best.r.den_order << "): "
        << (out_of_points ? "the " + std::to_string(pts.size()) + " points allow no higher order"
                          : "max_order = " + std::to_string(o.max_order) + " reached (at most " +
                                std::to_string(kMaxFitOrder) + ")")
        << "; the data may need a higher order than the search tried";
      best.r.order_cap_warning = w.str();
      best.r.message += "; " + best.r.order_cap_warning;
    }
  }
  return best.r;
}

std::vector<FitResidualPoint> FitResiduals(const TransferFunction& g,
                                           const FrequencyResponseData& data, double max_freq_hz) {
  std::vector<FitResidualPoint> out;
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (max_freq_hz > 0.0 && data.freq_hz[i] > max_freq_hz) continue;
    const Complex e = g.AtHz(data.freq_hz[i]) - data.value[i];
    out.push_back({data.freq_hz[i], e, std::abs(e) / std::abs(data.value[i])});
  }
  return out;
}

double MaxRelativeError(const TransferFunction& g, const FrequencyResponseData& data,
                        double max_freq_hz) {
  double e = 0.0;
  for (const FitResidualPoint& p : FitResiduals(g, data, max_freq_hz))
    e = std::max(e, p.relative_error);
  return e;
}

}  // namespace rcbench
