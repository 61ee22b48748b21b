// The structure registry: one descriptor per interconnection of a design's blocks
// (variants/controller.h lists the equations), registered once in variants/structure.cc.
// It holds in one place what the law C(z), the checks' loop, the small-gain conditions and
// the RC memory loop need; verify/ and reports/ iterate over it, and an unknown structure
// is an error everywhere.
//   const StructureDescriptor& s = FindStructure(design.structure);
//   StructureParts p = s.parts(design);   TransferFunction c = s.law(p);
// A structure is written against its own typed parts (e.g. PlugInRcParts<T>) and erased by
// MakeStructure into the descriptor.
#pragma once

#include <any>
#include <array>
#include <complex>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/transfer_function.h"
#include "variants/controller.h"

namespace rcbench {

struct CStep;  // variants/c_emit.h

// One field of a structure's parts P<T>: its name (what side conditions and reports call
// it) and its member.
template <class P, class M>
struct PartField {
  using Type = M;
  const char* name;
  M P::*member;
};
template <class P, class M>
constexpr PartField<P, M> Part(const char* name, M P::*member) {
  return {name, member};
}

// A structure's parts are a struct template P<T> whose fields of type T are transfer
// functions (T = TransferFunction) or their responses at one frequency (T = Complex); its
// other fields are scalar gains, the same in both. It lists every field once:
//   template <class T> struct PlugInRcParts {
//     T w, p2, i;
//     static constexpr auto Fields() {
//       return std::tuple{Part("W", &PlugInRcParts::w), Part("P2", &PlugInRcParts::p2), ...};
//     }
//   };
namespace parts_detail {

template <class Field>
inline constexpr bool kIsResponse = std::is_same_v<typename Field::Type, TransferFunction>;

// f(field of P<TransferFunction>, the same field of P<Complex>) for every field, in order.
template <template <class> class P, class F>
void ForEachFieldPair(F&& f) {
  const auto tf_fields = P<TransferFunction>::Fields();
  const auto response_fields = P<Complex>::Fields();
  constexpr std::size_t kCount = std::tuple_size_v<decltype(tf_fields)>;
  static_assert(kCount == std::tuple_size_v<decltype(response_fields)>);
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f(std::get<I>(tf_fields), std::get<I>(response_fields)), ...);
  }
  (std::make_index_sequence<kCount>{});
}

}  // namespace parts_detail

// A part's name, and whether it is a transfer function (else a scalar gain).
struct PartFieldInfo {
  std::string name;
  bool transfer_function = true;
};

template <template <class> class P>
std::vector<PartFieldInfo> PartFieldsOf() {
  std::vector<PartFieldInfo> out;
  parts_detail::ForEachFieldPair<P>([&](const auto& f, const auto&) {
    out.push_back({f.name, parts_detail::kIsResponse<std::decay_t<decltype(f)>>});
  });
  return out;
}

// P<Complex> with the scalar gains of `tf` and zero responses.
template <template <class> class P>
P<Complex> ScalarsOf(const P<TransferFunction>& tf) {
  P<Complex> out{};
  parts_detail::ForEachFieldPair<P>([&](const auto& s, const auto& d) {
    if constexpr (!parts_detail::kIsResponse<std::decay_t<decltype(s)>>)
      out.*d.member = tf.*s.member;
  });
  return out;
}

// Sets the response fields of `v` from `responses`, in field order.
template <template <class> class P>
void AssignResponses(P<Complex>& v, std::span<const Complex> responses) {
  std::size_t next = 0;
  parts_detail::ForEachFieldPair<P>([&](const auto& s, const auto& d) {
    if constexpr (parts_detail::kIsResponse<std::decay_t<decltype(s)>>)
      v.*d.member = responses[next++];
  });
}

// The parts of one design under its structure: the typed payload P<TransferFunction> and a
// named view of its transfer functions for code that only iterates (side conditions,
// reports).
class StructureParts {
 public:
  template <template <class> class P>
  StructureParts(std::string structure, P<TransferFunction> parts)
      : structure_(std::move(structure)) {
    auto typed = std::make_shared<const P<TransferFunction>>(std::move(parts));
    parts_detail::ForEachFieldPair<P>([&](const auto& f, const auto&) {
      if constexpr (parts_detail::kIsResponse<std::decay_t<decltype(f)>>)
        named_.emplace_back(f.name, (*typed).*f.member);
    });
    payload_ = std::move(typed);
  }
  const std::string& structure() const { return structure_; }
  // Every transfer-function field as (name, value), in the parts' field order.
  const std::vector<std::pair<std::string, TransferFunction>>& named() const { return named_; }
  // Throws std::invalid_argument if `name` is not a transfer-function field.
  const TransferFunction& Get(const std::string& name) const;
  // The typed parts; throws std::invalid_argument naming both structures if these parts are
  // not `structure`'s.
  template <template <class> class P>
  std::shared_ptr<const P<TransferFunction>> As(const std::string& structure) const {
    const auto* typed = std::any_cast<std::shared_ptr<const P<TransferFunction>>>(&payload_);
    if (structure != structure_ || !typed) RefuseOtherStructure(structure);
    return *typed;
  }

 private:
  [[noreturn]] void RefuseOtherStructure(const std::string& structure) const;
  std::string structure_;
  std::vector<std::pair<std::string, TransferFunction>> named_;
  std::any payload_;  // std::shared_ptr<const P<TransferFunction>>
};

// The responses of p.named() at omega (rad/sample), in order.
std::vector<Complex> PartResponsesAt(const StructureParts& p, double omega_rad_per_sample);

// The closed loop as causal SISO blocks; block 0 is the plant G, which the checks add.
// Input of block i: v_i = sum_j m(i, j) y_j + ext(i) r.
struct LoopWiring {
  std::vector<std::pair<std::string, TransferFunction>> blocks;  // blocks 1.. (after G)
  std::vector<std::tuple<int, int, double>> links;               // (to, from, gain)
  std::vector<std::pair<int, double>> ext;                       // (to, gain)
  // Modes at z = 1 the structure makes uncontrollable from r and from output disturbances.
  int hidden_modes_at_one = 0;
  // Appends a block (its lead, if any, must already be moved into a delay); returns its index.
  int Add(const std::string& name, const TransferFunction& tf);
};

// What a miss of a check means (verify/verdict.h ClassifyChecks).
enum class CheckRole {
  kRequired,    // a miss is a failure (exact tests, the blocks' and inner loop's stability)
  kSufficient,  // a small-gain condition: a miss proves nothing when the exact test passes
  kImplies,     // serves only to imply `serves` (paper 000's (3) and (4) imply (2))
};

// f(G, part responses) at one frequency: the responses of a StructureParts' named() in order.
using PartsFunction = std::function<Complex(Complex g, std::span<const Complex> part_responses)>;

// A small-gain condition |f(G, parts)| < 1. `bind` fixes one design's parts (their scalar
// gains) and returns f; the returned function keeps scratch state, one per thread.
struct SmallGainCondition {
  std::string name;
  std::function<PartsFunction(const StructureParts& parts)> bind;
  std::string what;
  CheckRole role = CheckRole::kSufficient;
  std::string serves{};  // kImplies: the condition this one serves to imply
};

// A small-gain condition on a structure's typed parts.
template <template <class> class P>
struct TypedCondition {
  std::string name;
  Complex (*f)(Complex g, const P<Complex>& v) = nullptr;
  std::string what;
  CheckRole role = CheckRole::kSufficient;
  std::string serves{};
};

// The condition on the parts of `structure`; its bind refuses another structure's parts.
template <template <class> class P>
SmallGainCondition EraseCondition(const std::string& structure, const TypedCondition<P>& c) {
  auto bind = [structure, f = c.f](const StructureParts& p) -> PartsFunction {
    const std::shared_ptr<const P<TransferFunction>> typed = p.As<P>(structure);
    const std::size_t responses = p.named().size();
    return [f, typed, responses, v = ScalarsOf<P>(*typed)](Complex g,
                                                           std::span<const Complex> r) mutable {
      if (r.size() != responses)
        throw std::invalid_argument("small-gain condition: " + std::to_string(r.size()) +
                                    " part responses for " + std::to_string(responses) + " parts");
      AssignResponses<P>(v, r);
      return f(g, v);
    };
  };
  return {c.name, std::move(bind), c.what, c.role, c.serves};
}

// A side condition a small-gain argument needs: the poles of a part (or of the feedback
// loop of a part with the plant) inside the unit circle.
struct SideCondition {
  enum class Kind {
    kPolesOfParts,   // max pole radius of the listed parts
    kFeedbackWithG,  // spectral radius of 1 + part G (needs a plant model)
    kPolesOfPlant,   // pole radius of G (needs a plant model)
  };
  std::string name;
  Kind kind;
  std::vector<std::string> parts;  // field names of transfer functions of the parts
  std::string what;
};

// The side conditions of a plug-in RC, C = I (1 - W + P2 W)/(1 - W) with parts W, P2, I:
// S = 1/(1 + I G) stable, the memory W stable (`w_poles_what` says what its poles are) and
// P2 stable.
std::vector<SideCondition> PlugInSideConditions(const std::string& w_poles_what);

// The base interconnections' names (their descriptors in variants/structure.cc).
inline constexpr const char* kFeedbackStructure = "feedback";
inline constexpr const char* kPlugInRcStructure = "plug-in-rc";
inline constexpr const char* kParallelRcStructure = "parallel-rc";
inline constexpr const char* kFig2RcStructure = "fig2-rc";

// The block sets a design of each structure realises (variants/design_blocks.h): the
// run-time objects, the C99 emitters and the parts read these fields; design.json names them.
// feedback: PID, and the inverse notch N if on.
struct FeedbackBlocks {
  TransferFunction pid;
  std::optional<TransferFunction> n;
  static constexpr const char* kKind = "feedback blocks";
  static constexpr auto Fields() {
    return std::array{RequiredBlock("PID", &FeedbackBlocks::pid),
                      OptionalBlock("N", &FeedbackBlocks::n)};
  }
};
// The plug-in structures (plug-in-rc, odd-harmonic-rc; high-order-plug-in-rc adds its
// weights, HighOrderRcBlocks): the memory's filter Q, the leads P1 (memory) and P2
// (output), the feedback D and the notch N if on.
struct PlugInRcBlocks {
  TransferFunction q, p1, p2, d;
  std::optional<TransferFunction> n;
  static constexpr const char* kKind = "plug-in blocks";
  static constexpr auto Fields() {
    return std::array{
        RequiredBlock("Q", &PlugInRcBlocks::q), RequiredBlock("P1", &PlugInRcBlocks::p1),
        RequiredBlock("P2", &PlugInRcBlocks::p2), RequiredBlock("D", &PlugInRcBlocks::d),
        OptionalBlock("N", &PlugInRcBlocks::n)};
  }
  // I = D N.
  TransferFunction I() const { return n ? Series(d, *n) : d; }
};
// parallel-rc: the memory's FIR H (the N-sample delay merged in), the feedback C and the RC
// gain K (design.json's gains.K).
struct ParallelRcBlocks {
  TransferFunction h, c;
  double k_gain = 0.0;
  static constexpr const char* kKind = "parallel-rc blocks";
  static constexpr auto Gains() { return std::array{BlockGain("K", &ParallelRcBlocks::k_gain)}; }
  static constexpr auto Fields() {
    return std::array{RequiredBlock("H", &ParallelRcBlocks::h),
                      RequiredBlock("C", &ParallelRcBlocks::c)};
  }
};
// fig2-rc: H1, H2, H3 of paper 000 Fig. 2.
struct Fig2RcBlocks {
  TransferFunction h1, h2, h3;
  static constexpr const char* kKind = "fig2-rc blocks";
  static constexpr auto Fields() {
    return std::array{RequiredBlock("H1", &Fig2RcBlocks::h1),
                      RequiredBlock("H2", &Fig2RcBlocks::h2),
                      RequiredBlock("H3", &Fig2RcBlocks::h3)};
  }
};

// feedback: C = PID N.
template <class T>
struct FeedbackParts {
  T c;
  static constexpr auto Fields() { return std::tuple{Part("C", &FeedbackParts::c)}; }
};

// plug-in-rc: W = Q P1 z^-N, P2, I = D N.
template <class T>
struct PlugInRcParts {
  T w, p2, i;
  static constexpr auto Fields() {
    return std::tuple{Part("W", &PlugInRcParts::w), Part("P2", &PlugInRcParts::p2),
                      Part("I", &PlugInRcParts::i)};
  }
};

// parallel-rc: H, Cfb (the C block), Cfb (1 - H) with their
// shared roots at z = 1 cancelled, and the gain K.
template <class T>
struct ParallelRcParts {
  T h, cfb, cfb_one_minus_h;
  double k_gain = 1.0;
  static constexpr auto Fields() {
    return std::tuple{Part("H", &ParallelRcParts::h), Part("Cfb", &ParallelRcParts::cfb),
                      Part("Cfb(1-H)", &ParallelRcParts::cfb_one_minus_h),
                      Part("K", &ParallelRcParts::k_gain)};
  }
};

// fig2-rc: H1, H2, H3.
template <class T>
struct Fig2RcParts {
  T h1, h2, h3;
  static constexpr auto Fields() {
    return std::tuple{Part("H1", &Fig2RcParts::h1), Part("H2", &Fig2RcParts::h2),
                      Part("H3", &Fig2RcParts::h3)};
  }
};

// plug-in-rc's parts, wiring and small-gain function, which the plug-in structures of other
// memories (odd-harmonic-rc) reuse. Throws std::invalid_argument for a design without
// plug-in blocks or a period.
PlugInRcParts<TransferFunction> PlugInRcPartsOf(const ControllerDesign& d);
// d's plug-in blocks; throws std::invalid_argument naming `who` if it has others.
const PlugInRcBlocks& PlugInBlocksOf(const ControllerDesign& d, const std::string& who);
// u = I (e + a), a = P2 W w, x = W w, w = e + x.
void WirePlugInRc(const ControllerDesign& d, const PlugInRcParts<TransferFunction>& p,
                  LoopWiring& w);
// C = I (1 - W + P2 W)/(1 - W).
TransferFunction PlugInRcLaw(const PlugInRcParts<TransferFunction>& p);
// W (1 - P2 I G S), S = 1/(1 + I G) (paper 002 eq. (4)).
Complex PlugInRcSmallGain(Complex g, const PlugInRcParts<Complex>& v);

struct StructureDescriptor {
  std::string name;
  std::string equation;  // C(z), as text
  // Every field of the structure's parts, in declaration order.
  std::vector<PartFieldInfo> part_fields;
  // Its block set's fields (design.json's "blocks"), and the reader of their named form
  // (throws std::invalid_argument for an unknown, repeated or missing block).
  std::vector<BlockFieldInfo> block_fields;
  std::vector<std::string> block_gains;  // the gains its block set holds (design.json's gains)
  DesignBlocks (*blocks_from_named)(const std::vector<NamedBlock>& named,
                                    const BlockGainValues& gains) = nullptr;
  // Throws std::invalid_argument for a design holding another structure's blocks.
  std::function<StructureParts(const ControllerDesign& d)> parts;
  // C(z) from the parts: the same decomposition the conditions and the loop use.
  std::function<TransferFunction(const StructureParts& p)> law;
  // The loop the exact checks build (G is block 0; the function wires blocks 1..).
  std::function<void(const ControllerDesign& d, const StructureParts& p, LoopWiring& w)> wire;
  std::vector<SmallGainCondition> conditions;
  std::vector<SideCondition> side_conditions;
  // The RC memory loop M of 1 - M(z), whose roots are the memory's poles; empty for a
  // structure without a memory (feedback).
  std::function<TransferFunction(const StructureParts& p)> memory;
  // A pure feedback loop: checked by its closed-loop spectral radius and margins.
  bool feedback_only = false;
  // The C99 export's step (variants/c_emit.h): the structure's declarations and the body of
  // <prefix>_step(r, y), the same realisation as its C++ run-time object.
  void (*emit_c)(const ControllerDesign& d, CStep& c) = nullptr;
  // What the exported step does with a rejected sample (its header comment).
  std::string c_fault_note;
};

// A structure written against its typed parts P and block set B; MakeStructure erases it.
template <template <class> class P, class B>
struct TypedStructure {
  std::string name;
  std::string equation;
  std::function<P<TransferFunction>(const ControllerDesign& d)> parts;
  std::function<TransferFunction(const P<TransferFunction>& p)> law;
  std::function<void(const ControllerDesign& d, const P<TransferFunction>& p, LoopWiring& w)> wire;
  std::vector<TypedCondition<P>> conditions;
  std::vector<SideCondition> side_conditions;
  std::function<TransferFunction(const P<TransferFunction>& p)> memory;  // empty: no memory
  bool feedback_only = false;
  void (*emit_c)(const ControllerDesign& d, CStep& c) = nullptr;
  std::string c_fault_note;
};

// Throws std::logic_error naming the structure if its field names repeat or a side
// condition names a part that is not one of its transfer-function fields.
void CheckPartNames(const StructureDescriptor& s);

// The descriptor of a typed structure: its functions refuse another structure's parts.
template <template <class> class P, class B>
StructureDescriptor MakeStructure(TypedStructure<P, B> t) {
  StructureDescriptor s;
  s.name = t.name;
  s.equation = std::move(t.equation);
  s.part_fields = PartFieldsOf<P>();
  s.block_fields = BlockFieldsOf<B>();
  s.block_gains = GainNamesOf<B>();
  s.blocks_from_named = &ReadBlocks<B>;
  s.parts = [name = t.name, f = std::move(t.parts)](const ControllerDesign& d) {
    return StructureParts(name, f(d));
  };
  s.law = [name = t.name, f = std::move(t.law)](const StructureParts& p) {
    return f(*p.As<P>(name));
  };
  s.wire = [name = t.name, f = std::move(t.wire)](const ControllerDesign& d,
                                                  const StructureParts& p,
                                                  LoopWiring& w) { f(d, *p.As<P>(name), w); };
  for (const TypedCondition<P>& c : t.conditions) s.conditions.push_back(EraseCondition(t.name, c));
  s.side_conditions = std::move(t.side_conditions);
  if (t.memory)
    s.memory = [name = t.name, f = std::move(t.memory)](const StructureParts& p) {
      return f(*p.As<P>(name));
    };
  s.feedback_only = t.feedback_only;
  s.emit_c = t.emit_c;
  s.c_fault_note = std::move(t.c_fault_note);
  CheckPartNames(s);
  return s;
}

// Multiplicity of the root z = 1 of a polynomial in z^-1 (exact sums, up to round-off).
int MultiplicityAtOne(const Poly& p);

const std::vector<StructureDescriptor>& Structures();
// Throws std::invalid_argument naming `name` and the registered structures.
const StructureDescriptor& FindStructure(const std::string& name);

}  // namespace rcbench
