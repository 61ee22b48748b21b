#include "variants/odd_harmonic_rc.h"

#include <algorithm>
#include <complex>
#include <sstream>
#include <stdexcept>

#include "variants/c_emit.h"
#include "variants/presets.h"
#include "variants/registry.h"

namespace rcbench {

VariantDescriptor StandardRcVariant();  // variants/standard_rc.cc

namespace {

constexpr const char* kVariant = kOddHarmonicRcName;
constexpr const char* kStructure = "odd-harmonic-plug-in-rc";
constexpr int kMinPeriodSamples = 4;  // N/2 >= 2: standard-rc's shortest memory

// standard-rc's descriptor: its names, structure, schema and design.json checks, read from
// it so that they stay in its own files.
const VariantDescriptor& StandardRc() {
  static const VariantDescriptor v = StandardRcVariant();
  return v;
}

const StructureDescriptor& PlugIn() { return FindStructure(StandardRc().structure); }

[[noreturn]] void Bad(const std::string& field, double value, const std::string& rule) {
  std::ostringstream os;
  os << "DesignOddHarmonicRc: " << field << " = " << value << " is outside " << rule;
  throw std::invalid_argument(os.str());
}

// N even in [4, 1e6]; `who` names the caller in the message.
void CheckPeriod(int n, const std::string& who) {
  if (n % 2 == 0 && n >= kMinPeriodSamples && n <= kMaxPeriodSamples) return;
  throw std::invalid_argument(who + ": period_samples = " + std::to_string(n) +
                              " is outside an even number in [4, 1e6] (the odd-harmonic "
                              "memory is N/2 samples)");
}

}  // namespace

OddHarmonicRcSpec OddHarmonicRcPresetSpec(const std::string& stage) {
  return {StandardRcPresetSpec(stage)};
}

namespace {

// Runs a standard-rc design function on the half period N/2 (its checks of every other
// field, its rules for the leads) and makes the result the odd-harmonic design of period N.
template <typename F>
ControllerDesign OnHalfPeriod(int n, F standard_design) {
  ControllerDesign d;
  try {
    d = standard_design(n / 2);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("DesignOddHarmonicRc: ") + e.what() +
                                " (on the half period N/2 = " + std::to_string(n / 2) + ")");
  }
  d.variant = kVariant;
  d.structure = kStructure;
  d.period_samples = n;
  StandardRcSpec record = d.spec.As<StandardRcSpec>("DesignOddHarmonicRc");
  record.period_samples = n;
  d.spec = record;
  d.notes.push_back(
      "odd-harmonic memory W = -Q P1 z^-(N/2): poles at the odd harmonics only; it tracks "
      "half-wave symmetric references (r(t + T/2) = -r(t)) and not their even harmonics.");
  CheckBlockScale(d);
  return d;
}

}  // namespace

ControllerDesign DesignOddHarmonicRc(const OddHarmonicRcSpec& s) {
  CheckPeriod(s.period_samples, "DesignOddHarmonicRc");
  const int half = s.period_samples / 2;
  if (s.m1_samples < 0) Bad("m1_samples", s.m1_samples, "[0, N/2-1]");
  if (s.m2_samples < 0) Bad("m2_samples", s.m2_samples, "[0, N/2-1]");
  // long long: two ints near INT_MAX must not overflow before the range check.
  if (static_cast<long long>(s.m1_samples) + s.m2_samples > half - 1) {
    std::ostringstream os;
    os << "[0, N/2-1 = " << half - 1 << "] (the half-period memory and the P2 lead must be causal)";
    Bad("m1_samples + m2_samples", static_cast<double>(s.m1_samples) + s.m2_samples, os.str());
  }
  return OnHalfPeriod(s.period_samples, [&s](int half_n) {
    StandardRcSpec h = s;
    h.period_samples = half_n;
    return DesignStandardRc(h);
  });
}

ControllerDesign OddHarmonicAsPlugIn(const ControllerDesign& d) {
  CheckPeriod(d.period_samples, "odd-harmonic design '" + d.variant + "'");
  PlugInRcBlocks b = PlugInBlocksOf(d, "odd-harmonic design '" + d.variant + "'");
  b.q.num = PolyScale(b.q.num, -1.0);
  ControllerDesign p = d;
  p.variant = StandardRc().name;
  p.structure = StandardRc().structure;
  p.period_samples = d.period_samples / 2;
  p.blocks = std::move(b);
  return p;
}

namespace {

const ControllerDesign& CheckOddHarmonicRc(const ControllerDesign& d) {
  if (d.variant != kVariant || d.structure != kStructure)
    throw std::invalid_argument("OddHarmonicRcController: design is variant '" + d.variant +
                                "', structure '" + d.structure + "' (expected " + kVariant + ", " +
                                kStructure + ")");
  CheckPeriod(d.period_samples, "OddHarmonicRcController");
  const int half = d.period_samples / 2;
  const PlugInRcBlocks& b = PlugInBlocksOf(d, "OddHarmonicRcController");
  const long long m1 = -static_cast<long long>(b.p1.delay);
  const long long m2 = -static_cast<long long>(b.p2.delay);
  if (m1 + m2 > half - 1) {
    std::ostringstream os;
    os << "OddHarmonicRcController: N = " << d.period_samples << ", m1 = " << m1 << ", m2 = " << m2
       << ": need m1 + m2 <= N/2 - 1 (the half-period memory)";
    throw std::invalid_argument(os.str());
  }
  return d;
}

}  // namespace

OddHarmonicRcController::OddHarmonicRcController(ControllerDesign d)
    : design_(CheckOddHarmonicRc(d)), rc_(OddHarmonicAsPlugIn(design_)) {}

// ---- the structure: plug-in-rc's wiring, law and C99 step on W = -Q P1 z^{-N/2} ----

// Its parts are plug-in-rc's (W, P2, I) with W = -Q P1 z^-(N/2).
template <class T>
using OddHarmonicPlugInRcParts = PlugInRcParts<T>;

StructureDescriptor OddHarmonicPlugInRc() {
  TypedStructure<OddHarmonicPlugInRcParts, PlugInRcBlocks> s;
  s.name = kStructure;
  s.equation = "W = -Q P1 z^-(N/2), C = I (1 - W + P2 W)/(1 - W), I = D N";
  s.parts = [](const ControllerDesign& d) { return PlugInRcPartsOf(OddHarmonicAsPlugIn(d)); };
  s.law = PlugInRcLaw;
  s.wire = [](const ControllerDesign& d, const OddHarmonicPlugInRcParts<TransferFunction>& p,
              LoopWiring& w) { WirePlugInRc(OddHarmonicAsPlugIn(d), p, w); };
  // 1 + G C = 0 <=> (1 - W) + I G (1 - W + P2 W) = 0 <=> (1 + I G) (1 - W (1 - P2 I G S)) = 0:
  // with S and W stable, |W (1 - P2 I G S)| < 1 on the unit circle is sufficient. |z^-(N/2)| = 1
  // and |-1| = 1, so it reads |Q P1 (1 - P2 I G S)| < 1: standard-rc's magnitude condition.
  s.conditions = {{"small-gain", PlugInRcSmallGain,
                   "|W (1 - P2 I G S)| = |Q P1 (1 - P2 I G S)| < 1, S = 1/(1 + I G) (paper 002 "
                   "eq. (4) with W = -Q P1 z^-(N/2))"}};
  s.side_conditions = PlugInSideConditions(
      "pole radius of W = -Q P1 z^-(N/2) ([1 - W] stable; the memory's poles, z^(N/2) = -1 "
      "for Q = 1, are the odd harmonics (2k + 1)/(N Ts))");
  s.memory = [](const OddHarmonicPlugInRcParts<TransferFunction>& p) { return p.w; };
  // Q -> -Q: the exported buffer holds -Q (e + m), as the C++ run time's.
  s.emit_c = [](const ControllerDesign& d, CStep& c) {
    PlugIn().emit_c(OddHarmonicAsPlugIn(d), c);
  };
  s.c_fault_note = "no error enters the memory (which keeps circulating)";
  return MakeStructure(std::move(s));
}

namespace {

ControllerDesign OddHarmonicRcOnStage(const std::string& stage) {
  ControllerDesign d = DesignOddHarmonicRc(OddHarmonicRcPresetSpec(stage));
  AddCrossStageNote(d, stage);
  return d;
}

// standard-rc's design from options on the half period: (18)'s leads at this Q and rate
// within m1 + m2 <= N/2 - 1.
ControllerDesign OddHarmonicRcFromRequest(const DesignRequest& r) {
  const int n = r.period_samples
                    ? *r.period_samples
                    : PresetPeriodSamples(r.stage.empty() ? OwnPreset(kVariant) : r.stage);
  CheckPeriod(n, "DesignOddHarmonicRc");
  return OnHalfPeriod(n, [&r](int half_n) {
    DesignRequest h = r;
    h.period_samples = half_n;
    return StandardRc().design_from_request(h);
  });
}

// standard-rc's design from measured data on the half period.
ControllerDesign OddHarmonicRcFromData(const MeasuredPlant& m) {
  CheckPeriod(m.period_samples, "DesignOddHarmonicRc");
  return OnHalfPeriod(m.period_samples, [&m](int half_n) {
    MeasuredPlant h = m;
    h.period_samples = half_n;
    return StandardRc().design_from_data(h);
  });
}

}  // namespace

VariantDescriptor OddHarmonicRcVariant() {
  VariantDescriptor v;
  v.name = kVariant;
  v.structure = kStructure;
  v.own_stage = StandardRc().own_stage;
  v.paper =
      "Grino and Costa-Castello, Automatica 41(1), 2005 (odd-harmonic internal model), in "
      "paper 002's plug-in form (Sec. II, eqs. (3), (4))";
  v.options = kOptionPeriod | kOptionCutoff;
  v.design_from_stage = &OddHarmonicRcOnStage;
  v.design_from_request = &OddHarmonicRcFromRequest;
  v.design_from_data = &OddHarmonicRcFromData;
  v.make = [](const ControllerDesign& d, FirPrecision) -> std::unique_ptr<Controller> {
    return std::make_unique<OddHarmonicRcController>(d);
  };
  v.spec = StandardRc().spec;
  v.check_file = [](const DesignFileCheck& c) {
    const int n = c.design().period_samples;
    if (n % 2 != 0 || n < kMinPeriodSamples)
      c.Fail("period_samples", "= " + std::to_string(n) +
                                   ", allowed an even number in [4, 1e6] (the odd-harmonic "
                                   "memory is N/2 samples)");
    StandardRc().check_file(c);  // the leads, the notch and D's gain restated as standard-rc's
  };
  return v;
}

}  // namespace rcbench
