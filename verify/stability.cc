#include "verify/stability.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "verify/loop.h"
#include "verify/verdict.h"

namespace rcbench {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

using Condition = SmallGainCondition;

double DenRadius(const TransferFunction& g) { return SpectralRadius(g.den); }

// A pole on the unit circle (an integrating I or C at z = 1) makes a condition inf * 0 = NaN
// at exactly that frequency, although the condition itself is continuous there (I G S -> 1).
// Such a point is read at this offset instead, a millionth of a 2^22-point grid's step
// (1/60000 of the finest, 2^26, GridSizeFor's cap), where the response is finite and within
// rounding of the limit. A condition that is
// still not a number there is reported as +inf: it cannot pass.
constexpr double kPoleOffsetRadPerSample = 1.5e-12;

template <class AbsAt>
double AbsOrLimit(double a, double w, AbsAt&& abs_at) {
  if (!std::isnan(a)) return a;
  a = abs_at(w > kPi - kPoleOffsetRadPerSample ? w - kPoleOffsetRadPerSample
                                               : w + kPoleOffsetRadPerSample);
  return std::isnan(a) ? std::numeric_limits<double>::infinity() : a;
}

// The structure's side conditions; those that need a plant model are skipped without one.
void SideConditions(const ControllerDesign& d, const StructureParts& p, const TransferFunction* g,
                    std::vector<CheckResult>& out) {
  for (const SideCondition& c : FindStructure(d.structure).side_conditions) {
    double v = 0.0;
    switch (c.kind) {
      case SideCondition::Kind::kPolesOfParts:
        for (const std::string& part : c.parts) v = std::max(v, DenRadius(p.Get(part)));
        break;
      case SideCondition::Kind::kFeedbackWithG:
        if (!g) continue;
        v = FeedbackSpectralRadius(p.Get(c.parts.at(0)), *g);
        break;
      case SideCondition::Kind::kPolesOfPlant:
        if (!g) continue;
        v = DenRadius(*g);
        break;
    }
    out.push_back({c.name, v, 1.0, v < 1.0, kNaN, c.what});
  }
}

// Largest length (num + |delay|, den) of G and the parts: the time span a grid must resolve.
int PartsSpan(const TransferFunction& g, const StructureParts& p) {
  int span = static_cast<int>(std::max(g.num.size() + std::max(g.delay, 0), g.den.size()));
  for (const auto& [name, t] : p.named())
    span = std::max(
        {span, static_cast<int>(t.num.size()) + std::abs(t.delay), static_cast<int>(t.den.size())});
  return span;
}

// The responses of the parts on an m-point uniform grid, in p.named() order.
std::vector<std::vector<Complex>> PartsGridResponses(const StructureParts& p, int m) {
  std::vector<std::vector<Complex>> resp;
  for (const auto& [name, t] : p.named()) resp.push_back(UniformResponse(t, m));
  return resp;
}

}  // namespace

Peak RefinedPeak(const std::vector<double>& a, int m, const std::function<double(double)>& abs_at,
                 int refine_peaks) {
  const int n = static_cast<int>(a.size());
  const double dw = 2.0 * kPi / m;
  std::vector<int> maxima;
  for (int k = 0; k < n; ++k) {
    const double l = k > 0 ? a[k - 1] : -1.0, r = k + 1 < n ? a[k + 1] : -1.0;
    if (a[k] >= l && a[k] >= r) maxima.push_back(k);
  }
  std::sort(maxima.begin(), maxima.end(), [&](int x, int y) { return a[x] > a[y]; });
  if (static_cast<int>(maxima.size()) > refine_peaks) maxima.resize(refine_peaks);
  Peak best;
  for (int k : maxima)
    if (a[k] > best.value) best = {a[k], k * dw};
  // Golden-section search for the maximum on [w_{k-1}, w_{k+1}].
  constexpr int kGoldenIterations = 48;  // shrinks 2 dw by 0.618^48 ~ 1e-10
  const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int k : maxima) {
    double lo = std::max(0.0, (k - 1) * dw), hi = std::min(kPi, (k + 1) * dw);
    double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
    double f1 = abs_at(x1), f2 = abs_at(x2);
    for (int it = 0; it < kGoldenIterations; ++it) {
      if (f1 > f2) {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - phi * (hi - lo);
        f1 = abs_at(x1);
      } else {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + phi * (hi - lo);
        f2 = abs_at(x2);
      }
    }
    const double w = f1 > f2 ? x1 : x2, f = std::max(f1, f2);
    if (f > best.value) best = {f, w};
  }
  return best;
}

double FeedbackSpectralRadius(const TransferFunction& c, const TransferFunction& g) {
  const int d = c.delay + g.delay;
  if (d < 0) throw std::invalid_argument("FeedbackSpectralRadius: loop C G has a lead");
  const Poly dd = PolyMul(c.den, g.den);
  const Poly nn = PolyShift(PolyMul(c.num, g.num), d);
  return SpectralRadius(PolyAdd(dd, nn));
}

std::vector<CheckResult> SmallGainChecks(const ControllerDesign& d, const TransferFunction& g,
                                         const GridOptions& opt) {
  if (opt.oversample < 16) throw std::invalid_argument("GridOptions.oversample must be >= 16");
  RequireSameSamplePeriod(d, g.sample_period_s);
  const StructureDescriptor& structure = FindStructure(d.structure);
  const StructureParts p = structure.parts(d);
  std::vector<CheckResult> out;
  if (structure.feedback_only) {
    const TransferFunction& c = p.As<FeedbackParts>(kFeedbackStructure)->c;
    const double rho = FeedbackSpectralRadius(c, g);
    out.push_back({"closed-loop-stable", rho, 1.0, rho < 1.0, kNaN,
                   "spectral radius of 1 + C G (char. polynomial roots)"});
    const Margins mg = LoopMargins(Series(c, g), opt);
    // A margin is a distance from instability, so it exists only for a stable loop: the
    // crossovers seen on the circle miss one at DC (an integrator on a plant of negative DC
    // gain), where an unstable loop read 1/GM = 0.06 and passed. Unstable: 1/GM = inf.
    const bool stable = rho < 1.0;
    const double inv_gm = stable ? 1.0 / mg.gain_margin : kInf;
    out.push_back({"inverse-gain-margin", inv_gm, 1.0, inv_gm < 1.0, mg.phase_crossover_hz,
                   stable ? "1/GM at the phase crossover; phase margin " +
                                std::to_string(mg.phase_margin_deg) + " deg at " +
                                std::to_string(mg.gain_crossover_hz) + " Hz"
                          : "no margin: the closed loop is unstable (spectral radius " +
                                std::to_string(rho) + ")"});
    ClassifyChecks(out, stable);
    return out;
  }
  const int m = GridSizeFor(PartsSpan(g, p), opt.oversample, opt.min_grid);
  const std::vector<Complex> g_resp = UniformResponse(g, m);
  const std::vector<std::vector<Complex>> resp = PartsGridResponses(p, m);
  const size_t bins = g_resp.size();
  std::vector<Complex> v(resp.size());
  for (const Condition& c : structure.conditions) {
    PartsFunction f = c.bind(p);
    auto abs_at = [&](double w) { return std::abs(f(g.AtOmega(w), PartResponsesAt(p, w))); };
    std::vector<double> a(bins);
    for (size_t k = 0; k < bins; ++k) {
      for (size_t i = 0; i < resp.size(); ++i) v[i] = resp[i][k];
      a[k] = AbsOrLimit(std::abs(f(g_resp[k], v)), 2.0 * kPi * k / m, abs_at);
    }
    const Peak pk = RefinedPeak(a, m, abs_at, opt.refine_peaks);
    const double f_hz = pk.omega_rad_per_sample / (2.0 * kPi * d.sample_period_s);
    out.push_back({c.name, pk.value, 1.0, pk.value < 1.0, f_hz,
                   c.what + " (grid " + std::to_string(m) + ", refined)", false, c.role, c.serves});
  }
  SideConditions(d, p, &g, out);
  ClassifyChecks(out, std::nullopt);
  return out;
}

std::vector<CheckResult> SmallGainChecksOnData(const ControllerDesign& d,
                                               const FrequencyResponseData& data) {
  if (data.size() == 0) throw std::invalid_argument("frequency-response data has no points");
  RequireSameSamplePeriod(d, data.sample_period_s);
  const StructureDescriptor& structure = FindStructure(d.structure);
  const StructureParts p = structure.parts(d);
  std::vector<CheckResult> out;
  std::vector<Condition> conds = structure.conditions;
  const bool feedback = structure.feedback_only;
  using V = FeedbackParts<Complex>;
  if (feedback)
    conds = {
        EraseCondition<FeedbackParts>(
            kFeedbackStructure, {"loop-on-data", [](Complex g, const V& v) { return v.c * g; },
                                 "|C G| (information; stability needs a model)"}),
        EraseCondition<FeedbackParts>(
            kFeedbackStructure,
            {"sensitivity-on-data", [](Complex g, const V& v) { return 1.0 / (1.0 + v.c * g); },
             "|1/(1 + C G)|, against the 6 dB guideline (information; stability needs a "
             "model)"})};
  for (const Condition& c : conds) {
    CheckResult r{
        c.name, 0.0,
        1.0,    false,
        kNaN,   c.what + " on " + std::to_string(data.size()) + " data bins (no interpolation)"};
    r.informational = feedback;
    r.role = c.role;
    r.serves = c.serves;
    if (c.name == "sensitivity-on-data") r.bound = kSensitivityPeakGuideline;
    PartsFunction f = c.bind(p);
    for (size_t k = 0; k < data.size(); ++k) {
      // The data point stays; only the controller parts are read beside a pole of their own.
      auto abs_at = [&](double w) { return std::abs(f(data.value[k], PartResponsesAt(p, w))); };
      const double w = 2.0 * kPi * data.freq_hz[k] * d.sample_period_s;
      const double a = AbsOrLimit(abs_at(w), w, abs_at);
      if (k == 0 || a > r.value) {
        r.value = a;
        r.worst_freq_hz = data.freq_hz[k];
      }
    }
    r.pass = r.value < r.bound;
    out.push_back(r);
  }
  SideConditions(d, p, nullptr, out);
  ClassifyChecks(out, std::nullopt);
  return out;
}

CheckResult ConditionInBand(const ControllerDesign& d, const TransferFunction& g,
                            const std::string& name, double f_lo_hz, double f_hi_hz,
                            const GridOptions& opt) {
  const double to_w = 2.0 * kPi * d.sample_period_s;
  const double w_lo = std::max(0.0, f_lo_hz * to_w), w_hi = std::min(kPi, f_hi_hz * to_w);
  if (!(w_lo < w_hi)) throw std::invalid_argument("ConditionInBand: empty band");
  RequireSameSamplePeriod(d, g.sample_period_s);
  const StructureDescriptor& structure = FindStructure(d.structure);
  const StructureParts p = structure.parts(d);
  for (const Condition& c : structure.conditions) {
    if (c.name != name) continue;
    const int m = GridSizeFor(PartsSpan(g, p), opt.oversample, opt.min_grid);
    const std::vector<Complex> g_resp = UniformResponse(g, m);
    const std::vector<std::vector<Complex>> resp = PartsGridResponses(p, m);
    const double dw = 2.0 * kPi / m;
    std::vector<Complex> v(resp.size());
    PartsFunction f = c.bind(p);
    auto abs_at = [&](double w) {
      w = std::clamp(w, w_lo, w_hi);
      return std::abs(f(g.AtOmega(w), PartResponsesAt(p, w)));
    };
    // Grid values outside the band are set to -1 so no peak is taken there.
    std::vector<double> a(g_resp.size(), -1.0);
    for (size_t k = 0; k < a.size(); ++k) {
      if (k * dw < w_lo || k * dw > w_hi) continue;
      for (size_t i = 0; i < resp.size(); ++i) v[i] = resp[i][k];
      a[k] = AbsOrLimit(std::abs(f(g_resp[k], v)), k * dw, abs_at);
    }
    Peak pk = RefinedPeak(a, m, abs_at, opt.refine_peaks);
    for (double w : {w_lo, w_hi})
      if (abs_at(w) > pk.value) pk = {abs_at(w), w};
    std::vector<CheckResult> r{
        {name, pk.value, 1.0, pk.value < 1.0, pk.omega_rad_per_sample / to_w,
         c.what + " over " + std::to_string(f_lo_hz) + ".." + std::to_string(f_hi_hz) + " Hz",
         false, c.role, c.serves}};
    ClassifyChecks(r, std::nullopt);
    return r.front();
  }
  throw std::invalid_argument("structure " + d.structure + " has no condition '" + name + "'");
}

Margins LoopMargins(const TransferFunction& l, const GridOptions& opt) {
  const int m =
      GridSizeFor(static_cast<int>(std::max(l.num.size() + std::abs(l.delay), l.den.size())),
                  opt.oversample, opt.min_grid);
  const std::vector<Complex> v = UniformResponse(l, m);
  Margins mg{std::numeric_limits<double>::infinity(), 0.0, std::numeric_limits<double>::infinity(),
             0.0};
  const double to_hz = 1.0 / (2.0 * kPi * l.sample_period_s), dw = 2.0 * kPi / m;
  constexpr int kBisections = 50;  // 2 pi / M / 2^50: far below any resonance width
  auto bisect = [&](double lo, double hi, auto&& sign_of) {
    const bool slo = sign_of(l.AtOmega(lo));
    for (int i = 0; i < kBisections; ++i) {
      const double mid = 0.5 * (lo + hi);
      (sign_of(l.AtOmega(mid)) == slo ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  // At w = pi, L is real: a negative value is a phase crossover.
  if (v.back().real() < 0.0 && 1.0 / std::abs(v.back()) < mg.gain_margin) {
    mg.gain_margin = 1.0 / std::abs(v.back());
    mg.phase_crossover_hz = kPi * to_hz;
  }
  for (size_t k = 1; k < v.size(); ++k) {
    const double w0 = (k - 1) * dw, w1 = k * dw;
    // Phase crossover: Im L changes sign with Re L < 0.
    if ((v[k - 1].imag() > 0) != (v[k].imag() > 0) && (v[k - 1].real() < 0 || v[k].real() < 0)) {
      const double w = bisect(w0, w1, [](Complex z) { return z.imag() > 0; });
      const Complex z = l.AtOmega(w);
      if (z.real() < 0 && 1.0 / std::abs(z) < mg.gain_margin) {
        mg.gain_margin = 1.0 / std::abs(z);
        mg.phase_crossover_hz = w * to_hz;
      }
    }
    if ((std::abs(v[k - 1]) > 1.0) != (std::abs(v[k]) > 1.0)) {
      const double w = bisect(w0, w1, [](Complex z) { return std::abs(z) > 1.0; });
      // In (-180, 180]: a loop whose phase is -200 deg at crossover has -20 deg, not 340.
      double pm = 180.0 + std::arg(l.AtOmega(w)) * 180.0 / kPi;
      if (pm > 180.0) pm -= 360.0;
      if (pm < mg.phase_margin_deg) {
        mg.phase_margin_deg = pm;
        mg.gain_crossover_hz = w * to_hz;
      }
    }
  }
  return mg;
}

bool AllPass(const std::vector<CheckResult>& r) {
  return std::all_of(r.begin(), r.end(),
                     [](const CheckResult& c) { return c.pass || c.informational; });
}

}  // namespace rcbench
