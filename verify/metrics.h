// Tracking metrics exactly as paper 000 Sec. IV-C defines them, over a window of the last
// periods: e_max % = max|y - r| / (max y - min y) * 100, e_rms % = rms(y - r) /
// (max y - min y) * 100 (y is the measured output, as in the paper's experiment). Plus the
// error of every period, the periods to converge and the error at the reference harmonics.
//   TrackingMetrics m = ComputeMetrics(r, y, 250, {});
#pragma once

#include <string>
#include <vector>

namespace rcbench {

struct MetricOptions {
  int metric_periods = 5;  // last periods the metrics are taken over, >= 1
  // Convergence criterion "rms-within-10%": the first period p from which the rms error over
  // every run of converge_window_periods consecutive periods starting at or after p stays
  // <= converge_factor * (rms error over the metric window). One period's rms under white
  // sensor noise scatters by about 1/sqrt(2 N) (4.5 % at N = 250), so a one-period window
  // let a single noisy late period decide; five periods cut that scatter by sqrt(5).
  double converge_factor = 1.1;     // > 1
  int converge_window_periods = 5;  // >= 1; 1 = every single period
  int harmonics = 20;               // harmonics of the error spectrum, >= 1
};

struct TrackingMetrics {
  bool finite = true;  // false if the run diverged (metrics are then +inf)
  double e_max_pct = 0.0, e_rms_pct = 0.0;
  double e_max_um = 0.0, e_rms_um = 0.0;
  double range_um = 0.0;                // max(y) - min(y) over the window
  std::vector<double> period_e_rms_um;  // per complete period from the start
  int periods_to_converge = -1;         // 1-based period index; -1 if never (or diverged)
  std::vector<double> harmonic_hz;
  std::vector<double> harmonic_error_um;  // amplitude of e at each harmonic (window DFT)
};

// r, y of equal length; period_samples = round(true period) > 0. Throws
// std::invalid_argument if fewer than metric_periods complete periods were run.
TrackingMetrics ComputeMetrics(const std::vector<double>& r, const std::vector<double>& y,
                               int period_samples, double sample_period_s,
                               const MetricOptions& opt = {});

}  // namespace rcbench
