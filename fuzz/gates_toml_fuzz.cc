// Fuzzes the gates reader (TOML, verify/gate.h ParseGates): any input either throws
// InputError naming the file, or yields gates that each have an id, a reason and a finite
// bound, min <= max, with no id twice.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

#include "fuzz/fuzz_check.h"
#include "io/input_error.h"
#include "verify/gate.h"

namespace {
void Check(bool ok, const char* what) { rcbench::FuzzCheck("gates", ok, what); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<rcbench::Gate> gates;
  try {
    gates = rcbench::ParseGates(text, "fuzz.toml");
  } catch (const rcbench::InputError& e) {
    Check(e.file() == "fuzz.toml", "error names the file");
    return 0;
  }
  std::set<std::string> ids;
  for (const rcbench::Gate& g : gates) {
    Check(!g.id.empty(), "a gate has an id");
    Check(!g.reason.empty(), "a gate has a reason");
    Check(g.min || g.max, "a gate has a bound");
    Check(!g.min || std::isfinite(*g.min), "min is finite");
    Check(!g.max || std::isfinite(*g.max), "max is finite");
    Check(!(g.min && g.max) || *g.min <= *g.max, "min <= max");
    Check(ids.insert(g.id).second, "ids are unique");
  }
  return 0;
}
