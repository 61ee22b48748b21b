// The response C(z0) of a run-time controller at a point z0 = rho e^jw just outside the
// unit circle, measured by driving it (tests of a realisation against ControllerLaw()).
//   std::complex<double> c = testing::MeasuredResponse(*controller, z0, 25000);
#pragma once

#include <complex>

#include "variants/controller.h"

namespace rcbench::testing {

// Drives the controller with e[n] = Re(z0^n), |z0| = rho > 1. Every pole of C(z) has
// |p| <= 1, so the transient decays relative to z0^n like rho^-n and u[n] -> Re(C(z0) z0^n).
// This compares the run-time with ControllerLaw() at a point next to the unit circle even
// when C has poles on it (integrators, RC harmonics), where a steady-state sine would not
// settle. C(z0) is read from two consecutive samples.
// The probe grows to ~1e11, far beyond any stage's actuator range (a preset design clips
// at +-10 V): probe a design's linear law without its limits.
inline ControllerDesign WithoutActuatorRange(ControllerDesign d) {
  d.limits = {};
  return d;
}

inline std::complex<double> MeasuredResponse(Controller& c, std::complex<double> z0, int samples) {
  c.Reset();
  std::complex<double> zn = 1.0;
  double u_prev = 0, u = 0;
  std::complex<double> zprev = 0;
  for (int n = 0; n < samples; ++n) {
    u_prev = u;
    zprev = zn;
    zn = n == 0 ? 1.0 : zn * z0;
    u = c.Step(zn.real(), 0.0);
  }
  // u[k] = a Re(z^k) - b Im(z^k), C = a + j b, at k = n-1 and n.
  const double m11 = zprev.real(), m12 = -zprev.imag(), m21 = zn.real(), m22 = -zn.imag();
  const double det = m11 * m22 - m12 * m21;
  const double a = (u_prev * m22 - m12 * u) / det;
  const double b = (m11 * u - m21 * u_prev) / det;
  return {a, b};
}

}  // namespace rcbench::testing
