// Welch averaged-periodogram H1 estimator, G = S_yu / S_uu with Hann-windowed, 50 %
// overlapping segments: the method paper 000 compares its periodic ETFE against.
//   FrequencyResponseData g = WelchH1(u, y, {.segment_samples = 250, .sample_period_s = 1e-4});
#pragma once

#include <span>

#include "plant/frequency_response_data.h"

namespace rcbench {

struct WelchOptions {
  int segment_samples = 250;      // segment length L (bins k / (L Ts)), >= 4
  double overlap_fraction = 0.5;  // [0, 1)
  double sample_period_s = 1e-4;  // > 0
  bool include_dc = false;        // keep bin 0
};

// Bins k = 1..L/2 (and 0 if include_dc). variance from the coherence gamma^2 (Bendat &
// Piersol): var(H) ~ (1 - gamma^2) / (n_eff gamma^2) |H|^2, approximate, for weighting only.
// Throws std::invalid_argument for u, y of different lengths or shorter than one segment,
// a non-finite sample, or a sample period that is not finite and > 0.
FrequencyResponseData WelchH1(std::span<const double> u, std::span<const double> y,
                              const WelchOptions& options);

// n_eff: the number of independent averages that `segments` windowed segments `step`
// samples apart are worth for white data, Welch (1967): K / (1 + 2 sum_{j=1}^{K-1}
// (1 - j/K) rho(j)^2), rho(j) = sum_n w[n] w[n + j step] / sum_n w[n]^2. 50 % Hann:
// rho(1) = 1/6, so K = 100 segments are worth 94.8.
double WelchEffectiveAverages(std::span<const double> window, int step, int segments);

}  // namespace rcbench
