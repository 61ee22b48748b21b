#include "variants/pid_notch.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/format.h"
#include "plant/presets.h"
#include "variants/presets.h"
#include "variants/registry.h"
#include "variants/structure.h"

namespace rcbench {
namespace {

constexpr double kPi = std::numbers::pi;

[[noreturn]] void Bad(const std::string& where, const std::string& field, double value,
                      const std::string& range) {
  throw std::invalid_argument(where + ": " + field + " = " + FormatSignificant(value, 6) +
                              " is outside " + range);
}

void CheckTs(const std::string& where, double ts) {
  if (!(ts > 0.0) || !std::isfinite(ts)) Bad(where, "sample_period_s", ts, "(0, inf) s");
}

std::string Nyquist(double ts) { return "(0, " + FormatSignificant(0.5 / ts, 6) + ") Hz"; }

}  // namespace

TransferFunction DesignPid(double kp, double ki, double kd, double ts) {
  CheckTs("DesignPid", ts);
  if (!std::isfinite(kp)) Bad("DesignPid", "kp", kp, "finite V/um");
  if (!(ki >= 0.0 && ki <= kMaxIntegralGainPerS))
    Bad("DesignPid", "ki_per_s", ki, "[0, " + FormatShortest(kMaxIntegralGainPerS) + "] V/(um s)");
  if (!std::isfinite(kd)) Bad("DesignPid", "kd_s", kd, "finite V s/um");
  // Common denominator 1 - z^-1:
  //   Kp (1 - z^-1) + Ki Ts z^-1 + Kd/Ts (1 - z^-1)^2
  const double g = kd / ts;
  Poly num{kp + g, -kp + ki * ts - 2.0 * g, g};
  // Finite gains can still overflow here (fuzz: kd_s = 1e300 with Ts = 1e-300).
  for (double c : num)
    if (!std::isfinite(c)) {
      Bad("DesignPid", "kd_s", kd,
          "finite V s/um with |kp| + 2 |kd_s| / Ts finite (Ts = " + FormatSignificant(ts, 6) +
              " s)");
    }
  if (kp == 0.0 && ki == 0.0 && kd == 0.0) return TransferFunction::Gain(0.0, ts);
  if (ki == 0.0) {
    // No integrator: Kp + Kd/Ts (1 - z^-1), FIR.
    return {PolyTrim(Poly{kp + g, -g}), {1.0}, 0, ts};
  }
  return {PolyTrim(num), {1.0, -1.0}, 0, ts};
}

TransferFunction DesignInverseNotch(double freq_hz, double zeta, double ts) {
  CheckTs("DesignInverseNotch", ts);
  if (!(freq_hz > 0.0 && freq_hz < 0.5 / ts))
    Bad("DesignInverseNotch", "notch_freq_hz", freq_hz, Nyquist(ts));
  if (!(zeta >= 0.0 && zeta < 1.0)) Bad("DesignInverseNotch", "notch_zeta", zeta, "[0, 1)");
  const double wz = 2.0 * kPi * freq_hz;
  // Zeros: s = -zeta wz +- j wz sqrt(1 - zeta^2) -> z = e^{s Ts} (where ZOH puts the poles).
  const double r = std::exp(-zeta * wz * ts);
  const double theta = wz * std::sqrt(1.0 - zeta * zeta) * ts;
  const Poly zeros{1.0, -2.0 * r * std::cos(theta), r * r};
  // Double pole at s = -wz -> z = e^{-wz Ts}.
  const double p = std::exp(-wz * ts);
  const Poly poles{1.0, -2.0 * p, p * p};
  // Unit DC gain, as N(0) = 1.
  const double k = (1.0 - 2.0 * p + p * p) / (zeros[0] + zeros[1] + zeros[2]);
  // A notch far below the sample rate puts both pairs at z = 1 and the unit-DC scaling
  // becomes 0/0 (found by fuzzing): reject rather than return non-finite coefficients.
  if (!std::isfinite(k) || !(k > 0.0))
    Bad("DesignInverseNotch", "notch_freq_hz", freq_hz,
        "a frequency high enough above 0 for a finite unit-DC notch, " + Nyquist(ts));
  return {PolyScale(zeros, k), poles, 0, ts};
}

TransferFunction PrintedPid13(double ts) {
  // (0.01 z + 0.07)/(z - 1) = (0.01 + 0.07 z^-1)/(1 - z^-1)
  return {{0.01, 0.07}, {1.0, -1.0}, 0, ts};
}

TransferFunction PrintedNotch14(double ts) {
  return {{1.0, -1.915, 0.99}, {1.0, -1.454, 0.5283}, 0, ts};
}

const std::vector<SpecField<PidNotchSpec>>& PidNotchSpec::SpecFields() {
  using S = PidNotchSpec;
  static const std::vector<SpecField<S>> fields = [] {
    std::vector<SpecField<S>> f{SpecValue<S>(&S::kp, Unranged("kp", "DesignPid"), "Kp"),
                                SpecValue<S>(&S::ki_per_s,
                                             {"ki_per_s", 0, kMaxIntegralGainPerS, false, false,
                                              false, false, " V/(um s)", "DesignPid"},
                                             "Ki"),
                                SpecValue<S>(&S::kd_s, Unranged("kd_s", "DesignPid"), "Kd")};
    for (SpecField<S>& n : NotchSpecFields<S>("DesignPidNotch")) f.push_back(std::move(n));
    AddDesignHeldFields(f);
    return f;
  }();
  return fields;
}

ControllerDesign DesignPidNotch(const PidNotchSpec& s) {
  CheckTs("DesignPidNotch", s.sample_period_s);
  ControllerDesign d;
  d.variant = kPidNotchName;
  d.structure = kFeedbackStructure;
  d.sample_period_s = s.sample_period_s;
  d.period_samples = 0;
  TransferFunction pid = DesignPid(s.kp, s.ki_per_s, s.kd_s, s.sample_period_s);
  // The notch spec is validated even when the notch is off: it is stored in the design.
  const TransferFunction notch =
      DesignInverseNotch(s.notch_freq_hz, s.notch_zeta, s.sample_period_s);
  d.blocks = FeedbackBlocks{std::move(pid), s.notch ? std::optional(notch) : std::nullopt};
  SetActuatorLimits(d, s.u_min_v, s.u_max_v);
  d.spec = s;
  d.notes.push_back(
      "PID: forward-Euler integral Ki Ts z^-1/(1-z^-1), backward-difference derivative.");
  if (s.notch)
    d.notes.push_back(
        "N: eq. (11) with 2 zeta wz s (the paper drops wz), matched pole-zero, unit DC gain.");
  CheckBlockScale(d);
  return d;
}

namespace {

const ControllerDesign& CheckPidNotch(const ControllerDesign& d) {
  if (d.variant != kPidNotchName || d.structure != kFeedbackStructure)
    throw std::invalid_argument("PidNotchController: design is variant '" + d.variant +
                                "', structure '" + d.structure +
                                "' (expected pid-notch, feedback)");
  return d;
}

const FeedbackBlocks& PidNotchBlocks(const ControllerDesign& d) {
  return d.blocks.As<FeedbackBlocks>("PidNotchController");
}

}  // namespace

PidTerms PidTermsOf(const TransferFunction& pid) {
  auto bad = [&](const std::string& why) {
    throw std::invalid_argument(
        "pid-notch: block PID must be Kp + Ki Ts z^-1/(1 - z^-1) + Kd (1 - z^-1)/Ts (den [1, "
        "-1] with at most 3 num coefficients, or den [1] with at most 2, delay 0): " +
        why);
  };
  if (pid.delay != 0) bad("delay " + std::to_string(pid.delay));
  if (pid.den.empty() || !(pid.den[0] != 0.0)) bad("den[0] is 0");
  const double d0 = pid.den[0];
  std::vector<double> n(3, 0.0);
  if (pid.num.size() > 3) bad(std::to_string(pid.num.size()) + " num coefficients");
  for (std::size_t i = 0; i < pid.num.size(); ++i) n[i] = pid.num[i] / d0;
  PidTerms t;
  // The integral's pole exactly at 1 (a pole beside it is no integrator and has no such form).
  if (pid.den.size() == 2 && pid.den[1] / d0 == -1.0) {
    // (kp + g) + (-kp + ki Ts - 2 g) z^-1 + g z^-2 over 1 - z^-1, g = Kd / Ts.
    t.kd_over_ts = n[2];
    t.kp = n[0] - n[2];
    t.ki_ts = n[0] + n[1] + n[2];
  } else if (pid.den.size() == 1) {
    if (n[2] != 0.0) bad("3 num coefficients without the integral's den");
    t.kd_over_ts = -n[1];  // (kp + g) - g z^-1
    t.kp = n[0] + n[1];
  } else {
    bad("den of " + std::to_string(pid.den.size()) + " coefficients");
  }
  if (!std::isfinite(t.kp) || !std::isfinite(t.ki_ts) || !std::isfinite(t.kd_over_ts))
    bad("its terms overflow");
  return t;
}

PidNotchController::PidNotchController(ControllerDesign d)
    : design_(std::move(CheckPidNotch(d))),
      notch_(
          PidNotchBlocks(design_).n.value_or(TransferFunction::Gain(1.0, design_.sample_period_s))),
      pid_(PidTermsOf(PidNotchBlocks(design_).pid)),
      guard_(ActuatorLimits::FromDesign(design_)) {}

void PidNotchController::Reset() noexcept {
  notch_.Reset();
  integral_ = v_prev_ = 0.0;
  guard_.Reset();
}

double PidNotchController::Step(double r, double y) noexcept {
  if (!guard_.Accept(r, y)) return guard_.held();
  const double v = notch_.Step(r - y);
  const double u = pid_.kp * v + pid_.kd_over_ts * (v - v_prev_) + integral_;
  if (!guard_.Freeze(v)) integral_ += pid_.ki_ts * v;  // forward Euler: v[n] enters at n + 1
  v_prev_ = v;
  return guard_.Emit(u);
}

std::size_t PidNotchController::state_bytes() const noexcept {
  return notch_.state_bytes() + 2 * sizeof(double) + sizeof(StepGuard);
}

}  // namespace rcbench

namespace rcbench {
namespace {

ControllerDesign PidNotchOnStage(const std::string& stage) {
  ControllerDesign d = DesignPidNotch(PidNotchPresetSpec(stage));
  AddCrossStageNote(d, stage);
  return d;
}

ControllerDesign PidNotchFromRequest(const DesignRequest& r) {
  PidNotchSpec s = PidNotchPresetSpec(r.stage.empty() ? OwnPreset(kPidNotchName) : r.stage);
  if (r.stage.empty()) DropActuatorRange(s);
  if (r.model) s.sample_period_s = r.model->sample_period_s;
  if (r.sample_period_s) s.sample_period_s = *r.sample_period_s;
  return DesignPidNotch(s);
}

// The data rule (docs/measured.md, variants/registry.h kDataPid*): an integral controller
// (kp = kd = 0, as the paper's) whose crossover is kDataPidCrossoverOfFirstMode f1 with the
// fitted model's DC gain, lowered until its sensitivity peak on the model is within
// kDataPidMaxSensitivity. The loop is linear in Ki, so each trial scales one response.
ControllerDesign PidNotchFromData(const MeasuredPlant& m) {
  if (!m.fitted_model) throw std::invalid_argument("pid-notch's data rule needs a fitted model");
  const TransferFunction& g = *m.fitted_model;
  const double g0 = g.AtOmega(0.0).real();
  if (!(g0 > 0.0) || !std::isfinite(g0))
    throw std::invalid_argument(
        "pid-notch's data rule needs a positive, finite DC gain; the model's is " +
        FormatForMessage(g0) + " (an integral controller of positive gain would not stabilise it)");
  if (!(m.first_mode_hz > 0.0))
    throw std::invalid_argument("pid-notch's data rule needs the model's first resonance");
  PidNotchSpec s;
  s.sample_period_s = m.sample_period_s;
  s.notch_freq_hz = DataNotchHz(m);
  s.notch_zeta = DataNotchZeta(m);
  // A small DC gain (a plant in other units) can put the rule's Ki above DesignPid's range:
  // the search then starts at the range's end.
  const double ki_rule =
      2.0 * std::numbers::pi * kDataPidCrossoverOfFirstMode * m.first_mode_hz / g0;
  const double ki0 = std::min(ki_rule, kMaxIntegralGainPerS);
  // L(Ki) = Ki L1 with L1 = PID(Ki = 1) N G, on k = 1 .. M/2 (the integrator is infinite at DC).
  const TransferFunction l1 =
      Series(Series(DesignPid(0.0, 1.0, 0.0, s.sample_period_s),
                    DesignInverseNotch(s.notch_freq_hz, s.notch_zeta, s.sample_period_s)),
             g);
  const std::vector<Complex> r = UniformResponse(l1, kDataPidGridPoints);
  auto peak_s = [&](double ki) {
    double p = 0.0;
    for (std::size_t k = 1; k < r.size(); ++k) p = std::max(p, 1.0 / std::abs(1.0 + ki * r[k]));
    return p;
  };
  constexpr int kMaxSteps = 60;  // 0.8^60 = 1.5e-6 of the start
  double ki = ki0;
  int steps = 0;
  double peak = peak_s(ki);
  for (; !(peak <= kDataPidMaxSensitivity); ++steps, ki *= kDataPidGainStep, peak = peak_s(ki))
    if (steps == kMaxSteps)
      throw std::invalid_argument("pid-notch's data rule: no integral gain down to " +
                                  FormatForMessage(ki) +
                                  " V/(um s) keeps the sensitivity peak "
                                  "on the model within " +
                                  FormatForMessage(kDataPidMaxSensitivity));
  s.ki_per_s = ki;
  ControllerDesign d = DesignPidNotch(s);
  d.notes.push_back(
      "data rule: Ki = 2 pi " + FormatShortest(kDataPidCrossoverOfFirstMode) + " f1 / G(1) = " +
      FormatSignificant(ki_rule, 6) + " V/(um s) (f1 = " + FormatSignificant(m.first_mode_hz, 6) +
      " Hz, G(1) = " + FormatSignificant(g0, 6) + ")" +
      (ki_rule > ki0 ? ", capped at DesignPid's largest Ki " + FormatShortest(kMaxIntegralGainPerS)
                     : std::string()) +
      ", lowered " + std::to_string(steps) + " times by " + FormatShortest(kDataPidGainStep) +
      " to " + FormatSignificant(ki, 6) + ": peak |S| on the model " + FormatSignificant(peak, 4) +
      " <= " + FormatShortest(kDataPidMaxSensitivity));
  return d;
}

}  // namespace

VariantDescriptor PidNotchVariant() {
  VariantDescriptor v;
  v.name = kPidNotchName;
  v.structure = kFeedbackStructure;
  v.own_stage = kPaperNoncausalFirStage;
  v.paper = "paper 002 Sec. IV-B, eqs. (10)-(14)";
  v.design_from_stage = &PidNotchOnStage;
  v.design_from_request = &PidNotchFromRequest;
  v.design_from_data = &PidNotchFromData;
  v.make = [](const ControllerDesign& d, FirPrecision) -> std::unique_ptr<Controller> {
    return std::make_unique<PidNotchController>(d);
  };
  v.spec = SpecSchemaOf<PidNotchSpec>();
  v.check_file = [](const DesignFileCheck& c) {
    const ControllerDesign& d = c.design();
    if (d.period_samples != 0)
      c.Fail("period_samples", "= " + std::to_string(d.period_samples) +
                                   ", but a pid-notch design has no period memory: allowed 0 "
                                   "(what it is designed with)");
    c.Exact("spec", "notch", d.HasBlock("N") ? 1 : 0,
            d.HasBlock("N") ? "the design has block N" : "the design has no block N");
    c.PidGains("PID", "Kp", "kp", "Ki", "ki_per_s", "Kd", "kd_s");
  };
  return v;
}

}  // namespace rcbench
