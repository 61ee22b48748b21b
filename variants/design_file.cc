#include "variants/design_file.h"

#include <cmath>
#include <sstream>
#include <utility>

#include "core/filters.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/model_file.h"

namespace rcbench {
namespace {

using Json = nlohmann::ordered_json;

[[noreturn]] void Fail(const std::string& file, const std::string& field, const std::string& what) {
  throw InputError(file, 0, field, what);
}

const Json& Field(const Json& j, const std::string& key, const std::string& file,
                  const std::string& where) {
  const std::string path = where.empty() ? key : where + "." + key;
  if (!j.is_object()) Fail(file, where.empty() ? "(top level)" : where, "must be a JSON object");
  const auto it = j.find(key);
  if (it == j.end()) Fail(file, path, "is missing");
  return *it;
}

double Number(const Json& v, const std::string& file, const std::string& path) {
  if (!v.is_number()) Fail(file, path, "must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) Fail(file, path, "must be finite");
  return x;
}

Poly Coefficients(const Json& v, const std::string& file, const std::string& path) {
  if (!v.is_array() || v.empty()) Fail(file, path, "must be a non-empty array of numbers");
  Poly p;
  p.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    p.push_back(Number(v[i], file, path + "[" + std::to_string(i) + "]"));
  return p;
}

int Integer(const Json& v, const std::string& file, const std::string& path, long lo, long hi) {
  if (!v.is_number_integer()) Fail(file, path, "must be an integer");
  // An unsigned JSON integer above LONG_MAX would wrap in get<long>() (2^64 - 1 read as -1).
  if (v.is_number_unsigned() &&
      (hi < 0 || v.get<unsigned long>() > static_cast<unsigned long>(hi))) {
    std::ostringstream os;
    os << "must be in [" << lo << ", " << hi << "], got " << v.get<unsigned long>();
    Fail(file, path, os.str());
  }
  const long x = v.get<long>();
  if (x < lo || x > hi) {
    std::ostringstream os;
    os << "must be in [" << lo << ", " << hi << "], got " << x;
    Fail(file, path, os.str());
  }
  return static_cast<int>(x);
}

std::map<std::string, double> NumberMap(const Json& v, const std::string& file,
                                        const std::string& path) {
  if (!v.is_object()) Fail(file, path, "must be an object of numbers");
  std::map<std::string, double> m;
  for (auto it = v.begin(); it != v.end(); ++it)
    m[it.key()] = Number(it.value(), file, path + "." + it.key());
  return m;
}

}  // namespace

nlohmann::ordered_json DesignToJson(const ControllerDesign& d) {
  Json j;
  j["variant"] = d.variant;
  j["structure"] = d.structure;
  j["sample_period_s"] = d.sample_period_s;
  j["period_samples"] = d.period_samples;
  j["gains"] = Json::object();
  for (const auto& [k, v] : d.gains) j["gains"][k] = v;
  j["spec"] = Json::object();
  for (const auto& [k, v] : d.spec) j["spec"][k] = v;
  j["blocks"] = Json::object();
  for (const NamedBlock& b : d.blocks)
    j["blocks"][b.name] = Json{{"num", b.tf.num}, {"den", b.tf.den}, {"delay", b.tf.delay}};
  j["notes"] = d.notes;
  return j;
}

ControllerDesign DesignFromJson(const nlohmann::ordered_json& j, const std::string& file) {
  ControllerDesign d;
  const Json& variant = Field(j, "variant", file, "");
  if (!variant.is_string()) Fail(file, "variant", "must be a string");
  d.variant = variant.get<std::string>();
  bool known = false;
  for (const std::string& v : VariantNames()) known = known || v == d.variant;
  if (!known)
    Fail(file, "variant",
         "'" + d.variant +
             "' is not one of pid-notch, standard-rc, noncausal-fir-rc, zpetc-rc, fir-inverse-rc");
  const Json& structure = Field(j, "structure", file, "");
  if (!structure.is_string()) Fail(file, "structure", "must be a string");
  d.structure = structure.get<std::string>();
  d.sample_period_s = Number(Field(j, "sample_period_s", file, ""), file, "sample_period_s");
  if (!(d.sample_period_s > 0.0)) Fail(file, "sample_period_s", "must be > 0 s");
  d.period_samples =
      Integer(Field(j, "period_samples", file, ""), file, "period_samples", 0, kMaxPeriodSamples);
  d.gains = NumberMap(Field(j, "gains", file, ""), file, "gains");
  if (j.contains("spec")) d.spec = NumberMap(j["spec"], file, "spec");
  const Json& blocks = Field(j, "blocks", file, "");
  if (!blocks.is_object() || blocks.empty())
    Fail(file, "blocks", "must be a non-empty object of {num, den, delay}");
  for (auto it = blocks.begin(); it != blocks.end(); ++it) {
    const std::string where = "blocks." + it.key();
    NamedBlock b;
    b.name = it.key();
    b.tf.num = Coefficients(Field(it.value(), "num", file, where), file, where + ".num");
    b.tf.den = Coefficients(Field(it.value(), "den", file, where), file, where + ".den");
    b.tf.delay = Integer(Field(it.value(), "delay", file, where), file, where + ".delay",
                         -kMaxPeriodSamples, kMaxPeriodSamples);
    b.tf.sample_period_s = d.sample_period_s;
    if (b.tf.den[0] == 0.0) Fail(file, where + ".den[0]", "must be nonzero");
    CheckCoefficientScale(b.tf, file, where);
    // A block with a denominator runs as second-order sections (variants/block_runtime.h).
    if (b.tf.den.size() > 1)
      for (const auto& [part, poly] : {std::pair{"num", &b.tf.num}, std::pair{"den", &b.tf.den}}) {
        const std::size_t n = poly->size();
        if (n > kMaxSosOrder + 1)
          Fail(file, where + "." + part,
               "has " + std::to_string(n) +
                   " coefficients; a block with a denominator (den longer than 1) runs as "
                   "second-order sections and allows 1 to " +
                   std::to_string(kMaxSosOrder + 1) +
                   " (degree <= " + std::to_string(kMaxSosOrder) + ")");
      }
    d.blocks.push_back(std::move(b));
  }
  if (j.contains("notes")) {
    if (!j["notes"].is_array()) Fail(file, "notes", "must be an array of strings");
    for (const Json& n : j["notes"]) {
      if (!n.is_string()) Fail(file, "notes", "must be an array of strings");
      d.notes.push_back(n.get<std::string>());
    }
  }
  return d;
}

ControllerDesign ReadDesignFile(const std::string& path, const std::string& expected_variant) {
  const std::string text = ReadFile(path);
  Json j;
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    Fail(path, "(json)", std::string("is not valid JSON: ") + e.what());
  }
  ControllerDesign d = DesignFromJson(j, path);
  if (!expected_variant.empty() && d.variant != expected_variant)
    Fail(path, "variant", "expected '" + expected_variant + "', got '" + d.variant + "'");
  try {
    MakeController(d);  // checks structure and blocks against the variant
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    Fail(path, "blocks", std::string("do not form a valid ") + d.variant + " design: " + e.what());
  }
  return d;
}

void WriteDesignFile(const std::string& path, const ControllerDesign& d) {
  WriteFileAtomic(path, DesignToJson(d).dump(2) + "\n");
}

}  // namespace rcbench
