#include "plant/etfe.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rcbench {
namespace {

const EtfeOptions& Validated(const EtfeOptions& o) {
  // Upper bound 2^24 samples (28 min at 10 kHz): the FFT plan and buffers are allocated
  // before any data is seen, so an absurd N must fail here, not in the allocator.
  constexpr int kMaxPeriodSamples = 1 << 24;
  if (o.period_samples < 2 || o.period_samples > kMaxPeriodSamples)
    throw std::invalid_argument("Etfe: period_samples = " + std::to_string(o.period_samples) +
                                " must be in [2, 16777216]");
  if (!(o.sample_period_s > 0.0) || !std::isfinite(o.sample_period_s))
    throw std::invalid_argument("Etfe: sample_period_s must be finite and > 0");
  if (o.discard_periods < 0) throw std::invalid_argument("Etfe: discard_periods must be >= 0");
  if (!(o.min_relative_bin_energy > 0.0 && o.min_relative_bin_energy <= 1.0))
    throw std::invalid_argument("Etfe: min_relative_bin_energy = " +
                                std::to_string(o.min_relative_bin_energy) + " outside (0, 1]");
  return o;
}

}  // namespace

PeriodicEtfe::PeriodicEtfe(EtfeOptions options)
    : options_(Validated(options)), fft_(options.period_samples) {
  const int n = options_.period_samples, nb = n / 2 + 1;
  u_avg_.resize(n);
  y_avg_.resize(n);
  scratch_.resize(n);
  u_spec_.resize(nb);
  y_spec_.resize(nb);
  up_spec_.resize(nb);
  yp_spec_.resize(nb);
  var_y_.resize(nb);
  var_u_.resize(nb);
  cov_yu_.resize(nb);
}

FrequencyResponseData PeriodicEtfe::Estimate(std::span<const double> u, std::span<const double> y) {
  const int n = options_.period_samples, nb = n / 2 + 1;
  if (u.size() != y.size())
    throw std::invalid_argument("Etfe: u has " + std::to_string(u.size()) + " samples, y has " +
                                std::to_string(y.size()));
  if (u.size() % n != 0)
    throw std::invalid_argument("Etfe: " + std::to_string(u.size()) +
                                " samples is not a whole number of periods of " +
                                std::to_string(n));
  const int total = static_cast<int>(u.size() / n);
  const int p = total - options_.discard_periods;
  if (p < 1)
    throw std::invalid_argument("Etfe: " + std::to_string(total) + " periods with " +
                                std::to_string(options_.discard_periods) +
                                " discarded leaves none");
  for (std::size_t i = 0; i < u.size(); ++i)
    if (!std::isfinite(u[i]) || !std::isfinite(y[i]))
      throw std::invalid_argument("Etfe: non-finite sample at index " + std::to_string(i));
  const std::size_t off = static_cast<std::size_t>(options_.discard_periods) * n;

  // Time-domain averaging over the P periods.
  std::fill(u_avg_.begin(), u_avg_.end(), 0.0);
  std::fill(y_avg_.begin(), y_avg_.end(), 0.0);
  for (int q = 0; q < p; ++q)
    for (int i = 0; i < n; ++i) {
      u_avg_[i] += u[off + q * n + i];
      y_avg_[i] += y[off + q * n + i];
    }
  for (int i = 0; i < n; ++i) u_avg_[i] /= p, y_avg_[i] /= p;
  fft_.Forward(u_avg_, u_spec_);
  fft_.Forward(y_avg_, y_spec_);

  // Period-to-period spread: spectra of the deviations from the mean period (linearity of
  // the DFT), two-pass for accuracy.
  std::fill(var_y_.begin(), var_y_.end(), 0.0);
  std::fill(var_u_.begin(), var_u_.end(), 0.0);
  std::fill(cov_yu_.begin(), cov_yu_.end(), Complex(0.0, 0.0));
  if (p >= 2) {
    for (int q = 0; q < p; ++q) {
      for (int i = 0; i < n; ++i) scratch_[i] = u[off + q * n + i] - u_avg_[i];
      fft_.Forward(scratch_, up_spec_);
      for (int i = 0; i < n; ++i) scratch_[i] = y[off + q * n + i] - y_avg_[i];
      fft_.Forward(scratch_, yp_spec_);
      for (int k = 0; k < nb; ++k) {
        var_y_[k] += std::norm(yp_spec_[k]);
        var_u_[k] += std::norm(up_spec_[k]);
        cov_yu_[k] += yp_spec_[k] * std::conj(up_spec_[k]);
      }
    }
    for (int k = 0; k < nb; ++k) var_y_[k] /= p - 1, var_u_[k] /= p - 1, cov_yu_[k] /= p - 1.0;
  }

  double max_energy = 0.0;
  for (int k = 1; k < nb; ++k) max_energy = std::max(max_energy, std::norm(u_spec_[k]));
  const double threshold = options_.min_relative_bin_energy * max_energy;
  FrequencyResponseData g;
  g.sample_period_s = options_.sample_period_s;
  g.period_samples = n;
  for (int k = options_.include_dc ? 0 : 1; k < nb; ++k) {
    const double e = std::norm(u_spec_[k]);
    if (!(e >= threshold) || e == 0.0) continue;
    Complex gk = y_spec_[k] / u_spec_[k];
    // DC and Nyquist (even N) bins of real signals are real: drop round-off imaginary parts.
    if (k == 0 || 2 * k == n) gk = Complex(gk.real(), 0.0);
    // First-order (errors-in-variables) variance of the ratio of the period means.
    const double v =
        (var_y_[k] + std::norm(gk) * var_u_[k] - 2.0 * (std::conj(gk) * cov_yu_[k]).real()) /
        (p * e);
    g.bin.push_back(k);
    g.freq_hz.push_back(k / (n * options_.sample_period_s));
    g.value.push_back(gk);
    g.variance.push_back(std::max(v, 0.0));
  }
  if (g.size() == 0)
    throw std::invalid_argument("Etfe: no excited bin (every |U(k)|^2 below " +
                                std::to_string(options_.min_relative_bin_energy) +
                                " x the largest, or u is zero)");
  return g;
}

FrequencyResponseData Etfe(std::span<const double> u, std::span<const double> y,
                           const EtfeOptions& options) {
  PeriodicEtfe e(options);
  return e.Estimate(u, y);
}

}  // namespace rcbench
