#include "io/model_file.h"

#include <cmath>
#include <cstdio>
#include <utility>

#include "io/atomic_file.h"
#include "io/input_error.h"

namespace rcbench {
namespace {

std::string Path(const std::string& where, const std::string& key) {
  return where.empty() ? key : where + "." + key;
}

constexpr size_t kMaxCoefficients = 1 << 22;  // 4 M: far above any design (N <= 1e5)

std::string Range(double lo, double hi, double v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "must be in [%.9g, %.9g], got %.9g", lo, hi, v);
  return buf;
}

// 1-based line and column of a byte offset, for parse errors.
std::pair<int, int> LineColumn(const std::string& text, size_t byte) {
  int line = 1, col = 1;
  for (size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

Poly CoefficientArray(const nlohmann::json& j, const std::string& key, const std::string& file,
                      const std::string& where) {
  if (!j.contains(key)) throw InputError(file, 0, Path(where, key), "missing");
  const auto& a = j.at(key);
  if (!a.is_array() || a.empty())
    throw InputError(file, 0, Path(where, key), "must be a non-empty array of numbers");
  if (a.size() > kMaxCoefficients)
    throw InputError(file, 0, Path(where, key),
                     "has " + std::to_string(a.size()) + " coefficients, at most " +
                         std::to_string(kMaxCoefficients) + " allowed");
  Poly p;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number())
      throw InputError(file, 0, Path(where, key) + "[" + std::to_string(i) + "]",
                       "must be a number");
    const double v = a[i].get<double>();
    if (!std::isfinite(v))
      throw InputError(file, 0, Path(where, key) + "[" + std::to_string(i) + "]", "must be finite");
    p.push_back(v);
  }
  return p;
}

}  // namespace

nlohmann::json ParseJson(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based and points just past the offending character.
    const auto [line, col] = LineColumn(text, e.byte > 0 ? e.byte - 1 : 0);
    throw InputError(file, line, "",
                     "malformed JSON at column " + std::to_string(col) + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    // e.g. out_of_range 406 for a number such as 1e999 that overflows a double.
    throw InputError(file, 0, "", std::string("unreadable JSON: ") + e.what());
  }
}

double JsonNumber(const nlohmann::json& j, const std::string& key, const std::string& file,
                  const std::string& where, double lo, double hi) {
  if (!j.is_object() || !j.contains(key)) throw InputError(file, 0, Path(where, key), "missing");
  if (!j.at(key).is_number()) throw InputError(file, 0, Path(where, key), "must be a number");
  const double v = j.at(key).get<double>();
  if (!std::isfinite(v) || v < lo || v > hi)
    throw InputError(file, 0, Path(where, key), Range(lo, hi, v));
  return v;
}

nlohmann::json ModelToJson(const TransferFunction& g) {
  return {
      {"sample_period_s", g.sample_period_s}, {"num", g.num}, {"den", g.den}, {"delay", g.delay}};
}

void CheckCoefficientScale(const TransferFunction& g, const std::string& file,
                           const std::string& where) {
  bool in_den = false;
  const int k = CoefficientAboveScale(g, &in_den);
  if (k < 0) return;
  const double v = (in_den ? g.den : g.num)[k];
  char buf[160];
  std::snprintf(buf, sizeof buf, "= %.9g is %.3g x |den[0]|, allowed at most %.0e x |den[0]|", v,
                std::abs(v / g.den[0]), kMaxCoefficientRatio);
  throw InputError(file, 0, Path(where, in_den ? "den" : "num") + "[" + std::to_string(k) + "]",
                   buf);
}

TransferFunction ModelFromJson(const nlohmann::json& j, const std::string& file,
                               const std::string& where) {
  if (!j.is_object()) throw InputError(file, 0, where, "must be a JSON object");
  TransferFunction g;
  if (j.contains("sample_period_s") || where.empty())
    g.sample_period_s = JsonNumber(j, "sample_period_s", file, where, 1e-12, 1e6);
  g.num = CoefficientArray(j, "num", file, where);
  g.den = CoefficientArray(j, "den", file, where);
  if (g.den[0] == 0.0) throw InputError(file, 0, Path(where, "den") + "[0]", "must be non-zero");
  CheckCoefficientScale(g, file, where);
  if (j.contains("delay")) {
    const auto& d = j.at("delay");
    if (!d.is_number_integer())
      throw InputError(file, 0, Path(where, "delay"), "must be an integer number of samples");
    constexpr long long kMaxDelay = 1000000;
    const bool in_range = d.is_number_unsigned() ? d.get<unsigned long long>() <= kMaxDelay
                                                 : (d.get<long long>() >= -kMaxDelay &&
                                                    d.get<long long>() <= kMaxDelay);
    if (!in_range)
      throw InputError(file, 0, Path(where, "delay"),
                       "must be in [-1000000, 1000000], got " + d.dump());
    g.delay = static_cast<int>(d.get<long long>());
  }
  return g;
}

TransferFunction ReadModelFile(const std::string& path) {
  return ModelFromJson(ParseJson(ReadFile(path), path), path);
}

void WriteModelFile(const std::string& path, const TransferFunction& g) {
  WriteFileAtomic(path, ModelToJson(g).dump(2) + "\n");
}

}  // namespace rcbench
