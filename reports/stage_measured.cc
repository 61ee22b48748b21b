// The measured-data pipeline (rcbench report --data | --etfe | --model): the whole
// comparison on the user's plant. Identification (ETFE with its variance, Welch beside it,
// the rational fit with its order searched), a design of every variant by the rules of
// docs/measured.md written as designs/<variant>.json and .h, exact stability on the fit,
// small-gain on the raw bins, margins, and the predicted tracking on the fit with and
// without the measured noise level.
#include "reports/stage_measured.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>

#include "io/atomic_file.h"
#include "io/input_error.h"
#include "plant/decorators.h"
#include "plant/lti_plant.h"
#include "plant/presets.h"
#include "plant/rational_fit.h"
#include "plant/welch.h"
#include "reports/context.h"
#include "reports/util.h"
#include "reports/variant_style.h"
#include "variants/c_export.h"
#include "variants/design_file.h"
#include "variants/registry.h"
#include "verify/argument_principle.h"
#include "verify/floor.h"
#include "verify/loop.h"
#include "verify/simulate.h"
#include "verify/stability.h"
#include "verify/verdict.h"

namespace rcbench {
namespace {

// The fit's band: every bin up to Nyquist, as `rcbench fit` with no --max-freq-hz, so that
// the report makes fit's order choice (a plant's modes can sit close to Nyquist: hdd-pzt's
// at 40-46 kHz of 50.4 kHz).
constexpr double kFitBandFractionOfRate = 0.5;
// A design whose error with the measured noise exceeds its noise-free error by this factor
// is limited by the noise, not by its own learning (for the ranking's reason).
constexpr double kNoiseLimitedRatio = 2.0;
// Seed stream of the noise in the predicted tracking (reports/util.h DeriveSeed).
constexpr const char* kNoiseSeedStream = "measured/noise";

struct MeasuredDesign {
  ControllerDesign design;
  bool stable = false;  // exact test on the model
  double min_abs_delta = 0.0;
};

struct Pipeline {
  MeasuredInput in;
  double ts = 0.0;
  int n = 0;
  TransferFunction model;
  std::string model_text;  // "order 16/16, delay 1, BIC ..." or "given (model.json)"
  std::vector<MeasuredDesign> designs;
  std::vector<std::string> references;
};

// The resonance with the largest |G| of the model among its lightly damped pole pairs.
ModelCharacteristics::Resonance Dominant(const TransferFunction& g,
                                         const ModelCharacteristics& mc) {
  ModelCharacteristics::Resonance best = mc.resonances.front();
  double peak = 0.0;
  for (const auto& r : mc.resonances) {
    const double m = std::abs(g.AtHz(r.freq_hz));
    if (m > peak) peak = m, best = r;
  }
  return best;
}

void Identification(ReportContext& ctx, Pipeline& p) {
  Section& sec = ctx.doc().AddSection("data", "The measured plant: identification");
  const MeasuredInput& in = p.in;
  const FrequencyResponseData& g = in.response;
  sec.paragraphs.push_back(
      "The pipeline on the user's plant: " + in.description + " from " + in.source + ", N = " +
      std::to_string(p.n) + " samples per period at " + FormatNumber(in.sample_rate_hz, 10) +
      " Hz (reference fundamental fs/N = " + FormatNumber(in.sample_rate_hz / p.n, 6) +
      " Hz). Output noise: " +
      (in.noise_std > 0 ? FormatNumber(in.noise_std, 4) + ", " : std::string()) + in.noise_method +
      ".");
  RationalFitResult fit;
  const double band_hz = kFitBandFractionOfRate * in.sample_rate_hz;
  if (in.model) {
    p.model = *in.model;
    p.model_text = "given (" + ctx.config().data_model + ")";
  } else {
    RationalFitOptions fo;  // orders searched by BIC, as `rcbench fit` does
    fo.max_freq_hz = 0.0;   // every bin (band_hz is Nyquist)
    fo.max_delay = std::min(fo.max_delay, MaxSearchDelay(p.n));  // delays alias past N/2
    // A sampled plant has no feedthrough (ZOH: y[n] is read before u[n] acts), and the
    // simulation and the exact test need none: the delay search starts at one sample.
    fo.min_delay = 1;
    try {
      fit = FitRational(g, fo);
    } catch (const std::invalid_argument& e) {
      throw InputError(in.source, 0, "period_samples",
                       "N = " + std::to_string(p.n) + " gives " + std::to_string(g.size()) +
                           " response bins, too few for the rational fit: " + e.what());
    }
    if (!fit.success)
      throw InputError(
          in.source, 0, "response",
          "the rational fit of the response failed (" + fit.termination + "): " + fit.message);
    p.model = fit.model;
    p.model_text = "fitted, orders " + std::to_string(fit.num_order) + "/" +
                   std::to_string(fit.den_order) + ", delay " + std::to_string(fit.delay) +
                   " (BIC search, " + fit.termination + ")";
  }
  const ModelCharacteristics mc = Characterize(p.model);
  if (!mc.stable)
    throw InputError(in.source, 0, "model",
                     "is unstable (spectral radius " + FormatNumber(mc.spectral_radius, 6) +
                         "): the designs need a stable plant model");
  Table ft{"tab-data-fit",
           "The model the designs and predictions use, against the measured response.",
           {"bins", "model", "fit %", "max rel. error", "first resonance (Hz)", "damping",
            "dominant resonance (Hz)", "DC gain"},
           {},
           ""};
  const double f1 = mc.resonances.empty() ? 0.2 * in.sample_rate_hz : mc.resonances[0].freq_hz;
  const double z1 = mc.resonances.empty() ? 0.01 : mc.resonances[0].zeta;
  const double fd = mc.resonances.empty() ? f1 : Dominant(p.model, mc).freq_hz;
  ft.rows.push_back(
      {ctx.Value("report/data/etfe_bins", g.size(), 6), TextCell(p.model_text),
       in.model ? TextCell("") : ctx.Value("report/data/fit_percent", fit.fit_percent, 4),
       ctx.Value("report/data/fit_max_rel_error", MaxRelativeError(p.model, g, band_hz), 3),
       ctx.Value("report/data/first_resonance_hz", f1, 5), ctx.Value("report/data/zeta", z1, 3),
       ctx.Value("report/data/dominant_resonance_hz", fd, 5),
       ctx.Value("report/data/dc_gain", mc.dc_gain, 4)});
  if (in.noise_std > 0) ctx.Value("report/data/noise_std", in.noise_std, 4, in.noise_method);
  sec.tables.push_back(std::move(ft));

  const std::vector<double> grid = ResponseGridHz(p.ts, 1500);
  std::vector<Complex> fr(grid.size());
  for (size_t i = 0; i < grid.size(); ++i) fr[i] = p.model.AtHz(grid[i]);
  const std::string fe = ctx.WriteResponseCsv("fig-data-etfe.csv", g.freq_hz, g.value);
  const std::string ff = ctx.WriteResponseCsv("fig-data-fit.csv", grid, fr);
  Figure f{"fig-data-plant", "Measured response, Welch estimate and model", {}, 900, 0};
  const std::pair<double, double> xr{grid.front(), grid.back()};
  Plot mag{"Magnitude", "frequency (Hz)", "|G| (dB)", true, false, xr, std::nullopt, {}, {}};
  mag.series = {{fe, 1, 4, in.response_measured ? "ETFE" : "model on the N-bin grid", "points",
                 "lt 1 pt 7 ps 0.5"}};
  std::string welch_note;
  if (!in.u.empty()) {
    // Welch's H1 on segments of N samples: its bins are the ETFE's, its variance from the
    // coherence (plant/welch.h), beside the periodic estimate.
    const FrequencyResponseData w = WelchH1(
        in.u, in.y, {.segment_samples = p.n, .overlap_fraction = 0.5, .sample_period_s = p.ts});
    const std::string fw = ctx.WriteResponseCsv("fig-data-welch.csv", w.freq_hz, w.value);
    mag.series.push_back({fw, 1, 4, "Welch H1 (Hann, 50 %)", "lines", "lt 3"});
    double worst = 0.0;
    for (size_t k = 0; k < std::min(w.size(), g.size()); ++k)
      if (w.freq_hz[k] <= band_hz && g.freq_hz[k] == w.freq_hz[k])
        worst = std::max(worst, std::abs(w.value[k] - g.value[k]) / std::abs(g.value[k]));
    welch_note =
        " Welch's H1 on segments of N samples (Hann window, 50 % overlap) is beside it; "
        "its largest relative difference from the ETFE in the fit band is " +
        FormatNumber(worst, 3) +
        " (Welch's window leaks between the bins that the periodic ETFE keeps apart).";
    ctx.Value("report/data/welch_max_rel_diff", worst, 3);
  }
  mag.series.push_back({ff, 1, 4, "model", "lines", "lt 2"});
  f.panels = {mag, PhasePanelOf(mag)};
  sec.figures.push_back(ctx.AddFigure(
      f, "The measured response, the model the designs use (" + p.model_text + ")." + welch_note));

  // Residual against the response, with the response's own noise level beside it.
  std::vector<double> rel(g.size()), sig(g.size());
  for (size_t k = 0; k < g.size(); ++k) {
    const double m = std::max(std::abs(g.value[k]), 1e-300);
    rel[k] = std::max(std::abs(p.model.AtHz(g.freq_hz[k]) - g.value[k]) / m, 1e-12);
    sig[k] = std::max(std::sqrt(g.variance.empty() ? 0.0 : g.variance[k]) / m, 1e-12);
  }
  const std::string fres = ctx.WriteCsvFile(
      "fig-data-residual.csv", {"freq_hz", "rel_residual", "rel_sigma"}, {g.freq_hz, rel, sig});
  Figure r{"fig-data-residual", "Model residual against the measured response", {}, 900, 420};
  Plot rp{"", "frequency (Hz)", "relative to |G|", true, true, xr, std::nullopt, {}, {}};
  rp.series = {{fres, 1, 2, "|G_model - G_data| / |G_data|", "points", "pt 7 ps 0.5"},
               {fres, 1, 3, "ETFE standard deviation / |G_data|", "lines", "lt 3"}};
  rp.commands = {"set arrow from " + FormatNumber(band_hz, 8) + ", graph 0 to " +
                 FormatNumber(band_hz, 8) + ", graph 1 nohead dt 2"};
  r.panels = {rp};
  sec.figures.push_back(
      ctx.AddFigure(r,
                    "Relative residual of the model on every bin, and the response's own standard "
                    "deviation (from its variance); the dashed line is the fit band's edge."));
}

void Designs(ReportContext& ctx, Pipeline& p) {
  Section& sec = ctx.doc().AddSection("data-designs", "Designs for the measured plant");
  const ModelCharacteristics mc = Characterize(p.model);
  MeasuredPlant m;
  m.etfe = &p.in.response;
  m.fitted_model = &p.model;
  m.sample_period_s = p.ts;
  m.period_samples = p.n;
  m.first_mode_hz = mc.resonances.empty() ? 0.2 / p.ts : mc.resonances.front().freq_hz;
  m.first_mode_zeta =
      mc.resonances.empty() ? 0.01 : std::clamp(mc.resonances.front().zeta, 1e-4, 0.5);
  if (!mc.resonances.empty()) {
    const ModelCharacteristics::Resonance d = Dominant(p.model, mc);
    m.dominant_mode_hz = d.freq_hz;
    m.dominant_mode_zeta = std::clamp(d.zeta, 1e-4, 0.5);
  }
  sec.paragraphs.push_back(
      "Each variant designed for this plant by its rule (docs/measured.md): the notch on the "
      "model's resonance, the Q, H and H1 cut-offs set from the first resonance (" +
      FormatNumber(m.first_mode_hz, 5) +
      " Hz) and Nyquist, the FIR inverse from the measured "
      "response, ZPETC from the model. Each design is in designs/<variant>.json "
      "(`rcbench verify --design`, `rcbench export`) with its C99 header designs/<variant>.h.");
  std::filesystem::create_directories(ctx.dir() + "/designs");
  Table t{"tab-data-designs",
          "The designs written for this plant.",
          {"variant", "structure", "coefficients", "design file", "C header"},
          {},
          ""};
  for (const std::string& v : ctx.config().variants) {
    ControllerDesign d;
    try {  // a variant this N or rate does not admit (odd-harmonic-rc: N odd) is noted
      d = FindVariant(v).design_from_data(m);
    } catch (const std::invalid_argument& e) {
      ctx.Unavailable(sec, v + " has no design from this data: " + e.what());
      continue;
    }
    const std::string json = "designs/" + v + ".json";
    WriteDesignFile(ctx.dir() + "/" + json, d);
    std::string header = "designs/" + v + ".h";
    try {
      std::string prefix = v;
      std::replace(prefix.begin(), prefix.end(), '-', '_');
      WriteFileAtomic(ctx.dir() + "/" + header, ExportC(d, {.prefix = prefix}));
    } catch (const std::invalid_argument& e) {
      sec.notes.push_back(v + ": no C header: " + e.what());
      header = "";
    }
    std::size_t coeffs = 0;
    for (const NamedBlock& b : d.blocks) coeffs += b.tf.num.size() + b.tf.den.size() - 1;
    t.rows.push_back({TextCell(v), TextCell(d.structure),
                      ctx.Value("report/data/" + v + "/coefficients", coeffs, 8), TextCell(json),
                      TextCell(header)});
    p.designs.push_back({std::move(d)});
  }
  sec.tables.push_back(std::move(t));
}

void Stability(ReportContext& ctx, Pipeline& p) {
  Section& sec = ctx.doc().AddSection("data-stability", "Stability on the measured plant");
  sec.paragraphs.push_back(
      "Exact closed-loop stability of each design on the model (the argument principle on the "
      "loop's return difference, verify/argument_principle.h); min |Delta| is the distance of "
      "its Nyquist curve from 0 (1 for no feedback at all). The gain and phase margins are "
      "those of the feedback part (the blocks C, PID, D and N in series with the model), for "
      "the structures that have one. The small-gain conditions are then evaluated on the "
      "model and on the raw measured bins (no model).");
  Table et{
      "tab-data-exact",
      "Exact stability on the model and margins.",
      {"variant", "stable", "unstable poles", "min |Delta|", "gain margin", "phase margin (deg)"},
      {},
      ""};
  Table ct{"tab-data-checks",
           "Small-gain conditions on the model and on the measured bins.",
           {"variant", "on", "check", "value", "bound", "worst at (Hz)", "verdict"},
           {},
           ""};
  std::vector<double> idx, worst_model;
  std::string xtics;
  PlantModel pm{.tf = p.model, .ss = std::nullopt};
  for (MeasuredDesign& md : p.designs) {
    const ControllerDesign& d = md.design;
    const std::string id = "report/data/" + d.variant + "/";
    ctx.Progress("data", "stability of " + d.variant);
    const ArgumentPrincipleResult ap = ArgumentPrincipleTest(BuildLoop(d, pm));
    md.stable = ap.stable;
    md.min_abs_delta = ap.min_abs_delta;
    TransferFunction fb;
    bool have_fb = false;
    for (const NamedBlock& b : d.blocks)
      if (b.name == "C" || b.name == "PID" || b.name == "D" || b.name == "N") {
        fb = have_fb ? Series(fb, b.tf) : b.tf;
        have_fb = true;
      }
    Cell gm = TextCell("n/a"), pmg = TextCell("n/a");
    if (have_fb && ap.stable) {
      const Margins mg = LoopMargins(Series(fb, p.model));
      gm = ctx.Value(id + "gain_margin", mg.gain_margin, 4);
      pmg = ctx.Value(id + "phase_margin_deg", mg.phase_margin_deg, 4);
    }
    et.rows.push_back({TextCell(d.variant), ctx.Value(id + "stable", ap.stable ? 1 : 0, 1),
                       NumberCell(ap.unstable_closed_loop, 3),
                       ctx.Value(id + "min_abs_delta", ap.min_abs_delta, 4), gm, pmg});
    if (!ap.stable) ctx.failed_checks().push_back(d.variant + " is not stable on the model");
    std::vector<CheckResult> on_model = SmallGainChecks(d, p.model);
    ClassifyChecks(on_model, ap.stable);
    double worst = 0.0;
    for (const CheckResult& c : on_model) {
      if (!c.informational) worst = std::max(worst, c.value / c.bound);
      ct.rows.push_back(
          {TextCell(d.variant), TextCell("model"), TextCell(c.name),
           ctx.Value(id + "model/" + c.name, c.value, 4, c.message), NumberCell(c.bound, 4),
           TextCell(std::isfinite(c.worst_freq_hz) ? FormatNumber(c.worst_freq_hz, 5) : ""),
           CheckVerdictCell(c)});
      if (c.verdict == Verdict::kInconclusive)
        ctx.inconclusive_checks().push_back(d.variant + " " + c.name + " on the model");
    }
    std::vector<CheckResult> on_data = SmallGainChecksOnData(d, p.in.response);
    ClassifyChecks(on_data, ap.stable);
    for (const CheckResult& c : on_data) {
      ct.rows.push_back(
          {TextCell(d.variant), TextCell(p.in.response_measured ? "bins" : "model bins"),
           TextCell(c.name), ctx.Value(id + c.name, c.value, 4, c.message), NumberCell(c.bound, 4),
           TextCell(std::isfinite(c.worst_freq_hz) ? FormatNumber(c.worst_freq_hz, 5) : ""),
           CheckVerdictCell(c)});
      if (c.verdict == Verdict::kFail)
        ctx.failed_checks().push_back(d.variant + " " + c.name + " on the measured bins");
    }
    idx.push_back(static_cast<double>(idx.size() + 1));
    worst_model.push_back(worst);
    xtics +=
        (xtics.empty() ? "" : ", ") + GnuplotQuote(d.variant) + " " + std::to_string(idx.size());
  }
  sec.tables.push_back(std::move(et));
  sec.tables.push_back(std::move(ct));
  if (idx.empty()) return;
  // A condition with no finite value (an unstable part) is drawn at the top of the plot.
  double top = 1.2;
  for (double w : worst_model)
    if (std::isfinite(w)) top = std::max(top, 1.1 * w);
  for (double& w : worst_model)
    if (!std::isfinite(w)) w = top;
  const std::string file =
      ctx.WriteCsvFile("fig-data-margins.csv", {"index", "worst_condition"}, {idx, worst_model});
  Figure f{"fig-data-margins", "Small-gain conditions on the model", {}, 900, 420};
  Plot pl{"",
          "",
          "largest value / bound",
          false,
          false,
          std::pair{0.3, idx.size() + 0.7},
          std::pair{0.0, top},
          {{file, 1, 2, "", "boxes", "fs solid 0.6 lc rgb '#1f77b4'"}},
          {"set xtics (" + xtics + ")", "set boxwidth 0.6", "set key off",
           "set arrow from graph 0, first 1 to graph 1, first 1 nohead dt 2"}};
  f.panels = {pl};
  sec.figures.push_back(ctx.AddFigure(
      f,
      "The largest small-gain condition of each design on the model, as a fraction of its "
      "bound (below the dashed line: the sufficient condition holds; one with no finite "
      "value is drawn at the top)."));
}

// Bode plots of each design and its loop on the model: C(z) (ControllerLaw), L = C G on the
// model's grid and on the measured bins, S = E/R from the loop as the structure wires it
// (verify/loop.h BuildLoop, verify/floor.h SensitivityAt) and T = 1 - S = Y/R.
void Loops(ReportContext& ctx, const Pipeline& p) {
  Section& sec = ctx.doc().AddSection("data-loops", "Designs and loops on the measured plant");
  const double fs = p.in.sample_rate_hz;
  // The grid: omega_k = 2 pi k / M, M = kLoopGridPointsPerBin N, k = 1 .. M/2: the harmonics
  // of fs/N and the points between them (at 4 per bin the midpoint, where z^-N = -1).
  const int m = kLoopGridPointsPerBin * p.n;
  std::vector<double> f, w;
  for (int k = 1; k <= m / 2; ++k) {
    w.push_back(2.0 * std::numbers::pi * k / m);
    f.push_back(fs * k / m);
  }
  sec.paragraphs.push_back(
      "Each design's controller C(z) (the structure's law), the loop gain L = C G on the model "
      "and on the measured bins (C at each bin times the measured response), the sensitivity "
      "S = E/R of the loop as its structure wires it and T = Y/R = 1 - S. An RC loop is "
      "N-periodic in frequency: the grid has " +
      std::to_string(kLoopGridPointsPerBin) +
      " points per harmonic spacing fs/N = " + FormatNumber(fs / p.n, 6) +
      " Hz (the harmonics, where |S| has its notches, the quarter points and the midpoints "
      "between harmonics, where its comb peaks), " +
      std::to_string(f.size()) +
      " frequencies up to Nyquist. Peaks are the grid's largest values; ids "
      "report/data/<variant>/s_peak_db, s_peak_hz, t_peak_db, t_peak_hz.");
  const std::vector<Complex> gw = UniformResponse(p.model, m);
  const FrequencyResponseData& g = p.in.response;
  Table t{"tab-data-loops",
          "Sensitivity and complementary sensitivity peaks of each loop on the model.",
          {"variant", "peak |S| (dB)", "at (Hz)", "peak |T| (dB)", "at (Hz)"},
          {},
          ""};
  const PlantModel pm{.tf = p.model, .ss = std::nullopt};
  for (const MeasuredDesign& md : p.designs) {
    const ControllerDesign& d = md.design;
    ctx.Progress("data", "loops of " + d.variant);
    const TransferFunction c = ControllerLaw(d);
    const std::vector<Complex> cw = UniformResponse(c, m);
    const LoopModel loop = BuildLoop(d, pm);
    std::vector<Complex> cv(f.size()), lv(f.size());
    std::vector<double> s_db(f.size()), t_db(f.size());
    std::size_t s_at = 0, t_at = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      cv[i] = cw[i + 1];
      lv[i] = cw[i + 1] * gw[i + 1];
      const Complex s = SensitivityAt(loop, w[i]);
      s_db[i] = 20.0 * std::log10(std::max(std::abs(s), 1e-15));
      t_db[i] = 20.0 * std::log10(std::max(std::abs(1.0 - s), 1e-15));
      if (s_db[i] > s_db[s_at]) s_at = i;
      if (t_db[i] > t_db[t_at]) t_at = i;
    }
    std::vector<Complex> lb(g.size());
    for (std::size_t k = 0; k < g.size(); ++k)
      lb[k] = c.AtOmega(2.0 * std::numbers::pi * g.freq_hz[k] / fs) * g.value[k];
    const std::string stem = "fig-data-loop-" + d.variant;
    const std::string fc = ctx.WriteResponseCsv(stem + "-c.csv", f, cv);
    const std::string fl = ctx.WriteResponseCsv(stem + "-l.csv", f, lv);
    const std::string fb = ctx.WriteResponseCsv(stem + "-l-bins.csv", g.freq_hz, lb);
    const std::string fst =
        ctx.WriteCsvFile(stem + "-st.csv", {"freq_hz", "s_db", "t_db"}, {f, s_db, t_db});
    const std::string id = "report/data/" + d.variant + "/";
    t.rows.push_back({TextCell(d.variant), ctx.Value(id + "s_peak_db", s_db[s_at], 4),
                      ctx.Value(id + "s_peak_hz", f[s_at], 6),
                      ctx.Value(id + "t_peak_db", t_db[t_at], 4),
                      ctx.Value(id + "t_peak_hz", f[t_at], 6)});
    const std::pair<double, double> xr{f.front(), f.back()};
    // A magnitude panel in dB over the loop grid, log frequency axis.
    auto db_panel = [&xr](const std::string& title) {
      return Plot{title, "frequency (Hz)", "magnitude (dB)", true, false, xr, std::nullopt, {}, {}};
    };
    Plot mag = db_panel("Controller and loop gain");
    mag.series = {
        {fc, 1, 4, "C(z)", "lines", "lt 1"},
        {fl, 1, 4, "L = C G (model)", "lines", "lt 2"},
        {fb, 1, 4, p.in.response_measured ? "L = C G (measured bins)" : "L = C G (model bins)",
         "points", "lt 3 pt 7 ps 0.4"}};
    Plot st = db_panel("Sensitivity S and complementary sensitivity T");
    st.series = {{fst, 1, 2, "S = E/R", "lines", "lt 1"}, {fst, 1, 3, "T = Y/R", "lines", "lt 2"}};
    const std::string guide_db = FormatNumber(20.0 * std::log10(kSensitivityPeakGuideline), 6);
    st.commands = {"set arrow from graph 0, first " + guide_db + " to graph 1, first " + guide_db +
                   " nohead dt 2"};
    Figure fig{stem, "Design and loop of " + d.variant, {mag, PhasePanelOf(mag), st}, 900, 1100};
    sec.figures.push_back(ctx.AddFigure(
        fig, d.variant + (md.stable ? "" : " (NOT stable on the model)") +
                 ": C(z), L = C G on the model and on the measured bins, and the loop's S and "
                 "T on the model; the dashed line is |S| = " +
                 FormatNumber(20.0 * std::log10(kSensitivityPeakGuideline), 3) +
                 " dB (a modulus margin of 0.5)."));
  }
  sec.tables.push_back(std::move(t));
}

void Tracking(ReportContext& ctx, Pipeline& p) {
  Section& sec = ctx.doc().AddSection("data-tracking", "Predicted tracking on the measured plant");
  const ReportConfig& cfg = ctx.config();
  const bool noisy = p.in.noise_std > 0;
  sec.paragraphs.push_back(
      "Closed-loop simulation of each design on the model (verify/simulate.h), " +
      std::to_string(cfg.tracking_periods) + " periods, metrics over the last " +
      std::to_string(MetricOptions{}.metric_periods) + "; " +
      (noisy ? "again with white output noise of the measured level " +
                   FormatNumber(p.in.noise_std, 4) + " (" + p.in.noise_method + ")"
             : "the noise level is " + p.in.noise_method) +
      ". Results ids: report/data/<variant>/<reference>/e_rms_pct and .../noise/e_rms_pct.");
  Table t{
      "tab-data-tracking",
      "Predicted tracking error (percent of the reference's range).",
      {"variant", "reference", "e_rms %", "e_max %", "e_rms % with noise", "converged (period)"},
      {},
      ""};
  int fig = 0;
  for (const std::string& text : p.references) {
    const ReferenceSpec ref = ParseReference(text);
    ++fig;
    const long per = std::lround(ReferencePeriodSamples(ref, p.ts));
    std::vector<std::string> header{"t_s", "r"};
    std::vector<std::vector<double>> time_cols(2), period_cols(1);
    std::vector<std::string> period_header{"period"};
    Plot te{"Tracking error over the last period",
            "time (s)",
            "e = r - y (um)",
            false,
            false,
            std::nullopt,
            std::nullopt,
            {},
            {}};
    Plot pe{"Error per period",
            "period",
            "e_rms per period (um)",
            false,
            true,
            std::nullopt,
            std::nullopt,
            {},
            {}};
    const std::string tf = "fig-data-time-" + std::to_string(fig) + ".csv";
    const std::string pf = "fig-data-periods-" + std::to_string(fig) + ".csv";
    for (const MeasuredDesign& md : p.designs) {
      const ControllerDesign& d = md.design;
      ctx.Progress("data", "tracking " + d.variant + " " + text);
      const std::string id = "report/data/" + d.variant + "/" + text + "/";
      SimulationOptions so;
      so.periods = cfg.tracking_periods;
      so.keep_signals = true;
      auto c = MakeController(d);
      LtiPlant plant(p.model);
      const SimulationResult s = Simulate(*c, plant, ref, so);
      Cell noise_cell = TextCell("n/a");
      if (noisy) {
        auto np =
            WithNoise(std::make_unique<LtiPlant>(p.model),
                      {.std_um = p.in.noise_std, .seed = DeriveSeed(cfg.seed, kNoiseSeedStream)});
        auto c2 = MakeController(d);
        SimulationOptions so2;
        so2.periods = cfg.tracking_periods;
        const SimulationResult sn = Simulate(*c2, *np, ref, so2);
        noise_cell = ctx.Value(id + "noise/e_rms_pct", sn.metrics.e_rms_pct, 4);
      }
      t.rows.push_back({TextCell(d.variant), TextCell(text),
                        ctx.Value(id + "e_rms_pct", s.metrics.e_rms_pct, 4),
                        ctx.Value(id + "e_max_pct", s.metrics.e_max_pct, 4), noise_cell,
                        NumberCell(s.metrics.periods_to_converge, 4)});
      if (s.diverged || per <= 0 || s.r.size() < static_cast<size_t>(per)) continue;
      if (time_cols[0].empty())
        for (long k = 0; k < per; ++k) {
          const size_t i = s.r.size() - per + k;
          time_cols[0].push_back(k * p.ts);
          time_cols[1].push_back(s.r[i]);
        }
      std::vector<double> e(per);
      for (long k = 0; k < per; ++k) {
        const size_t i = s.r.size() - per + k;
        e[k] = s.r[i] - s.y[i];
      }
      header.push_back(d.variant);
      time_cols.push_back(std::move(e));
      te.series.push_back({tf, 1, static_cast<int>(header.size()), d.variant, "lines",
                           VariantLineStyle(d.variant)});
      std::vector<double> pr = s.metrics.period_e_rms_um;
      for (double& v : pr) v = std::max(v, 1e-12);
      if (period_cols[0].empty())
        for (size_t k = 0; k < pr.size(); ++k) period_cols[0].push_back(k + 1.0);
      pr.resize(period_cols[0].size(), 1e-12);
      period_header.push_back(d.variant);
      period_cols.push_back(std::move(pr));
      pe.series.push_back({pf, 1, static_cast<int>(period_header.size()), d.variant, "linespoints",
                           VariantLineStyle(d.variant)});
    }
    if (te.series.empty()) continue;
    ctx.WriteCsvFile(tf, header, time_cols);
    ctx.WriteCsvFile(pf, period_header, period_cols);
    Figure ft{"fig-data-time-" + std::to_string(fig), "Predicted tracking, " + text, {te}, 900, 0};
    sec.figures.push_back(ctx.AddFigure(
        ft, "Tracking error of each design on the model over the last period, " + text + "."));
    Figure fp{"fig-data-periods-" + std::to_string(fig), "Error per period, " + text, {pe}, 900, 0};
    sec.figures.push_back(ctx.AddFigure(
        fp, "RMS tracking error of each period (learning transient), " + text + ", on the model."));
  }
  sec.tables.push_back(std::move(t));
}

// The ranking on this plant: stable designs by predicted e_rms on the first reference (with
// the measured noise when known), the unstable ones after them with the reason.
void MeasuredFindings(ReportContext& ctx, const Pipeline& p) {
  if (p.references.empty()) return;
  const std::string ref = p.references.front();
  const bool noisy = p.in.noise_std > 0;
  std::vector<std::pair<double, std::string>> rank;
  std::string unstable;
  for (const MeasuredDesign& md : p.designs) {
    const std::string v = md.design.variant;
    if (!md.stable) {
      unstable += (unstable.empty() ? "" : ", ") + v;
      continue;
    }
    const ResultValue* e =
        ctx.Find("report/data/" + v + "/" + ref + (noisy ? "/noise" : "") + "/e_rms_pct");
    if (e && std::isfinite(e->value)) rank.emplace_back(e->value, v);
  }
  std::sort(rank.begin(), rank.end());
  std::string line = "On " + p.in.source + " (" + FormatNumber(p.in.sample_rate_hz, 6) +
                     " Hz, N = " + std::to_string(p.n) + "), ranking by predicted e_rms for " +
                     ref + (noisy ? " with the measured noise" : "") + ": ";
  for (size_t i = 0; i < rank.size(); ++i)
    line += (i ? ", " : "") + rank[i].second + " " + FormatNumber(rank[i].first, 3) + " %" +
            (i ? " (" + FormatNumber(rank[i].first / rank[0].first, 3) + "x)" : "");
  line += rank.empty() ? "none: no design is stable on the model"
                       : ". Every ranked design is proven stable on the model (exact test)";
  if (!unstable.empty()) line += "; not stable on the model, so not ranked: " + unstable;
  ctx.doc().key_findings.push_back(line + ".");
  // Why each ranks where it does: the noise, or the controller's own error (its learning
  // band's cut-off beside it).
  if (noisy && !rank.empty()) {
    std::string why = "What limits each on " + ref + ": ";
    for (size_t i = 0; i < rank.size(); ++i) {
      const std::string& v = rank[i].second;
      const ResultValue* clean = ctx.Find("report/data/" + v + "/" + ref + "/e_rms_pct");
      const double e0 = clean ? clean->value : NAN;
      std::string band;
      for (const MeasuredDesign& md : p.designs)
        if (const auto hz = md.design.spec.learning_band_hz(); md.design.variant == v && hz)
          band = ", learning band " + FormatNumber(*hz, 4) + " Hz";
      why += (i ? "; " : "") + v + ": " +
             (rank[i].first > kNoiseLimitedRatio * e0 ? "the measured noise" : "the controller") +
             " (" + FormatNumber(e0, 3) + " % without noise" + band + ")";
    }
    ctx.doc().key_findings.push_back(why + ".");
  }
  if (!rank.empty())
    ctx.doc().key_findings.push_back(
        rank[0].second + " suits this plant best: the lowest predicted error at fs/N = " +
        FormatNumber(p.in.sample_rate_hz / p.n, 6) +
        " Hz among the stable designs; its design is designs/" + rank[0].second + ".json.");
}

}  // namespace

void StageMeasuredData(ReportContext& ctx) {
  Pipeline p;
  p.in = LoadMeasuredInput(ctx.config());
  p.ts = 1.0 / p.in.sample_rate_hz;
  p.n = p.in.period_samples;
  p.references = ctx.config().data_references.empty()
                     ? DefaultMeasuredReferences(p.in.sample_rate_hz, p.n)
                     : ctx.config().data_references;
  for (const std::string& r : p.references) {  // bad text: exit 2 before any work
    try {
      const ReferenceSpec spec = ParseReference(r);
      RequireReferenceSamplePeriod(spec, p.ts, "the plant's (" + p.in.source + ")");
      CheckSimulationLength(spec, p.ts, ctx.config().tracking_periods);
    } catch (const InputError&) {
      throw;  // names its file and line
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--reference '" + r + "': " + e.what());
    }
  }
  Identification(ctx, p);
  Designs(ctx, p);
  Stability(ctx, p);
  Loops(ctx, p);
  Tracking(ctx, p);
  MeasuredFindings(ctx, p);
  ctx.measured() = MeasuredRun{.model = p.model,
                               .response = p.in.response,
                               .noise_std = p.in.noise_std,
                               .references = p.references,
                               .source = p.in.source,
                               .sample_rate_hz = p.in.sample_rate_hz,
                               .period_samples = p.n,
                               .model_text = p.model_text,
                               .noise_method = p.in.noise_method};
  for (MeasuredDesign& md : p.designs)
    ctx.variants().push_back({md.design.variant, "measured", std::move(md.design)});
}

}  // namespace rcbench
