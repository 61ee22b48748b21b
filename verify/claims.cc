#include "verify/claims.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "plant/decorators.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "variants/fir_inverse_rc.h"
#include "variants/inverse_presets.h"
#include "variants/presets.h"
#include "verify/argument_principle.h"
#include "verify/closed_loop.h"
#include "verify/loop.h"
#include "verify/stability.h"

namespace rcbench {
namespace {

constexpr double kPi = std::numbers::pi;
// Paper 000 Table I and the tolerances.
constexpr double kTable1FirEmaxPct = 0.8571, kTable1FirErmsPct = 0.1031;
constexpr double kTable1ZpetcEmaxPct = 0.8341, kTable1ZpetcErmsPct = 0.1030;
constexpr double kTable1RelTol = 0.25;    // "within +-25 %"
constexpr double kInverseDiffRel = 0.10;  // "differ by < 10 %"
// Paper 002 Fig. 14: the proposed RC's poles sit on the harmonics (zero-phase filter) to
// within Newton's accuracy; the standard RC's are shifted by Q's and P1's phase.
constexpr double kPoleShiftBandHz = 200.0;    // Q's cut-off: the band Fig. 14 discusses
constexpr double kPoleUnshiftedHz = 1e-6;     // numerical zero for a shift
constexpr double kPoleShiftedHz = 1e-3;       // a visible shift (harmonic spacing is 20 Hz)
constexpr double kFig8BandHz = 1000.0;        // H1's cut-off in paper 000 Sec. IV-B
constexpr double kAdcLsbUm = 50.0 / 65536.0;  // 16-bit over +-10 V at 2.5 um/V

double Rel(double a, double b) { return std::abs(a - b) / (0.5 * (std::abs(a) + std::abs(b))); }

ClaimCheck Make(std::string id, std::string desc, double v, double lo, double hi,
                std::string msg = "") {
  ClaimCheck c{std::move(id), std::move(desc), v, lo, hi, v >= lo && v <= hi, std::move(msg)};
  if (!std::isfinite(v)) c.pass = false;
  return c;
}

double SensorNoiseStd() {
  static const double s = IdentifyPaperFirInversionStage().noise_std_um;
  return s;
}

// 1 - memory loop gain of the RC, as a function of z.
std::function<Complex(Complex)> MemoryDenominator(const ControllerDesign& d) {
  const StructureParts p = ExtractParts(d);
  if (d.structure == "plug-in-rc") {
    const TransferFunction w = p.Get("W");
    return [w](Complex z) { return 1.0 - w.AtZ(z); };
  }
  if (d.structure == "parallel-rc") {
    const TransferFunction h = p.Get("H");
    return [h](Complex z) { return 1.0 - h.AtZ(z); };
  }
  if (d.structure == "fig2-rc") {
    const TransferFunction h = Series(p.Get("H1"), p.Get("H2"));
    return [h](Complex z) { return 1.0 - h.AtZ(z); };
  }
  throw std::invalid_argument("RcPoleShiftHz: design '" + d.variant + "' has no RC memory");
}

}  // namespace

ClaimConditions IdealConditions() { return {"ideal", {}}; }
ClaimConditions SensorConditions() {
  return {"sensor", {.sensor_std_um = SensorNoiseStd(), .adc_lsb_um = kAdcLsbUm}};
}

SimulationResult RunTracking(const ControllerDesign& d, const std::string& preset,
                             const ReferenceSpec& ref, const ClaimConditions& cond, int periods,
                             unsigned long long seed, FirPrecision precision) {
  const PlantPreset pp = GetPlantPreset(preset);
  std::unique_ptr<Plant> p = std::make_unique<ModalPlant>(pp.spec);
  if (cond.noise.sensor_std_um > 0)
    p = WithNoise(std::move(p), {.std_um = cond.noise.sensor_std_um, .seed = seed});
  if (cond.noise.adc_lsb_um > 0)
    p = WithQuantization(std::move(p),
                         {.output_lsb_um = cond.noise.adc_lsb_um, .input_lsb_v = 0.0});
  auto c = MakeController(d, precision);
  SimulationOptions so;
  so.periods = periods;
  return Simulate(*c, *p, ref, so);
}

double RcPoleShiftHz(const ControllerDesign& d, double band_hz) {
  const auto f = MemoryDenominator(d);
  const int n = d.period_samples;
  const double ts = d.sample_period_s;
  double worst = 0.0;
  constexpr int kNewtonIterations = 60;
  constexpr double kStepRel = 1e-7;  // central-difference step for f'(z)
  for (int k = 1; k / (n * ts) <= band_hz && 2 * k < n; ++k) {
    Complex z = std::polar(1.0, 2 * kPi * k / n);
    for (int it = 0; it < kNewtonIterations; ++it) {
      const Complex h = kStepRel * z;
      const Complex df = (f(z + h) - f(z - h)) / (2.0 * h);
      const Complex step = f(z) / df;
      z -= step;
      if (std::abs(step) < 1e-15) break;
    }
    const double f_hz = std::arg(z) / (2 * kPi * ts);
    worst = std::max(worst, std::abs(f_hz - k / (n * ts)));
  }
  return worst;
}

std::vector<ClaimCheck> CheckPaperClaims(const ClaimOptions& opt) {
  std::vector<ClaimCheck> out;
  const std::string cn = opt.conditions.name;
  // Paper 000 Table I.
  {
    const ReferenceSpec ref = ParseReference("triangle:40Hz:5um");
    const ControllerDesign fir = DesignFromPreset("fir-inverse-rc", "paper-fir-inversion");
    const ControllerDesign zp = DesignFromPreset("zpetc-rc", "paper-fir-inversion");
    const TrackingMetrics a =
        RunTracking(fir, "paper-fir-inversion", ref, opt.conditions, opt.periods, opt.seed).metrics;
    const TrackingMetrics b =
        RunTracking(zp, "paper-fir-inversion", ref, opt.conditions, opt.periods, opt.seed).metrics;
    auto band = [](double v) {
      return std::pair{v * (1 - kTable1RelTol), v * (1 + kTable1RelTol)};
    };
    auto add = [&](const std::string& id, const std::string& desc, double v, double paper) {
      const auto [lo, hi] = band(paper);
      out.push_back(Make("paper000/table1/" + cn + "/" + id, desc, v, lo, hi,
                         "paper: " + std::to_string(paper) + " %"));
    };
    add("fir-inverse-rc/e_max_pct", "FIR inverse e_max within 25 % of 0.857 %", a.e_max_pct,
        kTable1FirEmaxPct);
    add("fir-inverse-rc/e_rms_pct", "FIR inverse e_rms within 25 % of 0.103 %", a.e_rms_pct,
        kTable1FirErmsPct);
    add("zpetc-rc/e_max_pct", "ZPETC e_max within 25 % of 0.834 %", b.e_max_pct,
        kTable1ZpetcEmaxPct);
    add("zpetc-rc/e_rms_pct", "ZPETC e_rms within 25 % of 0.103 %", b.e_rms_pct,
        kTable1ZpetcErmsPct);
    out.push_back(Make("paper000/table1/" + cn + "/e_max_difference_rel",
                       "the inverses' e_max differ by < 10 %", Rel(a.e_max_pct, b.e_max_pct), 0.0,
                       kInverseDiffRel));
    out.push_back(Make("paper000/table1/" + cn + "/e_rms_difference_rel",
                       "the inverses' e_rms differ by < 10 %", Rel(a.e_rms_pct, b.e_rms_pct), 0.0,
                       kInverseDiffRel));
  }
  // Paper 000 Fig. 8: condition (4) with a rectangular and a Hann window (true stage).
  {
    const PlantPreset pp = GetPlantPreset("paper-fir-inversion");
    const TransferFunction g = ToTransferFunction(ModalDiscrete(pp.spec));
    const InversePresetData data = IdentifyPaperFirInversionStage();
    FirInverseRcSpec rs;
    rs.period_samples = 250;
    rs.h1_cutoff_hz = 1000.0;
    rs.inverse_window = Window::kRectangular;
    const ControllerDesign rect = DesignFirInverseRc(rs, data.etfe);
    const ControllerDesign hann = DesignFromPreset("fir-inverse-rc", "paper-fir-inversion");
    // (4) is required where H1 ~ 1, below H1's cut-off; above it H1 keeps (2) (paper 000
    // Sec. III: "H1 is a low-pass filter used to satisfy (2) at higher frequencies").
    const CheckResult r4 = ConditionInBand(rect, g, "cond4", 0.0, kFig8BandHz);
    const CheckResult h4 = ConditionInBand(hann, g, "cond4", 0.0, kFig8BandHz);
    out.push_back(Make("paper000/fig8/rectangular/cond4",
                       "rectangular window violates (4) below 1 kHz", r4.value, 1.0, INFINITY,
                       "worst at " + std::to_string(r4.worst_freq_hz) + " Hz"));
    out.push_back(Make("paper000/fig8/hann/cond4", "Hann window satisfies (4) below 1 kHz",
                       h4.value, 0.0, 1.0 - 1e-12,
                       "worst at " + std::to_string(h4.worst_freq_hz) + " Hz"));
    // Over the full band: (2) holds; (4) is not the paper's claim there (H1 keeps (2)), so
    // the reading "(4) everywhere" is checked as < 1 too and is expected not to hold (1.075
    // at 3.5 kHz), a regression gate on its value. With [0, inf) it could never fail.
    for (const CheckResult& c : SmallGainChecks(hann, g))
      if (c.name == "cond4" || c.name == "cond2")
        out.push_back(Make("paper000/fig8/hann/" + c.name + "_full_band",
                           "Hann: " + c.name + " < 1 over the full band" +
                               (c.name == "cond4" ? " (a reading, not the paper's claim)" : ""),
                           c.value, 0.0, 1.0 - 1e-12,
                           "worst at " + std::to_string(c.worst_freq_hz) + " Hz; " + c.message));
    const ArgumentPrincipleResult ar =
        ArgumentPrincipleTest(BuildLoop(rect, PlantModelFromSpec(pp.spec)));
    out.push_back(Make(
        "paper000/fig8/rectangular/unstable_poles",
        "the rectangular-window loop is unstable (argument principle)", ar.unstable_closed_loop, 1,
        INFINITY, ar.stable ? "stable nevertheless (small gain is only sufficient)" : "unstable"));
  }
  // Paper 002: ordering of e_rms, sine and triangle, +-1 um at 20 Hz.
  for (const char* r : {"sine:20Hz:1um", "triangle:20Hz:1um"}) {
    const ReferenceSpec ref = ParseReference(r);
    std::map<std::string, double> e;
    for (const char* v : {"noncausal-fir-rc", "standard-rc", "pid-notch"})
      e[v] = RunTracking(DesignFromPreset(v, "paper-noncausal-fir"), "paper-noncausal-fir", ref,
                         opt.conditions, opt.periods, opt.seed)
                 .metrics.e_rms_pct;
    const std::string base = std::string("paper002/order/") + cn + "/" + ref.kind;
    out.push_back(Make(base + "/noncausal_over_standard", "e_rms noncausal-fir-rc < standard-rc",
                       e["noncausal-fir-rc"] / e["standard-rc"], 0.0, 1.0 - 1e-12,
                       "e_rms % " + std::to_string(e["noncausal-fir-rc"]) + " vs " +
                           std::to_string(e["standard-rc"])));
    out.push_back(Make(
        base + "/standard_over_pid", "e_rms standard-rc < pid-notch",
        e["standard-rc"] / e["pid-notch"], 0.0, 1.0 - 1e-12,
        "e_rms % " + std::to_string(e["standard-rc"]) + " vs " + std::to_string(e["pid-notch"])));
  }
  // Paper 002 Fig. 14.
  {
    const double s_std =
        RcPoleShiftHz(DesignFromPreset("standard-rc", "paper-noncausal-fir"), kPoleShiftBandHz);
    const double s_new = RcPoleShiftHz(DesignFromPreset("noncausal-fir-rc", "paper-noncausal-fir"),
                                       kPoleShiftBandHz);
    out.push_back(Make("paper002/fig14/noncausal-fir-rc/pole_shift_hz",
                       "proposed RC's poles on the harmonics", s_new, 0.0, kPoleUnshiftedHz));
    out.push_back(Make("paper002/fig14/standard-rc/pole_shift_hz",
                       "standard RC's poles shifted by Q and P1", s_std, kPoleShiftedHz, INFINITY));
  }
  // The printed paper-000 model is reported unstable.
  {
    const ModelCharacteristics c = Characterize(PrintedFirInversionModel());
    out.push_back(Make("paper000/printed-model/spectral_radius", "the printed model is unstable",
                       c.spectral_radius, 1.0 + 1e-12, INFINITY));
  }
  return out;
}

ResultSet ComputeDefaultResults(const DefaultResultsOptions& opt) {
  ResultSet rs;
  auto put = [&](const std::string& id, double v, const std::string& note = "") {
    rs.results.push_back({id, v, note});
  };
  struct Case {
    std::string variant, preset;
    std::vector<std::string> refs;
  };
  std::vector<Case> cases;  // every variant's own paper design, on every stage
  for (const std::string& v : VariantNames())
    cases.push_back({v, OwnPreset(v), PaperReferences(OwnPreset(v))});
  const std::vector<ClaimConditions> conds = {IdealConditions(), SensorConditions()};
  for (const Case& c : cases) {
    const ControllerDesign d = DesignFromPreset(c.variant, c.preset);
    for (const std::string& plant : PlantPresetNames()) {
      const PlantPreset pp = GetPlantPreset(plant);
      const PlantModel pm = PlantModelFromSpec(pp.spec);
      const std::string base = plant + "/" + c.variant + "/";
      const LoopModel loop = BuildLoop(d, pm);
      const ArgumentPrincipleResult ap = ArgumentPrincipleTest(loop);
      put(base + "stable", ap.stable ? 1.0 : 0.0,
          plant == c.preset ? "own preset" : "design of " + c.preset);
      put(base + "unstable_poles", ap.unstable_closed_loop);
      put(base + "marginal_poles", ap.marginal);
      put(base + "hidden_marginal_poles", ap.hidden_marginal,
          "uncontrollable modes at z = 1 (parallel integrators); they do not grow");
      for (const CheckResult& k : SmallGainChecks(d, pm.tf)) put(base + k.name, k.value, k.message);
      if (opt.eigen) put(base + "spectral_radius", ClosedLoopEigen(loop).spectral_radius);
      if (plant != c.preset) continue;
      for (const std::string& r : c.refs) {
        const ReferenceSpec ref = ParseReference(r);
        const std::vector<double> r1 = ReferenceSamples(
            ref, d.sample_period_s, std::lround(ReferencePeriodSamples(ref, d.sample_period_s)));
        for (const ClaimConditions& cond : conds) {
          const SimulationResult s = RunTracking(d, plant, ref, cond, opt.periods, 7);
          const std::string rb = base + r + "/" + cond.name + "/";
          put(rb + "e_rms_pct", s.metrics.e_rms_pct);
          put(rb + "e_max_pct", s.metrics.e_max_pct);
          put(rb + "periods_to_converge", s.metrics.periods_to_converge);
          const TrackingFloor fl = ComputeTrackingFloor(r1, pm.tf, cond.noise);
          const PredictedTracking pr = PredictTracking(loop, r1, cond.noise);
          put(rb + "floor_pct", fl.floor_pct);
          put(rb + "predicted_e_rms_pct", pr.e_rms_pct);
          // In um (the % forms divide by different ranges: measured y vs reference); only
          // meaningful with a noise floor (the noise-free floor is ~0).
          constexpr double kMinFloorUm = 1e-9;
          if (fl.floor_um > kMinFloorUm)
            put(rb + "e_rms_over_floor", s.metrics.e_rms_um / fl.floor_um);
        }
      }
    }
  }
  if (opt.claims) {
    for (const ClaimConditions& cond : conds) {
      ClaimOptions co;
      co.periods = opt.periods;
      co.conditions = cond;
      for (const ClaimCheck& c : CheckPaperClaims(co)) {
        // Condition-independent claims once.
        if (cond.name == "sensor" && c.id.find("/" + cond.name + "/") == std::string::npos)
          continue;
        put("claim/" + c.id, c.value, c.description + (c.message.empty() ? "" : "; " + c.message));
        put("claim/" + c.id + "/holds", c.pass ? 1.0 : 0.0, c.description);
      }
    }
  }
  return rs;
}

}  // namespace rcbench
