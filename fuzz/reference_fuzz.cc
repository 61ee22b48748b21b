// Fuzzes the reference parser (verify/reference.h ParseReference, the CLI's --reference),
// its text forms only ("csv:" opens a file, which the csv target covers): any input either
// throws std::invalid_argument, or yields a sine or triangle with a finite fundamental > 0
// and an amplitude in (0, kMaxReferenceAmplitudeUm] whose samples are finite and within it
// (Nyquist is the caller's check: the parser does not know the rate).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "fuzz/fuzz_check.h"
#include "verify/reference.h"

namespace {
void Check(bool ok, const char* what) { rcbench::FuzzCheck("reference", ok, what); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (text.rfind("csv:", 0) == 0) return 0;
  rcbench::ReferenceSpec r;
  try {
    r = rcbench::ParseReference(text);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  Check(r.kind == "sine" || r.kind == "triangle", "a text reference is a sine or a triangle");
  Check(std::isfinite(r.freq_hz) && r.freq_hz > 0.0, "the fundamental is finite and > 0");
  Check(std::isfinite(r.amplitude_um) && r.amplitude_um > 0.0 &&
            r.amplitude_um <= rcbench::kMaxReferenceAmplitudeUm,
        "the amplitude is in (0, kMaxReferenceAmplitudeUm]");
  const std::vector<double> x = rcbench::ReferenceSamples(r, 1e-4, 64);
  Check(x.size() == 64, "the samples asked for");
  for (double v : x)
    Check(std::isfinite(v) && std::abs(v) <= r.amplitude_um * (1.0 + 1e-12),
          "samples are finite and within the amplitude");
  return 0;
}
