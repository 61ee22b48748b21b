#include "verify/argument_principle.h"

#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/fft.h"

namespace rcbench {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMaxPhaseStep = kPi / 4;  // the grid-fineness criterion
// The winding over [0, pi] must be within this of a multiple of pi (Delta is real there).
constexpr double kIntegerTol = 0.05;
constexpr int kMaxBlocks = 16;

// det(I - M diag(g)) for k <= kMaxBlocks, Gaussian elimination with partial pivoting.
// Work array sized at compile time: value-initialising a 16 x 16 complex array per
// frequency point would dominate the cost for the usual k <= 4 blocks.
template <int kCap>
Complex ReturnDifferenceN(const Eigen::MatrixXd& m, const Complex* g, int k) {
  std::array<Complex, kCap * kCap> a;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) a[i * k + j] = (i == j ? 1.0 : 0.0) - m(i, j) * g[j];
  Complex det = 1.0;
  for (int c = 0; c < k; ++c) {
    int p = c;
    for (int r = c + 1; r < k; ++r)
      if (std::abs(a[r * k + c]) > std::abs(a[p * k + c])) p = r;
    if (a[p * k + c] == 0.0) return 0.0;
    if (p != c) {
      for (int j = 0; j < k; ++j) std::swap(a[p * k + j], a[c * k + j]);
      det = -det;
    }
    const Complex piv = a[c * k + c];
    det *= piv;
    for (int r = c + 1; r < k; ++r) {
      const Complex f = a[r * k + c] / piv;
      if (f == 0.0) continue;
      for (int j = c + 1; j < k; ++j) a[r * k + j] -= f * a[c * k + j];
    }
  }
  return det;
}

Complex ReturnDifference(const Eigen::MatrixXd& m, const Complex* g, int k) {
  return k <= 4 ? ReturnDifferenceN<4>(m, g, k) : ReturnDifferenceN<kMaxBlocks>(m, g, k);
}

// Throws std::runtime_error if the block's poles cannot be found: a failed root would
// otherwise compare as inside (NaN > rho is false) and lower the open-loop count P.
int PolesOutside(const LoopBlock& b, double rho) {
  int n = 0;
  auto count = [&](Complex z) {
    if (!std::isfinite(z.real()) || !std::isfinite(z.imag()))
      throw std::runtime_error("ArgumentPrincipleTest: the poles of block " + b.name +
                               " could not be computed (eigenvalue solver failed)");
    n += std::abs(z) > rho;
  };
  if (b.ss) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(b.ss->a, false);
    if (es.info() != Eigen::Success)
      throw std::runtime_error("ArgumentPrincipleTest: the eigenvalues of block " + b.name +
                               "'s state matrix did not converge");
    for (int i = 0; i < es.eigenvalues().size(); ++i) count(es.eigenvalues()(i));
  } else {
    for (const Complex& z : Roots(b.tf.den)) count(z);
  }
  return n;
}

}  // namespace

std::vector<Complex> ResponseOnCircle(const TransferFunction& g, int m, double rho) {
  RealFft fft(m);
  auto spectrum = [&](const Poly& p) {
    if (p.size() == 1) return std::vector<Complex>(m / 2 + 1, Complex(p[0]));  // constant
    std::vector<double> x(m, 0.0);
    double s = 1.0;
    for (size_t i = 0; i < p.size(); ++i, s /= rho) x[i % m] += p[i] * s;
    std::vector<Complex> X(m / 2 + 1);
    fft.Forward(x, X);
    return X;
  };
  const std::vector<Complex> n = spectrum(g.num), d = spectrum(g.den);
  std::vector<Complex> out(n.size());
  const double scale = std::pow(rho, -g.delay);
  for (size_t k = 0; k < n.size(); ++k)
    out[k] = scale * std::polar(1.0, -2.0 * kPi * double(k) / m * g.delay) * n[k] / d[k];
  return out;
}

ArgumentPrincipleResult ArgumentPrincipleTest(const LoopModel& loop,
                                              const ArgumentPrincipleOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(opt.contour_margin > 0.0 && opt.contour_margin < 0.1))
    throw std::invalid_argument("contour_margin must be in (0, 0.1)");
  ArgumentPrincipleResult r = CountOutside(loop, 1.0 + opt.contour_margin, opt);
  if (opt.check_marginal) {
    const ArgumentPrincipleResult in = CountOutside(loop, 1.0 - opt.contour_margin, opt);
    r.marginal = in.unstable_closed_loop - r.unstable_closed_loop;
    r.grid_ok = r.grid_ok && in.grid_ok;
    r.refined_points += in.refined_points;
    r.max_phase_step_rad = std::max(r.max_phase_step_rad, in.max_phase_step_rad);
    r.min_abs_delta = std::min(r.min_abs_delta, in.min_abs_delta);
  }
  r.hidden_marginal = std::min(std::max(r.marginal, 0), loop.hidden_modes_at_one);
  r.stable = r.grid_ok && r.unstable_closed_loop == 0 && r.marginal == r.hidden_marginal;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

ArgumentPrincipleResult CountOutside(const LoopModel& loop, double rho,
                                     const ArgumentPrincipleOptions& opt) {
  const int k = static_cast<int>(loop.blocks.size());
  if (k > kMaxBlocks) throw std::invalid_argument("ArgumentPrincipleTest: more than 16 blocks");
  if (opt.oversample < 16) throw std::invalid_argument("oversample must be >= 16");
  ArgumentPrincipleResult r;
  r.grid_points = GridSizeFor(LongestBlockSpan(loop), opt.oversample, opt.min_grid);
  const int m = r.grid_points, bins = m / 2 + 1;
  std::vector<std::vector<Complex>> resp;
  for (const LoopBlock& b : loop.blocks) resp.push_back(ResponseOnCircle(b.tf, m, rho));
  std::vector<Complex> delta(bins);
  std::array<Complex, kMaxBlocks> g;
  // A non-finite return difference (a block's response overflowing) has no phase: the
  // bisection below would split it to max_depth on every interval, 2^depth evaluations.
  auto finite = [&](Complex d, double w) {
    if (!std::isfinite(d.real()) || !std::isfinite(d.imag()))
      throw std::invalid_argument("ArgumentPrincipleTest: the return difference is not finite at " +
                                  std::to_string(w) + " rad/sample (a block's response overflows)");
    return d;
  };
  for (int i = 0; i < bins; ++i) {
    for (int j = 0; j < k; ++j) g[j] = resp[j][i];
    delta[i] = finite(ReturnDifference(loop.m, g.data(), k), 2.0 * kPi * i / m);
  }
  auto direct = [&](double w) {
    const Complex z = std::polar(rho, w);
    std::array<Complex, kMaxBlocks> gg;
    for (int j = 0; j < k; ++j) gg[j] = loop.blocks[j].tf.AtZ(z);
    return finite(ReturnDifference(loop.m, gg.data(), k), w);
  };
  r.grid_ok = true;
  r.min_abs_delta = std::abs(delta[0]);
  // Phase increment over [w0, w1], bisected until each step is below kMaxPhaseStep.
  auto increment = [&](auto&& self, double w0, Complex d0, double w1, Complex d1,
                       int depth) -> double {
    const double step = std::arg(d1 / d0);
    if (std::abs(step) < kMaxPhaseStep) {
      r.max_phase_step_rad = std::max(r.max_phase_step_rad, std::abs(step));
      return step;
    }
    if (depth >= opt.max_depth) {
      r.grid_ok = false;
      r.max_phase_step_rad = std::max(r.max_phase_step_rad, std::abs(step));
      return step;
    }
    const double wm = 0.5 * (w0 + w1);
    const Complex dm = direct(wm);
    ++r.refined_points;
    r.min_abs_delta = std::min(r.min_abs_delta, std::abs(dm));
    return self(self, w0, d0, wm, dm, depth + 1) + self(self, wm, dm, w1, d1, depth + 1);
  };
  double phase = 0.0;
  const double dw = 2.0 * kPi / m;
  for (int i = 1; i < bins; ++i) {
    r.min_abs_delta = std::min(r.min_abs_delta, std::abs(delta[i]));
    if (delta[i] == 0.0 || delta[i - 1] == 0.0) {
      r.grid_ok = false;
      continue;
    }
    phase += increment(increment, (i - 1) * dw, delta[i - 1], i * dw, delta[i], 0);
  }
  const double turns = phase / kPi;  // full-circle winding = 2 * (phase over [0, pi]) / (2 pi)
  r.winding = static_cast<int>(std::lround(turns));
  if (std::abs(turns - r.winding) > kIntegerTol) r.grid_ok = false;
  for (const LoopBlock& b : loop.blocks) r.unstable_open_loop += PolesOutside(b, rho);
  r.unstable_closed_loop = r.unstable_open_loop - r.winding;
  r.stable = r.grid_ok && r.unstable_closed_loop == 0;
  return r;
}

}  // namespace rcbench
