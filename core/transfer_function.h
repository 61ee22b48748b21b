// Discrete SISO transfer function G(z) = z^-delay * num(z^-1) / den(z^-1).
// Coefficients ascend in z^-1; delay is an integer number of samples and may be
// negative (a lead z^m, as in paper 002's P1 = z^m1). Frequencies are in Hz.
//   TransferFunction q{{0.1122, 0.1122}, {1.0, -0.7757}, 0, 2e-4};
//   Complex g = q.AtHz(200.0);
#pragma once

#include <complex>
#include <span>
#include <string>
#include <vector>

#include "core/polynomial.h"

namespace rcbench {

struct TransferFunction {
  Poly num{1.0};                 // b0 + b1 z^-1 + ...
  Poly den{1.0};                 // a0 + a1 z^-1 + ...; a0 != 0
  int delay = 0;                 // samples; z^-delay, negative = lead
  double sample_period_s = 1.0;  // > 0

  static TransferFunction Gain(double k, double sample_period_s);
  // z^-samples (samples may be negative).
  static TransferFunction Delay(int samples, double sample_period_s);
  static TransferFunction Fir(std::span<const double> taps, int delay, double sample_period_s);

  // Throws std::invalid_argument naming the field if the coefficients are empty,
  // non-finite, den[0] == 0 or the sample period is not positive.
  void Validate() const;

  // Value at the complex point z.
  Complex AtZ(Complex z) const;
  // Value at e^{j 2 pi f Ts}.
  Complex AtHz(double freq_hz) const;
  // Value at e^{j omega}, omega in rad/sample.
  Complex AtOmega(double omega_rad_per_sample) const;
  std::vector<Complex> Response(std::span<const double> freq_hz) const;

  std::vector<Complex> Poles() const;  // roots of den in z (excluding the delay)
  std::vector<Complex> Zeros() const;  // roots of num in z (excluding the delay)
  double DcGain() const;               // G(1); +-inf at an integrator
  // All poles strictly inside |z| < 1 - margin.
  bool IsStable(double margin = 0.0) const;
  // Number of samples the impulse response takes to appear: delay + leading zeros of num.
  int RelativeDelay() const;
  // Divides num and den by den[0]. Throws std::invalid_argument if a ratio overflows.
  TransferFunction Normalized() const;
};

// a * b.
// |num[i] / den[0]| and |den[i] / den[0]| at most 1e100. A den of degree 200 (100 lightly
// damped modes, the most `verify --plant` takes) grows binomially to ~1e52; products of two
// such polynomials with signals up to 1e12 (the controllers' input limit) stay below
// ~1e215, far from overflow. Model and design files and the five design functions refuse
// larger ones (1e308 passed as finite, then overflowed the stability checks into NaN and a
// controller's state into inf).
inline constexpr double kMaxCoefficientRatio = 1e100;
// Index of the first coefficient above kMaxCoefficientRatio x |den[0]| (num first, then
// den), or -1; *in_den says which polynomial.
int CoefficientAboveScale(const TransferFunction& g, bool* in_den);

TransferFunction Series(const TransferFunction& a, const TransferFunction& b);
// a + b.
TransferFunction Parallel(const TransferFunction& a, const TransferFunction& b);
// a - b.
TransferFunction Difference(const TransferFunction& a, const TransferFunction& b);
// g / (1 + g h) (negative feedback). Throws if the loop g h has a negative total
// delay (an algebraic loop that is not causal).
TransferFunction Feedback(const TransferFunction& g, const TransferFunction& h);

// Frequency grid helpers (Hz).
std::vector<double> LinearGridHz(double f_lo, double f_hi, int points);
std::vector<double> LogGridHz(double f_lo, double f_hi, int points);

// Response of the polynomial ratio on the uniform grid omega_k = 2 pi k / fft_size,
// k = 0 .. fft_size/2, computed with FFTW (O(M log M) instead of O(M * order)).
std::vector<Complex> UniformResponse(const TransferFunction& g, int fft_size);

std::string Describe(const TransferFunction& g);

}  // namespace rcbench
