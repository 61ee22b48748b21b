#include "plant/sensor.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/format.h"

namespace rcbench {
namespace {

[[noreturn]] void Bad(const std::string& field, double v, const std::string& range) {
  throw std::invalid_argument("sensor chain: " + field + " = " + FormatSignificant(v, 10) +
                              ", allowed " + range);
}

}  // namespace

double NoiseBandwidthHz(double bandwidth_hz, const std::vector<double>& poles_hz) {
  if (!(bandwidth_hz > 0.0 && std::isfinite(bandwidth_hz)))
    Bad("sensor_bandwidth_hz", bandwidth_hz, "finite > 0");
  for (double p : poles_hz)
    if (!(p > 0.0 && std::isfinite(p))) Bad("anti_alias_poles_hz", p, "finite > 0");
  auto gain2 = [&](double f) {
    double g = 1.0 / (1.0 + (f / bandwidth_hz) * (f / bandwidth_hz));
    for (double p : poles_hz) g /= 1.0 + (f / p) * (f / p);
    return g;
  };
  // f = b t / (1 - t), df = b / (1 - t)^2 dt; the integrand vanishes at t = 1 like
  // (1 - t)^(2 order - 2), which Simpson's rule integrates to the tolerance on this grid.
  constexpr int kIntervals = 200000;  // even
  const double b = bandwidth_hz;
  auto integrand = [&](double t) {
    if (t >= 1.0) return poles_hz.empty() ? b : 0.0;  // the limit t -> 1
    const double f = b * t / (1.0 - t);
    return gain2(f) * b / ((1.0 - t) * (1.0 - t));
  };
  const double h = 1.0 / kIntervals;
  double s = integrand(0.0) + integrand(1.0);
  for (int i = 1; i < kIntervals; ++i) s += (i % 2 ? 4.0 : 2.0) * integrand(i * h);
  return s * h / 3.0;
}

SensorNoise SensorNoiseOf(const SensorChainSpec& c) {
  if (!(c.sensor_noise_density_um_per_rthz >= 0.0 &&
        std::isfinite(c.sensor_noise_density_um_per_rthz)))
    Bad("sensor_noise_density_um_per_rthz", c.sensor_noise_density_um_per_rthz, "finite >= 0");
  if (!(c.amplifier_noise_density_v_per_rthz >= 0.0 &&
        std::isfinite(c.amplifier_noise_density_v_per_rthz)))
    Bad("amplifier_noise_density_v_per_rthz", c.amplifier_noise_density_v_per_rthz, "finite >= 0");
  if (!(c.sensitivity_um_per_v > 0.0 && std::isfinite(c.sensitivity_um_per_v)))
    Bad("sensitivity_um_per_v", c.sensitivity_um_per_v, "finite > 0");
  if (c.adc_bits < 1 || c.adc_bits > 32) Bad("adc_bits", c.adc_bits, "[1, 32]");
  if (!(c.adc_span_v > 0.0 && std::isfinite(c.adc_span_v)))
    Bad("adc_span_v", c.adc_span_v, "finite > 0");
  SensorNoise n;
  n.noise_bandwidth_hz = NoiseBandwidthHz(c.sensor_bandwidth_hz, c.anti_alias_poles_hz);
  const double root_bw = std::sqrt(n.noise_bandwidth_hz);
  n.sensor_sigma_um = c.sensor_noise_density_um_per_rthz * root_bw;
  n.amplifier_sigma_um = c.amplifier_noise_density_v_per_rthz * c.sensitivity_um_per_v * root_bw;
  n.sigma_um = std::hypot(n.sensor_sigma_um, n.amplifier_sigma_um);
  n.adc_lsb_um = c.adc_span_v * c.sensitivity_um_per_v / std::ldexp(1.0, c.adc_bits);
  n.total_rms_um = std::sqrt(n.sigma_um * n.sigma_um + n.adc_lsb_um * n.adc_lsb_um / 12.0);
  return n;
}

}  // namespace rcbench
