// Empirical transfer-function estimate (ETFE) from periodic data (paper 000, Sec. III-B):
// time-domain averaging over P periods, G(k) = Y(k)/U(k) on the excited bins of the
// N-point DFT grid, per-bin noise variance from the period-to-period spread.
//   PeriodicEtfe etfe({.period_samples = 250, .sample_period_s = 1e-4});
//   FrequencyResponseData g = etfe.Estimate(u, y);  // u, y: whole periods
#pragma once

#include <complex>
#include <memory>
#include <span>
#include <vector>

#include "core/fft.h"
#include "plant/frequency_response_data.h"

namespace rcbench {

// The largest |u| and |y| the ETFE is computed from (in their own units, V and um): squares
// of 1e12 summed over 1e7 samples stay below 1e32, far from overflow; 1e200 overflowed the
// variances into NaN. Readers of measured data refuse larger samples (CheckColumnMagnitude).
inline constexpr double kMaxEtfeSampleMagnitude = 1e12;

struct EtfeOptions {
  int period_samples = 250;       // N, [2, 2^24]
  double sample_period_s = 1e-4;  // Ts, > 0
  int discard_periods = 0;        // leading periods to drop (transient), >= 0
  // A bin k counts as excited if |U(k)|^2 >= min_relative_bin_energy * max_k |U(k)|^2 over
  // k = 1..N/2; others are dropped. (0, 1].
  double min_relative_bin_energy = 1e-6;
  bool include_dc = false;  // keep bin 0 if excited (off: offsets and drift bias it)
};

// Reusable estimator: the FFT plan and buffers are made once in the constructor.
class PeriodicEtfe {
 public:
  // Throws std::invalid_argument naming the bad field.
  explicit PeriodicEtfe(EtfeOptions options);
  // u and y: equal lengths, a whole number of periods (>= discard_periods + 1). Throws
  // std::invalid_argument for bad lengths, non-finite samples or no excited bin.
  // value[k] = Ybar(k) / Ubar(k) (DFTs of the period means); with S_Y, S_U, S_YU the sample
  // (co)variances over the P periods of the per-period DFT bins (P - 1 degrees of freedom),
  // variance[k] = (S_Y + |G|^2 S_U - 2 Re(conj(G) S_YU)) / (P |Ubar(k)|^2); 0 when P == 1.
  FrequencyResponseData Estimate(std::span<const double> u, std::span<const double> y);
  const EtfeOptions& options() const { return options_; }

 private:
  EtfeOptions options_;
  RealFft fft_;
  std::vector<double> u_avg_, y_avg_, scratch_;
  std::vector<std::complex<double>> u_spec_, y_spec_, up_spec_, yp_spec_;
  std::vector<double> var_y_, var_u_;
  std::vector<std::complex<double>> cov_yu_;
};

// One-shot convenience wrapper around PeriodicEtfe.
FrequencyResponseData Etfe(std::span<const double> u, std::span<const double> y,
                           const EtfeOptions& options);

}  // namespace rcbench
