#include "verify/sweep.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "io/csv.h"
#include "plant/decorators.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "variants/presets.h"
#include "verify/argument_principle.h"
#include "verify/loop.h"
#include "verify/simulate.h"

namespace rcbench {
namespace {

struct VariantSetup {
  std::string preset, reference;
};
// The variant's own stage and its paper's triangle reference.
VariantSetup SetupOf(const std::string& v) {
  return {OwnPreset(v), PaperTriangleReference(OwnPreset(v))};
}

ModalSpec Perturb(ModalSpec s, const SweepPoint& p) {
  s.modes[0].freq_hz *= p.freq_scale;
  s.modes[0].zeta *= p.zeta_scale;
  for (Mode& m : s.modes) m.dc_gain *= p.gain_scale;
  s.delay_samples += p.extra_delay;
  return s;
}

SweepRow RunPoint(const ControllerDesign& d, const SweepPoint& p, int periods) {
  const VariantSetup su = SetupOf(p.variant);
  const ModalSpec spec = Perturb(GetPlantPreset(su.preset).spec, p);
  SweepRow row;
  row.point = p;
  const ArgumentPrincipleResult a = ArgumentPrincipleTest(BuildLoop(d, PlantModelFromSpec(spec)));
  // "stable" as the exact test says: no closed-loop pole outside the unit circle and none on
  // it but the structure's hidden marginal modes (parallel-rc's at z = 1 does not grow and
  // does not disqualify a point; any other pole on the circle does).
  row.stable = a.stable;
  row.unstable_poles = a.unstable_closed_loop;
  row.e_rms_pct = row.e_max_pct = std::numeric_limits<double>::infinity();
  if (!row.stable) return row;
  std::unique_ptr<Plant> plant = std::make_unique<ModalPlant>(spec);
  if (p.noise_std_um > 0)
    plant = WithNoise(std::move(plant),
                      {.std_um = p.noise_std_um, .seed = static_cast<std::uint64_t>(p.index + 1)});
  auto c = MakeController(d);
  SimulationOptions so;
  so.periods = periods;
  const SimulationResult s = Simulate(*c, *plant, ParseReference(su.reference), so);
  row.e_rms_pct = s.metrics.e_rms_pct;
  row.e_max_pct = s.metrics.e_max_pct;
  return row;
}

}  // namespace

SweepSpec DefaultSweep() {
  SweepSpec s;
  s.variants = VariantNames();
  return s;
}

std::vector<SweepPoint> EnumerateSweep(const SweepSpec& s) {
  std::vector<SweepPoint> pts;
  long i = 0;
  const std::vector<std::string> vs = s.variants.empty() ? VariantNames() : s.variants;
  for (const std::string& v : vs)
    for (double f : s.freq_scales)
      for (double z : s.zeta_scales)
        for (double g : s.gain_scales)
          for (int dly : s.extra_delays)
            for (double nz : s.noise_std_um) pts.push_back({i++, v, f, z, g, dly, nz});
  return pts;
}

Shard ParseShard(const std::string& t) {
  const size_t slash = t.find('/');
  Shard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    size_t a = 0, b = 0;
    s.index = std::stoi(t.substr(0, slash), &a);
    s.count = std::stoi(t.substr(slash + 1), &b);
    if (a != slash || b != t.size() - slash - 1) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("shard '" + t + "' must be i/n with integers");
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count)
    throw std::invalid_argument("shard '" + t + "' needs 0 <= i < n");
  return s;
}

std::vector<SweepRow> RunSweep(const SweepSpec& s, Shard shard, int threads) {
  if (s.periods < 5) throw std::invalid_argument("sweep periods must be >= 5");
  if (threads < 0 || threads > kMaxSweepThreads)
    throw std::invalid_argument("sweep threads " + std::to_string(threads) + " outside [0, " +
                                std::to_string(kMaxSweepThreads) + "] (0 = all cores)");
  std::vector<SweepPoint> mine;
  for (const SweepPoint& p : EnumerateSweep(s))
    if (p.index % shard.count == shard.index) mine.push_back(p);
  // Designs once per variant (the inverse presets run an identification).
  std::map<std::string, ControllerDesign> designs;
  for (const SweepPoint& p : mine)
    if (!designs.count(p.variant))
      designs[p.variant] = DesignFromPreset(p.variant, SetupOf(p.variant).preset);
  if (threads == 0)
    threads = static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u,
                                          static_cast<unsigned>(kMaxSweepThreads)));
  threads = static_cast<int>(std::min<size_t>(threads, std::max<size_t>(mine.size(), 1)));
  std::vector<SweepRow> rows(mine.size());
  std::atomic<size_t> next{0};
  std::mutex err_mu;
  std::string err;
  auto worker = [&] {
    for (size_t i = next++; i < mine.size(); i = next++) {
      try {
        rows[i] = RunPoint(designs.at(mine[i].variant), mine[i], s.periods);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> l(err_mu);
        err = "sweep point " + std::to_string(mine[i].index) + ": " + e.what();
      }
    }
  };
  // A thread the system refuses (std::system_error, or bad_alloc for its state) must not
  // unwind past the joinable threads already started (that is std::terminate): stop
  // starting more and let the started ones, or this thread if none, take every point.
  std::vector<std::thread> pool;
  try {
    pool.reserve(threads);
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  } catch (const std::exception&) {
  }
  if (pool.empty()) worker();
  for (auto& t : pool) t.join();
  if (!err.empty()) throw std::runtime_error(err);
  return rows;
}

std::string SweepRowsToCsv(const std::vector<SweepRow>& rows) {
  std::ostringstream os;
  os.precision(17);
  os << "index,variant,freq_scale,zeta_scale,gain_scale,extra_delay,noise_std_um,stable,unstable_"
        "poles,"
        "e_rms_pct,e_max_pct\n";
  for (const SweepRow& r : rows) {
    const SweepPoint& p = r.point;
    os << p.index << ',' << p.variant << ',' << p.freq_scale << ',' << p.zeta_scale << ','
       << p.gain_scale << ',' << p.extra_delay << ',' << p.noise_std_um << ',' << (r.stable ? 1 : 0)
       << ',' << r.unstable_poles << ',' << (std::isfinite(r.e_rms_pct) ? r.e_rms_pct : -1) << ','
       << (std::isfinite(r.e_max_pct) ? r.e_max_pct : -1) << '\n';
  }
  return os.str();
}

std::vector<SweepRow> SweepRowsFromCsv(const std::string& text, const std::string& file) {
  std::vector<SweepRow> rows;
  std::istringstream is(text);
  std::string line;
  int ln = 0;
  if (!std::getline(is, line) || line.rfind("index,variant", 0) != 0)
    throw std::invalid_argument(file + ": not a sweep CSV (header index,variant,...)");
  ++ln;
  while (std::getline(is, line)) {
    ++ln;
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string tok;
    while (std::getline(ss, tok, ',')) f.push_back(tok);
    if (f.size() != 11)
      throw std::invalid_argument(file + ":" + std::to_string(ln) + ": expected 11 fields");
    try {
      SweepRow r;
      r.point = {std::stol(f[0]), f[1],           std::stod(f[2]), std::stod(f[3]), std::stod(f[4]),
                 std::stoi(f[5]), std::stod(f[6])};
      r.stable = f[7] == "1";
      r.unstable_poles = std::stoi(f[8]);
      const double inf = std::numeric_limits<double>::infinity();
      r.e_rms_pct = std::stod(f[9]) < 0 ? inf : std::stod(f[9]);
      r.e_max_pct = std::stod(f[10]) < 0 ? inf : std::stod(f[10]);
      rows.push_back(r);
    } catch (const std::exception&) {
      throw std::invalid_argument(file + ":" + std::to_string(ln) + ": malformed number");
    }
  }
  return rows;
}

std::vector<SweepRow> MergeSweepRows(const std::vector<std::vector<SweepRow>>& shards,
                                     long expected) {
  std::vector<SweepRow> all;
  for (const auto& s : shards) all.insert(all.end(), s.begin(), s.end());
  std::sort(all.begin(), all.end(),
            [](const SweepRow& a, const SweepRow& b) { return a.point.index < b.point.index; });
  for (size_t i = 1; i < all.size(); ++i)
    if (all[i].point.index == all[i - 1].point.index)
      throw std::invalid_argument("sweep merge: point " + std::to_string(all[i].point.index) +
                                  " appears twice");
  if (expected > 0) {
    if (static_cast<long>(all.size()) != expected)
      throw std::invalid_argument("sweep merge: " + std::to_string(all.size()) +
                                  " points, expected " + std::to_string(expected));
    for (long i = 0; i < expected; ++i)
      if (all[i].point.index != i)
        throw std::invalid_argument("sweep merge: point " + std::to_string(i) + " is missing");
  }
  return all;
}

std::vector<SweepSummary> SummariseSweep(const std::vector<SweepRow>& rows) {
  std::map<std::string, std::vector<const SweepRow*>> by;
  std::vector<std::string> order;
  for (const SweepRow& r : rows) {
    if (!by.count(r.point.variant)) order.push_back(r.point.variant);
    by[r.point.variant].push_back(&r);
  }
  std::vector<SweepSummary> out;
  for (const std::string& v : order) {
    SweepSummary s;
    s.variant = v;
    std::map<double, bool> f, z, g;
    std::map<int, bool> dl;
    for (const SweepRow* r : by[v]) {
      ++s.points;
      if (r->stable) {
        ++s.stable_points;
        s.worst_e_rms_pct = std::max(s.worst_e_rms_pct, r->e_rms_pct);
      }
      auto upd = [&](auto& m, auto key) {
        auto it = m.find(key);
        m[key] = (it == m.end() ? true : it->second) && r->stable;
      };
      upd(f, r->point.freq_scale);
      upd(z, r->point.zeta_scale);
      upd(g, r->point.gain_scale);
      upd(dl, r->point.extra_delay);
    }
    for (auto [k, ok] : f)
      if (ok) s.robust_freq_scales.push_back(k);
    for (auto [k, ok] : z)
      if (ok) s.robust_zeta_scales.push_back(k);
    for (auto [k, ok] : g)
      if (ok) s.robust_gain_scales.push_back(k);
    for (auto [k, ok] : dl)
      if (ok) s.robust_extra_delays.push_back(k);
    out.push_back(s);
  }
  return out;
}

std::vector<MismatchRow> RunPeriodMismatch(const std::vector<std::string>& variants,
                                           const std::vector<double>& deltas, int periods) {
  std::vector<MismatchRow> out;
  for (const std::string& v : variants) {
    const VariantSetup su = SetupOf(v);
    const ControllerDesign d = DesignFromPreset(v, su.preset);
    const ReferenceSpec base = ParseReference(su.reference);
    const double n = ReferencePeriodSamples(base, d.sample_period_s);
    for (double delta : deltas) {
      const ReferenceSpec ref = WithFrequency(base, 1.0 / ((n + delta) * d.sample_period_s));
      ModalPlant p(GetPlantPreset(su.preset).spec);
      auto c = MakeController(d);
      SimulationOptions so;
      so.periods = periods;
      out.push_back({v, delta, Simulate(*c, p, ref, so).metrics.e_rms_pct});
    }
  }
  return out;
}

}  // namespace rcbench
