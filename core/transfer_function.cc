#include "core/transfer_function.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/fft.h"

namespace rcbench {
namespace {

void CheckSameRate(const TransferFunction& a, const TransferFunction& b) {
  // Rates are compared relatively: both come from the same Ts in practice, a relative
  // mismatch above 1e-9 means two different rates.
  constexpr double kRateRelTol = 1e-9;
  if (std::abs(a.sample_period_s - b.sample_period_s) >
      kRateRelTol * std::max(a.sample_period_s, b.sample_period_s)) {
    throw std::invalid_argument("transfer functions have different sample_period_s");
  }
}

// Brings a (z^-da Na) and b (z^-db Nb) to a common delay d = min(da, db).
void Align(const TransferFunction& a, const TransferFunction& b, Poly& na, Poly& nb, int& d) {
  d = std::min(a.delay, b.delay);
  na = PolyShift(a.num, a.delay - d);
  nb = PolyShift(b.num, b.delay - d);
}

}  // namespace

TransferFunction TransferFunction::Gain(double k, double ts) { return {{k}, {1.0}, 0, ts}; }

TransferFunction TransferFunction::Delay(int samples, double ts) {
  return {{1.0}, {1.0}, samples, ts};
}

TransferFunction TransferFunction::Fir(std::span<const double> taps, int delay, double ts) {
  return {Poly(taps.begin(), taps.end()), {1.0}, delay, ts};
}

void TransferFunction::Validate() const {
  if (num.empty()) throw std::invalid_argument("transfer function: num is empty");
  if (den.empty()) throw std::invalid_argument("transfer function: den is empty");
  for (double c : num)
    if (!std::isfinite(c))
      throw std::invalid_argument("transfer function: num has a non-finite coefficient");
  for (double c : den)
    if (!std::isfinite(c))
      throw std::invalid_argument("transfer function: den has a non-finite coefficient");
  if (den[0] == 0.0) throw std::invalid_argument("transfer function: den[0] must be non-zero");
  if (!(sample_period_s > 0.0) || !std::isfinite(sample_period_s))
    throw std::invalid_argument("transfer function: sample_period_s must be > 0");
}

Complex TransferFunction::AtZ(Complex z) const {
  const Complex zinv = 1.0 / z;
  return std::pow(zinv, delay) * PolyEvalZinv(num, zinv) / PolyEvalZinv(den, zinv);
}

Complex TransferFunction::AtOmega(double w) const {
  const Complex zinv = std::polar(1.0, -w);
  return std::polar(1.0, -w * delay) * PolyEvalZinv(num, zinv) / PolyEvalZinv(den, zinv);
}

Complex TransferFunction::AtHz(double f) const {
  return AtOmega(2.0 * std::numbers::pi * f * sample_period_s);
}

std::vector<Complex> TransferFunction::Response(std::span<const double> freq_hz) const {
  std::vector<Complex> out;
  out.reserve(freq_hz.size());
  for (double f : freq_hz) out.push_back(AtHz(f));
  return out;
}

std::vector<Complex> TransferFunction::Poles() const { return Roots(den); }
std::vector<Complex> TransferFunction::Zeros() const { return Roots(num); }

double TransferFunction::DcGain() const {
  double n = 0.0, d = 0.0;
  for (double c : num) n += c;
  for (double c : den) d += c;
  if (d == 0.0) return n >= 0 ? INFINITY : -INFINITY;
  return n / d;
}

bool TransferFunction::IsStable(double margin) const { return SpectralRadius(den) < 1.0 - margin; }

int TransferFunction::RelativeDelay() const {
  int lead = 0;
  while (lead < static_cast<int>(num.size()) && num[lead] == 0.0) ++lead;
  return delay + lead;
}

TransferFunction TransferFunction::Normalized() const {
  TransferFunction out = *this;
  const double a0 = den.at(0);
  for (double& c : out.num) c /= a0;
  for (double& c : out.den) c /= a0;
  // A finite model can overflow here (den = {5e-324, 1e300}); every realisation of it
  // (BlockFilter, SOS, state space, the C export) would then carry inf or NaN coefficients.
  for (const Poly* p : {&out.num, &out.den})
    for (std::size_t k = 0; k < p->size(); ++k)
      if (!std::isfinite((*p)[k])) {
        std::ostringstream os;
        os << "transfer function: " << (p == &out.num ? "num" : "den") << "[" << k
           << "] divided by den[0] = " << a0
           << " overflows; allowed: coefficients whose ratios to den[0] are finite";
        throw std::invalid_argument(os.str());
      }
  return out;
}

int CoefficientAboveScale(const TransferFunction& g, bool* in_den) {
  const double a0 = std::abs(g.den.at(0));
  for (const bool den : {false, true}) {
    const Poly& p = den ? g.den : g.num;
    for (std::size_t k = 0; k < p.size(); ++k)
      if (!(std::abs(p[k]) <= kMaxCoefficientRatio * a0)) {
        *in_den = den;
        return static_cast<int>(k);
      }
  }
  return -1;
}

TransferFunction Series(const TransferFunction& a, const TransferFunction& b) {
  CheckSameRate(a, b);
  return {PolyMul(a.num, b.num), PolyMul(a.den, b.den), a.delay + b.delay, a.sample_period_s};
}

TransferFunction Parallel(const TransferFunction& a, const TransferFunction& b) {
  CheckSameRate(a, b);
  Poly na, nb;
  int d;
  Align(a, b, na, nb, d);
  return {PolyAdd(PolyMul(na, b.den), PolyMul(nb, a.den)), PolyMul(a.den, b.den), d,
          a.sample_period_s};
}

TransferFunction Difference(const TransferFunction& a, const TransferFunction& b) {
  TransferFunction nb = b;
  for (double& c : nb.num) c = -c;
  return Parallel(a, nb);
}

TransferFunction Feedback(const TransferFunction& g, const TransferFunction& h) {
  CheckSameRate(g, h);
  const int loop_delay = g.delay + h.delay;
  if (loop_delay < 0)
    throw std::invalid_argument("Feedback: loop g*h has a negative delay (non-causal loop)");
  // g/(1+gh) = z^-dg Ng Dh / (Dg Dh + z^-(dg+dh) Ng Nh)
  Poly den = PolyAdd(PolyMul(g.den, h.den), PolyShift(PolyMul(g.num, h.num), loop_delay));
  return {PolyMul(g.num, h.den), den, g.delay, g.sample_period_s};
}

std::vector<double> LinearGridHz(double lo, double hi, int n) {
  std::vector<double> f(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) f[i] = n == 1 ? lo : lo + (hi - lo) * i / (n - 1);
  return f;
}

std::vector<double> LogGridHz(double lo, double hi, int n) {
  if (!(lo > 0.0) || !(hi > lo)) throw std::invalid_argument("LogGridHz: need 0 < f_lo < f_hi");
  std::vector<double> f(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) f[i] = n == 1 ? lo : lo * std::pow(hi / lo, double(i) / (n - 1));
  return f;
}

std::vector<Complex> UniformResponse(const TransferFunction& g, int fft_size) {
  if (fft_size < 2) throw std::invalid_argument("UniformResponse: fft_size must be >= 2");
  RealFft fft(fft_size);
  auto spectrum_of = [&](const Poly& p) {
    // Fold coefficients longer than the FFT (aliasing in time is exact for the DFT).
    std::vector<double> x(static_cast<size_t>(fft_size), 0.0);
    for (size_t i = 0; i < p.size(); ++i) x[i % fft_size] += p[i];
    std::vector<Complex> X(static_cast<size_t>(fft_size / 2 + 1));
    fft.Forward(x, X);
    return X;
  };
  const std::vector<Complex> N = spectrum_of(g.num);
  const std::vector<Complex> D = spectrum_of(g.den);
  std::vector<Complex> out(N.size());
  for (size_t k = 0; k < N.size(); ++k) {
    const double w = 2.0 * std::numbers::pi * double(k) / fft_size;
    out[k] = std::polar(1.0, -w * g.delay) * N[k] / D[k];
  }
  return out;
}

std::string Describe(const TransferFunction& g) {
  std::ostringstream os;
  os.precision(10);
  // A negative delay is a lead: z^+8, not z^--8.
  if (g.delay < 0)
    os << "z^+" << -static_cast<long long>(g.delay) << " * [";
  else
    os << "z^-" << g.delay << " * [";
  for (size_t i = 0; i < g.num.size(); ++i) os << (i ? ", " : "") << g.num[i];
  os << "] / [";
  for (size_t i = 0; i < g.den.size(); ++i) os << (i ? ", " : "") << g.den[i];
  os << "], Ts = " << g.sample_period_s << " s";
  return os.str();
}

}  // namespace rcbench
