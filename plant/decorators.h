// Plant decorators: each wraps another plant and keeps its linear frequency response.
//   auto p = WithNoise(std::make_unique<ModalPlant>(spec), {.std_um = 1e-3, .seed = 7});
//   p = WithSaturation(std::move(p), {-10.0, 10.0});
// Output-side decorators (noise, quantisation) alter what the sensor reports; input-side
// ones (saturation, hysteresis) alter what the actuator receives.
#pragma once

#include <cstdint>
#include <memory>
#include <random>

#include "plant/plant.h"

namespace rcbench {

class PlantDecorator : public Plant {
 public:
  explicit PlantDecorator(std::unique_ptr<Plant> inner);
  PlantDecorator(const PlantDecorator& o) : inner_(o.inner_->Clone()) {}
  void Reset() override { inner_->Reset(); }
  double Output() const noexcept override { return inner_->Output(); }
  double Step(double u) noexcept override { return inner_->Step(u); }
  std::complex<double> ResponseAtHz(double f) const override { return inner_->ResponseAtHz(f); }
  double sample_period_s() const override { return inner_->sample_period_s(); }
  const Plant& inner() const { return *inner_; }

 protected:
  std::unique_ptr<Plant> inner_;
};

struct NoiseSpec {
  double std_um = 0.0;  // white Gaussian sensor noise, standard deviation, >= 0
  std::uint64_t seed = 1;
};

class NoisyPlant final : public PlantDecorator {
 public:
  NoisyPlant(std::unique_ptr<Plant> inner, NoiseSpec spec);
  void Reset() override;
  double Output() const noexcept override { return y_; }
  double Step(double u) noexcept override;
  std::unique_ptr<Plant> Clone() const override { return std::make_unique<NoisyPlant>(*this); }

 private:
  NoiseSpec spec_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  double y_ = 0.0;
};

struct QuantizationSpec {
  double output_lsb_um = 0.0;  // ADC step at the sensor, >= 0 (0 = none)
  double input_lsb_v = 0.0;    // DAC step at the actuator, >= 0 (0 = none)
};

class QuantizedPlant final : public PlantDecorator {
 public:
  QuantizedPlant(std::unique_ptr<Plant> inner, QuantizationSpec spec);
  double Output() const noexcept override;
  double Step(double u) noexcept override;
  std::unique_ptr<Plant> Clone() const override { return std::make_unique<QuantizedPlant>(*this); }

 private:
  QuantizationSpec spec_;
};

struct SaturationSpec {
  double min_v = -10.0;  // actuator input limits, min_v < max_v
  double max_v = 10.0;
};

class SaturatedPlant final : public PlantDecorator {
 public:
  SaturatedPlant(std::unique_ptr<Plant> inner, SaturationSpec spec);
  double Step(double u) noexcept override;
  std::unique_ptr<Plant> Clone() const override { return std::make_unique<SaturatedPlant>(*this); }
  // Samples clipped since the last Reset().
  long saturated_samples() const { return saturated_; }
  void Reset() override;

 private:
  SaturationSpec spec_;
  long saturated_ = 0;
};

// Rate-independent Bouc-Wen hysteresis at the actuator input (Rakotondrabe, IEEE T-ASE
// 8(2), 2011, "Bouc-Wen modeling ... in piezoelectric actuators"):
//   v = d u - h,   dh = alpha d du - beta |du| h - gamma du |h|
// integrated per sample on du = u[n] - u[n-1] (exact in the limit of small steps).
struct HysteresisSpec {
  double d = 1.0;       // static gain, > 0 (kept 1 so the linear part is unchanged)
  double alpha = 0.25;  // hysteresis amplitude, [0, 1)
  double beta = 0.6;    // 1/V, > 0: shape of the loop
  double gamma = 0.2;   // 1/V, |gamma| <= beta for a bounded loop
};

class HysteresisPlant final : public PlantDecorator {
 public:
  HysteresisPlant(std::unique_ptr<Plant> inner, HysteresisSpec spec);
  void Reset() override;
  double Step(double u) noexcept override;
  std::unique_ptr<Plant> Clone() const override { return std::make_unique<HysteresisPlant>(*this); }

 private:
  HysteresisSpec spec_;
  double u_prev_ = 0.0, h_ = 0.0;
};

std::unique_ptr<Plant> WithNoise(std::unique_ptr<Plant> p, NoiseSpec s);
std::unique_ptr<Plant> WithQuantization(std::unique_ptr<Plant> p, QuantizationSpec s);
std::unique_ptr<Plant> WithSaturation(std::unique_ptr<Plant> p, SaturationSpec s);
std::unique_ptr<Plant> WithHysteresis(std::unique_ptr<Plant> p, HysteresisSpec s);

}  // namespace rcbench
