// The one plant interface. Discrete semantics, written once:
//   y[n] = h(x[n])            (no feedthrough: y[n] never depends on u[n])
//   x[n+1] = f(x[n], u[n])
// Output() returns y[n]; Step(u[n]) returns the same y[n] and then advances to n+1.
// A closed loop therefore reads: y = p.Output(); u = c.Step(r, y); p.Step(u);
// Units: u in volts at the amplifier input, y in micrometres at the sensor.
#pragma once

#include <complex>
#include <memory>

namespace rcbench {

class Plant {
 public:
  virtual ~Plant() = default;
  // Clears the state to rest (x = 0, noise generators re-seeded).
  virtual void Reset() = 0;
  virtual double Output() const noexcept = 0;
  virtual double Step(double u) noexcept = 0;
  // Frequency response of the linear part (decorators pass it through unchanged).
  virtual std::complex<double> ResponseAtHz(double freq_hz) const = 0;
  virtual double sample_period_s() const = 0;
  virtual std::unique_ptr<Plant> Clone() const = 0;
};

}  // namespace rcbench
