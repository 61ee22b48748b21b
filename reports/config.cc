#include "reports/config.h"

#include <toml++/toml.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/input_error.h"
#include "plant/presets.h"
#include "variants/controller.h"
#include "variants/presets.h"
#include "verify/metrics.h"

namespace rcbench {
namespace {

// The allowed names are the registries' (plant/presets.h, variants/controller.h).
const std::vector<std::string> kPresets = PlantPresetNames();
const std::vector<std::string> kVariants = VariantNames();
const std::vector<std::string> kReferences{"sine", "triangle"};

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

class Reader {
 public:
  Reader(const toml::table& root, std::string file) : root_(root), file_(std::move(file)) {}

  int Line(const toml::node* n) const { return n ? static_cast<int>(n->source().begin.line) : 0; }

  // Rejects keys not in `allowed` (so a typo is an error, not a silent default).
  void CheckKeys(const toml::table& t, const std::string& where,
                 const std::set<std::string>& allowed) const {
    for (const auto& [k, v] : t) {
      const std::string key(k.str());
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        throw InputError(file_, Line(&v), where.empty() ? key : where + "." + key,
                         "unknown key (allowed: " + list + ")");
      }
    }
  }

  void Number(const toml::table& t, const std::string& where, const std::string& key, double lo,
              double hi, double& out) const {
    const toml::node* n = t.get(key);
    if (!n) return;
    const std::string field = where.empty() ? key : where + "." + key;
    std::optional<double> v = n->value<double>();
    if (!v || !(*v >= lo && *v <= hi)) {
      std::ostringstream os;
      os << "must be a number in [" << lo << ", " << hi << "]";
      throw InputError(file_, Line(n), field, os.str());
    }
    out = *v;
  }

  void Integer(const toml::table& t, const std::string& where, const std::string& key, long long lo,
               long long hi, long long& out) const {
    const toml::node* n = t.get(key);
    if (!n) return;
    const std::string field = where.empty() ? key : where + "." + key;
    if (!n->is_integer() || *n->value<long long>() < lo || *n->value<long long>() > hi)
      throw InputError(
          file_, Line(n), field,
          "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    out = *n->value<long long>();
  }

  void Int(const toml::table& t, const std::string& where, const std::string& key, int lo, int hi,
           int& out) const {
    long long v = out;
    Integer(t, where, key, lo, hi, v);
    out = static_cast<int>(v);
  }

  void Bool(const toml::table& t, const std::string& where, const std::string& key,
            bool& out) const {
    const toml::node* n = t.get(key);
    if (!n) return;
    if (!n->is_boolean())
      throw InputError(file_, Line(n), where.empty() ? key : where + "." + key,
                       "must be true or false");
    out = *n->value<bool>();
  }

  void Names(const toml::table& t, const std::string& key, const std::vector<std::string>& allowed,
             std::vector<std::string>& out) const {
    const toml::node* n = t.get(key);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a || a->empty())
      throw InputError(file_, Line(n), key,
                       "must be a non-empty array of names (allowed: " + Join(allowed) + ")");
    std::vector<std::string> v;
    std::vector<int> lines;
    for (const auto& e : *a) {
      std::optional<std::string> s = e.value<std::string>();
      if (!s || std::find(allowed.begin(), allowed.end(), *s) == allowed.end())
        throw InputError(file_, Line(&e), key,
                         "unknown name" + (s ? " '" + *s + "'" : std::string()) +
                             " (allowed: " + Join(allowed) + ")");
      // A repeated name is refused, not dropped: it is more likely a typo for another.
      if (const auto it = std::find(v.begin(), v.end(), *s); it != v.end())
        throw InputError(file_, Line(&e), key,
                         "names '" + *s + "' twice (first at line " +
                             std::to_string(lines[static_cast<std::size_t>(it - v.begin())]) +
                             "); each may appear once (allowed: " + Join(allowed) + ")");
      v.push_back(*s);
      lines.push_back(Line(&e));
    }
    out = v;
  }

  const toml::table* Sub(const std::string& key) const {
    const toml::node* n = root_.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) throw InputError(file_, Line(n), key, "must be a table [" + key + "]");
    return n->as_table();
  }

 private:
  const toml::table& root_;
  std::string file_;
};

// Each variant runs on its own paper's stage; one whose stage is not selected would be left
// out of every table without a word. The first such variant, or "".
std::string VariantOffStage(const ReportConfig& c) {
  for (const std::string& v : c.variants)
    if (std::find(c.presets.begin(), c.presets.end(), OwnPreset(v)) == c.presets.end()) return v;
  return "";
}
std::string OffStageMessage(const std::string& v) {
  return "names " + v + ", which runs on its paper's stage " + OwnPreset(v) +
         ", not in presets; add that stage to presets or remove the variant";
}

}  // namespace

ReportConfig ParseReportConfig(const std::string& text, const std::string& file, ReportConfig c) {
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, static_cast<int>(e.source().begin.line), "",
                     std::string("TOML syntax: ") + std::string(e.description()));
  }
  Reader r(root, file);
  r.CheckKeys(root, "",
              {"seed", "presets", "variants", "references", "verification", "identification",
               "tracking", "sweep", "bench", "figures"});
  r.Bool(root, "", "verification", c.verification);
  long long seed = static_cast<long long>(c.seed);
  r.Integer(root, "", "seed", 0, (1LL << 62), seed);
  c.seed = static_cast<std::uint64_t>(seed);
  r.Names(root, "presets", kPresets, c.presets);
  r.Names(root, "variants", kVariants, c.variants);
  r.Names(root, "references", kReferences, c.references);
  // Without a `variants` key, selecting stages selects their variants; a variant named
  // explicitly must run on a selected stage.
  if (!root.get("variants") && root.get("presets"))
    c.variants.erase(std::remove_if(c.variants.begin(), c.variants.end(),
                                    [&](const std::string& v) {
                                      return std::find(c.presets.begin(), c.presets.end(),
                                                       OwnPreset(v)) == c.presets.end();
                                    }),
                     c.variants.end());
  if (const std::string v = VariantOffStage(c); !v.empty()) {
    const toml::node* n = root.get("variants") ? root.get("variants") : root.get("presets");
    throw InputError(file, n ? static_cast<int>(n->source().begin.line) : 0,
                     root.get("variants") ? "variants" : "presets", OffStageMessage(v));
  }
  if (const toml::table* t = r.Sub("identification")) {
    r.CheckKeys(*t, "identification",
                {"noise_std_um", "periods", "discard_periods", "amplitude_v"});
    r.Number(*t, "identification", "noise_std_um", 0.0, 1.0, c.ident_noise_std_um);
    r.Int(*t, "identification", "periods", 1, 1000, c.ident_periods);
    r.Int(*t, "identification", "discard_periods", -1, 10000, c.ident_discard_periods);
    r.Number(*t, "identification", "amplitude_v", 1e-6, 100.0, c.ident_amplitude_v);
  }
  if (const toml::table* t = r.Sub("tracking")) {
    r.CheckKeys(*t, "tracking", {"periods"});
    r.Int(*t, "tracking", "periods", kMinTrackingPeriods, 10000, c.tracking_periods);
  }
  if (const toml::table* t = r.Sub("sweep")) {
    r.CheckKeys(*t, "sweep", {"enabled", "points"});
    r.Bool(*t, "sweep", "enabled", c.sweep);
    r.Int(*t, "sweep", "points", 2, 15, c.sweep_points);
  }
  if (const toml::table* t = r.Sub("bench")) {
    r.CheckKeys(*t, "bench", {"enabled", "budget_ms"});
    r.Bool(*t, "bench", "enabled", c.bench);
    r.Number(*t, "bench", "budget_ms", 10.0, 10000.0, c.bench_budget_ms);
  }
  if (const toml::table* t = r.Sub("figures")) {
    r.CheckKeys(*t, "figures", {"png"});
    r.Bool(*t, "figures", "png", c.png);
  }
  return c;
}

static_assert(kMinTrackingPeriods == MetricOptions{}.metric_periods,
              "a tracking run must cover the metrics' window");

ReportConfig LoadReportConfig(const std::string& path, ReportConfig base) {
  return ParseReportConfig(ReadFile(path, kMaxTomlInputBytes), path, std::move(base));
}

void ValidateReportConfig(const ReportConfig& c) {
  auto fail = [](const std::string& field, const std::string& what) {
    throw std::invalid_argument("report config: " + field + " " + what);
  };
  if (c.presets.empty()) fail("presets", "must name at least one preset (" + Join(kPresets) + ")");
  if (c.variants.empty())
    fail("variants", "must name at least one variant (" + Join(kVariants) + ")");
  if (c.references.empty()) fail("references", "must name at least one of " + Join(kReferences));
  if (!(c.ident_noise_std_um >= 0 && c.ident_noise_std_um <= 1))
    fail("identification.noise_std_um", "must be in [0, 1]");
  if (c.ident_periods < 1 || c.ident_periods > 1000)
    fail("identification.periods", "must be in [1, 1000]");
  if (c.ident_discard_periods < -1 || c.ident_discard_periods > 10000)
    fail("identification.discard_periods", "must be in [0, 10000] or -1 (automatic)");
  if (c.tracking_periods < kMinTrackingPeriods || c.tracking_periods > 10000)
    fail("tracking.periods", "must be in [" + std::to_string(kMinTrackingPeriods) + ", 10000]");
  if (c.sweep_points < 2 || c.sweep_points > 15) fail("sweep.points", "must be in [2, 15]");
  if (c.seed > (std::uint64_t{1} << 62))
    fail("seed", "must be in [0, 4611686018427387904], got " + std::to_string(c.seed));
  if (const std::string v = VariantOffStage(c); !v.empty()) fail("variants", OffStageMessage(v));
  if (c.has_measured()) {
    if (!c.data_csv.empty() + !c.data_etfe.empty() + !c.data_frf.empty() > 1)
      fail("--data", "--etfe and --frf are identifications of one plant: give one of them");
    if (c.data_period_samples != 0 &&
        (c.data_period_samples < 4 || c.data_period_samples > kMaxPeriodSamples))
      fail("--period-samples", "must be in [4, " + std::to_string(kMaxPeriodSamples) +
                                   "] (or 0: from the inputs), got " +
                                   std::to_string(c.data_period_samples));
    if (!(c.data_sample_rate_hz == 0 ||
          (c.data_sample_rate_hz > 0 && c.data_sample_rate_hz <= 1e9)))
      fail("--sample-rate-hz", "must be in (0, 1e9] (or 0: from the inputs)");
    if (c.data_discard_periods < 0)
      fail("--discard", "must be >= 0 (and leave at least 2 whole periods of the data)");
    if (c.data_discard_periods > 0 && c.data_csv.empty())
      fail("--discard", "drops periods of u,y data: give --data");
  }
}

}  // namespace rcbench
