// Fuzzes the CSV reader: any input either throws InputError naming the file, or yields a
// table of finite numbers in equal-length columns that survives a write/read round trip.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz/fuzz_check.h"
#include "io/csv.h"
#include "io/input_error.h"

namespace {
void Check(bool ok, const char* what) { rcbench::FuzzCheck("csv", ok, what); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rcbench::CsvTable t;
  try {
    t = rcbench::ParseCsv(text, "fuzz.csv", {});
  } catch (const rcbench::InputError& e) {
    Check(e.file() == "fuzz.csv", "error names the file");
    Check(e.line() >= 0, "line is not negative");
    return 0;
  }
  Check(!t.header.empty() && t.columns.size() == t.header.size(), "one column per name");
  for (const auto& c : t.columns) {
    Check(c.size() == t.rows() && t.rows() > 0, "equal, non-zero column lengths");
    for (double v : c) Check(std::isfinite(v), "all values finite");
  }
  for (const auto& [key, value] : t.metadata) {
    try {
      (void)rcbench::MetadataNumber(t, key, -1e300, 1e300);
    } catch (const rcbench::InputError& e) {
      Check(e.field() == key, "metadata error names its key");
    }
  }
  const std::string again = rcbench::FormatCsv(t.header, t.columns);
  const rcbench::CsvTable u = rcbench::ParseCsv(again, "again.csv", t.header);
  Check(u.header == t.header && u.columns == t.columns, "write/read round trip is exact");
  return 0;
}
