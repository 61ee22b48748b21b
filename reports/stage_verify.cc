// Stages 4-6: stability (small-gain conditions with their worst frequencies, the exact
// argument-principle test, the same conditions on the raw ETFE), tracking (paper 000
// Table I, the paper 002 comparison, time plots, convergence) and robustness.
// Tracking numbers in the tables are the verification set's (verify/claims.h
// ComputeDefaultResults), so results.json, the tables and `rcbench gate` agree.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "core/format.h"
#include "core/state_space.h"
#include "plant/decorators.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "reports/context.h"
#include "reports/util.h"
#include "reports/variant_style.h"
#include "variants/presets.h"
#include "verify/argument_principle.h"
#include "verify/claims.h"
#include "verify/floor.h"
#include "verify/loop.h"
#include "verify/papers.h"
#include "verify/reference.h"
#include "verify/stability.h"
#include "verify/sweep.h"
#include "verify/verdict.h"

namespace rcbench {
namespace {

// e_rms drawn at no less than this on the robustness maps' logarithmic colour scale, so
// that an exact 0 (a noise-free loop that learnt the reference) has a colour.
constexpr double kMapFloorPct = 1e-6;
// A variant's tracking error is called noise-dominated below sqrt(2) x the noise floor:
// with e_rms^2 = noise^2 + rest^2 and noise >= floor, the rest is then below the noise.
constexpr double kNoiseDominatedOverFloor = 1.4142135623730951;

// Point type of a reference shape in the convergence figure (the colour is the variant's).
int ReferencePointType(const std::string& kind) { return kind == "sine" ? 7 : 5; }

std::string Pretty(double f_hz) { return std::isfinite(f_hz) ? FormatNumber(f_hz, 5) : ""; }

// A classified check into the report's lists: failures are counted as failures, a missed
// sufficient condition of a loop proven stable as inconclusive.
void RecordVerdict(ReportContext& ctx, const std::string& what, const CheckResult& c) {
  if (c.verdict == Verdict::kFail) ctx.failed_checks().push_back(what + ": " + c.message);
  if (c.verdict == Verdict::kInconclusive)
    ctx.inconclusive_checks().push_back(what + " = " + FormatNumber(c.value, 6) +
                                        (std::isfinite(c.worst_freq_hz)
                                             ? " at " + FormatNumber(c.worst_freq_hz, 5) + " Hz"
                                             : std::string()));
}

}  // namespace

void StageStability(ReportContext& ctx) {
  Section& sec = ctx.doc().AddSection("stability", "Stability");
  sec.paragraphs.push_back(
      "Every design is checked three ways against the true stage: the small-gain conditions of "
      "its structure (paper 000 eqs. (2)-(4), paper 002 eq. (4)) on an FFT grid at least 16x "
      "oversampled and refined around the peaks, with the frequency where each is worst; and "
      "exact closed-loop stability by the argument principle on the return difference of the "
      "interconnection. Small gain is only sufficient: a loop can be stable although a "
      "condition is violated. A missed sufficient condition of a loop that the exact test "
      "proves stable reads 'inconclusive (sufficient test)', and so does a miss of paper "
      "000's (3) or (4) when (2), which they only serve to imply, holds; FAIL marks a real "
      "failure. The inverse-based designs are also checked on the raw ETFE of the "
      "identification experiment, without any model (classified with the exact test of the "
      "same stage).");
  Table t{"tab-stability",
          "Stability checks of each design on its own stage (true response).",
          {"variant", "check", "value", "bound", "worst at (Hz)", "verdict"},
          {},
          ""};
  Table ap{"tab-argument",
           "Exact closed-loop stability (argument principle).",
           {"variant", "stage", "unstable closed-loop poles", "open-loop poles outside",
            "grid points", "min |Delta| on the contour", "grid resolved", "verdict"},
           {},
           ""};
  Table data{"tab-stability-etfe",
             "The same small-gain conditions evaluated on the ETFE bins only.",
             {"variant", "check", "value", "bound", "worst at (Hz)", "verdict"},
             {},
             ""};
  const std::vector<PrintedTracking>& p0_rows = Paper000().table1;
  for (const VariantRun& vr : ctx.variants()) {
    ctx.Progress("stability", vr.variant);
    const PlantPreset pp = GetPlantPreset(vr.preset);
    const PlantModel pm = PlantModelFromSpec(pp.spec);
    const std::string base = "report/stability/" + vr.variant + "/";
    const ArgumentPrincipleResult a = ArgumentPrincipleTest(BuildLoop(vr.design, pm));
    std::vector<CheckResult> checks = SmallGainChecks(vr.design, pm.tf);
    ClassifyChecks(checks, a.stable);
    for (const CheckResult& c : checks) {
      t.rows.push_back({TextCell(vr.variant), TextCell(c.name),
                        ctx.Value(base + c.name + "/value", c.value, 4, c.message),
                        NumberCell(c.bound, 4), TextCell(Pretty(c.worst_freq_hz)),
                        CheckVerdictCell(c)});
      if (std::isfinite(c.worst_freq_hz))
        ctx.Value(base + c.name + "/worst_freq_hz", c.worst_freq_hz, 6);
      RecordVerdict(ctx, vr.variant + " " + c.name, c);
    }
    ap.rows.push_back({TextCell(vr.variant), TextCell(vr.preset),
                       ctx.Value(base + "argument/unstable_closed_loop", a.unstable_closed_loop, 4),
                       ctx.Value(base + "argument/unstable_open_loop", a.unstable_open_loop, 4),
                       ctx.Value(base + "argument/grid_points", a.grid_points, 8),
                       ctx.Value(base + "argument/min_abs_delta", a.min_abs_delta, 3),
                       TextCell(a.grid_ok ? "yes" : "no (phase step limit hit)"),
                       VerdictCell(a.stable)});
    if (!a.stable) ctx.failed_checks().push_back(vr.variant + ": closed loop unstable");
    const StageRun* run = ctx.Run(vr.preset);
    // Paper 000 checks its conditions on the ETFE bins too; so does the report, for its
    // comparison's designs.
    const bool paper000 =
        std::any_of(p0_rows.begin(), p0_rows.end(),
                    [&](const PrintedTracking& r) { return r.variant == vr.variant; });
    if (run && run->have_etfe && paper000) {
      // The ETFE measures the same stage, whose loop the exact test has just decided.
      std::vector<CheckResult> on_data = SmallGainChecksOnData(vr.design, run->etfe);
      ClassifyChecks(on_data, a.stable);
      for (const CheckResult& c : on_data) {
        data.rows.push_back({TextCell(vr.variant), TextCell(c.name),
                             ctx.Value(base + "etfe/" + c.name + "/value", c.value, 4, c.message),
                             NumberCell(c.bound, 4), TextCell(Pretty(c.worst_freq_hz)),
                             CheckVerdictCell(c)});
        RecordVerdict(ctx, vr.variant + " " + c.name + " on the ETFE", c);
      }
    }
  }
  sec.tables.push_back(std::move(t));
  sec.tables.push_back(std::move(ap));
  if (!data.rows.empty()) sec.tables.push_back(std::move(data));
}

void StageTracking(ReportContext& ctx) {
  const ReportConfig& cfg = ctx.config();
  Section& sec = ctx.doc().AddSection("tracking", "Tracking");
  std::string chains;  // each stage's 'sensor' condition, in registry order
  for (const std::string& stage : PlantPresetNames()) {
    const NoiseModel n = SensorConditions(stage).noise;
    chains += (chains.empty() ? "" : "; ") + stage + ": sigma " +
              FormatNumber(n.sensor_std_um * 1e3, 3) + " nm, ADC step " +
              FormatNumber(n.adc_lsb_um * 1e3, 3) + " nm";
  }
  sec.paragraphs.push_back(
      "Each controller tracks its paper's references in closed-loop simulation (y = p.Output(); "
      "u = c.Step(r, y); p.Step(u)) under two conditions: 'ideal' (the linear stage, no noise) "
      "and 'sensor' (the stage's measurement chain, plant/sensor.h: white noise from the "
      "sensor's noise density over the chain's noise bandwidth, and the ADC's step; " +
      chains +
      "; docs/plant-presets.md). The metrics are paper 000's (Sec. IV-C): e_max and "
      "e_rms in percent of the output range, over the last 5 of " +
      std::to_string(cfg.tracking_periods) + " periods; under 'sensor' each is the mean over " +
      std::to_string(DefaultResultsOptions{}.sensor_seeds) +
      " noise seeds from 7 (one realisation's e_rms scatters by 1.2-2.5 %), and the time "
      "plots show seed 7 (which the tables also cite when the verification set is off). The "
      "floor is a lower bound on e_rms that no error-driven LTI controller can "
      "beat under the same noise (verify/floor.h).");

  // Time plots and convergence, 'sensor' conditions as the verification set runs them.
  std::vector<std::pair<std::string, std::string>> runs;  // (stage, reference)
  for (const std::string& stage : PlantPresetNames())
    for (const std::string& r : ReferencesOf(stage, cfg.references)) runs.emplace_back(stage, r);
  Figure conv{"fig-convergence", "RMS error per period (convergence)", {}, 900, 480};
  Plot cp{"", "period", "e_rms of the period (um)", false, true, std::nullopt, std::nullopt,
          {}, {}};
  for (const auto& [preset, ref_text] : runs) {
    const ReferenceSpec ref = ParseReference(ref_text);
    const ClaimConditions cond = SensorConditions(preset);
    Figure f{"fig-tracking-" + ref.kind + "-" + FormatNumber(ref.freq_hz, 3) + "hz",
             "Tracking of " + ref_text + " on the " + preset + " stage (last 2 periods)",
             {},
             900,
             0};
    Plot py{"Output and reference",
            "time (ms)",
            "displacement (um)",
            false,
            false,
            std::nullopt,
            std::nullopt,
            {},
            {}};
    Plot pe{"Error r - y", "time (ms)",  "error (um)", false, false,
            std::nullopt,  std::nullopt, {},           {}};
    bool any = false;
    double floor_um = 0.0;
    std::vector<std::string> noise_dominated;
    for (const VariantRun& vr : ctx.variants()) {
      if (vr.preset != preset) continue;
      ctx.Progress("tracking", vr.variant + " " + ref_text);
      std::unique_ptr<Plant> p = std::make_unique<ModalPlant>(GetPlantPreset(preset).spec);
      p = WithNoise(std::move(p), {.std_um = cond.noise.sensor_std_um, .seed = 7});
      p = WithQuantization(std::move(p),
                           {.output_lsb_um = cond.noise.adc_lsb_um, .input_lsb_v = 0.0});
      auto c = MakeController(vr.design);
      SimulationOptions so;
      so.periods = cfg.tracking_periods;
      so.keep_signals = true;
      const SimulationResult s = Simulate(*c, *p, ref, so);
      const long n = std::lround(ReferencePeriodSamples(ref, vr.design.sample_period_s));
      const long start = std::max(0L, static_cast<long>(s.y.size()) - 2 * n);
      std::vector<double> t_ms, r, y, e;
      for (long i = start; i < static_cast<long>(s.y.size()); ++i) {
        t_ms.push_back((i - start) * vr.design.sample_period_s * 1e3);
        r.push_back(s.r[i]);
        y.push_back(s.y[i]);
        e.push_back(s.r[i] - s.y[i]);
      }
      const std::string stem = f.id + "-" + vr.variant;
      const std::string file =
          ctx.WriteCsvFile(stem + ".csv", {"t_ms", "r_um", "y_um", "e_um"}, {t_ms, r, y, e});
      if (!any) {
        // The noise floor (verify/floor.h) of this stage, reference and noise, as a band of
        // +- its rms behind the errors.
        const std::vector<double> r1(s.r.end() - n, s.r.end());
        const TrackingFloor fl = ComputeTrackingFloor(
            r1, ToTransferFunction(ModalDiscrete(GetPlantPreset(preset).spec)), cond.noise);
        const std::vector<double> lo(t_ms.size(), -fl.floor_um), hi(t_ms.size(), fl.floor_um);
        const std::string ff = ctx.WriteCsvFile(
            f.id + "-floor.csv", {"t_ms", "minus_floor_um", "floor_um"}, {t_ms, lo, hi});
        pe.series.push_back({ff, 1, 2,
                             "noise floor +-" + FormatNumber(fl.floor_um * 1e3, 3) + " nm",
                             "filledcurves", "fs solid 0.25 noborder lc rgb '#999999'", 3});
        floor_um = fl.floor_um;
        py.series.push_back({file, 1, 2, "reference", "lines", "lc rgb '#000000' lw 3"});
      }
      const bool dominated = s.metrics.e_rms_um < kNoiseDominatedOverFloor * floor_um;
      if (dominated) noise_dominated.push_back(vr.variant);
      py.series.push_back({file, 1, 3, vr.variant, "lines", VariantLineStyle(vr.variant, 1.5)});
      pe.series.push_back({file, 1, 4, vr.variant, "lines", VariantLineStyle(vr.variant, 1)});
      any = true;
      std::vector<double> k, per;
      for (size_t i = 0; i < s.metrics.period_e_rms_um.size(); ++i) {
        k.push_back(static_cast<double>(i + 1));
        per.push_back(std::max(s.metrics.period_e_rms_um[i], 1e-9));
      }
      const std::string fc = ctx.WriteCsvFile("fig-convergence-" + vr.variant + "-" + ref.kind +
                                                  "-" + FormatNumber(ref.freq_hz, 3) + "hz.csv",
                                              {"period", "e_rms_um"}, {k, per});
      cp.series.push_back({fc, 1, 2, vr.variant + ", " + ref_text, "linespoints",
                           VariantLineStyle(vr.variant, 1) + " pt " +
                               std::to_string(ReferencePointType(ref.kind)) + " ps 0.5"});
      // One realisation (seed 7, the verification set's first): what the tables cite when
      // the verification set is off (verification = false); without these, their e_max and
      // convergence cells read n/a.
      const std::string own = "report/tracking/" + preset + "/" + vr.variant + "/" + ref_text;
      ctx.Value(own + "/sensor/e_rms_pct", s.metrics.e_rms_pct, 4);
      ctx.Value(own + "/sensor/e_max_pct", s.metrics.e_max_pct, 4);
      ctx.Value(own + "/sensor/periods_to_converge", s.metrics.periods_to_converge, 4);
    }
    if (!any) continue;
    if (!noise_dominated.empty()) {
      std::string who;
      for (const std::string& v : noise_dominated) who += (who.empty() ? "" : ", ") + v;
      pe.title += " - noise-dominated: " + who + " (e_rms below " +
                  FormatNumber(kNoiseDominatedOverFloor, 3) + " x the floor)";
    }
    f.panels = {py, pe};
    sec.figures.push_back(ctx.AddFigure(
        f,
        "Reference and output (top) and error (bottom) over the last two periods, 'sensor' "
        "conditions (paper 000 Figs. 11-12; paper 002 Figs. 11-13)."));
  }
  // Paper 000 Table I.
  const Paper000Comparison& p0 = Paper000();
  const bool have000 = std::any_of(ctx.variants().begin(), ctx.variants().end(),
                                   [&](const VariantRun& v) { return v.preset == p0.stage; });
  if (have000) {
    const ReferenceSpec ref = ParseReference(p0.table1_reference);
    Table t{"tab-table1",
            "Paper 000 Table I: tracking of a +-" + FormatNumber(ref.amplitude_um, 3) + " um, " +
                FormatNumber(ref.freq_hz, 3) + " Hz " + ref.kind +
                " (N = " + std::to_string(GetPlantPreset(p0.stage).period_samples) +
                "), the paper's measured numbers beside the suite's.",
            {"control law", "paper e_max (%)", "paper e_rms (%)", "ideal e_max (%)",
             "ideal e_rms (%)", "sensor e_max (%)", "sensor e_rms (%)", "floor (%)"},
            {},
            "The verification set checks the 'sensor' numbers against the paper's within "
            "+-25 % (claims below)."};
    for (const PrintedTracking& r : p0.table1) {
      const std::string b = p0.stage + "/" + r.variant + "/" + p0.table1_reference + "/";
      t.rows.push_back(
          {TextCell(r.label), NumberCell(r.e_max_pct, 4), NumberCell(r.e_rms_pct, 4),
           ctx.Cite(b + "ideal/e_max_pct", 4), ctx.Cite(b + "ideal/e_rms_pct", 4),
           ctx.Cite(b + "sensor/e_max_pct", 4, "report/tracking/" + b + "sensor/e_max_pct"),
           ctx.Cite(b + "sensor/e_rms_pct", 4, "report/tracking/" + b + "sensor/e_rms_pct"),
           ctx.Cite(b + "sensor/floor_pct", 3)});
    }
    sec.tables.push_back(std::move(t));
  }
  const Paper002Comparison& p2 = Paper002();
  const bool have002 = std::any_of(ctx.variants().begin(), ctx.variants().end(),
                                   [&](const VariantRun& v) { return v.preset == p2.stage; });
  if (have002) {
    std::string order;
    for (const std::string& v : p2.best_first) order += (order.empty() ? "" : " < ") + v;
    std::string refs;
    for (const std::string& r : p2.references) refs += (refs.empty() ? "" : ", ") + r;
    Table t{"tab-paper002",
            "Paper 002 comparison: " + refs +
                " (N = " + std::to_string(GetPlantPreset(p2.stage).period_samples) +
                "). The paper shows the ordering " + order +
                " in its Figs. 11-13 but prints no numbers.",
            {"controller", "reference", "ideal e_max (%)", "ideal e_rms (%)", "sensor e_max (%)",
             "sensor e_rms (%)", "sensor e_rms / floor", "periods to converge (sensor)"},
            {},
            ""};
    for (const VariantRun& vr : ctx.variants()) {
      if (vr.preset != p2.stage) continue;
      for (const std::string& ref : ReferencesOf(vr.preset, cfg.references)) {
        const std::string b = p2.stage + "/" + vr.variant + "/" + ref + "/";
        t.rows.push_back(
            {TextCell(vr.variant), TextCell(ref), ctx.Cite(b + "ideal/e_max_pct", 4),
             ctx.Cite(b + "ideal/e_rms_pct", 4),
             ctx.Cite(b + "sensor/e_max_pct", 4, "report/tracking/" + b + "sensor/e_max_pct"),
             ctx.Cite(b + "sensor/e_rms_pct", 4, "report/tracking/" + b + "sensor/e_rms_pct"),
             ctx.Cite(b + "sensor/e_rms_over_floor", 3),
             ctx.Cite(b + "sensor/periods_to_converge", 4,
                      "report/tracking/" + b + "sensor/periods_to_converge")});
      }
    }
    sec.tables.push_back(std::move(t));
  }
  // The papers' claims as checked by the verification set.
  {
    Table t{"tab-claims",
            "The papers' claims as named checks (verify/claims.h).",
            {"claim", "value", "standard error", "holds"},
            {},
            "Under 'sensor' a value is the mean over 16 noise seeds, and the claim holds only "
            "if the mean +- 2 standard errors lies inside its bounds; noise-free values are "
            "exact."};
    auto ends_with = [](const std::string& id, const std::string& tail) {
      return id.size() > tail.size() && id.compare(id.size() - tail.size(), tail.size(), tail) == 0;
    };
    for (const ResultValue& v : ctx.results().results) {
      if (v.id.rfind("claim/", 0) != 0 || v.id.size() < 6) continue;
      if (ends_with(v.id, "/holds") || ends_with(v.id, "/standard_error")) continue;
      const ResultValue* holds = ctx.Find(v.id + "/holds");
      const bool has_se = ctx.Find(v.id + "/standard_error") != nullptr;
      std::string desc = v.note.substr(0, v.note.find(';'));
      t.rows.push_back({TextCell(v.id.substr(6) + (desc.empty() ? "" : " (" + desc + ")")),
                        ctx.Cite(v.id, 4),
                        has_se ? ctx.Cite(v.id + "/standard_error", 2) : TextCell("exact"),
                        holds ? VerdictCell(holds->value > 0.5) : TextCell("n/a")});
      if (holds && holds->value <= 0.5) ctx.failed_checks().push_back(v.id);
    }
    if (!t.rows.empty()) sec.tables.push_back(std::move(t));
  }

  if (!cp.series.empty()) {
    conv.panels = {cp};
    sec.figures.push_back(ctx.AddFigure(
        conv,
        "RMS tracking error of every period from the start: the repetitive controllers "
        "learn over the periods; pid-notch does not."));
  }
}

void StageRobustness(ReportContext& ctx) {
  const ReportConfig& cfg = ctx.config();
  Section& sec = ctx.doc().AddSection("robustness", "Robustness");
  if (!cfg.sweep) {
    sec.notes.push_back(
        "The robustness sweep is disabled in this configuration ([sweep] enabled = false).");
    return;
  }
  SweepSpec s;
  s.variants.clear();
  for (const VariantRun& v : ctx.variants()) s.variants.push_back(v.variant);
  if (s.variants.empty()) return;
  const int n = cfg.sweep_points;
  s.freq_scales.clear();
  s.zeta_scales.clear();
  for (int i = 0; i < n; ++i) {
    const double x = n == 1 ? 0.0 : static_cast<double>(i) / (n - 1);
    s.freq_scales.push_back(0.8 + 0.4 * x);           // resonance +-20 %
    s.zeta_scales.push_back(std::pow(4.0, x) * 0.5);  // damping x0.5 .. x2
  }
  s.gain_scales = {1.0};
  s.extra_delays = {0};
  s.noise_std_um = {0.0};
  s.periods = 12;
  sec.paragraphs.push_back(
      "Each preset design runs against perturbed stages: first-mode frequency x0.8 to x1.2 "
      "and damping x0.5 to x2 (" +
      std::to_string(n) + " x " + std::to_string(n) +
      " grid per variant), exact stability by the argument principle and e_rms by simulation "
      "over " +
      std::to_string(s.periods) +
      " periods (verify/sweep.h; `rcbench sweep` runs "
      "the full sweep with gain, delay and noise axes and sharding).");
  ctx.Progress("robustness", std::to_string(EnumerateSweep(s).size()) + " points");
  const std::vector<SweepRow> rows = RunSweep(s, {.index = 0, .count = 1}, 0);
  Table t{"tab-robustness",
          "Robustness over the resonance-frequency x damping grid.",
          {"variant", "points", "stable points", "worst e_rms over stable points (%)"},
          {},
          ""};
  for (const SweepSummary& m : SummariseSweep(rows)) {
    const std::string b = "report/robustness/" + m.variant + "/";
    const Cell worst = m.stable_points > 0 ? ctx.Value(b + "worst_e_rms_pct", m.worst_e_rms_pct, 4)
                                           : TextCell("none stable");
    t.rows.push_back({TextCell(m.variant), NumberCell(m.points, 4),
                      ctx.Value(b + "stable_points", m.stable_points, 4), worst});
  }
  sec.tables.push_back(std::move(t));
  // Map: one panel per variant, e_rms (log colour) over the grid, unstable points marked;
  // one colour range for every panel, so that a colour means the same e_rms in each.
  double e_lo = std::numeric_limits<double>::infinity(), e_hi = 0.0;
  for (const SweepRow& r : rows)
    if (r.stable && std::isfinite(r.e_rms_pct)) {
      e_lo = std::min(e_lo, std::max(r.e_rms_pct, kMapFloorPct));
      e_hi = std::max(e_hi, std::max(r.e_rms_pct, kMapFloorPct));
    }
  if (e_hi <= e_lo) e_hi = e_lo * 10.0;  // one value (or none): a decade around it
  Figure f{"fig-robustness", "Robustness maps: e_rms (%) over resonance and damping", {}, 900, 0};
  for (const std::string& v : s.variants) {
    std::vector<double> fx, zx, e, ux, uz;
    for (const SweepRow& r : rows) {
      if (r.point.variant != v) continue;
      if (r.stable && std::isfinite(r.e_rms_pct)) {
        fx.push_back(r.point.freq_scale);
        zx.push_back(r.point.zeta_scale);
        e.push_back(std::max(r.e_rms_pct, kMapFloorPct));
      } else {
        ux.push_back(r.point.freq_scale);
        uz.push_back(r.point.zeta_scale);
      }
    }
    const std::string fs = ctx.WriteCsvFile("fig-robustness-" + v + "-stable.csv",
                                            {"freq_scale", "zeta_scale", "e_rms_pct"}, {fx, zx, e});
    const std::string fu = ctx.WriteCsvFile("fig-robustness-" + v + "-unstable.csv",
                                            {"freq_scale", "zeta_scale"}, {ux, uz});
    Plot p{v,
           "resonance frequency scale",
           "damping scale",
           false,
           true,
           std::pair{0.75, 1.25},
           std::pair{0.4, 2.5},
           {},
           {"set key off", "set cblabel 'e_rms (%)'", "set palette rgbformulae 22,13,-31",
            "set logscale cb",
            "set cbrange [" + FormatShortest(e_lo) + ":" + FormatShortest(e_hi) + "]"}};
    if (!fx.empty())
      p.series.push_back({fs, 1, 2, "stable (colour: e_rms, one scale for all variants)", "points",
                          "pt 5 ps 3 lc palette", 3});
    if (!ux.empty())
      p.series.push_back({fu, 1, 2, "unstable", "points", "pt 2 ps 2.5 lw 2 lc rgb 'black'"});
    f.panels.push_back(p);
  }
  f.height_px = 340 * static_cast<int>(f.panels.size()) + 60;
  sec.figures.push_back(ctx.AddFigure(
      f,
      "Each square is a perturbed stage the design was run on, coloured by e_rms on one "
      "logarithmic scale shared by all variants; crosses are perturbations that make the "
      "closed loop unstable, so the boundary between squares and crosses is the stability "
      "boundary."));
}

}  // namespace rcbench
