// Controllers under faults, end to end (issue 8): every variant, built from its paper
// preset, runs in closed loop on its paper stage with the fault decorators of
// plant/fault_decorators.h and with actuator saturation, and must
//  (a) never let a NaN/Inf measurement reach its output or memory: the command stays
//      finite, is held during the dropout, the fault counter counts each rejected sample,
//      and the tracking error returns to its fault-free steady state afterwards;
//  (b) after a saturation episode, return to its steady-state error within the number of
//      periods its slowest closed-loop mode predicts (anti-windup of the RC memory).
// Every variant on both stages (variants/presets.h, cross-stage presets included).
// Self-contained: its own loop y = p.Output(); u = c.Step(r, y); p.Step(u).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "plant/decorators.h"
#include "plant/fault_decorators.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "variants/controller.h"
#include "variants/presets.h"
#include "verify/closed_loop.h"
#include "verify/loop.h"
#include "verify/reference.h"

namespace rcbench {
namespace {

struct Case {
  std::string variant, preset;
  int period_samples;   // the stage's reference period
  double amplitude_um;  // reference amplitude
  bool triangle;        // triangle (paper 000's Table I) or sine
};

std::vector<Case> AllCases() {
  std::vector<Case> out;
  // Every variant on every stage, tracking the stage's first reference.
  for (const std::string& v : VariantNames())
    for (const std::string& p : ControllerPresetNames(v)) {
      const ReferenceSpec r = ParseReference(PaperReferences(p).front());
      out.push_back({v, p, PresetPeriodSamples(p), r.amplitude_um, r.kind == "triangle"});
    }
  return out;
}

double Reference(const Case& c, long n) {
  const double phase = static_cast<double>(n % c.period_samples) / c.period_samples;
  if (c.triangle) return c.amplitude_um * (1.0 - 4.0 * std::abs(phase - 0.5));
  return c.amplitude_um * std::sin(2 * std::numbers::pi * phase);
}

struct Trace {
  std::vector<double> period_rms_um;  // RMS of e = r - y (true y) in each period
  std::vector<double> u_v;
  long non_finite_commands = 0;
  long faults = 0;
  double max_abs_u_v = 0.0;
};

// Closed loop for `periods` periods. `measured` is the plant as the controller sees it
// (possibly decorated); `truth` is the undecorated stage inside it, for the error.
// `disturbance_um(n)` is added to the measurement (a sensor-side push).
template <class Disturbance>
Trace Run(const Case& c, Controller& ctl, Plant& measured, const Plant& truth, int periods,
          Disturbance disturbance_um) {
  Trace t;
  const long total = static_cast<long>(periods) * c.period_samples;
  t.u_v.reserve(total);
  double sum2 = 0.0;
  for (long n = 0; n < total; ++n) {
    const double r = Reference(c, n);
    const double e_true = r - truth.Output();
    const double u = ctl.Step(r, measured.Output() + disturbance_um(n));
    if (!std::isfinite(u)) ++t.non_finite_commands;
    t.max_abs_u_v = std::max(t.max_abs_u_v, std::abs(u));
    t.u_v.push_back(u);
    measured.Step(u);
    sum2 += e_true * e_true;
    if ((n + 1) % c.period_samples == 0) {
      t.period_rms_um.push_back(std::sqrt(sum2 / c.period_samples));
      sum2 = 0.0;
    }
  }
  t.faults = ctl.fault_count();
  return t;
}

auto NoDisturbance() {
  return [](long) { return 0.0; };
}

// Periods after `from` until the period RMS is back within the band of the reference run.
int PeriodsToRecover(const Trace& faulty, const Trace& nominal, int from, double rel,
                     double abs_um) {
  for (int k = from; k < static_cast<int>(faulty.period_rms_um.size()); ++k) {
    bool settled = true;
    for (int j = k; j < static_cast<int>(faulty.period_rms_um.size()); ++j)
      settled =
          settled && faulty.period_rms_um[j] <= nominal.period_rms_um[j] * (1.0 + rel) + abs_um;
    if (settled) return k - from;
  }
  return 1 << 20;
}

std::unique_ptr<ModalPlant> Stage(const Case& c) {
  return std::make_unique<ModalPlant>(GetPlantPreset(c.preset).spec);
}

// Recovery band: back within 5 % of the fault-free run's error in the same period, plus
// 1 nm for round-off-level differences once both have converged.
constexpr double kRecoverRel = 0.05;
constexpr double kRecoverAbsUm = 1e-3;

// Slowest decay of the linear closed loop: the largest |eigenvalue| of its state matrix
// (verify/closed_loop.h), leaving out the structurally hidden modes at z = 1 (parallel-rc,
// verify/loop.h), which no fault excites. Cached per design.
double SlowestModeRadius(const Case& c) {
  static std::map<std::string, double> cache;
  const std::string key = c.variant + "/" + c.preset;
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  const ControllerDesign d = DesignFromPreset(c.variant, c.preset);
  const LoopModel loop = BuildLoop(d, PlantModelFromSpec(GetPlantPreset(c.preset).spec));
  const ClosedLoopSpectrum s = ClosedLoopEigen(loop, /*keep_eigenvalues=*/true);
  std::vector<std::complex<double>> ev = s.eigenvalues;
  int hidden = loop.hidden_modes_at_one;
  double radius = 0.0;
  constexpr double kAtOne = 1e-6;  // hidden modes sit at z = 1 to eigenvalue accuracy
  for (const auto& l : ev) {
    if (hidden > 0 && std::abs(l - 1.0) < kAtOne) {
      --hidden;
      continue;
    }
    radius = std::max(radius, std::abs(l));
  }
  return cache[key] = radius;
}

// Periods after a fault until the excess error (faulty minus fault-free run, a free
// response of the same linear loop once the fault is over) has decayed from e0_um to the
// band's 1 nm, if it decays like rho^n at the slowest mode's rate; plus
// kTransientPeriods for the transient before that rate dominates (non-normal loop, the
// band's relative part). A bound from the loop's own dynamics, not from a measurement.
constexpr int kTransientPeriods = 4;
int PredictedRecoveryPeriods(const Case& c, double e0_um) {
  const double rho = SlowestModeRadius(c);
  const double decay_per_period = -c.period_samples * std::log(rho);
  const double needed = std::log(std::max(e0_um, kRecoverAbsUm) / kRecoverAbsUm);
  return static_cast<int>(std::ceil(needed / decay_per_period)) + kTransientPeriods;
}

// Periods until `faulty` is back in the band of `nominal` after period `from`, printed
// with its prediction and checked against it.
void CheckRecovery(const std::string& label, const Case& c, const Trace& faulty,
                   const Trace& nominal, int from) {
  const int periods = PeriodsToRecover(faulty, nominal, from, kRecoverRel, kRecoverAbsUm);
  const double e0 = faulty.period_rms_um[from];
  const int predicted = PredictedRecoveryPeriods(c, e0);
  std::printf(
      "%-24s %-18s %-20s recovers in %d periods, predicted <= %d (e_rms after %.4g um, "
      "nominal %.4g um)\n",
      label.c_str(), c.variant.c_str(), c.preset.c_str(), periods, predicted, e0,
      nominal.period_rms_um[from]);
  CHECK(periods <= predicted);
}

// Periods to simulate after the fault: the prediction for an excess as large as twice the
// reference amplitude (far above any post-fault error measured here), plus settling time.
int HorizonPeriods(const Case& c) { return PredictedRecoveryPeriods(c, 2.0 * c.amplitude_um) + 5; }

TEST_CASE("faults: a NaN or Inf dropout never reaches the command, error recovers",
          "[verify][faults]") {
  constexpr int kFaultPeriod = 30;
  for (const Case& c : AllCases()) {
    const int kPeriods = kFaultPeriod + 1 + HorizonPeriods(c);
    for (const DropoutKind kind : {DropoutKind::kNaN, DropoutKind::kInf}) {
      CAPTURE(c.variant, c.preset, static_cast<int>(kind));
      const ControllerDesign d = DesignFromPreset(c.variant, c.preset);
      auto ctl = MakeController(d);
      auto ref_plant = Stage(c);
      const Trace nominal = Run(c, *ctl, *ref_plant, *ref_plant, kPeriods, NoDisturbance());
      ctl->Reset();
      REQUIRE(ctl->fault_count() == 0);
      // 20 % of a period lost, starting a quarter into period kFaultPeriod.
      const long start = static_cast<long>(kFaultPeriod) * c.period_samples + c.period_samples / 4;
      const long length = c.period_samples / 5;
      auto stage = Stage(c);
      const ModalPlant* truth = stage.get();
      DropoutPlant plant(std::move(stage),
                         {.kind = kind, .window_start_sample = start, .window_samples = length});
      const Trace faulty = Run(c, *ctl, plant, *truth, kPeriods, NoDisturbance());
      CHECK(faulty.non_finite_commands == 0);
      CHECK(faulty.faults == length);  // one count per rejected sample
      // The last good command is held through the dropout.
      bool held = true;
      for (long n = start; n < start + length; ++n)
        held = held && faulty.u_v[n] == faulty.u_v[start - 1];
      CHECK(held);
      // Before the fault both runs are the same loop, sample for sample.
      CHECK(faulty.u_v[start - 1] == nominal.u_v[start - 1]);
      CheckRecovery(std::string("dropout ") + (kind == DropoutKind::kNaN ? "NaN" : "Inf"), c,
                    faulty, nominal, kFaultPeriod + 1);
    }
  }
}

TEST_CASE("faults: saturation episode, anti-windup recovery", "[verify][faults]") {
  constexpr int kPushPeriod = 30;
  for (const Case& c : AllCases()) {
    CAPTURE(c.variant, c.preset);
    const int kPeriods = kPushPeriod + 1 + HorizonPeriods(c);
    ControllerDesign d = DesignFromPreset(c.variant, c.preset);
    // Limits 1.5x the steady-state peak command: the converged loop never clips.
    auto probe = MakeController(d);
    auto probe_plant = Stage(c);
    const Trace free_run = Run(c, *probe, *probe_plant, *probe_plant, kPeriods, NoDisturbance());
    double peak = 0.0;
    for (long n = static_cast<long>(kPushPeriod - 5) * c.period_samples;
         n < kPushPeriod * c.period_samples; ++n)
      peak = std::max(peak, std::abs(free_run.u_v[n]));
    const double limit_v = 1.5 * peak;
    d.limits = {-limit_v, limit_v};
    auto ctl = MakeController(d);
    const SaturationSpec sat{-limit_v, limit_v};
    auto nom_plant = WithSaturation(Stage(c), sat);
    const Trace nominal = Run(c, *ctl, *nom_plant, static_cast<PlantDecorator&>(*nom_plant).inner(),
                              kPeriods, NoDisturbance());
    ctl->Reset();
    // The push: the sensor reads 3 amplitudes too high for one period (a knock on the
    // stage or a sensor glitch), which drives the command into its limit.
    const long push_start = static_cast<long>(kPushPeriod) * c.period_samples;
    const long push_end = push_start + c.period_samples;
    const double push_um = 3.0 * c.amplitude_um;
    auto stage = Stage(c);
    const ModalPlant* truth = stage.get();
    SaturatedPlant plant(std::move(stage), sat);
    const Trace pushed = Run(c, *ctl, plant, *truth, kPeriods, [&](long n) {
      return n >= push_start && n < push_end ? push_um : 0.0;
    });
    CHECK(pushed.non_finite_commands == 0);
    CHECK(plant.saturated_samples() == 0);  // the controller clips itself first
    CHECK(pushed.max_abs_u_v <= limit_v);
    // The push must drive the command into its limit, or this tests no anti-windup.
    long at_limit = 0;
    for (long n = push_start; n < push_end + c.period_samples; ++n)
      at_limit += std::abs(pushed.u_v[n]) == limit_v;
    CAPTURE(at_limit);
    CHECK(at_limit > 0);
    CheckRecovery("saturation, limit " + std::to_string(limit_v).substr(0, 5) + " V", c, pushed,
                  nominal, kPushPeriod + 1);
  }
}

// Random NaN bursts (about 1 % of samples, bursts of 5) on a stage with up to 10 % of Ts
// of sensor and actuator jitter. Commands stay finite and every dropped sample is one
// fault, for every variant, and the error stays bounded. (Before the fig2-rc run-time
// advanced its windows during a fault, zpetc-rc and fir-inverse-rc failed this bound with
// 2.5 and 2.9 um RMS against 0.5 um: each burst shifted the memory against the period.)
struct BurstRun {
  Trace nominal, faulty;
  long dropped = 0;
};

BurstRun RunBursts(const Case& c) {
  constexpr int kPeriods = 60;
  BurstRun out;
  auto ctl = MakeController(DesignFromPreset(c.variant, c.preset));
  auto ref_plant = Stage(c);
  out.nominal = Run(c, *ctl, *ref_plant, *ref_plant, kPeriods, NoDisturbance());
  ctl->Reset();
  auto stage = Stage(c);
  const ModalPlant* truth = stage.get();
  // Jitter on the stage's own instants, dropout outermost (a lost sample is lost whole).
  const double jitter_s = 0.1 * GetPlantPreset(c.preset).spec.sample_period_s;  // 10 % of Ts
  auto jittered = WithJitter(std::move(stage),
                             {.sensor_max_s = jitter_s, .actuator_max_s = jitter_s, .seed = 19});
  DropoutPlant plant(
      std::move(jittered),
      {.kind = DropoutKind::kNaN, .burst_probability = 0.002, .burst_samples = 5, .seed = 17});
  out.faulty = Run(c, *ctl, plant, *truth, kPeriods, NoDisturbance());
  out.dropped = plant.dropped_samples();
  std::printf(
      "bursts+jitter %-18s %ld samples dropped, last-period e_rms %.4g um (fault-free %.4g um)\n",
      c.variant.c_str(), out.dropped, out.faulty.period_rms_um.back(),
      out.nominal.period_rms_um.back());
  return out;
}

TEST_CASE("faults: random dropout bursts with jitter: finite commands, every fault counted",
          "[verify][faults]") {
  for (const Case& c : AllCases()) {
    CAPTURE(c.variant, c.preset);
    const BurstRun r = RunBursts(c);
    CHECK(r.faulty.non_finite_commands == 0);
    CHECK(r.dropped > 0);
    CHECK(r.faulty.faults == r.dropped);
  }
}

TEST_CASE("faults: random dropout bursts with jitter: error stays bounded", "[verify][faults]") {
  for (const Case& c : AllCases()) {
    CAPTURE(c.variant, c.preset);
    const BurstRun r = RunBursts(c);
    // Bounded, not converged: dropouts keep arriving. The faults may add at most a tenth
    // of the reference amplitude to the fault-free error (far below divergence; on the
    // cross-stage presets pid-notch's fault-free error alone is 18 % of it).
    CHECK(r.faulty.period_rms_um.back() < r.nominal.period_rms_um.back() + 0.1 * c.amplitude_um);
  }
}

}  // namespace
}  // namespace rcbench
