#include "verify/sweep.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "core/format.h"
#include "io/csv.h"
#include "io/input_error.h"
#include "plant/decorators.h"
#include "plant/lti_plant.h"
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

// One point: the exact test on `model` (perturbed), then, if stable, the tracking of `ref`
// on `plant` (the same perturbed system as a simulated plant).
SweepRow EvaluatePoint(const ControllerDesign& d, const PlantModel& model,
                       std::unique_ptr<Plant> plant, const ReferenceSpec& ref, const SweepPoint& p,
                       int periods) {
  SweepRow row;
  row.point = p;
  const ArgumentPrincipleResult a = ArgumentPrincipleTest(BuildLoop(d, model));
  // "stable" as the exact test says: no closed-loop pole outside the unit circle and none on
  // it but the structure's hidden marginal modes (parallel-rc's at z = 1 does not grow and
  // does not disqualify a point; any other pole on the circle does).
  row.stable = a.stable;
  row.unstable_poles = a.unstable_closed_loop;
  row.e_rms_pct = row.e_max_pct = std::numeric_limits<double>::infinity();
  if (!row.stable) return row;
  if (p.noise_std_um > 0)
    plant = WithNoise(std::move(plant),
                      {.std_um = p.noise_std_um, .seed = static_cast<std::uint64_t>(p.index + 1)});
  auto c = MakeController(d);
  SimulationOptions so;
  so.periods = periods;
  const SimulationResult s = Simulate(*c, *plant, ref, so);
  row.e_rms_pct = s.metrics.e_rms_pct;
  row.e_max_pct = s.metrics.e_max_pct;
  return row;
}

SweepRow RunPoint(const ControllerDesign& d, const SweepPoint& p, int periods) {
  const VariantSetup su = SetupOf(p.variant);
  const ModalSpec spec = Perturb(GetPlantPreset(su.preset).spec, p);
  return EvaluatePoint(d, PlantModelFromSpec(spec), std::make_unique<ModalPlant>(spec),
                       ParseReference(su.reference), p, periods);
}

// The points of `shard`, after checking the spec and the thread count.
std::vector<SweepPoint> ShardPoints(const SweepSpec& s, Shard shard, int threads) {
  if (s.periods < kMinSweepPeriods || s.periods > kMaxSweepPeriods)
    throw std::invalid_argument("sweep periods " + std::to_string(s.periods) + " outside [" +
                                std::to_string(kMinSweepPeriods) + ", " +
                                std::to_string(kMaxSweepPeriods) + "]");
  CheckVariantList(s.variants);
  if (threads < 0 || threads > kMaxSweepThreads)
    throw std::invalid_argument("sweep threads " + std::to_string(threads) + " outside [0, " +
                                std::to_string(kMaxSweepThreads) + "] (0 = all cores)");
  std::vector<SweepPoint> mine;
  for (const SweepPoint& p : EnumerateSweep(s))
    if (p.index % shard.count == shard.index) mine.push_back(p);
  return mine;
}

// run(point) for every point on `threads` workers (0 = all cores), rows in point order.
std::vector<SweepRow> RunParallel(const std::vector<SweepPoint>& mine, int threads,
                                  const std::function<SweepRow(const SweepPoint&)>& run) {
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
        rows[i] = run(mine[i]);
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
  // Digits, '/', digits and nothing else: std::stoi skipped leading spaces (" 0/2" was
  // accepted, "0/2 " refused) and a sign.
  const size_t slash = t.find('/');
  auto digits = [](const std::string& d) {
    return !d.empty() && d.size() <= 9 &&
           std::all_of(d.begin(), d.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (slash == std::string::npos || !digits(t.substr(0, slash)) || !digits(t.substr(slash + 1)))
    throw std::invalid_argument("shard '" + t +
                                "' must be i/n: two decimal integers (at most 9 digits) and "
                                "a '/', no spaces or signs");
  Shard s;
  s.index = std::stoi(t.substr(0, slash));
  s.count = std::stoi(t.substr(slash + 1));
  if (s.count < 1 || s.index < 0 || s.index >= s.count)
    throw std::invalid_argument("shard '" + t + "' needs 0 <= i < n");
  return s;
}

void CheckVariantList(const std::vector<std::string>& variants) {
  std::set<std::string> seen;
  for (const std::string& v : variants)
    if (!seen.insert(v).second)
      throw std::invalid_argument("variant '" + v +
                                  "' given twice (each variant's points run once)");
}

int CompletePeriodsAtMismatch(double period_samples, double delta_samples, int periods) {
  const double period = period_samples + delta_samples;
  const long n = std::lround(period);
  const long count = std::lround(periods * period);
  return n > 0 ? static_cast<int>(count / n) : 0;
}

std::vector<SweepRow> RunSweep(const SweepSpec& s, Shard shard, int threads) {
  const std::vector<SweepPoint> mine = ShardPoints(s, shard, threads);
  // Designs once per variant (the inverse presets run an identification).
  std::map<std::string, ControllerDesign> designs;
  for (const SweepPoint& p : mine)
    if (!designs.count(p.variant))
      designs[p.variant] = DesignFromPreset(p.variant, SetupOf(p.variant).preset);
  return RunParallel(mine, threads, [&](const SweepPoint& p) {
    return RunPoint(designs.at(p.variant), p, s.periods);
  });
}

namespace {

// A pole pair has a resonant peak when zeta < 1/sqrt(2).
constexpr double kMaxResonantZeta = 0.70710678118654752;
// Imaginary parts below this (relative to |p|) are a real pole the root finder split.
constexpr double kRealPoleImagRelTol = 1e-12;

Poly PairPoly(Complex p) { return {1.0, -2.0 * p.real(), std::norm(p)}; }

// Quotient of x by the pair polynomial d2 (d2[0] = 1), by the forward recurrence: it runs
// 1 / d2(z^-1) as a filter over x, stable for a pair inside the unit circle. The remainder
// (x - quotient d2) is left in the top two coefficients and dropped.
Poly DivideByPair(const Poly& x, const Poly& d2) {
  if (x.size() < 3) return {0.0};
  Poly q(x.size() - 2, 0.0);
  for (size_t i = 0; i < q.size(); ++i)
    q[i] = x[i] - d2[1] * (i >= 1 ? q[i - 1] : 0.0) - d2[2] * (i >= 2 ? q[i - 2] : 0.0);
  return q;
}

// Numerator (in z^-1, no constant term) of c/(z - p) + conj(c)/(z - conj(p)) over
// (1 - p z^-1)(1 - conj(p) z^-1).
Poly PairTermNum(Complex c, Complex p) {
  return {0.0, 2.0 * c.real(), -2.0 * (c * std::conj(p)).real()};
}

}  // namespace

ModelResonance FirstResonance(const TransferFunction& g) {
  g.Validate();
  ModelResonance best;
  double best_w = std::numeric_limits<double>::infinity();
  for (const Complex& p : g.Poles()) {
    if (!(p.imag() > kRealPoleImagRelTol * std::abs(p))) continue;
    const Complex l = std::log(p) / g.sample_period_s;
    const double w = std::abs(l), zeta = -l.real() / w;
    if (zeta < kMaxResonantZeta && w < best_w) {
      best_w = w;
      best = {p, w / (2.0 * M_PI), zeta};
    }
  }
  if (!std::isfinite(best_w))
    throw std::invalid_argument(
        "the plant model has no resonance to perturb: no complex pole pair with zeta < "
        "1/sqrt(2) among its " +
        std::to_string(g.Poles().size()) + " poles");
  return best;
}

TransferFunction PerturbModel(const TransferFunction& g, double freq_scale, double zeta_scale,
                              double gain_scale, int extra_delay) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0 && std::isfinite(v)))
      throw std::invalid_argument(std::string(name) + " must be finite and > 0, got " +
                                  FormatForMessage(v));
  };
  positive(freq_scale, "freq_scale");
  positive(zeta_scale, "zeta_scale");
  if (!(std::isfinite(gain_scale) && gain_scale != 0.0))
    throw std::invalid_argument("gain_scale must be finite and nonzero, got " +
                                FormatForMessage(gain_scale));
  if (g.delay + static_cast<long>(extra_delay) < 0)
    throw std::invalid_argument("extra_delay " + std::to_string(extra_delay) +
                                " makes the model's delay " + std::to_string(g.delay) +
                                " negative");
  TransferFunction out = g;
  if (freq_scale != 1.0 || zeta_scale != 1.0) {
    const double ts = g.sample_period_s;
    const ModelResonance r = FirstResonance(g);
    const Complex p = r.pole;
    // G = z^-k K, K = z^-e num / den with e = 1 when G has a delay (the ZOH's own sample).
    const int e = g.delay >= 1 ? 1 : 0, k = g.delay - e;
    const Poly knum = PolyShift(g.num, e);
    const Poly p2 = PairPoly(p);
    const Poly rest = DivideByPair(g.den, p2);
    // Residue of K at p: (z - p) K = z K_num / ((1 - conj(p) z^-1) rest) at z = p.
    const Complex q = 1.0 / p;
    const Complex cd =
        p * PolyEvalZinv(knum, q) / ((1.0 - std::conj(p) * q) * PolyEvalZinv(rest, q));
    // The continuous term (b1 s + b0)/(s^2 + 2 zeta w s + w^2) whose ZOH it is.
    const Complex l = std::log(p) / ts;
    const Complex cs = cd * l / (p - 1.0);
    const double b1 = 2.0 * cs.real(), b0 = -2.0 * (cs * std::conj(l)).real();
    const double w = std::abs(l), zeta = -l.real() / w;
    const double w2 = w * freq_scale, zeta2 = zeta * zeta_scale;
    if (!(zeta2 < 1.0))
      throw std::invalid_argument(
          "zeta_scale " + FormatForMessage(zeta_scale) + " makes the first resonance's damping " +
          FormatForMessage(zeta2) + " (" + FormatForMessage(zeta) + " x the scale), not below 1");
    const Complex l2 = w2 * Complex(-zeta2, std::sqrt(1.0 - zeta2 * zeta2));
    if (!(l2.imag() * ts < M_PI))
      throw std::invalid_argument("freq_scale " + FormatForMessage(freq_scale) +
                                  " moves the first resonance (" + FormatForMessage(r.freq_hz) +
                                  " Hz) to or above Nyquist (" + FormatForMessage(0.5 / ts) +
                                  " Hz)");
    const double ratio = w2 / w;
    const double b0n = b0 * ratio * ratio, b1n = b1 * ratio;
    // c' with 2 Re c' = b1', -2 Re(c' conj(l')) = b0'.
    const double x = 0.5 * b1n, y = -(0.5 * b0n + x * l2.real()) / l2.imag();
    const Complex cs2(x, y), p2z = std::exp(l2 * ts);
    const Complex cd2 = cs2 * (p2z - 1.0) / l2;
    // K = tn / p2 + R / rest with R = (K_num - tn rest) / p2; K' = tn' / p2' + R / rest.
    const Poly tn = PairTermNum(cd, p), tn2 = PairTermNum(cd2, p2z), p2n = PairPoly(p2z);
    const Poly r_num = DivideByPair(PolyAdd(knum, PolyScale(PolyMul(tn, rest), -1.0)), p2);
    const Poly num2 = PolyAdd(PolyMul(tn2, rest), PolyMul(r_num, p2n));
    size_t lead = 0;
    while (lead + 1 < num2.size() && num2[lead] == 0.0) ++lead;
    out.num = PolyTrim(Poly(num2.begin() + static_cast<long>(lead), num2.end()));
    out.den = PolyTrim(PolyMul(p2n, rest));
    out.delay = k + static_cast<int>(lead);
  }
  out.num = PolyScale(out.num, gain_scale);
  out.delay += extra_delay;
  return out;
}

SweepSpec ModelSweepAxes(const ModelSweep& m) {
  SweepSpec s = m.axes;
  s.variants.clear();
  for (const ControllerDesign& d : m.designs) s.variants.push_back(d.variant);
  return s;
}

std::vector<SweepRow> RunModelSweep(const ModelSweep& m, Shard shard, int threads) {
  if (m.designs.empty()) throw std::invalid_argument("model sweep: no design");
  const SweepSpec s = ModelSweepAxes(m);
  m.plant.Validate();
  for (const ControllerDesign& d : m.designs) RequireSameSamplePeriod(d, m.plant.sample_period_s);
  FirstResonance(m.plant);
  if (m.plant.RelativeDelay() < 1)
    throw std::invalid_argument(
        "the plant model has feedthrough (num[0] != 0 with delay 0): a sampled plant's "
        "output cannot depend on the same sample's input");
  // Every resonance scale is checked before any point runs (a zeta that reaches 1, a
  // frequency past Nyquist): a bad axis is the caller's input, not a failed point.
  for (double f : s.freq_scales)
    for (double z : s.zeta_scales) PerturbModel(m.plant, f, z, 1.0, 0);
  const std::vector<SweepPoint> mine = ShardPoints(s, shard, threads);
  std::map<std::string, const ControllerDesign*> designs;
  std::map<std::string, ReferenceSpec> refs;
  // A design without period memory (pid-notch, N = 0) tracks the others' longest period.
  int longest_n = 0;
  for (const ControllerDesign& d : m.designs) longest_n = std::max(longest_n, d.period_samples);
  for (const ControllerDesign& d : m.designs) {
    designs[d.variant] = &d;
    const int n = d.period_samples > 0 ? d.period_samples : longest_n;
    if (m.reference.empty() && n < 2)
      throw std::invalid_argument("model sweep: " + d.variant +
                                  " has no period (N = 0) and no other design gives one: "
                                  "give a reference");
    ReferenceSpec ref = m.reference.empty() ? WithFrequency(ParseReference("triangle:1Hz:1um"),
                                                            1.0 / (n * d.sample_period_s))
                                            : ParseReference(m.reference);
    CheckSimulationLength(ref, d.sample_period_s, s.periods);
    refs[d.variant] = std::move(ref);
  }
  return RunParallel(mine, threads, [&](const SweepPoint& p) {
    const TransferFunction g =
        PerturbModel(m.plant, p.freq_scale, p.zeta_scale, p.gain_scale, p.extra_delay);
    return EvaluatePoint(*designs.at(p.variant), PlantModel{.tf = g, .ss = std::nullopt},
                         std::make_unique<LtiPlant>(g), refs.at(p.variant), p, s.periods);
  });
}

SweepMeta MetaOf(const SweepSpec& s, Shard shard) {
  SweepMeta m;
  m.spec = s;
  if (m.spec.variants.empty()) m.spec.variants = VariantNames();
  m.shard = shard;
  m.points = static_cast<long>(EnumerateSweep(m.spec).size());
  return m;
}

namespace {

constexpr const char* kMetaPrefix = "# rcbench-sweep ";
constexpr const char* kCsvHeader =
    "index,variant,freq_scale,zeta_scale,gain_scale,extra_delay,noise_std_um,stable,"
    "unstable_poles,e_rms_pct,e_max_pct";
// The CSV's marker for an error that is not a number: an unstable point (not simulated) or
// a simulation that diverged.
constexpr double kNotSimulatedMarker = -1;
// unstable_poles is at most the closed loop's order; a preset loop has a few thousand
// states at most (noncausal-fir-rc at N = 10^4), so anything above this is not a count.
constexpr long kMaxUnstablePoles = 1000000;
// extra_delay is samples added to a preset's plant delay; a sweep's are a few; the bound
// only keeps the integer parse from wrapping int.
constexpr long kMaxExtraDelay = 1000000;

// A strict decimal integer in [lo, hi]: no sign but '-', no spaces, no fraction.
long ParseIntField(const std::string& t, long lo, long hi, const std::string& file, int line,
                   const std::string& field) {
  long v = 0;
  const char* end = t.data() + t.size();
  const auto [ptr, ec] = std::from_chars(t.data(), end, v);
  if (t.empty() || ec != std::errc() || ptr != end || v < lo || v > hi)
    throw InputError(file, line, field,
                     "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                         "], got '" + t + "'");
  return v;
}

double ParseFiniteField(const std::string& t, const std::string& file, int line,
                        const std::string& field) {
  double v = 0;
  const char* end = t.data() + t.size();
  const auto [ptr, ec] = std::from_chars(t.data(), end, v);
  if (t.empty() || ec != std::errc() || ptr != end || !std::isfinite(v))
    throw InputError(file, line, field, "must be a finite number, got '" + t + "'");
  return v;
}

// An error column: the marker -1, or finite and >= 0.
double ParseErrorField(const std::string& t, const std::string& file, int line,
                       const std::string& field) {
  const double v = ParseFiniteField(t, file, line, field);
  if (v == kNotSimulatedMarker) return std::numeric_limits<double>::infinity();
  if (v < 0)
    throw InputError(file, line, field,
                     "must be >= 0, or -1 for not simulated / diverged, got '" + t + "'");
  return v;
}

std::string Join(const std::vector<std::string>& v, char sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? std::string(1, sep) : "") + v[i];
  return s;
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> f;
  size_t b = 0;
  for (;;) {
    const size_t e = s.find(sep, b);
    f.push_back(s.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) return f;
    b = e + 1;
  }
}

template <typename T>
std::string JoinValues(const std::vector<T>& v) {
  std::ostringstream os;
  os.precision(17);
  for (size_t i = 0; i < v.size(); ++i) os << (i ? ";" : "") << v[i];
  return os.str();
}

const std::vector<std::string> kMetaKeys{
    "periods",     "shard",        "points",       "variants", "freq_scales", "zeta_scales",
    "gain_scales", "extra_delays", "noise_std_um", "plant",    "designs"};

// A file name in the space-separated metadata line: ' ', '%', ';', '(' and control
// characters as %XX (Decode inverts it), so that no name reads as kPresetSweepText.
std::string Encode(const std::string& s) {
  static const char* kHex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : s)
    if (c <= ' ' || c == '%' || c == ';' || c == '(' || c == 0x7f)
      out += std::string("%") + kHex[c >> 4] + kHex[c & 15];
    else
      out += static_cast<char>(c);
  return out;
}
std::string Decode(const std::string& s, const std::string& file, const std::string& key) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      out += s[i];
      continue;
    }
    auto hex = [&](size_t j) -> int {
      if (j >= s.size()) return -1;
      const char c = s[j];
      return c >= '0' && c <= '9' ? c - '0' : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
    };
    const int hi = hex(i + 1), lo = hex(i + 2);
    if (hi < 0 || lo < 0)
      throw InputError(file, 1, key,
                       "'" + s + "': '%' must be followed by two hex digits (0-9A-F)");
    out += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  return out;
}

SweepMeta ParseMeta(const std::string& line, const std::string& file) {
  std::string expect = kMetaPrefix;
  for (const std::string& k : kMetaKeys) expect += k + "=... ";
  expect += "(written by rcbench sweep; shards of older versions must be re-run)";
  if (line.rfind(kMetaPrefix, 0) != 0)
    throw InputError(file, 1, "metadata", "the first line must be '" + expect + "'");
  const std::vector<std::string> kv = Split(line.substr(std::string(kMetaPrefix).size()), ' ');
  if (kv.size() != kMetaKeys.size())
    throw InputError(file, 1, "metadata", "the first line must be '" + expect + "'");
  SweepMeta m;
  for (size_t k = 0; k < kMetaKeys.size(); ++k) {
    const std::string& key = kMetaKeys[k];
    if (kv[k].rfind(key + "=", 0) != 0)
      throw InputError(file, 1, key, "expected '" + key + "=' in '" + expect + "'");
    const std::string v = kv[k].substr(key.size() + 1);
    auto doubles = [&] {
      std::vector<double> out;
      for (const std::string& t : Split(v, ';')) out.push_back(ParseFiniteField(t, file, 1, key));
      return out;
    };
    if (key == "periods") {
      m.spec.periods =
          static_cast<int>(ParseIntField(v, kMinSweepPeriods, kMaxSweepPeriods, file, 1, key));
    } else if (key == "shard") {
      try {
        m.shard = ParseShard(v);
      } catch (const std::invalid_argument& e) {
        throw InputError(file, 1, key, e.what());
      }
    } else if (key == "points") {
      m.points = ParseIntField(v, 1, std::numeric_limits<long>::max(), file, 1, key);
    } else if (key == "variants") {
      const std::vector<std::string> known = VariantNames();
      m.spec.variants = Split(v, ';');
      std::set<std::string> seen;
      for (const std::string& name : m.spec.variants) {
        if (std::find(known.begin(), known.end(), name) == known.end())
          throw InputError(file, 1, key,
                           "unknown variant '" + name + "' (known: " + Join(known, ',') + ")");
        if (!seen.insert(name).second)
          throw InputError(file, 1, key, "variant '" + name + "' listed twice");
      }
    } else if (key == "freq_scales") {
      m.spec.freq_scales = doubles();
    } else if (key == "zeta_scales") {
      m.spec.zeta_scales = doubles();
    } else if (key == "gain_scales") {
      m.spec.gain_scales = doubles();
    } else if (key == "noise_std_um") {
      m.spec.noise_std_um = doubles();
    } else if (key == "plant") {
      if (v.empty())
        throw InputError(file, 1, key,
                         "is empty: a preset, a model file or " + std::string(kPresetSweepText));
      if (v != kPresetSweepText) m.plant = Decode(v, file, key);
    } else if (key == "designs") {
      if (v != kPresetSweepText)
        for (const std::string& d : Split(v, ';')) m.designs.push_back(Decode(d, file, key));
    } else {
      m.spec.extra_delays.clear();
      for (const std::string& t : Split(v, ';'))
        m.spec.extra_delays.push_back(
            static_cast<int>(ParseIntField(t, -kMaxExtraDelay, kMaxExtraDelay, file, 1, key)));
    }
  }
  return m;
}

std::string MetaLine(const SweepMeta& m) {
  std::ostringstream os;
  os << kMetaPrefix << "periods=" << m.spec.periods << " shard=" << m.shard.index << '/'
     << m.shard.count << " points=" << m.points << " variants=" << Join(m.spec.variants, ';')
     << " freq_scales=" << JoinValues(m.spec.freq_scales)
     << " zeta_scales=" << JoinValues(m.spec.zeta_scales)
     << " gain_scales=" << JoinValues(m.spec.gain_scales)
     << " extra_delays=" << JoinValues(m.spec.extra_delays)
     << " noise_std_um=" << JoinValues(m.spec.noise_std_um)
     << " plant=" << (m.plant.empty() ? kPresetSweepText : Encode(m.plant)) << " designs=";
  if (m.designs.empty()) os << kPresetSweepText;
  for (size_t i = 0; i < m.designs.size(); ++i) os << (i ? ";" : "") << Encode(m.designs[i]);
  return os.str();
}

}  // namespace

std::string SweepRowsToCsv(const SweepMeta& meta, const std::vector<SweepRow>& rows) {
  std::ostringstream os;
  os.precision(17);
  os << MetaLine(meta) << '\n' << kCsvHeader << '\n';
  for (const SweepRow& r : rows) {
    const SweepPoint& p = r.point;
    os << p.index << ',' << p.variant << ',' << p.freq_scale << ',' << p.zeta_scale << ','
       << p.gain_scale << ',' << p.extra_delay << ',' << p.noise_std_um << ',' << (r.stable ? 1 : 0)
       << ',' << r.unstable_poles << ','
       << (std::isfinite(r.e_rms_pct) ? r.e_rms_pct : kNotSimulatedMarker) << ','
       << (std::isfinite(r.e_max_pct) ? r.e_max_pct : kNotSimulatedMarker) << '\n';
  }
  return os.str();
}

SweepShardFile SweepRowsFromCsv(const std::string& text, const std::string& file) {
  SweepShardFile out;
  out.file = file;
  std::istringstream is(text);
  std::string line;
  if (!std::getline(is, line)) throw InputError(file, 1, "metadata", "the file is empty");
  out.meta = ParseMeta(line, file);
  const std::vector<SweepPoint> pts = EnumerateSweep(out.meta.spec);
  if (static_cast<long>(pts.size()) != out.meta.points)
    throw InputError(file, 1, "points",
                     "is " + std::to_string(out.meta.points) +
                         ", but the recorded variants and "
                         "axes make " +
                         std::to_string(pts.size()) + " points");
  if (!std::getline(is, line) || line != kCsvHeader)
    throw InputError(file, 2, "header", std::string("must be exactly '") + kCsvHeader + "'");
  const Shard sh = out.meta.shard;
  std::vector<int> seen_at(pts.size(), 0);  // line of each index, 0 = not yet
  int ln = 2;
  while (std::getline(is, line)) {
    ++ln;
    if (line.empty()) continue;
    const std::vector<std::string> f = Split(line, ',');
    if (f.size() != 11)
      throw InputError(file, ln, "", "expected 11 fields, got " + std::to_string(f.size()));
    SweepRow r;
    const long last = out.meta.points - 1;
    r.point.index = ParseIntField(f[0], 0, last, file, ln, "index");
    const SweepPoint& want = pts[r.point.index];
    if (r.point.index % sh.count != sh.index)
      throw InputError(file, ln, "index",
                       "point " + f[0] + " is not in shard " + std::to_string(sh.index) + "/" +
                           std::to_string(sh.count) + " (index % n must be i)");
    if (seen_at[r.point.index])
      throw InputError(file, ln, "index",
                       "point " + f[0] + " appears twice (first at line " +
                           std::to_string(seen_at[r.point.index]) + ")");
    seen_at[r.point.index] = ln;
    r.point.variant = f[1];
    r.point.freq_scale = ParseFiniteField(f[2], file, ln, "freq_scale");
    r.point.zeta_scale = ParseFiniteField(f[3], file, ln, "zeta_scale");
    r.point.gain_scale = ParseFiniteField(f[4], file, ln, "gain_scale");
    r.point.extra_delay = static_cast<int>(
        ParseIntField(f[5], -kMaxExtraDelay, kMaxExtraDelay, file, ln, "extra_delay"));
    r.point.noise_std_um = ParseFiniteField(f[6], file, ln, "noise_std_um");
    auto differs = [&](const std::string& field, const std::string& got, auto expected) {
      std::ostringstream e;
      e.precision(17);
      e << "point " << want.index << " of this sweep has " << field << " = " << expected
        << ", got '" << got << "'";
      throw InputError(file, ln, field, e.str());
    };
    if (r.point.variant != want.variant) differs("variant", f[1], want.variant);
    if (r.point.freq_scale != want.freq_scale) differs("freq_scale", f[2], want.freq_scale);
    if (r.point.zeta_scale != want.zeta_scale) differs("zeta_scale", f[3], want.zeta_scale);
    if (r.point.gain_scale != want.gain_scale) differs("gain_scale", f[4], want.gain_scale);
    if (r.point.extra_delay != want.extra_delay) differs("extra_delay", f[5], want.extra_delay);
    if (r.point.noise_std_um != want.noise_std_um) differs("noise_std_um", f[6], want.noise_std_um);
    if (f[7] != "0" && f[7] != "1")
      throw InputError(file, ln, "stable", "must be 0 or 1, got '" + f[7] + "'");
    r.stable = f[7] == "1";
    r.unstable_poles =
        static_cast<int>(ParseIntField(f[8], 0, kMaxUnstablePoles, file, ln, "unstable_poles"));
    if (r.stable && r.unstable_poles != 0)
      throw InputError(file, ln, "unstable_poles",
                       "a stable point has no unstable poles: must be 0, got " + f[8]);
    r.e_rms_pct = ParseErrorField(f[9], file, ln, "e_rms_pct");
    r.e_max_pct = ParseErrorField(f[10], file, ln, "e_max_pct");
    if (!r.stable && (std::isfinite(r.e_rms_pct) || std::isfinite(r.e_max_pct)))
      throw InputError(file, ln, std::isfinite(r.e_rms_pct) ? "e_rms_pct" : "e_max_pct",
                       "an unstable point is not simulated: must be -1");
    out.rows.push_back(r);
  }
  for (long i = sh.index; i < out.meta.points; i += sh.count) {
    if (!seen_at[i])
      throw InputError(file, 0, "index",
                       "point " + std::to_string(i) + " of shard " + std::to_string(sh.index) +
                           "/" + std::to_string(sh.count) + " is missing");
  }
  return out;
}

std::vector<SweepRow> MergeSweepShards(const std::vector<SweepShardFile>& shards, long expected) {
  if (expected < 0)
    throw std::invalid_argument("sweep merge: --expect " + std::to_string(expected) +
                                " must be >= 0 (0 = do not check the total)");
  if (shards.empty()) throw std::invalid_argument("sweep merge: no shard files");
  const SweepShardFile& ref = shards.front();
  // Every shard of the run's count must be here once; the message names all the missing and
  // all the duplicated shards, so that only those are rerun. The missing ones are counted from
  // the indices present rather than from a vector sized by the count, which a hand-edited
  // header could set to 999999999.
  const int count = ref.meta.shard.count;
  std::map<int, std::vector<const SweepShardFile*>> by_index;
  for (const SweepShardFile& s : shards) {
    auto differ = [&](const std::string& field, const std::string& a, const std::string& b) {
      throw InputError(s.file, 1, field,
                       "is " + b + ", but " + ref.file + " has " + a +
                           " (shards of different runs cannot be merged)");
    };
    const SweepSpec &a = ref.meta.spec, &b = s.meta.spec;
    if (a.periods != b.periods)
      differ("periods", std::to_string(a.periods), std::to_string(b.periods));
    if (a.variants != b.variants) differ("variants", Join(a.variants, ';'), Join(b.variants, ';'));
    if (a.freq_scales != b.freq_scales)
      differ("freq_scales", JoinValues(a.freq_scales), JoinValues(b.freq_scales));
    if (a.zeta_scales != b.zeta_scales)
      differ("zeta_scales", JoinValues(a.zeta_scales), JoinValues(b.zeta_scales));
    if (a.gain_scales != b.gain_scales)
      differ("gain_scales", JoinValues(a.gain_scales), JoinValues(b.gain_scales));
    if (a.extra_delays != b.extra_delays)
      differ("extra_delays", JoinValues(a.extra_delays), JoinValues(b.extra_delays));
    if (a.noise_std_um != b.noise_std_um)
      differ("noise_std_um", JoinValues(a.noise_std_um), JoinValues(b.noise_std_um));
    auto plant = [](const SweepMeta& m) { return m.plant.empty() ? kPresetSweepText : m.plant; };
    if (s.meta.plant != ref.meta.plant) differ("plant", plant(ref.meta), plant(s.meta));
    if (s.meta.designs != ref.meta.designs)
      differ("designs", Join(ref.meta.designs, ';'), Join(s.meta.designs, ';'));
    if (s.meta.points != ref.meta.points)
      differ("points", std::to_string(ref.meta.points), std::to_string(s.meta.points));
    if (s.meta.shard.count != count)
      differ("shard", "n = " + std::to_string(count), "n = " + std::to_string(s.meta.shard.count));
    by_index[s.meta.shard.index].push_back(&s);
  }
  const std::string of_n = "/" + std::to_string(count);
  std::vector<std::string> duplicated;
  for (const auto& [index, files] : by_index) {
    if (files.size() < 2) continue;
    std::vector<std::string> names;
    for (const SweepShardFile* f : files) names.push_back(f->file);
    duplicated.push_back("shard " + std::to_string(index) + of_n + " is in " + Join(names, ' '));
  }
  if (!duplicated.empty()) {
    std::string what;
    for (const std::string& d : duplicated) what += (what.empty() ? "" : "; ") + d;
    throw InputError(shards.front().file, 1, "shard", what + " (pass each shard once)");
  }
  if (static_cast<int>(by_index.size()) < count) {
    constexpr int kMaxListed = 32;  // a long list says its length instead of every index
    const long n_missing = count - static_cast<long>(by_index.size());
    std::vector<std::string> missing;
    for (int i = 0; i < count && static_cast<int>(missing.size()) < kMaxListed; ++i)
      if (!by_index.count(i)) missing.push_back(std::to_string(i) + of_n);
    std::string list;
    for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
    if (n_missing > kMaxListed) list += ", ... (" + std::to_string(n_missing) + " in all)";
    throw std::invalid_argument(
        "sweep merge: " + std::string(n_missing == 1 ? "shard " : "shards ") + list +
        (n_missing == 1 ? " is" : " are") + " missing (" + std::to_string(ref.meta.points) +
        " points in " + std::to_string(count) + " shards; rerun those shards only)");
  }
  if (expected > 0 && expected != ref.meta.points)
    throw std::invalid_argument("sweep merge: --expect " + std::to_string(expected) +
                                ", but the shards record " + std::to_string(ref.meta.points) +
                                " points");
  std::vector<SweepRow> all;
  for (const SweepShardFile& s : shards) all.insert(all.end(), s.rows.begin(), s.rows.end());
  std::sort(all.begin(), all.end(),
            [](const SweepRow& a, const SweepRow& b) { return a.point.index < b.point.index; });
  // Each shard holds exactly its points (SweepRowsFromCsv) and every shard is here once.
  for (long i = 0; i < static_cast<long>(all.size()); ++i)
    if (all[i].point.index != i)
      throw std::logic_error("sweep merge: point " + std::to_string(i) + " out of place");
  if (static_cast<long>(all.size()) != ref.meta.points)
    throw std::logic_error("sweep merge: " + std::to_string(all.size()) + " points");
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
  CheckVariantList(variants);
  std::vector<MismatchRow> out;
  for (const std::string& v : variants) {
    const VariantSetup su = SetupOf(v);
    for (MismatchRow& r : RunPeriodMismatchOf(DesignFromPreset(v, su.preset), su.preset,
                                              su.reference, deltas, periods))
      out.push_back(std::move(r));
  }
  return out;
}

std::vector<MismatchRow> RunPeriodMismatchOf(const ControllerDesign& d, const std::string& preset,
                                             const std::string& reference,
                                             const std::vector<double>& deltas, int periods) {
  if (periods < kMinMismatchPeriods || periods > kMaxSweepPeriods)
    throw std::invalid_argument("mismatch periods " + std::to_string(periods) + " outside [" +
                                std::to_string(kMinMismatchPeriods) + ", " +
                                std::to_string(kMaxSweepPeriods) + "]");
  std::vector<MismatchRow> out;
  const std::string& v = d.variant;
  const ReferenceSpec base = ParseReference(reference);
  const double n = ReferencePeriodSamples(base, d.sample_period_s);
  const int need = MetricOptions{}.metric_periods;
  for (double delta : deltas) {
    const int complete = CompletePeriodsAtMismatch(n, delta, periods);
    if (complete < need)
      throw std::invalid_argument(
          "mismatch: " + std::to_string(periods) + " periods of the " + v + " reference at " +
          "delta " + std::to_string(delta) + " samples hold " + std::to_string(complete) +
          " complete periods, the metrics need " + std::to_string(need) + "; run more periods");
    const ReferenceSpec ref = WithFrequency(base, 1.0 / ((n + delta) * d.sample_period_s));
    ModalPlant p(GetPlantPreset(preset).spec);
    auto c = MakeController(d);
    SimulationOptions so;
    so.periods = periods;
    out.push_back({v, delta, Simulate(*c, p, ref, so).metrics.e_rms_pct});
  }
  return out;
}

}  // namespace rcbench
