// Periodic references from a short text spec (the CLI's --reference):
//   "sine:20Hz:1um"        r = A sin(2 pi f t)
//   "triangle:40Hz:5um"    r = A tri(f t): 0 at t = 0, rising, peaks +-A
//   "csv:path/to/r.csv"    one period of samples, column "r_um", at the simulation rate
//                          (metadata "# sample_rate_hz = F" or "# sample_period_s = Ts" optional)
// Frequencies accept "Hz" or "kHz", amplitudes "um" or "nm". Bad text throws
// std::invalid_argument naming the token and the allowed forms.
//   ReferenceSpec r = ParseReference("triangle:40Hz:5um");
//   std::vector<double> x = ReferenceSamples(r, 1e-4, 2500);
#pragma once

#include <string>
#include <vector>

namespace rcbench {

struct ReferenceSpec {
  std::string kind;                // "sine" | "triangle" | "csv"
  double freq_hz = 0.0;            // fundamental, > 0 (csv: 0, the period is the row count)
  double amplitude_um = 0.0;       // peak, > 0
  std::vector<double> samples_um;  // csv: one period
  std::string text;                // as parsed
  // csv: the file, and its "# sample_rate_hz" / "# sample_period_s" as a period (0 if it
  // states none) with the key and line that stated it.
  std::string file;
  double file_sample_period_s = 0.0;
  std::string file_rate_key;
  int file_rate_line = 0;
};

// 1 m: far beyond any nanopositioner's stroke, and six decades below the 1e12 at which
// the controllers reject a sample (1e308 um gave null metrics and no error).
inline constexpr double kMaxReferenceAmplitudeUm = 1e6;
ReferenceSpec ParseReference(const std::string& text);
// A csv reference whose metadata states a sample rate must be at `sample_period_s` (to
// kSamplePeriodRelTol); one that states none is taken to be. Throws InputError naming the
// file, line, key and both values; `origin` names the other ("the design's (d.json)").
void RequireReferenceSamplePeriod(const ReferenceSpec& r, double sample_period_s,
                                  const std::string& origin);
// Same as ParseReference with an override of the fundamental (period mismatch studies).
ReferenceSpec WithFrequency(ReferenceSpec r, double freq_hz);
// r[n] = r(n Ts), n = 0..count-1 (csv: samples repeated).
std::vector<double> ReferenceSamples(const ReferenceSpec& r, double sample_period_s, long count);
// The period in samples, 1/(f Ts) (csv: the row count); may be non-integer.
double ReferencePeriodSamples(const ReferenceSpec& r, double sample_period_s);

}  // namespace rcbench
