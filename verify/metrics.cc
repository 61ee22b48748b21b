#include "verify/metrics.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace rcbench {

TrackingMetrics ComputeMetrics(const std::vector<double>& r, const std::vector<double>& y, int n,
                               double ts, const MetricOptions& opt) {
  if (r.size() != y.size()) throw std::invalid_argument("ComputeMetrics: r and y differ in length");
  if (n <= 0) throw std::invalid_argument("ComputeMetrics: period_samples must be > 0");
  if (opt.metric_periods < 1) throw std::invalid_argument("metric_periods must be >= 1");
  if (!(opt.converge_factor > 1.0)) throw std::invalid_argument("converge_factor must be > 1");
  if (opt.converge_window_periods < 1)
    throw std::invalid_argument("converge_window_periods must be >= 1");
  const long periods = static_cast<long>(r.size()) / n;
  if (periods < opt.metric_periods)
    throw std::invalid_argument(
        "ComputeMetrics: " + std::to_string(periods) +
        " complete periods run, metric_periods = " + std::to_string(opt.metric_periods));
  TrackingMetrics m;
  const double inf = std::numeric_limits<double>::infinity();
  for (double v : y)
    if (!std::isfinite(v)) m.finite = false;
  if (!m.finite) {
    m.e_max_pct = m.e_rms_pct = m.e_max_um = m.e_rms_um = inf;
    return m;
  }
  for (long p = 0; p < periods; ++p) {
    double s = 0;
    for (long i = p * n; i < (p + 1) * n; ++i) s += (y[i] - r[i]) * (y[i] - r[i]);
    m.period_e_rms_um.push_back(std::sqrt(s / n));
  }
  const long len = static_cast<long>(opt.metric_periods) * n;
  const long start = periods * n - len;
  double ymax = -inf, ymin = inf, emax = 0, s2 = 0;
  for (long i = start; i < start + len; ++i) {
    ymax = std::max(ymax, y[i]);
    ymin = std::min(ymin, y[i]);
    const double e = y[i] - r[i];
    emax = std::max(emax, std::abs(e));
    s2 += e * e;
  }
  m.range_um = ymax - ymin;
  m.e_max_um = emax;
  m.e_rms_um = std::sqrt(s2 / len);
  m.e_max_pct = m.range_um > 0 ? 100.0 * emax / m.range_um : inf;
  m.e_rms_pct = m.range_um > 0 ? 100.0 * m.e_rms_um / m.range_um : inf;
  // Windows of win periods, starting at periods - win down to 0 (a shorter run: one window).
  const double limit = opt.converge_factor * m.e_rms_um;
  const long win = std::min<long>(opt.converge_window_periods, periods);
  for (long p = periods - win; p >= 0; --p) {
    double window_sq = 0;
    for (long q = p; q < p + win; ++q) window_sq += m.period_e_rms_um[q] * m.period_e_rms_um[q];
    if (!(std::sqrt(window_sq / win) <= limit)) break;
    m.periods_to_converge = static_cast<int>(p) + 1;
  }
  // Error at harmonic h of the fundamental: bin h * metric_periods of the window DFT.
  for (int h = 1; h <= opt.harmonics && h < n / 2; ++h) {
    std::complex<double> acc = 0;
    const double w = 2.0 * std::numbers::pi * h / n;
    for (long i = 0; i < len; ++i) acc += (r[start + i] - y[start + i]) * std::polar(1.0, -w * i);
    m.harmonic_hz.push_back(h / (n * ts));
    m.harmonic_error_um.push_back(2.0 * std::abs(acc) / len);
  }
  return m;
}

}  // namespace rcbench
