#include "core/filters.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/dot.h"
#include "testing/alloc_counter.h"

using namespace rcbench;

namespace {
// Accumulated round-off of a few hundred products of O(1) numbers.
constexpr double kStepTol = 1e-12;

std::vector<double> Noise(size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> d;
  std::vector<double> x(n);
  for (double& v : x) v = d(rng);
  return x;
}
}  // namespace

TEST_CASE("FIR Step equals direct convolution") {
  for (size_t taps : {1u, 2u, 7u, 251u, 1000u}) {
    const auto h = Noise(taps, 1 + taps), x = Noise(3000, 7);
    FirFilter f(h);
    double worst = 0.0;
    for (size_t n = 0; n < x.size(); ++n) {
      double ref = 0.0;
      for (size_t k = 0; k < taps && k <= n; ++k) ref += h[k] * x[n - k];
      worst = std::max(worst, std::abs(f.Step(x[n]) - ref));
    }
    CAPTURE(taps);
    CHECK(worst < kStepTol * std::sqrt(double(taps)) * 10);
  }
}

TEST_CASE("FIR PeekPast is the strictly causal part") {
  const auto h = Noise(64, 3), x = Noise(200, 4);
  FirFilter f(h);
  for (size_t n = 0; n < x.size(); ++n) {
    const double past = f.PeekPast();
    const double y = f.Step(x[n]);
    CHECK(std::abs(y - (past + h[0] * x[n])) < kStepTol);
  }
}

TEST_CASE("SOS Step equals the difference equation of the original transfer function") {
  // Notch-like 4th-order with lightly damped zeros and poles, plus 2 samples of delay.
  TransferFunction g{{1.0, -1.915, 0.99}, {1.0, -1.454, 0.5283}, 0, 1e-4};
  g = Series(g, TransferFunction{{0.1122, 0.1122}, {1.0, -0.7757}, 2, 1e-4});
  SosFilter sos(SosFromTransferFunction(g));
  const auto x = Noise(5000, 11);
  const Poly b = PolyShift(g.num, g.delay), a = g.den;
  std::vector<double> y(x.size(), 0.0);
  double worst = 0.0;
  for (size_t n = 0; n < x.size(); ++n) {
    double acc = 0.0;
    for (size_t k = 0; k < b.size() && k <= n; ++k) acc += b[k] * x[n - k];
    for (size_t k = 1; k < a.size() && k <= n; ++k) acc -= a[k] * y[n - k];
    y[n] = acc / a[0];
    worst = std::max(worst, std::abs(sos.Step(x[n]) - y[n]));
  }
  CHECK(worst < 1e-11);
  const auto back = ToTransferFunction(SosFromTransferFunction(g), 1e-4);
  for (double f : {10.0, 509.0, 2000.0}) CHECK(std::abs(back.AtHz(f) - g.AtHz(f)) < 1e-12);
}

TEST_CASE("SOS pairing: a lightly damped pole pair keeps the notch zeros beside it") {
  // Zeros: a notch at 509 Hz (r = 0.9995) and (1 + z^-1)^2; poles: 509 Hz at r = 0.98 and
  // 1500 Hz at r = 0.9. Paired in the solver's root order, the 1500 Hz poles could take the
  // notch zeros and leave the 509 Hz poles over (1 + z^-1)^2: an internal gain of 313.
  constexpr double kTs = 1e-4, kPi = 3.14159265358979323846;
  auto pair = [&](double f_hz, double r) {
    const double w = 2 * kPi * f_hz * kTs;
    return Poly{1.0, -2 * r * std::cos(w), r * r};
  };
  const TransferFunction g{PolyMul(pair(509.0, 0.9995), Poly{1.0, 2.0, 1.0}),
                           PolyMul(pair(509.0, 0.98), pair(1500.0, 0.9)), 0, kTs};
  const SosDesign sos = SosFromTransferFunction(g);
  REQUIRE(sos.sections.size() == 2);
  // Internal gain: the peak over frequency of the cascade up to each section's output.
  double overall = 0.0, internal = 0.0, section = 0.0;
  for (int k = 0; k <= 4000; ++k) {
    const Complex z1 = std::polar(1.0, -kPi * k / 4000.0);  // z^-1 on the upper half circle
    Complex h = sos.gain;
    for (const Biquad& q : sos.sections) {
      const Complex hq = (q.b0 + z1 * (q.b1 + z1 * q.b2)) / (1.0 + z1 * (q.a1 + z1 * q.a2));
      section = std::max(section, std::abs(hq));
      h *= hq;
      internal = std::max(internal, std::abs(h));
    }
    overall = std::max(overall, std::abs(h));
  }
  CAPTURE(overall, internal, section, sos.sections[0].a2, sos.sections[1].a2);
  // The sharper pole pair (r = 0.98, a2 = r^2) runs last, with the notch zeros.
  CHECK(sos.sections[1].a2 == Approx(0.98 * 0.98).epsilon(1e-9));
  CHECK(sos.sections[1].b2 == Approx(0.9995 * 0.9995).epsilon(1e-9));
  // No section's output peaks above the whole filter's (plus the 1500 Hz pair's own
  // modest gain over (1 + z^-1)^2).
  constexpr double kHeadroom = 2.0;
  CHECK(internal <= kHeadroom * std::max(overall, 1.0));
  CHECK(section <= kHeadroom * std::max(overall, 1.0));  // each section on its own too
  for (double f : {10.0, 509.0, 2000.0}) {
    const auto back = ToTransferFunction(sos, kTs);
    CHECK(std::abs(back.AtHz(f) - g.AtHz(f)) < 1e-12 * std::max(1.0, std::abs(g.AtHz(f))));
  }
}

TEST_CASE("SosFromTransferFunction factors up to kMaxSosOrder and refuses more") {
  // A cascade of kMaxSosOrder / 2 identical stable biquads (degree kMaxSosOrder) factors
  // and runs; one more degree in num or den is refused before any root is sought.
  const TransferFunction biquad{{1.0, -1.6, 0.9}, {1.0, -1.5, 0.8}, 0, 1e-4};
  TransferFunction g = biquad;
  for (std::size_t k = 2; k < kMaxSosOrder; k += 2) g = Series(g, biquad);
  REQUIRE(g.den.size() == kMaxSosOrder + 1);
  CHECK(SosFromTransferFunction(g).sections.size() == kMaxSosOrder / 2);
  TransferFunction longer_num = g, longer_den = g;
  longer_num.num.push_back(0.01);
  longer_den.den.push_back(0.01);
  CHECK_THROWS_WITH(SosFromTransferFunction(longer_num), Catch::Contains("num of degree 65"));
  CHECK_THROWS_WITH(SosFromTransferFunction(longer_den), Catch::Contains("den of degree 65"));
}

TEST_CASE("delay line returns x[n-d] and taps") {
  DelayLine d(5);
  for (int n = 0; n < 20; ++n) {
    const double out = d.Step(n);
    CHECK(out == (n >= 5 ? n - 5 : 0));
    CHECK(d.Tap(2) == (n >= 2 ? n - 2 : 0));
  }
}

TEST_CASE("Step makes no heap allocation") {
  const auto h = Noise(500, 5);
  FirFilter f(h);
  SosFilter s(SosFromTransferFunction({{0.1122, 0.1122}, {1.0, -0.7757}, 1, 1e-4}));
  DelayLine d(500);
  double acc = 0.0;
  rcbench::testing::AllocCounter c;
  for (int i = 0; i < 100000; ++i) acc += f.Step(i * 1e-5) + s.Step(acc * 1e-9) + d.Step(1.0);
  CHECK(c.count() == 0);
  CHECK(std::isfinite(acc));
}

TEST_CASE("Dot equals the reference dot product") {
  for (size_t n : {0u, 1u, 3u, 4u, 17u, 1000u}) {
    const auto a = Noise(n, 1), b = Noise(n, 2);
    CHECK(std::abs(Dot(a.data(), b.data(), n) - DotReference(a.data(), b.data(), n)) <
          1e-12 * (1 + std::sqrt(double(n))));
  }
}

namespace {
std::vector<double>* volatile g_sink = nullptr;  // keeps the allocation observable
}

TEST_CASE("the allocation counter sees a heap allocation (so zero counts mean something)") {
  rcbench::testing::AllocCounter c;
  g_sink = new std::vector<double>(100);
  CHECK(c.count() >= 2);  // the vector object and its buffer
  delete g_sink;
  g_sink = nullptr;
}
