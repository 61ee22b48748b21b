// Simulated periodic identification experiment on any Plant: the excitation period is
// repeated, P0 transient periods are discarded (chosen from the slowest pole and the
// state count of the plant model, or set by the user), then P periods of u and y are recorded.
//   ExperimentData d = RunPeriodicExperiment(plant, e.period, {.periods = 16});
//   FrequencyResponseData g = Etfe(d.u, d.y, {.period_samples = d.period_samples, ...});
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "plant/plant.h"

namespace rcbench {

struct ExperimentSpec {
  int periods = 8;                     // P recorded periods, >= 1
  int discard_periods = -1;            // P0 transient periods; -1 = from the model
  double transient_tolerance = 1e-12;  // auto P0: r^(P0 N - n) <= this, (0, 1)
  int max_discard_periods = 100000;    // cap on the automatic P0, >= 0
};

struct ExperimentData {
  std::vector<double> u, y;  // P N recorded samples: u[n] applied, y[n] = Output() before it
  int period_samples = 0;    // N
  int periods = 0;           // P
  int discard_periods = 0;   // P0 actually used
  double sample_period_s = 0.0;
};

// What bounds a linear plant's transient: its largest pole radius r and its state count n
// (a delay chain or FIR part is nilpotent, gone within n samples whatever r says).
struct LinearTransient {
  double pole_radius = 0.0;
  int states = 0;
};
// From the plant's linear model if it can be found (LtiPlant, ModalPlant, through any
// PlantDecorator); nullopt for other Plant types.
std::optional<LinearTransient> LinearTransientOf(const Plant& plant);

// P0 = ceil((n + ln(tol) / ln r) / N) for pole radius r and n states, at least 1, saturated
// at INT_MAX (ceil(n / N) for r == 0). Throws std::invalid_argument if r >= 1 (no steady
// state), n < 0 or tol not in (0, 1).
int TransientPeriods(double pole_radius, int period_samples, double tolerance, int states = 0);

// Resets the plant and runs the experiment. Throws std::invalid_argument if the period is
// empty, periods < 1, or P0 is automatic but the plant's poles are unknown or unstable.
ExperimentData RunPeriodicExperiment(Plant& plant, std::span<const double> period,
                                     const ExperimentSpec& spec);

}  // namespace rcbench
