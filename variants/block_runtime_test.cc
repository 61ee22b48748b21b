#include "variants/block_runtime.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "variants/pid_notch.h"

namespace rcbench {
namespace {

// Direct-form reference of z^-d num/den (den[0] may be != 1), in long double.
std::vector<double> Reference(const TransferFunction& g, const std::vector<double>& x) {
  std::vector<long double> y(x.size(), 0.0L);
  for (std::size_t n = 0; n < x.size(); ++n) {
    long double acc = 0.0L;
    for (std::size_t k = 0; k < g.num.size(); ++k) {
      const long i = static_cast<long>(n) - g.delay - static_cast<long>(k);
      if (i >= 0) acc += static_cast<long double>(g.num[k]) * x[static_cast<std::size_t>(i)];
    }
    for (std::size_t k = 1; k < g.den.size(); ++k)
      if (n >= k) acc -= static_cast<long double>(g.den[k]) * y[n - k];
    y[n] = acc / g.den[0];
  }
  return {y.begin(), y.end()};
}

TEST_CASE("BlockFilter realises gains, delays, FIRs and IIRs like their transfer function",
          "[block_runtime]") {
  const double ts = 1e-4;
  struct Case {
    TransferFunction g;
    BlockFilter::Kind kind;
  };
  const std::vector<Case> cases{
      {TransferFunction::Gain(0.3, ts), BlockFilter::Kind::kGain},
      {{{2.0}, {1.0}, 7, ts}, BlockFilter::Kind::kDelay},
      {{{0.0, 0.0, 0.5, -0.25, 0.125}, {1.0}, 3, ts}, BlockFilter::Kind::kFir},
      {{{0.5, 1.0}, {2.0}, 0, ts}, BlockFilter::Kind::kFir},  // den[0] != 1
      {DesignInverseNotch(509.0, 0.0045, ts), BlockFilter::Kind::kIir},
      {DesignPid(0.0, 500.0, 0.0, ts), BlockFilter::Kind::kIir},  // integrator, one delay
      {{{0.1, 0.2, 0.1}, {1.0, -1.2, 0.5, -0.1}, 2, ts}, BlockFilter::Kind::kIir},
  };
  std::vector<double> x(400);
  for (std::size_t n = 0; n < x.size(); ++n) x[n] = std::sin(0.37 * n) + (n == 0 ? 1.0 : 0.0);
  for (const Case& c : cases) {
    CAPTURE(Describe(c.g));
    BlockFilter f(c.g);
    CHECK(f.kind() == c.kind);
    const std::vector<double> ref = Reference(c.g, x);
    // Factored vs direct form: round-off of a few biquads over 400 samples of O(10) values.
    constexpr double kRealisationTol = 1e-11;
    for (int pass = 0; pass < 2; ++pass) {  // the second pass checks Reset()
      for (std::size_t n = 0; n < x.size(); ++n)
        REQUIRE(f.Step(x[n]) == Approx(ref[n]).margin(kRealisationTol));
      f.Reset();
    }
  }
  CHECK_THROWS_WITH(BlockFilter(TransferFunction::Delay(-4, ts)), Catch::Contains("lead"));
  // A design file's Q = 1 / 1e-310: finite, but its gain is not.
  CHECK_THROWS_WITH(BlockFilter(TransferFunction{{1.0}, {1e-310}, 0, ts}),
                    Catch::Contains("overflows"));
}

TEST_CASE("SetActuatorLimits: validates the raw limits, stores the finite ones",
          "[block_runtime]") {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ControllerDesign d;
  SetActuatorLimits(d, -inf, 2.0);
  CHECK(d.gains.count("u_min_v") == 0);
  CHECK(d.gains.at("u_max_v") == 2.0);
  CHECK(ActuatorLimits::FromDesign(d).u_max_v == 2.0);
  // Dropping the infinite bound would leave [5, inf): reject the spec itself.
  CHECK_THROWS_WITH(SetActuatorLimits(d, 5.0, -inf), Catch::Contains("need u_min_v < u_max_v"));
  CHECK_THROWS_AS(SetActuatorLimits(d, nan, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(SetActuatorLimits(d, -1.0, nan), std::invalid_argument);
  CHECK_THROWS_AS(SetActuatorLimits(d, 1.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(SetActuatorLimits(d, inf, inf), std::invalid_argument);
}

TEST_CASE("StepGuard: readings beyond kSignalLimitUm are faults, and so is a non-finite command",
          "[block_runtime]") {
  StepGuard g({-1.0, 2.0});
  CHECK(g.Accept(kSignalLimitUm, -kSignalLimitUm));
  CHECK_FALSE(g.Accept(std::nextafter(kSignalLimitUm, 2 * kSignalLimitUm), 0.0));
  CHECK_FALSE(g.Accept(0.0, -std::numeric_limits<double>::max()));
  CHECK(g.faults() == 2);
  CHECK(g.Emit(0.5) == 0.5);
  CHECK(g.Emit(std::numeric_limits<double>::quiet_NaN()) == 0.5);
  CHECK(g.faults() == 3);
}

TEST_CASE("StepGuard: fault counting, hold, clipping and the freeze flag", "[block_runtime]") {
  StepGuard g({-1.0, 2.0});
  CHECK(g.Emit(0.5) == 0.5);
  CHECK_FALSE(g.Accept(std::numeric_limits<double>::quiet_NaN(), 0.0));
  CHECK_FALSE(g.Accept(0.0, std::numeric_limits<double>::infinity()));
  CHECK(g.faults() == 2);
  CHECK(g.held() == 0.5);
  CHECK(g.Emit(5.0) == 2.0);
  CHECK(g.Freeze(+0.1));
  CHECK_FALSE(g.Freeze(-0.1));
  CHECK(g.Emit(-3.0) == -1.0);
  CHECK(g.Freeze(-0.1));
  CHECK(g.Emit(std::numeric_limits<double>::quiet_NaN()) == -1.0);  // never non-finite
  ControllerDesign d;
  d.gains = {{"u_min_v", 1.0}, {"u_max_v", 1.0}};
  CHECK_THROWS_WITH(ActuatorLimits::FromDesign(d), Catch::Contains("u_min_v < u_max_v"));
}

}  // namespace
}  // namespace rcbench
