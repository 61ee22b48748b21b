// Fault-injecting plant decorators for the verification under faults: sensor dropout
// (the sensor reports NaN, Inf, or repeats its last good sample) and sample-time jitter
// (sensor and actuator instants that wander inside the sample period). Same style as
// plant/decorators.h: each wraps a plant and passes its linear frequency response through.
//   auto p = WithDropout(std::make_unique<ModalPlant>(spec),
//                        {.kind = DropoutKind::kNaN, .window_start_sample = 5000,
//                         .window_samples = 250});
//   p = WithJitter(std::move(p), {.sensor_max_s = 2e-5, .seed = 3});
#pragma once

#include <cstdint>
#include <memory>
#include <random>

#include "plant/decorators.h"

namespace rcbench {

enum class DropoutKind {
  kNaN,    // the sensor reports quiet NaN (a dead ADC channel)
  kInf,    // the sensor reports +Inf (an overflowed conversion)
  kStale,  // the sensor repeats the last sample it reported before the dropout (a frozen bus)
};

struct DropoutSpec {
  DropoutKind kind = DropoutKind::kNaN;
  // Random bursts: at each sample outside a burst a new burst starts with this
  // probability, [0, 1]; each lasts burst_samples, >= 1.
  double burst_probability = 0.0;
  int burst_samples = 1;
  // One scheduled burst covering samples [window_start_sample, window_start_sample +
  // window_samples); window_start_sample < 0 disables it. window_samples >= 0.
  long window_start_sample = -1;
  long window_samples = 0;
  std::uint64_t seed = 1;
};

// y_reported[n] = y[n] unless sample n is dropped; a dropped sample is NaN, +Inf or the
// last reported good sample (kStale; the rest output y[0] if the very first is dropped).
class DropoutPlant final : public PlantDecorator {
 public:
  DropoutPlant(std::unique_ptr<Plant> inner, DropoutSpec spec);  // throws invalid_argument
  void Reset() override;
  double Output() const noexcept override;
  double Step(double u) noexcept override;
  std::unique_ptr<Plant> Clone() const override { return std::make_unique<DropoutPlant>(*this); }
  // Samples reported as dropped since Reset(), and whether the current one is.
  long dropped_samples() const { return dropped_total_; }
  bool dropped() const { return dropped_now_; }
  long sample_index() const { return n_; }

 private:
  void Decide() noexcept;  // decides whether sample n_ is dropped

  DropoutSpec spec_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  long n_ = 0;
  int burst_left_ = 0;
  bool dropped_now_ = false;
  long dropped_total_ = 0;
  double last_good_ = 0.0;
};

// Sample-time jitter, uniform and independent per sample:
//  - sensor: sample n is taken delta_n in [0, sensor_max_s] early; the value between the
//    two neighbouring samples is interpolated linearly,
//      y_reported[n] = (1 - a_n) y[n] + a_n y[n-1],  a_n = delta_n / Ts;
//  - actuator: the command u[n] reaches the DAC eps_n in [0, actuator_max_s] late, so u[n-1]
//    is held for eps_n of the period; the plant receives the period's mean input
//      v[n] = (1 - b_n) u[n] + b_n u[n-1],  b_n = eps_n / Ts
//    (exact for the integral of the input over the period; the plant's intersample path
//    is the ZOH one).
// Both bounds are in [0, Ts]. The linear response returned by ResponseAtHz is the inner
// plant's (jitter-free) one.
struct JitterSpec {
  double sensor_max_s = 0.0;
  double actuator_max_s = 0.0;
  std::uint64_t seed = 1;
};

class JitteredPlant final : public PlantDecorator {
 public:
  JitteredPlant(std::unique_ptr<Plant> inner, JitterSpec spec);  // throws invalid_argument
  void Reset() override;
  double Output() const noexcept override;
  double Step(double u) noexcept override;
  std::unique_ptr<Plant> Clone() const override { return std::make_unique<JitteredPlant>(*this); }

 private:
  JitterSpec spec_;
  double sensor_max_ = 0.0, actuator_max_ = 0.0;  // as fractions of Ts
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  double a_ = 0.0;  // sensor fraction for the current sample
  double y_prev_ = 0.0, u_prev_ = 0.0;
};

std::unique_ptr<Plant> WithDropout(std::unique_ptr<Plant> p, DropoutSpec s);
std::unique_ptr<Plant> WithJitter(std::unique_ptr<Plant> p, JitterSpec s);

}  // namespace rcbench
