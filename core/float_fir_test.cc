#include "core/float_fir.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "core/filters.h"
#include "testing/alloc_counter.h"

using namespace rcbench;

TEST_CASE("Float FIR tracks the double FIR within float round-off") {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> d;
  for (std::size_t taps : {1u, 17u, 250u, 1000u}) {
    std::vector<double> h(taps), x(5000);
    for (double& v : h) v = d(rng) / std::sqrt(double(taps));
    for (double& v : x) v = d(rng);
    FirFilter ref(h);
    FloatFirFilter f(h);
    double worst = 0.0, bound = 0.0;
    std::vector<double> window(taps, 0.0);
    for (std::size_t n = 0; n < x.size(); ++n) {
      const double e = std::abs(f.Step(x[n]) - ref.Step(x[n]));
      // Per-sample bound: rounding h and x to float (2 eps_f relative per product) plus
      // float accumulation (taps eps_f), times sum |h_k x_{n-k}|.
      double abs_sum = 0.0;
      for (std::size_t k = 0; k < taps && k <= n; ++k) abs_sum += std::abs(h[k] * x[n - k]);
      const double b = (2.0 + double(taps)) * std::numeric_limits<float>::epsilon() * abs_sum;
      worst = std::max(worst, e / b);
      bound = std::max(bound, b);
    }
    CAPTURE(taps);
    CHECK(worst <= 1.0);
  }
}

TEST_CASE("Float FIR Step allocates nothing") {
  std::vector<double> h(300, 0.01);
  FloatFirFilter f(h);
  double sink = 0.0;
  testing::AllocCounter c;
  for (int n = 0; n < 5000; ++n) sink += f.Step(n * 1e-3);
  CHECK(c.count() == 0);
  CHECK(sink > 0.0);
}

TEST_CASE("Float FIR refuses taps beyond float's range, naming the tap") {
  // 1e39 is a finite double but rounds to inf in float: every output would be inf or NaN.
  CHECK_THROWS_WITH(FloatFirFilter(std::vector<double>{0.5, -1e39, 0.25}),
                    Catch::Contains("tap 1") && Catch::Contains("float's range"));
  CHECK_THROWS_AS(FloatFirFilter(std::vector<double>{std::numeric_limits<double>::quiet_NaN()}),
                  std::invalid_argument);
  const double largest = std::numeric_limits<float>::max();
  CHECK_NOTHROW(FloatFirFilter(std::vector<double>{largest, -largest}));
}
