// Discrete LTI plant from a state space (no feedthrough allowed) or a transfer function.
//   LtiPlant p(ToStateSpace(g));  double y = p.Step(u);
#pragma once

#include <Eigen/Dense>

#include "core/state_space.h"
#include "plant/plant.h"

namespace rcbench {

class LtiPlant final : public Plant {
 public:
  // Throws std::invalid_argument if D != 0 (feedthrough) or the matrices do not conform.
  explicit LtiPlant(StateSpace sys);
  explicit LtiPlant(const TransferFunction& g);  // requires relative delay >= 1

  void Reset() override;
  double Output() const noexcept override { return y_; }
  double Step(double u) noexcept override;
  std::complex<double> ResponseAtHz(double f) const override { return sys_.AtHz(f); }
  double sample_period_s() const override { return sys_.sample_period_s; }
  std::unique_ptr<Plant> Clone() const override { return std::make_unique<LtiPlant>(*this); }
  const StateSpace& model() const { return sys_; }

 private:
  StateSpace sys_;
  Eigen::VectorXd x_, scratch_;
  double y_ = 0.0;
};

}  // namespace rcbench
