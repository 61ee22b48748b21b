#include "plant/decorators.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rcbench {

PlantDecorator::PlantDecorator(std::unique_ptr<Plant> inner) : inner_(std::move(inner)) {
  if (!inner_) throw std::invalid_argument("plant decorator: inner plant is null");
}

NoisyPlant::NoisyPlant(std::unique_ptr<Plant> inner, NoiseSpec spec)
    : PlantDecorator(std::move(inner)), spec_(spec), rng_(spec.seed) {
  if (!(spec_.std_um >= 0.0) || !std::isfinite(spec_.std_um))
    throw std::invalid_argument("noise: std_um must be >= 0 and finite");
  NoisyPlant::Reset();
}

void NoisyPlant::Reset() {
  inner_->Reset();
  rng_.seed(spec_.seed);
  normal_.reset();
  y_ = inner_->Output() + spec_.std_um * normal_(rng_);
}

double NoisyPlant::Step(double u) noexcept {
  const double y = y_;
  inner_->Step(u);
  y_ = inner_->Output() + spec_.std_um * normal_(rng_);
  return y;
}

namespace {
double Quantize(double v, double lsb) { return lsb > 0.0 ? lsb * std::nearbyint(v / lsb) : v; }
}  // namespace

QuantizedPlant::QuantizedPlant(std::unique_ptr<Plant> inner, QuantizationSpec spec)
    : PlantDecorator(std::move(inner)), spec_(spec) {
  if (!(spec_.output_lsb_um >= 0.0 && std::isfinite(spec_.output_lsb_um)) ||
      !(spec_.input_lsb_v >= 0.0 && std::isfinite(spec_.input_lsb_v)))
    throw std::invalid_argument(
        "quantization: output_lsb_um and input_lsb_v must be finite and >= 0 (0 = off), got " +
        std::to_string(spec_.output_lsb_um) + " and " + std::to_string(spec_.input_lsb_v));
}

double QuantizedPlant::Output() const noexcept {
  return Quantize(inner_->Output(), spec_.output_lsb_um);
}

double QuantizedPlant::Step(double u) noexcept {
  const double y = Output();
  inner_->Step(Quantize(u, spec_.input_lsb_v));
  return y;
}

SaturatedPlant::SaturatedPlant(std::unique_ptr<Plant> inner, SaturationSpec spec)
    : PlantDecorator(std::move(inner)), spec_(spec) {
  if (!(spec_.min_v < spec_.max_v)) throw std::invalid_argument("saturation: need min_v < max_v");
}

double SaturatedPlant::Step(double u) noexcept {
  double v = u;
  if (v > spec_.max_v || v < spec_.min_v || std::isnan(v)) {
    ++saturated_;
    v = std::isnan(v) ? 0.0 : std::min(std::max(v, spec_.min_v), spec_.max_v);
  }
  return inner_->Step(v);
}

void SaturatedPlant::Reset() {
  inner_->Reset();
  saturated_ = 0;
}

HysteresisPlant::HysteresisPlant(std::unique_ptr<Plant> inner, HysteresisSpec spec)
    : PlantDecorator(std::move(inner)), spec_(spec) {
  if (!(spec_.d > 0.0) || !(spec_.alpha >= 0.0 && spec_.alpha < 1.0) || !(spec_.beta > 0.0) ||
      !(std::abs(spec_.gamma) <= spec_.beta))
    throw std::invalid_argument(
        "hysteresis: need d > 0, alpha in [0, 1), beta > 0 and |gamma| <= beta");
}

void HysteresisPlant::Reset() {
  inner_->Reset();
  u_prev_ = 0.0;
  h_ = 0.0;
}

namespace {
// The Bouc-Wen state after u moves by du, exact for u linear between samples: the model is
// rate independent, so along v = |du| it is the linear ODE dh/dv = s alpha d - k h with
// s = sign(du) and k = beta + gamma s sign(h), piecewise in the sign of h. (An explicit
// Euler step, h += dh, diverges once beta |du| > 2: h grew by |1 - (beta - gamma) |du||
// per sample under a +-3 V alternating input and overflowed after ~2000 samples.)
double BoucWenAdvance(double h, double du, const HysteresisSpec& p) {
  if (!(du != 0.0)) return h;
  const double s = du > 0.0 ? 1.0 : -1.0;
  const double a = s * p.alpha * p.d;  // drives h towards sign s
  double v = std::abs(du);
  auto rate = [&](double sign_h) { return p.beta + p.gamma * s * sign_h; };  // >= 0
  if (h != 0.0 && (h > 0.0) != (s > 0.0) && a != 0.0) {
    // h opposes the motion: it reaches 0 after v0, then continues in the other region.
    const double k = rate(h > 0.0 ? 1.0 : -1.0);
    const double v0 = k > 0.0 ? std::log1p(-h * k / a) / k : -h / a;
    if (!(v0 < v)) {
      return k > 0.0 ? h - (a / k - h) * std::expm1(-k * v) : h + a * v;
    }
    h = 0.0;
    v -= v0;
  }
  const double sign_h = h != 0.0 ? (h > 0.0 ? 1.0 : -1.0) : s;
  const double k = rate(sign_h);
  return k > 0.0 ? h - (a / k - h) * std::expm1(-k * v) : h + a * v;
}
}  // namespace

double HysteresisPlant::Step(double u) noexcept {
  h_ = BoucWenAdvance(h_, u - u_prev_, spec_);
  u_prev_ = u;
  return inner_->Step(spec_.d * u - h_);
}

std::unique_ptr<Plant> WithNoise(std::unique_ptr<Plant> p, NoiseSpec s) {
  return std::make_unique<NoisyPlant>(std::move(p), s);
}
std::unique_ptr<Plant> WithQuantization(std::unique_ptr<Plant> p, QuantizationSpec s) {
  return std::make_unique<QuantizedPlant>(std::move(p), s);
}
std::unique_ptr<Plant> WithSaturation(std::unique_ptr<Plant> p, SaturationSpec s) {
  return std::make_unique<SaturatedPlant>(std::move(p), s);
}
std::unique_ptr<Plant> WithHysteresis(std::unique_ptr<Plant> p, HysteresisSpec s) {
  return std::make_unique<HysteresisPlant>(std::move(p), s);
}

}  // namespace rcbench
