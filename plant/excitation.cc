#include "plant/excitation.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <stdexcept>

#include "core/fft.h"

namespace rcbench {
namespace {

using C = std::complex<double>;

void CheckPeriod(int n, const char* who) {
  if (n < 4 || n > (1 << 24))
    throw std::invalid_argument(std::string(who) + ": period_samples = " + std::to_string(n) +
                                " outside [4, 16777216]");
}
void CheckAmplitude(double a, const char* who) {
  if (!(a > 0.0) || !std::isfinite(a))
    throw std::invalid_argument(std::string(who) + ": amplitude_v = " + std::to_string(a) +
                                " must be finite and > 0");
}

std::vector<int> BinRange(int first, int last) {
  std::vector<int> b;
  for (int k = first; k <= last; ++k) b.push_back(k);
  return b;
}

// Magnitude statistics of a spectrum over bins.
double MinToMean(std::span<const C> spec, std::span<const int> bins) {
  double mn = INFINITY, sum = 0.0;
  for (int k : bins) {
    const double m = std::abs(spec[k]);
    mn = std::min(mn, m);
    sum += m;
  }
  return bins.empty() || sum == 0.0 ? 0.0 : mn / (sum / bins.size());
}

// Imposes magnitude 1 on the bins (keeping phases; the Nyquist bin stays real), zero elsewhere.
void Flatten(std::span<C> spec, std::span<const int> bins, int n) {
  std::vector<C> out(spec.size(), C(0.0, 0.0));
  for (int k : bins) {
    C v = spec[k];
    if (2 * k == n) {
      out[k] = v.real() >= 0.0 ? 1.0 : -1.0;
    } else {
      const double m = std::abs(v);
      out[k] = m > 0.0 ? v / m : C(1.0, 0.0);
    }
  }
  std::copy(out.begin(), out.end(), spec.begin());
}

void Finish(Excitation& e, double amplitude_v) {
  double peak = 0.0;
  for (double v : e.period) peak = std::max(peak, std::abs(v));
  if (peak > 0.0)
    for (double& v : e.period) v *= amplitude_v / peak;
  e.crest_factor = CrestFactor(e.period);
  e.min_to_mean_magnitude = MinToMeanMagnitude(e.period, e.excited_bins);
}

}  // namespace

std::vector<int> MlsTaps(int order) {
  // Maximal-length Fibonacci tap sets (primitive polynomials); each checked by the tests.
  static const std::vector<std::vector<int>> kTaps = {
      {3, 2},   {4, 3},          {5, 3},   {6, 5},          {7, 6},           {8, 6, 5, 4},
      {9, 5},   {10, 7},         {11, 9},  {12, 11, 10, 4}, {13, 12, 11, 8},  {14, 13, 12, 2},
      {15, 14}, {16, 15, 13, 4}, {17, 14}, {18, 11},        {19, 18, 17, 14}, {20, 17}};
  if (order < 3 || order > 20)
    throw std::invalid_argument("MlsTaps: order = " + std::to_string(order) + " outside [3, 20]");
  return kTaps[order - 3];
}

namespace {
std::uint32_t LfsrStep(std::uint32_t s, int order, std::span<const int> taps) {
  std::uint32_t bit = 0;
  for (int t : taps) bit ^= (s >> (order - t)) & 1u;
  return (s >> 1) | (bit << (order - 1));
}
}  // namespace

long LfsrPeriod(int order, std::span<const int> taps) {
  if (order < 2 || order > 30) throw std::invalid_argument("LfsrPeriod: order outside [2, 30]");
  const std::uint32_t start = (1u << order) - 1u;
  std::uint32_t s = start;
  long steps = 0;
  const long limit = 1L << order;
  do {
    s = LfsrStep(s, order, taps);
    ++steps;
  } while (s != start && steps <= limit);
  return steps;
}

Excitation MaximumLengthSequence(int order, double amplitude_v) {
  const std::vector<int> taps = MlsTaps(order);
  CheckAmplitude(amplitude_v, "MaximumLengthSequence");
  const int n = (1 << order) - 1;
  Excitation e;
  e.period.resize(n);
  std::uint32_t s = (1u << order) - 1u;
  for (int i = 0; i < n; ++i) {
    e.period[i] = (s & 1u) ? amplitude_v : -amplitude_v;
    s = LfsrStep(s, order, taps);
  }
  e.excited_bins = BinRange(1, n / 2);
  e.description = "mls order " + std::to_string(order) + ", N = " + std::to_string(n);
  Finish(e, amplitude_v);
  return e;
}

Excitation FlatMultisine(const MultisineSpec& spec) {
  const int n = spec.period_samples;
  CheckPeriod(n, "FlatMultisine");
  CheckAmplitude(spec.amplitude_v, "FlatMultisine");
  const int last = spec.last_bin < 0 ? n / 2 : spec.last_bin;
  if (spec.first_bin < 1 || spec.first_bin > n / 2)
    throw std::invalid_argument("FlatMultisine: first_bin = " + std::to_string(spec.first_bin) +
                                " outside [1, " + std::to_string(n / 2) + "]");
  if (last < spec.first_bin || last > n / 2)
    throw std::invalid_argument("FlatMultisine: last_bin = " + std::to_string(last) +
                                " outside [first_bin, " + std::to_string(n / 2) + "]");
  if (spec.refine_iterations < 0)
    throw std::invalid_argument("FlatMultisine: refine_iterations must be >= 0");
  Excitation e;
  e.excited_bins = BinRange(spec.first_bin, last);
  const int kk = static_cast<int>(e.excited_bins.size());
  RealFft fft(n);
  std::vector<C> spec_c(n / 2 + 1, C(0.0, 0.0));
  for (int i = 0; i < kk; ++i) {
    // Schroeder phases phi_i = -pi i (i + 1) / K for the i-th excited line.
    const double phi = -std::numbers::pi * i * (i + 1.0) / kk;
    spec_c[e.excited_bins[i]] = std::polar(1.0, phi);
  }
  Flatten(spec_c, e.excited_bins, n);
  std::vector<double> x(n), best;
  fft.Inverse(spec_c, x);
  best = x;
  double best_cf = CrestFactor(x);
  // Crest-factor refinement (clipping algorithm, Van der Ouderaa et al. 1988): clip at a
  // level just under the current peak, restore flat magnitudes, keep the best period.
  for (int it = 0; it < spec.refine_iterations; ++it) {
    double rms = 0.0, peak = 0.0;
    for (double v : x) rms += v * v, peak = std::max(peak, std::abs(v));
    rms = std::sqrt(rms / n);
    const double level = std::max(rms, 0.9 * peak);
    for (double& v : x) v = std::clamp(v, -level, level);
    fft.Forward(x, spec_c);
    Flatten(spec_c, e.excited_bins, n);
    fft.Inverse(spec_c, x);
    const double cf = CrestFactor(x);
    if (cf < best_cf) best_cf = cf, best = x;
  }
  e.period = best;
  e.description = "multisine N = " + std::to_string(n) + ", bins " +
                  std::to_string(spec.first_bin) + ".." + std::to_string(last);
  Finish(e, spec.amplitude_v);
  return e;
}

namespace {
// Greedy single-sample flips minimising the soft minimum sum_k |U(k)|^-(2 q) over the bins
// (flipping b_m changes U(k) by -2 b_m e^{-j 2 pi k m / N}); O(N^2 / 2) per sweep.
void GreedyFlips(std::vector<double>& b, std::span<const int> bins, std::span<const C> tw,
                 RealFft& fft, int sweeps, int q) {
  const int n = static_cast<int>(b.size());
  std::vector<C> s(n / 2 + 1), trial(n / 2 + 1);
  fft.Forward(b, s);
  auto term = [q](double m2) { return 1.0 / (std::pow(m2, q) + 1e-300); };
  double cost = 0.0;
  for (int k : bins) cost += term(std::norm(s[k]));
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    bool improved = false;
    for (int m = 0; m < n; ++m) {
      const double d = -2.0 * b[m];
      double j = 0.0;
      for (int k : bins) {
        trial[k] = s[k] + d * tw[(static_cast<long>(k) * m) % n];
        j += term(std::norm(trial[k]));
        if (j >= cost) break;
      }
      if (j < cost) {
        cost = j;
        b[m] = -b[m];
        for (int k : bins) s[k] = trial[k];
        improved = true;
      }
    }
    if (!improved) break;
  }
}

}  // namespace

Excitation FlatBinary(const BinarySpec& spec) {
  const int n = spec.period_samples;
  CheckPeriod(n, "FlatBinary");
  CheckAmplitude(spec.amplitude_v, "FlatBinary");
  if (spec.sign_iterations < 0 || spec.restarts < 1 || spec.flip_sweeps < 0)
    throw std::invalid_argument(
        "FlatBinary: sign_iterations >= 0, restarts >= 1 and flip_sweeps >= 0 required");
  const std::vector<int> bins = BinRange(1, n / 2);
  RealFft fft(n);
  std::vector<C> s(n / 2 + 1), tw(n);
  for (int m = 0; m < n; ++m) tw[m] = std::polar(1.0, -2.0 * std::numbers::pi * m / n);
  std::vector<double> x(n), b(n), restart_b(n), best_b(n, 1.0);
  double best_ratio = -1.0;
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> phase(-std::numbers::pi, std::numbers::pi);
  // Greedy flips cost O(N^2) per sweep: on every restart up to N = 1024, on the best only
  // up to N = 4096, not at all beyond.
  const bool flip_each = n <= 1024 && spec.flip_sweeps > 0;
  for (int r = 0; r < spec.restarts; ++r) {
    if (r == 0) {
      x = FlatMultisine({.period_samples = n, .refine_iterations = 50}).period;
    } else {
      std::fill(s.begin(), s.end(), C(0.0, 0.0));
      for (int k : bins) s[k] = std::polar(1.0, phase(rng));
      Flatten(s, bins, n);
      fft.Inverse(s, x);
    }
    // multisine -> sign -> re-flatten, keeping the flattest binary sequence of this restart.
    double restart_ratio = -1.0;
    for (int it = 0; it <= spec.sign_iterations; ++it) {
      for (int i = 0; i < n; ++i) b[i] = x[i] >= 0.0 ? 1.0 : -1.0;
      fft.Forward(b, s);
      const double ratio = MinToMean(s, bins);
      if (ratio > restart_ratio) restart_ratio = ratio, restart_b = b;
      Flatten(s, bins, n);
      fft.Inverse(s, x);
    }
    if (flip_each) {
      GreedyFlips(restart_b, bins, tw, fft, spec.flip_sweeps, 2);
      GreedyFlips(restart_b, bins, tw, fft, spec.flip_sweeps, 8);
      fft.Forward(restart_b, s);
      restart_ratio = MinToMean(s, bins);
    }
    if (restart_ratio > best_ratio) best_ratio = restart_ratio, best_b = restart_b;
  }
  if (!flip_each && n <= 4096 && spec.flip_sweeps > 0)
    GreedyFlips(best_b, bins, tw, fft, spec.flip_sweeps, 2);
  Excitation e;
  e.period = best_b;
  e.excited_bins = bins;
  e.description = "binary N = " + std::to_string(n);
  Finish(e, spec.amplitude_v);
  return e;
}

std::vector<double> RepeatPeriods(std::span<const double> period, int periods) {
  if (periods < 1) throw std::invalid_argument("RepeatPeriods: periods must be >= 1");
  std::vector<double> u;
  u.reserve(period.size() * periods);
  for (int p = 0; p < periods; ++p) u.insert(u.end(), period.begin(), period.end());
  return u;
}

double CrestFactor(std::span<const double> u) {
  double rms = 0.0, peak = 0.0;
  for (double v : u) rms += v * v, peak = std::max(peak, std::abs(v));
  rms = std::sqrt(rms / std::max<std::size_t>(u.size(), 1));
  return rms > 0.0 ? peak / rms : 0.0;
}

double MinToMeanMagnitude(std::span<const double> u, std::span<const int> bins) {
  const int n = static_cast<int>(u.size());
  RealFft fft(n);
  std::vector<C> s(n / 2 + 1);
  fft.Forward(u, s);
  for (int k : bins)
    if (k < 0 || k > n / 2) throw std::invalid_argument("MinToMeanMagnitude: bin out of range");
  return MinToMean(s, bins);
}

}  // namespace rcbench
