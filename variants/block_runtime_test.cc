#include "variants/block_runtime.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "testing/alloc_counter.h"
#include "testing/noise.h"
#include "testing/rel_error.h"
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

TEST_CASE("SetActuatorLimits: validates the raw limits, stores them in the design",
          "[block_runtime]") {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ControllerDesign d;
  SetActuatorLimits(d, -inf, 2.0);
  CHECK(d.limits.u_min_v == -inf);
  CHECK(d.limits.u_max_v == 2.0);
  CHECK(d.spec.gains().empty());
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
  d.limits = {1.0, 1.0};
  CHECK_THROWS_WITH(ActuatorLimits::FromDesign(d), Catch::Contains("u_min_v < u_max_v"));
}

}  // namespace
}  // namespace rcbench

namespace rcbench {
namespace {

// Partitioned against direct: the bound, max error over max |output|. The FFT's
// round-off is ~eps log2(M) per partition (core/partitioned_fir_test.cc).
constexpr double kFormRelTol = 1e-12;
// The float direct kernel sums in float: ~sqrt(taps) float roundings of the largest
// partial sums, 5e-6 relative at 5000 taps of unit noise (float eps 6e-8 x sqrt(5000) ~
// 4e-6), against a double sum of the same rounded values.
constexpr double kFloatSumRelTol = 5e-5;

// Taps of unit-noise shape scaled to sum |h| = gain (gain < 1: a stable feedback loop).
std::vector<double> ScaledTaps(std::size_t n, unsigned seed, double gain) {
  std::vector<double> h = testing::GaussianNoise(n, seed);
  double s = 0.0;
  for (double v : h) s += std::abs(v);
  for (double& v : h) v *= gain / s;
  return h;
}

enum class Call { kStep, kFeedback, kPushOutput };

std::vector<double> Run(MemoryFir& f, const std::vector<double>& x, Call call) {
  std::vector<double> y(x.size());
  for (std::size_t n = 0; n < x.size(); ++n) switch (call) {
      case Call::kStep:
        y[n] = f.Step(x[n]);
        break;
      case Call::kFeedback:
        y[n] = f.FeedbackStep(x[n]);
        break;
      case Call::kPushOutput:
        f.Push(x[n]);
        y[n] = f.Output();
        break;
    }
  return y;
}

}  // namespace

TEST_CASE("MemoryFir: the partitioned form equals the direct form to 1e-12 relative",
          "[block_runtime][long_memory]") {
  const auto call = GENERATE(Call::kStep, Call::kFeedback, Call::kPushOutput);
  const std::size_t taps = GENERATE(std::size_t{600}, std::size_t{5000}, std::size_t{20000});
  CAPTURE(int(call), taps);
  const std::vector<double> h = ScaledTaps(taps, 3 + unsigned(taps), 0.9);
  const std::vector<double> x = testing::GaussianNoise(2 * taps + 3000, 4);
  MemoryFir direct(h, FirPrecision::kDouble, 0, MemoryForm::kDirect);
  MemoryFir part(h, FirPrecision::kDouble, 0, MemoryForm::kPartitioned);
  REQUIRE(direct.form() == MemoryForm::kDirect);
  REQUIRE(part.form() == MemoryForm::kPartitioned);
  const std::vector<double> want = Run(direct, x, call);
  CHECK(testing::MaxRelError(Run(part, x, call), want) < kFormRelTol);
  // Reset restarts from zeros, in both.
  part.Reset();
  CHECK(part.Output() == 0.0);
  CHECK(testing::MaxRelError(Run(part, x, call), want) < kFormRelTol);
}

TEST_CASE("MemoryFir: the float path's partitioned form sums the float path's values",
          "[block_runtime][long_memory]") {
  const std::size_t taps = 5000;
  std::vector<double> h = ScaledTaps(taps, 8, 0.9);
  h[17] = 1e-3 + 1e-12;  // not a float: rounded like FloatFirFilter rounds it
  const std::vector<double> x = testing::GaussianNoise(3 * taps, 9);
  std::vector<double> h_f(h), x_f(x);
  for (double& v : h_f) v = static_cast<double>(static_cast<float>(v));
  for (double& v : x_f) v = static_cast<double>(static_cast<float>(v));
  MemoryFir part(h, FirPrecision::kFloat, 0, MemoryForm::kPartitioned);
  MemoryFir float_direct(h, FirPrecision::kFloat, 0, MemoryForm::kDirect);
  MemoryFir rounded_direct(h_f, FirPrecision::kDouble, 0, MemoryForm::kDirect);
  REQUIRE(part.form() == MemoryForm::kPartitioned);
  for (Call call : {Call::kStep, Call::kFeedback}) {
    CAPTURE(int(call));
    part.Reset();
    float_direct.Reset();
    const std::vector<double> got = Run(part, x, call);
    if (call == Call::kStep)
      CHECK(testing::MaxRelError(got, Run(rounded_direct, x_f, call)) < kFormRelTol);
    CHECK(testing::MaxRelError(got, Run(float_direct, x, call)) < kFloatSumRelTol);
  }
  // Taps beyond float are refused as on the direct float path.
  std::vector<double> huge(h);
  huge[3] = 1e39;
  CHECK_THROWS_AS(MemoryFir(huge, FirPrecision::kFloat, 0, MemoryForm::kPartitioned),
                  std::invalid_argument);
}

TEST_CASE("MemoryFir: kAuto runs partitioned from the crossover on, ScopedMemoryForm overrides",
          "[block_runtime][long_memory]") {
  for (FirPrecision p : {FirPrecision::kDouble, FirPrecision::kFloat})
    for (bool symmetric : {false, true}) {
      const std::size_t cross = MemoryCrossoverTaps(p, symmetric);
      CAPTURE(int(p), symmetric, cross);
      REQUIRE(cross > AlignedFir::kFoldMinTaps);
      for (std::size_t taps : {cross - 1, cross}) {
        std::vector<double> h = ScaledTaps(taps, 11, 0.5);
        if (symmetric)
          for (std::size_t k = 0; k < taps / 2; ++k) h[taps - 1 - k] = h[k];
        else
          h[0] += 1.0;  // never symmetric by chance
        const MemoryForm want = taps >= cross ? MemoryForm::kPartitioned : MemoryForm::kDirect;
        CHECK(ResolveMemoryForm(h, p, MemoryForm::kAuto) == want);
        CHECK(MemoryFir(h, p).form() == want);
        {
          const ScopedMemoryForm forced(MemoryForm::kDirect);
          CHECK(MemoryFir(h, p).form() == MemoryForm::kDirect);
          {
            const ScopedMemoryForm inner(MemoryForm::kPartitioned);
            CHECK(MemoryFir(h, p).form() == MemoryForm::kPartitioned);
            // An explicit form wins over the override.
            CHECK(MemoryFir(h, p, 0, MemoryForm::kDirect).form() == MemoryForm::kDirect);
          }
          CHECK(MemoryFir(h, p).form() == MemoryForm::kDirect);
        }
        CHECK(MemoryFir(h, p).form() == want);
      }
    }
}

TEST_CASE("MemoryFir: the partitioned form's calls allocate nothing",
          "[block_runtime][long_memory]") {
  for (FirPrecision p : {FirPrecision::kDouble, FirPrecision::kFloat}) {
    MemoryFir f(ScaledTaps(70000, 12, 0.9), p, 0, MemoryForm::kPartitioned);
    double sink = 0.0;
    testing::AllocCounter counter;
    for (int n = 0; n < 20000; ++n) {
      sink += f.FeedbackStep(0.5 * (n % 7));
      sink += f.Step(0.25) + f.Output();
      f.Push(0.125);
    }
    CHECK(counter.count() == 0);
    CHECK(std::isfinite(sink));
  }
}

}  // namespace rcbench
