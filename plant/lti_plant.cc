#include "plant/lti_plant.h"

#include <stdexcept>

namespace rcbench {

LtiPlant::LtiPlant(StateSpace sys) : sys_(std::move(sys)) {
  const int n = sys_.order();
  if (sys_.b.rows() != n || sys_.b.cols() != 1 || sys_.c.rows() != 1 || sys_.c.cols() != n ||
      sys_.d.size() != 1)
    throw std::invalid_argument("LtiPlant: matrices do not conform to a SISO state space");
  if (sys_.d(0, 0) != 0.0)
    throw std::invalid_argument("LtiPlant: D must be 0 (a plant has no feedthrough)");
  x_ = Eigen::VectorXd::Zero(n);
  scratch_ = Eigen::VectorXd::Zero(n);
}

namespace {
StateSpace CausalRealisation(const TransferFunction& g) {
  if (g.RelativeDelay() < 1)
    throw std::invalid_argument("LtiPlant: transfer function needs a delay of at least one sample");
  return ToStateSpace(g);
}
}  // namespace

LtiPlant::LtiPlant(const TransferFunction& g) : LtiPlant(CausalRealisation(g)) {}

void LtiPlant::Reset() {
  x_.setZero();
  y_ = 0.0;
}

double LtiPlant::Step(double u) noexcept {
  const double y = y_;
  scratch_.noalias() = sys_.a * x_;
  scratch_ += sys_.b.col(0) * u;
  x_.swap(scratch_);
  y_ = sys_.c.row(0).dot(x_);
  return y;
}

}  // namespace rcbench
