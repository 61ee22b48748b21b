#include "plant/modal_plant.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rcbench {

void ValidateModalSpec(const ModalSpec& s) {
  if (!(s.sample_period_s > 0.0) || !std::isfinite(s.sample_period_s))
    throw std::invalid_argument("modal plant: sample_period_s must be > 0");
  if (s.modes.empty()) throw std::invalid_argument("modal plant: modes must not be empty");
  const double nyquist = 0.5 / s.sample_period_s;
  for (size_t i = 0; i < s.modes.size(); ++i) {
    const auto& m = s.modes[i];
    const std::string f = "modes[" + std::to_string(i) + "]";
    if (!(m.freq_hz > 0.0) || !std::isfinite(m.freq_hz))
      throw std::invalid_argument("modal plant: " + f + ".freq_hz must be > 0");
    if (!(m.zeta >= 0.0 && m.zeta < 1.0))
      throw std::invalid_argument("modal plant: " + f + ".zeta must be in [0, 1)");
    if (!std::isfinite(m.dc_gain))
      throw std::invalid_argument("modal plant: " + f + ".dc_gain must be finite");
    (void)nyquist;  // modes above Nyquist are allowed (they alias, as in reality)
  }
  for (size_t i = 0; i < s.filter_poles_hz.size(); ++i)
    if (!(s.filter_poles_hz[i] > 0.0) || !std::isfinite(s.filter_poles_hz[i]))
      throw std::invalid_argument("modal plant: filter_poles_hz[" + std::to_string(i) +
                                  "] must be > 0");
  if (s.delay_samples < 0 || s.delay_samples > 1000)
    throw std::invalid_argument("modal plant: delay_samples must be in [0, 1000]");
}

ContinuousStateSpace ModalContinuous(const ModalSpec& s) {
  ValidateModalSpec(s);
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  ContinuousStateSpace sys =
      SecondOrderMode(kTwoPi * s.modes[0].freq_hz, s.modes[0].zeta, s.modes[0].dc_gain);
  for (size_t i = 1; i < s.modes.size(); ++i)
    sys = ParallelCt(
        sys, SecondOrderMode(kTwoPi * s.modes[i].freq_hz, s.modes[i].zeta, s.modes[i].dc_gain));
  for (double fp : s.filter_poles_hz) sys = SeriesCt(sys, FirstOrderLowPass(kTwoPi * fp));
  return sys;
}

StateSpace ModalDiscrete(const ModalSpec& s) {
  return AddInputDelay(DiscretizeZoh(ModalContinuous(s), s.sample_period_s), s.delay_samples);
}

ModalPlant::ModalPlant(ModalSpec spec) : spec_(std::move(spec)), lti_(ModalDiscrete(spec_)) {}

}  // namespace rcbench
