// Hand-written designs for the verify tests (the checks on loops whose answer is known).
//   const ControllerDesign d = testing::HandFeedback("gain", TransferFunction::Gain(1.2, ts));
#pragma once

#include <string>
#include <vector>

#include "core/transfer_function.h"
#include "variants/controller.h"
#include "variants/structure.h"

namespace rcbench::testing {

// The typed block set of `structure` from named blocks and its gains (its design.json
// reader).
inline DesignBlocks BlocksOf(const std::string& structure, const std::vector<NamedBlock>& named,
                             const BlockGainValues& gains = {}) {
  return FindStructure(structure).blocks_from_named(named, gains);
}

// A feedback design u = C e, C its one block (PID), at C's sample period.
inline ControllerDesign HandFeedback(const std::string& variant, const TransferFunction& c) {
  ControllerDesign d;
  d.variant = variant;
  d.structure = "feedback";
  d.sample_period_s = c.sample_period_s;
  d.blocks = FeedbackBlocks{c, std::nullopt};
  return d;
}

}  // namespace rcbench::testing
