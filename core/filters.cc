#include "core/filters.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/dot.h"

namespace rcbench {

MirroredWindow::MirroredWindow(std::size_t length)
    : length_(std::max<std::size_t>(length, 1)), buf_(2 * std::max<std::size_t>(length, 1), 0.0) {}

void MirroredWindow::Reset() noexcept {
  std::fill(buf_.begin(), buf_.end(), 0.0);
  pos_ = 0;
}

FirFilter::FirFilter(std::span<const double> taps) : fir_(taps) {}

double FirFilter::PeekPast() const noexcept {
  // At(k) is x[n-k] before the next push, so tap k+1 pairs with At(k).
  const std::span<const double> h = fir_.taps();
  double acc = 0.0;
  for (std::size_t k = h.size() - 1; k >= 1; --k) acc += h[k] * fir_.At(k - 1);
  return acc;
}

namespace {

// Groups roots into second-order factors: conjugate pairs first, then reals in pairs.
std::vector<std::vector<Complex>> GroupRoots(std::vector<Complex> roots) {
  // Imaginary parts below kRealTol relative are treated as real roots.
  constexpr double kRealTol = 1e-10;
  std::vector<std::vector<Complex>> groups;
  std::vector<Complex> reals;
  std::vector<bool> used(roots.size(), false);
  for (size_t i = 0; i < roots.size(); ++i) {
    if (used[i]) continue;
    if (std::abs(roots[i].imag()) <= kRealTol * std::max(1.0, std::abs(roots[i]))) {
      reals.push_back(roots[i].real());
      used[i] = true;
      continue;
    }
    // find conjugate
    size_t best = i;
    double bd = INFINITY;
    for (size_t j = i + 1; j < roots.size(); ++j) {
      if (used[j]) continue;
      const double d = std::abs(roots[j] - std::conj(roots[i]));
      if (d < bd) bd = d, best = j;
    }
    used[i] = true;
    if (best != i) used[best] = true;
    const Complex r = roots[i].imag() > 0 ? roots[i] : std::conj(roots[i]);
    groups.push_back({r, std::conj(r)});
  }
  std::sort(reals.begin(), reals.end(), [](Complex a, Complex b) { return a.real() < b.real(); });
  for (size_t i = 0; i < reals.size(); i += 2) {
    if (i + 1 < reals.size())
      groups.push_back({reals[i], reals[i + 1]});
    else
      groups.push_back({reals[i]});
  }
  return groups;
}

Biquad Quadratic(const std::vector<Complex>& z, const std::vector<Complex>& p) {
  Poly b = PolyFromRoots(z), a = PolyFromRoots(p);
  b.resize(3, 0.0);
  a.resize(3, 0.0);
  return {b[0], b[1], b[2], a[1], a[2]};
}

}  // namespace

SosDesign SosFromTransferFunction(const TransferFunction& g_in) {
  g_in.Validate();
  if (g_in.delay < 0) throw std::invalid_argument("SosFromTransferFunction: negative delay");
  for (const Poly* p : {&g_in.num, &g_in.den})
    if (p->size() > kMaxSosOrder + 1)
      throw std::invalid_argument(
          "SosFromTransferFunction: " + std::string(p == &g_in.num ? "num" : "den") +
          " of degree " + std::to_string(p->size() - 1) +
          ", above kMaxSosOrder = " + std::to_string(kMaxSosOrder));
  TransferFunction g = g_in.Normalized();
  // Leading zeros of num are extra delay; trailing zeros of den/num are roots at z = 0.
  int lead = 0;
  while (lead + 1 < static_cast<int>(g.num.size()) && g.num[lead] == 0.0) ++lead;
  Poly num(g.num.begin() + lead, g.num.end());
  SosDesign sos;
  sos.delay = g.delay + lead;
  sos.gain = num[0];
  std::vector<Complex> zr = Roots(num), pr = Roots(g.den);
  // Pad with roots at the origin so that each factor is a proper biquad in z^-1.
  const size_t nsec = (std::max(zr.size(), pr.size()) + 1) / 2;
  auto pg = GroupRoots(pr);
  auto zg = GroupRoots(zr);
  // The pole group nearest the unit circle picks first, its nearest unused zero group
  // (scipy's zpk2sos rule): a lightly damped pair keeps the notch or anti-resonance zeros
  // beside it instead of losing them to a far pole pair picked earlier in the solver's
  // order, which would leave that section's internal gain at its resonance peak.
  auto radius = [](const std::vector<Complex>& g) {
    double r = 0.0;
    for (const Complex& x : g) r = std::max(r, std::abs(x));
    return r;
  };
  std::stable_sort(pg.begin(), pg.end(),
                   [&](const auto& a, const auto& b) { return radius(a) > radius(b); });
  std::vector<bool> zused(zg.size(), false);
  struct Section {
    std::vector<Complex> z, p;
  };
  std::vector<Section> sections;
  for (size_t s = 0; s < nsec; ++s) {
    Section sec;
    sec.p = s < pg.size() ? pg[s] : std::vector<Complex>{};
    size_t best = zg.size();
    double bd = INFINITY;
    for (size_t j = 0; j < zg.size(); ++j) {
      if (zused[j]) continue;
      const double d = sec.p.empty() ? 0.0 : std::abs(zg[j][0] - sec.p[0]);
      if (d < bd) bd = d, best = j;
    }
    if (best < zg.size()) {
      zused[best] = true;
      sec.z = zg[best];
    }
    sections.push_back(std::move(sec));
  }
  // Zero groups left over (more zeros than pole sections): FIR sections.
  for (size_t j = 0; j < zg.size(); ++j)
    if (!zused[j]) sections.push_back({zg[j], {}});
  // Run order: the poles nearest the unit circle last (FIR sections first), so that the
  // sharpest resonance sees a signal the earlier sections have already shaped.
  std::stable_sort(sections.begin(), sections.end(),
                   [&](const Section& a, const Section& b) { return radius(a.p) < radius(b.p); });
  for (const Section& sec : sections) sos.sections.push_back(Quadratic(sec.z, sec.p));
  return sos;
}

TransferFunction ToTransferFunction(const SosDesign& sos, double ts) {
  Poly num{sos.gain}, den{1.0};
  for (const Biquad& q : sos.sections) {
    num = PolyMul(num, Poly{q.b0, q.b1, q.b2});
    den = PolyMul(den, Poly{1.0, q.a1, q.a2});
  }
  return {PolyTrim(num), PolyTrim(den), sos.delay, ts};
}

SosFilter::SosFilter(SosDesign design)
    : design_(std::move(design)),
      state_(design_.sections.size(), {0.0, 0.0}),
      delay_(static_cast<std::size_t>(std::max(design_.delay, 0)) + 1) {
  if (design_.delay < 0) throw std::invalid_argument("SosFilter: delay must be >= 0");
}

double SosFilter::Step(double x) noexcept {
  double v = x * design_.gain;
  for (size_t i = 0; i < design_.sections.size(); ++i) {
    const Biquad& q = design_.sections[i];
    auto& s = state_[i];
    const double y = q.b0 * v + s[0];
    s[0] = q.b1 * v - q.a1 * y + s[1];
    s[1] = q.b2 * v - q.a2 * y;
    v = y;
  }
  if (design_.delay == 0) return v;  // no window: its store and reload sit on the path
  delay_.Push(v);
  return delay_.At(static_cast<std::size_t>(design_.delay));
}

void SosFilter::Reset() noexcept {
  for (auto& s : state_) s = {0.0, 0.0};
  delay_.Reset();
}

DelayLine::DelayLine(std::size_t delay) : delay_(delay), window_(delay + 1) {}

}  // namespace rcbench
