#include "verify/sweep.h"

#include <catch2/catch.hpp>

namespace rcbench {
namespace {

SweepSpec Small() {
  SweepSpec s;
  s.variants = {"pid-notch"};
  s.freq_scales = {0.8, 1.2};
  s.zeta_scales = {1.0};
  s.gain_scales = {1.0, 1.3};
  s.extra_delays = {0, 3};
  s.periods = 5;
  return s;
}

TEST_CASE("shards merge to the unsharded sweep, merge rejects duplicates and gaps") {
  const SweepSpec s = Small();
  REQUIRE(EnumerateSweep(s).size() == 8);
  const std::vector<SweepRow> all = RunSweep(s, {0, 1}, 2);
  const std::vector<SweepRow> a = RunSweep(s, ParseShard("0/2"), 1),
                              b = RunSweep(s, ParseShard("1/2"), 2);
  CHECK(a.size() == 4);
  const std::vector<SweepRow> merged = MergeSweepRows(
      {SweepRowsFromCsv(SweepRowsToCsv(b), "b"), SweepRowsFromCsv(SweepRowsToCsv(a), "a")}, 8);
  REQUIRE(merged.size() == all.size());
  for (size_t i = 0; i < all.size(); ++i) {
    CHECK(merged[i].point.index == all[i].point.index);
    CHECK(merged[i].stable == all[i].stable);
    if (all[i].stable)
      CHECK(merged[i].e_rms_pct == Approx(all[i].e_rms_pct).epsilon(1e-12));  // CSV keeps 17 digits
  }
  CHECK_THROWS_AS(MergeSweepRows({a, a}, 0), std::invalid_argument);
  CHECK_THROWS_AS(MergeSweepRows({a}, 8), std::invalid_argument);
  CHECK_THROWS_AS(ParseShard("2/2"), std::invalid_argument);
  CHECK_THROWS_AS(ParseShard("1-2"), std::invalid_argument);
  // Some point is stable (0.8 or 1.2 x the resonance, no extra delay); the summary counts it.
  const std::vector<SweepSummary> sum = SummariseSweep(all);
  REQUIRE(sum.size() == 1);
  CHECK(sum[0].points == 8);
  CHECK(sum[0].stable_points >= 1);
}

TEST_CASE("sweep threads: capped at kMaxSweepThreads, more threads than points is fine") {
  SweepSpec s = Small();
  s.freq_scales = {1.0};
  s.gain_scales = {1.0};
  s.extra_delays = {0};
  CHECK_THROWS_AS(RunSweep(s, {0, 1}, kMaxSweepThreads + 1), std::invalid_argument);
  CHECK_THROWS_AS(RunSweep(s, {0, 1}, 100000), std::invalid_argument);
  CHECK_THROWS_AS(RunSweep(s, {0, 1}, -1), std::invalid_argument);
  const std::vector<SweepRow> rows = RunSweep(s, {0, 1}, kMaxSweepThreads);
  REQUIRE(rows.size() == 1);
  CHECK(rows[0].point.index == 0);
}

}  // namespace
}  // namespace rcbench
