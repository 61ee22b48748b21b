#include "variants/high_order_rc.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/polynomial.h"
#include "core/state_space.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "variants/c_emit.h"
#include "variants/presets.h"
#include "variants/registry.h"

namespace rcbench {

VariantDescriptor StandardRcVariant();  // variants/standard_rc.cc: the Q, leads and I

namespace {

using Complex = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// Durand-Kerner on a monic polynomial of degree <= 3: stops when no root moves by more
// than kRootStepRelTol of the roots' Cauchy bound (round-off of a few ulps of it), or after
// kRootIterations (a triple root converges linearly: 60 steps reach ~1e-6 of the bound,
// far below the condition's margin from 1 that anything reads).
constexpr double kRootStepRelTol = 1e-14;
constexpr int kRootIterations = 200;

const HighOrderRcBlocks& HighOrderBlocksOf(const ControllerDesign& d, const std::string& who) {
  return d.blocks.As<HighOrderRcBlocks>(who);
}

// The memory's weights w_1..w_m of a design.
std::vector<double> DesignWeights(const ControllerDesign& d) {
  return HighOrderWeightsOf(
      HighOrderBlocksOf(d, "high-order-rc design '" + d.variant + "'").weights);
}

// A pure lead z^k (num = den = [c]), as the run-time needs P1 and P2.
int LeadOf(const TransferFunction& p, const char* name) {
  if (p.num.size() != 1 || p.den.size() != 1 || p.num[0] != p.den[0] || p.delay > 0)
    throw std::invalid_argument(std::string("high-order-rc: block ") + name +
                                " must be a pure lead z^m (num = den = [1], delay <= 0)");
  return -p.delay;
}

// N, m1, m2 of a design, checked: m1 + m2 <= N - 1 and m N <= kMaxPeriodSamples.
void CheckLags(const ControllerDesign& d, int order, int* m1, int* m2) {
  const int n = d.period_samples;
  const PlugInRcBlocks& b = HighOrderBlocksOf(d, "high-order-rc design '" + d.variant + "'");
  *m1 = LeadOf(b.p1, "P1");
  *m2 = LeadOf(b.p2, "P2");
  if (n < 2 || static_cast<long long>(*m1) + *m2 > n - 1 ||
      static_cast<long long>(order) * n > kMaxPeriodSamples) {
    std::ostringstream os;
    os << "high-order-rc: N = " << n << ", m1 = " << *m1 << ", m2 = " << *m2 << ", m = " << order
       << ": need N >= 2, m1 + m2 <= N - 1 and m N <= " << kMaxPeriodSamples;
    throw std::invalid_argument(os.str());
  }
}

// standard-rc's design carried to the high-order memory: the same blocks, the weights.
ControllerDesign ToHighOrder(ControllerDesign d, HighOrderWeights weights) {
  const int order = HighOrderOf(weights);
  if (static_cast<long long>(order) * d.period_samples > kMaxPeriodSamples) {
    std::ostringstream os;
    os << "DesignHighOrderRc: period_samples = " << d.period_samples << " is outside [2, "
       << kMaxPeriodSamples / order << "] (the memory of order m = " << order
       << " holds m N <= " << kMaxPeriodSamples << " samples)";
    throw std::invalid_argument(os.str());
  }
  HighOrderRcBlocks b;
  static_cast<PlugInRcBlocks&>(b) = PlugInBlocksOf(d, "DesignHighOrderRc");
  b.weights = weights;
  d.variant = "high-order-rc";
  d.structure = "high-order-plug-in-rc";
  d.blocks = std::move(b);
  d.spec = HighOrderRcSpec{d.spec.As<StandardRcSpec>("DesignHighOrderRc"), weights};
  d.notes.push_back("Memory: W = Q P1 sum_i w_i z^(-iN), w = [" +
                    std::string(order == 2 ? "2, -1" : "3, -3, 1") +
                    "] (Steinbuch 2002); Q, P1, P2 and I as standard-rc on this stage.");
  return d;
}

// W = Q P1 sum_i w_i z^{-iN}: sum_i w_i z^{-(i-1)N} with the first period's delay.
TransferFunction MemoryW(const ControllerDesign& d, const std::vector<double>& w) {
  const int n = d.period_samples;
  Poly s(static_cast<std::size_t>(n) * (w.size() - 1) + 1, 0.0);
  for (std::size_t i = 0; i < w.size(); ++i) s[i * static_cast<std::size_t>(n)] = w[i];
  const PlugInRcBlocks& b = HighOrderBlocksOf(d, "high-order-rc design '" + d.variant + "'");
  return Series(Series(b.q, b.p1), {s, {1.0}, n, d.sample_period_s});
}

// C99 step of high-order-plug-in-rc, as HighOrderRcController::Step.
void EmitHighOrderPlugInRcC(const ControllerDesign& d, CStep& c) {
  CEmitter& em = c.em;
  const CScalarType& t = c.t;
  std::ostringstream& step = c.body;
  const std::string& P = c.P;
  const double ts = d.sample_period_s;
  const std::vector<double> w = DesignWeights(d);
  int m1 = 0, m2 = 0;
  CheckLags(d, static_cast<int>(w.size()), &m1, &m2);
  const int n = d.period_samples;
  const PlugInRcBlocks& b = HighOrderBlocksOf(d, "the C99 export of " + d.variant);
  em.Block(AsCBlock("Q", b.q));
  em.Block(AsCBlock("N", b.n ? *b.n : TransferFunction::Gain(1.0, ts)));
  em.Block(AsCBlock("D", b.d));
  em.Window("qbuf", static_cast<std::size_t>(static_cast<int>(w.size()) * n - m1));
  // sum_i w_i q[n - lag_i], lag_i = i N - shift, summed from i = 1 as the C++ run-time.
  auto weighted = [&](int shift) {
    std::string s;
    for (std::size_t i = 0; i < w.size(); ++i)
      s += std::string(i ? " + " : "") + t.Lit(w[i]) + " * " + P + "win_lag(&" + P + "qbuf, " +
           std::to_string(static_cast<int>(i + 1) * n - shift - 1) + ")";
    return s;
  };
  step << "  " << t.type << " held, m, e, q, lead, v;\n  int fr;\n"
       << "  held = " << P << "win_lag(&" << P << "qbuf, " << n - m1 - 1 << ");\n"
       << "  m = " << weighted(m1) << ";\n"
       << "  if (!" << P << "accept(r, y)) {\n"
       << "    " << P << "win_push(&" << P << "qbuf, " << P << "block_step(&" << P
       << "Q, held));\n    return " << P << "guard.last;\n  }\n"
       << "  e = r - y;\n  fr = " << P << "freeze(e);\n"
       << "  q = " << P << "block_step(&" << P << "Q, fr ? held : e + m);\n"
       << "  lead = " << weighted(m1 + m2) << ";\n"
       << "  " << P << "win_push(&" << P << "qbuf, q);\n"
       << "  v = " << P << "block_step(&" << P << "N, e + lead);\n"
       << "  return " << P << "emit(" << P << "block_step(&" << P << "D, fr ? " << t.Lit(0.0)
       << " : v));\n";
}

}  // namespace

int HighOrderOf(HighOrderWeights w) { return w == HighOrderWeights::kSecondOrder ? 2 : 3; }

std::vector<double> HighOrderWeightsOf(HighOrderWeights w) {
  if (w == HighOrderWeights::kSecondOrder) return {2.0, -1.0};
  return {3.0, -3.0, 1.0};
}

void HighOrderRcBlocks::WriteGains(const HighOrderRcBlocks& b, BlockGainValues& out) {
  const std::vector<double> w = HighOrderWeightsOf(b.weights);
  const std::vector<std::string> names = GainNames();
  for (std::size_t i = 0; i < w.size(); ++i) out[names[i]] = w[i];
}

void HighOrderRcBlocks::ReadGains(HighOrderRcBlocks& b, const BlockGainValues& gains) {
  std::vector<double> w;
  for (const std::string& k : GainNames()) {
    const auto it = gains.find(k);
    if (it == gains.end()) break;
    w.push_back(it->second);
  }
  for (HighOrderWeights c : {HighOrderWeights::kSecondOrder, HighOrderWeights::kThirdOrder})
    if (w == HighOrderWeightsOf(c)) {
      b.weights = c;
      return;
    }
  std::ostringstream os;
  os << "gains w1..w" << w.size() << " = [";
  for (std::size_t i = 0; i < w.size(); ++i) os << (i ? ", " : "") << w[i];
  os << "] are not a named weight set (allowed: [2, -1] or [3, -3, 1])";
  throw BlockSetError("gains.w1", os.str());
}

const std::vector<SpecField<HighOrderRcSpec>>& HighOrderRcSpec::SpecFields() {
  using S = HighOrderRcSpec;
  static const std::vector<SpecField<S>> fields = [] {
    std::vector<SpecField<S>> f = NestedSpecFields(StandardRcSpec::SpecFields(), &S::base);
    f.push_back(SpecComputed<S>(
        {"order", 2, 3, false, false, false, true, "", "DesignHighOrderRc"},
        [](const S& r) { return static_cast<double>(HighOrderOf(r.weights)); },
        [](S& r, double v) { r.weights = HighOrderWeightsFromOrder(static_cast<int>(v)); }));
    return f;
  }();
  return fields;
}

HighOrderWeights HighOrderWeightsFromOrder(int order) {
  if (order == 2) return HighOrderWeights::kSecondOrder;
  if (order == 3) return HighOrderWeights::kThirdOrder;
  throw std::invalid_argument("high-order-rc: order = " + std::to_string(order) +
                              " is outside {2, 3} (w = [2, -1] or [3, -3, 1])");
}

ControllerDesign DesignHighOrderRc(const HighOrderRcSpec& s) {
  return ToHighOrder(DesignStandardRc(s.base), s.weights);
}

double HighOrderRootBound(Complex a, const std::vector<double>& w) {
  const std::size_t m = w.size();
  if (m < 1 || m > 3) throw std::invalid_argument("HighOrderRootBound: order outside [1, 3]");
  if (m == 1) return std::abs(a * w[0]);
  // mu^m + c_1 mu^{m-1} + ... + c_m, c_i = -a w_i.
  Complex c[3];
  double bound = 0.0;
  for (std::size_t i = 0; i < m; ++i) bound = std::max(bound, std::abs(c[i] = -a * w[i]));
  bound += 1.0;  // Cauchy: every root has |mu| < 1 + max |c_i|
  auto eval = [&](Complex z) {
    Complex p = 1.0;
    for (std::size_t i = 0; i < m; ++i) p = p * z + c[i];
    return p;
  };
  Complex r[3];
  const Complex seed(0.4, 0.9);
  for (std::size_t k = 0; k < m; ++k) r[k] = bound * std::pow(seed, static_cast<double>(k + 1));
  for (int it = 0; it < kRootIterations; ++it) {
    double step = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      Complex den = 1.0;
      for (std::size_t j = 0; j < m; ++j)
        if (j != k) den *= r[k] - r[j];
      if (den == Complex(0.0)) den = Complex(kRootStepRelTol * bound);
      const Complex dz = eval(r[k]) / den;
      r[k] -= dz;
      step = std::max(step, std::abs(dz));
    }
    if (step <= kRootStepRelTol * bound) break;
  }
  double out = 0.0;
  for (std::size_t k = 0; k < m; ++k) out = std::max(out, std::abs(r[k]));
  return out;
}

namespace {

// a = A (1 - P2 I G S), S = 1/(1 + I G).
Complex LoopGainA(Complex g, const HighOrderPlugInRcParts<Complex>& v) {
  const Complex t = v.i * g / (1.0 + v.i * g);
  return v.a * (1.0 - v.p2 * t);
}

}  // namespace

StructureDescriptor HighOrderPlugInRc() {
  TypedStructure<HighOrderPlugInRcParts, HighOrderRcBlocks> s;
  s.name = "high-order-plug-in-rc";
  s.equation = "W = Q P1 sum_i w_i z^-iN, C = I (1 - W + P2 W)/(1 - W), I = D N";
  s.parts = [](const ControllerDesign& d) -> HighOrderPlugInRcParts<TransferFunction> {
    if (d.period_samples <= 0)
      throw std::invalid_argument("high-order-plug-in-rc design needs period_samples > 0, got " +
                                  std::to_string(d.period_samples));
    const std::vector<double> w = DesignWeights(d);
    const PlugInRcBlocks& b =
        HighOrderBlocksOf(d, "high-order-plug-in-rc design '" + d.variant + "'");
    return {MemoryW(d, w), b.p2, b.I(), Series(b.q, b.p1), w};
  };
  // W = wn z^-k / wd, P2 = pn z^-l / pd (k + l >= 0):
  // C = I [pd (wd - z^-k wn) + z^-(k+l) pn wn] / [pd (wd - z^-k wn)].
  s.law = [](const HighOrderPlugInRcParts<TransferFunction>& p) {
    const TransferFunction& w = p.w;
    const TransferFunction& p2 = p.p2;
    if (w.delay < 1 || w.delay + p2.delay < 0)
      throw std::invalid_argument(
          "high-order-plug-in-rc: W must be strictly causal and P2 W "
          "causal (m1 + m2 <= N - 1)");
    const Poly one_minus_w = PolyAdd(w.den, PolyScale(PolyShift(w.num, w.delay), -1.0));
    const Poly den = PolyMul(p2.den, one_minus_w);
    const Poly num = PolyAdd(den, PolyShift(PolyMul(p2.num, w.num), w.delay + p2.delay));
    return Series(p.i, {num, den, 0, w.sample_period_s});
  };
  // u = I (e + a), a = P2 W w, w = e + x, x = W w = P2^-1 a (the design's P2 is a pure
  // lead z^m2, so x is a's output m2 samples later: the m N-sample memory is realised once).
  s.wire = [](const ControllerDesign& d, const HighOrderPlugInRcParts<TransferFunction>& p,
              LoopWiring& wr) {
    constexpr int kG = 0;  // the plant's block
    const int i = wr.Add("I", p.i);
    const int a = wr.Add("P2W", Series(p.p2, p.w));
    const PlugInRcBlocks& b =
        HighOrderBlocksOf(d, "high-order-plug-in-rc design '" + d.variant + "'");
    const int x = wr.Add("P2^-1", TransferFunction::Delay(LeadOf(b.p2, "P2"), d.sample_period_s));
    wr.links = {{kG, i, 1.0}, {i, kG, -1.0}, {i, a, 1.0}, {a, kG, -1.0}, {x, a, 1.0}, {a, x, 1.0}};
    wr.ext = {{i, 1.0}, {a, 1.0}};
  };
  using V = HighOrderPlugInRcParts<Complex>;
  s.conditions = {
      {"small-gain",
       [](Complex g, const V& v) {
         return Complex(HighOrderRootBound(LoopGainA(g, v), v.weights));
       },
       "every root delta of 1 - a sum_i w_i delta^i outside the unit disk, a = Q P1 (1 - P2 I "
       "G S), S = 1/(1 + I G): 1/min|delta| < 1 (any N)"},
      {"small-gain-plain",
       [](Complex g, const V& v) {
         double l1 = 0.0;
         for (double x : v.weights) l1 += std::abs(x);
         return LoopGainA(g, v) * l1;
       },
       "|Q P1 (1 - P2 I G S)| sum_i |w_i| < 1 (implies small-gain)", CheckRole::kImplies,
       "small-gain"}};
  s.side_conditions =
      PlugInSideConditions("pole radius of W = Q P1 sum_i w_i z^-iN ([1 - W] stable)");
  s.memory = [](const HighOrderPlugInRcParts<TransferFunction>& p) { return p.w; };
  s.emit_c = EmitHighOrderPlugInRcC;
  s.c_fault_note = "no error enters the memory (which repeats its last period through Q)";
  return MakeStructure(std::move(s));
}

HighOrderRcController::HighOrderRcController(ControllerDesign d)
    : design_(std::move(d)),
      order_(0),
      w_{},
      memory_lag_{},
      lead_lag_{},
      q_(HighOrderBlocksOf(design_, "HighOrderRcController").q),
      notch_(HighOrderBlocksOf(design_, "HighOrderRcController")
                 .n.value_or(TransferFunction::Gain(1.0, design_.sample_period_s))),
      d_(HighOrderBlocksOf(design_, "HighOrderRcController").d),
      qbuf_(1),
      guard_(ActuatorLimits::FromDesign(design_)) {
  if (design_.variant != "high-order-rc" || design_.structure != "high-order-plug-in-rc")
    throw std::invalid_argument("HighOrderRcController: design is variant '" + design_.variant +
                                "', structure '" + design_.structure +
                                "' (expected high-order-rc, high-order-plug-in-rc)");
  const std::vector<double> w = DesignWeights(design_);
  order_ = static_cast<int>(w.size());
  int m1 = 0, m2 = 0;
  CheckLags(design_, order_, &m1, &m2);
  const int n = design_.period_samples;
  for (int i = 0; i < order_; ++i) {
    w_[i] = w[static_cast<std::size_t>(i)];
    memory_lag_[i] = static_cast<std::size_t>((i + 1) * n - m1);
    lead_lag_[i] = static_cast<std::size_t>((i + 1) * n - m1 - m2);
  }
  qbuf_ = MirroredWindow(memory_lag_[order_ - 1]);
}

void HighOrderRcController::Reset() noexcept {
  q_.Reset();
  notch_.Reset();
  d_.Reset();
  qbuf_.Reset();
  guard_.Reset();
}

double HighOrderRcController::Step(double r, double y) noexcept {
  // qbuf_ holds q[n-1] (newest) .. q[n - (m N - m1)] (oldest): At(k) = q[n-1-k].
  // m = sum_i w_i q[n - (i N - m1)]; held = q[n - (N - m1)], the last period.
  const double held = qbuf_.At(memory_lag_[0] - 1);
  double m = 0.0;
  for (int i = 0; i < order_; ++i) m += w_[i] * qbuf_.At(memory_lag_[i] - 1);
  if (!guard_.Accept(r, y)) {
    qbuf_.Push(q_.Step(held));  // the memory repeats its last period; no error enters it
    return guard_.held();
  }
  const double e = r - y;
  const bool freeze = guard_.Freeze(e);
  const double q = q_.Step(freeze ? held : e + m);
  // P2 m[n] = m[n + m2] = sum_i w_i q[n - (i N - m1 - m2)].
  double lead = 0.0;
  for (int i = 0; i < order_; ++i) lead += w_[i] * qbuf_.At(lead_lag_[i] - 1);
  qbuf_.Push(q);
  const double v = notch_.Step(e + lead);
  return guard_.Emit(d_.Step(freeze ? 0.0 : v));
}

std::size_t HighOrderRcController::state_bytes() const noexcept {
  return q_.state_bytes() + notch_.state_bytes() + d_.state_bytes() + qbuf_.state_bytes() +
         sizeof(StepGuard);
}

namespace {

// The Q fit: the sharp condition read on kFitGridPoints frequencies in (0, pi) must stay
// below kFitBound, a margin for peaks between grid points and for a plant other than the
// model: at 0.95 the own-stage design (118 Hz) had 2 unstable closed-loop poles on
// paper-fir-inversion's plant, the other stage of its rate that verify --all checks it on;
// at 0.85 (106 Hz) it is stable there. Each step lowers the cut-off by kFitStep, at most
// kFitSteps times.
constexpr int kFitGridPoints = 4096;
constexpr double kFitBound = 0.85;
constexpr double kFitStep = 0.9;
constexpr int kFitSteps = 60;

// The StandardRcSpec a standard-rc design was written from (its spec, rate and limits).
const StandardRcSpec& SpecOf(const ControllerDesign& d) {
  return d.spec.As<StandardRcSpec>("high-order-rc's standard-rc design");
}

// The largest root bound over the grid: a = Q P1 (1 - P2 I G S) with the plant g, or the
// memory alone (a = Q P1, the poles of 1 - W) without one. The scan stops at the first
// point whose bound reaches `stop_at` and returns that bound: the callers only compare the
// result against a threshold (kFitBound, or the best lead so far), and any value at or above
// it decides that comparison the same way as the exact maximum.
// `d` is the standard-rc design the search carries to the high-order memory.
double WorstRootBound(const ControllerDesign& d, const TransferFunction* g,
                      const std::vector<double>& w,
                      double stop_at = std::numeric_limits<double>::infinity()) {
  const PlugInRcBlocks& b = PlugInBlocksOf(d, "the high-order search's standard-rc design");
  const TransferFunction qp1 = Series(b.q, b.p1);
  const TransferFunction i = b.I();
  double worst = 0.0;
  for (int k = 1; k < kFitGridPoints; ++k) {
    const double om = kPi * k / kFitGridPoints;
    Complex a = qp1.AtOmega(om);
    if (g) {
      const Complex ig = i.AtOmega(om) * g->AtOmega(om);
      a *= 1.0 - b.p2.AtOmega(om) * ig / (1.0 + ig);
    }
    worst = std::max(worst, HighOrderRootBound(a, w));
    if (worst >= stop_at) break;
  }
  return worst;
}

// Q's cut-off is kept at or above kMinCutoffPerFundamental x fs/N while a lead can be found:
// below the fundamental |Q| < 0.71 there and the memory cannot learn the reference (on
// hdd-pzt, fs/N = 120 Hz, lowering Q alone reached 30 Hz: e_rms 63 % against standard-rc's
// 11 %).
constexpr double kMinCutoffPerFundamental = 1.0;
// Where the leads P1 = P2 = Q's delay fail above that floor, P2's lead m2 is searched over
// [m1 / kLeadSearchSpan, kLeadSearchSpan m1] (within m1 + m2 <= N - 1): the sharp
// condition is tight where T = I G S is small inside Q's pass band, and there the phase of
// P2 T decides it (the admissible a = Q P1 (1 - P2 T) narrows to a cusp at a = 1). On
// hdd-pzt the best m2 was 97-103 against Q's delay 80-107 (measured over m2 = 0..419).
constexpr double kLeadSearchSpan = 1.5;

// standard-rc's design with Q's cut-off lowered (the leads P1 = P2 following Q's delay,
// QLeadSamples, within standard-rc's lead cap) until the sharp condition holds on g; where
// that needs Q below the floor, the cut-offs above it again with P2's lead searched; and
// only if no lead holds there either, Q below the floor with P1 = P2.
ControllerDesign FitHighOrder(const ControllerDesign& standard, HighOrderWeights weights,
                              const TransferFunction* g) {
  const StandardRcSpec s0 = SpecOf(standard);
  const std::vector<double> w = HighOrderWeightsOf(weights);
  const double floor_hz = kMinCutoffPerFundamental / (s0.period_samples * s0.sample_period_s);
  auto design_at = [&](int step, int m2) {
    StandardRcSpec s = s0;
    if (step > 0) {
      for (int k = 0; k < step; ++k)
        s.q_cutoff_hz *= kFitStep;  // as kFitStep^step, rounded per step
      // (18)'s rule at this Q, within m1 + m2 <= N - 1 (as standard-rc's design options).
      s.m1_samples = s.m2_samples =
          std::min(QLeadSamples(s.q_cutoff_hz, s.sample_period_s), (s.period_samples - 1) / 2);
    }
    if (m2 >= 0) s.m2_samples = m2;
    ControllerDesign d = step > 0 || m2 >= 0 ? DesignStandardRc(s) : standard;
    d.notes = standard.notes;
    return std::make_pair(d, s);
  };
  auto accept = [&](const ControllerDesign& d, const StandardRcSpec& s, int step, const char* how) {
    ControllerDesign h = ToHighOrder(d, weights);
    std::ostringstream os;
    os << "Q: standard-rc's cut-off " << s0.q_cutoff_hz << " Hz lowered by " << kFitStep << "^"
       << step << " to " << s.q_cutoff_hz << " Hz (leads P1 " << s.m1_samples << ", P2 "
       << s.m2_samples << " samples" << how << ") until the sharp small-gain condition holds "
       << (g ? "on the plant model" : "for the memory alone (no model)");
    h.notes.push_back(os.str());
    return h;
  };
  // Phase 1: P1 = P2 = Q's delay, down to the floor.
  int step = 0;
  for (; step <= kFitSteps; ++step) {
    const auto [d, s] = design_at(step, -1);
    if (s.q_cutoff_hz < floor_hz) break;
    if (WorstRootBound(d, g, w, kFitBound) < kFitBound) return accept(d, s, step, "");
  }
  // Phase 2: the same cut-offs with P2's lead searched.
  for (int k = 0; k < step; ++k) {
    const int m1 = design_at(k, -1).second.m1_samples;
    const int lo = static_cast<int>(std::floor(m1 / kLeadSearchSpan));
    const int hi =
        std::min(static_cast<int>(std::ceil(kLeadSearchSpan * m1)), s0.period_samples - 1 - m1);
    double best = std::numeric_limits<double>::infinity();
    int best_m2 = -1;
    for (int m2 = lo; m2 <= hi; ++m2) {
      const double b = WorstRootBound(design_at(k, m2).first, g, w, std::min(best, kFitBound));
      if (b < best) best = b, best_m2 = m2;
    }
    if (best < kFitBound) {
      const auto [d, s] = design_at(k, best_m2);
      return accept(d, s, k, ", P2's lead searched");
    }
  }
  // Phase 3: below the floor, P1 = P2.
  for (; step <= kFitSteps; ++step) {
    const auto [d, s] = design_at(step, -1);
    if (WorstRootBound(d, g, w, kFitBound) < kFitBound) {
      ControllerDesign h = accept(d, s, step, "");
      h.notes.push_back("Q's cut-off is below fs/N: the memory does not pass the fundamental");
      return h;
    }
  }
  throw std::invalid_argument("DesignHighOrderRc: no Q cut-off below " +
                              std::to_string(s0.q_cutoff_hz) +
                              " Hz meets the sharp small-gain condition");
}

ControllerDesign OnStage(const std::string& stage) {
  return DesignHighOrderRcOnStage(stage, kDefaultHighOrderWeights);
}

ControllerDesign FromRequest(const DesignRequest& r) {
  if (r.sample_period_s)  // a rate from measured data: the stage preset's model is not that plant
    throw std::invalid_argument(
        "high-order-rc fits its weights on a plant model: give --model model.json (rcbench fit) "
        "for a plant known from measured data");
  const HighOrderWeights w =
      r.memory_order ? HighOrderWeightsFromOrder(*r.memory_order) : kDefaultHighOrderWeights;
  const ControllerDesign s = StandardRcVariant().design_from_request(r);
  if (r.model) return FitHighOrder(s, w, r.model);
  const std::string stage = r.stage.empty() ? StandardRcVariant().own_stage : r.stage;
  const TransferFunction g = ToTransferFunction(ModalDiscrete(GetPlantPreset(stage).spec));
  return FitHighOrder(s, w, &g);
}

ControllerDesign FromData(const MeasuredPlant& m) {
  return FitHighOrder(StandardRcVariant().design_from_data(m), kDefaultHighOrderWeights,
                      m.fitted_model);
}

}  // namespace

ControllerDesign DesignHighOrderRcOnStage(const std::string& stage, HighOrderWeights weights) {
  const TransferFunction g = ToTransferFunction(ModalDiscrete(GetPlantPreset(stage).spec));
  return FitHighOrder(StandardRcVariant().design_from_stage(stage), weights, &g);
}

VariantDescriptor HighOrderRcVariant() {
  const VariantDescriptor base = StandardRcVariant();
  VariantDescriptor v;
  v.name = "high-order-rc";
  v.structure = "high-order-plug-in-rc";
  v.own_stage = base.own_stage;
  v.paper =
      "Steinbuch, Repetitive control for systems with uncertain period-time, Automatica "
      "38(12), 2002 (memory); Q, leads and I as standard-rc";
  v.options = base.options | kOptionMemoryOrder;
  v.design_from_stage = &OnStage;
  v.design_from_request = &FromRequest;
  v.design_from_data = &FromData;
  v.make = [](const ControllerDesign& d, FirPrecision) -> std::unique_ptr<Controller> {
    return std::make_unique<HighOrderRcController>(d);
  };
  v.spec = SpecSchemaOf<HighOrderRcSpec>();
  v.check_file = [](const DesignFileCheck& c) {
    StandardRcVariant().check_file(c);
    const std::vector<double> w = DesignWeights(c.design());  // a named set (ReadGains)
    c.Exact("spec", "order", static_cast<long long>(w.size()),
            "gains w1..w" + std::to_string(w.size()) + " are set");
  };
  return v;
}

}  // namespace rcbench
