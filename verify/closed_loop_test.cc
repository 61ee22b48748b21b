#include "verify/closed_loop.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "plant/modal_plant.h"
#include "verify/argument_principle.h"
#include "verify/hand_designs_test.h"
#include "verify/loop.h"

namespace rcbench {
namespace {

constexpr double kTs = 1e-4;
// Eigenvalues of a non-normal matrix with ~100-state shift registers are accurate to
// ~1e-7 near the unit circle; designs whose spectral radius is this close to 1 are
// undecidable by either test and are skipped (and counted).
constexpr double kUndecidedBand = 1e-6;

TransferFunction LowPass1(double cutoff_hz) {
  const double a = std::exp(-2 * M_PI * cutoff_hz * kTs);
  return {{1 - a}, {1.0, -a}, 0, kTs};
}

ControllerDesign RandomPlugIn(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(0, 1);
  ControllerDesign d;
  d.variant = "random-plug-in";
  d.structure = "plug-in-rc";
  d.sample_period_s = kTs;
  d.period_samples = n;
  const int m1 = static_cast<int>(u(rng) * 6), m2 = static_cast<int>(u(rng) * 6);
  std::vector<NamedBlock> named;
  named.push_back({"Q", LowPass1(50 + 450 * u(rng))});
  named.push_back({"P1", TransferFunction::Delay(-m1, kTs)});
  named.push_back({"P2", TransferFunction::Delay(-m2, kTs)});
  const double ki = 20 + 300 * u(rng);  // V/(um s)
  named.push_back({"D", {{ki * kTs}, {1.0, -1.0}, 1, kTs}});
  d.blocks = testing::BlocksOf(d.structure, named);
  return d;
}

ControllerDesign RandomParallel(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(0, 1);
  ControllerDesign d;
  d.variant = "random-parallel";
  d.structure = "parallel-rc";
  d.sample_period_s = kTs;
  d.period_samples = n;
  const int half = 2 + static_cast<int>(u(rng) * (n / 4));
  std::vector<double> taps(2 * half + 1);
  double s = 0;
  const double wc = 2 * M_PI * (200 + 800 * u(rng)) * kTs;
  for (int k = -half; k <= half; ++k) {
    const double h = k == 0 ? wc / M_PI : std::sin(wc * k) / (M_PI * k);
    taps[k + half] = h * (0.54 + 0.46 * std::cos(M_PI * k / (half + 1)));
    s += taps[k + half];
  }
  for (double& t : taps) t /= s;
  std::vector<NamedBlock> named;
  named.push_back({"H", TransferFunction::Fir(taps, n - half, kTs)});
  const double ki = 1 + 200 * u(rng);
  named.push_back({"C", {{ki * kTs}, {1.0, -1.0}, 1, kTs}});
  d.blocks = testing::BlocksOf(d.structure, named, {{"K", 0.02 + 0.5 * u(rng)}});
  return d;
}

ControllerDesign RandomFig2(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(0, 1);
  ControllerDesign d;
  d.variant = "random-fig2";
  d.structure = "fig2-rc";
  d.sample_period_s = kTs;
  d.period_samples = n;
  const int dd = 1 + static_cast<int>(u(rng) * 4), half = (n - dd) / 2;
  std::vector<double> taps(2 * half + 1);
  double s = 0;
  const double wc = 2 * M_PI * (100 + 600 * u(rng)) * kTs;
  for (int k = -half; k <= half; ++k) {
    const double h = k == 0 ? wc / M_PI : std::sin(wc * k) / (M_PI * k);
    taps[k + half] = h * (0.5 + 0.5 * std::cos(M_PI * k / (half + 1)));
    s += taps[k + half];
  }
  const double scale = 0.9 + 0.2 * u(rng);
  for (double& t : taps) t *= scale / s;
  std::vector<NamedBlock> named;
  named.push_back({"H1", TransferFunction::Fir(taps, n - dd - half, kTs)});
  named.push_back({"H2", TransferFunction::Delay(dd, kTs)});
  named.push_back({"H3", {{0.05 + 0.6 * u(rng)}, {1.0}, dd, kTs}});
  d.blocks = testing::BlocksOf(d.structure, named);
  return d;
}

ModalSpec RandomPlant(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  ModalSpec s;
  s.sample_period_s = kTs;
  s.modes = {{300 + 600 * u(rng), 0.002 + 0.05 * u(rng), 0.5 + 2 * u(rng)}};
  if (u(rng) < 0.5) s.filter_poles_hz = {2000 + 3000 * u(rng)};
  s.delay_samples = static_cast<int>(u(rng) * 3);
  return s;
}

TEST_CASE("closed-loop matrix of a plain loop has the characteristic-polynomial roots") {
  // G = z^-1 / (1 - 0.5 z^-1), C = k: closed-loop pole 0.5 - k.
  ControllerDesign d = testing::HandFeedback("gain", TransferFunction::Gain(1.2, kTs));
  const LoopModel loop = BuildLoop(d, {TransferFunction{{1.0}, {1.0, -0.5}, 1, kTs}, std::nullopt});
  const ClosedLoopSpectrum s = ClosedLoopEigen(loop);
  CHECK(s.states == 1);
  CHECK(s.spectral_radius == Approx(0.7).epsilon(1e-12));
  CHECK(s.unstable == 0);
  const ArgumentPrincipleResult a = ArgumentPrincipleTest(loop);
  CHECK(a.stable);
  CHECK(a.grid_ok);
  d.blocks = d.blocks.With("PID", TransferFunction::Gain(1.6, kTs));  // pole -1.1
  const LoopModel bad = BuildLoop(d, {TransferFunction{{1.0}, {1.0, -0.5}, 1, kTs}, std::nullopt});
  CHECK(ClosedLoopEigen(bad).unstable == 1);
  const ArgumentPrincipleResult ab = ArgumentPrincipleTest(bad);
  CHECK_FALSE(ab.stable);
  CHECK(ab.unstable_closed_loop == 1);
}

TEST_CASE("argument principle refuses a block whose poles cannot be computed") {
  // A plant state space whose state matrix holds a NaN: its eigenvalues are undefined. A
  // NaN root compares as inside the contour (NaN > rho is false), so counting it would
  // lower the open-loop count P and could turn an unstable loop into a stable verdict.
  ControllerDesign d = testing::HandFeedback("gain", TransferFunction::Gain(1.2, kTs));
  StateSpace ss;
  ss.a = Eigen::MatrixXd::Constant(1, 1, std::nan(""));
  ss.b = Eigen::MatrixXd::Ones(1, 1);
  ss.c = Eigen::MatrixXd::Ones(1, 1);
  ss.d = Eigen::MatrixXd::Zero(1, 1);
  ss.sample_period_s = kTs;
  const LoopModel loop = BuildLoop(d, {TransferFunction{{1.0}, {1.0, -0.5}, 1, kTs}, ss});
  CHECK_THROWS_WITH(ArgumentPrincipleTest(loop),
                    Catch::Contains("block G") && Catch::Contains("ArgumentPrincipleTest"));
}

TEST_CASE("argument principle refuses a return difference that overflows") {
  // C = 1e308 (1 + z^-1) is finite, but its response at w = 0 is 2e308 = inf: the phase of
  // Delta is undefined there, and the bisection must not split such intervals to max_depth
  // (rcbench verify would hang on a design file with a coefficient of 1e308).
  ControllerDesign d =
      testing::HandFeedback("gain", TransferFunction{{1e308, 1e308}, {1.0}, 0, kTs});
  const LoopModel loop = BuildLoop(d, {TransferFunction{{1.0}, {1.0, -0.5}, 1, kTs}, std::nullopt});
  CHECK_THROWS_WITH(ArgumentPrincipleTest(loop), Catch::Contains("not finite"));
}

TEST_CASE("argument principle agrees with the state-matrix spectrum on random designs") {
  std::mt19937_64 rng(20261212);
  std::uniform_int_distribution<int> n_dist(20, 90);
  int stable = 0, unstable = 0, undecided = 0, agree = 0;
  constexpr int kDesigns = 240;
  for (int i = 0; i < kDesigns; ++i) {
    const int n = n_dist(rng);
    const ControllerDesign d = (i % 3 == 0)   ? RandomPlugIn(rng, n)
                               : (i % 3 == 1) ? RandomParallel(rng, n)
                                              : RandomFig2(rng, n);
    const ModalSpec spec = RandomPlant(rng);
    const LoopModel loop = BuildLoop(d, PlantModelFromSpec(spec));
    const ClosedLoopSpectrum s = ClosedLoopEigen(loop, true, kUndecidedBand);
    // Undecidable: an eigenvalue within 10% of the band of either contour.
    bool near_contour = false;
    for (auto z : s.eigenvalues)
      near_contour |= std::abs(std::abs(std::abs(z) - 1.0) - kUndecidedBand) < 0.1 * kUndecidedBand;
    if (near_contour) {
      ++undecided;
      continue;
    }
    ArgumentPrincipleOptions opt;
    opt.contour_margin = kUndecidedBand;
    const ArgumentPrincipleResult a = ArgumentPrincipleTest(loop, opt);
    CAPTURE(i, d.structure, n, s.spectral_radius, s.unstable, a.unstable_closed_loop, a.winding,
            a.unstable_open_loop, a.grid_ok, a.refined_points);
    CAPTURE(s.marginal, a.marginal);
    // Marginal eigenvalues are allowed only as the loop's structurally hidden modes at z = 1.
    const int hidden = std::min(s.marginal, loop.hidden_modes_at_one);
    const bool eig_stable = s.unstable == 0 && s.marginal == hidden;
    CHECK(a.hidden_marginal == hidden);
    CHECK(a.grid_ok);
    CHECK(a.stable == eig_stable);
    // The counts of unstable and marginal poles are exact too.
    CHECK(a.unstable_closed_loop == s.unstable);
    CHECK(a.marginal == s.marginal);
    agree += (a.stable == eig_stable && a.unstable_closed_loop == s.unstable &&
              a.marginal == s.marginal);
    (eig_stable ? stable : unstable)++;
  }
  INFO("stable " << stable << ", unstable " << unstable << ", undecided " << undecided);
  CHECK(stable + unstable >= 200);
  CHECK(stable >= 40);
  CHECK(unstable >= 40);
  CHECK(agree == stable + unstable);
}

}  // namespace
}  // namespace rcbench
