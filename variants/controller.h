// The one controller interface and the common description of a design.
// Every variant is error-driven and LTI apart from fault handling and actuator limits:
// u = C(z) e, e = r - y. A design is its structure's typed set of LTI blocks (with a
// named view for design.json) plus the name of the interconnection ("structure") whose equation
// gives C(z); verification and reports compute every frequency response from the design alone,
// never from run-time state.
//   ControllerDesign d = DesignFromPreset(variant, stage);   // variants/presets.h
//   std::unique_ptr<Controller> c = MakeController(d);
//   double u = c->Step(r, y);
//
// Structures: the structure registry (variants/structure.h), each descriptor with its
// equation; docs/variants.md lists them.
//
// Discrete semantics: u[n] may depend on e[n] (controllers may have feedthrough; the
// plant has none), but every memory loop is strictly causal (no lag-0 tap).
// Optional actuator limits: ControllerDesign::limits (infinite = unlimited; design.json
// writes the finite ones as gains "u_min_v" / "u_max_v"); the command is clipped and each
// variant applies the anti-windup scheme written in docs/variants.md.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/transfer_function.h"
#include "variants/design_blocks.h"
#include "variants/design_spec.h"
#include "variants/fir_design.h"

namespace rcbench {

// The longest reference period N any design or design.json accepts: what `rcbench verify`
// finishes. Its grids are FFTs of 16x the longest block span (2N for noncausal-fir-rc),
// rounded up to a power of two, so time and memory grow as N log N: at N = 1e5 verify needs
// 320 MB for noncausal-fir-rc on a 2^22-point grid; N = 1e6 (2^25 points) took over 8.6x
// its time and 2.3 GB (docs/reliability.md). 2^17 = 131072 is the longest N whose
// grids stay at 2^22 points; it holds a 1 Hz scan at the hdd-pzt stage's 100.8 kHz
// (N = 100800).
inline constexpr int kMaxPeriodSamples = 131072;

struct ControllerDesign;

// The actuator's command range in volts; an infinite bound is no limit.
struct ActuatorLimits {
  double u_min_v = -std::numeric_limits<double>::infinity();
  double u_max_v = std::numeric_limits<double>::infinity();
  // Throws std::invalid_argument unless u_min_v < u_max_v (NaN fails; so does u_min_v = 5
  // with u_max_v = -inf, which dropping the infinite bound would have hidden).
  static ActuatorLimits Checked(double u_min_v, double u_max_v);
  // d.limits, checked (variants/block_runtime.cc).
  static ActuatorLimits FromDesign(const ControllerDesign& d);
  bool limited() const noexcept { return std::isfinite(u_min_v) || std::isfinite(u_max_v); }
  bool operator==(const ActuatorLimits&) const = default;
};

// Throws std::invalid_argument naming the variant, block and coefficient if a block holds a
// coefficient above kMaxCoefficientRatio x |den[0]| (core/transfer_function.h): every design
// function ends with it, so that an accepted design always reads back from design.json.
void CheckBlockScale(const ControllerDesign& d);

struct ControllerDesign {
  std::string variant;    // a name of the variant registry (variants/registry.h)
  std::string structure;  // a name of the structure registry (variants/structure.h)
  double sample_period_s = 1e-4;
  int period_samples = 0;  // N; 0 for pid-notch
  ActuatorLimits limits;   // unlimited by default
  // The variant's typed spec record it was designed from (variants/design_spec.h), with its
  // named view: design.json's spec object, and the gains that restate a block ("Ki", "m1").
  DesignSpec spec;
  // The structure's typed block set (variants/structure.h), with its named view.
  DesignBlocks blocks;
  std::vector<std::string> notes;  // interpretations and diagnostics of the design

  // The named view, for the design.json boundary and reports; throws if absent.
  const TransferFunction& Block(const std::string& name) const;
  bool HasBlock(const std::string& name) const;
};

// C(z) of the structure equation, as one (possibly long) transfer function. Exact common
// roots at z = 1 are cancelled (parallel-rc: C's integrator and the RC's DC mode are two
// integrators in parallel; docs/variants.md).
// Throws std::invalid_argument for an unknown structure or a missing block.
TransferFunction ControllerLaw(const ControllerDesign& d);

class Controller {
 public:
  virtual ~Controller() = default;
  // Clears state only; the design is immutable.
  virtual void Reset() noexcept = 0;
  // u[n] from r[n] and y[n]. noexcept, allocation-free, O(taps). A non-finite
  // measurement or reference, or one beyond kSignalLimitUm (variants/block_runtime.h), is
  // rejected: the last good command is held, the fault counter rises and no error enters
  // any memory.
  virtual double Step(double reference, double measurement) noexcept = 0;
  virtual const ControllerDesign& design() const noexcept = 0;
  // Bytes of run-time state (delay lines, filter states).
  virtual std::size_t state_bytes() const noexcept = 0;
  virtual long fault_count() const noexcept = 0;
};

// Arithmetic of the long FIR memories (fig2-rc: H1 and H3's numerator; parallel-rc: H).
// kFloat stores taps and samples as float and sums in float (16 lanes per AVX-512 load,
// core/float_fir.h); the IIR parts and every scalar stay double. pid-notch and
// standard-rc have no FIR memory and run in double either way. The tracking-error cost
// of kFloat is measured in verify/float_path_test.cc (docs/performance.md).
enum class FirPrecision { kDouble, kFloat };

// Builds the run-time controller of any variant from its design (the variant registry,
// variants/registry.h).
// Throws std::invalid_argument for an unknown variant or a design whose structure or
// blocks do not fit its variant.
std::unique_ptr<Controller> MakeController(const ControllerDesign& d,
                                           FirPrecision precision = FirPrecision::kDouble);

// The registered variants' names, in the order of the papers' comparison.
std::vector<std::string> VariantNames();

}  // namespace rcbench
