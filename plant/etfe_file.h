// etfe.csv, the one ETFE file format (written by rcbench identify; read by fit, design
// --etfe and verify --plant): columns freq_hz, re, im, optionally var (E|G_hat - G|^2,
// 0 if absent) and bin (DFT bin k); metadata "# sample_rate_hz = F" and/or
// "# sample_period_s = Ts", "# period_samples = M" (the DFT grid; needed for a bin column).
//   FrequencyResponseData g = ReadEtfeFile("etfe.csv", {.require_period_samples = true});
//   WriteEtfeFile("etfe.csv", g, {{"periods", "16"}});
#pragma once

#include <map>
#include <string>

#include "io/csv.h"
#include "plant/frequency_response_data.h"

namespace rcbench {

// Two sample periods agree if they differ by at most this fraction: sample_rate_hz against
// 1/sample_period_s, and the file's against the caller's. identify writes 17 digits; the
// same tolerance as verify's kSamplePeriodRelTol.
inline constexpr double kEtfeSamplePeriodRelTol = 1e-9;
// On a grid, freq_hz must be bin / (M Ts) to |freq_hz M Ts - k| <= this x max(k, 1): 17-digit
// files agree to ~1e-15, 10 significant digits pass, and a bin stays unambiguous to M = 1e7.
inline constexpr double kEtfeGridRelTol = 1e-9;

struct EtfeReadOptions {
  // The caller's sample period (a --sample-rate-hz flag, the design's); 0 = none. Used when
  // the file states none; a file that states another one is refused.
  double sample_period_s = 0.0;
  std::string sample_period_origin = {};  // names it in messages: "--sample-rate-hz 20000"
  bool require_period_samples = false;    // "# period_samples = M" must be there
};

// The sample period of a table with "# sample_rate_hz = F" and/or "# sample_period_s = Ts"
// metadata, else the caller's (0 = none; `origin` names it in messages). Throws InputError
// (t.file, the metadata line, the key) when none is known, or the two keys or the file and the
// caller disagree by more than kEtfeSamplePeriodRelTol. Shared by etfe.csv and frf.csv.
double SamplePeriodOfCsv(const CsvTable& t, double caller_period_s, const std::string& origin);

// Throws InputError (file, line, field) unless: the columns are freq_hz, re, im [, var]
// [, bin]; values are finite, var >= 0; a sample period is known (metadata or caller) and
// sample_rate_hz, sample_period_s and the caller's agree (kEtfeSamplePeriodRelTol);
// 0 <= freq_hz <= Nyquist, strictly ascending; with period_samples M: every point on the
// grid (bin a whole number in [0, M/2], freq_hz = bin / (M Ts) to kEtfeGridRelTol, derived
// from freq_hz without a bin column), no bin twice. `bin` is filled only on a grid.
FrequencyResponseData ParseEtfeCsv(const std::string& text, const std::string& file,
                                   const EtfeReadOptions& options);
FrequencyResponseData ReadEtfeFile(const std::string& path, const EtfeReadOptions& options);

// Writes g (freq_hz, re, im, var, and bin if g has a grid) with metadata sample_rate_hz,
// sample_period_s, period_samples (on a grid) and `extra`, atomically, round-trip exact.
// Throws std::invalid_argument if g's arrays differ in size.
std::string FormatEtfeCsv(const FrequencyResponseData& g,
                          const std::map<std::string, std::string>& extra = {});
void WriteEtfeFile(const std::string& path, const FrequencyResponseData& g,
                   const std::map<std::string, std::string>& extra = {});

}  // namespace rcbench
