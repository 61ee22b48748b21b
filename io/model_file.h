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
// Throws InputError naming the field for a key other than the four ModelToJson writes, a
// missing or non-numeric field (sample_period_s may be absent only with a `where`), a
// non-finite or empty coefficient array, den[0] == 0, or a missing delay or one that is
// not an integer in [-1e6, 1e6]. Also refuses a coefficient above kMaxCoefficientRatio
// times |den[0]| (CheckCoefficientScale).
TransferFunction ModelFromJson(const nlohmann::json& j, const std::string& file,
                               const std::string& where = "");

// Throws InputError naming `file` and `where`.num[i] / .den[i] for a coefficient above
// kMaxCoefficientRatio x |den[0]| (core/transfer_function.h).
void CheckCoefficientScale(const TransferFunction& g, const std::string& file,
                           const std::string& where);
TransferFunction ReadModelFile(const std::string& path);
void WriteModelFile(const std::string& path, const TransferFunction& g);

// Helpers for JSON fields with named errors.
double JsonNumber(const nlohmann::json& j, const std::string& key, const std::string& file,
                  const std::string& where, double lo, double hi);
// Throws InputError with the line and column of the first syntax error, and with the JSON
// path and line of a key repeated within one object (nlohmann would keep the last value
// silently).
nlohmann::json ParseJson(const std::string& text, const std::string& file);
// The same for an ordered_json (design.json keeps its blocks in file order).
nlohmann::ordered_json ParseOrderedJson(const std::string& text, const std::string& file);

}  // namespace rcbench
