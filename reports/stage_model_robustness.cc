// Robustness of given designs around a plant model (a fit of measured data, a preset's
// linear model): verify/sweep.h RunModelSweep over two grids, the first resonance's
// frequency x damping and the gain x extra delay, with exact stability and e_rms per point.
// A table per design, one map figure per grid, results.json ids
// report/data/<variant>/robust/<metric>. Self-contained: it reads only its arguments and the
// configuration's sweep_points and tracking_periods.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/format.h"
#include "reports/context.h"
#include "reports/variant_style.h"
#include "verify/sweep.h"

namespace rcbench {
namespace {

// e_rms drawn at no less than this on the maps' logarithmic colour scale, so that an exact
// 0 (a noise-free loop that learnt the reference) has a colour.
constexpr double kRobustMapFloorPct = 1e-6;
// The grids: the first resonance +-20 % and its damping x0.5 .. x2 (as the preset sweep's
// report map), the gain x0.7 .. x1.3 and up to 3 samples of extra delay (rcbench sweep's).
constexpr double kFreqSpan = 0.2;
constexpr double kZetaLowScale = 0.5, kZetaSpanFactor = 4.0;
const std::vector<double> kGainScales = {0.7, 0.85, 1.0, 1.15, 1.3};
const std::vector<int> kExtraDelays = {0, 1, 2, 3};

struct Grid {
  std::string id, x_label, y_label;
  SweepSpec axes;
  double x_of(const SweepPoint& p) const { return id == "resonance" ? p.freq_scale : p.gain_scale; }
  double y_of(const SweepPoint& p) const {
    return id == "resonance" ? p.zeta_scale : static_cast<double>(p.extra_delay);
  }
};

std::string Range(const std::vector<double>& v) {
  if (v.empty()) return "none";
  std::string out = "x";
  out += FormatNumber(v.front(), 3);
  out += " .. x";
  out += FormatNumber(v.back(), 3);
  return out;
}

}  // namespace

void StageModelRobustness(ReportContext& ctx, const std::vector<ControllerDesign>& designs,
                          const TransferFunction& model, const std::string& model_name) {
  const ReportConfig& cfg = ctx.config();
  Section& sec = ctx.doc().AddSection("model-robustness", "Robustness around the plant model");
  if (designs.empty()) {
    ctx.Unavailable(sec, "robustness around " + model_name + ": no design to sweep");
    return;
  }
  const int n = std::max(cfg.sweep_points, 2);
  const int periods = std::clamp(cfg.tracking_periods, kMinSweepPeriods, kMaxSweepPeriods);
  Grid resonance{"resonance", "first resonance's frequency scale", "damping scale", {}};
  resonance.axes.freq_scales.clear();  // SweepSpec's defaults are rcbench sweep's axes
  resonance.axes.zeta_scales.clear();
  for (int i = 0; i < n; ++i) {
    const double x = static_cast<double>(i) / (n - 1);
    resonance.axes.freq_scales.push_back(1.0 - kFreqSpan + 2.0 * kFreqSpan * x);
    resonance.axes.zeta_scales.push_back(kZetaLowScale * std::pow(kZetaSpanFactor, x));
  }
  resonance.axes.gain_scales = {1.0};
  resonance.axes.extra_delays = {0};
  Grid gain_delay{"gain-delay", "gain scale", "extra delay (samples)", {}};
  gain_delay.axes.freq_scales = {1.0};
  gain_delay.axes.zeta_scales = {1.0};
  gain_delay.axes.gain_scales = kGainScales;
  gain_delay.axes.extra_delays = kExtraDelays;
  const ModelResonance r = FirstResonance(model);
  sec.paragraphs.push_back(
      "Each design runs against perturbations of " + model_name + ": its first resonance (" +
      FormatNumber(r.freq_hz, 5) + " Hz, zeta " + FormatNumber(r.zeta, 3) + ") moved x" +
      FormatNumber(1 - kFreqSpan, 2) + " to x" + FormatNumber(1 + kFreqSpan, 2) +
      " in frequency and x" + FormatNumber(kZetaLowScale, 2) + " to x" +
      FormatNumber(kZetaLowScale * kZetaSpanFactor, 2) + " in damping (" + std::to_string(n) +
      " x " + std::to_string(n) + "), and the whole model's gain x" +
      FormatNumber(kGainScales.front(), 2) + " to x" + FormatNumber(kGainScales.back(), 2) +
      " with 0 to " + std::to_string(kExtraDelays.back()) +
      " samples of extra delay. The resonance is moved as the pair's continuous "
      "partial-fraction term, the rest of the model kept (verify/sweep.h PerturbModel). "
      "Stability is exact (argument principle); e_rms is simulated over " +
      std::to_string(periods) + " periods of a 1 um triangle at 1/(N Ts).");
  Table t{"tab-model-robustness",
          "Robustness around " + model_name +
              ": stable points of each grid, the worst e_rms "
              "over them and the values at which every other point of the grid is stable.",
          {"variant", "resonance grid stable", "worst e_rms (%)", "robust frequency",
           "robust damping", "gain x delay stable", "robust gain", "robust extra delay"},
          {},
          ""};
  std::vector<std::vector<SweepRow>> grid_rows;
  for (Grid* g : {&resonance, &gain_delay}) {
    ModelSweep m{.axes = g->axes, .designs = designs, .plant = model, .reference = ""};
    m.axes.periods = periods;
    ctx.Progress(
        "model-robustness",
        g->id + ": " + std::to_string(EnumerateSweep(ModelSweepAxes(m)).size()) + " points");
    grid_rows.push_back(RunModelSweep(m, {.index = 0, .count = 1}, 0));
  }
  const std::vector<SweepSummary> sr = SummariseSweep(grid_rows[0]),
                                  sg = SummariseSweep(grid_rows[1]);
  for (std::size_t i = 0; i < designs.size(); ++i) {
    const SweepSummary &a = sr[i], &b = sg[i];
    const std::string id = "report/data/" + a.variant + "/robust/";
    const Cell worst = a.stable_points > 0
                           ? ctx.Value(id + "resonance/worst_e_rms_pct", a.worst_e_rms_pct, 4)
                           : TextCell("none stable");
    std::vector<double> delays(b.robust_extra_delays.begin(), b.robust_extra_delays.end());
    const Cell max_delay =
        delays.empty() ? TextCell("none")
                       : ctx.Value(id + "gain_delay/max_robust_extra_delay", delays.back(), 3);
    t.rows.push_back({TextCell(a.variant),
                      ctx.Value(id + "resonance/stable_points", a.stable_points, 4,
                                "of " + std::to_string(a.points)),
                      worst, TextCell(Range(a.robust_freq_scales)),
                      TextCell(Range(a.robust_zeta_scales)),
                      ctx.Value(id + "gain_delay/stable_points", b.stable_points, 4,
                                "of " + std::to_string(b.points)),
                      TextCell(Range(b.robust_gain_scales)), max_delay});
  }
  sec.tables.push_back(std::move(t));
  // One map per grid: a panel per design, e_rms (one log colour scale for all) where
  // stable, crosses where not.
  for (std::size_t gi = 0; gi < 2; ++gi) {
    const Grid& g = gi == 0 ? resonance : gain_delay;
    const std::vector<SweepRow>& rows = grid_rows[gi];
    double e_lo = std::numeric_limits<double>::infinity(), e_hi = 0.0;
    for (const SweepRow& row : rows)
      if (row.stable && std::isfinite(row.e_rms_pct)) {
        e_lo = std::min(e_lo, std::max(row.e_rms_pct, kRobustMapFloorPct));
        e_hi = std::max(e_hi, std::max(row.e_rms_pct, kRobustMapFloorPct));
      }
    if (!(e_hi > e_lo)) e_lo = std::isfinite(e_lo) ? e_lo : 1.0, e_hi = e_lo * 10.0;
    Figure f{"fig-model-robust-" + g.id,
             "e_rms (%) over the " + g.x_label + " and " + g.y_label,
             {},
             900,
             0};
    for (const ControllerDesign& d : designs) {
      std::vector<double> sx, sy, se, ux, uy;
      for (const SweepRow& row : rows) {
        if (row.point.variant != d.variant) continue;
        if (row.stable && std::isfinite(row.e_rms_pct)) {
          sx.push_back(g.x_of(row.point));
          sy.push_back(g.y_of(row.point));
          se.push_back(std::max(row.e_rms_pct, kRobustMapFloorPct));
        } else {
          ux.push_back(g.x_of(row.point));
          uy.push_back(g.y_of(row.point));
        }
      }
      const std::string stem = "fig-model-robust-" + g.id + "-" + d.variant;
      const std::string fs =
          ctx.WriteCsvFile(stem + "-stable.csv", {"x", "y", "e_rms_pct"}, {sx, sy, se});
      const std::string fu = ctx.WriteCsvFile(stem + "-unstable.csv", {"x", "y"}, {ux, uy});
      Plot p{d.variant,
             g.x_label,
             g.y_label,
             false,
             gi == 0,
             std::nullopt,
             std::nullopt,
             {},
             {"set key off", "set cblabel 'e_rms (%)'", "set palette rgbformulae 22,13,-31",
              "set logscale cb",
              "set cbrange [" + FormatShortest(e_lo) + ":" + FormatShortest(e_hi) + "]"}};
      if (!sx.empty())
        p.series.push_back({fs, 1, 2, "stable", "points", "pt 5 ps 3 lc palette", 3});
      if (!ux.empty())
        p.series.push_back({fu, 1, 2, "unstable", "points", "pt 2 ps 2.5 lw 2 lc rgb 'black'"});
      f.panels.push_back(p);
    }
    f.height_px = 340 * static_cast<int>(f.panels.size()) + 60;
    sec.figures.push_back(ctx.AddFigure(
        f, "Squares: perturbations of " + model_name +
               " the design is stable on, coloured by e_rms (one logarithmic scale for all "
               "designs); crosses: perturbations that make the closed loop unstable."));
  }
}

}  // namespace rcbench
