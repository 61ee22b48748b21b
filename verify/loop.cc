#include "verify/loop.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace rcbench {
namespace {

std::string FormatPeriod(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g s", s);
  return buf;
}

const TransferFunction* Find(const ControllerDesign& d, const std::string& name) {
  for (const NamedBlock& b : d.blocks)
    if (b.name == name) return &b.tf;
  return nullptr;
}

TransferFunction Require(const ControllerDesign& d, const std::string& name) {
  const TransferFunction* t = Find(d, name);
  if (!t)
    throw std::invalid_argument("design '" + d.variant + "' (structure " + d.structure +
                                ") has no block '" + name + "'");
  return *t;
}

// Product of the present blocks among `names`; unity if none is present.
TransferFunction ProductOf(const ControllerDesign& d, std::initializer_list<const char*> names,
                           bool* any) {
  TransferFunction g = TransferFunction::Gain(1.0, d.sample_period_s);
  *any = false;
  for (const char* n : names)
    if (const TransferFunction* t = Find(d, n)) {
      g = Series(g, *t);
      *any = true;
    }
  return g;
}

TransferFunction FeedbackPartI(const ControllerDesign& d) {
  if (const TransferFunction* t = Find(d, "I")) return *t;
  bool any = false;
  return ProductOf(d, {"D", "N"}, &any);
}

void RequireCausal(const TransferFunction& g, const std::string& what) {
  if (g.delay < 0)
    throw std::invalid_argument(what + " has a lead of " + std::to_string(-g.delay) +
                                " samples and cannot be realised causally (delay must be >= 0)");
}

bool IsPureGainDelay(const TransferFunction& g) {
  return PolyTrim(g.num).size() == 1 && PolyTrim(g.den).size() == 1;
}

}  // namespace

PlantModel PlantModelFromSpec(const ModalSpec& spec) {
  PlantModel p;
  p.ss = ModalDiscrete(spec);
  p.tf = ToTransferFunction(*p.ss);
  // The checks evaluate p.tf: its response must be the exact state space's. Probed across
  // each mode's half-power band and a log grid to Nyquist; relative to |G|, floored at
  // 1e-3 of the peak so that a deep anti-resonance does not count its own zero.
  const double fs = 1.0 / spec.sample_period_s;
  std::vector<double> probe_hz;
  for (const Mode& m : spec.modes)
    for (int k = -3; k <= 3; ++k) probe_hz.push_back(m.freq_hz * (1.0 + k * m.zeta));
  constexpr int kLogPoints = 200;
  for (int i = 0; i <= kLogPoints; ++i)
    probe_hz.push_back(0.5 * fs * std::pow(1e-5, 1.0 - static_cast<double>(i) / kLogPoints));
  double peak = 0.0;
  for (double f : probe_hz)
    if (f < 0.5 * fs) peak = std::max(peak, std::abs(p.ss->AtHz(f)));
  double worst = 0.0, worst_hz = 0.0;
  for (double f : probe_hz) {
    if (!(f < 0.5 * fs)) continue;
    const Complex exact = p.ss->AtHz(f);
    const double e = std::abs(p.tf.AtHz(f) - exact) / std::max(std::abs(exact), 1e-3 * peak);
    if (std::isnan(e)) {  // a NaN must not be overwritten by a later finite error
      worst = e, worst_hz = f;
      break;
    }
    if (e > worst) worst = e, worst_hz = f;
  }
  if (!(worst <= kPlantCoefficientRelTol)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.3g at %.6g Hz", worst, worst_hz);
    throw std::invalid_argument(
        "stage model at Ts = " + FormatPeriod(spec.sample_period_s) +
        ": its z^-1 polynomial form (what the checks evaluate) differs from the exact state "
        "space by " +
        buf +
        ", above kPlantCoefficientRelTol = 1e-6; lightly damped poles this "
        "close to z = 1 need more digits than the coefficient basis keeps (use a lower sample "
        "rate; docs/verification.md)");
  }
  return p;
}

const TransferFunction& StructureParts::Get(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return tfs[i];
  throw std::invalid_argument("structure " + structure + " has no part '" + name + "'");
}

StructureParts ExtractParts(const ControllerDesign& d) {
  StructureParts p;
  p.structure = d.structure;
  auto add = [&](const std::string& n, TransferFunction t) {
    p.names.push_back(n);
    p.tfs.push_back(std::move(t));
  };
  if (d.structure == "fig2-rc") {
    add("H1", Require(d, "H1"));
    add("H2", Require(d, "H2"));
    add("H3", Require(d, "H3"));
  } else if (d.structure == "plug-in-rc") {
    if (d.period_samples <= 0)
      throw std::invalid_argument("plug-in-rc design needs period_samples > 0, got " +
                                  std::to_string(d.period_samples));
    TransferFunction w =
        Series(Require(d, "Q"),
               Find(d, "P1") ? *Find(d, "P1") : TransferFunction::Gain(1.0, d.sample_period_s));
    w.delay += d.period_samples;
    add("W", w);
    add("P2", Find(d, "P2") ? *Find(d, "P2") : TransferFunction::Gain(1.0, d.sample_period_s));
    add("I", FeedbackPartI(d));
  } else if (d.structure == "parallel-rc") {
    add("H", Require(d, "H"));
    TransferFunction cfb;
    if (const TransferFunction* c = Find(d, "Cfb")) {
      cfb = *c;
    } else if (const TransferFunction* c2 = Find(d, "C")) {
      cfb = *c2;
    } else if (Find(d, "I") || Find(d, "D")) {
      cfb = FeedbackPartI(d);
    } else {
      bool any = false;
      cfb = ProductOf(d, {"PID", "N"}, &any);
    }
    add("Cfb", cfb);
    auto it = d.gains.find("K");
    p.k = it == d.gains.end() ? 1.0 : it->second;
  } else if (d.structure == "feedback") {
    if (const TransferFunction* c = Find(d, "C")) {
      add("C", *c);
    } else {
      bool any = false;
      TransferFunction c2 = ProductOf(d, {"PID", "N"}, &any);
      if (!any)
        throw std::invalid_argument("feedback design '" + d.variant + "' has no PID/N/C block");
      add("C", c2);
    }
  } else {
    throw std::invalid_argument("unknown structure '" + d.structure +
                                "' (allowed: fig2-rc, plug-in-rc, parallel-rc, feedback)");
  }
  return p;
}

void RequireSameSamplePeriod(const ControllerDesign& d, double plant_ts) {
  const double ts = d.sample_period_s;
  if (!(std::abs(ts - plant_ts) <=
        kSamplePeriodRelTol * std::max(std::abs(ts), std::abs(plant_ts))))
    throw std::invalid_argument("the design (" + d.variant + ") runs at sample_period_s = " +
                                FormatPeriod(ts) + " but the plant at " + FormatPeriod(plant_ts) +
                                ": a design is checked on a plant of its own sample rate");
}

LoopModel BuildLoop(const ControllerDesign& d, const PlantModel& plant) {
  RequireSameSamplePeriod(d, plant.tf.sample_period_s);
  if (plant.ss) RequireSameSamplePeriod(d, plant.ss->sample_period_s);
  const StructureParts p = ExtractParts(d);
  LoopModel loop;
  loop.structure = d.structure;
  RequireCausal(plant.tf, "plant");
  loop.blocks.push_back({"G", plant.tf, plant.ss});
  auto add = [&](const std::string& n, const TransferFunction& t) {
    RequireCausal(t, d.variant + " block " + n);
    loop.blocks.push_back({n, t, std::nullopt});
    return static_cast<int>(loop.blocks.size()) - 1;
  };
  std::vector<std::tuple<int, int, double>> links;  // (to, from, gain)
  std::vector<std::pair<int, double>> ext;          // (to, gain)
  constexpr int kG = 0;
  if (d.structure == "feedback") {
    const int c = add("C", p.Get("C"));
    links = {{kG, c, 1.0}, {c, kG, -1.0}};
    ext = {{c, 1.0}};
  } else if (d.structure == "fig2-rc") {
    // u = H1 (H2 u + H3 e), e = r - y.
    const int h1 = add("H1", p.Get("H1"));
    const int h2 = add("H2", p.Get("H2"));
    const int h3 = add("H3", p.Get("H3"));
    links = {{kG, h1, 1.0}, {h1, h2, 1.0}, {h1, h3, 1.0}, {h2, h1, 1.0}, {h3, kG, -1.0}};
    ext = {{h3, 1.0}};
  } else if (d.structure == "parallel-rc") {
    // u = Cfb e + K x, x = H (x + e).
    const int cfb = add("Cfb", p.Get("Cfb"));
    const int h = add("H", p.Get("H"));
    links = {{kG, cfb, 1.0}, {kG, h, p.k}, {cfb, kG, -1.0}, {h, kG, -1.0}, {h, h, 1.0}};
    ext = {{cfb, 1.0}, {h, 1.0}};
    const TransferFunction& ht = p.Get("H");
    const Poly one_minus_h =
        PolyAdd(ht.den, PolyScale(PolyShift(ht.num, std::max(ht.delay, 0)), -1.0));
    loop.hidden_modes_at_one = ht.delay >= 0 ? std::min(MultiplicityAtOne(p.Get("Cfb").den),
                                                        MultiplicityAtOne(one_minus_h))
                                             : 0;
  } else {  // plug-in-rc: u = I (e + a), a = P2 W w, x = W w, w = e + x.
    const TransferFunction& w = p.Get("W");
    const TransferFunction& p2 = p.Get("P2");
    const int i = add("I", p.Get("I"));
    const TransferFunction p2w = Series(p2, w);
    const int a = add("P2W", p2w);
    links = {{kG, i, 1.0}, {i, kG, -1.0}, {i, a, 1.0}, {a, kG, -1.0}};
    ext = {{i, 1.0}, {a, 1.0}};
    const double g2 = IsPureGainDelay(p2) ? PolyTrim(p2.num)[0] / PolyTrim(p2.den)[0] : 0.0;
    if (g2 != 0.0 && p2.delay <= 0) {
      // x = P2^-1 a = z^-m2 a / g2: the N-sample delay is realised once.
      const int x = add("P2^-1", {{1.0 / g2}, {1.0}, -p2.delay, d.sample_period_s});
      links.push_back({x, a, 1.0});
      links.push_back({a, x, 1.0});
    } else {
      const int x = add("W", w);
      links.push_back({x, kG, -1.0});
      links.push_back({x, x, 1.0});
      links.push_back({a, x, 1.0});
      ext.push_back({x, 1.0});
    }
  }
  const int k = static_cast<int>(loop.blocks.size());
  loop.m = Eigen::MatrixXd::Zero(k, k);
  loop.ext = Eigen::VectorXd::Zero(k);
  for (auto [to, from, g] : links) loop.m(to, from) += g;
  for (auto [to, g] : ext) loop.ext(to) += g;
  return loop;
}

int LongestBlockSpan(const LoopModel& loop) {
  int span = 1;
  for (const LoopBlock& b : loop.blocks)
    span = std::max(
        {span, static_cast<int>(b.tf.num.size()) + b.tf.delay, static_cast<int>(b.tf.den.size())});
  return span;
}

int GridSizeFor(int span, int oversample, int min_size) {
  const long want = std::max<long>(min_size, static_cast<long>(oversample) * span);
  long m = 2;
  while (m < want) m *= 2;
  if (m > (1L << 26)) throw std::invalid_argument("grid size above 2^26 points");
  return static_cast<int>(m);
}

int MultiplicityAtOne(const Poly& p_in) {
  // A sum of coefficients below kAtOneRelTol of their absolute sum is a root at z = 1:
  // the designs' unit DC gains are exact to a few ulps of ~1e3 summed taps.
  constexpr double kAtOneRelTol = 1e-12;
  Poly p = p_in;
  int m = 0;
  while (p.size() > 1) {
    double sum = 0.0, abs_sum = 0.0;
    for (double c : p) sum += c, abs_sum += std::abs(c);
    if (!(std::abs(sum) <= kAtOneRelTol * abs_sum)) break;
    // Deflate by (1 - z^-1): q_k = sum_{i<=k} p_i.
    Poly q(p.size() - 1);
    double acc = 0.0;
    for (size_t k = 0; k + 1 < p.size(); ++k) q[k] = (acc += p[k]);
    p = std::move(q);
    ++m;
  }
  return m;
}

}  // namespace rcbench
