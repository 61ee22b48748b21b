// Fuzzes the frequency-response reader (plant/frf_file.h ParseFrfCsv, what fit --frf and
// design --frf read): any input either throws InputError naming the file, or yields finite
// data without a grid, 0 <= freq_hz <= Nyquist strictly ascending, variances finite >= 0;
// interpolating it onto a grid either refuses (std::invalid_argument) or gives finite bins.
#include <cmath>
#include <stdexcept>
#include <string>

#include "fuzz/fuzz_check.h"
#include "io/input_error.h"
#include "plant/frf_file.h"

namespace {
void Check(bool ok, const char* what) { rcbench::FuzzCheck("frf csv", ok, what); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rcbench::FrequencyResponseData g;
  try {
    g = rcbench::ParseFrfCsv(text, "fuzz.csv", {});
  } catch (const rcbench::InputError& e) {
    Check(e.file() == "fuzz.csv", "error names the file");
    return 0;
  }
  const double ts = g.sample_period_s;
  Check(std::isfinite(ts) && ts > 0.0, "a finite sample period > 0");
  Check(g.value.size() == g.size() && g.variance.size() == g.size(), "columns of one length");
  Check(g.period_samples == 0 && g.bin.empty(), "no grid");
  for (size_t i = 0; i < g.size(); ++i) {
    Check(std::isfinite(g.value[i].real()) && std::isfinite(g.value[i].imag()),
          "values are finite");
    Check(std::isfinite(g.variance[i]) && g.variance[i] >= 0.0, "variances are finite, >= 0");
    Check(g.freq_hz[i] >= 0.0 && g.freq_hz[i] <= 0.5 / ts * (1 + 1e-12), "0 <= f <= Nyquist");
    Check(i == 0 || g.freq_hz[i] > g.freq_hz[i - 1], "frequencies strictly ascend");
  }
  for (int n : {4, 64}) {
    try {
      const rcbench::GridInterpolation gi = rcbench::InterpolateOntoGrid(g, n);
      Check(gi.grid.period_samples == n && gi.grid.bin.size() == gi.grid.size(), "a grid");
      for (size_t k = 0; k < gi.grid.size(); ++k)
        Check(std::isfinite(gi.grid.value[k].real()) && std::isfinite(gi.grid.value[k].imag()) &&
                  std::isfinite(gi.grid.variance[k]),
              "interpolated bins are finite");
    } catch (const std::invalid_argument&) {
    }
  }
  return 0;
}
