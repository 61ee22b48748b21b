#include "variants/design_file.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "core/filters.h"
#include "core/format.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/model_file.h"
#include "variants/design_schema.h"
#include "variants/fir_design.h"
#include "variants/pid_notch.h"
#include "variants/registry.h"
#include "variants/structure.h"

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

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

bool Has(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// Rejects a key of object `j` (at `where`) that is not in `allowed`: a misspelt key is an
// error, not a silently ignored value.
void CheckKeys(const Json& j, const std::string& file, const std::string& where,
               const std::vector<std::string>& allowed) {
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!Has(allowed, it.key()))
      Fail(file, where.empty() ? it.key() : where + "." + it.key(),
           "unknown key (allowed: " + Join(allowed) + ")");
}

// "schema_version", if present, is a version this reader knows (kDesignSchemaVersion).
void CheckSchemaVersion(const Json& j, const std::string& file) {
  if (!j.contains("schema_version")) return;  // read as version 1
  std::string known;
  for (const char* line : kDesignSchemaChanges)
    known += std::string(known.empty() ? "" : "; ") + line;
  const std::string allowed = "this rcbench reads design.json versions 1 to " +
                              std::to_string(kDesignSchemaVersion) + " (" + known + ")";
  const Json& v = j["schema_version"];
  if (!v.is_number_integer()) Fail(file, "schema_version", "must be an integer; " + allowed);
  const bool above = v.is_number_unsigned()
                         ? v.get<unsigned long>() > static_cast<unsigned long>(kDesignSchemaVersion)
                         : v.get<long>() > kDesignSchemaVersion;
  if (above)
    Fail(file, "schema_version", "is " + v.dump() + ", a file of a newer rcbench; " + allowed);
  if (v.get<long>() < 1) Fail(file, "schema_version", "is " + v.dump() + "; " + allowed);
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// Each spec value in its record field's range, and so each gain that restates one (the
// record reads a value from either key).
void CheckSpecRanges(const ControllerDesign& d, const DesignFileValues& gains,
                     const DesignFileValues& spec, const SpecSchema& schema,
                     const std::string& file) {
  const double nyquist = 0.5 / d.sample_period_s;
  const auto bound = [](double x) { return FormatForMessage(x); };
  for (const SpecFieldInfo& f : schema.fields) {
    const SpecRange& r = f.range;
    for (const auto& [section, values, key] :
         {std::tuple{"spec.", &spec, r.key}, std::tuple{"gains.", &gains, f.gain}}) {
      if (!key) continue;
      const auto it = values->find(key);
      if (it == values->end()) continue;
      const double v = it->second, hi = r.nyquist ? nyquist : r.hi;
      const bool ok = (r.lo_open ? v > r.lo : v >= r.lo) && (r.hi_open ? v < hi : v <= hi) &&
                      (!r.whole || v == std::floor(v));
      if (ok) continue;
      const std::string range =
          std::string(r.whole ? "a whole number in " : "") + (r.lo_open ? "(" : "[") + bound(r.lo) +
          ", " + (hi == kInf ? std::string("inf") : bound(hi)) + (r.hi_open ? ")" : "]") + r.unit;
      Fail(file, std::string(section) + key,
           "= " + bound(v) + ", allowed " + range +
               (r.nyquist
                    ? " (below Nyquist at sample_period_s = " + bound(d.sample_period_s) + " s)"
                    : std::string()) +
               ", the range of " + r.by + ": no design has another value");
    }
  }
}

// Gains and spec values that restate a block's coefficient (Ki against block D's integral
// term) must agree with it to within this fraction of the block's coefficient scale
// (sum |num| / |den[0]|). The design functions compute each coefficient from the gain in a
// few roundings and the reader recovers the term by a sum of at most three, so files the
// project writes (doubles round-trip exact) agree to ~1e-15; 1e-9 also accepts numbers
// written by hand or by another tool to 10 significant digits, and refuses a gain that
// moves the block's coefficients by more than a part in a billion (for Ki alone in D or C
// that is Ki itself to 1e-9). The absolute slack covers coefficients in the subnormal
// range, where a product rounds to a multiple of 4.9e-324 rather than to a relative eps.
constexpr double kGainRelTol = 1e-9;
constexpr double kSubnormalSlack = 8 * std::numeric_limits<double>::denorm_min();

// The PID terms of a block of DesignPid's form and its coefficient scale; false (not
// checkable here: the controller refuses such a block itself, or does not need the form)
// otherwise.
bool PidTermsIfForm(const TransferFunction& b, PidTerms* t, double* scale) {
  try {
    *t = PidTermsOf(b);
  } catch (const std::invalid_argument&) {
    return false;
  }
  *scale = 0.0;
  for (double c : b.num) *scale += std::abs(c / b.den[0]);
  return std::isfinite(*scale);
}

// Index of the first nonzero coefficient, or -1.
long FirstNonzero(const Poly& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p[i] != 0.0) return static_cast<long>(i);
  return -1;
}

// The gains keys of the actuator limits (ControllerDesign::limits inside the library).
constexpr const char* kUMinKey = "u_min_v";
constexpr const char* kUMaxKey = "u_max_v";

// The file's gains and spec numbers as typed members of `d` (their ranges are checked
// already): the limits out of gains, the spec record from spec and the restating gains.
void ToTyped(const DesignFileValues& gains, const DesignFileValues& spec, const SpecSchema& schema,
             ControllerDesign& d) {
  if (const auto it = gains.find(kUMinKey); it != gains.end()) d.limits.u_min_v = it->second;
  if (const auto it = gains.find(kUMaxKey); it != gains.end()) d.limits.u_max_v = it->second;
  d.spec = schema.read(spec, gains, {d.sample_period_s, d.limits.u_min_v, d.limits.u_max_v});
}

// The checks of a design against its variant that need no design computation: the key
// sets, and every gain, spec value and the period that restates a block exactly (a lag, a
// tap count) or through a PID term (kGainRelTol). Shapes (cut-offs, windows, notch
// frequencies, ZPETC factors, the ETFE behind an FIR inverse) are not re-derived: they
// depend on the design code's version and on data that is not in the file. `d` holds the
// file's structure, rate, period and blocks; `gains` and `spec` are the file's numbers,
// which this stores in d once they pass the ranges.
void CheckAgainstVariant(ControllerDesign& d, const std::vector<NamedBlock>& blocks,
                         const DesignFileValues& gains, const DesignFileValues& spec,
                         const std::string& file) {
  const VariantDescriptor& variant = FindVariant(d.variant);
  const SpecSchema& schema = variant.spec;
  if (d.structure != variant.structure)
    Fail(file, "structure",
         "is '" + d.structure + "', but a " + d.variant + " design has structure '" +
             variant.structure + "'");
  const StructureDescriptor& structure = FindStructure(variant.structure);
  // The structure's reader refuses a block that is not its set's, a missing one and a
  // missing or disallowed gain of the set, naming the field.
  try {
    d.blocks = structure.blocks_from_named(blocks, gains);
  } catch (const BlockSetError& e) {
    Fail(file, e.field(),
         std::string(e.what()) + " (a " + d.variant + " design, structure " + structure.name + ")");
  }
  std::vector<std::string> allowed_gains = schema.GainKeys();
  allowed_gains.push_back(kUMinKey);
  allowed_gains.push_back(kUMaxKey);
  allowed_gains.insert(allowed_gains.end(), structure.block_gains.begin(),
                       structure.block_gains.end());
  const std::vector<std::string> allowed_spec = schema.SpecKeys();
  for (const auto& [section, map, allowed] :
       {std::tuple{"gains", &gains, &std::as_const(allowed_gains)},
        std::tuple{"spec", &spec, &allowed_spec}})
    for (const auto& [k, v] : *map)
      if (!Has(*allowed, k))
        Fail(file, std::string(section) + "." + k,
             std::string("unknown key for variant '") + d.variant +
                 "' (allowed: " + Join(*allowed) + ")");
  CheckSpecRanges(d, gains, spec, schema, file);
  const auto lo = gains.find(kUMinKey), hi = gains.find(kUMaxKey);
  if (lo != gains.end() && hi != gains.end() && !(lo->second < hi->second))
    Fail(file, std::string("gains.") + kUMaxKey,
         "= " + FormatForMessage(hi->second) + ", allowed above gains." + kUMinKey + " = " +
             FormatForMessage(lo->second));
  ToTyped(gains, spec, schema, d);
  if (variant.check_file) variant.check_file(DesignFileCheck(d, gains, spec, file));
}

}  // namespace

void DesignFileCheck::Fail(const std::string& field, const std::string& what) const {
  throw InputError(file_, 0, field, what);
}

const double* DesignFileCheck::Find(const std::string& section, const std::string& key) const {
  const DesignFileValues& m = section == "gains" ? gains_ : spec_;
  const auto it = m.find(key);
  return it == m.end() ? nullptr : &it->second;
}

void DesignFileCheck::Exact(const std::string& section, const std::string& key, long long expected,
                            const std::string& why) const {
  const double* v = Find(section, key);
  if (v && !(*v == static_cast<double>(expected)))
    Fail(section + "." + key, "= " + FormatForMessage(*v) + ", but " + why + ": it must be " +
                                  std::to_string(expected) +
                                  " (the controller runs the blocks; gains and spec restate them)");
}

void DesignFileCheck::Copy(const std::string& key, const std::string& gain) const {
  const double *s = Find("spec", key), *g = Find("gains", gain);
  if (!s || !g) return;
  if (std::abs(*s - *g) <= kGainRelTol * std::max(std::abs(*s), std::abs(*g))) return;
  Fail("spec." + key, "= " + FormatForMessage(*s) + ", but gains." + gain + " = " +
                          FormatForMessage(*g) +
                          ": the spec restates the gain the controller runs (allowed difference " +
                          FormatForMessage(kGainRelTol) + " relative)");
}

void DesignFileCheck::PidGains(const std::string& name, const std::string& kp_gain,
                               const std::string& kp_spec, const std::string& ki_gain,
                               const std::string& ki_spec, const std::string& kd_gain,
                               const std::string& kd_spec) const {
  PidTerms t;
  double scale = 0.0;
  if (!PidTermsIfForm(d_.Block(name), &t, &scale)) return;
  const double ts = d_.sample_period_s;
  // `section`.`key` = v states the block's term `term`, whose coefficient is to(v).
  auto term = [&](const std::string& section, const std::string& key, const std::string& what,
                  double coefficient, auto to, auto from) {
    if (key.empty()) return;
    const double* v = Find(section, key);
    if (!v) return;
    if (std::abs(to(*v) - coefficient) <= kGainRelTol * scale + kSubnormalSlack) return;
    Fail(section + "." + key, "= " + FormatForMessage(*v) + ", but block " + name + "'s " + what +
                                  " is " + FormatForMessage(from(coefficient)) +
                                  " (the controller runs the block; allowed difference " +
                                  FormatForMessage(kGainRelTol) + " of its coefficient scale " +
                                  FormatForMessage(scale) + ")");
  };
  const auto same = [](double x) { return x; };
  const auto times_ts = [ts](double x) { return x * ts; };
  const auto over_ts = [ts](double x) { return x / ts; };
  for (const auto& [section, key] : {std::pair{"gains", ki_gain}, std::pair{"spec", ki_spec}})
    term(section, key, "integral gain Ki (num(1)/den[0]/Ts)", t.ki_ts, times_ts, over_ts);
  for (const auto& [section, key] : {std::pair{"gains", kp_gain}, std::pair{"spec", kp_spec}})
    term(section, key, "proportional gain Kp", t.kp, same, same);
  for (const auto& [section, key] : {std::pair{"gains", kd_gain}, std::pair{"spec", kd_spec}})
    term(section, key, "derivative gain Kd", t.kd_over_ts, over_ts, times_ts);
}

void DesignFileCheck::WholeAtMost(const std::string& key, double hi,
                                  const std::string& what) const {
  const double* v = Find("spec", key);
  if (v && !(*v >= 0.0 && *v <= hi && *v == std::floor(*v)))
    Fail("spec." + key, "= " + FormatForMessage(*v) + ", allowed a whole number in [0, " +
                            FormatForMessage(hi) + "] (" + what + ")");
}

long DesignFileCheck::Fig2Memory() const {
  const TransferFunction &h1 = d_.Block("H1"), &h2 = d_.Block("H2");
  const long h2_lead = FirstNonzero(h2.num);
  const long taps = static_cast<long>(h1.num.size());
  const int n = d_.period_samples;
  // H2 = c z^-D (its leading zeros count); a zero H2, or an H1 or H2 with a denominator,
  // is the controller's to refuse (it names the block).
  const auto restated = [&] {
    Exact("spec", "period_samples", n, "period_samples = " + std::to_string(n));
    Exact("spec", "h1_taps", taps, "block H1 has " + std::to_string(taps) + " taps");
  };
  if (h2_lead < 0 || PolyTrim(h1.den).size() != 1 || PolyTrim(h2.den).size() != 1) {
    restated();
    return -1;
  }
  const long h2_delay = h2.delay + h2_lead;
  const long twice_memory = 2L * h1.delay + taps - 1 + 2L * h2_delay;
  if (twice_memory != 2L * n) {
    const std::string memory = std::to_string(twice_memory / 2) + (twice_memory % 2 ? ".5" : "");
    Fail("period_samples", "= " + std::to_string(n) + ", but blocks H1 (" + std::to_string(taps) +
                               " taps from lag " + std::to_string(h1.delay) +
                               ", linear phase) and H2 (delay " + std::to_string(h2_delay) +
                               ") make a memory H1 H2 of " + memory +
                               " samples: N is H1's centre lag plus H2's delay");
  }
  restated();
  return h2_delay;
}

std::map<std::string, double> GainEntries(const ControllerDesign& d) {
  std::map<std::string, double> m = d.spec.gains();
  for (const auto& [k, v] : d.blocks.gains()) m[k] = v;
  if (std::isfinite(d.limits.u_min_v)) m[kUMinKey] = d.limits.u_min_v;
  if (std::isfinite(d.limits.u_max_v)) m[kUMaxKey] = d.limits.u_max_v;
  return m;
}

std::map<std::string, double> SpecEntries(const ControllerDesign& d) {
  std::map<std::string, double> m;
  for (const SpecEntry& e : d.spec) m[e.key] = e.value;
  return m;
}

nlohmann::ordered_json DesignToJson(const ControllerDesign& d) {
  Json j;
  j["schema_version"] = kDesignSchemaVersion;
  j["variant"] = d.variant;
  j["structure"] = d.structure;
  j["sample_period_s"] = d.sample_period_s;
  j["period_samples"] = d.period_samples;
  j["gains"] = Json::object();
  for (const auto& [k, v] : GainEntries(d)) j["gains"][k] = v;
  j["spec"] = Json::object();
  for (const auto& [k, v] : SpecEntries(d)) j["spec"][k] = v;
  j["blocks"] = Json::object();
  for (const NamedBlock& b : d.blocks)
    j["blocks"][b.name] = Json{{"num", b.tf.num}, {"den", b.tf.den}, {"delay", b.tf.delay}};
  j["notes"] = d.notes;
  return j;
}

ControllerDesign DesignFromJson(const nlohmann::ordered_json& j, const std::string& file) {
  ControllerDesign d;
  if (!j.is_object()) Fail(file, "(top level)", "must be a JSON object");
  // The version first: a newer file's keys are unknown here.
  CheckSchemaVersion(j, file);
  CheckKeys(j, file, "",
            {"schema_version", "variant", "structure", "sample_period_s", "period_samples", "gains",
             "spec", "blocks", "notes"});
  const Json& variant = Field(j, "variant", file, "");
  if (!variant.is_string()) Fail(file, "variant", "must be a string");
  d.variant = variant.get<std::string>();
  bool known = false;
  for (const std::string& v : VariantNames()) known = known || v == d.variant;
  if (!known) Fail(file, "variant", "'" + d.variant + "' is not one of " + VariantNameList());
  const Json& structure = Field(j, "structure", file, "");
  if (!structure.is_string()) Fail(file, "structure", "must be a string");
  d.structure = structure.get<std::string>();
  d.sample_period_s = Number(Field(j, "sample_period_s", file, ""), file, "sample_period_s");
  if (!(d.sample_period_s > 0.0)) Fail(file, "sample_period_s", "must be > 0 s");
  d.period_samples =
      Integer(Field(j, "period_samples", file, ""), file, "period_samples", 0, kMaxPeriodSamples);
  const DesignFileValues gains = NumberMap(Field(j, "gains", file, ""), file, "gains");
  const DesignFileValues spec =
      j.contains("spec") ? NumberMap(j["spec"], file, "spec") : DesignFileValues{};
  const Json& blocks = Field(j, "blocks", file, "");
  if (!blocks.is_object() || blocks.empty())
    Fail(file, "blocks", "must be a non-empty object of {num, den, delay}");
  std::vector<NamedBlock> named;
  for (auto it = blocks.begin(); it != blocks.end(); ++it) {
    const std::string where = "blocks." + it.key();
    NamedBlock b;
    b.name = it.key();
    if (!it.value().is_object()) Fail(file, where, "must be an object {num, den, delay}");
    CheckKeys(it.value(), file, where, {"num", "den", "delay"});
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
    named.push_back(std::move(b));
  }
  if (j.contains("notes")) {
    if (!j["notes"].is_array()) Fail(file, "notes", "must be an array of strings");
    for (const Json& n : j["notes"]) {
      if (!n.is_string()) Fail(file, "notes", "must be an array of strings");
      d.notes.push_back(n.get<std::string>());
    }
  }
  CheckAgainstVariant(d, named, gains, spec, file);
  return d;
}

ControllerDesign ParseDesignJson(const std::string& text, const std::string& file) {
  return DesignFromJson(ParseOrderedJson(text, file), file);
}

ControllerDesign ReadDesignFile(const std::string& path, const std::string& expected_variant) {
  ControllerDesign d = ParseDesignJson(ReadFile(path, kMaxJsonInputBytes), path);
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
