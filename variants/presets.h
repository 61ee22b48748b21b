// The papers' controller presets for all five variants.
//   ControllerDesign d = DesignFromPreset("noncausal-fir-rc", "paper-noncausal-fir");
// "paper-noncausal-fir" (paper 002, N = 500 at 10 kHz): pid-notch, standard-rc,
// noncausal-fir-rc. "paper-fir-inversion" (paper 000, N = 250 at 10 kHz): zpetc-rc,
// fir-inverse-rc (designed by variants/inverse_presets.h, variantsB).
#pragma once

#include <string>
#include <vector>

#include "variants/controller.h"
#include "variants/noncausal_fir_rc.h"
#include "variants/pid_notch.h"
#include "variants/standard_rc.h"

namespace rcbench {

// Throws std::invalid_argument naming the variant/preset and the allowed names.
ControllerDesign DesignFromPreset(const std::string& variant, const std::string& preset);
// Presets that exist for a variant.
std::vector<std::string> ControllerPresetNames(const std::string& variant);

// The specifications behind "paper-noncausal-fir" (physical specs; docs/variants.md).
PidNotchSpec PaperNoncausalFirPidNotchSpec();
StandardRcSpec PaperNoncausalFirStandardRcSpec();
NoncausalFirRcSpec PaperNoncausalFirNoncausalFirRcSpec();

}  // namespace rcbench
