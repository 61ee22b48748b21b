// Hand-written designs for the verify tests (the checks on loops whose answer is known).
//   const ControllerDesign d = testing::HandFeedback("gain", "C", TransferFunction::Gain(1.2, ts));
#pragma once

#include <string>

#include "core/transfer_function.h"
#include "variants/controller.h"

namespace rcbench::testing {

// A feedback design u = C e, C its one block, at C's sample period.
inline ControllerDesign HandFeedback(const std::string& variant, const std::string& block,
                                     const TransferFunction& c) {
  ControllerDesign d;
  d.variant = variant;
  d.structure = "feedback";
  d.sample_period_s = c.sample_period_s;
  d.blocks.push_back({block, c});
  return d;
}

}  // namespace rcbench::testing
