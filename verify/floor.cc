#include "verify/floor.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/fft.h"

namespace rcbench {
namespace {

using CMat = Eigen::MatrixXcd;

Complex SensitivityFrom(const LoopModel& loop, const std::vector<Complex>& g) {
  const int k = static_cast<int>(g.size());
  CMat a = CMat::Identity(k, k);
  Eigen::VectorXcd b(k);
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) a(i, j) -= g[i] * loop.m(i, j);
    b(i) = g[i] * loop.ext(i);
  }
  Eigen::PartialPivLU<CMat> lu(a);
  const Eigen::VectorXcd yb = lu.solve(b);
  const Complex s = 1.0 - yb(0);
  return std::isfinite(s.real()) && std::isfinite(s.imag()) ? s : Complex(0.0);
}

double Range(const std::vector<double>& r) {
  const auto [lo, hi] = std::minmax_element(r.begin(), r.end());
  return *hi - *lo;
}

std::vector<Complex> PeriodDft(const std::vector<double>& r) {
  const int n = static_cast<int>(r.size());
  RealFft fft(n);
  std::vector<Complex> x(n / 2 + 1);
  fft.Forward(r, x);
  return x;
}

double Weight(int k, int n) { return (k == 0 || 2 * k == n) ? 1.0 : 2.0; }

}  // namespace

Complex SensitivityAt(const LoopModel& loop, double w) {
  std::vector<Complex> g;
  for (const LoopBlock& b : loop.blocks) g.push_back(b.tf.AtOmega(w));
  return SensitivityFrom(loop, g);
}

TrackingFloor ComputeTrackingFloor(const std::vector<double>& r, const TransferFunction& plant,
                                   const NoiseModel& noise) {
  if (r.size() < 2) throw std::invalid_argument("ComputeTrackingFloor: period below 2 samples");
  if (!(noise.sensor_std_um >= 0) || !(noise.adc_lsb_um >= 0))
    throw std::invalid_argument("noise levels must be >= 0");
  const int n = static_cast<int>(r.size());
  TrackingFloor f;
  f.noise_floor_um = std::sqrt(noise.sensor_std_um * noise.sensor_std_um +
                               noise.adc_lsb_um * noise.adc_lsb_um / 12.0);
  const std::vector<Complex> x = PeriodDft(r);
  const std::vector<Complex> g = UniformResponse(plant, n);
  double gmax = 0;
  for (auto z : g)
    if (std::isfinite(std::abs(z))) gmax = std::max(gmax, std::abs(z));
  double ms = 0;  // mean square over one period (Parseval)
  for (int k = 1; k <= n / 2; ++k)
    if (std::abs(g[k]) < kUnreachableGainRel * gmax)
      ms += Weight(k, n) * std::norm(x[k]) / (double(n) * n);
  f.unreachable_um = std::sqrt(ms);
  f.floor_um = std::hypot(f.noise_floor_um, f.unreachable_um);
  f.range_um = Range(r);
  f.floor_pct = f.range_um > 0 ? 100.0 * f.floor_um / f.range_um : 0.0;
  return f;
}

PredictedTracking PredictTracking(const LoopModel& loop, const std::vector<double>& r,
                                  const NoiseModel& noise) {
  const int n = static_cast<int>(r.size());
  if (n < 2) throw std::invalid_argument("PredictTracking: period below 2 samples");
  PredictedTracking p;
  const std::vector<Complex> x = PeriodDft(r);
  // Harmonics: UniformResponse on the N-point grid is exactly omega_k = 2 pi k / N.
  std::vector<std::vector<Complex>> hr;
  for (const LoopBlock& b : loop.blocks) hr.push_back(UniformResponse(b.tf, n));
  double ms = 0;
  std::vector<Complex> g(loop.blocks.size());
  constexpr double kDcOffsetRad = 1e-7;  // DC is evaluated just off z = 1 (integrators)
  for (int k = 0; k <= n / 2; ++k) {
    if (std::norm(x[k]) == 0.0) continue;
    Complex s;
    if (k == 0) {
      s = SensitivityAt(loop, kDcOffsetRad);
    } else {
      for (size_t i = 0; i < g.size(); ++i) g[i] = hr[i][k];
      s = SensitivityFrom(loop, g);
    }
    ms += Weight(k, n) * std::norm(s * x[k]) / (double(n) * n);
  }
  p.periodic_rms_um = std::sqrt(ms);
  const int m = GridSizeFor(LongestBlockSpan(loop), 16, 4096);
  std::vector<std::vector<Complex>> gr;
  for (const LoopBlock& b : loop.blocks) gr.push_back(UniformResponse(b.tf, m));
  double acc = 0;
  int used = 0;
  for (int k = 1; k < m / 2; ++k) {  // open interval; both halves by symmetry
    for (size_t i = 0; i < g.size(); ++i) g[i] = gr[i][k];
    const Complex s = SensitivityFrom(loop, g);
    acc += std::norm(s);
    ++used;
  }
  p.sensitivity_h2_sq = acc / used;
  const double var =
      noise.sensor_std_um * noise.sensor_std_um + noise.adc_lsb_um * noise.adc_lsb_um / 12.0;
  p.noise_rms_um = std::sqrt(var * p.sensitivity_h2_sq);
  p.e_rms_um = std::hypot(p.periodic_rms_um, p.noise_rms_um);
  const double range = Range(r);
  p.e_rms_pct = range > 0 ? 100.0 * p.e_rms_um / range : 0.0;
  return p;
}

}  // namespace rcbench
