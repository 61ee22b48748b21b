#include "plant/rational_fit.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "core/fft.h"
#include "plant/decorators.h"
#include "plant/etfe.h"
#include "plant/excitation.h"
#include "plant/experiment.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "testing/eight_mode_data.h"

using namespace rcbench;

namespace {
// Noise-free fits: poles recovered to this absolute distance in z (the bound).
constexpr double kPoleTol = 1e-8;
// Fitted response error relative to the ETFE noise floor (the bound).
constexpr double kNoiseFloorFactor = 2.0;
// Order-6 fit of the paper-000 stage up to 2 kHz (the bound, the band of Fig. 5).
constexpr double kPaperFitRel = 0.05;
constexpr double kPaperBandHz = 2000.0;

std::string Sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

void Record(const std::string& line) {
  if (const char* dir = std::getenv("RCBENCH_BUILD_DIR")) {
    std::ofstream(std::string(dir) + "/ident_measurements.txt", std::ios::app) << line << "\n";
  }
}

// Largest distance from each true pole to its nearest unused fitted pole.
double PoleError(const std::vector<Complex>& truth, std::vector<Complex> fit) {
  if (truth.size() != fit.size()) return INFINITY;
  double worst = 0.0;
  for (const Complex& p : truth) {
    auto it = std::min_element(fit.begin(), fit.end(), [&](Complex a, Complex b) {
      return std::abs(a - p) < std::abs(b - p);
    });
    worst = std::max(worst, std::abs(*it - p));
    fit.erase(it);
  }
  return worst;
}

// Random stable plant of order n with zeros kept away from the poles.
TransferFunction RandomPlant(int n, int d, std::mt19937_64& rng, std::vector<Complex>* poles) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  poles->clear();
  for (int i = 0; i < n / 2; ++i) {
    const double r = 0.5 + 0.45 * u(rng), th = M_PI * (0.05 + 0.9 * (i + u(rng)) / (n / 2));
    poles->push_back(std::polar(r, th));
    poles->push_back(std::polar(r, -th));
  }
  if (n % 2) poles->push_back(Complex(-0.8 + 1.6 * u(rng), 0.0));
  std::vector<Complex> zeros;
  auto far = [&](Complex z) {
    for (const Complex& p : *poles)
      if (std::abs(z - p) < 0.2) return false;
    return true;
  };
  while (static_cast<int>(zeros.size()) < 2 * (n / 2)) {
    const Complex z = std::polar(0.3 + 1.2 * u(rng), M_PI * u(rng));
    if (far(z)) zeros.push_back(z), zeros.push_back(std::conj(z));
  }
  while (static_cast<int>(zeros.size()) < n) {
    const Complex z(-1.5 + 3.0 * u(rng), 0.0);
    if (far(z)) zeros.push_back(z);
  }
  return {PolyScale(PolyFromRoots(zeros), 0.5), PolyFromRoots(*poles), d, 1e-4};
}

ModalPlant PaperStage() { return ModalPlant(GetPlantPreset("paper-fir-inversion").spec); }

// Random plant of order n with white error of 1e-6 relative on N = 250 bins, the variance
// stated (so that overfitting is penalised).
FrequencyResponseData NoisyRandomPlantData(int n, int d, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Complex> poles;
  const TransferFunction g = RandomPlant(n, d, rng, &poles);
  FrequencyResponseData data = SampleOnGrid(g, 250);
  std::normal_distribution<double> noise(0.0, 1e-6);
  for (std::size_t i = 0; i < data.size(); ++i) {
    data.value[i] += Complex(noise(rng), noise(rng));
    data.variance[i] = 2e-12;
  }
  return data;
}
}  // namespace

TEST_CASE("noise-free fits of orders 2..8 recover the poles and the delay exactly") {
  std::mt19937_64 rng(20261212);
  double worst = 0.0;
  for (int n = 2; n <= 8; ++n) {
    for (int d = 0; d <= 3; ++d) {
      CAPTURE(n, d);
      std::vector<Complex> poles;
      const TransferFunction g = RandomPlant(n, d, rng, &poles);
      const FrequencyResponseData data = SampleOnGrid(g, 250);
      const RationalFitResult r =
          FitRational(data, {.num_order = n, .den_order = n, .min_delay = 0, .max_delay = 6});
      CAPTURE(r.message);
      CHECK(r.success);
      CHECK(r.delay == d);
      CHECK(r.model.delay == d);
      const double e = PoleError(poles, r.poles);
      CHECK(e <= kPoleTol);
      worst = std::max(worst, e);
      CHECK(r.fit_percent > 99.999999);
      CHECK(r.model.den[0] == 1.0);
    }
  }
  Record("fit noise-free orders 2..8 delays 0..3: worst pole error " + Sci(worst));
}

TEST_CASE("noise-free fit of the lightly damped paper-002 stage") {
  const PlantPreset p = GetPlantPreset("paper-noncausal-fir");
  ModalPlant plant(p.spec);
  const Excitation e = FlatBinary({.period_samples = 500});
  const ExperimentData d = RunPeriodicExperiment(plant, e.period, {.periods = 2});
  const FrequencyResponseData g = Etfe(d.u, d.y, {.period_samples = 500});
  const RationalFitResult r = FitRational(g, {.num_order = 1, .den_order = 2});
  CAPTURE(r.message);
  CHECK(r.delay == 1);  // ZOH of a mode: z^-1 (b0 + b1 z^-1) / A
  const TransferFunction truth = ToTransferFunction(plant.model());
  CHECK(PoleError(truth.Poles(), r.poles) <= kPoleTol);
  CHECK(r.parameter_std.size() == 4);  // b0, b1, a1, a2
}

TEST_CASE("termination names the linear fit when LM's result is discarded") {
  // Noise-free data of the exact order: the linear fit is already optimal, and LM's cost can
  // end an ulp above it, so LM's result is discarded. The termination must not name Ceres's
  // status (CONVERGENCE) for a model Ceres did not produce.
  const PlantPreset p = GetPlantPreset("paper-noncausal-fir");
  int discarded = 0;
  for (double noise_um : {0.0, 1e-4, 1e-2}) {
    for (int order : {2, 4, 6}) {
      CAPTURE(noise_um, order);
      auto plant = WithNoise(std::make_unique<ModalPlant>(p.spec), {.std_um = noise_um, .seed = 3});
      const ExperimentData d =
          RunPeriodicExperiment(*plant, FlatBinary({.period_samples = 250}).period, {.periods = 4});
      const FrequencyResponseData g = Etfe(d.u, d.y, {.period_samples = 250});
      const RationalFitResult r = FitRational(g, {.num_order = order, .den_order = order});
      CAPTURE(r.message);
      const bool lm_discarded = r.message.find("LM did not improve") != std::string::npos;
      discarded += lm_discarded;
      CHECK((r.termination == "LINEAR_ONLY") == lm_discarded);
      if (lm_discarded) CHECK(r.final_cost == r.initial_cost);
    }
  }
  CHECK(discarded >= 1);  // measured: 1 of 9 (noise-free, order 2)
}

TEST_CASE("order selection by the information criterion finds the true order") {
  std::mt19937_64 rng(99);
  std::vector<Complex> poles;
  const TransferFunction g = RandomPlant(4, 1, rng, &poles);
  FrequencyResponseData data = SampleOnGrid(g, 250);
  // Small white error (so that overfitting is penalised): 1e-6 relative.
  std::normal_distribution<double> noise(0.0, 1e-6);
  for (std::size_t i = 0; i < data.size(); ++i) {
    data.value[i] += Complex(noise(rng), noise(rng));
    data.variance[i] = 2e-12;
  }
  const RationalFitResult r = FitRational(data, {.max_delay = 3, .max_order = 8});
  CAPTURE(r.message);
  CHECK(r.den_order == 4);
  CHECK(r.delay == 1);
}

TEST_CASE("30 dB, P = 8: 100 of 100 fits stable, error within 2x the ETFE noise floor") {
  ModalPlant plant = PaperStage();
  const int n = 250, p = 8;
  const Excitation e = FlatBinary({.period_samples = n});
  const ExperimentData clean = RunPeriodicExperiment(plant, e.period, {.periods = p});
  double rms = 0.0;
  for (double v : clean.y) rms += v * v;
  rms = std::sqrt(rms / clean.y.size());
  // 30 dB output SNR in the time domain: sigma = rms(y) / 10^(30/20).
  const double sigma = rms / std::pow(10.0, 30.0 / 20.0);
  RealFft fft(n);
  std::vector<Complex> us(n / 2 + 1);
  fft.Forward(e.period, us);
  PeriodicEtfe etfe({.period_samples = n});
  std::mt19937_64 rng(30);
  std::normal_distribution<double> normal(0.0, sigma);
  int stable = 0;
  double worst_ratio = 0.0, worst_radius = 0.0;
  std::vector<double> y(clean.y.size());
  for (int run = 0; run < 100; ++run) {
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = clean.y[i] + normal(rng);
    const FrequencyResponseData g = etfe.Estimate(clean.u, y);
    const RationalFitResult r =
        FitRational(g, {.num_order = 6, .den_order = 6, .max_freq_hz = kPaperBandHz});
    stable += r.success && r.model.IsStable();
    for (const Complex& q : r.poles) worst_radius = std::max(worst_radius, std::abs(q));
    // Error of the fit and of the ETFE itself, each normalised by the ETFE's true standard
    // deviation sigma sqrt(N) / (sqrt(P) |U(k)|), RMS over the fitted band.
    double fit2 = 0.0, etfe2 = 0.0;
    int count = 0;
    for (std::size_t i = 0; i < g.size() && g.freq_hz[i] <= kPaperBandHz; ++i, ++count) {
      const Complex t = plant.ResponseAtHz(g.freq_hz[i]);
      const double var = sigma * sigma * n / (p * std::norm(us[g.bin[i]]));
      fit2 += std::norm(r.model.AtHz(g.freq_hz[i]) - t) / var;
      etfe2 += std::norm(g.value[i] - t) / var;
    }
    const double ratio = std::sqrt(fit2 / count);  // ETFE noise floor = 1 by construction
    CAPTURE(run, std::sqrt(etfe2 / count), r.message);
    CHECK(ratio <= kNoiseFloorFactor);
    worst_ratio = std::max(worst_ratio, ratio);
  }
  CHECK(stable == 100);
  Record("fit 30 dB (time domain) P=8 order 6 paper stage: stable " + std::to_string(stable) +
         "/100, worst fitted error / ETFE noise floor " + std::to_string(worst_ratio) +
         ", 1 - largest pole radius " + Sci(1.0 - worst_radius));
}

TEST_CASE("order-6 fit of the paper-000 stage within 5 % of the true response up to 2 kHz") {
  ModalPlant plant = PaperStage();
  const int n = 250, p = 8;
  const Excitation e = FlatBinary({.period_samples = n});
  const ExperimentData d = RunPeriodicExperiment(plant, e.period, {.periods = p});
  const FrequencyResponseData g0 = Etfe(d.u, d.y, {.period_samples = n});
  // Noise-free, and with output noise giving SNR_k = 30 dB at the median bin.
  RealFft fft(n);
  std::vector<Complex> us(n / 2 + 1);
  fft.Forward(e.period, us);
  std::vector<double> y0;
  for (std::size_t i = 0; i < g0.size(); ++i) y0.push_back(std::abs(g0.value[i] * us[g0.bin[i]]));
  std::nth_element(y0.begin(), y0.begin() + y0.size() / 2, y0.end());
  const double sigma = y0[y0.size() / 2] / (std::sqrt(n) * std::pow(10.0, 30.0 / 20.0));
  std::mt19937_64 rng(6);
  std::normal_distribution<double> normal(0.0, sigma);
  for (const double s : {0.0, sigma}) {
    CAPTURE(s);
    std::vector<double> y = d.y;
    for (double& v : y) v += s > 0.0 ? normal(rng) : 0.0;
    const FrequencyResponseData g = Etfe(d.u, y, {.period_samples = n});
    const RationalFitResult r =
        FitRational(g, {.num_order = 6, .den_order = 6, .max_freq_hz = kPaperBandHz});
    CAPTURE(r.message);
    REQUIRE(r.success);
    double worst = 0.0;
    for (double f = 1.0; f <= kPaperBandHz; f += 1.0) {
      const Complex t = plant.ResponseAtHz(f);
      worst = std::max(worst, std::abs(r.model.AtHz(f) - t) / std::abs(t));
    }
    CAPTURE(worst);
    CHECK(worst <= kPaperFitRel);
    Record("fit order 6 paper stage, sigma " + Sci(s) +
           " um (median SNR_k 30 dB if > 0): worst relative error 0..2 kHz (1 Hz grid) " +
           Sci(worst) + ", fit percent " + std::to_string(r.fit_percent));
  }
}

TEST_CASE("fit never throws on hard data, bad options throw") {
  // Pure noise data: the fit returns a result with a termination reason.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  FrequencyResponseData data;
  data.sample_period_s = 1e-4;
  for (int k = 1; k <= 60; ++k) {
    data.bin.push_back(k);
    data.freq_hz.push_back(k * 40.0);
    data.value.push_back({noise(rng), noise(rng)});
    data.variance.push_back(1.0);
  }
  RationalFitResult r;
  REQUIRE_NOTHROW(r = FitRational(data, {.num_order = 8, .den_order = 8, .max_lm_iterations = 5}));
  CHECK(!r.termination.empty());
  CHECK(!r.message.empty());
  CHECK(r.model.IsStable());
  CHECK_THROWS_AS(FitRational(data, {.den_order = kMaxFitOrder + 1}), std::invalid_argument);
  CHECK_THROWS_AS(FitRational(data, {.max_order = kMaxFitOrder + 1}), std::invalid_argument);
  CHECK_THROWS_AS(FitRational(data, {.num_order = 40, .den_order = 40}), std::invalid_argument);
  data.variance[3] = -1.0;
  CHECK_THROWS_AS(FitRational(data, {.den_order = 2}), std::invalid_argument);
}

TEST_CASE("on an M-bin grid the delay stays below M and the search below M/2") {
  // On the 250-bin grid z^-249 = z^+1: a search up to 300 found "delay 249" for a plant with
  // delay 2 (a lead of one sample with three extra numerator taps).
  std::mt19937_64 rng(7);
  std::vector<Complex> poles;
  const TransferFunction g = RandomPlant(4, 2, rng, &poles);
  const FrequencyResponseData data = SampleOnGrid(g, 250);
  REQUIRE(MaxSearchDelay(250) == 124);
  REQUIRE(MaxSearchDelay(251) == 125);
  CHECK_THROWS_WITH(FitRational(data, {.num_order = 4, .den_order = 4, .max_delay = 300}),
                    Catch::Contains("max_delay = 300") && Catch::Contains("124"));
  CHECK_THROWS_AS(FitRational(data, {.num_order = 4, .den_order = 4, .max_delay = 125}),
                  std::invalid_argument);
  CHECK_THROWS_WITH(FitRational(data, {.num_order = 4, .den_order = 4, .delay = 250}),
                    Catch::Contains("M = 250"));
  const RationalFitResult r = FitRational(data, {.num_order = 4, .den_order = 4, .max_delay = 124});
  CAPTURE(r.message);
  CHECK(r.delay == 2);
  // A given delay up to M - 1 is the caller's choice; data without a grid keeps 0..1000.
  CHECK_NOTHROW(FitRational(data, {.num_order = 4, .den_order = 4, .delay = 249}));
  FrequencyResponseData no_grid = data;
  no_grid.period_samples = 0;
  no_grid.bin.clear();
  CHECK_NOTHROW(FitRational(
      no_grid, {.num_order = 4, .den_order = 4, .max_delay = 130, .max_lm_iterations = 0}));
}

TEST_CASE("reported parameter standard deviations match the Monte Carlo spread") {
  // The paper-002 stage is exactly order 1/2 with delay 1 (ZOH of one mode), so the
  // estimator is (asymptotically) efficient and its Jacobian covariance should hold.
  // 200 runs give the empirical std to ~5 %; the 1/sigma weights come from P = 8 periods
  // (7 degrees of freedom), which inflates the spread slightly: +-25 %.
  constexpr double kStdRel = 0.25;
  constexpr int kStdRuns = 200;
  ModalPlant plant(GetPlantPreset("paper-noncausal-fir").spec);
  const int n = 250, p = 8;
  const Excitation e = FlatBinary({.period_samples = n});
  const ExperimentData clean = RunPeriodicExperiment(plant, e.period, {.periods = p});
  double rms = 0.0;
  for (double v : clean.y) rms += v * v;
  const double sigma = std::sqrt(rms / clean.y.size()) / std::pow(10.0, 30.0 / 20.0);
  PeriodicEtfe etfe({.period_samples = n});
  std::mt19937_64 rng(4);
  std::normal_distribution<double> normal(0.0, sigma);
  std::vector<std::vector<double>> est;
  std::vector<double> reported(4, 0.0);
  std::vector<double> y(clean.y.size());
  for (int run = 0; run < kStdRuns; ++run) {
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = clean.y[i] + normal(rng);
    const RationalFitResult r =
        FitRational(etfe.Estimate(clean.u, y), {.num_order = 1, .den_order = 2, .delay = 1});
    REQUIRE(r.parameter_std.size() == 4);
    est.push_back({r.model.num[0], r.model.num[1], r.model.den[1], r.model.den[2]});
    for (int q = 0; q < 4; ++q) reported[q] += r.parameter_std[q] / kStdRuns;
  }
  for (int q = 0; q < 4; ++q) {
    double mean = 0.0, var = 0.0;
    for (const auto& v : est) mean += v[q] / kStdRuns;
    for (const auto& v : est) var += (v[q] - mean) * (v[q] - mean) / (kStdRuns - 1);
    const double ratio = reported[q] / std::sqrt(var);
    CAPTURE(q, ratio);
    CHECK(std::abs(ratio - 1.0) <= kStdRel);
    Record("fit parameter std, paper-002 stage 30 dB P=8, parameter " + std::to_string(q) +
           " (b0, b1, a1, a2): reported / Monte Carlo = " + std::to_string(ratio));
  }
}

TEST_CASE("order search on the 8-mode hdd-pzt data: BIC chooses >= 14 within 1 % of the ETFE") {
  // Issue 26: at least order 14 (eight modes), max relative error below 1 % against the ETFE.
  constexpr int kEightModeMinOrder = 14;
  constexpr double kEightModeMaxRel = 0.01;
  const FrequencyResponseData g = testing::EightModeEtfe();
  const RationalFitResult r = FitRational(g, {});
  CAPTURE(r.message);
  REQUIRE(r.success);
  CHECK(r.den_order >= kEightModeMinOrder);
  CHECK(r.num_order == r.den_order);
  const double rel = MaxRelativeError(r.model, g);
  CHECK(rel < kEightModeMaxRel);
  // The stopping rule ended the search, not the cap: kOrderSearchPatience orders after the
  // best, every one tried in turn, the chosen one the lowest criterion among them.
  CHECK(!r.order_cap_reached);
  CHECK(r.order_cap_warning.empty());
  REQUIRE(r.order_trials.size() == static_cast<std::size_t>(r.den_order + kOrderSearchPatience));
  double lowest = INFINITY;
  for (std::size_t i = 0; i < r.order_trials.size(); ++i) {
    const OrderTrial& t = r.order_trials[i];
    CHECK(t.den_order == static_cast<int>(i) + 1);
    CHECK(t.num_order == t.den_order);
    if (t.success) lowest = std::min(lowest, t.criterion);
    // Nested orders with warm starts: the weighted cost never rises with the order.
    if (i > 0) CHECK(t.cost <= r.order_trials[i - 1].cost);
  }
  CHECK(r.criterion_value == lowest);
  CHECK(r.order_trials[r.den_order - 1].criterion == r.criterion_value);
  // The residual on every point, consistent with the model and with MaxRelativeError.
  const std::vector<FitResidualPoint> res = FitResiduals(r.model, g);
  REQUIRE(res.size() == g.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < res.size(); ++i) {
    CHECK(res[i].freq_hz == g.freq_hz[i]);
    CHECK(res[i].error == r.model.AtHz(g.freq_hz[i]) - g.value[i]);
    CHECK(res[i].relative_error == std::abs(res[i].error) / std::abs(g.value[i]));
    worst = std::max(worst, res[i].relative_error);
  }
  CHECK(worst == rel);
  CHECK(FitResiduals(r.model, g, 20000.0).size() < g.size());
  std::ostringstream line;
  line << "fit order search, 8-mode hdd-pzt data (N 840, P 16, sigma 1e-3): chosen " << r.num_order
       << "/" << r.den_order << " delay " << r.delay << ", BIC " << r.criterion_value
       << ", max relative error vs ETFE " << Sci(rel) << ", linear fit condition "
       << Sci(r.linear_condition) << "; BIC per order";
  for (const OrderTrial& t : r.order_trials) line << " " << t.den_order << ":" << t.criterion;
  Record(line.str());
}

TEST_CASE("the order cap warning fires when the criterion is still improving at max_order") {
  // An order-10 plant searched only up to 6: BIC falls at every order tried.
  const FrequencyResponseData data = NoisyRandomPlantData(10, 1, 11);
  const RationalFitResult r = FitRational(data, {.max_delay = 3, .max_order = 6});
  CAPTURE(r.message);
  REQUIRE(r.success);
  CHECK(r.den_order == 6);
  CHECK(r.order_cap_reached);
  CHECK_THAT(r.order_cap_warning,
             Catch::Contains("still improving") && Catch::Contains("max_order = 6"));
  CHECK_THAT(r.message, Catch::Contains(r.order_cap_warning));
  REQUIRE(r.order_trials.size() == 6);
  for (std::size_t i = 1; i < r.order_trials.size(); ++i)
    CHECK(r.order_trials[i].criterion < r.order_trials[i - 1].criterion);
  // With room to go on, the search finds the true order and stops by the rule.
  const RationalFitResult full = FitRational(data, {.max_delay = 3});
  CAPTURE(full.message);
  CHECK(full.den_order == 10);
  CHECK(full.delay == 1);
  CHECK(!full.order_cap_reached);
  CHECK(full.order_cap_warning.empty());
  // Fixed orders search nothing: no trials, no warning.
  const RationalFitResult fixed = FitRational(data, {.num_order = 4, .den_order = 4});
  CHECK(fixed.order_trials.empty());
  CHECK(!fixed.order_cap_reached);
}

TEST_CASE(
    "the order search stops kOrderSearchPatience orders after the best on a low-order plant") {
  const FrequencyResponseData data = NoisyRandomPlantData(4, 1, 99);
  const RationalFitResult r = FitRational(data, {.max_delay = 3});
  CAPTURE(r.message);
  CHECK(r.den_order == 4);
  CHECK(r.delay == 1);
  CHECK(r.order_trials.size() == 4 + kOrderSearchPatience);
  CHECK(!r.order_cap_reached);
  CHECK_THAT(r.message, Catch::Contains("stopped after"));
  static_assert(RationalFitOptions{}.max_order == kMaxFitOrder);
}
TEST_CASE("warm starts: along the order search the cost never rises with the order") {
  // AIC's lighter penalty takes the search on the 8-mode data past the noise floor, where
  // each further order is nearly free: there the linear fit alone started LM above the
  // previous order's optimum, and order 20 ended above it (200.5 against 198.8; 23 too,
  // 197.4 against 193.5, beyond this test's max_order to keep it short).
  const FrequencyResponseData g = testing::EightModeEtfe();
  const RationalFitResult r = FitRational(g, {.max_order = 20, .criterion = OrderCriterion::kAic});
  CAPTURE(r.message);
  REQUIRE(r.order_trials.size() == 20);
  for (std::size_t i = 1; i < r.order_trials.size(); ++i) {
    CAPTURE(i + 1);
    CHECK(r.order_trials[i].cost <= r.order_trials[i - 1].cost);
  }
}
