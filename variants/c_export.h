// C99 export of any controller design: a dependency-free header (only <math.h> for
// isfinite) with the coefficients and <prefix>_init(), <prefix>_step(r, y),
// <prefix>_reset(), generated from the blocks and the structure, including the NaN hold,
// the actuator limits and the same realisation as the C++ run-time objects.
//   std::string h = ExportC(design, {.prefix = "rc"});   // rc_init(); u = rc_step(r, y);
#pragma once

#include <string>

#include "variants/controller.h"

namespace rcbench {

struct CExportOptions {
  std::string prefix = "rc";  // C identifier prefix: [A-Za-z_][A-Za-z0-9_]*
};

// Throws std::invalid_argument for a bad prefix, an unknown structure or a design that
// MakeController() rejects.
std::string ExportC(const ControllerDesign& d, const CExportOptions& options = {});

}  // namespace rcbench
