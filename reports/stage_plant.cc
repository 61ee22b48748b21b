// Stage 1: the stages (plants), their identification from a simulated periodic
// experiment with sensor noise (ETFE, Welch for comparison) and the rational fits
// (paper 000 Fig. 5, paper 002 Fig. 6).
#include <cmath>
#include <memory>
#include <string>

#include "core/state_space.h"
#include "plant/decorators.h"
#include "plant/etfe.h"
#include "plant/excitation.h"
#include "plant/experiment.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "plant/rational_fit.h"
#include "plant/welch.h"
#include "reports/context.h"
#include "reports/util.h"
#include "variants/presets.h"

namespace rcbench {
namespace {

struct FitChoice {
  int num_order, den_order;
  double max_freq_hz;
  std::string why;
};

// The stage's fit orders and band (PlantPreset::fit, as its paper chose them).
FitChoice FitFor(const std::string& preset) {
  const PlantPreset::Fit f = GetPlantPreset(preset).fit;
  return {f.num_order, f.den_order, f.max_freq_hz, f.note};
}

double RmsRelativeError(const FrequencyResponseData& g, const StateSpace& truth,
                        double max_freq_hz) {
  double num = 0.0;
  int count = 0;
  for (size_t k = 0; k < g.size(); ++k) {
    if (max_freq_hz > 0 && g.freq_hz[k] > max_freq_hz) continue;
    const Complex t = truth.AtHz(g.freq_hz[k]);
    num += std::norm((g.value[k] - t) / t);
    ++count;
  }
  return count ? std::sqrt(num / count) : NAN;
}

}  // namespace

void StagePlant(ReportContext& ctx) {
  const ReportConfig& cfg = ctx.config();
  Section& sec = ctx.doc().AddSection("plant", "Stage models and identification");
  sec.paragraphs.push_back(
      "Both papers work on the x-axis of the same EasyLab serial-kinematic stage (first "
      "resonance 509 Hz, damping ratio about 0.0045). The suite simulates it as a modal model "
      "discretised exactly by zero-order hold at 10 kHz (docs/plant-presets.md). Each stage is "
      "identified as in paper 000 Sec. III-B: a flat binary periodic excitation on the exact "
      "N-bin grid of the reference period, transient periods discarded, P periods averaged, "
      "and the ETFE G(k) = Y(k)/U(k) taken on the excited bins; white Gaussian sensor noise is "
      "added to the output. A rational model is then fitted to the ETFE (Levy / "
      "Sanathanan-Koerner initial values, Levenberg-Marquardt refinement with Ceres).");

  Table models{"tab-plant",
               "Stage models: true (simulated) stage, the identified fit and the "
               "paper's printed model.",
               {"stage", "model", "first resonance (Hz)", "damping ratio", "DC gain (um/V)",
                "spectral radius", "fit % (ETFE band)", "max rel. error (band)"},
               {},
               ""};
  Table ident{"tab-ident",
              "Identification accuracy: RMS relative error against the true response "
              "on the bins of the fit band, periodic ETFE vs Welch H1 (Hann, 50 % overlap, "
              "segments of N) from the same samples.",
              {"stage", "N", "periods P", "discarded P0", "noise std (um)", "ETFE rms rel. error",
               "Welch rms rel. error", "Welch / ETFE"},
              {},
              "Paper 000 claims the periodic (synchronous-averaging) ETFE is more accurate than "
              "averaged-periodogram estimates; the last column measures that claim here."};

  for (const std::string& name : cfg.presets) {
    ctx.Progress("plant", name);
    StageRun run;
    run.preset = GetPlantPreset(name);
    run.period_samples = PresetPeriodSamples(name);
    run.true_model = ModalDiscrete(run.preset.spec);
    run.true_tf = ToTransferFunction(run.true_model);
    const double ts = run.preset.spec.sample_period_s;
    const int n = run.period_samples;
    const std::string jp = "report/plant/" + name + "/";

    // Identification experiment.
    BinarySpec bs;
    bs.period_samples = n;
    bs.amplitude_v = cfg.ident_amplitude_v;
    bs.seed = DeriveSeed(cfg.seed, "excitation/" + name);
    const Excitation ex = FlatBinary(bs);
    auto plant = WithNoise(
        std::make_unique<ModalPlant>(run.preset.spec),
        {.std_um = cfg.ident_noise_std_um, .seed = DeriveSeed(cfg.seed, "ident-noise/" + name)});
    ExperimentSpec es;
    es.periods = cfg.ident_periods;
    es.discard_periods = cfg.ident_discard_periods;
    const ExperimentData data = RunPeriodicExperiment(*plant, ex.period, es);
    run.etfe = Etfe(data.u, data.y, {.period_samples = n, .sample_period_s = ts});
    run.have_etfe = true;
    const FrequencyResponseData welch =
        WelchH1(data.u, data.y, {.segment_samples = n, .sample_period_s = ts});
    const FitChoice fc = FitFor(name);
    const double etfe_err = RmsRelativeError(run.etfe, run.true_model, fc.max_freq_hz);
    const double welch_err = RmsRelativeError(welch, run.true_model, fc.max_freq_hz);
    ident.rows.push_back({TextCell(name), NumberCell(n, 6),
                          ctx.Value(jp + "ident/periods", data.periods, 6),
                          ctx.Value(jp + "ident/discard_periods", data.discard_periods, 6),
                          ctx.Value(jp + "ident/noise_std_um", cfg.ident_noise_std_um, 3),
                          ctx.Value(jp + "ident/etfe_rms_rel_error", etfe_err, 3,
                                    "RMS relative error of the periodic ETFE up to the fit band"),
                          ctx.Value(jp + "ident/welch_rms_rel_error", welch_err, 3,
                                    "same for Welch H1 from the same samples"),
                          ctx.Value(jp + "ident/welch_over_etfe", welch_err / etfe_err, 3)});
    ctx.Value(jp + "excitation/crest_factor", ex.crest_factor, 4, ex.description);
    ctx.Value(jp + "excitation/min_to_mean_magnitude", ex.min_to_mean_magnitude, 4);

    // Rational fit.
    RationalFitOptions fo;
    fo.num_order = fc.num_order;
    fo.den_order = fc.den_order;
    fo.max_freq_hz = fc.max_freq_hz;
    const RationalFitResult fit = FitRational(run.etfe, fo);
    run.fit = fit.model;
    run.have_fit = fit.success;
    const double fit_max_err = MaxRelativeError(fit.model, run.etfe, fc.max_freq_hz);
    ctx.Value(jp + "fit/success", fit.success ? 1.0 : 0.0, 1, fit.termination + ": " + fc.why);
    ctx.Value(jp + "fit/delay", fit.delay, 3);
    auto model_row = [&](const std::string& label, const TransferFunction& g, double fitp,
                         double maxe, const std::string& key) {
      const ModelCharacteristics c = Characterize(g);
      const double f1 = c.resonances.empty() ? NAN : c.resonances.front().freq_hz;
      const double z1 = c.resonances.empty() ? NAN : c.resonances.front().zeta;
      const std::string p = jp + "model/" + key + "/";
      models.rows.push_back(
          {TextCell(name), TextCell(label), ctx.Value(p + "first_resonance_hz", f1, 5),
           ctx.Value(p + "zeta", z1, 3), ctx.Value(p + "dc_gain", c.dc_gain, 4),
           ctx.Value(p + "spectral_radius", c.spectral_radius, 6),
           std::isnan(fitp) ? TextCell("") : ctx.Value(p + "fit_percent", fitp, 4),
           std::isnan(maxe) ? TextCell("") : ctx.Value(p + "max_rel_error_band", maxe, 3)});
    };
    model_row("true stage (modal, ZOH)", run.true_tf, NAN, NAN, "true");
    model_row("fit (" + std::to_string(fit.num_order) + "/" + std::to_string(fit.den_order) +
                  ", delay " + std::to_string(fit.delay) + ")" + (fit.success ? "" : " FAILED"),
              fit.model, fit.fit_percent, fit_max_err, "fit");
    if (run.preset.printed_model)
      model_row("printed in the paper", *run.preset.printed_model, NAN,
                MaxRelativeError(*run.preset.printed_model, run.etfe, fc.max_freq_hz), "printed");

    // Figure: ETFE points, true response, fit and printed model on a dense grid.
    const std::vector<double> grid = ResponseGridHz(ts, 2000);
    std::vector<Complex> truth(grid.size()), fitted(grid.size()), printed(grid.size());
    for (size_t i = 0; i < grid.size(); ++i) {
      truth[i] = run.true_model.AtHz(grid[i]);
      fitted[i] = fit.model.AtHz(grid[i]);
      if (run.preset.printed_model) printed[i] = run.preset.printed_model->AtHz(grid[i]);
    }
    const std::string stem = "fig-plant-" + name;
    const std::string f_etfe =
        ctx.WriteResponseCsv(stem + "-etfe.csv", run.etfe.freq_hz, run.etfe.value);
    const std::string f_welch =
        ctx.WriteResponseCsv(stem + "-welch.csv", welch.freq_hz, welch.value);
    const std::string f_true = ctx.WriteResponseCsv(stem + "-true.csv", grid, truth);
    const std::string f_fit = ctx.WriteResponseCsv(stem + "-fit.csv", grid, fitted);
    const std::string f_printed =
        run.preset.printed_model ? ctx.WriteResponseCsv(stem + "-printed.csv", grid, printed) : "";
    Figure f;
    f.id = stem;
    f.title = "Stage " + name + ": ETFE, fitted model and true response";
    const std::pair<double, double> xr{10.0, 0.5 / ts};
    Plot mag{"Magnitude", "frequency (Hz)", "|G| (dB)", true, false, xr, std::nullopt, {}, {}};
    mag.series = {{f_true, 1, 4, "true stage", "lines", "lt 7 lw 3"},
                  {f_etfe, 1, 4, "ETFE (periodic, averaged)", "points", "lt 1 pt 7 ps 0.5"},
                  {f_fit, 1, 4, "fitted model", "lines", "lt 2 dt 2"}};
    if (!f_printed.empty())
      mag.series.push_back({f_printed, 1, 4, "printed model (paper)", "lines", "lt 3 dt 4 lw 1"});
    f.panels = {mag, PhasePanelOf(mag)};
    sec.figures.push_back(ctx.AddFigure(
        f, "Frequency response of the " + name +
               " stage: ETFE from the simulated periodic experiment (points), the " +
               std::to_string(fit.num_order) + "/" + std::to_string(fit.den_order) +
               " fit, the true response and the model printed in the paper (cf. paper 000 "
               "Fig. 5, paper 002 Fig. 6). The Welch estimate is in " +
               f_welch + "."));
    ctx.runs().push_back(std::move(run));
  }
  sec.tables.push_back(std::move(models));
  sec.tables.push_back(std::move(ident));
}

}  // namespace rcbench
