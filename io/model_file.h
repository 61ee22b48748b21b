// model.json: {"sample_period_s": Ts, "num": [...], "den": [...], "delay": d},
// coefficients ascending in z^-1 (the suite's one exchange format for an LTI model).
//   TransferFunction g = ReadModelFile("model.json");
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/transfer_function.h"

namespace rcbench {

nlohmann::json ModelToJson(const TransferFunction& g);
// `file` and `where` (a JSON path such as "blocks.H1") are used in error messages.
TransferFunction ModelFromJson(const nlohmann::json& j, const std::string& file,
                               const std::string& where = "");
TransferFunction ReadModelFile(const std::string& path);
void WriteModelFile(const std::string& path, const TransferFunction& g);

// Helpers for JSON fields with named errors.
double JsonNumber(const nlohmann::json& j, const std::string& key, const std::string& file,
                  const std::string& where, double lo, double hi);
nlohmann::json ParseJson(const std::string& text, const std::string& file);

}  // namespace rcbench
