// high-order-rc (Steinbuch, "Repetitive control for systems with uncertain period-time",
// Automatica 38(12), 2002): standard-rc's Q, leads and I with the high-order memory
// W = Q P1 sum_{i=1..m} w_i z^{-iN}, sum w_i = 1; structure "high-order-plug-in-rc":
// C = I (1 - W + P2 W)/(1 - W). Realised causally: a buffer of q = Q (e + m) read at the
// lags iN - m1 (the memory m = sum w_i q[n - iN + m1]) and iN - m1 - m2 (the P2 lead).
//   ControllerDesign d = DesignHighOrderRc({.weights = HighOrderWeights::kThirdOrder});
//   HighOrderRcController c(d);
#pragma once

#include <string>
#include <vector>

#include "variants/block_runtime.h"
#include "variants/controller.h"
#include "variants/standard_rc.h"
#include "variants/structure.h"

namespace rcbench {

// The paper's two memories: w = [2, -1] (second order) and [3, -3, 1] (third order).
enum class HighOrderWeights { kSecondOrder, kThirdOrder };
inline constexpr HighOrderWeights kDefaultHighOrderWeights = HighOrderWeights::kSecondOrder;

// The memory order m of a weight set (2 or 3) and its weights w_1..w_m (sum 1).
int HighOrderOf(HighOrderWeights w);
std::vector<double> HighOrderWeightsOf(HighOrderWeights w);
// The named choice of order m (spec "order"); throws std::invalid_argument outside {2, 3}.
HighOrderWeights HighOrderWeightsFromOrder(int order);

// high-order-plug-in-rc's block set: the plug-in blocks (Q, P1, P2, D, N) and the memory's
// named weight set, which design.json writes as gains w1..wm.
struct HighOrderRcBlocks : PlugInRcBlocks {
  HighOrderWeights weights = kDefaultHighOrderWeights;
  static constexpr const char* kKind = "high-order plug-in blocks";
  static constexpr auto Fields() {
    using B = HighOrderRcBlocks;
    return std::array{RequiredBlock<B>("Q", &B::q), RequiredBlock<B>("P1", &B::p1),
                      RequiredBlock<B>("P2", &B::p2), RequiredBlock<B>("D", &B::d),
                      OptionalBlock<B>("N", &B::n)};
  }
  static std::vector<std::string> GainNames() { return {"w1", "w2", "w3"}; }
  static void WriteGains(const HighOrderRcBlocks& b, BlockGainValues& out);
  // Throws BlockSetError (field gains.w1) unless w1..wm are one of the named sets exactly.
  static void ReadGains(HighOrderRcBlocks& b, const BlockGainValues& gains);
};

struct HighOrderRcSpec {
  StandardRcSpec base;  // Q, P1, P2, D, N and the limits, as standard-rc (m N <= 1e6)
  HighOrderWeights weights = kDefaultHighOrderWeights;
  // The design's spec record (variants/design_spec.h): standard-rc's values and "order".
  static constexpr const char* kKind = "high-order-rc spec";
  static const std::vector<SpecField<HighOrderRcSpec>>& SpecFields();
};

// HighOrderRcBlocks; gains "m1", "m2", "Ki" (+ limits); spec as standard-rc's plus "order"
// (m).
ControllerDesign DesignHighOrderRc(const HighOrderRcSpec& spec);

// The variant on a stage: standard-rc's design there (StandardRcPresetSpec) with Q's
// cut-off lowered by factors of 0.9, the leads following Q's delay, until the sharp
// small-gain condition holds on the stage's model; Q stays at or above fs/N while a searched
// P2 lead can make it hold there (docs/variants.md, high-order-rc).
ControllerDesign DesignHighOrderRcOnStage(const std::string& stage, HighOrderWeights weights);

// The roots' bound of the structure's sharp small-gain condition: the largest |mu| over the
// roots of mu^m - a sum_i w_i mu^{m-i} (mu = 1/delta, delta the roots of
// 1 - a sum_i w_i delta^i), for m = w.size() in [1, 3]. Below 1 at every frequency: 1 -
// a(w) sum_i w_i delta^i has no root with |delta| <= 1 (docs/variants.md, high-order-rc).
double HighOrderRootBound(std::complex<double> a, const std::vector<double>& w);

// The parts of "high-order-plug-in-rc": W = Q P1 sum_i w_i z^-iN, P2, I = D N, A = Q P1
// (the memory's gain without its delays) and the weights w_1..w_m.
template <class T>
struct HighOrderPlugInRcParts {
  T w, p2, i, a;
  std::vector<double> weights;
  static constexpr auto Fields() {
    return std::tuple{Part("W", &HighOrderPlugInRcParts::w),
                      Part("P2", &HighOrderPlugInRcParts::p2),
                      Part("I", &HighOrderPlugInRcParts::i), Part("A", &HighOrderPlugInRcParts::a),
                      Part("weights", &HighOrderPlugInRcParts::weights)};
  }
};

// The structure "high-order-plug-in-rc" (listed in variants/structure.cc).
StructureDescriptor HighOrderPlugInRc();

// Anti-windup as StandardRcController (while the command is clipped and e pushes further
// into the limit, no error enters the memory and D gets 0), except what circulates: while
// frozen, and on a fault, q = Q q[n - (N - m1)], the last period repeated through Q. The
// extrapolating memory sum w_i z^-iN is not stable on its own where Q P1 departs from 1
// (a double root at each harmonic splits), so it runs only while the loop is closed.
class HighOrderRcController final : public Controller {
 public:
  explicit HighOrderRcController(ControllerDesign d);
  void Reset() noexcept override;
  double Step(double reference, double measurement) noexcept override;
  const ControllerDesign& design() const noexcept override { return design_; }
  std::size_t state_bytes() const noexcept override;
  long fault_count() const noexcept override { return guard_.faults(); }

 private:
  static constexpr int kMaxOrder = 3;
  ControllerDesign design_;
  int order_;
  double w_[kMaxOrder];
  std::size_t memory_lag_[kMaxOrder], lead_lag_[kMaxOrder];  // i N - m1, i N - m1 - m2 (>= 1)
  BlockFilter q_, notch_, d_;
  MirroredWindow qbuf_;  // At(k) = q[n-1-k], k < m N - m1
  StepGuard guard_;
};

}  // namespace rcbench
