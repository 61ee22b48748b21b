#include "plant/fault_decorators.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rcbench {

DropoutPlant::DropoutPlant(std::unique_ptr<Plant> inner, DropoutSpec spec)
    : PlantDecorator(std::move(inner)), spec_(spec) {
  if (!(spec_.burst_probability >= 0.0 && spec_.burst_probability <= 1.0))
    throw std::invalid_argument("dropout: burst_probability must be in [0, 1], got " +
                                std::to_string(spec_.burst_probability));
  if (spec_.burst_samples < 1)
    throw std::invalid_argument("dropout: burst_samples must be >= 1, got " +
                                std::to_string(spec_.burst_samples));
  if (spec_.window_samples < 0)
    throw std::invalid_argument("dropout: window_samples must be >= 0, got " +
                                std::to_string(spec_.window_samples));
  DropoutPlant::Reset();
}

void DropoutPlant::Reset() {
  inner_->Reset();
  rng_.seed(spec_.seed);
  uniform_.reset();
  n_ = 0;
  burst_left_ = 0;
  dropped_total_ = 0;
  last_good_ = inner_->Output();
  Decide();
}

void DropoutPlant::Decide() noexcept {
  bool in_burst = false;
  if (burst_left_ > 0) {
    --burst_left_;
    in_burst = true;
  } else if (spec_.burst_probability > 0.0 && uniform_(rng_) < spec_.burst_probability) {
    burst_left_ = spec_.burst_samples - 1;
    in_burst = true;
  }
  const bool in_window = spec_.window_start_sample >= 0 && n_ >= spec_.window_start_sample &&
                         n_ - spec_.window_start_sample < spec_.window_samples;
  dropped_now_ = in_burst || in_window;
  if (dropped_now_)
    ++dropped_total_;
  else
    last_good_ = inner_->Output();
}

double DropoutPlant::Output() const noexcept {
  if (!dropped_now_) return inner_->Output();
  switch (spec_.kind) {
    case DropoutKind::kNaN:
      return std::numeric_limits<double>::quiet_NaN();
    case DropoutKind::kInf:
      return std::numeric_limits<double>::infinity();
    case DropoutKind::kStale:
      break;
  }
  return last_good_;
}

double DropoutPlant::Step(double u) noexcept {
  const double y = Output();
  inner_->Step(u);
  ++n_;
  Decide();
  return y;
}

JitteredPlant::JitteredPlant(std::unique_ptr<Plant> inner, JitterSpec spec)
    : PlantDecorator(std::move(inner)), spec_(spec) {
  const double ts = inner_->sample_period_s();
  if (!(spec_.sensor_max_s >= 0.0 && spec_.sensor_max_s <= ts))
    throw std::invalid_argument("jitter: sensor_max_s must be in [0, " + std::to_string(ts) +
                                "] (one sample period), got " + std::to_string(spec_.sensor_max_s));
  if (!(spec_.actuator_max_s >= 0.0 && spec_.actuator_max_s <= ts))
    throw std::invalid_argument("jitter: actuator_max_s must be in [0, " + std::to_string(ts) +
                                "] (one sample period), got " +
                                std::to_string(spec_.actuator_max_s));
  sensor_max_ = spec_.sensor_max_s / ts;
  actuator_max_ = spec_.actuator_max_s / ts;
  JitteredPlant::Reset();
}

void JitteredPlant::Reset() {
  inner_->Reset();
  rng_.seed(spec_.seed);
  uniform_.reset();
  y_prev_ = inner_->Output();  // at rest before n = 0
  u_prev_ = 0.0;
  a_ = sensor_max_ * uniform_(rng_);
}

double JitteredPlant::Output() const noexcept {
  return (1.0 - a_) * inner_->Output() + a_ * y_prev_;
}

double JitteredPlant::Step(double u) noexcept {
  const double y = Output();
  const double b = actuator_max_ * uniform_(rng_);
  y_prev_ = inner_->Output();
  inner_->Step((1.0 - b) * u + b * u_prev_);
  u_prev_ = u;
  a_ = sensor_max_ * uniform_(rng_);
  return y;
}

std::unique_ptr<Plant> WithDropout(std::unique_ptr<Plant> p, DropoutSpec s) {
  return std::make_unique<DropoutPlant>(std::move(p), s);
}
std::unique_ptr<Plant> WithJitter(std::unique_ptr<Plant> p, JitterSpec s) {
  return std::make_unique<JitteredPlant>(std::move(p), s);
}

}  // namespace rcbench
