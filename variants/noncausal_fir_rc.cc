#include "variants/noncausal_fir_rc.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/dot.h"
#include "plant/presets.h"
#include "variants/pid_notch.h"
#include "variants/presets.h"
#include "variants/registry.h"
#include "variants/structure.h"

namespace rcbench {
namespace {

[[noreturn]] void Bad(const std::string& field, double value, const std::string& range) {
  std::ostringstream os;
  os << "DesignNoncausalFirRc: " << field << " = " << value << " is outside " << range;
  throw std::invalid_argument(os.str());
}

}  // namespace

const std::vector<SpecField<NoncausalFirRcSpec>>& NoncausalFirRcSpec::SpecFields() {
  using S = NoncausalFirRcSpec;
  static const std::vector<SpecField<S>> fields = [] {
    std::vector<SpecField<S>> f{
        SpecValue<S>(&S::period_samples, Unranged("period_samples", "DesignNoncausalFirRc")),
        SpecValue<S>(&S::fir_taps, Unranged("fir_taps", "DesignNoncausalFirRc"), "L"),
        SpecValue<S>(&S::cutoff_hz,
                     {"cutoff_hz", 0, 0, true, true, true, false, " Hz", "DesignLowPassFir"},
                     nullptr, SpecRole::kLearningBand),
        SpecValue<S>(&S::window, Unranged("window", "DesignNoncausalFirRc")),
        SpecValue<S>(&S::kaiser_beta, {"kaiser_beta", 0, kMaxKaiserBeta, false, false, false, false,
                                       "", "DesignNoncausalFirRc"}),
        SpecValue<S>(&S::rc_gain,
                     {"rc_gain", 0, 2, true, true, false, false, "", "DesignNoncausalFirRc"}),
        SpecValue<S>(
            &S::c_ki_per_s,
            {"c_ki_per_s", 0, 1e6, false, false, false, false, " V/(um s)", "DesignNoncausalFirRc"},
            "Ki")};
    AddDesignHeldFields(f);
    return f;
  }();
  return fields;
}

ControllerDesign DesignNoncausalFirRc(const NoncausalFirRcSpec& s) {
  if (!(s.sample_period_s > 0.0) || !std::isfinite(s.sample_period_s))
    Bad("sample_period_s", s.sample_period_s, "(0, inf) s");
  if (s.period_samples < 2 || s.period_samples > kMaxPeriodSamples)
    Bad("period_samples", s.period_samples,
        "[2, " + std::to_string(kMaxPeriodSamples) + "] (kMaxPeriodSamples)");
  const int n = s.period_samples;
  const int taps = s.fir_taps == 0 ? 2 * n - 1 : s.fir_taps;
  if (taps < 1 || taps > 2 * n - 1 || taps % 2 == 0) {
    std::ostringstream os;
    os << "odd values in [1, 2N-1 = " << 2 * n - 1
       << "] (symmetric about lag N, no lag-0 tap; 0 = 2N-1)";
    Bad("fir_taps", s.fir_taps, os.str());
  }
  if (!(s.rc_gain > 0.0 && s.rc_gain < 2.0)) Bad("rc_gain", s.rc_gain, "(0, 2)");
  if (!(s.c_ki_per_s >= 0.0 && s.c_ki_per_s <= 1e6))
    Bad("c_ki_per_s", s.c_ki_per_s, "[0, 1e6] V/(um s)");
  // Checked even for other windows: the value is stored in the design (fuzz finding).
  if (!(s.kaiser_beta >= 0.0 && s.kaiser_beta <= kMaxKaiserBeta))
    Bad("kaiser_beta", s.kaiser_beta, "[0, 100] (kMaxKaiserBeta)");
  const double ts = s.sample_period_s;
  const std::vector<double> f = DesignLowPassFir({.taps = taps,
                                                  .cutoff_hz = s.cutoff_hz,
                                                  .sample_period_s = ts,
                                                  .window = s.window,
                                                  .kaiser_beta = s.kaiser_beta,
                                                  .unit_dc_gain = true});
  const int lo_lag = n - (taps - 1) / 2;
  ControllerDesign d;
  d.variant = kNoncausalFirRcName;
  d.structure = kParallelRcStructure;
  d.sample_period_s = ts;
  d.period_samples = n;
  d.blocks = ParallelRcBlocks{TransferFunction::Fir(f, lo_lag, ts),
                              DesignPid(0.0, s.c_ki_per_s, 0.0, ts), s.rc_gain};
  SetActuatorLimits(d, s.u_min_v, s.u_max_v);
  NoncausalFirRcSpec record = s;
  record.fir_taps = taps;
  d.spec = record;
  d.notes.push_back("H = z^-N F(z): F a " + std::to_string(taps) + "-tap zero-phase " +
                    WindowName(s.window) + " windowed sinc, nonzero lags " +
                    std::to_string(lo_lag) + ".." + std::to_string(lo_lag + taps - 1) +
                    " (no lag-0 tap).");
  d.notes.push_back(
      "C: forward-Euler integrator Ki Ts z^-1/(1 - z^-1) (eq. 19 is Ki = 1/s at "
      "10 kHz); structure parallel-rc: C_total = C + K H/(1 - H).");
  CheckBlockScale(d);
  return d;
}

namespace {

const ControllerDesign& CheckNoncausal(const ControllerDesign& d) {
  if (d.variant != kNoncausalFirRcName || d.structure != kParallelRcStructure)
    throw std::invalid_argument("NoncausalFirRcController: design is variant '" + d.variant +
                                "', structure '" + d.structure +
                                "' (expected noncausal-fir-rc, parallel-rc)");
  const TransferFunction& h = d.blocks.As<ParallelRcBlocks>("NoncausalFirRcController").h;
  if (h.den.size() != 1 || h.den[0] == 0.0 || h.num.empty())
    throw std::invalid_argument("NoncausalFirRcController: block H must be an FIR (den = [a0])");
  if (h.delay < 1) {
    std::ostringstream os;
    os << "NoncausalFirRcController: block H has delay " << h.delay
       << "; the memory loop needs every tap at lag >= 1";
    throw std::invalid_argument(os.str());
  }
  return d;
}

// H's taps num / den0 (lags delay .. delay + L - 1; the controller delays x by delay - 1).
std::vector<double> MemoryTaps(const TransferFunction& h) {
  std::vector<double> g;
  for (double c : h.num) g.push_back(c / h.den[0]);
  CheckFiniteTaps(g, "parallel-rc: block H");
  return g;
}

}  // namespace

NoncausalFirRcController::NoncausalFirRcController(ControllerDesign d, FirPrecision precision)
    : design_(CheckNoncausal(d)),
      k_(design_.blocks.As<ParallelRcBlocks>("NoncausalFirRcController").k_gain),
      c_(design_.blocks.As<ParallelRcBlocks>("NoncausalFirRcController").c),
      delay_samples_(static_cast<std::size_t>(
          design_.blocks.As<ParallelRcBlocks>("NoncausalFirRcController").h.delay - 1)),
      xdelay_(std::max<std::size_t>(delay_samples_, 1)),
      xfir_(MemoryTaps(design_.blocks.As<ParallelRcBlocks>("NoncausalFirRcController").h),
            precision),
      guard_(ActuatorLimits::FromDesign(design_)) {}

void NoncausalFirRcController::Reset() noexcept {
  c_.Reset();
  xdelay_.Reset();
  xfir_.Reset();
  guard_.Reset();
}

double NoncausalFirRcController::Step(double r, double y) noexcept {
  // The memory: s = sum over x[n-1] .. x[n-hi] pushed so far, then x[n] = e + s (or s on
  // a rejected sample, or while frozen at a limit).
  if (!guard_.Accept(r, y)) {
    MemoryStep(0.0);
    return guard_.held();
  }
  const double e = r - y;
  const bool freeze = guard_.Freeze(e);
  const double s = MemoryStep(freeze ? 0.0 : e);
  return guard_.Emit(c_.Step(freeze ? 0.0 : e) + k_ * s);
}

std::size_t NoncausalFirRcController::state_bytes() const noexcept {
  return c_.state_bytes() + (delay_samples_ ? xdelay_.state_bytes() : 0) + xfir_.state_bytes() +
         sizeof(StepGuard);
}

}  // namespace rcbench

namespace rcbench {
namespace {

ControllerDesign NoncausalFirRcOnStage(const std::string& stage) {
  ControllerDesign d = DesignNoncausalFirRc(NoncausalFirRcPresetSpec(stage));
  AddCrossStageNote(d, stage);
  return d;
}

ControllerDesign NoncausalFirRcFromRequest(const DesignRequest& r) {
  NoncausalFirRcSpec s =
      NoncausalFirRcPresetSpec(r.stage.empty() ? OwnPreset(kNoncausalFirRcName) : r.stage);
  if (r.stage.empty()) DropActuatorRange(s);
  if (r.model) s.sample_period_s = r.model->sample_period_s;
  if (r.sample_period_s) s.sample_period_s = *r.sample_period_s;
  if (r.period_samples) s.period_samples = *r.period_samples;
  if (r.fir_taps) s.fir_taps = *r.fir_taps;
  if (r.cutoff_hz) s.cutoff_hz = *r.cutoff_hz;
  if (r.window) s.window = *r.window;
  if (r.kaiser_beta) s.kaiser_beta = *r.kaiser_beta;
  return DesignNoncausalFirRc(s);
}

ControllerDesign NoncausalFirRcFromData(const MeasuredPlant& m) {
  NoncausalFirRcSpec s;
  s.period_samples = m.period_samples;
  s.sample_period_s = m.sample_period_s;
  s.cutoff_hz = DataCutoffHz(m, kDataHCutoffOfFirstMode);
  return DesignNoncausalFirRc(s);
}

// At another period N: the stage's preset spec with its full L = 2N - 1 taps.
ControllerDesign NoncausalFirRcAtPeriod(const std::string& stage, int period_samples) {
  NoncausalFirRcSpec s = NoncausalFirRcPresetSpec(stage);
  s.period_samples = period_samples;
  s.fir_taps = 0;  // 2N - 1
  return DesignNoncausalFirRc(s);
}

}  // namespace

VariantDescriptor NoncausalFirRcVariant() {
  VariantDescriptor v;
  v.name = kNoncausalFirRcName;
  v.structure = kParallelRcStructure;
  v.own_stage = kPaperNoncausalFirStage;
  v.paper = "paper 002 Sec. III and IV-D, eqs. (5)-(8), (19)";
  v.options = kOptionPeriod | kOptionFirTaps | kOptionCutoff | kOptionWindow | kOptionKaiserBeta;
  v.design_at_period = &NoncausalFirRcAtPeriod;
  v.design_from_stage = &NoncausalFirRcOnStage;
  v.design_from_request = &NoncausalFirRcFromRequest;
  v.design_from_data = &NoncausalFirRcFromData;
  v.make = [](const ControllerDesign& d, FirPrecision p) -> std::unique_ptr<Controller> {
    return std::make_unique<NoncausalFirRcController>(d, p);
  };
  v.spec = SpecSchemaOf<NoncausalFirRcSpec>();
  v.check_file = [](const DesignFileCheck& c) {
    const ControllerDesign& d = c.design();
    const int n = d.period_samples;
    // H = z^-N F, F zero-phase over L taps: H's taps are centred on lag N.
    const TransferFunction& h = d.Block("H");
    const long taps = static_cast<long>(h.num.size());
    const long twice_centre = 2L * h.delay + taps - 1;
    // An H with a denominator is no FIR: the controller refuses it, naming it.
    if (PolyTrim(h.den).size() == 1 && twice_centre != 2L * n) {
      std::string centre = std::to_string(twice_centre / 2) + (twice_centre % 2 ? ".5" : "");
      c.Fail("period_samples",
             "= " + std::to_string(n) + ", but block H's " + std::to_string(taps) +
                 " taps at lags " + std::to_string(h.delay) + ".." +
                 std::to_string(h.delay + taps - 1) + " are centred on lag " + centre +
                 ": H = z^-N F with F zero-phase, so N is H's centre lag");
    }
    c.Exact("spec", "period_samples", n, "period_samples = " + std::to_string(n));
    const std::string why = "block H has " + std::to_string(taps) + " taps";
    c.Exact("gains", "L", taps, why);
    c.Exact("spec", "fir_taps", taps, why);
    c.Copy("rc_gain", "K");
    c.PidGains("C", "", "", "Ki", "c_ki_per_s", "", "");
  };
  return v;
}

}  // namespace rcbench
