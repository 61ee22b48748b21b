// The tracking floor and the linear prediction of the steady-state error.
//
// Floor (a lower bound for every variant, every LTI error-driven controller u = C(r - y_m)
// that stabilises the stable, strictly proper plant): with white sensor noise of variance
// s^2 (plus ADC quantisation lsb^2/12), the measured error is e = S (r - n), so
//   E[e_rms^2] >= s^2 (1/2pi) int |S|^2 >= s^2 exp((1/2pi) int ln|S|^2) >= s^2
// by Jensen's inequality and Bode's discrete sensitivity integral (int ln|S| >= 0).
// Reference content at harmonics where |G| is below kUnreachableGainRel of its peak
// (e.g. a harmonic on a plant zero at Nyquist) cannot be produced by any input and is
// added. The floor is reported in % of the reference range (max r - min r), the
// denominator the paper's metric has when y ~ r.
//
// Prediction (exact for the linear loop, in expectation): periodic part from S at the
// reference harmonics (DFT of one period), noise part s^2 mean|S|^2 on a dense grid.
//   TrackingFloor f = ComputeTrackingFloor(r_period, g, {.sensor_std_um = 2e-3});
#pragma once

#include <vector>

#include "core/transfer_function.h"
#include "verify/loop.h"

namespace rcbench {

inline constexpr double kUnreachableGainRel = 1e-6;

struct NoiseModel {
  double sensor_std_um = 0.0;  // white sensor noise, >= 0
  double adc_lsb_um = 0.0;     // ADC step, >= 0 (uniform quantisation noise lsb^2/12)
};

struct TrackingFloor {
  double noise_floor_um = 0.0;
  double unreachable_um = 0.0;
  double floor_um = 0.0;
  double range_um = 0.0;
  double floor_pct = 0.0;
};
TrackingFloor ComputeTrackingFloor(const std::vector<double>& r_period,
                                   const TransferFunction& plant, const NoiseModel& noise);

struct PredictedTracking {
  double periodic_rms_um = 0.0;
  double noise_rms_um = 0.0;
  double e_rms_um = 0.0;
  double e_rms_pct = 0.0;          // of the reference range
  double sensitivity_h2_sq = 0.0;  // mean |S|^2 over the circle (>= 1 by Bode + Jensen)
};
PredictedTracking PredictTracking(const LoopModel& loop, const std::vector<double>& r_period,
                                  const NoiseModel& noise);

// S = E/R of the loop at omega (rad/sample); 0 where the loop is singular (internal model).
Complex SensitivityAt(const LoopModel& loop, double omega_rad_per_sample);

}  // namespace rcbench
