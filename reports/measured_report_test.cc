// rcbench report on the user's plant (reports/stage_measured*.cc): data from plants the suite
// has never seen, made here, and every output checked against the TRUE plant.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "io/csv.h"
#include "io/input_error.h"
#include "io/model_file.h"
#include "plant/etfe.h"
#include "plant/etfe_file.h"
#include "plant/excitation.h"
#include "plant/experiment.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "reports/document.h"
#include "reports/report.h"
#include "reports/stage_measured.h"
#include "reports/test_fixture.h"
#include "variants/design_file.h"
#include "variants/registry.h"
#include "verify/argument_principle.h"
#include "verify/gate.h"
#include "verify/loop.h"
#include "verify/simulate.h"

namespace rcbench {
namespace {

namespace fs = std::filesystem;

// The prediction on the fitted model against a simulation on the true plant (issue 26).
constexpr double kPredictionRelTol = 0.10;
// Figures the measured-data report must hold (issue 26: at least 8).
constexpr int kMinFigures = 8;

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
  // hdd-pzt-like: first mode 14.76 kHz, the largest peak at 40.19 kHz, fs = 100.8 kHz.
  MeasuredPlant m{.sample_period_s = 1.0 / 100800.0,
                  .period_samples = 840,
                  .first_mode_hz = 14760.0,
                  .first_mode_zeta = 0.03,
                  .dominant_mode_hz = 40190.0,
                  .dominant_mode_zeta = 0.009};
  const ControllerDesign s = FindVariant("standard-rc").design_from_data(m);
  CHECK(s.spec.at("q_cutoff_hz") == Approx(kDataQCutoffOfFirstMode * 14760.0));
  CHECK(s.spec.at("notch_freq_hz") == 40190.0);
  CHECK(FindVariant("pid-notch").design_from_data(m).spec.at("notch_freq_hz") == 40190.0);
  CHECK(FindVariant("noncausal-fir-rc").design_from_data(m).spec.at("cutoff_hz") ==
        Approx(kDataHCutoffOfFirstMode * 14760.0));
  // H1 at 2 f1 = 29.5 kHz is above fs/5 = 20.16 kHz: capped there.
  CHECK(DataCutoffHz(m, kDataH1CutoffOfFirstMode) == Approx(0.2 * 100800.0));
  // The papers' 509 Hz stage at 10 kHz: Q 204 Hz, H 407 Hz, H1 1018 Hz (their 200, 400,
  // 1000 Hz); no dominant mode given: the notch on the first.
  MeasuredPlant p{.sample_period_s = 1e-4,
                  .period_samples = 250,
                  .first_mode_hz = 509.0,
                  .first_mode_zeta = 0.0045};
  CHECK(FindVariant("standard-rc").design_from_data(p).spec.at("notch_freq_hz") == 509.0);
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

TEST_CASE("MeasuredNoiseStd: the spread of the periods about their mean", "[report][measured]") {
  // Two periods of N = 2, (0, 2) and (6, 8): residuals +-3 about the means 3 and 5, sum
  // r^2 = 36 over N (P - 1) = 2.
  CHECK(MeasuredNoiseStd({0, 2, 6, 8}, 2) == Approx(std::sqrt(18.0)));
  CHECK(MeasuredNoiseStd({1, 2, 1, 2, 1, 2}, 2) == 0.0);
  CHECK_THROWS_AS(MeasuredNoiseStd({1, 2}, 2), std::invalid_argument);
}

}  // namespace
}  // namespace rcbench
