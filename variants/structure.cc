#include "variants/structure.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "variants/c_emit.h"
#include "variants/pid_notch.h"

namespace rcbench {
namespace {

// a / b, with b's leading numerator zeros moved into the delay (b must not be 0).
TransferFunction Divide(const TransferFunction& a, const TransferFunction& b) {
  Poly bn = PolyTrim(b.num);
  std::size_t lead = 0;
  while (lead + 1 < bn.size() && bn[lead] == 0.0) ++lead;
  if (bn.empty() || bn[lead] == 0.0)
    throw std::invalid_argument("ControllerLaw: division by a zero block");
  const Poly bnum(bn.begin() + static_cast<long>(lead), bn.end());
  return {PolyMul(a.num, b.den), PolyMul(a.den, bnum), a.delay - b.delay - static_cast<int>(lead),
          a.sample_period_s};
}

TransferFunction One(double ts) { return TransferFunction::Gain(1.0, ts); }

// p(1) ~ 0 relative to the size of p: a sum of coefficients below kRelTol of their
// absolute sum is a root at z = 1.
bool VanishesAtOne(const Poly& p) {
  // Round-off of summing ~1000 coefficients of size <= 1: the designs' unit DC gains are
  // exact to a few ulps of ~1e3 summed taps.
  constexpr double kRelTol = 1e-12;
  double sum = 0.0, size = 0.0;
  for (double c : p) sum += c, size += std::abs(c);
  return p.size() > 1 && std::abs(sum) <= kRelTol * size;
}

// p / (1 - z^-1) for p(1) = 0: q_k = p_k + q_{k-1}, remainder dropped.
Poly DeflateAtOne(const Poly& p) {
  Poly q(p.size() - 1);
  double acc = 0.0;
  for (std::size_t k = 0; k + 1 < p.size(); ++k) q[k] = acc += p[k];
  return q;
}

// Cancels common roots at z = 1 (e.g. parallel-rc: C's integrator and the RC's DC mode),
// so that C(z) is returned without a pole-zero pair on the unit circle.
TransferFunction CancelAtOne(TransferFunction g) {
  while (VanishesAtOne(g.num) && VanishesAtOne(g.den)) {
    g.num = DeflateAtOne(g.num);
    g.den = DeflateAtOne(g.den);
  }
  return g;
}

bool IsPureGainDelay(const TransferFunction& g) {
  return PolyTrim(g.num).size() == 1 && PolyTrim(g.den).size() == 1;
}

constexpr int kG = 0;  // the plant's block in LoopWiring

// ---- feedback (paper 002 Sec. IV-B): C = PID N ----

// C99 step of feedback.
void EmitFeedbackC(const ControllerDesign& d, CStep& c) {
  CEmitter& em = c.em;
  const CScalarType& t = c.t;
  std::ostringstream& step = c.body;
  const std::string& P = c.P;
  const double ts = d.sample_period_s;
  const FeedbackBlocks& b = d.blocks.As<FeedbackBlocks>("the C99 export of " + d.variant);
  // As PidNotchController (variants/pid_notch.cc).
  em.Block(AsCBlock("N", b.n ? *b.n : TransferFunction::Gain(1.0, ts)));
  const PidTerms pid = PidTermsOf(b.pid);
  em.State("pid", 2);  // [0] the integral, [1] the previous notch output
  step << "  " << t.type << " v, u;\n"
       << "  if (!" << P << "accept(r, y)) return " << P << "guard.last;\n"
       << "  v = " << P << "block_step(&" << P << "N, r - y);\n"
       << "  u = " << t.Lit(pid.kp) << " * v + " << t.Lit(pid.kd_over_ts) << " * (v - " << P
       << "pid[1]) + " << P << "pid[0];\n"
       << "  if (!" << P << "freeze(v)) " << P << "pid[0] += " << t.Lit(pid.ki_ts) << " * v;\n"
       << "  " << P << "pid[1] = v;\n"
       << "  return " << P << "emit(u);\n";
}

StructureDescriptor Feedback() {
  TypedStructure<FeedbackParts, FeedbackBlocks> s;
  s.name = kFeedbackStructure;
  s.equation = "C = PID N";
  s.parts = [](const ControllerDesign& d) -> FeedbackParts<TransferFunction> {
    const FeedbackBlocks& b = d.blocks.As<FeedbackBlocks>("feedback design '" + d.variant + "'");
    return {b.n ? Series(b.pid, *b.n) : b.pid};
  };
  s.law = [](const FeedbackParts<TransferFunction>& p) { return p.c; };
  s.wire = [](const ControllerDesign&, const FeedbackParts<TransferFunction>& p, LoopWiring& w) {
    const int c = w.Add("C", p.c);
    w.links = {{kG, c, 1.0}, {c, kG, -1.0}};
    w.ext = {{c, 1.0}};
  };
  s.feedback_only = true;
  s.emit_c = EmitFeedbackC;
  s.c_fault_note = "no state is updated";
  return MakeStructure(std::move(s));
}

// ---- plug-in-rc (paper 002 Fig. 3a): W = Q P1 z^-N, C = I (1 - W + P2 W) / (1 - W) ----

// C99 step of plug-in-rc.
void EmitPlugInRcC(const ControllerDesign& d, CStep& c) {
  CEmitter& em = c.em;
  const CScalarType& t = c.t;
  std::ostringstream& step = c.body;
  const std::string& P = c.P;
  const double ts = d.sample_period_s;
  const PlugInRcBlocks& b = PlugInBlocksOf(d, "the C99 export of " + d.variant);
  // As StandardRcController (variants/standard_rc.cc).
  const int memory_lag = d.period_samples + b.p1.delay;
  const int lead_lag = memory_lag + b.p2.delay;
  em.Block(AsCBlock("Q", b.q));
  em.Block(AsCBlock("N", b.n ? *b.n : TransferFunction::Gain(1.0, ts)));
  em.Block(AsCBlock("D", b.d));
  em.Window("qbuf", static_cast<std::size_t>(memory_lag));
  step << "  " << t.type << " m, e, q, lead, v;\n  int fr;\n"
       << "  m = " << P << "win_lag(&" << P << "qbuf, " << memory_lag - 1 << ");\n"
       << "  if (!" << P << "accept(r, y)) {\n"
       << "    " << P << "win_push(&" << P << "qbuf, " << P << "block_step(&" << P
       << "Q, m));\n    return " << P << "guard.last;\n  }\n"
       << "  e = r - y;\n  fr = " << P << "freeze(e);\n"
       << "  q = " << P << "block_step(&" << P << "Q, fr ? m : e + m);\n";
  step << "  lead = " << P << "win_lag(&" << P << "qbuf, " << lead_lag - 1 << ");\n";
  step << "  " << P << "win_push(&" << P << "qbuf, q);\n"
       << "  v = " << P << "block_step(&" << P << "N, e + lead);\n"
       << "  return " << P << "emit(" << P << "block_step(&" << P << "D, fr ? " << t.Lit(0.0)
       << " : v));\n";
}

}  // namespace

const PlugInRcBlocks& PlugInBlocksOf(const ControllerDesign& d, const std::string& who) {
  return d.blocks.As<PlugInRcBlocks>(who);
}

PlugInRcParts<TransferFunction> PlugInRcPartsOf(const ControllerDesign& d) {
  if (d.period_samples <= 0)
    throw std::invalid_argument("plug-in-rc design needs period_samples > 0, got " +
                                std::to_string(d.period_samples));
  const PlugInRcBlocks& b = PlugInBlocksOf(d, d.structure + " design '" + d.variant + "'");
  TransferFunction w = Series(b.q, b.p1);
  w.delay += d.period_samples;
  return {w, b.p2, b.I()};
}

void WirePlugInRc(const ControllerDesign& d, const PlugInRcParts<TransferFunction>& p,
                  LoopWiring& wr) {
  const int i = wr.Add("I", p.i);
  const int a = wr.Add("P2W", Series(p.p2, p.w));
  wr.links = {{kG, i, 1.0}, {i, kG, -1.0}, {i, a, 1.0}, {a, kG, -1.0}};
  wr.ext = {{i, 1.0}, {a, 1.0}};
  const double g2 = IsPureGainDelay(p.p2) ? PolyTrim(p.p2.num)[0] / PolyTrim(p.p2.den)[0] : 0.0;
  if (g2 != 0.0 && p.p2.delay <= 0) {
    // x = P2^-1 a = z^-m2 a / g2: the N-sample delay is realised once.
    const int x = wr.Add("P2^-1", {{1.0 / g2}, {1.0}, -p.p2.delay, d.sample_period_s});
    wr.links.push_back({x, a, 1.0});
    wr.links.push_back({a, x, 1.0});
  } else {
    const int x = wr.Add("W", p.w);
    wr.links.push_back({x, kG, -1.0});
    wr.links.push_back({x, x, 1.0});
    wr.links.push_back({a, x, 1.0});
    wr.ext.push_back({x, 1.0});
  }
}

TransferFunction PlugInRcLaw(const PlugInRcParts<TransferFunction>& p) {
  const TransferFunction one_minus_w = Difference(One(p.w.sample_period_s), p.w);
  return Series(p.i, Divide(Parallel(one_minus_w, Series(p.p2, p.w)), one_minus_w));
}

Complex PlugInRcSmallGain(Complex g, const PlugInRcParts<Complex>& v) {
  const Complex sens = 1.0 / (1.0 + v.i * g);
  return v.w * (1.0 - v.p2 * v.i * g * sens);
}

namespace {

StructureDescriptor PlugInRc() {
  TypedStructure<PlugInRcParts, PlugInRcBlocks> s;
  s.name = kPlugInRcStructure;
  s.equation = "W = Q P1 z^-N, C = I (1 - W + P2 W)/(1 - W), I = D N";
  s.parts = PlugInRcPartsOf;
  s.law = PlugInRcLaw;
  s.wire = WirePlugInRc;
  s.conditions = {{"small-gain", PlugInRcSmallGain,
                   "paper 002 eq. (4): |W (1 - P2 I G S)| < 1, S = 1/(1 + I G)"}};
  s.side_conditions = PlugInSideConditions("pole radius of W = Q P1 z^-N ([1 - W] stable)");
  s.memory = [](const PlugInRcParts<TransferFunction>& p) { return p.w; };
  s.emit_c = EmitPlugInRcC;
  s.c_fault_note = "no error enters the memory (which keeps circulating)";
  return MakeStructure(std::move(s));
}

// ---- parallel-rc (paper 002 Fig. 3b as realised here): C = Cfb + K H / (1 - H) ----

// C99 step of parallel-rc.
void EmitParallelRcC(const ControllerDesign& d, CStep& c) {
  CEmitter& em = c.em;
  const CScalarType& t = c.t;
  std::ostringstream& step = c.body;
  const std::string& P = c.P;
  const ParallelRcBlocks& b = d.blocks.As<ParallelRcBlocks>("the C99 export of " + d.variant);
  // As NoncausalFirRcController (variants/noncausal_fir_rc.cc).
  const TransferFunction& h = b.h;
  std::vector<double> rev(h.num.rbegin(), h.num.rend());
  for (double& c : rev) c /= h.den[0];
  const std::size_t lo = static_cast<std::size_t>(h.delay);
  CheckExportedMemory(d.structure, "H", rev.size());
  em.Array("h_rev", rev, true);
  em.Window("xbuf", lo + rev.size() - 1);
  em.Block(AsCBlock("C", b.c));
  step << "  " << t.type << " s, e;\n  int fr;\n"
       << "  s = " << P << "dot(" << P << "h_rev, " << P << "win_data(&" << P << "xbuf), "
       << rev.size() << ");\n"
       << "  if (!" << P << "accept(r, y)) {\n    " << P << "win_push(&" << P
       << "xbuf, s);\n    return " << P << "guard.last;\n  }\n"
       << "  e = r - y;\n  fr = " << P << "freeze(e);\n"
       << "  " << P << "win_push(&" << P << "xbuf, fr ? s : e + s);\n"
       << "  return " << P << "emit(" << P << "block_step(&" << P << "C, fr ? " << t.Lit(0.0)
       << " : e) + " << t.Lit(b.k_gain) << " * s);\n";
}

StructureDescriptor ParallelRc() {
  TypedStructure<ParallelRcParts, ParallelRcBlocks> s;
  s.name = kParallelRcStructure;
  s.equation = "C = Cfb + K H/(1 - H), H causal with the N-sample delay merged in";
  s.parts = [](const ControllerDesign& d) {
    const ParallelRcBlocks& b =
        d.blocks.As<ParallelRcBlocks>("parallel-rc design '" + d.variant + "'");
    ParallelRcParts<TransferFunction> p;
    p.h = b.h;
    const TransferFunction& cfb = p.cfb = b.c;
    // Cfb (1 - H) with their shared roots at z = 1 cancelled: finite at DC, where an
    // integrating Cfb meets the memory's DC mode (the small-gain condition below).
    p.cfb_one_minus_h = CancelAtOne(Series(cfb, Difference(One(p.h.sample_period_s), p.h)));
    p.k_gain = b.k_gain;
    return p;
  };
  s.law = [](const ParallelRcParts<TransferFunction>& p) {
    const double ts = p.h.sample_period_s;
    const TransferFunction rc =
        Divide(Series(TransferFunction::Gain(p.k_gain, ts), p.h), Difference(One(ts), p.h));
    return CancelAtOne(Parallel(p.cfb, rc));
  };
  // u = Cfb e + K x, x = H (x + e).
  s.wire = [](const ControllerDesign&, const ParallelRcParts<TransferFunction>& p, LoopWiring& w) {
    const int cfb = w.Add("Cfb", p.cfb);
    const int h = w.Add("H", p.h);
    w.links = {{kG, cfb, 1.0}, {kG, h, p.k_gain}, {cfb, kG, -1.0}, {h, kG, -1.0}, {h, h, 1.0}};
    w.ext = {{cfb, 1.0}, {h, 1.0}};
    const Poly one_minus_h =
        PolyAdd(p.h.den, PolyScale(PolyShift(p.h.num, std::max(p.h.delay, 0)), -1.0));
    w.hidden_modes_at_one =
        p.h.delay >= 0 ? std::min(MultiplicityAtOne(p.cfb.den), MultiplicityAtOne(one_minus_h)) : 0;
  };
  // The realised loop's return difference is (1 - H)(1 + Cfb G) + K G H = 1 - f with
  // f = H (1 - K G) - G Cfb (1 - H); its characteristic polynomial is den_Cfb den_H den_G
  // (1 - f), whose factor (1 - z^-1) from an integrating Cfb is the structurally hidden DC
  // mode. With that root cancelled analytically in Cfb (1 - H), f is finite at z = 1, and
  // |f| < 1 with G, H and Cfb (1 - H) stable leaves no other pole on or outside the circle
  // (docs/verification.md). f = 1 - (1 - H (1 - K G S))/S, S = 1/(1 + Cfb G).
  s.conditions = {
      {"small-gain",
       [](Complex g, const ParallelRcParts<Complex>& v) {
         return v.h * (1.0 - v.k_gain * g) - g * v.cfb_one_minus_h;
       },
       "derived for C = Cfb + K H/(1-H), DC mode removed: |H (1 - K G) - G Cfb (1 - H)| "
       "< 1, the root z = 1 shared by Cfb and 1 - H cancelled"}};
  s.side_conditions = {{"G-stable",
                        SideCondition::Kind::kPolesOfPlant,
                        {},
                        "pole radius of the plant G (the small-gain function contains G)"},
                       {"H-stable", SideCondition::Kind::kPolesOfParts, {"H"}, "pole radius of H"},
                       {"Cfb-stable",
                        SideCondition::Kind::kPolesOfParts,
                        {"Cfb(1-H)"},
                        "pole radius of Cfb (1 - H): Cfb's poles but the integrators 1 - H "
                        "cancels"}};
  s.memory = [](const ParallelRcParts<TransferFunction>& p) { return p.h; };
  s.emit_c = EmitParallelRcC;
  s.c_fault_note = "no error enters the memory (which keeps circulating)";
  return MakeStructure(std::move(s));
}

// ---- fig2-rc (paper 000 Fig. 2): u = H1 (H2 u + H3 e), C = H1 H3 / (1 - H1 H2) ----

// C99 step of fig2-rc.
void EmitFig2RcC(const ControllerDesign& d, CStep& c) {
  CEmitter& em = c.em;
  const CScalarType& t = c.t;
  std::ostringstream& step = c.body;
  const std::string& P = c.P;
  const double ts = d.sample_period_s;
  const Fig2RcBlocks& b = d.blocks.As<Fig2RcBlocks>("the C99 export of " + d.variant);
  const TransferFunction& h1 = b.h1;
  const TransferFunction& h3 = b.h3;
  const TransferFunction& h2 = b.h2;
  // Same taps as Fig2RcController (variants/zpetc_rc.cc).
  std::vector<double> t1 = PolyShift(PolyScale(h1.num, 1.0 / h1.den[0]), h1.delay);
  std::vector<double> t3 = PolyShift(h3.num, h3.delay);
  const Poly den3 = PolyTrim(h3.den);
  const bool has_den = den3.size() > 1;
  if (!has_den)
    for (double& c : t3) c /= h3.den[0];
  std::vector<double> t2 = PolyShift(PolyScale(h2.num, 1.0 / h2.den[0]), h2.delay);
  int lag = 0;
  for (std::size_t k = 0; k < t2.size(); ++k)
    if (t2[k] != 0.0) lag = static_cast<int>(k);
  const double h2_gain = t2[static_cast<std::size_t>(lag)];
  CheckExportedMemory(d.structure, "H1", t1.size());
  CheckExportedMemory(d.structure, "H3", t3.size());
  em.Array("h1_rev", std::vector<double>(t1.rbegin(), t1.rend()), true);
  em.Array("h3_rev", std::vector<double>(t3.rbegin(), t3.rend()), true);
  em.Window("h1_in", t1.size());
  em.Window("h3_in", t3.size());
  em.Window("u_past", static_cast<std::size_t>(lag));
  if (has_den) {
    CBlock den;
    den.name = "h3_den";
    den.kind = 3;
    den.sos = SosFromTransferFunction({{1.0}, den3, 0, ts});
    em.Block(den);
  }
  step << "  " << t.type << " e, w, v, u;\n"
       << "  /* a rejected sample: e = 0, windows advance, the held command is output */\n"
       << "  int ok = " << P << "accept(r, y);\n"
       << "  e = ok ? r - y : " << t.Lit(0.0) << ";\n"
       << "  " << P << "win_push(&" << P << "h3_in, e);\n"
       << "  w = " << P << "dot(" << P << "h3_rev, " << P << "win_data(&" << P << "h3_in), "
       << t3.size() << ");\n";
  if (has_den) step << "  w = " << P << "block_step(&" << P << "h3_den, w);\n";
  step << "  /* memory: the saturated command H2 = " << CDoubleLiteral(h2_gain) << " z^-" << lag
       << " ago (anti-windup) */\n"
       << "  v = " << t.Lit(h2_gain) << " * " << P << "win_lag(&" << P << "u_past, " << lag - 1
       << ") + w;\n"
       << "  " << P << "win_push(&" << P << "h1_in, v);\n"
       << "  u = " << P << "dot(" << P << "h1_rev, " << P << "win_data(&" << P << "h1_in), "
       << t1.size() << ");\n"
       << "  u = ok ? " << P << "emit(u) : " << P << "guard.last;\n"
       << "  " << P << "win_push(&" << P << "u_past, u);\n"
       << "  return u;\n";
}

StructureDescriptor Fig2Rc() {
  TypedStructure<Fig2RcParts, Fig2RcBlocks> s;
  s.name = kFig2RcStructure;
  s.equation = "u = H1 (H2 u + H3 e), C = H1 H3/(1 - H1 H2)";
  s.parts = [](const ControllerDesign& d) -> Fig2RcParts<TransferFunction> {
    const Fig2RcBlocks& b = d.blocks.As<Fig2RcBlocks>("fig2-rc design '" + d.variant + "'");
    return {b.h1, b.h2, b.h3};
  };
  s.law = [](const Fig2RcParts<TransferFunction>& p) {
    return Divide(Series(p.h1, p.h3), Difference(One(p.h1.sample_period_s), Series(p.h1, p.h2)));
  };
  s.wire = [](const ControllerDesign&, const Fig2RcParts<TransferFunction>& p, LoopWiring& w) {
    const int h1 = w.Add("H1", p.h1);
    const int h2 = w.Add("H2", p.h2);
    const int h3 = w.Add("H3", p.h3);
    w.links = {{kG, h1, 1.0}, {h1, h2, 1.0}, {h1, h3, 1.0}, {h2, h1, 1.0}, {h3, kG, -1.0}};
    w.ext = {{h3, 1.0}};
  };
  using V = Fig2RcParts<Complex>;
  s.conditions = {{"cond2", [](Complex g, const V& v) { return v.h1 * (v.h2 - v.h3 * g); },
                   "paper 000 eq. (2): ||H1 (H2 - H3 G)||inf < 1"},
                  {"cond3", [](Complex, const V& v) { return v.h1; },
                   "paper 000 eq. (3): ||H1||inf < 1", CheckRole::kImplies, "cond2"},
                  {"cond4", [](Complex g, const V& v) { return v.h2 - v.h3 * g; },
                   "paper 000 eq. (4): ||H2 - H3 G||inf < 1", CheckRole::kImplies, "cond2"}};
  s.side_conditions = {
      {"H-blocks-stable",
       SideCondition::Kind::kPolesOfParts,
       {"H1", "H2", "H3"},
       "pole radius of H1, H2, H3 (the small-gain argument needs stable blocks)"},
      // cond2 bounds the norm of H1 (H2 - H3 G), which proves nothing unless that is stable.
      {"G-stable",
       SideCondition::Kind::kPolesOfPlant,
       {},
       "pole radius of the plant G (cond2 needs G stable)"}};
  s.memory = [](const Fig2RcParts<TransferFunction>& p) { return Series(p.h1, p.h2); };
  s.emit_c = EmitFig2RcC;
  s.c_fault_note = "e = 0 enters H3, the windows advance and the memory records the held command";
  return MakeStructure(std::move(s));
}

}  // namespace

const TransferFunction& StructureParts::Get(const std::string& name) const {
  for (const auto& [n, tf] : named_)
    if (n == name) return tf;
  throw std::invalid_argument("structure " + structure_ + " has no part '" + name + "'");
}

void StructureParts::RefuseOtherStructure(const std::string& structure) const {
  throw std::invalid_argument("the parts of structure " + structure_ +
                              " were handed to structure " + structure);
}

std::vector<Complex> PartResponsesAt(const StructureParts& p, double omega_rad_per_sample) {
  std::vector<Complex> out;
  out.reserve(p.named().size());
  for (const auto& [name, tf] : p.named()) out.push_back(tf.AtOmega(omega_rad_per_sample));
  return out;
}

void CheckPartNames(const StructureDescriptor& s) {
  for (std::size_t i = 0; i < s.part_fields.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (s.part_fields[i].name == s.part_fields[j].name)
        throw std::logic_error("structure " + s.name + ": part '" + s.part_fields[i].name +
                               "' is declared twice");
  for (const SideCondition& c : s.side_conditions)
    for (const std::string& part : c.parts) {
      const auto it = std::find_if(s.part_fields.begin(), s.part_fields.end(),
                                   [&](const PartFieldInfo& f) { return f.name == part; });
      if (it == s.part_fields.end() || !it->transfer_function)
        throw std::logic_error("structure " + s.name + ": side condition " + c.name + " names '" +
                               part + "', not a transfer function of its parts");
    }
}

int LoopWiring::Add(const std::string& name, const TransferFunction& tf) {
  blocks.emplace_back(name, tf);
  return static_cast<int>(blocks.size());  // block 0 is the plant
}

int MultiplicityAtOne(const Poly& p_in) {
  Poly p = p_in;
  int m = 0;
  for (; VanishesAtOne(p); ++m) p = DeflateAtOne(p);
  return m;
}

StructureDescriptor OddHarmonicPlugInRc();  // variants/odd_harmonic_rc.cc
StructureDescriptor HighOrderPlugInRc();    // variants/high_order_rc.cc

std::vector<SideCondition> PlugInSideConditions(const std::string& w_poles_what) {
  return {{"S-stable",
           SideCondition::Kind::kFeedbackWithG,
           {"I"},
           "spectral radius of the loop without RC, S = 1/(1 + I G)"},
          {"1-W-stable", SideCondition::Kind::kPolesOfParts, {"W"}, w_poles_what},
          {"P2-stable",
           SideCondition::Kind::kPolesOfParts,
           {"P2"},
           "pole radius of P2 (the small-gain factor 1 - P2 I G S must be stable)"}};
}

// The structure registry: one line per structure.
const std::vector<StructureDescriptor>& Structures() {
  static const std::vector<StructureDescriptor> kStructures = {
      Feedback(), PlugInRc(), ParallelRc(), Fig2Rc(), OddHarmonicPlugInRc(), HighOrderPlugInRc(),
  };
  return kStructures;
}

const StructureDescriptor& FindStructure(const std::string& name) {
  for (const StructureDescriptor& s : Structures())
    if (s.name == name) return s;
  std::string allowed;
  for (const StructureDescriptor& s : Structures())
    allowed += (allowed.empty() ? "" : ", ") + s.name;
  throw std::invalid_argument("unknown structure '" + name + "' (allowed: " + allowed + ")");
}

}  // namespace rcbench
