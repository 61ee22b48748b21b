// Fuzzes the results.json reader (verify/gate.h ResultsFromJson, what `rcbench gate`
// reads): any input either throws InputError naming the file, or yields a results set that
// ResultsToJson writes back into a file read as the same ids, values and notes.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz/fuzz_check.h"
#include "io/input_error.h"
#include "io/model_file.h"
#include "verify/gate.h"

namespace {
void Check(bool ok, const char* what) { rcbench::FuzzCheck("results", ok, what); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rcbench::ResultSet r;
  try {
    r = rcbench::ResultsFromJson(rcbench::ParseJson(text, "fuzz.json"), "fuzz.json");
  } catch (const rcbench::InputError& e) {
    Check(e.file() == "fuzz.json", "error names the file");
    return 0;
  }
  rcbench::ResultSet again;
  try {
    again = rcbench::ResultsFromJson(
        rcbench::ParseJson(rcbench::ResultsToJson(r).dump(1), "rt.json"), "rt.json");
  } catch (const rcbench::InputError&) {
    Check(false, "what the writer writes reads back");
  }
  Check(again.results.size() == r.results.size(), "round trip keeps the entries");
  for (size_t i = 0; i < r.results.size(); ++i) {
    Check(again.results[i].id == r.results[i].id, "round trip keeps each id");
    Check(rcbench::SameDouble(again.results[i].value, r.results[i].value),
          "round trip keeps each value");
    Check(again.results[i].note == r.results[i].note, "round trip keeps each note");
  }
  return 0;
}
