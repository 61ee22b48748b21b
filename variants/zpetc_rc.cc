#include "variants/zpetc_rc.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/dot.h"
#include "core/filters.h"
#include "core/format.h"
#include "plant/presets.h"
#include "variants/inverse_presets.h"
#include "variants/registry.h"
#include "variants/structure.h"

namespace rcbench {

namespace {

std::string ZeroList(const std::vector<Complex>& zs) {
  std::string s;
  for (size_t i = 0; i < zs.size(); ++i)
    s += (i ? ", " : "") + FormatSignificant(zs[i].real(), 6) + (zs[i].imag() < 0 ? "" : "+") +
         FormatSignificant(zs[i].imag(), 6) + "j (|z| " + FormatSignificant(std::abs(zs[i]), 6) +
         ")";
  return s;
}

// Taps of an FIR block g = z^-delay num / den0, lag 0 first. Throws unless den is a constant.
std::vector<double> FirTaps(const TransferFunction& g, const char* name) {
  g.Validate();
  if (PolyTrim(g.den).size() != 1)
    throw std::invalid_argument(std::string("fig2-rc: block ") + name + " must be an FIR");
  if (g.delay < 0)
    throw std::invalid_argument(std::string("fig2-rc: block ") + name + " has a lead (delay " +
                                std::to_string(g.delay) + "), allowed delay >= 0");
  std::vector<double> taps = PolyShift(PolyScale(g.num, 1.0 / g.den[0]), g.delay);
  CheckFiniteTaps(taps, std::string("fig2-rc: block ") + name);
  return taps;
}

std::vector<double> Reversed(std::vector<double> v) {
  std::reverse(v.begin(), v.end());
  return v;
}

// H2 = c z^-D: returns {c, D}. Throws unless one nonzero coefficient and D >= 1.
std::pair<double, int> PureDelay(const TransferFunction& g) {
  const std::vector<double> taps = FirTaps(g, "H2");
  int lag = -1;
  for (size_t k = 0; k < taps.size(); ++k) {
    if (taps[k] == 0.0) continue;
    if (lag >= 0) throw std::invalid_argument("fig2-rc: H2 must be a gain times a pure delay");
    lag = static_cast<int>(k);
  }
  if (lag < 1)
    throw std::invalid_argument("fig2-rc: H2 must be c z^-D with D >= 1 (got D = " +
                                std::to_string(lag) + "); D = 0 is an algebraic loop");
  return {taps[static_cast<size_t>(lag)], lag};
}

SosDesign DenominatorSos(const TransferFunction& h3) {
  const Poly den = PolyTrim(h3.den);
  if (den.size() == 1) return SosDesign{};
  TransferFunction inv{{1.0}, den, 0, h3.sample_period_s};
  return SosFromTransferFunction(inv);
}

}  // namespace

ZpetcFactors FactorForZpetc(const TransferFunction& model_in, double radius) {
  if (!(radius > 0.0 && radius <= 1.0))
    throw std::invalid_argument("zpetc-rc: unacceptable_radius = " + FormatForMessage(radius) +
                                ", allowed (0, 1]");
  model_in.Validate();
  // Throws when a ratio to den[0] overflows (fuzz: den = {5e-324, 1e300}).
  const TransferFunction model = model_in.Normalized();
  ZpetcFactors f;
  size_t lead = 0;
  while (lead < model.num.size() && model.num[lead] == 0.0) ++lead;
  if (lead == model.num.size())
    throw std::invalid_argument("zpetc-rc: the model numerator is zero");
  // In 64 bits: a model delay near INT_MAX overflowed d (fuzz finding).
  const long long d = static_cast<long long>(model.delay) + static_cast<long long>(lead);
  constexpr long long kMaxDeadTime = kMaxPeriodSamples;  // d < N <= kMaxPeriodSamples
  if (d < 0 || d > kMaxDeadTime)
    throw std::invalid_argument("zpetc-rc: model dead time d = " + std::to_string(d) +
                                ", allowed 0 <= d <= " + std::to_string(kMaxDeadTime) +
                                " (a causal model, d < N <= kMaxPeriodSamples)");
  f.d = static_cast<int>(d);
  const Poly b = PolyTrim(std::span<const double>(model.num).subspan(lead));
  f.a = PolyTrim(model.den);
  // The zeros are sought by an eigenvalue solve and the acceptable ones run as H3's
  // second-order sections: bounded like every SOS block (core/filters.h).
  if (b.size() > kMaxSosOrder + 1)
    throw std::invalid_argument(
        "zpetc-rc: model numerator of degree " + std::to_string(b.size() - 1) +
        " (after its leading zeros), allowed <= " + std::to_string(kMaxSosOrder) +
        " (kMaxSosOrder)");
  // The denominator's radius is sought by an eigenvalue solve too (O(n^3): a 3000-coefficient
  // model took minutes), and the companion roots are trusted to this order (core/polynomial).
  if (f.a.size() > kMaxSosOrder + 1)
    throw std::invalid_argument("zpetc-rc: model denominator of degree " +
                                std::to_string(f.a.size() - 1) +
                                ", allowed <= " + std::to_string(kMaxSosOrder) + " (kMaxSosOrder)");
  for (const Complex& z : Roots(b))
    (std::abs(z) >= radius ? f.unacceptable_zeros : f.acceptable_zeros).push_back(z);
  f.s = static_cast<int>(f.unacceptable_zeros.size());
  f.b_u = PolyFromRoots(f.unacceptable_zeros);
  f.b_a = PolyScale(PolyFromRoots(f.acceptable_zeros), b[0]);
  f.b_u_reversed = Reversed(f.b_u);
  f.b_u_dc = 0.0;
  for (double c : f.b_u) f.b_u_dc += c;
  // A zero at z = 1 would make the zero-phase product vanish at DC.
  constexpr double kMinDcGain = 1e-9;       // far below any real B_u(1) (>= (1 + r)^s near -1)
  if (!(std::abs(f.b_u_dc) >= kMinDcGain))  // also NaN from non-finite roots
    throw std::invalid_argument("zpetc-rc: B_u(1) = " + FormatForMessage(f.b_u_dc) +
                                " (a zero at z = 1), allowed |B_u(1)| > 1e-9");
  return f;
}

TransferFunction ZpetcInverse(const ZpetcFactors& f, double ts) {
  const Poly num = PolyScale(PolyMul(f.a, f.b_u_reversed), 1.0 / (f.b_u_dc * f.b_u_dc));
  return {num, f.b_a, 0, ts};
}

const std::vector<SpecField<ZpetcRcRecord>>& ZpetcRcRecord::SpecFields() {
  using S = ZpetcRcRecord;
  static const std::vector<SpecField<S>> fields = [] {
    std::vector<SpecField<S>> f = H1SpecFields<S>("DesignZpetcRc");
    f.insert(f.end(),
             {SpecValue<S>(&S::unacceptable_radius, {"unacceptable_radius", 0, 1, true, false,
                                                     false, false, "", "FactorForZpetc"}),
              SpecValue<S>(&S::d, {"d", 0, kMaxPeriodSamples, false, false, false, true, " samples",
                                   "FactorForZpetc"}),
              SpecValue<S>(&S::s, {"s", 0, static_cast<double>(kMaxSosOrder), false, false, false,
                                   true, " zeros", "FactorForZpetc"}),
              SpecValue<S>(&S::h1_taps, Unranged("h1_taps", "DesignZpetcRc")),
              SpecValue<S>(&S::b_u_dc, Unranged("b_u_dc", "FactorForZpetc")),
              SpecValue<S>(&S::snr_db, Unranged("snr_db", "IdentifyStage"))});
    AddDesignHeldFields(f);
    return f;
  }();
  return fields;
}

ControllerDesign DesignZpetcRc(const ZpetcRcSpec& spec, const TransferFunction& model) {
  const double ts = model.sample_period_s;
  // First, so that a bad period is not reported as a cutoff outside (0, -5000).
  if (!(ts > 0.0 && std::isfinite(ts)))
    throw std::invalid_argument("zpetc-rc: model sample_period_s = " + FormatForMessage(ts) +
                                ", allowed finite > 0");
  const double nyquist_hz = 0.5 / ts;
  if (!(spec.h1_cutoff_hz > 0.0 && spec.h1_cutoff_hz < nyquist_hz))
    throw std::invalid_argument("zpetc-rc: h1_cutoff_hz = " + FormatForMessage(spec.h1_cutoff_hz) +
                                ", allowed (0, " + FormatForMessage(nyquist_hz) + ")");
  // Checked even for other windows: the value is stored in the design.
  if (!(spec.h1_kaiser_beta >= 0.0 && spec.h1_kaiser_beta <= kMaxKaiserBeta))
    throw std::invalid_argument(
        "zpetc-rc: h1_kaiser_beta = " + FormatForMessage(spec.h1_kaiser_beta) +
        ", allowed [0, 100] (kMaxKaiserBeta)");
  if (!(spec.u_min_v < spec.u_max_v))
    throw std::invalid_argument(
        "zpetc-rc: actuator limits u_min_v = " + FormatForMessage(spec.u_min_v) +
        ", u_max_v = " + FormatForMessage(spec.u_max_v) + ", allowed u_min_v < u_max_v");
  const int n = spec.period_samples;
  // Bounds 2 (N - d - s) + 1 (H1's taps) in int (fuzz: N = INT_MAX overflowed it).
  if (n > kMaxPeriodSamples)
    throw std::invalid_argument("zpetc-rc: period_samples = " + std::to_string(n) +
                                ", allowed d + s < N <= " + std::to_string(kMaxPeriodSamples) +
                                " (kMaxPeriodSamples)");
  const ZpetcFactors f = FactorForZpetc(model, spec.unacceptable_radius);
  const int lead = f.d + f.s;
  if (n <= lead)
    throw std::invalid_argument("zpetc-rc: period N = " + std::to_string(n) +
                                " must exceed d + s = " + std::to_string(f.d) + " + " +
                                std::to_string(f.s) + " = " + std::to_string(lead) +
                                " (allowed N > d + s)");
  if (lead < 1)
    throw std::invalid_argument("zpetc-rc: d + s = 0 (d = " + std::to_string(f.d) +
                                ", s = " + std::to_string(f.s) +
                                "): H2 = z^0 would close an algebraic loop; allowed d + s >= 1");

  // A finite model can still have an inverse beyond double range (zeros or coefficients
  // spanning ~1e300): reject it rather than return non-finite taps.
  const TransferFunction h3 = ZpetcInverse(f, ts);
  for (const Poly* p : {&h3.num, &h3.den})
    for (double c : *p)
      if (!std::isfinite(c))
        throw std::invalid_argument(
            "zpetc-rc: the model's ZPETC inverse A B_u_reversed / (B_a B_u(1)^2) has a "
            "non-finite coefficient, allowed: a model whose inverse is finite");
  // Rounding can put the poles of H3 (the roots of B_a, recomputed) on the unit circle
  // although every acceptable zero lies inside the radius (fuzz: a subnormal numerator,
  // B_a = b0 x monic rounded to multiples of 5e-324). The controller would reject it.
  if (PolyTrim(h3.den).size() > 1 && !(SpectralRadius(h3.den) < 1.0))
    throw std::invalid_argument("zpetc-rc: H3's poles (roots of B_a) have radius " +
                                FormatForMessage(SpectralRadius(h3.den)) +
                                " after rounding, allowed < 1 (unacceptable_radius = " +
                                FormatForMessage(spec.unacceptable_radius) + ")");
  // The controller runs H3 over den[0] (its numerator taps, or the SOS gain 1/den[0]):
  // that quotient can overflow although num and den are finite (fuzz: H3 tap -inf).
  try {
    (void)h3.Normalized();
  } catch (const std::invalid_argument& err) {
    throw std::invalid_argument(std::string("zpetc-rc: the model's ZPETC inverse H3: ") +
                                err.what());
  }

  ControllerDesign d;
  d.variant = kZpetcRcName;
  d.structure = kFig2RcStructure;
  d.sample_period_s = ts;
  d.period_samples = n;
  d.limits = {spec.u_min_v, spec.u_max_v};
  const int h1_taps = 2 * (n - lead) + 1;
  ZpetcRcRecord record;
  static_cast<ZpetcRcSpec&>(record) = spec;
  record.d = f.d;
  record.s = f.s;
  record.h1_taps = h1_taps;
  record.b_u_dc = f.b_u_dc;
  d.spec = record;
  std::vector<double> h1 = DesignLowPassFir({.taps = h1_taps,
                                             .cutoff_hz = spec.h1_cutoff_hz,
                                             .sample_period_s = ts,
                                             .window = spec.h1_window,
                                             .kaiser_beta = spec.h1_kaiser_beta,
                                             .unit_dc_gain = true});
  // Condition (3), ||H1||inf < 1, by construction: the windowed sinc's pass-band ripple
  // rises above its unit DC gain (docs/inverse-rc.md).
  const double h1_scale = ScaleToPeakGainAtMostOne(h1);
  d.notes.push_back("H1 scaled by " + FormatForMessage(h1_scale) +
                    " so that its peak gain is at most 1 (condition (3) by construction); "
                    "DC gain " +
                    FormatForMessage(std::accumulate(h1.begin(), h1.end(), 0.0)));
  d.blocks = Fig2RcBlocks{TransferFunction::Fir(h1, 0, ts), TransferFunction::Delay(lead, ts), h3};
  d.notes.push_back("model dead time d = " + std::to_string(f.d) +
                    ", unacceptable zeros s = " + std::to_string(f.s) +
                    " (|z| >= " + FormatForMessage(spec.unacceptable_radius) + ")");
  if (const double model_radius = SpectralRadius(f.a); model_radius >= 1.0)
    d.notes.push_back("warning: the model is unstable (pole radius " +
                      FormatForMessage(model_radius) +
                      "); its poles become zeros of H3, check condition (2) on the real plant");
  d.notes.push_back("unacceptable zeros: " + ZeroList(f.unacceptable_zeros));
  d.notes.push_back("acceptable zeros (poles of H3): " + ZeroList(f.acceptable_zeros));
  d.notes.push_back("H3 = A B_u_reversed / (B_a B_u(1)^2): FIR numerator, 1/B_a as SOS; H1 " +
                    std::to_string(h1_taps) + " taps (" + WindowName(spec.h1_window) +
                    "-windowed sinc), group delay N - d - s = " + std::to_string(n - lead));
  CheckBlockScale(d);
  return d;
}

namespace {

// H3's numerator taps over den = 1; a constant den[0] is folded in here, otherwise the
// SOS of 1/den carries 1/den[0] as its gain.
const Fig2RcBlocks& Fig2Blocks(const ControllerDesign& d) {
  return d.blocks.As<Fig2RcBlocks>("Fig2RcController");
}

std::vector<double> H3NumeratorTaps(const ControllerDesign& d) {
  const TransferFunction& h3 = Fig2Blocks(d).h3;
  std::vector<double> taps =
      FirTaps(TransferFunction{h3.num, {1.0}, h3.delay, d.sample_period_s}, "H3");
  if (PolyTrim(h3.den).size() == 1)
    for (double& c : taps) c /= h3.den.at(0);
  CheckFiniteTaps(taps, "fig2-rc: block H3");
  return taps;
}

// H1 and H3 run every sample: their tap copies share one AlignedFir budget, split in
// proportion to their taps (two 501-tap filters with eight copies each would not stay in
// L1 together).
std::size_t SharedPhaseCopies(const ControllerDesign& d, std::size_t taps) {
  const std::size_t total = FirTaps(Fig2Blocks(d).h1, "H1").size() + H3NumeratorTaps(d).size();
  return AlignedFir::AutoPhaseCopies(taps, AlignedFir::kPhaseCopyBudgetBytes * taps / total);
}

}  // namespace

Fig2RcController::Fig2RcController(ControllerDesign design, FirPrecision precision)
    : design_(std::move(design)),
      h3_has_den_(PolyTrim(Fig2Blocks(design_).h3.den).size() > 1),
      h3_den_(DenominatorSos(Fig2Blocks(design_).h3)),
      guard_(ActuatorLimits::FromDesign(design_)),
      h1_(FirTaps(Fig2Blocks(design_).h1, "H1"), precision,
          SharedPhaseCopies(design_, FirTaps(Fig2Blocks(design_).h1, "H1").size())),
      h3_num_(H3NumeratorTaps(design_), precision,
              SharedPhaseCopies(design_, H3NumeratorTaps(design_).size())),
      u_past_(1) {
  if (design_.structure != kFig2RcStructure)
    throw std::invalid_argument("Fig2RcController: structure '" + design_.structure +
                                "', allowed 'fig2-rc'");
  if (h3_has_den_) {
    const Poly& den = Fig2Blocks(design_).h3.den;
    if (SpectralRadius(den) >= 1.0)
      throw std::invalid_argument("fig2-rc: H3 is unstable (pole radius " +
                                  FormatForMessage(SpectralRadius(den)) + "), allowed < 1");
  }
  fused_h3_h1_ = !h3_has_den_ && MemoryFir::FusesSeries(h3_num_, h1_);
  const auto [gain, lag] = PureDelay(Fig2Blocks(design_).h2);
  h2_gain_ = gain;
  h2_delay_ = static_cast<std::size_t>(lag);
  u_past_ = MirroredWindow(h2_delay_);
  // SosFilter keeps two states per section plus a two-sample (mirrored) delay window.
  if (h3_has_den_)
    sos_state_bytes_ =
        (2 * DenominatorSos(Fig2Blocks(design_).h3).sections.size() + 2) * sizeof(double);
}

void Fig2RcController::Reset() noexcept {
  h1_.Reset();
  h3_num_.Reset();
  h3_den_.Reset();
  u_past_.Reset();
  guard_.Reset();
}

double Fig2RcController::Step(double reference, double measurement) noexcept {
  // A rejected sample carries no error information (e = 0 enters H3), but every window
  // still advances, so the memory stays in phase with the reference period; the actuator
  // gets the held command, and that is what H2 remembers.
  const bool ok = guard_.Accept(reference, measurement);
  const double e = ok ? reference - measurement : 0.0;
  // Memory: the saturated command D samples ago (u_past_.At(D-1) = u_sat[n-D]); v = memory
  // + w enters H1, whose h1[0] v[n] is added last.
  const double memory = h2_gain_ * u_past_.At(h2_delay_ - 1);
  double raw;
  if (fused_h3_h1_) {
    raw = MemoryFir::StepSeries(h3_num_, e, h1_, memory);  // H3 then H1 in one kernel
  } else {
    double w = h3_num_.Step(e);
    if (h3_has_den_) w = h3_den_.Step(w);
    raw = h1_.Step(memory + w);
  }
  const double u = ok ? guard_.Emit(raw) : guard_.held();
  u_past_.Push(u);
  return u;
}

std::size_t Fig2RcController::state_bytes() const noexcept {
  return h1_.state_bytes() + h3_num_.state_bytes() + u_past_.state_bytes() + sos_state_bytes_ +
         sizeof(double);
}

ZpetcRc::ZpetcRc(ControllerDesign design, FirPrecision precision)
    : Fig2RcController(std::move(design), precision) {
  if (this->design().variant != kZpetcRcName)
    throw std::invalid_argument("ZpetcRc: variant '" + this->design().variant +
                                "', allowed 'zpetc-rc'");
}

}  // namespace rcbench

namespace rcbench {
namespace {

ControllerDesign ZpetcRcFromRequest(const DesignRequest& r) {
  if (!r.model) throw std::invalid_argument("zpetc-rc needs --model model.json");
  ZpetcRcSpec s;  // paper 000's specification
  if (r.period_samples) s.period_samples = *r.period_samples;
  if (r.cutoff_hz) s.h1_cutoff_hz = *r.cutoff_hz;
  if (r.window) s.h1_window = *r.window;
  if (r.kaiser_beta) s.h1_kaiser_beta = *r.kaiser_beta;
  return DesignZpetcRc(s, *r.model);
}

ControllerDesign ZpetcRcFromData(const MeasuredPlant& m) {
  ZpetcRcSpec s;
  s.period_samples = m.period_samples;
  s.h1_cutoff_hz = DataCutoffHz(m, kDataH1CutoffOfFirstMode);
  return DesignZpetcRc(s, *m.fitted_model);
}

// Paper 000's pipeline on a stage: its identification, then the ZPETC design from the
// order-n fit (variants/inverse_presets.h).
ControllerDesign ZpetcRcFromStage(const std::string& stage) {
  const InversePresetIdentification id = InversePresetIdentificationFor(stage);
  const InversePresetData data = IdentifyStage(stage, id);
  const bool own_stage = stage == kPaperFirInversionStage;
  const PlantPreset::ActuatorRange& actuator = GetPlantPreset(stage).actuator;
  ControllerDesign d = DesignZpetcRc({.period_samples = id.period_samples,
                                      .h1_cutoff_hz = kPaper000H1CutoffHz,
                                      .u_min_v = actuator.u_min_v,
                                      .u_max_v = actuator.u_max_v},
                                     data.fitted_model);
  d.notes.push_back(
      "designed from an order-" + std::to_string(id.fit_order) + " fit (0.." +
      (id.fit_max_hz > 0 ? FormatSignificant(id.fit_max_hz, 4) + " Hz" : std::string("Nyquist")) +
      ") of the ETFE: " + data.fit_message);
  d.notes.push_back((own_stage ? "paper 000 reports d = 0, s = 3 for its model; this fit gives d = "
                               : "this fit gives d = ") +
                    std::to_string(d.spec.As<ZpetcRcRecord>("ZpetcRcFromStage").d) +
                    ", s = " + std::to_string(d.spec.As<ZpetcRcRecord>("ZpetcRcFromStage").s) +
                    " (docs/inverse-rc.md)");
  AddIdentificationNotes(stage, id, data, own_stage, d);
  StateIdentificationSnr<ZpetcRcRecord>(d, id.snr_db);
  return d;
}

// At another period N: the stage's identification at its own N (the fitted model does not
// depend on N), designed at N.
ControllerDesign ZpetcRcAtPeriod(const std::string& stage, int period_samples) {
  const TransferFunction model =
      IdentifyStage(stage, InversePresetIdentificationFor(stage)).fitted_model;
  return DesignZpetcRc({.period_samples = period_samples}, model);
}

}  // namespace

VariantDescriptor ZpetcRcVariant() {
  VariantDescriptor v;
  v.name = kZpetcRcName;
  v.structure = kFig2RcStructure;
  v.own_stage = kPaperFirInversionStage;
  v.paper = "paper 000 Sec. III-A, eq. (1); ZPETC: Tomizuka 1987";
  v.needs = DesignInput::kModel;
  v.options = kOptionPeriod | kOptionCutoff | kOptionWindow | kOptionKaiserBeta;
  v.design_from_stage = &ZpetcRcFromStage;
  v.design_at_period = &ZpetcRcAtPeriod;
  v.design_from_request = &ZpetcRcFromRequest;
  v.design_from_data = &ZpetcRcFromData;
  v.make = [](const ControllerDesign& d, FirPrecision p) -> std::unique_ptr<Controller> {
    return std::make_unique<ZpetcRc>(d, p);
  };
  v.spec = SpecSchemaOf<ZpetcRcRecord>();
  v.check_file = [](const DesignFileCheck& c) {
    // B_u(1), the DC gain of the unacceptable zeros: FactorForZpetc refuses |B_u(1)| < 1e-9.
    if (const double* b_u_dc = c.Find("spec", "b_u_dc"); b_u_dc && !(std::abs(*b_u_dc) >= 1e-9))
      c.Fail("spec.b_u_dc",
             "= " + FormatSignificant(*b_u_dc, 10) +
                 ", allowed |b_u_dc| >= 1e-09: FactorForZpetc refuses a zero at z = 1");
    const long h2_delay = c.Fig2Memory();
    const double *dd = c.Find("spec", "d"), *ss = c.Find("spec", "s");
    if (h2_delay >= 0 && dd && ss && !(*dd + *ss == static_cast<double>(h2_delay)))
      c.Fail("spec.d", "= " + FormatSignificant(*dd, 10) +
                           " with spec.s = " + FormatSignificant(*ss, 10) +
                           ", but block H2 = z^-(d + s) has delay " + std::to_string(h2_delay) +
                           ": d + s must be " + std::to_string(h2_delay));
  };
  return v;
}

}  // namespace rcbench
