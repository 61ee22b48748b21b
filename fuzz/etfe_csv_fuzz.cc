// Fuzzes the ETFE file reader (plant/etfe_file.h ParseEtfeCsv, what fit, design --etfe and
// verify --plant read): any input either throws InputError naming the file, or yields
// finite data, 0 <= freq_hz <= Nyquist strictly ascending, on its grid if it has one, that
// FormatEtfeCsv writes back into a file read as the same data, exactly.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz/fuzz_check.h"
#include "io/input_error.h"
#include "plant/etfe_file.h"

namespace {
void Check(bool ok, const char* what) { rcbench::FuzzCheck("etfe csv", ok, what); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rcbench::FrequencyResponseData g;
  try {
    g = rcbench::ParseEtfeCsv(text, "fuzz.csv", {});
  } catch (const rcbench::InputError& e) {
    Check(e.file() == "fuzz.csv", "error names the file");
    return 0;
  }
  const double ts = g.sample_period_s;
  Check(std::isfinite(ts) && ts > 0.0, "a finite sample period > 0");
  Check(g.value.size() == g.size() && g.variance.size() == g.size(), "columns of one length");
  Check(g.period_samples == 0 || g.bin.size() == g.size(), "a grid has a bin per point");
  for (size_t i = 0; i < g.size(); ++i) {
    Check(std::isfinite(g.value[i].real()) && std::isfinite(g.value[i].imag()),
          "values are finite");
    Check(std::isfinite(g.variance[i]) && g.variance[i] >= 0.0, "variances are finite, >= 0");
    Check(g.freq_hz[i] >= 0.0 && g.freq_hz[i] <= 0.5 / ts * (1 + 1e-12), "0 <= f <= Nyquist");
    Check(i == 0 || g.freq_hz[i] > g.freq_hz[i - 1], "frequencies strictly ascend");
    if (g.period_samples > 0)
      Check(g.bin[i] >= 0 && 2 * g.bin[i] <= g.period_samples, "bins in [0, M/2]");
  }
  rcbench::FrequencyResponseData h;
  try {
    h = rcbench::ParseEtfeCsv(rcbench::FormatEtfeCsv(g), "rt.csv", {});
  } catch (const rcbench::InputError&) {
    Check(false, "what the writer writes reads back");
  }
  Check(h.sample_period_s == g.sample_period_s && h.period_samples == g.period_samples,
        "round trip keeps the rate and the grid");
  Check(h.freq_hz == g.freq_hz && h.value == g.value && h.variance == g.variance && h.bin == g.bin,
        "round trip keeps the data exactly");
  return 0;
}
