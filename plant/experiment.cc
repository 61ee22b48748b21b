#include "plant/experiment.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "plant/decorators.h"
#include "plant/lti_plant.h"
#include "plant/modal_plant.h"

namespace rcbench {
namespace {

double SpectralRadiusOf(const Eigen::MatrixXd& a) {
  if (a.rows() == 0) return 0.0;
  return a.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

std::optional<LinearTransient> LinearTransientOf(const Plant& plant) {
  const Plant* p = &plant;
  while (const auto* d = dynamic_cast<const PlantDecorator*>(p)) p = &d->inner();
  const Eigen::MatrixXd* a = nullptr;
  if (const auto* m = dynamic_cast<const ModalPlant*>(p)) a = &m->model().a;
  if (const auto* l = dynamic_cast<const LtiPlant*>(p)) a = &l->model().a;
  if (!a) return std::nullopt;
  return LinearTransient{SpectralRadiusOf(*a), static_cast<int>(a->rows())};
}

int TransientPeriods(double r, int period_samples, double tol, int states) {
  if (!(tol > 0.0 && tol < 1.0))
    throw std::invalid_argument("TransientPeriods: tolerance = " + std::to_string(tol) +
                                " outside (0, 1)");
  if (period_samples < 1) throw std::invalid_argument("TransientPeriods: period_samples < 1");
  if (states < 0) throw std::invalid_argument("TransientPeriods: states < 0");
  if (!(r >= 0.0 && r < 1.0))
    throw std::invalid_argument("TransientPeriods: pole radius = " + std::to_string(r) +
                                " must be in [0, 1) (a steady state must exist)");
  // n samples first: a delay chain (z^-d, nilpotent) still holds the initial state until it
  // has shifted out, and r^k bounds the decay only after that. In double, saturated before
  // the cast: r within 1e-12 of 1 (zeta ~ 1e-12) asks for ~1e11 periods, beyond int, and
  // the cast of such a value is undefined.
  const double decay_samples = r == 0.0 ? 0.0 : std::log(tol) / std::log(r);
  const double periods = std::max(1.0, std::ceil((states + decay_samples) / period_samples));
  return periods >= static_cast<double>(std::numeric_limits<int>::max())
             ? std::numeric_limits<int>::max()
             : static_cast<int>(periods);
}

ExperimentData RunPeriodicExperiment(Plant& plant, std::span<const double> period,
                                     const ExperimentSpec& spec) {
  if (period.empty()) throw std::invalid_argument("RunPeriodicExperiment: empty period");
  if (spec.periods < 1)
    throw std::invalid_argument("RunPeriodicExperiment: periods = " + std::to_string(spec.periods) +
                                " must be >= 1");
  const int n = static_cast<int>(period.size());
  int p0 = spec.discard_periods;
  if (p0 < 0) {
    const std::optional<LinearTransient> lt = LinearTransientOf(plant);
    if (!lt)
      throw std::invalid_argument(
          "RunPeriodicExperiment: the plant's poles are unknown; set discard_periods >= 0");
    p0 = std::min(TransientPeriods(lt->pole_radius, n, spec.transient_tolerance, lt->states),
                  spec.max_discard_periods);
  }
  ExperimentData d;
  d.period_samples = n;
  d.periods = spec.periods;
  d.discard_periods = p0;
  d.sample_period_s = plant.sample_period_s();
  d.u.resize(static_cast<std::size_t>(n) * spec.periods);
  d.y.resize(d.u.size());
  plant.Reset();
  for (long i = 0; i < static_cast<long>(p0) * n; ++i) plant.Step(period[i % n]);
  for (std::size_t i = 0; i < d.u.size(); ++i) {
    d.u[i] = period[i % n];
    d.y[i] = plant.Step(d.u[i]);
  }
  return d;
}

}  // namespace rcbench
