#include "verify/claims.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <map>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "core/format.h"
#include "plant/decorators.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "plant/sensor.h"
#include "variants/fir_inverse_rc.h"
#include "variants/inverse_presets.h"
#include "variants/presets.h"
#include "verify/argument_principle.h"
#include "verify/closed_loop.h"
#include "verify/loop.h"
#include "verify/noise_study.h"
#include "verify/papers.h"
#include "verify/stability.h"

namespace rcbench {
namespace {

constexpr double kPi = std::numbers::pi;
// Paper 000 Table I's tolerances (its printed numbers: verify/papers.h).
constexpr double kTable1RelTol = 0.25;    // "within +-25 %"
constexpr double kInverseDiffRel = 0.10;  // "differ by < 10 %"
// Paper 002 Fig. 14: the proposed RC's poles sit on the harmonics (zero-phase filter) to
// within Newton's accuracy; the standard RC's are shifted by Q's and P1's phase.
constexpr double kPoleShiftBandHz = 200.0;  // Q's cut-off: the band Fig. 14 discusses
constexpr double kPoleUnshiftedHz = 1e-6;   // numerical zero for a shift
constexpr double kPoleShiftedHz = 1e-3;     // a visible shift (harmonic spacing is 20 Hz)
constexpr double kFig8BandHz = 1000.0;      // H1's cut-off in paper 000 Sec. IV-B

double Rel(double a, double b) { return std::abs(a - b) / (0.5 * (std::abs(a) + std::abs(b))); }

ClaimCheck Make(std::string id, std::string desc, double v, double lo, double hi,
                std::string msg = "") {
  ClaimCheck c{std::move(id), std::move(desc), v, lo, hi, v >= lo && v <= hi, std::move(msg)};
  if (!std::isfinite(v)) c.pass = false;
  return c;
}

// A two-sided interval of about 95 % for a mean over independent noise realisations.
constexpr double kClaimConfidenceZ = 2.0;

struct SeedStats {
  double mean = 0.0, sd = 0.0, standard_error = 0.0;
};
SeedStats Stats(const std::vector<double>& v) {
  SeedStats s;
  for (double x : v) s.mean += x / static_cast<double>(v.size());
  if (v.size() < 2) return s;
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
  s.standard_error = s.sd / std::sqrt(static_cast<double>(v.size()));
  return s;
}

// The claim on the mean of per-realisation values (one value: the deterministic case).
ClaimCheck MakeOverSeeds(std::string id, std::string desc, const std::vector<double>& v, double lo,
                         double hi, std::string msg = "") {
  const SeedStats st = Stats(v);
  ClaimCheck c = Make(std::move(id), std::move(desc), st.mean, lo, hi, std::move(msg));
  c.seeds = static_cast<int>(v.size());
  c.standard_error = st.standard_error;
  const double half = kClaimConfidenceZ * st.standard_error;
  c.pass = c.pass && std::isfinite(half) && st.mean - half >= lo && st.mean + half <= hi;
  if (v.size() > 1) {
    int holding = 0;
    for (double x : v) holding += x >= lo && x <= hi;
    c.message += (c.message.empty() ? "" : "; ") + std::string("mean of ") +
                 std::to_string(v.size()) + " seeds, sd " + std::to_string(st.sd) +
                 ", in the bounds for " + std::to_string(holding) + " of them";
  }
  return c;
}

// 1 - memory loop gain of the RC, as a function of z.
std::function<Complex(Complex)> MemoryDenominator(const ControllerDesign& d) {
  const StructureDescriptor& structure = FindStructure(d.structure);
  if (!structure.memory)
    throw std::invalid_argument("RcPoleShiftHz: design '" + d.variant + "' has no RC memory");
  const TransferFunction m = structure.memory(structure.parts(d));
  return [m](Complex z) { return 1.0 - m.AtZ(z); };
}

}  // namespace

ClaimConditions IdealConditions() { return {"ideal", {}}; }
ClaimConditions SensorConditions(const std::string& stage) {
  const SensorNoise n = SensorNoiseOf(GetPlantPreset(stage).sensor);
  return {"sensor", {.sensor_std_um = n.sigma_um, .adc_lsb_um = n.adc_lsb_um}};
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
  // Paper 000 Table I: each row within 25 % of its printed e_max and e_rms, and the two
  // inverses within 10 % of each other.
  {
    const Paper000Comparison& p0 = Paper000();
    const ReferenceSpec ref = ParseReference(p0.table1_reference);
    std::vector<ControllerDesign> designs;
    for (const PrintedTracking& row : p0.table1)
      designs.push_back(DesignFromPreset(row.variant, p0.stage));
    // Noise-free runs do not depend on the seed: one realisation.
    const int seeds = opt.conditions.noise.sensor_std_um > 0 ? opt.seeds : 1;
    if (seeds < 1) throw std::invalid_argument("CheckPaperClaims: seeds must be >= 1");
    std::vector<std::vector<double>> e_max(designs.size()), e_rms(designs.size());
    std::vector<double> d_max, d_rms;
    for (int i = 0; i < seeds; ++i) {
      const unsigned long long seed = opt.seed + static_cast<unsigned long long>(i);
      for (std::size_t k = 0; k < designs.size(); ++k) {
        const TrackingMetrics m =
            RunTracking(designs[k], p0.stage, ref, opt.conditions, opt.periods, seed).metrics;
        e_max[k].push_back(m.e_max_pct);
        e_rms[k].push_back(m.e_rms_pct);
      }
      // Paired: the same noise for both.
      d_max.push_back(Rel(e_max[0].back(), e_max[1].back()));
      d_rms.push_back(Rel(e_rms[0].back(), e_rms[1].back()));
    }
    auto add = [&](const PrintedTracking& row, const char* metric, const std::vector<double>& v,
                   double paper) {
      const double lo = paper * (1 - kTable1RelTol), hi = paper * (1 + kTable1RelTol);
      out.push_back(MakeOverSeeds(
          "paper000/table1/" + cn + "/" + row.variant + "/" + metric + "_pct",
          row.short_label + " " + metric + " within 25 % of " + FormatSignificant(paper, 3) + " %",
          v, lo, hi, "paper: " + std::to_string(paper) + " %"));
    };
    for (std::size_t k = 0; k < designs.size(); ++k) {
      add(p0.table1[k], "e_max", e_max[k], p0.table1[k].e_max_pct);
      add(p0.table1[k], "e_rms", e_rms[k], p0.table1[k].e_rms_pct);
    }
    out.push_back(MakeOverSeeds("paper000/table1/" + cn + "/e_max_difference_rel",
                                "the inverses' e_max differ by < 10 %", d_max, 0.0,
                                kInverseDiffRel));
    out.push_back(MakeOverSeeds("paper000/table1/" + cn + "/e_rms_difference_rel",
                                "the inverses' e_rms differ by < 10 %", d_rms, 0.0,
                                kInverseDiffRel));
  }
  // Paper 000 Fig. 8: condition (4) with a rectangular and a Hann window (true stage).
  {
    const PlantPreset pp = GetPlantPreset(Paper000().stage);
    const TransferFunction g = ToTransferFunction(ModalDiscrete(pp.spec));
    const InversePresetData data = IdentifyStage(Paper000().stage, {});
    FirInverseRcSpec rs;
    rs.period_samples = 250;
    rs.h1_cutoff_hz = 1000.0;
    rs.inverse_window = Window::kRectangular;
    const ControllerDesign rect = DesignFirInverseRc(rs, data.etfe);
    const ControllerDesign hann = DesignFromPreset(Paper000().fig8_variant, pp.name);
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
  // Paper 002: ordering of e_rms, sine and triangle, +-1 um at 20 Hz: each variant of
  // best_first below the next.
  const Paper002Comparison& p2 = Paper002();
  const int order_seeds = opt.conditions.noise.sensor_std_um > 0 ? opt.seeds : 1;
  for (const std::string& r : p2.references) {
    const ReferenceSpec ref = ParseReference(r);
    std::map<std::string, ControllerDesign> d;
    for (const std::string& v : p2.best_first) d.emplace(v, DesignFromPreset(v, p2.stage));
    std::map<std::string, std::vector<double>> e;
    // ratio[k]: e_rms of best_first[k] over best_first[k + 1]; paired: the same noise for all.
    std::vector<std::vector<double>> ratio(p2.best_first.size() - 1);
    for (int i = 0; i < order_seeds; ++i) {
      const unsigned long long seed = opt.seed + static_cast<unsigned long long>(i);
      std::map<std::string, double> ei;
      for (const auto& [v, dv] : d) {
        ei[v] = RunTracking(dv, p2.stage, ref, opt.conditions, opt.periods, seed).metrics.e_rms_pct;
        e[v].push_back(ei[v]);
      }
      for (std::size_t k = 0; k < ratio.size(); ++k)
        ratio[k].push_back(ei[p2.best_first[k]] / ei[p2.best_first[k + 1]]);
    }
    auto mean = [&](const std::string& v) { return std::to_string(Stats(e[v]).mean); };
    const std::string base = std::string("paper002/order/") + cn + "/" + ref.kind;
    for (std::size_t k = 0; k < ratio.size(); ++k) {
      const std::string& a = p2.best_first[k];
      const std::string& b = p2.best_first[k + 1];
      out.push_back(MakeOverSeeds(base + "/" + RatioIdWord(a) + "_over_" + RatioIdWord(b),
                                  "e_rms " + a + " < " + b, ratio[k], 0.0, 1.0 - 1e-12,
                                  "e_rms % " + mean(a) + " vs " + mean(b)));
    }
  }
  // Paper 002 Fig. 14.
  {
    const double s_std = RcPoleShiftHz(DesignFromPreset(p2.standard, p2.stage), kPoleShiftBandHz);
    const double s_new = RcPoleShiftHz(DesignFromPreset(p2.proposed, p2.stage), kPoleShiftBandHz);
    out.push_back(Make("paper002/fig14/" + p2.proposed + "/pole_shift_hz",
                       "proposed RC's poles on the harmonics", s_new, 0.0, kPoleUnshiftedHz));
    out.push_back(Make("paper002/fig14/" + p2.standard + "/pole_shift_hz",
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
  if (opt.sensor_seeds < 1)
    throw std::invalid_argument("ComputeDefaultResults: sensor_seeds must be >= 1");
  ResultSet rs;
  auto put = [&](const std::string& id, double v, const std::string& note = "") {
    rs.results.push_back({id, v, note});
  };
  std::future<NoiseStudy> noise;
  if (opt.noise_study)
    noise = std::async(std::launch::async, [periods = opt.periods, seeds = opt.sensor_seeds] {
      return RunNoiseStudy({.seeds = seeds, .periods = periods});
    });
  struct Case {
    std::string variant, preset;
    std::vector<std::string> refs;
  };
  std::vector<Case> cases;  // every variant's own paper design, on every stage
  for (const std::string& v : VariantNames())
    cases.push_back({v, OwnPreset(v), PaperReferences(OwnPreset(v))});
  for (const Case& c : cases) {
    const ControllerDesign own = DesignFromPreset(c.variant, c.preset);
    for (const std::string& plant : PlantPresetNames()) {
      const PlantPreset pp = GetPlantPreset(plant);
      const PlantModel pm = PlantModelFromSpec(pp.spec);
      const std::string base = plant + "/" + c.variant + "/";
      // The own design on every stage of its rate; on a stage of another rate, the
      // variant's cross-stage design there (a design runs at one rate).
      const bool same_rate = std::abs(pp.spec.sample_period_s - own.sample_period_s) <=
                             kSamplePeriodRelTol * own.sample_period_s;
      const ControllerDesign d = same_rate ? own : DesignFromPreset(c.variant, plant);
      const LoopModel loop = BuildLoop(d, pm);
      const ArgumentPrincipleResult ap = ArgumentPrincipleTest(loop);
      put(base + "stable", ap.stable ? 1.0 : 0.0,
          plant == c.preset ? "own preset"
          : same_rate       ? "design of " + c.preset
                            : "cross-stage design at this stage's rate");
      put(base + "unstable_poles", ap.unstable_closed_loop);
      put(base + "marginal_poles", ap.marginal);
      put(base + "hidden_marginal_poles", ap.hidden_marginal,
          "uncontrollable modes at z = 1 (parallel integrators); they do not grow");
      for (const CheckResult& k : SmallGainChecks(d, pm.tf)) put(base + k.name, k.value, k.message);
      if (opt.eigen) put(base + "spectral_radius", ClosedLoopEigen(loop).spectral_radius);
      // Tracking of the design made for this stage: the own design on its own stage, the
      // cross-stage design on a stage of another rate (with that stage's references).
      if (plant != c.preset && same_rate) continue;
      for (const std::string& r : plant == c.preset ? c.refs : PaperReferences(plant)) {
        const ReferenceSpec ref = ParseReference(r);
        const std::vector<double> r1 = ReferenceSamples(
            ref, d.sample_period_s, std::lround(ReferencePeriodSamples(ref, d.sample_period_s)));
        for (const ClaimConditions& cond : {IdealConditions(), SensorConditions(plant)}) {
          const bool noisy = cond.noise.sensor_std_um > 0;
          const int seeds = noisy ? opt.sensor_seeds : 1;
          std::vector<double> e_rms, e_max, e_rms_um;
          int slowest = 0;  // periods_to_converge of the slowest realisation; -1: one never did
          for (int i = 0; i < seeds; ++i) {
            const SimulationResult s = RunTracking(d, plant, ref, cond, opt.periods,
                                                   7 + static_cast<unsigned long long>(i));
            e_rms.push_back(s.metrics.e_rms_pct);
            e_max.push_back(s.metrics.e_max_pct);
            e_rms_um.push_back(s.metrics.e_rms_um);
            const int p = s.metrics.periods_to_converge;
            slowest = (p < 0 || slowest < 0) ? -1 : std::max(slowest, p);
          }
          const std::string rb = base + r + "/" + cond.name + "/";
          const std::string over =
              noisy ? "mean of " + std::to_string(seeds) + " noise seeds from 7" : "";
          put(rb + "e_rms_pct", Stats(e_rms).mean, over);
          if (noisy) put(rb + "e_rms_pct_standard_error", Stats(e_rms).standard_error, over);
          put(rb + "e_max_pct", Stats(e_max).mean, over);
          put(rb + "periods_to_converge", slowest, noisy ? "the slowest of the seeds" : "");
          const TrackingFloor fl = ComputeTrackingFloor(r1, pm.tf, cond.noise);
          const PredictedTracking pr = PredictTracking(loop, r1, cond.noise);
          put(rb + "floor_pct", fl.floor_pct);
          put(rb + "predicted_e_rms_pct", pr.e_rms_pct);
          // In um (the % forms divide by different ranges: measured y vs reference); only
          // meaningful with a noise floor (the noise-free floor is ~0). The floor bounds the
          // expected e_rms, so the ratio is of the mean over seeds.
          constexpr double kMinFloorUm = 1e-9;
          if (fl.floor_um > kMinFloorUm)
            put(rb + "e_rms_over_floor", Stats(e_rms_um).mean / fl.floor_um, over);
        }
      }
    }
  }
  if (opt.claims) {
    // Both papers' claims run on their common measurement chain (plant/presets.h).
    for (const ClaimConditions& cond : {IdealConditions(), SensorConditions(Paper000().stage)}) {
      ClaimOptions co;
      co.periods = opt.periods;
      co.conditions = cond;
      co.seeds = opt.sensor_seeds;
      for (const ClaimCheck& c : CheckPaperClaims(co)) {
        // Condition-independent claims once.
        if (cond.name == "sensor" && c.id.find("/" + cond.name + "/") == std::string::npos)
          continue;
        put("claim/" + c.id, c.value, c.description + (c.message.empty() ? "" : "; " + c.message));
        put("claim/" + c.id + "/holds", c.pass ? 1.0 : 0.0, c.description);
        if (c.seeds > 1)
          put("claim/" + c.id + "/standard_error", c.standard_error,
              "of the mean over " + std::to_string(c.seeds) + " noise seeds");
      }
    }
  }
  if (noise.valid()) AppendNoiseStudy(noise.get(), rs);
  return rs;
}

}  // namespace rcbench
