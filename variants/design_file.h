// design.json: one controller design as a file.
//   {"variant": "standard-rc", "structure": "plug-in-rc", "sample_period_s": 1e-4,
//    "period_samples": 500, "gains": {"m1": 4, ...}, "spec": {...}, "notes": [...],
//    "blocks": {"Q": {"num": [...], "den": [...], "delay": 0}, "P1": {..., "delay": -4}}}
// Blocks keep their order (ordered_json). Coefficients ascend in z^-1; doubles are written
// round-trip exact, so reading a file back gives the identical controller.
//   WriteDesignFile("design.json", d);   ControllerDesign e = ReadDesignFile("design.json");
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "variants/controller.h"

namespace rcbench {

nlohmann::ordered_json DesignToJson(const ControllerDesign& d);
// Throws InputError naming `file` and the field (e.g. "blocks.Q.den").
ControllerDesign DesignFromJson(const nlohmann::ordered_json& j, const std::string& file);

// expected_variant non-empty: a design of another variant is rejected (InputError, field
// "variant"). The variant's blocks and structure are checked by building its controller.
ControllerDesign ReadDesignFile(const std::string& path, const std::string& expected_variant = "");
void WriteDesignFile(const std::string& path, const ControllerDesign& d);  // atomic

}  // namespace rcbench
