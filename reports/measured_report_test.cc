// rcbench report on the user's plant (reports/stage_measured*.cc): data from plants the suite
// has never seen, made here, and every output checked against the TRUE plant.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

#include "core/polynomial.h"
#include "io/csv.h"
#include "io/input_error.h"
#include "io/model_file.h"
#include "plant/etfe.h"
#include "plant/etfe_file.h"
#include "plant/excitation.h"
#include "plant/experiment.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "plant/rational_fit.h"
#include "reports/document.h"
#include "reports/report.h"
#include "reports/stage_measured.h"
#include "reports/test_fixture.h"
#include "testing/eight_mode_data.h"
#include "variants/design_file.h"
#include "variants/high_order_rc.h"
#include "variants/noncausal_fir_rc.h"
#include "variants/pid_notch.h"
#include "variants/registry.h"
#include "variants/standard_rc.h"
#include "verify/argument_principle.h"
#include "verify/floor.h"
#include "verify/gate.h"
#include "verify/loop.h"
#include "verify/simulate.h"
#include "verify/stability.h"

namespace rcbench {
namespace {

namespace fs = std::filesystem;

// The prediction on the fitted model against a simulation on the true plant (issue 26).
constexpr double kPredictionRelTol = 0.10;
// Figures the measured-data report must hold (issue 26: at least 8).
constexpr int kMinFigures = 8;
// The report's sensitivity peak (on the fitted model, from the loop's wiring) against
// 1/(1 + C G) of the design on the TRUE plant on the same grid: the fit's error moves |S| by
// about |T| |dG/G| (the fits here miss the ETFE by at most 1.5e-3; 3e-3 dB measured); 0.05
// dB is 0.6 % of |S|.
constexpr double kLoopPeakDbTol = 0.05;

struct Case {
  std::string name;
  ModalSpec spec;
  int period_samples;
  double noise_std;
};

// A periodic binary experiment on the true plant in steady state, with white output noise,
// written as uy.csv with the rate and N in its metadata (as `rcbench plant --uy` does).
std::string WriteExperiment(const Case& c, const std::string& dir) {
  const Excitation e = FlatBinary({.period_samples = c.period_samples, .amplitude_v = 0.5});
  ModalPlant plant(c.spec);
  ExperimentData x = RunPeriodicExperiment(plant, e.period, {.periods = 8});
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, c.noise_std);
  for (double& y : x.y) y += noise(rng);
  fs::create_directories(dir);
  const std::string path = dir + "/uy.csv";
  WriteCsv(path, {"u", "y"}, {x.u, x.y},
           {{"sample_rate_hz", FormatNumber(1.0 / c.spec.sample_period_s, 17)},
            {"period_samples", std::to_string(c.period_samples)}});
  return path;
}

// 20 log10 |1/(1 + C G)| of a design on a plant from its law C(z) on the report's loop grid
// (omega_k = 2 pi k / M, M = kLoopGridPointsPerBin N, k = 1 .. M/2), element k - 1.
std::vector<double> SensitivityDb(const ControllerDesign& d, const TransferFunction& g, int n) {
  const int m = kLoopGridPointsPerBin * n;
  const std::vector<Complex> c = UniformResponse(ControllerLaw(d), m), gw = UniformResponse(g, m);
  std::vector<double> s;
  for (int k = 1; k <= m / 2; ++k) s.push_back(-20.0 * std::log10(std::abs(1.0 + c[k] * gw[k])));
  return s;
}

double ResultOf(const std::string& results_json, const std::string& id) {
  std::ifstream in(results_json);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const ResultSet r = ResultsFromJson(ParseJson(text, results_json), results_json);
  const ResultValue* v = r.Find(id);
  return v ? v->value : NAN;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void RunCase(const Case& c) {
  const std::string dir =
      testing::TestOutputRoot() + "/measured-" + c.name + "-" + std::to_string(::getpid());
  fs::remove_all(dir);
  const std::string uy = WriteExperiment(c, dir);
  ReportOptions o;
  o.out_dir = dir + "/report";
  o.config = testing::ReducedConfig();
  o.config.tracking_periods = 20;
  o.config.data_csv = uy;  // rate and N from the file's metadata
  const auto t0 = std::chrono::steady_clock::now();
  const ReportOutcome out = RunReport(o);
  WARN(c.name << ": report in "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
              << " s");
  CHECK(out.figures >= kMinFigures);
  // Beside them, one Bode figure of each design and its loop.
  CHECK(out.figures >= kMinFigures + static_cast<int>(Variants().size()));
  // Title and configuration describe the user's data and what ran, not the presets.
  const std::string md = Slurp(out.out_dir + "/summary.md");
  CHECK_THAT(md, Catch::StartsWith("# Repetitive control of the user's plant") &&
                     Catch::Contains("| period_samples | " + std::to_string(c.period_samples)) &&
                     !Catch::Contains("identification.noise_std_um") && !Catch::Contains("Teo"));
  CHECK(out.unavailable.empty());
  const PlantModel truth = PlantModelFromSpec(c.spec);
  const double fs_hz = 1.0 / c.spec.sample_period_s;
  const std::string sine = DefaultMeasuredReferences(fs_hz, c.period_samples).front();
  // The noise estimate from the spread of the periods recovers the noise added.
  CHECK(ResultOf(out.out_dir + "/results.json", "report/data/noise_std") ==
        Approx(c.noise_std).epsilon(0.05));
  for (const VariantDescriptor& v : Variants()) {
    CAPTURE(c.name, v.name);
    const std::string file = out.out_dir + "/designs/" + v.name + ".json";
    REQUIRE(fs::exists(file));
    CHECK(fs::exists(out.out_dir + "/designs/" + v.name + ".h"));
    const ControllerDesign d = ReadDesignFile(file, v.name);
    CHECK(ArgumentPrincipleTest(BuildLoop(d, truth)).stable);
    ModalPlant plant(c.spec);
    auto ctl = MakeController(d);
    SimulationOptions so;
    so.periods = o.config.tracking_periods;
    const SimulationResult s = Simulate(*ctl, plant, ParseReference(sine), so);
    const double predicted = ResultOf(out.out_dir + "/results.json",
                                      "report/data/" + v.name + "/" + sine + "/e_rms_pct");
    CAPTURE(predicted, s.metrics.e_rms_pct);
    CHECK(std::abs(predicted - s.metrics.e_rms_pct) <= kPredictionRelTol * s.metrics.e_rms_pct);
    // Its Bode figure, and the sensitivity peak against the true plant's at the same grid.
    CHECK(fs::exists(out.out_dir + "/fig-data-loop-" + v.name + ".gp"));
    const std::string id = "report/data/" + v.name + "/";
    const double s_db = ResultOf(out.out_dir + "/results.json", id + "s_peak_db");
    const double s_hz = ResultOf(out.out_dir + "/results.json", id + "s_peak_hz");
    const std::vector<double> st = SensitivityDb(d, truth.tf, c.period_samples);
    const double true_peak = *std::max_element(st.begin(), st.end());
    const long k = std::lround(s_hz * kLoopGridPointsPerBin * c.period_samples / fs_hz);
    CAPTURE(s_db, s_hz, true_peak);
    WARN(c.name << " " << v.name << ": peak |S| " << s_db << " dB at " << s_hz
                << " Hz, on the true plant " << true_peak << " dB");
    CHECK(std::abs(s_db - true_peak) <= kLoopPeakDbTol);
    REQUIRE(k >= 1);
    REQUIRE(k <= static_cast<long>(st.size()));
    CHECK(std::abs(st[k - 1] - s_db) <= kLoopPeakDbTol);  // the peak is where it says
  }
}

// A three-mode piezo tube at 25 kHz: first mode 780 Hz, two weaker ones, a sensor pole.
Case PiezoAt25k() {
  ModalSpec s;
  s.sample_period_s = 1.0 / 25000.0;
  s.modes = {{780.0, 0.012, 1.4}, {2900.0, 0.02, 0.08}, {7300.0, 0.03, -0.04}};
  s.filter_poles_hz = {9000.0};
  s.delay_samples = 1;
  return {"piezo25k", s, 250, 2e-3};
}

// The hdd-pzt stage with its modes moved 4 % up and their damping 30 % higher.
Case PerturbedHddPzt() {
  ModalSpec s = GetPlantPreset("hdd-pzt").spec;
  for (Mode& m : s.modes) {
    m.freq_hz *= 1.04;
    m.zeta *= 1.3;
  }
  return {"hdd-pzt-perturbed", s, 840, 1e-3};
}

TEST_CASE("report --data: a 3-mode piezo at 25 kHz, designs stable on the true plant",
          "[report][measured]") {
  RunCase(PiezoAt25k());
}

TEST_CASE("report --data: a perturbed hdd-pzt at 100.8 kHz (long)", "[report][measured]") {
  RunCase(PerturbedHddPzt());
}

TEST_CASE("report --data: rate and N that disagree with the data's metadata, exit 2",
          "[report][measured]") {
  const Case c = PiezoAt25k();
  const std::string dir = testing::TestOutputRoot() + "/measured-bad-" + std::to_string(::getpid());
  fs::remove_all(dir);
  const std::string uy = WriteExperiment(c, dir);
  ReportOptions o;
  o.out_dir = dir + "/report";
  o.config = testing::ReducedConfig();
  o.config.data_csv = uy;
  o.config.data_period_samples = 500;
  CHECK_THROWS_AS(RunReport(o), InputError);
  CHECK_THROWS_WITH(RunReport(o), Catch::Contains("uy.csv") && Catch::Contains("period_samples") &&
                                      Catch::Contains("--period-samples"));
  o.config.data_period_samples = 0;
  o.config.data_sample_rate_hz = 20000;
  CHECK_THROWS_WITH(RunReport(o), Catch::Contains("uy.csv") && Catch::Contains("sample_rate_hz") &&
                                      Catch::Contains("20000"));
  CHECK_FALSE(fs::exists(o.out_dir));
}

TEST_CASE("design rules from data: cut-offs from the first resonance, the notch on the dominant",
          "[report][measured]") {
  // hdd-pzt-like: first mode 14.76 kHz, the largest peak at 40.19 kHz, fs = 100.8 kHz
  // (hdd-pzt's own model as the fit: pid-notch's integral gain is set on it).
  const TransferFunction hdd = PlantModelFromSpec(GetPlantPreset("hdd-pzt").spec).tf;
  MeasuredPlant m{.fitted_model = &hdd,
                  .sample_period_s = 1.0 / 100800.0,
                  .period_samples = 840,
                  .first_mode_hz = 14760.0,
                  .first_mode_zeta = 0.03,
                  .dominant_mode_hz = 40190.0,
                  .dominant_mode_zeta = 0.009};
  const ControllerDesign s = FindVariant("standard-rc").design_from_data(m);
  CHECK(s.spec.As<StandardRcSpec>("test").q_cutoff_hz == Approx(kDataQCutoffOfFirstMode * 14760.0));
  CHECK(s.spec.As<StandardRcSpec>("test").notch_freq_hz == 40190.0);
  CHECK(FindVariant("pid-notch").design_from_data(m).spec.As<PidNotchSpec>("test").notch_freq_hz ==
        40190.0);
  CHECK(FindVariant("noncausal-fir-rc")
            .design_from_data(m)
            .spec.As<NoncausalFirRcSpec>("test")
            .cutoff_hz == Approx(kDataHCutoffOfFirstMode * 14760.0));
  // H1 at 2 f1 = 29.5 kHz is above fs/5 = 20.16 kHz: capped there.
  CHECK(DataCutoffHz(m, kDataH1CutoffOfFirstMode) == Approx(0.2 * 100800.0));
  // The papers' 509 Hz stage at 10 kHz: Q 204 Hz, H 407 Hz, H1 1018 Hz (their 200, 400,
  // 1000 Hz); no dominant mode given: the notch on the first.
  const TransferFunction g002 = PlantModelFromSpec(GetPlantPreset(kPaperNoncausalFirStage).spec).tf;
  MeasuredPlant p{.fitted_model = &g002,
                  .sample_period_s = 1e-4,
                  .period_samples = 250,
                  .first_mode_hz = 509.0,
                  .first_mode_zeta = 0.0045};
  CHECK(FindVariant("standard-rc")
            .design_from_data(p)
            .spec.As<StandardRcSpec>("test")
            .notch_freq_hz == 509.0);
  CHECK(DataCutoffHz(p, kDataH1CutoffOfFirstMode) == Approx(1018.0));
}

TEST_CASE("report --etfe of the same data gives the same designs, and --model alone designs too",
          "[report][measured]") {
  const Case c = PiezoAt25k();
  const std::string dir =
      testing::TestOutputRoot() + "/measured-etfe-" + std::to_string(::getpid());
  fs::remove_all(dir);
  const std::string uy = WriteExperiment(c, dir);
  const CsvTable t = ReadCsv(uy, {"u", "y"});
  WriteEtfeFile(dir + "/etfe.csv", Etfe(t.Column("u"), t.Column("y"),
                                        {.period_samples = c.period_samples,
                                         .sample_period_s = c.spec.sample_period_s}));
  ReportOptions o;
  o.config = testing::ReducedConfig();
  o.config.bench = false;
  o.config.data_csv = uy;
  o.out_dir = dir + "/from-data";
  const std::string a = RunReport(o).out_dir;
  o.config.data_csv.clear();
  o.config.data_etfe = dir + "/etfe.csv";  // rate and N from its metadata
  o.out_dir = dir + "/from-etfe";
  const std::string b = RunReport(o).out_dir;
  for (const VariantDescriptor& v : Variants()) {
    CAPTURE(v.name);
    const std::string f = "/designs/" + v.name + ".json";
    REQUIRE(fs::exists(a + f));
    CHECK(Slurp(a + f) == Slurp(b + f));
  }
  // A model alone: its sample period is the rate, N from the flag; a design per variant.
  WriteModelFile(dir + "/model.json", PlantModelFromSpec(c.spec).tf);
  o.config.data_etfe.clear();
  o.config.data_model = dir + "/model.json";
  o.out_dir = dir + "/from-model";
  CHECK_THROWS_WITH(RunReport(o),
                    Catch::Contains("model.json") && Catch::Contains("period_samples"));
  o.config.data_period_samples = c.period_samples;
  const std::string m = RunReport(o).out_dir;
  for (const VariantDescriptor& v : Variants())
    CHECK(fs::exists(m + "/designs/" + v.name + ".json"));
  CHECK(ResultOf(m + "/results.json", "report/data/fit_max_rel_error") < 1e-9);
}

TEST_CASE("report --data --discard: the transient periods dropped, checked against the data",
          "[report][measured]") {
  const Case c = PiezoAt25k();
  const std::string dir =
      testing::TestOutputRoot() + "/measured-discard-" + std::to_string(::getpid());
  fs::remove_all(dir);
  const CsvTable t = ReadCsv(WriteExperiment(c, dir), {"u", "y"});  // 8 steady periods
  // A transient over the first period: a decaying offset of 100 noise levels.
  std::vector<double> y = t.Column("y");
  for (int k = 0; k < c.period_samples; ++k)
    y[k] += 100.0 * c.noise_std * std::exp(-4.0 * k / c.period_samples);
  const std::string uy = dir + "/uy_transient.csv";
  WriteCsv(uy, {"u", "y"}, {t.Column("u"), y},
           {{"sample_rate_hz", FormatNumber(1.0 / c.spec.sample_period_s, 17)},
            {"period_samples", std::to_string(c.period_samples)}});
  ReportConfig cfg = testing::ReducedConfig();
  cfg.data_csv = uy;
  const MeasuredInput all = LoadMeasuredInput(cfg);
  cfg.data_discard_periods = 1;
  const MeasuredInput kept = LoadMeasuredInput(cfg);
  CHECK(kept.y.size() == 7u * c.period_samples);
  CHECK(std::equal(kept.y.begin(), kept.y.end(), y.begin() + c.period_samples));
  // The noise estimate sees the transient unless it is dropped.
  CHECK(kept.noise_std == Approx(c.noise_std).epsilon(0.05));
  CHECK(all.noise_std > 2.0 * c.noise_std);
  // The report records it in its configuration table.
  ReportOptions o;
  o.config = cfg;
  o.config.bench = false;
  o.config.sweep = false;
  o.out_dir = dir + "/report";
  const ReportOutcome out = RunReport(o);
  CHECK_THAT(Slurp(out.out_dir + "/summary.md"), Catch::Contains("| discard_periods | 1 |"));
  CHECK(ResultOf(out.out_dir + "/results.json", "report/data/noise_std") ==
        Approx(c.noise_std).epsilon(0.05));
  // At least 2 whole periods must remain: 7 of 8 is refused, naming the file and the range.
  o.config.data_discard_periods = 7;
  o.out_dir = dir + "/report7";
  CHECK_THROWS_AS(RunReport(o), InputError);
  CHECK_THROWS_WITH(RunReport(o), Catch::Contains("uy_transient.csv") &&
                                      Catch::Contains("--discard") && Catch::Contains("[0, 6]"));
  CHECK_FALSE(fs::exists(o.out_dir));
  o.config.data_discard_periods = 6;
  CHECK(LoadMeasuredInput(o.config).y.size() == 2u * c.period_samples);
}

// The data rule's plant description, as the report's Designs stage makes it.
MeasuredPlant DataPlant(const TransferFunction& g, int period_samples) {
  const ModelCharacteristics mc = Characterize(g);
  REQUIRE_FALSE(mc.resonances.empty());
  MeasuredPlant m{.fitted_model = &g,
                  .sample_period_s = g.sample_period_s,
                  .period_samples = period_samples,
                  .first_mode_hz = mc.resonances.front().freq_hz,
                  .first_mode_zeta = std::clamp(mc.resonances.front().zeta, 1e-4, 0.5)};
  return m;
}

// e_rms (%) of design d on the true hdd-pzt stage, sine:120Hz:1um over 20 periods.
double HddSineErmsPct(const ControllerDesign& d) {
  ModalPlant plant(GetPlantPreset("hdd-pzt").spec);
  auto ctl = MakeController(d);
  SimulationOptions so;
  so.periods = 20;
  return Simulate(*ctl, plant, ParseReference("sine:120Hz:1um"), so).metrics.e_rms_pct;
}

double IntegralGainOf(const ControllerDesign& d) {
  return PidTermsOf(d.Block("PID")).ki_ts / d.sample_period_s;
}

// Peak of 20 log10 |S| of a pid-notch design with its loop gain scaled by `scale`, on a
// plant, from the loop's own wiring (verify/floor.h) on a grid of `points` around the circle.
double PeakSensitivityDb(const ControllerDesign& d, const TransferFunction& g, double scale,
                         int points) {
  const LoopModel loop = BuildLoop(d, {.tf = g, .ss = std::nullopt});
  const TransferFunction c = ControllerLaw(d);
  double peak = -1e300;
  for (int k = 1; k <= points / 2; ++k) {
    const double w = 2.0 * std::numbers::pi * k / points;
    // scale 1: the loop as wired; otherwise 1/(1 + scale C G).
    const Complex s =
        scale == 1.0 ? SensitivityAt(loop, w) : 1.0 / (1.0 + scale * c.AtOmega(w) * g.AtOmega(w));
    peak = std::max(peak, 20.0 * std::log10(std::abs(s)));
  }
  return peak;
}

TEST_CASE("pid-notch's data rule: Ki for a crossover at 0.3 f1, lowered until |S| <= 2",
          "[report][measured]") {
  static_assert(kDataPidMaxSensitivity == kSensitivityPeakGuideline);
  // A grid for the test's own peak search, finer than the rule's.
  constexpr int kTestGridPoints = 1 << 17;
  const double max_db = 20.0 * std::log10(kDataPidMaxSensitivity);
  // Paper 002's stage (1.9 um/V, 509 Hz): the rule gives about the paper's 500 V/(um s),
  // whose crossover is 0.297 f1; 0.3 rounds it up by 1.0 % (505 V/(um s) measured).
  constexpr double kPaperKiRelTol = 0.02;
  const TransferFunction g002 = PlantModelFromSpec(GetPlantPreset(kPaperNoncausalFirStage).spec).tf;
  const ControllerDesign d002 = FindVariant("pid-notch").design_from_data(DataPlant(g002, 500));
  const double ki002 = IntegralGainOf(d002);
  WARN("paper 002's stage: Ki = " << ki002 << " V/(um s), the paper's 500");
  CHECK(ki002 == Approx(500.0).epsilon(kPaperKiRelTol));
  CHECK(PeakSensitivityDb(d002, g002, 1.0, kTestGridPoints) <= max_db);
  CHECK(ArgumentPrincipleTest(BuildLoop(d002, {.tf = g002, .ss = std::nullopt})).stable);

  // The same stage in other units (G x 1e-4): the rule's 5.05e6 V/(um s) is above
  // DesignPid's range, so the search starts at its end and says so.
  TransferFunction g_small = g002;
  g_small.num = PolyScale(g_small.num, 1e-4);
  const ControllerDesign d_small =
      FindVariant("pid-notch").design_from_data(DataPlant(g_small, 500));
  CHECK(IntegralGainOf(d_small) <= kMaxIntegralGainPerS);
  CHECK(IntegralGainOf(d_small) == Approx(kMaxIntegralGainPerS).epsilon(1e-12));
  CHECK_THAT(d_small.notes.back(), Catch::Contains("capped at DesignPid's largest Ki"));
  CHECK(PeakSensitivityDb(d_small, g_small, 1.0, kTestGridPoints) <= max_db);
  CHECK(ArgumentPrincipleTest(BuildLoop(d_small, {.tf = g_small, .ss = std::nullopt})).stable);

  // The 8-mode data, fitted as the report fits it: the start (crossover 4.4 kHz) is lowered
  // to the first gain whose sensitivity peak on the fit is within 6 dB.
  const FrequencyResponseData etfe = testing::EightModeEtfe();
  RationalFitOptions fo;
  fo.max_freq_hz = 0.0;
  fo.min_delay = 1;
  fo.max_delay = std::min(fo.max_delay, MaxSearchDelay(840));
  const RationalFitResult fit = FitRational(etfe, fo);
  REQUIRE(fit.success);
  const MeasuredPlant m8 = DataPlant(fit.model, 840);
  const ControllerDesign d8 = FindVariant("pid-notch").design_from_data(m8);
  const double ki8 = IntegralGainOf(d8);
  const double ki8_start = 2.0 * std::numbers::pi * kDataPidCrossoverOfFirstMode *
                           m8.first_mode_hz / fit.model.AtOmega(0.0).real();
  const double peak8 = PeakSensitivityDb(d8, fit.model, 1.0, kTestGridPoints);
  const double peak8_up = PeakSensitivityDb(d8, fit.model, 1.0 / kDataPidGainStep, kTestGridPoints);
  WARN("8-mode data: Ki = " << ki8 << " V/(um s) (start " << ki8_start << "), peak |S| " << peak8
                            << " dB, one step higher " << peak8_up << " dB");
  CHECK(ki8 < ki8_start);
  CHECK(peak8 <= max_db);
  CHECK(peak8_up > max_db);  // the rule stops at the first gain within the margin
  const PlantModel hdd = PlantModelFromSpec(GetPlantPreset("hdd-pzt").spec);
  CHECK(ArgumentPrincipleTest(BuildLoop(d8, hdd)).stable);  // and on the true stage
  // Against the paper's gain with the same notch, on the true stage: the rule tracks better.
  PidNotchSpec paper;
  paper.sample_period_s = m8.sample_period_s;
  paper.notch_freq_hz = DataNotchHz(m8);
  paper.notch_zeta = DataNotchZeta(m8);
  const ControllerDesign d_paper = DesignPidNotch(paper);
  const double e_rule = HddSineErmsPct(d8), e_paper = HddSineErmsPct(d_paper);
  WARN("8-mode stage, sine:120Hz:1um: e_rms " << e_rule << " % (rule), " << e_paper
                                              << " % (the paper's Ki = 500)");
  CHECK(e_rule < e_paper);
}

TEST_CASE("standard-rc's data rule: D's loop gain Ki G(1) is paper 002's", "[report][measured]") {
  // Paper 002's stage (G(1) = 1.9 um/V): the paper's 200 V/(um s).
  constexpr double kSameGainRel = 1e-9;  // Ki = 200 x 1.9 / G(1): a product and a quotient
  const TransferFunction g002 = PlantModelFromSpec(GetPlantPreset(kPaperNoncausalFirStage).spec).tf;
  const double dc002 = g002.AtOmega(0.0).real();
  const ControllerDesign d002 = FindVariant("standard-rc").design_from_data(DataPlant(g002, 500));
  CHECK(d002.spec.As<StandardRcSpec>("test").d_ki_per_s ==
        Approx(200.0 * kPaper002DcGainUmPerV / dc002).epsilon(kSameGainRel));
  // The stage's G(1) is 1.9 um/V (the ZOH keeps the modal DC gain): the paper's 200 itself.
  CHECK(d002.spec.As<StandardRcSpec>("test").d_ki_per_s == Approx(200.0).epsilon(kSameGainRel));
  // The same stage in other units (G x 1e-4): the rule's 2e6 is above D's range, capped.
  TransferFunction g_small = g002;
  g_small.num = PolyScale(g_small.num, 1e-4);
  const ControllerDesign d_small =
      FindVariant("standard-rc").design_from_data(DataPlant(g_small, 500));
  CHECK(d_small.spec.As<StandardRcSpec>("test").d_ki_per_s == kMaxDKiPerS);
  CHECK_THAT(d_small.notes.back(), Catch::Contains("above D's range"));
  // A DC gain that is not positive has no loop-gain rule.
  TransferFunction g_neg = g002;
  g_neg.num = PolyScale(g_neg.num, -1.0);
  CHECK_THROWS_WITH(FindVariant("standard-rc").design_from_data(DataPlant(g_neg, 500)),
                    Catch::Contains("positive, finite DC gain"));

  // The 8-mode stage (G(1) = 1): Ki 380, as its cross-stage preset; on the true stage the
  // rule tracks better than the paper's unscaled 200, for standard-rc and for the
  // high-order memory, whose Q fit then stays above the fundamental fs/N = 120 Hz.
  const PlantModel hdd = PlantModelFromSpec(GetPlantPreset("hdd-pzt").spec);
  const MeasuredPlant m8 = DataPlant(hdd.tf, 840);
  const ControllerDesign s8 = FindVariant("standard-rc").design_from_data(m8);
  CHECK(s8.spec.As<StandardRcSpec>("test").d_ki_per_s ==
        Approx(200.0 * kPaper002DcGainUmPerV / hdd.tf.AtOmega(0.0).real()).epsilon(kSameGainRel));
  StandardRcSpec unscaled = s8.spec.As<StandardRcSpec>("test");
  unscaled.d_ki_per_s = 200.0;
  const double e_rule = HddSineErmsPct(s8), e_unscaled = HddSineErmsPct(DesignStandardRc(unscaled));
  const ControllerDesign h8 = FindVariant("high-order-rc").design_from_data(m8);
  const double fundamental_hz = 1.0 / (840 * m8.sample_period_s);
  const double h8_q_hz = h8.spec.As<HighOrderRcSpec>("test").base.q_cutoff_hz;
  const double e_high = HddSineErmsPct(h8);
  WARN("8-mode stage, sine:120Hz:1um: standard-rc e_rms "
       << e_rule << " % (rule), " << e_unscaled << " % (Ki = 200); high-order-rc Q " << h8_q_hz
       << " Hz, e_rms " << e_high << " %");
  CHECK(e_rule < e_unscaled);
  CHECK(h8_q_hz > fundamental_hz);
  CHECK(ArgumentPrincipleTest(BuildLoop(h8, hdd)).stable);
}

TEST_CASE("MeasuredNoiseStd: the spread of the periods about their mean", "[report][measured]") {
  // Two periods of N = 2, (0, 2) and (6, 8): residuals +-3 about the means 3 and 5, sum
  // r^2 = 36 over N (P - 1) = 2.
  CHECK(MeasuredNoiseStd({0, 2, 6, 8}, 2) == Approx(std::sqrt(18.0)));
  CHECK(MeasuredNoiseStd({1, 2, 1, 2, 1, 2}, 2) == 0.0);
  CHECK_THROWS_AS(MeasuredNoiseStd({1, 2}, 2), std::invalid_argument);
}

}  // namespace
}  // namespace rcbench
