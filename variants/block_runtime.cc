#include "variants/block_runtime.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace rcbench {

BlockFilter::BlockFilter(const TransferFunction& g_in) {
  g_in.Validate();
  TransferFunction g = g_in.Normalized();
  g.num = PolyTrim(g.num);
  g.den = PolyTrim(g.den);
  // Leading zeros of the numerator are delay.
  std::size_t lead = 0;
  while (lead + 1 < g.num.size() && g.num[lead] == 0.0) ++lead;
  const int delay = g.delay + static_cast<int>(lead);
  if (delay < 0) {
    std::ostringstream os;
    os << "BlockFilter: total delay " << delay
       << " < 0 (a lead) cannot be realised by a block; allowed: >= 0";
    throw std::invalid_argument(os.str());
  }
  const Poly num(g.num.begin() + static_cast<long>(lead), g.num.end());
  if (g.den.size() == 1) {
    if (num.size() == 1) {
      gain_ = num[0];
      kind_ = delay == 0 ? Kind::kGain : Kind::kDelay;
      if (delay > 0) {
        delay_.emplace(static_cast<std::size_t>(delay));
        state_bytes_ = 2 * (static_cast<std::size_t>(delay) + 1) * sizeof(double);
      }
    } else {
      kind_ = Kind::kFir;
      fir_.emplace(num);
      state_bytes_ = fir_->state_bytes();
      if (delay > 0) {
        delay_.emplace(static_cast<std::size_t>(delay));
        state_bytes_ += 2 * (static_cast<std::size_t>(delay) + 1) * sizeof(double);
      }
    }
  } else {
    kind_ = Kind::kIir;
    SosDesign sos = SosFromTransferFunction(g);
    const std::size_t sections = sos.sections.size();
    const std::size_t sos_delay = static_cast<std::size_t>(std::max(sos.delay, 0));
    sos_.emplace(std::move(sos));
    state_bytes_ = sections * 2 * sizeof(double) + 2 * (sos_delay + 1) * sizeof(double);
  }
}

double BlockFilter::Step(double x) noexcept {
  switch (kind_) {
    case Kind::kGain:
      return gain_ * x;
    case Kind::kDelay:
      return gain_ * delay_->Step(x);
    case Kind::kFir: {
      const double y = fir_->Step(x);
      return delay_ ? delay_->Step(y) : y;
    }
    case Kind::kIir:
      return sos_->Step(x);
  }
  return 0.0;
}

void BlockFilter::Reset() noexcept {
  if (delay_) delay_->Reset();
  if (fir_) fir_->Reset();
  if (sos_) sos_->Reset();
}

MemoryFir::MemoryFir(std::span<const double> taps, FirPrecision precision,
                     std::size_t phase_copies) {
  if (precision == FirPrecision::kFloat)
    single_.emplace(taps);
  else
    double_.emplace(taps, phase_copies);
}

void CheckFiniteTaps(const std::vector<double>& taps, const std::string& what) {
  for (std::size_t k = 0; k < taps.size(); ++k)
    if (!std::isfinite(taps[k])) {
      std::ostringstream os;
      os << what << ": tap " << k << " is " << taps[k]
         << " (a coefficient over den[0] overflows); allowed: finite taps";
      throw std::invalid_argument(os.str());
    }
}

ActuatorLimits ActuatorLimits::Checked(double u_min_v, double u_max_v) {
  if (!(u_min_v < u_max_v)) {
    std::ostringstream os;
    os << "actuator limits u_min_v = " << u_min_v << ", u_max_v = " << u_max_v
       << ": need u_min_v < u_max_v";
    throw std::invalid_argument(os.str());
  }
  return {u_min_v, u_max_v};
}

ActuatorLimits ActuatorLimits::FromDesign(const ControllerDesign& d) {
  const ActuatorLimits none;
  return Checked(d.Gain("u_min_v", none.u_min_v), d.Gain("u_max_v", none.u_max_v));
}

void SetActuatorLimits(ControllerDesign& d, double u_min_v, double u_max_v) {
  ActuatorLimits::Checked(u_min_v, u_max_v);
  if (std::isfinite(u_min_v)) d.gains["u_min_v"] = u_min_v;
  if (std::isfinite(u_max_v)) d.gains["u_max_v"] = u_max_v;
}

}  // namespace rcbench
