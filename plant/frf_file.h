// frf.csv, a measured frequency response as an analyzer exports it (read by fit --frf and
// design --frf): a frequency column in Hz or rad/s, either re/im or a magnitude (linear or
// dB) with a phase (degrees or radians), and optionally the coherence; any frequency spacing.
//   FrequencyResponseData g = ReadFrfFile("frf.csv", {.sample_period_s = 1.0 / 100800});
//   GridInterpolation gi = InterpolateOntoGrid(g, 840);  // fir-inverse-rc's N-bin grid
#pragma once

#include <string>

#include "plant/frequency_response_data.h"

namespace rcbench {

// The command-line flags of the options below, in one place: the CLI registers them under
// these names (app/cli_frf.h) and the reader's messages quote them.
inline constexpr const char* kFrfFlag = "--frf";
inline constexpr const char* kFrfFreqColumnFlag = "--frf-freq-column";
inline constexpr const char* kFrfFreqUnitFlag = "--frf-freq-unit";  // hz | rad_s
inline constexpr const char* kFrfReColumnFlag = "--frf-re-column";
inline constexpr const char* kFrfImColumnFlag = "--frf-im-column";
inline constexpr const char* kFrfMagColumnFlag = "--frf-mag-column";
inline constexpr const char* kFrfMagUnitFlag = "--frf-mag-unit";  // linear | db
inline constexpr const char* kFrfPhaseColumnFlag = "--frf-phase-column";
inline constexpr const char* kFrfPhaseUnitFlag = "--frf-phase-unit";  // deg | rad
inline constexpr const char* kFrfCoherenceColumnFlag = "--frf-coherence-column";
inline constexpr const char* kFrfAveragesFlag = "--frf-averages";

// kFromHeader = 0; the others number the units as the reader's header table does.
enum class FrfFrequencyUnit { kFromHeader, kHz, kRadPerS };
enum class FrfMagnitudeUnit { kFromHeader, kLinear, kDb };
enum class FrfPhaseUnit { kFromHeader, kDegrees, kRadians };

// The number of averages assumed for the coherence's variance when none is given: 2, the
// fewest for which an H1 coherence is not identically 1. It gives the largest variance a
// coherence can mean, so an unstated count never overstates the data's confidence.
inline constexpr int kFrfDefaultAverages = 2;
inline constexpr int kFrfMaxAverages = 1000000;

// Columns are found by their header names (docs/identification.md, "frf.csv"):
//   frequency: freq_hz | f_hz | frequency_hz (Hz), freq_rad_s | omega_rad_s | w_rad_s (rad/s);
//              freq | frequency | f take their unit from frequency_unit
//   value:     re and im (or real and imag), or
//              mag | mag_lin | magnitude_lin (linear), mag_db | magnitude_db (dB, 20 log10) with
//              phase_deg | phase_rad; magnitude | gain and phase take their unit from the options
//   coherence: coherence | coh | gamma2 (magnitude-squared coherence, (0, 1]); optional
// Names match without regard to case, and a unit in brackets after a name states its unit:
// "Frequency (Hz)", "freq [rad/s]", "Magnitude (dB)", "Gain [lin]", "Phase (deg)", "phase [rad]"
// (recognised words: hz, rad/s, rad_s, rad/sec; lin, linear, abs, db; deg, degrees, the degree
// sign, rad, radians); a bracket after re, im or coherence is a physical unit and is ignored.
// A column named here (freq_column, ...) is used instead of the header lookup; its unit is then
// the option's, or the header's when the header states one (a conflict is an error).
struct FrfReadOptions {
  // The caller's sample period (--sample-rate-hz); 0 = none. Required unless the file states
  // "# sample_rate_hz = F" or "# sample_period_s = Ts"; both given must agree.
  double sample_period_s = 0.0;
  std::string sample_period_origin = {};  // names it in messages: "--sample-rate-hz 100800"
  std::string freq_column = {}, re_column = {}, im_column = {}, mag_column = {}, phase_column = {},
              coherence_column = {};
  FrfFrequencyUnit frequency_unit = FrfFrequencyUnit::kFromHeader;
  FrfMagnitudeUnit magnitude_unit = FrfMagnitudeUnit::kFromHeader;
  FrfPhaseUnit phase_unit = FrfPhaseUnit::kFromHeader;
  // n_d, the analyzer's number of independent averages behind the coherence, [1, 1e6].
  int averages = kFrfDefaultAverages;
};

// The variance of each point from its coherence gamma^2 (H1 estimator, noise on the output
// only, n_d independent averages, first order in the noise; Bendat and Piersol's random error
// of |G| and of the phase, each (1 - gamma^2) / (2 n_d gamma^2), summed):
//   E|G_hat - G|^2 = |G|^2 (1 - gamma^2) / (n_d gamma^2).
// Without a coherence column the variance is 0 (unknown: the fit then weights uniformly).
double FrfVarianceFromCoherence(double magnitude, double coherence, int averages);

// Throws InputError (file, line, field) unless: the columns resolve as above, each with a
// known unit, and no other column is present; every value finite (also after dB or polar
// conversion), a linear magnitude >= 0, coherence in (0, 1]; a sample period is known
// (metadata or caller) and the file's and the caller's agree (kEtfeSamplePeriodRelTol);
// frequencies in [0, Nyquist], strictly ascending. The result has no grid
// (period_samples = 0, no bins), frequencies in Hz.
FrequencyResponseData ParseFrfCsv(const std::string& text, const std::string& file,
                                  const FrfReadOptions& options);
FrequencyResponseData ReadFrfFile(const std::string& path, const FrfReadOptions& options);

// A response interpolated onto the N-bin DFT grid k / (N Ts), k = 0..N/2, for a design that
// needs that grid (fir-inverse-rc). Interpolated are the log-magnitude and the unwrapped
// phase, linear in frequency between the two neighbouring points: across a lightly damped
// resonance re/im interpolation cuts the chord of the Nyquist circle and dips the magnitude,
// while a pure delay's phase is linear in f and is reproduced exactly. The variance is
// interpolated linearly. Unwrapping assumes the phase moves less than pi between neighbours.
struct GridInterpolation {
  FrequencyResponseData grid;  // period_samples = N, bins first_bin..N/2
  int interpolated_bins = 0;   // bins not at a point of the data (to kEtfeGridRelTol)
  std::string note;            // "interpolated 400 of 421 bins of the 840-bin grid ..."
};

// Throws std::invalid_argument with the reason unless the data cover the grid's band: every
// bin from 1 to N/2 must lie within [first, last] point of the data (bin 0 is included only
// when the data start at 0 Hz; fir-inverse-rc extrapolates DC), N in [4, 10^7], every point
// with |G| > 0, finite.
GridInterpolation InterpolateOntoGrid(const FrequencyResponseData& data, int period_samples);

}  // namespace rcbench
