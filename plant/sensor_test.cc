#include "plant/sensor.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "plant/presets.h"

namespace rcbench {
namespace {

TEST_CASE("noise bandwidth: closed forms of one and two first-order sections", "[sensor]") {
  constexpr double kPi = std::numbers::pi;
  // One pole: pi/2 fc. Two equal poles: pi/4 fc (the integral of 1/(1+x^2)^2 is pi/4).
  // Poles a, b: (pi/2) a b / (a + b).
  CHECK(NoiseBandwidthHz(1000.0, {}) == Approx(kPi / 2 * 1000.0).epsilon(kNoiseBandwidthRelTol));
  CHECK(NoiseBandwidthHz(4000.0, {4000.0}) ==
        Approx(kPi / 4 * 4000.0).epsilon(kNoiseBandwidthRelTol));
  CHECK(NoiseBandwidthHz(1000.0, {3000.0}) ==
        Approx(kPi / 2 * 1000.0 * 3000.0 / 4000.0).epsilon(kNoiseBandwidthRelTol));
  CHECK_THROWS_WITH(NoiseBandwidthHz(0.0, {}), Catch::Contains("sensor_bandwidth_hz = 0"));
  CHECK_THROWS_WITH(NoiseBandwidthHz(1.0, {-1.0}), Catch::Contains("anti_alias_poles_hz"));
}

TEST_CASE("sensor chain: sigma from density and bandwidth, the DS1104 step", "[sensor]") {
  const SensorChainSpec c = GetPlantPreset("paper-fir-inversion").sensor;
  const SensorNoise n = SensorNoiseOf(c);
  // 16 bits over +-10 V at 2.5 um/V: 50 um / 65536 = 0.763 nm.
  CHECK(n.adc_lsb_um == 50.0 / 65536.0);
  CHECK(
      n.sensor_sigma_um ==
      Approx(c.sensor_noise_density_um_per_rthz * std::sqrt(n.noise_bandwidth_hz)).epsilon(1e-15));
  CHECK(n.amplifier_sigma_um == 0.0);  // none documented
  CHECK(n.sigma_um == n.sensor_sigma_um);
  // The anti-aliasing poles narrow the sensor's own pi/2 * 5 kHz.
  CHECK(n.noise_bandwidth_hz < std::numbers::pi / 2 * c.sensor_bandwidth_hz);
  CHECK(n.noise_bandwidth_hz > 1000.0);
  CHECK(n.total_rms_um ==
        Approx(std::sqrt(n.sigma_um * n.sigma_um + n.adc_lsb_um * n.adc_lsb_um / 12.0))
            .epsilon(1e-15));
  // An amplifier adds in quadrature, referred through the sensitivity.
  SensorChainSpec amp = c;
  amp.amplifier_noise_density_v_per_rthz = 2e-6;  // 2 uV/sqrt(Hz) = 5 pm/sqrt(Hz) at 2.5 um/V
  const SensorNoise na = SensorNoiseOf(amp);
  CHECK(na.amplifier_sigma_um == Approx(n.sensor_sigma_um).epsilon(1e-12));
  CHECK(na.sigma_um == Approx(std::sqrt(2.0) * n.sensor_sigma_um).epsilon(1e-12));
  SensorChainSpec bad = c;
  bad.adc_bits = 0;
  CHECK_THROWS_WITH(SensorNoiseOf(bad),
                    Catch::Contains("adc_bits = 0") && Catch::Contains("[1, 32]"));
  bad = c;
  bad.sensitivity_um_per_v = -2.5;
  CHECK_THROWS_WITH(SensorNoiseOf(bad), Catch::Contains("sensitivity_um_per_v"));
}

TEST_CASE("sensor chain: every stage has one, both papers' stages the same", "[sensor]") {
  for (const std::string& stage : PlantPresetNames()) {
    CAPTURE(stage);
    const PlantPreset p = GetPlantPreset(stage);
    const SensorNoise n = SensorNoiseOf(p.sensor);  // throws for an unset chain
    CHECK(n.sigma_um > 0.0);
    CHECK(n.adc_lsb_um > 0.0);
    CHECK_FALSE(p.sensor_source.empty());
  }
  // One lab, one chain: the anti-aliasing poles are the stage model's own.
  const PlantPreset a = GetPlantPreset("paper-fir-inversion");
  const PlantPreset b = GetPlantPreset("paper-noncausal-fir");
  CHECK(a.sensor.anti_alias_poles_hz == a.spec.filter_poles_hz);
  CHECK(SensorNoiseOf(a.sensor).sigma_um == SensorNoiseOf(b.sensor).sigma_um);
  CHECK(SensorNoiseOf(a.sensor).adc_lsb_um == SensorNoiseOf(b.sensor).adc_lsb_um);
  // hdd-pzt: about 1e-3 units over a 50 kHz first-order bandwidth, 5 / 2^16 units a step.
  const SensorNoise h = SensorNoiseOf(GetPlantPreset("hdd-pzt").sensor);
  CHECK(h.sigma_um == Approx(3.5e-6 * std::sqrt(std::numbers::pi / 2 * 50000.0)).epsilon(1e-9));
  CHECK(h.adc_lsb_um == 5.0 / 65536.0);
}

}  // namespace
}  // namespace rcbench
