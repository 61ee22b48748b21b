// The reference-period mismatch study of the high-order memory (verify/sweep.h
// RunPeriodMismatchOf): e_rms against the period error delta N of standard-rc and of
// high-order-rc with both weight sets, on paper 002's stage tracking its triangle, as a
// figure, a table and the ids report/mismatch/<controller>/<i>/e_rms_pct.
#include <algorithm>
#include <string>
#include <vector>

#include "reports/context.h"
#include "reports/variant_style.h"
#include "variants/high_order_rc.h"
#include "variants/presets.h"
#include "verify/papers.h"
#include "verify/sweep.h"

namespace rcbench {

// The period errors of rcbench sweep --mismatch (samples of the true period minus N).
constexpr double kMismatchDeltas[] = {-2, -1, -0.5, 0, 0.5, 1, 2};

void StagePeriodMismatch(ReportContext& ctx) {
  Section& sec = ctx.doc().AddSection("period-mismatch", "Period mismatch: the high-order memory");
  const std::string stage = Paper002().stage;
  const std::string& standard = Paper002().standard;  // the standard RC it is compared with
  const std::string reference = PaperTriangleReference(stage);
  const int periods = std::max(ctx.config().tracking_periods, kMinMismatchPeriods);
  struct Controller {
    std::string label;
    ControllerDesign design;
  };
  const std::vector<Controller> controllers = {
      {standard, DesignFromPreset(standard, stage)},
      {"high-order-rc-m2", DesignHighOrderRcOnStage(stage, HighOrderWeights::kSecondOrder)},
      {"high-order-rc-m3", DesignHighOrderRcOnStage(stage, HighOrderWeights::kThirdOrder)}};
  const std::vector<double> deltas(std::begin(kMismatchDeltas), std::end(kMismatchDeltas));
  sec.paragraphs.push_back(
      "e_rms of the " + reference + " reference on " + stage +
      " when its true period is N + "
      "delta samples (N = " +
      std::to_string(PresetPeriodSamples(stage)) + "), after " + std::to_string(periods) +
      " periods: standard-rc against high-order-rc (Steinbuch 2002) with w = [2, -1] (m2) and "
      "[3, -3, 1] (m3). Each high-order design is standard-rc's with Q's cut-off lowered until "
      "its sharp small-gain condition holds (docs/variants.md); the cut-offs are in the table.");
  Table t{"tab-period-mismatch",
          "e_rms (%) against the period error delta N (samples).",
          {"delta N"},
          {},
          "Q cut-offs: "};
  std::vector<std::vector<double>> columns{deltas};
  for (const Controller& c : controllers) {
    t.header.push_back(c.label);
    t.note += c.label + " " + FormatNumber(c.design.spec.learning_band_hz().value(), 4) + " Hz; ";
    columns.emplace_back();
    for (const MismatchRow& r : RunPeriodMismatchOf(c.design, stage, reference, deltas, periods))
      columns.back().push_back(r.e_rms_pct);
  }
  for (std::size_t i = 0; i < deltas.size(); ++i) {
    std::vector<Cell> row{NumberCell(deltas[i], 2)};
    for (std::size_t c = 0; c < controllers.size(); ++c)
      row.push_back(ctx.Value(
          "report/mismatch/" + controllers[c].label + "/" + std::to_string(i) + "/e_rms_pct",
          columns[c + 1][i], 4, "delta N = " + FormatNumber(deltas[i], 2)));
    t.rows.push_back(std::move(row));
  }
  std::vector<std::string> header{"delta_samples"};
  for (const Controller& c : controllers) header.push_back(c.label);
  const std::string csv = ctx.WriteCsvFile("fig-period-mismatch.csv", header, columns);
  Plot p{"",
         "period error delta N (samples)",
         "e_rms (%)",
         false,
         true,
         std::nullopt,
         std::nullopt,
         {},
         {}};
  // Each controller in its variant's colour; the weight sets by their point type.
  for (std::size_t c = 0; c < controllers.size(); ++c)
    p.series.push_back({csv, 1, static_cast<int>(c) + 2, controllers[c].label, "linespoints",
                        VariantLineStyle(controllers[c].design.variant) + " pt " +
                            std::to_string(7 + static_cast<int>(c))});
  Figure f{"fig-period-mismatch", "e_rms against the reference-period error", {p}, 900, 420};
  sec.figures.push_back(
      ctx.AddFigure(f, "e_rms against the period error delta N on paper 002's stage (log scale)."));
  sec.tables.push_back(std::move(t));
}

}  // namespace rcbench
