// Fuzzes the model-file reader (JSON): any input either throws InputError naming the file,
// or yields a valid transfer function that survives a write/read round trip exactly.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz/fuzz_check.h"
#include "io/input_error.h"
#include "io/model_file.h"

namespace {
void Check(bool ok, const char* what) { rcbench::FuzzCheck("model", ok, what); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rcbench::TransferFunction g;
  try {
    g = rcbench::ModelFromJson(rcbench::ParseJson(text, "fuzz.json"), "fuzz.json");
  } catch (const rcbench::InputError& e) {
    Check(e.file() == "fuzz.json", "error names the file");
    return 0;
  }
  try {
    g.Validate();
  } catch (const std::invalid_argument&) {
    Check(false, "an accepted model validates");
  }
  const rcbench::TransferFunction h =
      rcbench::ModelFromJson(rcbench::ParseJson(rcbench::ModelToJson(g).dump(), "rt"), "rt");
  Check(h.num == g.num && h.den == g.den && h.delay == g.delay &&
            h.sample_period_s == g.sample_period_s,
        "round trip is exact");
  return 0;
}
