#include "core/transfer_function.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/polynomial.h"

using namespace rcbench;

namespace {
// Horner evaluation of a handful of coefficients: a few ulps per operation.
constexpr double kRoundoff = 1e-12;
constexpr double kPi = std::numbers::pi;
}  // namespace

TEST_CASE("first-order low-pass matches its closed form at every frequency") {
  const double a = 0.7757, ts = 2e-4;
  TransferFunction g{{1.0 - a}, {1.0, -a}, 0, ts};
  for (double f : LinearGridHz(0.0, 2500.0, 101)) {
    const double w = 2 * kPi * f * ts;
    const Complex expected = (1.0 - a) / (1.0 - a * std::polar(1.0, -w));
    CHECK(std::abs(g.AtHz(f) - expected) < kRoundoff);
  }
  CHECK(g.DcGain() == Approx(1.0).epsilon(kRoundoff));
}

TEST_CASE("delay and lead are unit-magnitude linear phases") {
  const double ts = 1e-4;
  for (int d : {-4, 0, 3, 250}) {
    auto g = TransferFunction::Delay(d, ts);
    for (double f : {10.0, 509.0, 4999.0}) {
      const Complex v = g.AtHz(f);
      CHECK(std::abs(std::abs(v) - 1.0) < kRoundoff);
      CHECK(std::abs(v - std::polar(1.0, -2 * kPi * f * ts * d)) < 1e-9);
    }
  }
}

TEST_CASE("series, parallel and feedback agree with pointwise algebra") {
  const double ts = 1e-4;
  TransferFunction a{{0.1, 0.2}, {1.0, -0.9}, 1, ts};
  TransferFunction b{{0.5}, {1.0, -0.3, 0.02}, -2, ts};
  TransferFunction h{{1.0}, {1.0}, 3, ts};
  const auto s = Series(a, b), p = Parallel(a, b), d = Difference(a, b), fb = Feedback(a, h);
  for (double f : {0.0, 12.5, 509.0, 3000.0}) {
    const Complex va = a.AtHz(f), vb = b.AtHz(f), vh = h.AtHz(f);
    CHECK(std::abs(s.AtHz(f) - va * vb) < kRoundoff);
    CHECK(std::abs(p.AtHz(f) - (va + vb)) < kRoundoff);
    CHECK(std::abs(d.AtHz(f) - (va - vb)) < kRoundoff);
    CHECK(std::abs(fb.AtHz(f) - va / (1.0 + va * vh)) < kRoundoff);
  }
  CHECK_THROWS_AS(Feedback(b, TransferFunction::Delay(0, ts)), std::invalid_argument);
}

TEST_CASE("uniform FFT grid equals direct evaluation") {
  TransferFunction g{{0.09535, 0.09526}, {1.0, -1.897, 0.9972}, 1, 1e-4};
  for (int m : {8, 250, 1024, 4001}) {
    const auto fast = UniformResponse(g, m);
    REQUIRE(fast.size() == static_cast<size_t>(m / 2 + 1));
    double worst = 0.0;
    for (int k = 0; k <= m / 2; ++k) {
      const Complex direct = g.AtOmega(2 * kPi * k / m);
      worst = std::max(worst, std::abs(fast[k] - direct) / std::abs(direct));
    }
    CAPTURE(m);
    CHECK(worst < 1e-10);  // FFT round-off grows as log M; lightly damped poles amplify it
  }
}

TEST_CASE("uniform FFT grid folds polynomials longer than the grid") {
  std::vector<double> taps(600);
  for (size_t i = 0; i < taps.size(); ++i) taps[i] = std::sin(0.01 * i) / (1.0 + i);
  auto g = TransferFunction::Fir(taps, 0, 1.0);
  const auto fast = UniformResponse(g, 250);
  for (int k = 0; k <= 125; ++k) CHECK(std::abs(fast[k] - g.AtOmega(2 * kPi * k / 250)) < 1e-12);
}

TEST_CASE("roots and poly-from-roots are inverse") {
  std::vector<Complex> r{{0.9, 0.3}, {0.9, -0.3}, {-0.5, 0.0}, {0.2, 0.0}};
  const Poly p = PolyFromRoots(r);
  auto back = Roots(p);
  REQUIRE(back.size() == 4);
  for (const Complex& z : r) {
    double best = 1e9;
    for (const Complex& b : back) best = std::min(best, std::abs(b - z));
    CHECK(best < 1e-12);
  }
  CHECK(SpectralRadius(p) == Approx(std::abs(Complex(0.9, 0.3))).epsilon(1e-12));
}

TEST_CASE("Normalized: a finite model whose ratios to den[0] overflow is rejected") {
  // num[0] / den[0] = 1e-320 / 5e-324 ~ 2000 is finite; den[1] / den[0] is not.
  const TransferFunction g{{1e-320}, {std::numeric_limits<double>::denorm_min(), 1e300}, 0, 1e-4};
  REQUIRE_NOTHROW(g.Validate());
  CHECK_THROWS_WITH(g.Normalized(),
                    Catch::Contains("den[1] divided by den[0]") && Catch::Contains("overflows"));
  const TransferFunction q{{1.0}, {1e-310}, 0, 1e-4};  // gain 1e310
  CHECK_THROWS_WITH(q.Normalized(), Catch::Contains("num[0]"));
  const TransferFunction ok{{2.0, 1.0}, {4.0, -2.0}, 0, 1e-4};
  CHECK(ok.Normalized().num == Poly{0.5, 0.25});
  CHECK(ok.Normalized().den == Poly{1.0, -0.5});
}

TEST_CASE("SpectralRadius: an overflowing coefficient ratio reads unstable, not 0") {
  // den = {1e-300, 1e10}: the companion entry -1e10 / 1e-300 is inf, and Eigen's scaling
  // turns it into NaN roots; std::max(0, NaN) would have made the radius 0, "stable".
  const std::vector<double> den{1e-300, 1e10};
  CHECK(SpectralRadius(den) == std::numeric_limits<double>::infinity());
  const TransferFunction g{{1.0}, den, 0, 1e-4};
  CHECK_FALSE(g.IsStable(0.0));
  // Finite, huge roots are still reported as they are.
  CHECK(SpectralRadius(std::vector<double>{1.0, -1e200}) == Approx(1e200));
}

TEST_CASE("invalid coefficients are rejected with the field named") {
  TransferFunction g{{1.0}, {0.0, 1.0}, 0, 1e-4};
  CHECK_THROWS_WITH(g.Validate(), Catch::Contains("den[0]"));
  TransferFunction h{{NAN}, {1.0}, 0, 1e-4};
  CHECK_THROWS_WITH(h.Validate(), Catch::Contains("num"));
  TransferFunction k{{1.0}, {1.0}, 0, 0.0};
  CHECK_THROWS_WITH(k.Validate(), Catch::Contains("sample_period_s"));
}

TEST_CASE("Describe prints a lead as z^+d and a delay as z^-d") {
  // A lead printed "z^--8" (rcbench design's P1 of standard-rc).
  const TransferFunction lead{{1.0}, {1.0}, -8, 1e-4};
  CHECK(Describe(lead).rfind("z^+8 * [1] / [1]", 0) == 0);
  const TransferFunction delay{{0.5, 0.25}, {1.0, -0.5}, 3, 1e-4};
  CHECK(Describe(delay).rfind("z^-3 * [0.5, 0.25] / [1, -0.5]", 0) == 0);
  CHECK(Describe(TransferFunction{{1.0}, {1.0}, 0, 1e-4}).rfind("z^-0 * [1]", 0) == 0);
}
