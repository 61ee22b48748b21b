#include "verify/sweep.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>

#include "io/input_error.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "variants/presets.h"
#include "verify/loop.h"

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
  const std::vector<SweepRow> merged =
      MergeSweepShards({SweepRowsFromCsv(SweepRowsToCsv(MetaOf(s, {1, 2}), b), "b"),
                        SweepRowsFromCsv(SweepRowsToCsv(MetaOf(s, {0, 2}), a), "a")},
                       8);
  REQUIRE(merged.size() == all.size());
  for (size_t i = 0; i < all.size(); ++i) {
    CHECK(merged[i].point.index == all[i].point.index);
    CHECK(merged[i].stable == all[i].stable);
    if (all[i].stable)
      CHECK(merged[i].e_rms_pct == Approx(all[i].e_rms_pct).epsilon(1e-12));  // CSV keeps 17 digits
  }
  const SweepShardFile fa = SweepRowsFromCsv(SweepRowsToCsv(MetaOf(s, {0, 2}), a), "a");
  CHECK_THROWS_AS(MergeSweepShards({fa, fa}, 0), std::invalid_argument);  // shard 0/2 twice
  CHECK_THROWS_AS(MergeSweepShards({fa}, 0), std::invalid_argument);      // 1/2 missing
  CHECK_THROWS_AS(ParseShard("2/2"), std::invalid_argument);
  CHECK_THROWS_AS(ParseShard("1-2"), std::invalid_argument);
  // Some point is stable (0.8 or 1.2 x the resonance, no extra delay); the summary counts it.
  const std::vector<SweepSummary> sum = SummariseSweep(all);
  REQUIRE(sum.size() == 1);
  CHECK(sum[0].points == 8);
  CHECK(sum[0].stable_points >= 1);
}

TEST_CASE("sweep merge names every missing and every duplicated shard") {
  SweepSpec s = Small();
  s.freq_scales = {1.0};
  s.gain_scales = {1.0};
  s.extra_delays = {0, 1, 2, 3};  // 4 points, one per shard of 4
  auto shard_file = [&](int i, const std::string& name) {
    return SweepRowsFromCsv(SweepRowsToCsv(MetaOf(s, {i, 4}), RunSweep(s, {i, 4}, 1)), name);
  };
  const SweepShardFile s0 = shard_file(0, "s0.csv"), s2 = shard_file(2, "s2.csv");
  CHECK_THROWS_WITH(MergeSweepShards({s0, s2}, 0), Catch::Contains("shards 1/4, 3/4 are missing"));
  CHECK_THROWS_WITH(MergeSweepShards({s0, shard_file(1, "s1.csv"), s2}, 0),
                    Catch::Contains("shard 3/4 is missing"));
  const SweepShardFile s0b = shard_file(0, "s0b.csv"), s2b = shard_file(2, "s2b.csv");
  CHECK_THROWS_WITH(
      MergeSweepShards({s0, s2, s0b, s2b}, 0),
      Catch::Contains("shard 0/4 is in s0.csv s0b.csv; shard 2/4 is in s2.csv s2b.csv"));
}

// The InputError a shard text raises (its line and field), or line -1 if it reads.
struct ReadError {
  int line = -1;
  std::string field, what;
};
ReadError ReadErrorOf(const std::string& text) {
  try {
    SweepRowsFromCsv(text, "s.csv");
  } catch (const InputError& e) {
    return {e.line(), e.field(), e.what()};
  }
  return {};
}

// Replaces the first occurrence of from (which must be there) with to.
std::string Edit(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

TEST_CASE("sweep merge refuses shards of other runs and rows it would not have written") {
  SweepSpec s = Small();
  s.variants = {"pid-notch", "standard-rc"};
  s.freq_scales = {1.0};
  s.gain_scales = {1.0};
  s.extra_delays = {0, 3};  // 4 points: pid-notch 0, 1; standard-rc 2, 3
  const std::vector<SweepRow> a = RunSweep(s, {0, 2}, 1), b = RunSweep(s, {1, 2}, 1);
  const std::string ta = SweepRowsToCsv(MetaOf(s, {0, 2}), a),
                    tb = SweepRowsToCsv(MetaOf(s, {1, 2}), b);
  CHECK(ReadErrorOf(ta).line == -1);
  CHECK(MergeSweepShards({SweepRowsFromCsv(ta, "a"), SweepRowsFromCsv(tb, "b")}, 4).size() == 4);
  CHECK_THROWS_AS(MergeSweepShards({SweepRowsFromCsv(ta, "a"), SweepRowsFromCsv(tb, "b")}, 5),
                  std::invalid_argument);
  CHECK_THROWS_AS(MergeSweepShards({SweepRowsFromCsv(ta, "a"), SweepRowsFromCsv(tb, "b")}, -1),
                  std::invalid_argument);
  // Shards of different --periods or variant sets.
  SweepSpec other = s;
  other.periods = 6;
  const std::string t6 = SweepRowsToCsv(MetaOf(other, {1, 2}), RunSweep(other, {1, 2}, 1));
  CHECK_THROWS_AS(MergeSweepShards({SweepRowsFromCsv(ta, "a"), SweepRowsFromCsv(t6, "b")}, 0),
                  InputError);
  other = s;
  other.variants = {"standard-rc", "pid-notch"};
  const std::string tv = SweepRowsToCsv(MetaOf(other, {1, 2}), RunSweep(other, {1, 2}, 1));
  CHECK_THROWS_AS(MergeSweepShards({SweepRowsFromCsv(ta, "a"), SweepRowsFromCsv(tv, "b")}, 0),
                  InputError);
  // Row fields, each at its line (1 metadata, 2 header, 3 and 4 rows of shard 0/2).
  const std::string row0 =
      ta.substr(ta.find("\n0,") + 1, ta.find('\n', ta.find("\n0,") + 1) - ta.find("\n0,") - 1);
  const std::string row2 =
      ta.substr(ta.find("\n2,") + 1, ta.find('\n', ta.find("\n2,") + 1) - ta.find("\n2,") - 1);
  auto with_row0 = [&](const std::string& r) { return Edit(ta, row0, r); };
  const std::vector<std::string> f0 = [&] {
    std::vector<std::string> f;
    std::stringstream ss(row0);
    for (std::string t; std::getline(ss, t, ',');) f.push_back(t);
    return f;
  }();
  REQUIRE(f0.size() == 11);
  auto field = [&](size_t k, const std::string& v) {
    std::vector<std::string> f = f0;
    f[k] = v;
    std::string r;
    for (size_t i = 0; i < f.size(); ++i) r += (i ? "," : "") + f[i];
    return with_row0(r);
  };
  CHECK(ReadErrorOf(field(0, "-2")).field == "index");
  CHECK(ReadErrorOf(field(0, "3.5")).field == "index");
  CHECK(ReadErrorOf(field(0, "99999999999999999999")).field == "index");
  CHECK(ReadErrorOf(field(0, " 0")).field == "index");
  CHECK(ReadErrorOf(field(0, "1")).field == "index");  // 1 is shard 1/2's
  const ReadError twice = ReadErrorOf(Edit(ta, row2, row2 + "\n" + row2));
  CHECK(twice.line == 5);
  CHECK(twice.field == "index");
  CHECK(ReadErrorOf(field(0, "2")).field == "variant");  // point 2 is standard-rc's
  CHECK(ReadErrorOf(field(1, "standard-rc")).field == "variant");
  CHECK(ReadErrorOf(field(2, "inf")).field == "freq_scale");
  CHECK(ReadErrorOf(field(2, "1e300")).field == "freq_scale");
  CHECK(ReadErrorOf(field(5, "1")).field == "extra_delay");
  CHECK(ReadErrorOf(field(7, "2")).field == "stable");
  CHECK(ReadErrorOf(field(7, "yes")).field == "stable");
  CHECK(ReadErrorOf(field(8, "-1")).field == "unstable_poles");
  REQUIRE(f0[7] == "1");  // pid-notch at nominal delay: stable, 0 unstable poles
  CHECK(ReadErrorOf(field(8, "3")).field == "unstable_poles");  // stable with unstable poles
  CHECK(ReadErrorOf(field(9, "nan")).field == "e_rms_pct");
  CHECK(ReadErrorOf(field(9, "-0.5")).field == "e_rms_pct");
  CHECK(ReadErrorOf(field(10, "-inf")).field == "e_max_pct");
  CHECK(ReadErrorOf(field(9, "-1")).line == -1);  // the diverged marker
  CHECK(ReadErrorOf(field(9, "-2")).line == 3);
  CHECK(ReadErrorOf(Edit(ta, row2 + "\n", "")).field == "index");  // point 2 missing
  // Metadata and header.
  CHECK(ReadErrorOf(ta.substr(ta.find('\n') + 1)).line == 1);  // no metadata
  CHECK(ReadErrorOf(Edit(ta, "periods=5", "periods=4")).field == "periods");
  CHECK(ReadErrorOf(Edit(ta, "variants=pid-notch;", "variants=pid-nitch;")).field == "variants");
  CHECK(ReadErrorOf(Edit(ta, "variants=pid-notch;standard-rc", "variants=pid-notch;pid-notch"))
            .field == "variants");
  CHECK(ReadErrorOf(Edit(ta, "points=4", "points=5")).field == "points");
  CHECK(ReadErrorOf(Edit(ta, "shard=0/2", "shard=0/2 ")).line == 1);
  CHECK(ReadErrorOf(Edit(ta, "freq_scales=1", "freq_scales=nan")).field == "freq_scales");
  const ReadError h = ReadErrorOf(Edit(ta, ",stable,", ",stabel,"));
  CHECK(h.line == 2);
  CHECK(h.field == "header");
  CHECK(h.what.find("s.csv:2") != std::string::npos);
}

TEST_CASE("sweep: strict shards, distinct variants, honest mismatch periods") {
  CHECK(ParseShard("0/2").index == 0);
  CHECK(ParseShard("12/13").count == 13);
  // std::stoi skipped leading spaces and signs: " 0/2" was accepted, "0/2 " refused.
  for (const char* bad : {" 0/2", "0/2 ", "0 /2", "0/ 2", "+0/2", "-0/2", "0/+2", "0/2/3", "/2",
                          "0/", "0x1/2", "1234567890/1234567891"})
    CHECK_THROWS_AS(ParseShard(bad), std::invalid_argument);
  CHECK_NOTHROW(CheckVariantList({"pid-notch", "standard-rc"}));
  CHECK_THROWS_AS(CheckVariantList({"pid-notch", "pid-notch"}), std::invalid_argument);
  SweepSpec s = Small();
  s.variants = {"pid-notch", "pid-notch"};
  CHECK_THROWS_AS(RunSweep(s, {0, 1}, 1), std::invalid_argument);
  // A half-sample mismatch holds one complete period fewer than run (5 periods at N + 0.5
  // would stop in ComputeMetrics: "4 complete periods run, metric_periods = 5").
  CHECK(CompletePeriodsAtMismatch(250, 0.5, 5) == 4);
  CHECK(CompletePeriodsAtMismatch(250, -0.5, 5) == 4);
  CHECK(CompletePeriodsAtMismatch(250, 0.5, kMinMismatchPeriods) == 5);
  CHECK(CompletePeriodsAtMismatch(250, 2, 5) == 5);
  CHECK_THROWS_AS(RunPeriodMismatch({"pid-notch"}, {0.5}, 5), std::invalid_argument);
  CHECK_THROWS_AS(RunPeriodMismatch({"pid-notch", "pid-notch"}, {0}, 6), std::invalid_argument);
  const std::vector<MismatchRow> m =
      RunPeriodMismatch({"pid-notch"}, {-2, -1, -0.5, 0, 0.5, 1, 2}, kMinMismatchPeriods);
  REQUIRE(m.size() == 7);
  for (const MismatchRow& r : m) CHECK(std::isfinite(r.e_rms_pct));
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

// A model perturbed through PerturbModel against the modal stage perturbed directly: the
// model's response relative to the exact state space's, floored at 1e-3 of the peak (as
// PlantModelFromSpec, so that a deep anti-resonance does not count its own zero). The same
// tolerance as the stage's own polynomial form (kPlantCoefficientRelTol): moving the pair
// through its root and partial fraction must not cost more than the polynomial form does.
constexpr double kPerturbAgreementRelTol = kPlantCoefficientRelTol;

double WorstRelativeMiss(const TransferFunction& g, const ModalSpec& spec) {
  const StateSpace ss = ModalDiscrete(spec);
  const double fs = 1.0 / spec.sample_period_s;
  std::vector<double> probe_hz;
  for (const Mode& m : spec.modes)
    for (int k = -3; k <= 3; ++k) probe_hz.push_back(m.freq_hz * (1.0 + k * m.zeta));
  for (int i = 0; i <= 200; ++i) probe_hz.push_back(0.5 * fs * std::pow(1e-5, 1.0 - i / 200.0));
  double peak = 0.0, worst = 0.0;
  for (double f : probe_hz)
    if (f < 0.5 * fs) peak = std::max(peak, std::abs(ss.AtHz(f)));
  for (double f : probe_hz) {
    if (!(f < 0.5 * fs)) continue;
    const Complex exact = ss.AtHz(f);
    worst = std::max(worst, std::abs(g.AtHz(f) - exact) / std::max(std::abs(exact), 1e-3 * peak));
  }
  return worst;
}

ModalSpec PerturbedDirectly(ModalSpec s, double f, double z, double g, int d) {
  s.modes[0].freq_hz *= f;
  s.modes[0].zeta *= z;
  for (Mode& m : s.modes) m.dc_gain *= g;
  s.delay_samples += d;
  return s;
}

TEST_CASE(
    "a modal stage perturbed through its rational model matches the stage perturbed "
    "directly") {
  ModalSpec three;  // three modes and a delay, no sensor filter, at 10 kHz
  three.sample_period_s = 1e-4;
  three.modes = {{509.0, 0.0045, 1.9}, {1650.0, 0.012, -0.015}, {4300.0, 0.03, 0.015}};
  three.delay_samples = 2;
  const std::vector<std::pair<std::string, ModalSpec>> stages = {
      {"paper-noncausal-fir", GetPlantPreset("paper-noncausal-fir").spec},
      {"hdd-pzt", GetPlantPreset("hdd-pzt").spec},
      {"three modes, delay 2", three}};
  struct Scales {
    double f, z, g;
    int d;
  };
  const std::vector<Scales> scales = {{0.8, 0.5, 0.7, 0},
                                      {1.2, 2.0, 1.3, 3},
                                      {0.9, 1.0, 1.0, 1},
                                      {1.0, 2.0, 1.0, 0},
                                      {1.1, 0.5, 1.0, 2}};
  for (const auto& [name, spec] : stages) {
    const TransferFunction g = PlantModelFromSpec(spec).tf;
    const ModelResonance r = FirstResonance(g);
    CAPTURE(name);
    CHECK(r.freq_hz == Approx(spec.modes[0].freq_hz).epsilon(1e-6));
    CHECK(r.zeta == Approx(spec.modes[0].zeta).epsilon(1e-5));
    for (const Scales& s : scales) {
      CAPTURE(s.f, s.z, s.g, s.d);
      const TransferFunction p = PerturbModel(g, s.f, s.z, s.g, s.d);
      const ModalSpec direct = PerturbedDirectly(spec, s.f, s.z, s.g, s.d);
      CHECK(p.den.size() == g.den.size());  // one pair moved, no pole added
      CHECK(WorstRelativeMiss(p, direct) < kPerturbAgreementRelTol);
      // The first resonance is where the direct perturbation put it.
      CHECK(FirstResonance(p).freq_hz == Approx(direct.modes[0].freq_hz).epsilon(1e-6));
    }
  }
}

TEST_CASE(
    "a model perturbation: nominal scales keep the model, a filter in series is where "
    "the two paths part, bad scales are refused") {
  const ModalSpec spec = GetPlantPreset("paper-fir-inversion").spec;  // 4 kHz filter poles
  const TransferFunction g = PlantModelFromSpec(spec).tf;
  const TransferFunction same = PerturbModel(g, 1.0, 1.0, 1.0, 0);
  CHECK(same.num == g.num);
  CHECK(same.den == g.den);
  CHECK(same.delay == g.delay);
  const TransferFunction gain = PerturbModel(g, 1.0, 1.0, 1.3, 2);
  CHECK(gain.delay == g.delay + 2);
  CHECK(WorstRelativeMiss(gain, PerturbedDirectly(spec, 1, 1, 1.3, 2)) < kPerturbAgreementRelTol);
  // The preset's perturbation of modes[0] also changes the filter poles' residues; the
  // model's keeps them, so the two differ by far more than the agreement tolerance.
  CHECK(WorstRelativeMiss(PerturbModel(g, 1.2, 1.0, 1.0, 0),
                          PerturbedDirectly(spec, 1.2, 1, 1, 0)) > 100 * kPerturbAgreementRelTol);
  CHECK_THROWS_AS(PerturbModel(g, 1.0, 300.0, 1.0, 0), std::invalid_argument);  // zeta >= 1
  CHECK_THROWS_AS(PerturbModel(g, 10.0, 1.0, 1.0, 0), std::invalid_argument);   // past Nyquist
  CHECK_THROWS_AS(PerturbModel(g, 0.0, 1.0, 1.0, 0), std::invalid_argument);
  CHECK_THROWS_AS(PerturbModel(g, 1.0, 1.0, 0.0, 0), std::invalid_argument);
  CHECK_THROWS_AS(PerturbModel(g, 1.0, 1.0, 1.0, -g.delay - 1), std::invalid_argument);
  const TransferFunction real_poles{{0.0, 0.1}, {1.0, -0.9}, 0, 1e-4};
  CHECK_THROWS_AS(FirstResonance(real_poles), std::invalid_argument);
}

TEST_CASE(
    "a model sweep of a preset design on the preset's own model agrees with the preset "
    "sweep") {
  // noncausal-fir-rc's own stage has no sensor filter: the two perturbation paths agree, so
  // the exact test gives the same verdicts and the tracking the same error (the simulated
  // plant is the polynomial form's realisation instead of the modal state space: 1e-6).
  constexpr double kRealisationRelTol = 1e-6;
  const std::string v = "noncausal-fir-rc";
  REQUIRE(OwnPreset(v) == "paper-noncausal-fir");
  SweepSpec s;
  s.variants = {v};
  s.freq_scales = {0.8, 1.2};
  s.zeta_scales = {0.5};
  s.gain_scales = {1.0, 1.6};
  s.extra_delays = {0, 2};
  s.periods = 5;
  ModelSweep m;
  m.axes = s;
  m.designs = {DesignFromPreset(v, OwnPreset(v))};
  m.plant = PlantModelFromSpec(GetPlantPreset(OwnPreset(v)).spec).tf;
  m.reference = PaperTriangleReference(OwnPreset(v));
  const std::vector<SweepRow> preset = RunSweep(s, {0, 1}, 2), model = RunModelSweep(m, {0, 1}, 2);
  REQUIRE(model.size() == preset.size());
  int stable = 0;
  for (size_t i = 0; i < preset.size(); ++i) {
    CAPTURE(i);
    CHECK(model[i].point.index == preset[i].point.index);
    CHECK(model[i].stable == preset[i].stable);
    if (preset[i].stable) {
      ++stable;
      CHECK(model[i].e_rms_pct == Approx(preset[i].e_rms_pct).epsilon(kRealisationRelTol));
    }
  }
  CHECK(stable >= 1);
  CHECK(stable < static_cast<int>(preset.size()));  // the axes reach an unstable point
  // Shards of the model sweep join to the whole.
  const std::vector<SweepRow> a = RunModelSweep(m, {0, 2}, 1), b = RunModelSweep(m, {1, 2}, 1);
  CHECK(a.size() + b.size() == model.size());
  CHECK(b[0].point.index == 1);
  // A design at another rate is refused before any point runs, naming both periods.
  ModelSweep other = m;
  other.plant.sample_period_s = 2e-4;
  CHECK_THROWS_WITH(RunModelSweep(other, {0, 1}, 1),
                    Catch::Contains("0.0001") && Catch::Contains("0.0002"));
  ModelSweep twice = m;
  twice.designs.push_back(m.designs[0]);
  CHECK_THROWS_AS(RunModelSweep(twice, {0, 1}, 1), std::invalid_argument);
  ModelSweep bad_axis = m;
  bad_axis.axes.zeta_scales = {1000.0};
  CHECK_THROWS_AS(RunModelSweep(bad_axis, {0, 1}, 1), std::invalid_argument);
}

TEST_CASE("a shard records the plant and designs it swept, and a merge keeps and checks them") {
  SweepSpec s = Small();
  s.freq_scales = {1.0};
  s.gain_scales = {1.0};
  const std::vector<SweepRow> a = RunSweep(s, {0, 2}, 1), b = RunSweep(s, {1, 2}, 1);
  // The preset sweep says so.
  const SweepShardFile pa = SweepRowsFromCsv(SweepRowsToCsv(MetaOf(s, {0, 2}), a), "pa");
  CHECK(pa.meta.plant.empty());
  CHECK(pa.meta.designs.empty());
  CHECK_THAT(SweepRowsToCsv(MetaOf(s, {0, 2}), a),
             Catch::Contains(" plant=(presets) designs=(presets)\n"));
  // A --design sweep's plant and files, with the characters the line's syntax uses.
  SweepMeta ma = MetaOf(s, {0, 2}), mb = MetaOf(s, {1, 2});
  ma.plant = mb.plant = "fits/my model;1%.json";
  ma.designs = mb.designs = {"d/pid notch.json", "(presets)"};  // a file named so, too
  const std::string ta = SweepRowsToCsv(ma, a), tb = SweepRowsToCsv(mb, b);
  CHECK_THAT(ta.substr(0, ta.find('\n')),
             Catch::EndsWith(" plant=fits/my%20model%3B1%25.json "
                             "designs=d/pid%20notch.json;%28presets)"));
  const SweepShardFile fa = SweepRowsFromCsv(ta, "a"), fb = SweepRowsFromCsv(tb, "b");
  CHECK(fa.meta.plant == "fits/my model;1%.json");
  CHECK(fa.meta.designs == ma.designs);
  CHECK(MergeSweepShards({fa, fb}, 0).size() == a.size() + b.size());
  // The merged file (sweep --merge writes the shards' meta as shard 0/1) names them too.
  SweepMeta merged = fa.meta;
  merged.shard = {0, 1};
  const SweepShardFile fm =
      SweepRowsFromCsv(SweepRowsToCsv(merged, MergeSweepShards({fa, fb}, 0)), "merged");
  CHECK(fm.meta.plant == ma.plant);
  CHECK(fm.meta.designs == ma.designs);
  // Shards of another plant, other designs or the preset sweep are another run.
  mb.plant = "other.json";
  CHECK_THROWS_WITH(
      MergeSweepShards({fa, SweepRowsFromCsv(SweepRowsToCsv(mb, b), "b2")}, 0),
      Catch::Contains("b2") && Catch::Contains("plant") && Catch::Contains("other.json"));
  mb.plant = ma.plant;
  mb.designs = {"d/other.json"};
  CHECK_THROWS_WITH(MergeSweepShards({fa, SweepRowsFromCsv(SweepRowsToCsv(mb, b), "b3")}, 0),
                    Catch::Contains("designs"));
  CHECK_THROWS_AS(
      MergeSweepShards({fa, SweepRowsFromCsv(SweepRowsToCsv(MetaOf(s, {1, 2}), b), "b4")}, 0),
      InputError);
  // A malformed escape is named.
  std::string bad = ta;
  bad.replace(bad.find("%20"), 3, "%2");
  CHECK_THROWS_WITH(SweepRowsFromCsv(bad, "bad"),
                    Catch::Contains("plant") && Catch::Contains("hex"));
}

TEST_CASE("a model sweep's default reference: each design's period, pid-notch the longest") {
  const std::string stage = "paper-noncausal-fir";
  ModelSweep m;
  m.axes.freq_scales = {1.0};
  m.axes.zeta_scales = {1.0};
  m.axes.gain_scales = {1.0};
  m.axes.extra_delays = {0};
  m.axes.periods = 5;
  m.plant = PlantModelFromSpec(GetPlantPreset(stage).spec).tf;
  m.designs = {DesignFromPreset("pid-notch", stage)};  // N = 0 and no other design
  CHECK_THROWS_WITH(RunModelSweep(m, {0, 1}, 1), Catch::Contains("give a reference"));
  m.designs.push_back(DesignFromPreset("noncausal-fir-rc", stage));
  const std::vector<SweepRow> rows = RunModelSweep(m, {0, 1}, 1);
  REQUIRE(rows.size() == 2);
  // Both track the triangle of period N Ts = 500 samples: paper 002's 20 Hz triangle, whose
  // preset sweep point at nominal scales gives the same errors.
  m.reference = PaperTriangleReference(stage);
  const std::vector<SweepRow> paper = RunModelSweep(m, {0, 1}, 1);
  REQUIRE(paper.size() == 2);
  // 1 / (500 x 1e-4 s) may differ from 20 Hz in its last bit, and so the samples.
  constexpr double kLastBitRelTol = 1e-9;
  for (size_t i = 0; i < rows.size(); ++i) {
    REQUIRE(rows[i].stable);
    CHECK(rows[i].e_rms_pct == Approx(paper[i].e_rms_pct).epsilon(kLastBitRelTol));
  }
}

}  // namespace
}  // namespace rcbench
