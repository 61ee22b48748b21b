// Fuzzes the report scenario reader (TOML): any input either throws InputError naming the
// file, or yields a configuration that passes ValidateReportConfig.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "io/input_error.h"
#include "reports/config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rcbench::ReportConfig c;
  try {
    c = rcbench::ParseReportConfig(text, "fuzz.toml");
  } catch (const rcbench::InputError& e) {
    if (e.file() != "fuzz.toml") {
      std::fprintf(stderr, "config error does not name the file: %s\n", e.what());
      std::abort();
    }
    return 0;
  }
  try {
    rcbench::ValidateReportConfig(c);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "accepted config fails validation: %s\n", e.what());
    std::abort();
  }
  return 0;
}
