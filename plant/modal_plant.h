// A continuous modal model of a piezo stage: a sum of lightly damped modes, in series
// with real-pole sensor / anti-alias filters, an integer sample delay, discretised by
// zero-order hold. The physical parameters are kept; the discrete model is exact
// (matrix exponential of the block-diagonal modal form, no polynomial round-trip).
//   ModalSpec s{.modes = {{509.0, 0.0045, 1.9}}, .sample_period_s = 1e-4};
//   ModalPlant p(s);
#pragma once

#include <vector>

#include "core/state_space.h"
#include "plant/lti_plant.h"

namespace rcbench {

struct Mode {
  double freq_hz;  // undamped natural frequency, > 0
  double zeta;     // damping ratio, [0, 1)
  double dc_gain;  // static contribution of this mode, um/V (sign sets the residue sign)
};

struct ModalSpec {
  std::vector<Mode> modes;              // at least one
  std::vector<double> filter_poles_hz;  // real poles of the sensor/anti-alias chain, > 0
  int delay_samples = 0;                // computation/converter latency, >= 0
  double sample_period_s = 1e-4;        // > 0
};

ContinuousStateSpace ModalContinuous(const ModalSpec& spec);
// ZOH discretisation plus delay. Throws std::invalid_argument naming the bad field.
StateSpace ModalDiscrete(const ModalSpec& spec);
void ValidateModalSpec(const ModalSpec& spec);

class ModalPlant final : public Plant {
 public:
  explicit ModalPlant(ModalSpec spec);
  void Reset() override { lti_.Reset(); }
  double Output() const noexcept override { return lti_.Output(); }
  double Step(double u) noexcept override { return lti_.Step(u); }
  std::complex<double> ResponseAtHz(double f) const override { return lti_.ResponseAtHz(f); }
  double sample_period_s() const override { return spec_.sample_period_s; }
  std::unique_ptr<Plant> Clone() const override { return std::make_unique<ModalPlant>(*this); }
  const ModalSpec& spec() const { return spec_; }
  const StateSpace& model() const { return lti_.model(); }

 private:
  ModalSpec spec_;
  LtiPlant lti_;
};

}  // namespace rcbench
