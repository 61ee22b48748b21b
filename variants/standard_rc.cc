#include "variants/standard_rc.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "core/format.h"
#include "plant/presets.h"
#include "variants/pid_notch.h"
#include "variants/presets.h"
#include "variants/registry.h"
#include "variants/structure.h"

namespace rcbench {
namespace {

constexpr double kPi = std::numbers::pi;

[[noreturn]] void Bad(const std::string& field, double value, const std::string& range) {
  std::ostringstream os;
  os << "DesignStandardRc: " << field << " = " << value << " is outside " << range;
  throw std::invalid_argument(os.str());
}

}  // namespace

const std::vector<SpecField<StandardRcSpec>>& StandardRcSpec::SpecFields() {
  using S = StandardRcSpec;
  static const std::vector<SpecField<S>> fields = [] {
    std::vector<SpecField<S>> f{
        SpecValue<S>(&S::period_samples, Unranged("period_samples", "DesignStandardRc")),
        SpecValue<S>(&S::q_cutoff_hz,
                     {"q_cutoff_hz", 0, 0, true, true, true, false, " Hz", "DesignButterworth1"},
                     nullptr, SpecRole::kLearningBand),
        SpecValue<S>(&S::m1_samples, Unranged("m1_samples", "DesignStandardRc"), "m1"),
        SpecValue<S>(&S::m2_samples, Unranged("m2_samples", "DesignStandardRc"), "m2"),
        SpecValue<S>(&S::d_ki_per_s,
                     {"d_ki_per_s", 0, kMaxDKiPerS, true, false, false, false, " V/(um s)",
                      "DesignStandardRc"},
                     "Ki")};
    for (SpecField<S>& n : NotchSpecFields<S>("DesignStandardRc")) f.push_back(std::move(n));
    AddDesignHeldFields(f);
    return f;
  }();
  return fields;
}

TransferFunction DesignButterworth1(double cutoff_hz, double ts) {
  if (!(ts > 0.0) || !std::isfinite(ts)) Bad("sample_period_s", ts, "(0, inf) s");
  if (!(cutoff_hz > 0.0 && cutoff_hz < 0.5 / ts)) {
    std::ostringstream os;
    os << "(0, " << 0.5 / ts << ") Hz";
    Bad("q_cutoff_hz", cutoff_hz, os.str());
  }
  // wc/(s + wc), s = (2/Ts)(1 - z^-1)/(1 + z^-1), wc prewarped: K = tan(pi fc Ts).
  const double k = std::tan(kPi * cutoff_hz * ts);
  const double b = k / (1.0 + k);
  return {{b, b}, {1.0, (k - 1.0) / (k + 1.0)}, 0, ts};
}

TransferFunction PrintedD16(double ts) {
  // (0.0025 z + 0.0175)/(z - 1)
  return {{0.0025, 0.0175}, {1.0, -1.0}, 0, ts};
}

TransferFunction PrintedQ17(double ts) { return {{0.1122, 0.1122}, {1.0, -0.7757}, 0, ts}; }

ControllerDesign DesignStandardRc(const StandardRcSpec& s) {
  if (!(s.sample_period_s > 0.0) || !std::isfinite(s.sample_period_s))
    Bad("sample_period_s", s.sample_period_s, "(0, inf) s");
  if (s.period_samples < 2 || s.period_samples > kMaxPeriodSamples)
    Bad("period_samples", s.period_samples,
        "[2, " + std::to_string(kMaxPeriodSamples) + "] (kMaxPeriodSamples)");
  if (s.m1_samples < 0) Bad("m1_samples", s.m1_samples, "[0, N-1]");
  if (s.m2_samples < 0) Bad("m2_samples", s.m2_samples, "[0, N-1]");
  // long long: two ints near INT_MAX must not overflow before the range check.
  if (static_cast<long long>(s.m1_samples) + s.m2_samples > s.period_samples - 1) {
    std::ostringstream os;
    os << "[0, N-1 = " << s.period_samples - 1 << "] (the memory and the P2 lead must be causal)";
    Bad("m1_samples + m2_samples", static_cast<double>(s.m1_samples) + s.m2_samples, os.str());
  }
  if (!(s.d_ki_per_s > 0.0 && s.d_ki_per_s <= kMaxDKiPerS))
    Bad("d_ki_per_s", s.d_ki_per_s, "(0, 1e6] V/(um s)");
  const double ts = s.sample_period_s;
  ControllerDesign d;
  d.variant = kStandardRcName;
  d.structure = kPlugInRcStructure;
  d.sample_period_s = ts;
  d.period_samples = s.period_samples;
  PlugInRcBlocks b{DesignButterworth1(s.q_cutoff_hz, ts),
                   TransferFunction::Delay(-s.m1_samples, ts),
                   TransferFunction::Delay(-s.m2_samples, ts),
                   DesignPid(0.0, s.d_ki_per_s, 0.0, ts), std::nullopt};
  // The notch spec is validated even when the notch is off: it is stored in the design.
  const TransferFunction notch = DesignInverseNotch(s.notch_freq_hz, s.notch_zeta, ts);
  if (s.notch) b.n = notch;
  d.blocks = std::move(b);
  SetActuatorLimits(d, s.u_min_v, s.u_max_v);
  d.spec = s;
  d.notes.push_back(
      "Q: first-order Butterworth, bilinear prewarped at the cut-off, at the "
      "design's own sample rate (the printed (17) is the same design at 5 kHz).");
  d.notes.push_back("D: forward-Euler integrator Ki Ts z^-1/(1 - z^-1).");
  CheckBlockScale(d);
  return d;
}

namespace {

const ControllerDesign& CheckStandardRc(const ControllerDesign& d) {
  if (d.variant != kStandardRcName || d.structure != kPlugInRcStructure)
    throw std::invalid_argument("StandardRcController: design is variant '" + d.variant +
                                "', structure '" + d.structure +
                                "' (expected standard-rc, plug-in-rc)");
  const int n = d.period_samples;
  const PlugInRcBlocks& b = PlugInBlocksOf(d, "StandardRcController");
  const int m1 = -b.p1.delay, m2 = -b.p2.delay;
  for (const auto& [lead, p] : {std::pair{"P1", &b.p1}, std::pair{"P2", &b.p2}}) {
    if (p->num.size() != 1 || p->den.size() != 1 || p->num[0] != p->den[0] || p->delay > 0)
      throw std::invalid_argument(std::string("StandardRcController: block ") + lead +
                                  " must be a pure lead z^m (num = den = [1], delay <= 0)");
  }
  if (n < 2 || m1 + m2 > n - 1) {
    std::ostringstream os;
    os << "StandardRcController: N = " << n << ", m1 = " << m1 << ", m2 = " << m2
       << ": need N >= 2 and m1 + m2 <= N - 1";
    throw std::invalid_argument(os.str());
  }
  return d;
}

}  // namespace

StandardRcController::StandardRcController(ControllerDesign d)
    : design_(CheckStandardRc(d)),
      memory_lag_(static_cast<std::size_t>(
          design_.period_samples + PlugInBlocksOf(design_, "StandardRcController").p1.delay)),
      lead_lag_(memory_lag_ +
                static_cast<std::size_t>(PlugInBlocksOf(design_, "StandardRcController").p2.delay)),
      q_(PlugInBlocksOf(design_, "StandardRcController").q),
      notch_(PlugInBlocksOf(design_, "StandardRcController")
                 .n.value_or(TransferFunction::Gain(1.0, design_.sample_period_s))),
      d_(PlugInBlocksOf(design_, "StandardRcController").d),
      qbuf_(memory_lag_),
      guard_(ActuatorLimits::FromDesign(design_)) {}

void StandardRcController::Reset() noexcept {
  q_.Reset();
  notch_.Reset();
  d_.Reset();
  qbuf_.Reset();
  guard_.Reset();
}

double StandardRcController::Step(double r, double y) noexcept {
  // qbuf_ holds q[n-1] (newest) .. q[n-memory_lag] (oldest): At(k) = q[n-1-k].
  const double m = qbuf_.At(memory_lag_ - 1);  // q[n - (N - m1)]
  if (!guard_.Accept(r, y)) {
    qbuf_.Push(q_.Step(m));  // the memory keeps its period phase; no error enters it
    return guard_.held();
  }
  const double e = r - y;
  const bool freeze = guard_.Freeze(e);
  const double q = q_.Step(freeze ? m : e + m);
  // P2 m[n] = m[n + m2] = q[n - (N - m1 - m2)].
  const double lead = qbuf_.At(lead_lag_ - 1);  // lead_lag_ >= 1 (m1 + m2 <= N - 1)
  qbuf_.Push(q);
  const double v = notch_.Step(e + lead);
  return guard_.Emit(d_.Step(freeze ? 0.0 : v));
}

std::size_t StandardRcController::state_bytes() const noexcept {
  return q_.state_bytes() + notch_.state_bytes() + d_.state_bytes() + qbuf_.state_bytes() +
         sizeof(StepGuard);
}

}  // namespace rcbench

namespace rcbench {
namespace {

ControllerDesign StandardRcOnStage(const std::string& stage) {
  ControllerDesign d = DesignStandardRc(StandardRcPresetSpec(stage));
  AddCrossStageNote(d, stage);
  return d;
}

ControllerDesign StandardRcFromRequest(const DesignRequest& r) {
  StandardRcSpec s = StandardRcPresetSpec(r.stage.empty() ? OwnPreset(kStandardRcName) : r.stage);
  if (r.stage.empty()) DropActuatorRange(s);
  if (r.model) s.sample_period_s = r.model->sample_period_s;
  if (r.sample_period_s) s.sample_period_s = *r.sample_period_s;
  if (r.period_samples) s.period_samples = *r.period_samples;
  if (r.cutoff_hz) s.q_cutoff_hz = *r.cutoff_hz;
  // (18)'s rule at this Q and rate: lead by Q's delay, within m1 + m2 <= N - 1. N is not
  // yet checked (DesignStandardRc refuses N < 2): max keeps N = INT_MIN from overflowing.
  s.m1_samples = s.m2_samples = std::min(QLeadSamples(s.q_cutoff_hz, s.sample_period_s),
                                         (std::max(s.period_samples, 1) - 1) / 2);
  return DesignStandardRc(s);
}

ControllerDesign StandardRcFromData(const MeasuredPlant& m) {
  StandardRcSpec s;
  s.period_samples = m.period_samples;
  s.sample_period_s = m.sample_period_s;
  s.notch_freq_hz = DataNotchHz(m);
  s.notch_zeta = DataNotchZeta(m);
  s.q_cutoff_hz = DataCutoffHz(m, kDataQCutoffOfFirstMode);
  s.m1_samples = std::min(QLeadSamples(s.q_cutoff_hz, m.sample_period_s), m.period_samples / 4);
  s.m2_samples = s.m1_samples;
  // D's loop gain Ki G(1) as paper 002's (the cross-stage presets' rule), within D's range.
  const double ki_rule = s.d_ki_per_s * DataGainScale(m, kStandardRcName);
  s.d_ki_per_s = std::min(ki_rule, kMaxDKiPerS);
  ControllerDesign d = DesignStandardRc(s);
  d.notes.push_back("D: Ki = " + FormatForMessage(StandardRcSpec{}.d_ki_per_s) +
                    " V/(um s) x 1.9 um/V / G(1) = " + FormatForMessage(ki_rule) +
                    " V/(um s), the loop gain Ki G(1) of paper 002's stage" +
                    (ki_rule > kMaxDKiPerS
                         ? "; above D's range, so " + FormatForMessage(s.d_ki_per_s)
                         : std::string()));
  return d;
}

}  // namespace

VariantDescriptor StandardRcVariant() {
  VariantDescriptor v;
  v.name = kStandardRcName;
  v.structure = kPlugInRcStructure;
  v.own_stage = kPaperNoncausalFirStage;
  v.paper = "paper 002 Sec. II and IV-C, eqs. (3), (4), (15)-(18)";
  v.options = kOptionPeriod | kOptionCutoff;
  v.design_from_stage = &StandardRcOnStage;
  v.design_from_request = &StandardRcFromRequest;
  v.design_from_data = &StandardRcFromData;
  v.make = [](const ControllerDesign& d, FirPrecision) -> std::unique_ptr<Controller> {
    return std::make_unique<StandardRcController>(d);
  };
  v.spec = SpecSchemaOf<StandardRcSpec>();
  v.check_file = [](const DesignFileCheck& c) {
    const ControllerDesign& d = c.design();
    const int n = d.period_samples;
    // The memory is read at lag N - m1: period_samples is itself the block parameter.
    c.Exact("spec", "period_samples", n, "period_samples = " + std::to_string(n));
    for (const auto& [block, gain, spec] :
         {std::tuple{"P1", "m1", "m1_samples"}, std::tuple{"P2", "m2", "m2_samples"}}) {
      const int lead = -d.Block(block).delay;
      const std::string why = std::string("block ") + block + " is z^" + std::to_string(lead) +
                              " (delay " + std::to_string(-lead) + ")";
      c.Exact("gains", gain, lead, why);
      c.Exact("spec", spec, lead, why);
    }
    c.Exact("spec", "notch", d.HasBlock("N") ? 1 : 0,
            d.HasBlock("N") ? "the design has block N" : "the design has no block N");
    c.PidGains("D", "", "", "Ki", "d_ki_per_s", "", "");
  };
  return v;
}

}  // namespace rcbench
