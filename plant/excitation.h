// Periodic excitation signals for identification on an exact N-bin DFT grid: maximum-
// length PRBS (LFSR, orders 3..20), a flat multisine for any N (Schroeder phases then
// crest-factor refinement) and a flat binary sequence for any N.
//   Excitation e = FlatBinary({.period_samples = 250, .amplitude_v = 1.0});
//   std::vector<double> u = RepeatPeriods(e.period, 20);  // e.min_to_mean_magnitude
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace rcbench {

// One period of an excitation plus its spectral figures of merit.
struct Excitation {
  std::vector<double> period;        // one period u[0..N-1], volts
  std::vector<int> excited_bins;     // DFT bins k (1..N/2) the signal is designed to excite
  double crest_factor = 0.0;         // max|u| / rms(u), >= 1 (sqrt(2) for one sine, 1 for binary)
  double min_to_mean_magnitude = 0;  // min_k |U(k)| / mean_k |U(k)| over excited_bins, (0, 1]
  std::string description;           // e.g. "mls order 8", "multisine N=250"
};

// ---- Maximum-length sequences -------------------------------------------------------
// Fibonacci LFSR feedback taps (1-based register positions, the highest is the order) of a
// primitive polynomial for orders 3..20. Throws std::invalid_argument outside 3..20.
std::vector<int> MlsTaps(int order);
// Runs the LFSR with the given taps from the all-ones state and returns the number of
// steps until the state repeats (2^order - 1 for a maximal tap set); for tests.
long LfsrPeriod(int order, std::span<const int> taps);
// One period (2^order - 1 samples) of the MLS mapped to {+amplitude_v, -amplitude_v}.
// |U(k)| = amplitude_v sqrt(N + 1) for every k = 1..N-1 (exactly flat).
Excitation MaximumLengthSequence(int order, double amplitude_v = 1.0);

// ---- Multisine on the exact grid ----------------------------------------------------
struct MultisineSpec {
  int period_samples = 250;     // N, >= 4
  double amplitude_v = 1.0;     // peak |u|, > 0
  int first_bin = 1;            // lowest excited bin, 1..N/2
  int last_bin = -1;            // highest excited bin, first_bin..N/2; -1 = N/2 (Nyquist)
  int refine_iterations = 200;  // crest-factor refinement steps (clip and re-flatten), >= 0
};
// Equal amplitudes on bins first_bin..last_bin, Schroeder phases, then iterative clipping
// with re-imposed flat magnitudes (keeps the best crest factor seen). Spectrum exactly
// flat on the excited bins (min_to_mean_magnitude = 1).
Excitation FlatMultisine(const MultisineSpec& spec);

// ---- Binary sequence of any length ---------------------------------------------------
struct BinarySpec {
  int period_samples = 250;   // N, >= 4
  double amplitude_v = 1.0;   // levels +-amplitude_v, > 0
  int sign_iterations = 200;  // multisine -> sign -> re-flatten iterations, >= 0
  int restarts = 8;           // random-phase restarts of that iteration, >= 1
  int flip_sweeps = 20;       // greedy single-sample flip sweeps maximising min|U(k)|
  std::uint64_t seed = 1;     // for the restarts (deterministic)
};
// Binary (+-a) sequence whose |U(k)| over k = 1..N/2 is as flat as found: best of the
// sign iterations, then greedy flips that raise min|U(k)|. Reports min/mean magnitude.
Excitation FlatBinary(const BinarySpec& spec);

// Concatenates `periods` copies of one period. periods >= 1.
std::vector<double> RepeatPeriods(std::span<const double> period, int periods);

// Figures of merit of any period: crest factor and min/mean |U(k)| over `bins`.
double CrestFactor(std::span<const double> u);
double MinToMeanMagnitude(std::span<const double> u, std::span<const int> bins);

}  // namespace rcbench
