#include "variants/fir_design.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/format.h"

namespace rcbench {
namespace {

constexpr double kPi = std::numbers::pi;

[[noreturn]] void Bad(const std::string& field, double value, const std::string& range) {
  std::ostringstream os;
  os << "DesignLowPassFir: " << field << " = " << value << " is outside " << range;
  throw std::invalid_argument(os.str());
}

double Sinc(double x) { return x == 0.0 ? 1.0 : std::sin(kPi * x) / (kPi * x); }

}  // namespace

Window ParseWindow(const std::string& name) {
  if (name == "rectangular") return Window::kRectangular;
  if (name == "hann") return Window::kHann;
  if (name == "hamming") return Window::kHamming;
  if (name == "blackman") return Window::kBlackman;
  if (name == "kaiser") return Window::kKaiser;
  throw std::invalid_argument("unknown window '" + name +
                              "' (allowed: rectangular, hann, hamming, blackman, kaiser)");
}

std::string WindowName(Window w) {
  switch (w) {
    case Window::kRectangular:
      return "rectangular";
    case Window::kHann:
      return "hann";
    case Window::kHamming:
      return "hamming";
    case Window::kBlackman:
      return "blackman";
    case Window::kKaiser:
      return "kaiser";
  }
  return "?";
}

std::vector<double> WindowCoefficients(Window w, int length, double kaiser_beta) {
  if (length < 1) Bad("window length", length, "[1, inf)");
  if (w == Window::kKaiser && !(kaiser_beta >= 0.0 && kaiser_beta <= kMaxKaiserBeta))
    Bad("kaiser_beta", kaiser_beta, "[0, 100] (kMaxKaiserBeta)");
  std::vector<double> v(static_cast<std::size_t>(length), 1.0);
  if (length == 1) return v;
  const double m = length - 1;
  for (int n = 0; n < length; ++n) {
    // Evaluate on the half nearer to n = 0 and mirror, so the window is exactly symmetric.
    const int k = std::min(n, length - 1 - n);
    const double x = 2.0 * kPi * k / m;
    double value = 1.0;
    switch (w) {
      case Window::kRectangular:
        value = 1.0;
        break;
      case Window::kHann:
        value = 0.5 - 0.5 * std::cos(x);
        break;
      case Window::kHamming:
        value = 0.54 - 0.46 * std::cos(x);
        break;
      case Window::kBlackman:
        value = 0.42 - 0.5 * std::cos(x) + 0.08 * std::cos(2.0 * x);
        break;
      case Window::kKaiser: {
        const double r = 2.0 * k / m - 1.0;
        value = std::cyl_bessel_i(0.0, kaiser_beta * std::sqrt(std::max(0.0, 1.0 - r * r))) /
                std::cyl_bessel_i(0.0, kaiser_beta);
        break;
      }
    }
    // blackman's end points are 0 up to round-off: make them exact.
    if ((w == Window::kBlackman || w == Window::kHann) && k == 0) value = 0.0;
    v[static_cast<std::size_t>(n)] = value;
  }
  return v;
}

std::vector<double> DesignLowPassFir(const LowPassFirSpec& s) {
  if (s.taps < 1) Bad("taps", s.taps, "[1, inf)");
  if (!(s.sample_period_s > 0.0) || !std::isfinite(s.sample_period_s))
    Bad("sample_period_s", s.sample_period_s, "(0, inf)");
  const double nyquist_hz = 0.5 / s.sample_period_s;
  if (!(s.cutoff_hz > 0.0 && s.cutoff_hz < nyquist_hz))
    Bad("cutoff_hz", s.cutoff_hz, "(0, " + FormatSignificant(nyquist_hz, 9) + ") Hz");
  const std::vector<double> w = WindowCoefficients(s.window, s.taps, s.kaiser_beta);
  const double wc = 2.0 * s.cutoff_hz * s.sample_period_s;  // cut-off / Nyquist
  const double centre = 0.5 * (s.taps - 1);
  std::vector<double> h(w.size());
  for (int n = 0; n < s.taps; ++n) {
    const int k = std::min(n, s.taps - 1 - n);  // mirror: exact symmetry
    h[static_cast<std::size_t>(n)] = w[static_cast<std::size_t>(k)] * wc * Sinc(wc * (k - centre));
  }
  if (s.unit_dc_gain) {
    // One common divisor keeps the symmetry exact.
    double sum = 0.0;
    for (double c : h) sum += c;
    if (!(std::abs(sum) > 0.0))
      throw std::invalid_argument("DesignLowPassFir: DC gain is 0, cannot normalise");
    for (double& c : h) c /= sum;
  }
  return h;
}

}  // namespace rcbench
