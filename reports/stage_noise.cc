// The noise study (verify/noise_study.h): e_rms of every controller on its own stage and
// paper 002's ordering ratios against the sensor's white noise, from the verification
// set's "noise/..." ids, as a figure and tables.
#include <cmath>
#include <string>
#include <vector>

#include "reports/context.h"
#include "variants/presets.h"
#include "verify/claims.h"
#include "verify/papers.h"

namespace rcbench {

void StageNoise(ReportContext& ctx) {
  Section& sec = ctx.doc().AddSection("noise", "Noise study");
  std::vector<double> sigma_nm;
  for (int i = 0;; ++i) {
    const ResultValue* v = ctx.Find("noise/sigma/" + std::to_string(i) + "_um");
    if (!v) break;
    sigma_nm.push_back(v->value * 1e3);
  }
  if (sigma_nm.empty()) {
    ctx.Unavailable(sec, "the noise study is part of the verification set, which is off");
    return;
  }
  sec.paragraphs.push_back(
      "e_rms of every controller on its own stage and paper references against the sensor's "
      "white noise sigma (log-spaced, the stage's ADC step of " +
      FormatNumber(SensorConditions(Paper002().stage).noise.adc_lsb_um * 1e3, 3) +
      " nm kept), each point the mean over " +
      std::to_string(DefaultResultsOptions{}.sensor_seeds) +
      " noise seeds; the physical sensor model of the 'sensor' condition is sigma = " +
      FormatNumber(SensorConditions(Paper002().stage).noise.sensor_std_um * 1e3, 3) +
      " nm (docs/plant-presets.md). The ratios are paper 002's ordering (below 1: it holds).");
  struct Col {
    std::string id_base, title;
  };
  std::vector<Col> cols;
  for (const std::string& v : VariantNames())
    for (const std::string& r : PaperReferences(OwnPreset(v)))
      cols.push_back({"noise/" + OwnPreset(v) + "/" + v + "/" + r + "/", v + ", " + r});
  Table t{"tab-noise", "e_rms (%) against the sensor's white noise.", {"sigma (nm)"}, {}, ""};
  for (const Col& c : cols) t.header.push_back(c.title);
  std::vector<std::vector<double>> columns{sigma_nm};
  for (std::size_t c = 0; c < cols.size(); ++c) columns.emplace_back();
  for (std::size_t i = 0; i < sigma_nm.size(); ++i) {
    std::vector<Cell> row{NumberCell(sigma_nm[i], 3)};
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const std::string id = cols[c].id_base + std::to_string(i) + "/e_rms_pct";
      row.push_back(ctx.Cite(id, 4));
      const ResultValue* v = ctx.Find(id);
      columns[c + 1].push_back(v ? v->value : NAN);
    }
    t.rows.push_back(std::move(row));
  }
  std::vector<std::string> header{"sigma_nm"};
  for (const Col& c : cols) header.push_back(c.title);
  const std::string csv = ctx.WriteCsvFile("fig-noise.csv", header, columns);
  Plot p{"", "sensor noise sigma (nm)", "e_rms (%)", true, true, std::nullopt, std::nullopt, {},
         {}};
  for (std::size_t c = 0; c < cols.size(); ++c)
    p.series.push_back({csv, 1, static_cast<int>(c) + 2, cols[c].title, "linespoints",
                        "lt " + std::to_string(c % 7 + 1) + " pt 7 ps 0.5"});
  Figure f{"fig-noise", "e_rms against the sensor's white noise", {p}, 900, 480};
  sec.figures.push_back(ctx.AddFigure(
      f, "e_rms of every controller on its stage against sensor noise sigma (log-log)."));
  sec.tables.push_back(std::move(t));

  Table o{"tab-noise-order",
          "Paper 002's ordering against the sensor's noise: the ratio at each end of the study "
          "and the sigma where it first crosses 1.",
          {"reference", "ratio", "at the smallest sigma", "at the largest sigma",
           "flips at sigma (nm)"},
          {},
          "A blank flip: the ratio does not cross 1 between the study's ends."};
  for (const char* kind : {"sine", "triangle"})
    for (const char* name : {"noncausal_over_standard", "standard_over_pid"}) {
      const std::string b = std::string("noise/order/") + kind + "/" + name + "/";
      const ResultValue* flip = ctx.Find(b + "flip_sigma_um");
      if (!flip) continue;
      o.rows.push_back(
          {TextCell(kind), TextCell(name), ctx.Cite(b + "0", 4),
           ctx.Cite(b + std::to_string(sigma_nm.size() - 1), 4),
           std::isfinite(flip->value) ? NumberCell(flip->value * 1e3, 3) : TextCell("")});
    }
  sec.tables.push_back(std::move(o));
  Table m{"tab-noise-table1",
          "The sensor sigma that reproduces paper 000 Table I's e_rms (0.103 %).",
          {"variant", "sigma (nm)"},
          {},
          "A blank sigma: e_rms does not reach Table I's value between the study's ends (it "
          "lies above it already at the smallest sigma when the noise-free loop's own error "
          "exceeds the paper's)."};
  for (const PrintedTracking& row : Paper000().table1) {
    const ResultValue* s = ctx.Find("noise/table1/" + row.variant + "/sigma_um");
    if (!s) continue;
    m.rows.push_back({TextCell(row.variant),
                      std::isfinite(s->value) ? NumberCell(s->value * 1e3, 3) : TextCell("")});
  }
  sec.tables.push_back(std::move(m));
}

}  // namespace rcbench
