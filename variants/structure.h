// The structure registry: one descriptor per interconnection of a design's blocks
// (variants/controller.h lists the equations), registered once in variants/structure.cc.
// It holds in one place what the law C(z), the checks' loop, the small-gain conditions and
// the RC memory loop need; verify/ and reports/ iterate over it, and an unknown structure
// is an error everywhere.
//   const StructureDescriptor& s = FindStructure(design.structure);
//   StructureParts p = s.parts(design);   TransferFunction c = s.law(design);
#pragma once

#include <complex>
#include <functional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "core/transfer_function.h"
#include "variants/controller.h"

namespace rcbench {

struct CStep;  // variants/c_emit.h

// The parts of a design that the structure equations use, each one transfer function.
struct StructureParts {
  std::string structure;
  std::vector<std::string> names;
  std::vector<TransferFunction> tfs;
  double k = 1.0;                                              // parallel-rc's gain K
  const TransferFunction& Get(const std::string& name) const;  // throws if absent
};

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

// A small-gain condition |f(G, parts)| < 1: v[0] = G, v[1..] = the parts in StructureParts
// order, k = StructureParts::k.
struct SmallGainCondition {
  std::string name;
  std::function<std::complex<double>(const std::vector<std::complex<double>>& v, double k)> f;
  std::string what;
  CheckRole role = CheckRole::kSufficient;
  std::string serves{};  // kImplies: the condition this one serves to imply
};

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
  std::vector<std::string> parts;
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

struct StructureDescriptor {
  std::string name;
  std::string equation;  // C(z), as text
  TransferFunction (*law)(const ControllerDesign& d) = nullptr;
  // Throws std::invalid_argument for a missing block.
  StructureParts (*parts)(const ControllerDesign& d) = nullptr;
  // The loop the exact checks build (G is block 0; the function wires blocks 1..).
  void (*wire)(const ControllerDesign& d, const StructureParts& p, LoopWiring& w) = nullptr;
  std::vector<SmallGainCondition> conditions;
  std::vector<SideCondition> side_conditions;
  // The RC memory loop M of 1 - M(z), whose roots are the memory's poles; null for a
  // structure without a memory (feedback).
  TransferFunction (*memory)(const StructureParts& p) = nullptr;
  // A pure feedback loop: checked by its closed-loop spectral radius and margins.
  bool feedback_only = false;
  // The C99 export's step (variants/c_emit.h): the structure's declarations and the body of
  // <prefix>_step(r, y), the same realisation as its C++ run-time object.
  void (*emit_c)(const ControllerDesign& d, CStep& c) = nullptr;
  // What the exported step does with a rejected sample (its header comment).
  std::string c_fault_note;
};

// Multiplicity of the root z = 1 of a polynomial in z^-1 (exact sums, up to round-off).
int MultiplicityAtOne(const Poly& p);

const std::vector<StructureDescriptor>& Structures();
// Throws std::invalid_argument naming `name` and the registered structures.
const StructureDescriptor& FindStructure(const std::string& name);

}  // namespace rcbench
