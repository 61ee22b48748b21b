#include "core/aligned_fir.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "core/dot.h"
#include "core/simd_dispatch.h"
#include "testing/alloc_counter.h"
#include "testing/noise.h"

namespace rcbench {
namespace {

using testing::GaussianNoise;

// Relative error bound of a reordered sum of n products: the usual n eps sum|a_i b_i|
// (gamma_n); the check uses it per output, so any wrong lane or lag fails by O(1).
double SumBound(std::size_t n, double abs_sum) {
  return 2.0 * double(n) * std::numeric_limits<double>::epsilon() * abs_sum;
}

// Exactly symmetric (linear-phase) taps, which the vector path folds from kFoldMinTaps.
std::vector<double> SymmetricNoise(std::size_t n, unsigned seed) {
  std::vector<double> h = GaussianNoise(n, seed);
  for (std::size_t k = 0; k < n / 2; ++k) h[n - 1 - k] = h[k];
  return h;
}

// Worst |y - direct convolution| over SumBound for x through f (every phase, several
// wraps); also checks At() against the input.
double WorstConvolutionError(AlignedFir& f, const std::vector<double>& h,
                             const std::vector<double>& x) {
  const std::size_t n = h.size();
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double y = f.Step(x[i]);
    double ref = 0.0, abs_sum = 0.0;
    for (std::size_t k = 0; k < n && k <= i; ++k) {
      ref += h[k] * x[i - k];
      abs_sum += std::abs(h[k] * x[i - k]);
    }
    worst = std::max(worst, std::abs(y - ref) / SumBound(n, abs_sum));
    if (i >= n) CHECK(f.At(n - 1) == x[i - (n - 1)]);
  }
  return worst;
}

}  // namespace

TEST_CASE("AlignedFir matches direct convolution for every length, phase and layout",
          "[aligned_fir]") {
  for (std::size_t n : {1, 2, 7, 8, 9, 15, 16, 17, 31, 33, 63, 64, 65, 250, 493, 512, 513, 999}) {
    for (std::size_t copies : {0, 1, 2, 4, 8}) {
      const std::vector<double> h = GaussianNoise(n, 7 + unsigned(n));
      AlignedFir f(h, copies);
      const std::vector<double> x = GaussianNoise(3 * n + 40, 3);  // every phase, several wraps
      CHECK_FALSE(f.folded());
      INFO("taps " << n << " phase copies " << f.phase_copies());
      CHECK(WorstConvolutionError(f, h, x) <= 1.0);
    }
  }
}

TEST_CASE("AlignedFir folds exactly symmetric taps and still matches direct convolution",
          "[aligned_fir]") {
  // Odd and even lengths (odd m = taps - 2 has a middle tap), every copy count, and
  // lengths whose half is 1 block, a few blocks, or many.
  for (std::size_t n : {64, 65, 66, 67, 72, 80, 81, 127, 251, 493, 500, 501, 999, 1002, 4001}) {
    for (std::size_t copies : {0, 1, 2, 4, 8}) {
      const std::vector<double> h = SymmetricNoise(n, 11 + unsigned(n));
      AlignedFir f(h, copies);
      INFO("taps " << n << " phase copies " << f.phase_copies());
      CHECK(f.folded() == f.vector_path());
      CHECK(WorstConvolutionError(f, h, GaussianNoise(3 * n + 40, 5)) <= 1.0);
    }
  }
  // Not folded: asymmetric in one tap, too short, or asked not to.
  std::vector<double> h = SymmetricNoise(493, 3);
  CHECK_FALSE(AlignedFir(SymmetricNoise(AlignedFir::kFoldMinTaps - 1, 3)).folded());
  CHECK_FALSE(AlignedFir(h, 0, AlignedFir::Fold::kNever).folded());
  h[7] = std::nextafter(h[7], 1.0);
  CHECK_FALSE(AlignedFir(h).folded());
}

TEST_CASE("AlignedFir adds h[0] times the newest sample last", "[aligned_fir]") {
  // Three filters with the same history but a different newest sample: 0, x, y. With the
  // newest sample outside the vector part, Output() is one rounding of P + h0 x where
  // P = the output for newest sample 0 exactly (a fused or an unfused multiply-add). Had
  // the newest sample entered the vector sum, a reordered sum would break this.
  for (std::size_t n : {9, 300, 700, 701}) {
    // 701: symmetric, so the folded layout is covered too.
    const std::vector<double> h = n == 701 ? SymmetricNoise(n, 1) : GaussianNoise(n, 1);
    const std::vector<double> past = GaussianNoise(n + 40, 2);
    AlignedFir z(h), f(h), g(h);
    for (double v : past) z.Push(v), f.Push(v), g.Push(v);
    const double x = 0.7311, y = -1.9034;
    z.Push(0.0), f.Push(x), g.Push(y);
    const double p = z.Output();
    INFO("taps " << n);
    for (const auto& [fir, v] : {std::pair<AlignedFir*, double>{&f, x}, {&g, y}}) {
      const double out = fir->Output();
      CHECK((out == std::fma(h[0], v, p) || out == p + h[0] * v));
    }
  }
}

TEST_CASE("AlignedFir FeedbackStep is Output then Push of e + Output, in every layout",
          "[aligned_fir]") {
  for (std::size_t n : {1, 5, 17, 18, 250, 493, 501}) {
    for (bool symmetric : {false, true}) {
      const std::vector<double> h = symmetric ? SymmetricNoise(n, 8) : GaussianNoise(n, 8);
      AlignedFir loop(h), ref(h);
      const std::vector<double> e = GaussianNoise(2 * n + 20, 9);
      bool same = true;
      for (double v : e) {
        const double s = ref.Output();
        ref.Push(v + s);
        same = same && loop.FeedbackStep(v) == s && loop.At(0) == ref.At(0);
      }
      INFO("taps " << n << " symmetric " << symmetric << " folded " << loop.folded());
      CHECK(same);
    }
  }
}

TEST_CASE("AlignedFir StepSeries is b.Step(offset + a.Step(x)) bit for bit, every layout pair",
          "[aligned_fir]") {
  // Short, direct and folded layouts, every copy count, as a and as b; fir-inverse-rc's
  // 250 + 251 taps among them. Pairs of long vector layouts must take the fused kernel
  // (without AVX-512, every pair makes the two calls, as RCBENCH_ISA=avx2 checks).
  struct Layout {
    std::size_t taps, copies;
    bool symmetric;
  };
  const std::vector<Layout> layouts = {
      {1, 0, false},   {9, 0, false},  {17, 0, false}, {18, 0, false}, {250, 8, false},
      {250, 4, false}, {251, 8, true}, {251, 2, true}, {501, 1, true}, {493, 0, false}};
  for (const Layout& la : layouts) {
    for (const Layout& lb : layouts) {
      const std::vector<double> ha =
          la.symmetric ? SymmetricNoise(la.taps, 21) : GaussianNoise(la.taps, 21);
      const std::vector<double> hb =
          lb.symmetric ? SymmetricNoise(lb.taps, 22) : GaussianNoise(lb.taps, 22);
      AlignedFir a(ha, la.copies), b(hb, lb.copies), ra(ha, la.copies), rb(hb, lb.copies);
      const auto long_vector = [](const AlignedFir& f) {
        return f.vector_path() && !f.short_layout();
      };
      CHECK(AlignedFir::FusesSeries(a, b) == (long_vector(a) && long_vector(b)));
      const std::vector<double> x = GaussianNoise(2 * (la.taps + lb.taps) + 40, 23);
      const std::vector<double> offset = GaussianNoise(x.size(), 24);
      bool same = true;
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double ref = rb.Step(offset[i] + ra.Step(x[i]));
        same = same && AlignedFir::StepSeries(a, x[i], b, offset[i]) == ref &&
               a.At(0) == ra.At(0) && b.At(0) == rb.At(0) && b.Output() == rb.Output();
      }
      INFO("a: " << la.taps << " taps, " << a.phase_copies() << " copies, folded " << a.folded()
                 << "; b: " << lb.taps << " taps, " << b.phase_copies() << " copies, folded "
                 << b.folded());
      CHECK(same);
    }
  }
}

TEST_CASE("AlignedFir: a non-finite sample leaves the sum once it leaves the window",
          "[aligned_fir]") {
  // 64 ... 701 symmetric taps: the folded layout (its partner blocks) too.
  for (std::size_t n : {5, 64, 67, 300, 700, 701}) {
    AlignedFir f(n == 67 || n == 701 ? SymmetricNoise(n, 4) : GaussianNoise(n, 4));
    f.Push(std::numeric_limits<double>::infinity());
    f.Push(std::numeric_limits<double>::quiet_NaN());
    bool finite_after = true;
    for (std::size_t i = 0; i < 3 * n + 16; ++i) {
      const double y = f.Step(1.0);
      if (i + 1 >= n)
        finite_after = finite_after && std::isfinite(y);
      else
        CHECK_FALSE(std::isfinite(y));
    }
    INFO("taps " << n << " folded " << f.folded());
    CHECK(finite_after);
  }
}

TEST_CASE("AlignedFir Step allocates nothing and Reset replays", "[aligned_fir]") {
  AlignedFir f(GaussianNoise(493, 5));
  const std::vector<double> x = GaussianNoise(2000, 6);
  std::vector<double> first;
  first.reserve(x.size());
  testing::AllocCounter allocs;
  for (double v : x) first.push_back(f.Step(v));
  CHECK(allocs.count() == 0);
  f.Reset();
  for (std::size_t i = 0; i < x.size(); ++i) CHECK(f.Step(x[i]) == first[i]);
  AlignedFir copy = f;  // deep copy keeps its own window
  CHECK(copy.Step(1.0) == f.Step(1.0));
}

TEST_CASE("AlignedFir rejects empty taps and bad copy counts, auto keeps copies in budget",
          "[aligned_fir]") {
  CHECK_THROWS_AS(AlignedFir(std::vector<double>{}), std::invalid_argument);
  CHECK_THROWS_AS(AlignedFir(std::vector<double>(10, 1.0), 3), std::invalid_argument);
  for (std::size_t n : {2, 100, 493, 600, 999, 2000, 65536}) {
    const AlignedFir f(std::vector<double>(n, 1.0));
    INFO("taps " << n);
    if (f.vector_path())
      CHECK((f.phase_copies() == 1 ||
             f.tap_bytes() - n * sizeof(double) <= AlignedFir::kPhaseCopyBudgetBytes));
  }
  // 493 taps: 8 copies of 4160 bytes fit the AVX-512 path's 48 KiB budget. The plain
  // path has 4 copies or one (its own test below).
  const AlignedFir f493(std::vector<double>(493, 1.0));
  if (f493.vector_path()) CHECK(f493.phase_copies() == 8);
  CHECK(AlignedFir::AutoPhaseCopies(493) == 8);
  // Short filters use the shift-register layout on the vector path (covered by the
  // convolution test above for 2..17 taps), longer ones the phased window.
  for (std::size_t n : {2, 9, 10, 17, 18}) {
    const AlignedFir f(std::vector<double>(n, 1.0));
    INFO("taps " << n);
    CHECK(f.short_layout() == (f.vector_path() && n <= AlignedFir::kShortTaps));
  }
}

TEST_CASE("AlignedFir without AVX-512 keeps 4 tap copies from 192 past taps while they fit",
          "[aligned_fir]") {
  if (ActiveIsa() != Isa::kAvx2) return;  // the plain path's copies are for AVX2's Dot()
  // Below the threshold, at it, well within twice the L1D (500 taps: ~24 KiB), and when
  // asked for 1 or 4 explicitly.
  CHECK(AlignedFir(GaussianNoise(192, 1)).phase_copies() == 1);
  CHECK(AlignedFir(GaussianNoise(193, 1)).phase_copies() == 4);
  CHECK(AlignedFir(GaussianNoise(500, 1)).phase_copies() == 4);
  CHECK(AlignedFir(GaussianNoise(500, 1), 1).phase_copies() == 1);
  CHECK(AlignedFir(GaussianNoise(100, 1), 4).phase_copies() == 1);
  CHECK(AlignedFir(GaussianNoise(500, 1), 8).phase_copies() == 4);
  // Far beyond any L1D (16384 taps: 640 KiB of copies and window): one copy.
  CHECK(AlignedFir(GaussianNoise(16384, 1)).phase_copies() == 1);
  // The copied layout gives the direct sum at every window phase (all four copies).
  const auto h = GaussianNoise(301, 2);
  const auto x = GaussianNoise(1200, 3);
  AlignedFir f(h);
  REQUIRE(f.phase_copies() == 4);
  double worst = 0.0, scale = 0.0;
  for (std::size_t n = 0; n < x.size(); ++n) {
    const double y = f.Step(x[n]);
    double want = 0.0;
    for (std::size_t k = 0; k < h.size() && k <= n; ++k) want += h[k] * x[n - k];
    worst = std::max(worst, std::abs(y - want));
    scale = std::max(scale, std::abs(want));
  }
  // 301 products of O(1) terms summed in another order: a few hundred ulps of max |y|.
  constexpr double kReorderTol = 1e-13;
  CHECK(worst <= kReorderTol * scale);
}

}  // namespace rcbench
