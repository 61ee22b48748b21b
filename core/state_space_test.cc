#include "core/state_space.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using namespace rcbench;

namespace {
constexpr double kPi = std::numbers::pi;
// expm by Pade(13) with scaling and squaring: ~1e-15 relative per entry; the
// coefficient formulas below subtract numbers near 1, so 1e-12 is the honest bound.
constexpr double kZohTol = 1e-12;
}  // namespace

TEST_CASE("ZOH of a first-order lag matches the hand-derived formula") {
  const double wc = 2 * kPi * 200.0, ts = 2e-4;
  const StateSpace d = DiscretizeZoh(FirstOrderLowPass(wc, 1.0), ts);
  const double p = std::exp(-wc * ts);
  CHECK(d.a(0, 0) == Approx(p).epsilon(kZohTol));
  CHECK(d.b(0, 0) == Approx(1.0 - p).epsilon(kZohTol));  // (1-p)/wc * wc
}

TEST_CASE("ZOH of a lightly damped mode matches the hand-derived second-order case") {
  // G(s) = k wn^2/(s^2 + 2 zeta wn s + wn^2). With sigma = zeta wn, wd = wn sqrt(1-zeta^2),
  // the ZOH discretisation is (b1 z^-1 + b2 z^-2)/(1 + a1 z^-1 + a2 z^-2) with
  //   a1 = -2 e^{-sigma T} cos(wd T), a2 = e^{-2 sigma T},
  //   b1 = k (1 - e^{-sigma T}(cos wd T + sigma/wd sin wd T)),
  //   b2 = k (e^{-2 sigma T} + e^{-sigma T}(sigma/wd sin wd T - cos wd T)).
  const double wn = 2 * kPi * 509.0, zeta = 0.0045, k = 1.9, ts = 1e-4;
  const double sigma = zeta * wn, wd = wn * std::sqrt(1 - zeta * zeta);
  const double e = std::exp(-sigma * ts), c = std::cos(wd * ts), s = std::sin(wd * ts);
  const double a1 = -2 * e * c, a2 = e * e;
  const double b1 = k * (1 - e * (c + sigma / wd * s));
  const double b2 = k * (e * e + e * (sigma / wd * s - c));
  const TransferFunction g = ToTransferFunction(DiscretizeZoh(SecondOrderMode(wn, zeta, k), ts));
  REQUIRE(g.delay == 1);
  REQUIRE(g.num.size() == 2);
  REQUIRE(g.den.size() == 3);
  CHECK(g.den[1] == Approx(a1).epsilon(kZohTol));
  CHECK(g.den[2] == Approx(a2).epsilon(kZohTol));
  CHECK(g.num[0] == Approx(b1).epsilon(1e-10));  // b1 is a difference of O(1) terms
  CHECK(g.num[1] == Approx(b2).epsilon(1e-10));
  CHECK(g.DcGain() == Approx(k).epsilon(1e-10));
}

TEST_CASE("state space, its transfer function and its realisation agree") {
  auto ct = SeriesCt(ParallelCt(SecondOrderMode(2 * kPi * 509, 0.0045, 1.9),
                                SecondOrderMode(2 * kPi * 2100, 0.02, -0.05)),
                     FirstOrderLowPass(2 * kPi * 4000));
  const StateSpace d = AddInputDelay(DiscretizeZoh(ct, 1e-4), 1);
  const TransferFunction g = ToTransferFunction(d);
  const StateSpace back = ToStateSpace(g);
  for (double f : {1.0, 100.0, 500.0, 509.0, 2100.0, 4900.0}) {
    const Complex ref = d.AtHz(f);
    CAPTURE(f);
    CHECK(std::abs(g.AtHz(f) - ref) < 1e-8 * std::abs(ref));
    CHECK(std::abs(back.AtHz(f) - ref) < 1e-8 * std::abs(ref));
  }
  // Continuous and discrete agree at low frequency apart from the ZOH half-sample delay.
  const double f = 5.0;
  const Complex dc = ct.AtHz(f) * std::polar(1.0, -2 * kPi * f * 1e-4 * 1.5);
  CHECK(std::abs(d.AtHz(f) - dc) < 1e-3 * std::abs(dc));
}
