// Stage 3: the designs (the suite's paper presets), their blocks as the papers draw
// them (paper 000 Figs. 6-10), the open- and closed-loop responses (paper 002 Figs. 7, 9,
// 10) and the RC memory's pole locations (paper 002 Fig. 14).
#include <algorithm>
#include <cmath>

#include "core/polynomial.h"
#include "reports/context.h"
#include "reports/util.h"
#include "reports/variant_style.h"
#include "variants/design_file.h"
#include "variants/fir_inverse_rc.h"
#include "variants/inverse_presets.h"
#include "variants/presets.h"
#include "variants/registry.h"
#include "verify/loop.h"
#include "verify/papers.h"

namespace rcbench {
namespace {

std::vector<Complex> Resp(const TransferFunction& g, const std::vector<double>& grid) {
  std::vector<Complex> v(grid.size());
  for (size_t i = 0; i < grid.size(); ++i) v[i] = g.AtHz(grid[i]);
  return v;
}

std::string BlockSummary(const ControllerDesign& d) {
  std::string s;
  for (const NamedBlock& b : d.blocks) {
    s += (s.empty() ? "" : "; ") + b.name + " " + std::to_string(b.tf.num.size() - 1) + "/" +
         std::to_string(b.tf.den.size() - 1);
    if (b.tf.delay != 0) s += " z^" + std::to_string(-b.tf.delay);
  }
  return s;
}

std::string GainSummary(const ControllerDesign& d) {
  std::string s;
  for (const auto& [k, v] : GainEntries(d)) {
    if (!std::isfinite(v)) continue;
    s += (s.empty() ? "" : ", ") + k + " = " + FormatNumber(v, 4);
  }
  return s;
}

// Roots of the RC memory's characteristic polynomial 1 - M(z) (M = W, H or H1 H2), in z.
std::vector<Complex> MemoryPoles(const ControllerDesign& d) {
  const StructureDescriptor& structure = FindStructure(d.structure);
  if (!structure.memory) return {};
  const TransferFunction m = structure.memory(structure.parts(d));
  // 1 - z^-k num/den = (den - z^-k num)/den, k >= 1 for a causal memory loop.
  const Poly c = PolyAdd(m.den, PolyScale(PolyShift(m.num, m.delay), -1.0));
  return Roots(c);
}

}  // namespace

void StageDesigns(ReportContext& ctx) {
  const ReportConfig& cfg = ctx.config();
  Section& sec = ctx.doc().AddSection("designs", "Controller designs");
  {
    std::string list;
    for (const std::string& v : cfg.variants) {
      const VariantDescriptor& d = FindVariant(v);
      list += (list.empty() ? "" : "; ") + v + " (" + d.paper + ", structure " + d.structure +
              ", on " + d.own_stage + ")";
    }
    sec.paragraphs.push_back(
        std::to_string(cfg.variants.size()) +
        " controllers are compared, each the suite's preset "
        "on its own stage: " +
        list +
        ". Each is designed from physical specifications, not from "
        "the papers' rounded coefficients (docs/variants.md, docs/inverse-rc.md).");
  }
  Table t{"tab-designs",
          "The designs: structure, blocks (numerator/denominator orders, lead or "
          "delay) and gains.",
          {"variant", "stage", "structure", "N", "blocks", "gains"},
          {},
          ""};
  for (const std::string& v : cfg.variants) {
    const std::string preset = PresetOfVariant(v);
    if (std::find(cfg.presets.begin(), cfg.presets.end(), preset) == cfg.presets.end()) continue;
    ctx.Progress("designs", v);
    VariantRun vr{v, preset, DesignFromPreset(v, preset)};
    t.rows.push_back({TextCell(v), TextCell(preset), TextCell(vr.design.structure),
                      NumberCell(vr.design.period_samples, 6), TextCell(BlockSummary(vr.design)),
                      TextCell(GainSummary(vr.design))});
    ctx.variants().push_back(std::move(vr));
  }
  sec.tables.push_back(std::move(t));
  if (ctx.variants().empty()) {
    sec.notes.push_back("No variant runs on the selected stages.");
    return;
  }

  // Paper 000 Figs. 6-10: inverse products and H1 against the stability criterion, for the
  // designs of its comparison on its stage.
  const Paper000Comparison& p0 = Paper000();
  const double ts = GetPlantPreset(p0.stage).spec.sample_period_s;
  const std::vector<double> grid = ResponseGridHz(ts, 1500);
  const std::pair<double, double> xr{10.0, 0.5 / ts};
  auto find = [&](const std::string& v) -> const VariantRun* {
    for (const VariantRun& r : ctx.variants())
      if (r.variant == v && r.preset == p0.stage) return &r;
    return nullptr;
  };
  std::vector<std::pair<std::string, ControllerDesign>> inv;
  for (const PrintedTracking& row : p0.table1) {
    const VariantRun* r = find(row.variant);
    if (!r) continue;
    if (row.variant != p0.fig8_variant) {
      inv.push_back({row.label, r->design});
      continue;
    }
    inv.push_back({row.label + ", Hann", r->design});
    FirInverseRcSpec rs;
    rs.period_samples = r->design.period_samples;
    rs.h1_cutoff_hz = 1000.0;
    rs.inverse_window = Window::kRectangular;
    inv.push_back({row.label + ", rectangular",
                   DesignFirInverseRc(rs, IdentifyStage(Paper000().stage, {}).etfe)});
  }
  if (!inv.empty()) {
    ctx.Progress("designs", "paper-000 inverse figures");
    const StageRun* stage = ctx.Run(p0.stage);
    const TransferFunction g =
        stage ? stage->true_tf : ToTransferFunction(ModalDiscrete(GetPlantPreset(p0.stage).spec));
    const std::vector<Complex> gr = Resp(g, grid);
    Figure prod{
        "fig-inverse-products", "Inverse products G H3 / H2 (paper 000 Figs. 6, 8)", {}, 900, 0};
    Plot mag{"Magnitude",
             "frequency (Hz)",
             "|G H3 / H2| (dB)",
             true,
             false,
             xr,
             std::pair{-30.0, 20.0},
             {},
             {}};
    Plot ph{"Phase", "frequency (Hz)", "phase (deg)", true, false, xr, std::pair{-180.0, 180.0}, {},
            {}};
    Figure crit{
        "fig-h1-criterion", "H1 and the stability criterion (paper 000 Figs. 9, 10)", {}, 900, 0};
    Figure imp{
        "fig-h3-impulse", "FIR inverse impulse response h3(n) (paper 000 Fig. 7)", {}, 900, 420};
    Plot ip{"", "n (samples)", "h3(n)", false, false, std::nullopt, std::nullopt, {}, {}};
    int k = 0;
    for (const auto& [label, d] : inv) {
      ++k;
      const auto& [h1, h2, h3] = d.blocks.As<Fig2RcBlocks>("the H3 impulse figure");
      std::vector<Complex> p(grid.size()), h1r(grid.size()), crit_r(grid.size());
      for (size_t i = 0; i < grid.size(); ++i) {
        const Complex h2i = h2.AtHz(grid[i]), h3i = h3.AtHz(grid[i]);
        p[i] = gr[i] * h3i / h2i;
        h1r[i] = h1.AtHz(grid[i]);
        crit_r[i] = 1.0 / (h2i - h3i * gr[i]);
      }
      const std::string stem = "fig-inverse-" + std::to_string(k);
      const std::string fp = ctx.WriteResponseCsv(stem + "-product.csv", grid, p);
      const bool rect = label.find("rectangular") != std::string::npos;  // not a variant's own
      const std::string lt = rect ? "lc rgb '#7f7f7f' dt 3 lw 1.5" : VariantLineStyle(d.variant);
      mag.series.push_back({fp, 1, 4, label, "lines", lt});
      ph.series.push_back({fp, 1, 5, label, "lines", lt});
      if (label.find("rectangular") == std::string::npos) {
        const std::string fh = ctx.WriteResponseCsv(stem + "-h1.csv", grid, h1r);
        const std::string fc = ctx.WriteResponseCsv(stem + "-criterion.csv", grid, crit_r);
        Plot c{
            label, "frequency (Hz)", "magnitude (dB)", true, false, xr, std::pair{-80.0, 40.0}, {},
            {}};
        c.series = {{fh, 1, 4, "|H1|", "lines", "lt 1"},
                    {fc, 1, 4, "1 / |H2 - H3 G|  (stable where |H1| is below)", "lines", "lt 2"}};
        crit.panels.push_back(c);
      }
      if (d.variant == p0.fig8_variant) {
        std::vector<double> n(h3.num.size()), h(h3.num.size());
        for (size_t i = 0; i < h3.num.size(); ++i)
          n[i] = static_cast<double>(i) + h3.delay, h[i] = h3.num[i];
        const std::string fi3 = ctx.WriteCsvFile(stem + "-h3-taps.csv", {"n", "h3"}, {n, h});
        ip.series.push_back({fi3, 1, 2, label, k == 2 ? "impulses" : "lines", lt});
      }
    }
    prod.panels = {mag, ph};
    sec.figures.push_back(ctx.AddFigure(
        prod,
        "Product of the true stage response G with each inverse H3, divided by the delay "
        "H2 it must equal (paper 000 Figs. 6 and 8): unity and zero phase up to about "
        "1 kHz for ZPETC and the Hann-windowed FIR inverse; the rectangular window is "
        "exact only at the N bins (multiples of 40 Hz) and rings between them."));
    if (!crit.panels.empty())
      sec.figures.push_back(ctx.AddFigure(
          crit,
          "Paper 000 stability criterion: the loop is stable by small gain where |H1| "
          "stays below 1/|H2 - H3 G| (Figs. 9 and 10)."));
    if (!ip.series.empty()) {
      imp.panels = {ip};
      sec.figures.push_back(ctx.AddFigure(
          imp,
          "Impulse response of the FIR inverse H3 from the ETFE, shifted by N/2, with a "
          "rectangular and a Hann window (paper 000 Fig. 7)."));
    }
  }

  // Open- and closed-loop responses of every controller on its own stage.
  {
    ctx.Progress("designs", "loop responses");
    double nyquist_hz = 0.0;
    for (const VariantRun& vr : ctx.variants())
      nyquist_hz = std::max(nyquist_hz, 0.5 / vr.design.sample_period_s);
    const std::pair<double, double> xr{10.0, nyquist_hz};
    Figure ol{
        "fig-open-loop", "Open-loop responses L = C G (paper 002 Figs. 7, 9, 10)", {}, 900, 0};
    Plot lm{"|L|", "frequency (Hz)", "|C G| (dB)", true, false, xr, std::pair{-80.0, 80.0}, {}, {}};
    Plot tm{"Closed loop |T| = |L / (1 + L)|",
            "frequency (Hz)",
            "|T| (dB)",
            true,
            false,
            xr,
            std::pair{-60.0, 20.0},
            {},
            {}};
    Plot sm{"Sensitivity |S| = |1 / (1 + L)|",
            "frequency (Hz)",
            "|S| (dB)",
            true,
            false,
            xr,
            std::pair{-100.0, 20.0},
            {},
            {}};
    for (const VariantRun& vr : ctx.variants()) {
      const TransferFunction c = ControllerLaw(vr.design);
      const std::vector<double> grid = ResponseGridHz(vr.design.sample_period_s, 1500);
      const StageRun* stage = ctx.Run(vr.preset);
      const StateSpace g =
          stage ? stage->true_model : ModalDiscrete(GetPlantPreset(vr.preset).spec);
      std::vector<Complex> l(grid.size()), tr(grid.size()), sr(grid.size());
      for (size_t i = 0; i < grid.size(); ++i) {
        l[i] = c.AtHz(grid[i]) * g.AtHz(grid[i]);
        tr[i] = l[i] / (1.0 + l[i]);
        sr[i] = 1.0 / (1.0 + l[i]);
      }
      const std::string stem = "fig-loop-" + vr.variant;
      const std::string fl = ctx.WriteResponseCsv(stem + "-open.csv", grid, l);
      const std::string ft = ctx.WriteResponseCsv(stem + "-closed.csv", grid, tr);
      const std::string fs = ctx.WriteResponseCsv(stem + "-sensitivity.csv", grid, sr);
      const std::string lt = VariantLineStyle(vr.variant);
      lm.series.push_back({fl, 1, 4, vr.variant, "lines", lt});
      tm.series.push_back({ft, 1, 4, vr.variant, "lines", lt});
      sm.series.push_back({fs, 1, 4, vr.variant, "lines", lt});
    }
    ol.panels = {lm, tm, sm};
    ol.height_px = 1100;
    sec.figures.push_back(ctx.AddFigure(
        ol,
        "Open-loop gain |C G|, closed-loop |T| and sensitivity |S| of each controller on its "
        "own stage (true response), each up to its stage's Nyquist frequency. The repetitive "
        "controllers have peaks of |L| (dips of |S|) at the harmonics of their stage's "
        "period, 1 / (N Ts)."));
  }

  // Paper 002 Fig. 14: pole locations of the RC memory loops.
  {
    ctx.Progress("designs", "memory poles");
    Figure pf{"fig-poles",
              "Poles of the RC memory loop near the harmonics (paper 002 Fig. 14)",
              {},
              900,
              480};
    Plot pp{"",
            "pole frequency arg(z) / (2 pi Ts) (Hz)",
            "pole radius |z|",
            false,
            false,
            std::pair{0.0, 600.0},
            std::nullopt,
            {},
            {}};
    int k = 0;
    for (const VariantRun& vr : ctx.variants()) {
      ++k;
      if (!FindStructure(vr.design.structure).memory) continue;  // no memory loop
      const std::vector<Complex> poles = MemoryPoles(vr.design);
      std::vector<double> f, r;
      for (const Complex& z : poles) {
        const double fh = std::arg(z) / (2 * M_PI * vr.design.sample_period_s);
        if (fh < 0 || fh > 600.0 || std::abs(z) < 0.9) continue;
        f.push_back(fh);
        r.push_back(std::abs(z));
      }
      const std::string file =
          ctx.WriteCsvFile("fig-poles-" + vr.variant + ".csv", {"freq_hz", "radius"}, {f, r});
      pp.series.push_back({file, 1, 2, vr.variant, "points",
                           VariantColour(vr.variant) + " pt " + std::to_string(5 + k) + " ps 0.8"});
    }
    pf.panels = {pp};
    if (pp.series.empty()) return;  // only pid-notch selected: no memory loop to show
    sec.figures.push_back(ctx.AddFigure(
        pf,
        "Roots of each design's RC memory loop 1 - M(z) (M of its structure: W of plug-in-rc, "
        "H of parallel-rc, H1 H2 of fig2-rc; variants/structure.h) with |z| > 0.9, as "
        "frequency and radius: a zero-phase memory keeps its poles on the harmonics "
        "k/(N Ts); a causal Q filter and lead shift them."));
  }
}

}  // namespace rcbench
