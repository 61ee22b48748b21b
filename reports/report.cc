#include "reports/report.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <future>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "io/atomic_file.h"
#include "io/csv.h"
#include "reports/context.h"
#include "reports/interrupt.h"
#include "reports/out_dir.h"
#include "variants/presets.h"
#include "verify/claims.h"
#include "verify/papers.h"
#include "verify/sweep.h"

namespace rcbench {

namespace fs = std::filesystem;

ReportContext::ReportContext(ReportConfig config, std::string dir)
    : config_(std::move(config)), dir_(std::move(dir)) {}

std::string ReportContext::WriteCsvFile(const std::string& name,
                                        const std::vector<std::string>& header,
                                        const std::vector<std::vector<double>>& columns,
                                        const std::map<std::string, std::string>& metadata) {
  WriteCsv(dir_ + "/" + name, header, columns, metadata);
  return name;
}

std::vector<double> UnwrappedPhaseDeg(const std::vector<std::complex<double>>& v) {
  std::vector<double> out(v.size());
  double prev = 0.0, offset = 0.0;
  for (size_t i = 0; i < v.size(); ++i) {
    const double a = std::arg(v[i]);
    if (i > 0) {
      const double d = a - prev;
      if (d > M_PI) offset -= 2 * M_PI;
      if (d < -M_PI) offset += 2 * M_PI;
    }
    prev = a;
    out[i] = (a + offset) * 180.0 / M_PI;
  }
  return out;
}

std::vector<double> MagnitudeDb(const std::vector<std::complex<double>>& v) {
  std::vector<double> out(v.size());
  for (size_t i = 0; i < v.size(); ++i)
    out[i] = 20.0 * std::log10(std::max(std::abs(v[i]), 1e-300));
  return out;
}

std::string ReportContext::WriteResponseCsv(const std::string& name,
                                            const std::vector<double>& freq_hz,
                                            const std::vector<std::complex<double>>& value) {
  std::vector<double> re(value.size()), im(value.size());
  for (size_t i = 0; i < value.size(); ++i) {
    re[i] = value[i].real();
    im[i] = value[i].imag();
  }
  return WriteCsvFile(name, {"freq_hz", "re", "im", "mag_db", "phase_deg"},
                      {freq_hz, re, im, MagnitudeDb(value), UnwrappedPhaseDeg(value)});
}

FigureRef ReportContext::AddFigure(Figure f, const std::string& caption) {
  FigureRef r;
  r.id = f.id;
  r.caption = caption;
  r.svg = f.id + ".svg";
  r.png = config_.png ? f.id + ".png" : "";
  for (const Plot& p : f.panels)
    for (const PlotSeries& s : p.series)
      if (std::find(r.data_files.begin(), r.data_files.end(), s.data_file) == r.data_files.end())
        r.data_files.push_back(s.data_file);
  figures_.push_back(std::move(f));
  return r;
}

Cell ReportContext::Value(const std::string& id, double value, int digits,
                          const std::string& note) {
  if (results_.Find(id)) throw std::logic_error("duplicate result id " + id);
  results_.results.push_back({id, value, note});
  return NumberCell(value, digits, id);
}

Cell ReportContext::Cite(const std::string& id, int digits, const std::string& fallback_id) const {
  const ResultValue* v = results_.Find(id);
  if (!v && !fallback_id.empty()) v = results_.Find(fallback_id);
  if (!v) return TextCell("n/a");
  return NumberCell(v->value, digits, v->id);
}

const StageRun* ReportContext::Run(const std::string& preset) const {
  for (const StageRun& r : runs_)
    if (r.preset.name == preset) return &r;
  return nullptr;
}

std::string PresetOfVariant(const std::string& variant) { return OwnPreset(variant); }

std::vector<std::string> ReferencesOf(const std::string& preset,
                                      const std::vector<std::string>& shapes) {
  const std::vector<std::string> paper = PaperReferences(preset);
  std::vector<std::string> r;
  for (const std::string& shape : shapes)
    for (const std::string& ref : paper)
      if (ref.rfind(shape + ":", 0) == 0) r.push_back(ref);
  return r.empty() ? paper : r;  // a stage whose paper tracks none of the shapes: its own
}

void ReportContext::Unavailable(Section& s, const std::string& what) {
  s.notes.push_back(what + ": not available in this build.");
  unavailable_.push_back(what);
}

void ReportContext::Progress(const std::string& stage, const std::string& message) {
  if (!config_.progress) return;
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "\r\033[K[%6.1f s] %-12s %s", t, stage.c_str(), message.c_str());
  std::fflush(stderr);
}

namespace {

double Get(const ReportContext& ctx, const std::string& id) {
  const ResultValue* v = ctx.Find(id);
  return v ? v->value : NAN;
}

// The top of the page: the few numbers a reader wants first, from results.json.
void KeyFindings(ReportContext& ctx) {
  std::vector<std::string>& k = ctx.doc().key_findings;
  auto f = [](double v, int d) { return FormatNumber(v, d); };
  // Stability of a design on its own stage, from the verification set's exact test.
  auto verdict = [&](const std::string& stage, const std::string& v) -> std::string {
    const double st = Get(ctx, stage + "/" + v + "/stable");
    return !std::isfinite(st) ? "stability n/a" : st > 0.5 ? "proven stable" : "NOT stable";
  };
  {
    const Paper000Comparison& p0 = Paper000();
    std::string line = "Paper 000 Table I (" + p0.table1_reference + "): e_rms";
    std::string paper;
    bool any = false;
    std::vector<double> e;
    for (const PrintedTracking& row : p0.table1) {
      e.push_back(
          Get(ctx, p0.stage + "/" + row.variant + "/" + p0.table1_reference + "/sensor/e_rms_pct"));
      any = any || std::isfinite(e.back());
      line += std::string(e.size() > 1 ? " and " : " ") + f(e.back(), 3) + " % with " +
              row.short_label + " [" + verdict(p0.stage, row.variant) + "]";
      paper += (paper.empty() ? "" : " and ") + f(row.e_rms_pct, 3) + " %";
    }
    if (any && e.size() == 2)
      k.push_back(line + " under the physical sensor model (ratio " + f(e[0] / e[1], 3) +
                  "), against the paper's measured " + paper + ".");
  }
  const Paper002Comparison& p2 = Paper002();
  for (const std::string& r : p2.references) {
    const std::string stage = p2.stage;
    std::vector<std::pair<double, std::string>> rank;
    for (const std::string& v : p2.best_first) {
      const double e = Get(ctx, stage + "/" + v + "/" + r + "/sensor/e_rms_pct");
      if (std::isfinite(e)) rank.emplace_back(e, v);
    }
    if (rank.size() != p2.best_first.size()) continue;
    bool paper_order = true;
    for (std::size_t i = 0; i + 1 < rank.size(); ++i)
      paper_order = paper_order && rank[i].first < rank[i + 1].first;
    std::sort(rank.begin(), rank.end());
    std::string line = "Paper 002, " + r + ", ranking by e_rms under the sensor model: ";
    for (std::size_t i = 0; i < rank.size(); ++i)
      line += (i ? ", " : "") + rank[i].second + " " + f(rank[i].first, 3) + " %" +
              (i ? " (" + f(rank[i].first / rank[0].first, 3) + "x)" : "") + " [" +
              verdict(stage, rank[i].second) + "]";
    k.push_back(line + "; the paper's ordering " + (paper_order ? "holds." : "does NOT hold."));
  }
  const double sr = Get(ctx, "report/printed/paper000_model/spectral_radius");
  if (std::isfinite(sr))
    k.push_back("Paper 000's printed 6th-order model is unstable (spectral radius " + f(sr, 4) +
                "): its two-decimal coefficients cannot be the plant; the suite identifies the "
                "stage instead.");
  for (std::string& line : ClaimFindings(ctx.results(), HandWrittenGates()))
    k.push_back(std::move(line));
  if (!ctx.failed_checks().empty()) {
    // The claims that do not hold are listed with their reasons above.
    std::string list;
    int claims = 0;
    for (const std::string& c : ctx.failed_checks()) {
      if (c.rfind("claim/", 0) == 0) {
        ++claims;
        continue;
      }
      list += (list.empty() ? "" : "; ") + c;
    }
    if (claims)
      list += (list.empty() ? "" : "; ") + std::string("the ") + std::to_string(claims) +
              " claims that do not hold (above)";
    k.push_back(std::to_string(ctx.failed_checks().size()) +
                " verification checks fail (marked FAIL in the tables): " + list + ".");
  }
  if (!ctx.inconclusive_checks().empty()) {
    std::string list;
    for (const std::string& c : ctx.inconclusive_checks()) list += (list.empty() ? "" : "; ") + c;
    k.push_back(std::to_string(ctx.inconclusive_checks().size()) +
                " sufficient conditions are not met by loops that the exact test proves stable "
                "(inconclusive, not failures): " +
                list + ".");
  }
}

// Title and introduction from what runs: the user's plant, or the registry's stages.
void SetTitle(ReportContext& ctx) {
  const ReportConfig& c = ctx.config();
  const std::string count = std::to_string(c.variants.size()) +
                            (c.variants.size() == 1 ? " controller" : " controllers") + " compared";
  const std::string seed = " Seed " + std::to_string(c.seed) + ".";
  if (c.has_measured()) {
    const std::string what = !c.data_csv.empty()    ? "the u,y data " + c.data_csv
                             : !c.data_etfe.empty() ? "the ETFE " + c.data_etfe
                             : !c.data_frf.empty()  ? "the frequency response " + c.data_frf
                                                    : "the model " + c.data_model;
    ctx.doc().title = "Repetitive control of the user's plant: " + count;
    ctx.doc().subtitle =
        "Generated by rcbench report from " + what +
        (!c.data_model.empty() &&
                 (!c.data_csv.empty() || !c.data_etfe.empty() || !c.data_frf.empty())
             ? " with the model " + c.data_model
             : std::string()) +
        ": identification, a design of every variant for this plant, exact stability on "
        "the model, small-gain on the measured bins, and predicted tracking." +
        seed;
    return;
  }
  std::string stages;
  for (std::size_t i = 0; i < c.presets.size(); ++i) {
    const PlantPreset p = GetPlantPreset(c.presets[i]);
    stages += std::string(i == 0                      ? ""
                          : i + 1 == c.presets.size() ? " and "
                                                      : ", ") +
              p.name + " (" + FormatNumber(1.0 / p.spec.sample_period_s, 6) + " Hz, " +
              std::to_string(p.spec.modes.size()) +
              (p.spec.modes.size() == 1 ? " mode" : " modes") + ")";
  }
  ctx.doc().title = "Repetitive control of piezoelectric nanopositioners: " + count;
  ctx.doc().subtitle = "Generated by rcbench report from simulated experiments on the " +
                       std::to_string(c.presets.size()) + " registered stage" +
                       (c.presets.size() == 1 ? "" : "s") + " " + stages +
                       " (plant/presets.h describes each)." + seed;
}

}  // namespace

std::vector<std::string> ClaimFindings(const ResultSet& results, const std::vector<Gate>& gates) {
  // Claims with the same statement and reason under several noise conditions are one item.
  struct Item {
    std::string what, reason;
    std::vector<std::string> conditions;
  };
  std::vector<Item> held, missed;
  int claims = 0, n_missed = 0;
  const std::string head = "claim/", tail = "/holds";
  for (const ResultValue& v : results.results) {
    if (v.id.size() <= head.size() + tail.size() || v.id.rfind(head, 0) != 0 ||
        v.id.compare(v.id.size() - tail.size(), tail.size(), tail) != 0)
      continue;
    ++claims;
    const std::string claim = v.id.substr(0, v.id.size() - tail.size());
    // "claim/paper002/order/sensor/sine/noncausal_over_standard" -> where the claim is made,
    // "paper002 order sine" (every segment but the condition and the last), and the
    // condition "sensor".
    std::vector<std::string> seg;
    std::stringstream ss(claim.substr(head.size()));
    for (std::string s; std::getline(ss, s, '/');) seg.push_back(s);
    std::string cond, where;
    for (std::size_t i = 0; i < seg.size(); ++i) {
      if (seg[i] == "ideal" || seg[i] == "sensor")
        cond = seg[i];
      else if (i + 1 < seg.size() || i < 2)
        where += (where.empty() ? "" : " ") + seg[i];
    }
    const std::string what = where + ": " + v.note;
    const bool holds = v.value > 0.5;
    n_missed += !holds;
    std::string reason;
    if (!holds) {
      reason = ExpectedFailureReason(gates, claim);
      if (reason.empty()) reason = "not a known failure: verify/gates.toml gives no reason";
    }
    std::vector<Item>& list = holds ? held : missed;
    auto it = std::find_if(list.begin(), list.end(),
                           [&](const Item& i) { return i.what == what && i.reason == reason; });
    if (it == list.end()) it = list.insert(list.end(), Item{what, reason, {}});
    if (!cond.empty() &&
        std::find(it->conditions.begin(), it->conditions.end(), cond) == it->conditions.end())
      it->conditions.push_back(cond);
  }
  auto text = [](const Item& i) {
    std::string c;
    for (const std::string& s : i.conditions) c += (c.empty() ? "" : ", ") + s;
    return i.what + (c.empty() ? "" : " (" + c + ")") +
           (i.reason.empty() ? "" : " -- why: " + i.reason);
  };
  std::vector<std::string> out;
  if (!claims) return out;
  std::string line = std::to_string(claims - n_missed) + " of " + std::to_string(claims) +
                     " named checks of the papers' claims hold (Table of claims, section "
                     "Tracking)";
  for (std::size_t i = 0; i < held.size(); ++i) line += (i ? "; " : ": ") + text(held[i]);
  out.push_back(line + ".");
  if (n_missed) {
    line = std::to_string(n_missed) + " do not hold, each for the reason verify/gates.toml gives";
    for (std::size_t i = 0; i < missed.size(); ++i) line += (i ? "; " : ": ") + text(missed[i]);
    out.push_back(line + ".");
  }
  return out;
}

ReportOutcome RunReport(const ReportOptions& options) {
  ValidateReportConfig(options.config);
  fs::path out = fs::absolute(options.out_dir).lexically_normal();
  if (out.filename().empty()) out = out.parent_path();  // "dir/" names dir
  out = ResolveOutDir(options.out_dir, out);
  const OutDirSnapshot seen = CheckOutDir(options.out_dir, out);
  RemoveStaleTemporaries(out);
  const fs::path tmp = ReportTempDir(out, ::getpid());
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp);
  const InterruptCleanup on_interrupt(tmp);  // SIGTERM, SIGINT, SIGHUP remove tmp
  WriteFileAtomic((tmp / kReportMarker).string(),
                  "written by rcbench report; the next report with this --out replaces this "
                  "directory\n");

  ReportOutcome outcome;
  try {
    ReportContext ctx(options.config, tmp.string());
    const GnuplotAvailability gp = ProbeGnuplot(tmp.string());
    if (!gp.gnuplot || !gp.svg)
      throw std::runtime_error(
          "gnuplot with the svg terminal is required (Debian gnuplot-nox); " +
          std::string(gp.version_status < 0 ? "gnuplot could not be started (not installed, or "
                                              "no memory for it: ulimit -v?)"
                      : !gp.gnuplot
                          ? "gnuplot --version exited " + std::to_string(gp.version_status)
                          : "its svg terminal failed"));
    if (!gp.pngcairo) ctx.mutable_config().png = false;
    SetTitle(ctx);

    if (ctx.config().has_measured()) {
      StageMeasuredData(ctx);
      if (ctx.config().sweep) {  // robustness around the user's plant model
        std::vector<ControllerDesign> designs;
        for (const VariantRun& vr : ctx.variants())
          if (vr.preset == "measured") designs.push_back(vr.design);
        const MeasuredRun& m = *ctx.measured();
        std::string why;  // a model the sweep cannot perturb (no resonance, feedthrough)
        try {
          FirstResonance(m.model);
        } catch (const std::invalid_argument& e) {
          why = e.what();
        }
        if (why.empty() && m.model.RelativeDelay() < 1)
          why = "the model has feedthrough (num[0] != 0 with delay 0)";
        if (why.empty())
          StageModelRobustness(ctx, designs, m.model, m.model_text);
        else
          ctx.Unavailable(
              ctx.doc().AddSection("model-robustness", "Robustness around the plant model"),
              "no sweep around " + m.model_text + ": " + why);
      }
    } else {
      // The verification set runs on the other core while the report's own stages run.
      DefaultResultsOptions dro;
      dro.periods = ctx.config().tracking_periods;
      std::future<ResultSet> verification;
      if (ctx.config().verification)
        verification = std::async(std::launch::async, [dro] { return ComputeDefaultResults(dro); });
      try {
        StagePlant(ctx);
        StagePrintedNumbers(ctx);
        StageDesigns(ctx);
        StageStability(ctx);
      } catch (...) {
        if (verification.valid()) verification.wait();
        throw;
      }
      if (verification.valid()) {
        ctx.Progress("verify", "waiting for the verification set");
        for (ResultValue& v : verification.get().results) {
          if (ctx.Find(v.id)) throw std::logic_error("duplicate result id " + v.id);
          ctx.results().results.push_back(std::move(v));
        }
      }
      StageTracking(ctx);
      StageNoise(ctx);
      StageOddHarmonic(ctx);
      StageRobustness(ctx);
      StagePeriodMismatch(ctx);
      KeyFindings(ctx);
    }
    if (ctx.config().bench) StageCost(ctx);
    StageReproducibility(ctx);

    ctx.Progress("figures", "rendering " + std::to_string(ctx.figures().size()) + " figures");
    RenderFigures(ctx.dir(), ctx.figures(), ctx.config().png);

    Document& doc = ctx.doc();
    doc.files.insert(doc.files.begin(),
                     {{"summary.md", "this report as Markdown"},
                      {"results.json", "every computed number (deterministic for a seed)"},
                      {"bench.json", "per-sample timings of this run (machine-dependent)"}});
    WriteFileAtomic(ctx.dir() + "/results.json", ResultsToJson(ctx.results()).dump(1) + "\n");
    WriteFileAtomic(ctx.dir() + "/bench.json", ctx.bench().dump(2) + "\n");
    WriteFileAtomic(ctx.dir() + "/summary.md", RenderMarkdown(doc));
    WriteFileAtomic(ctx.dir() + "/index.html", RenderHtml(doc));

    outcome.figures = static_cast<int>(ctx.figures().size());
    for (const auto& s : doc.sections) outcome.tables += static_cast<int>(s.tables.size());
    outcome.unavailable = ctx.unavailable();
    outcome.failed_checks = ctx.failed_checks();
    if (ctx.config().progress) std::fprintf(stderr, "\r\033[K");
    MoveReportIntoPlace(tmp, out, seen);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  outcome.out_dir = out.string();
  return outcome;
}

}  // namespace rcbench
