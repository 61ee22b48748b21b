#include "reports/util.h"

#include <algorithm>

#include "core/transfer_function.h"
#include "verify/verdict.h"

namespace rcbench {

std::uint64_t DeriveSeed(std::uint64_t run_seed, const std::string& stream) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : stream) h = (h ^ c) * 1099511628211ull;
  std::uint64_t z = run_seed + 0x9e3779b97f4a7c15ull * (h | 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::vector<double> ResponseGridHz(double sample_period_s, int points) {
  // From 10 Hz, or two decades below the top for a rate under 2 kHz (measured data at
  // 20 Hz had a top below 10 Hz, and the empty grid stopped the report).
  const double hi_hz = 0.4999 / sample_period_s;
  return LogGridHz(std::min(10.0, hi_hz / 100.0), hi_hz, points);
}

Plot PhasePanelOf(const Plot& magnitude) {
  Plot ph = magnitude;
  ph.title = "Phase";
  ph.ylabel = "phase (deg)";
  for (PlotSeries& s : ph.series) s.y_column = 5;
  return ph;
}

Cell CheckVerdictCell(const CheckResult& c) {
  switch (c.verdict) {
    case Verdict::kPass:
      return TextCell(VerdictName(c.verdict), "pass");
    case Verdict::kFail:
      return TextCell(VerdictName(c.verdict), "fail");
    case Verdict::kInconclusive:
    case Verdict::kInfo:
      return TextCell(VerdictName(c.verdict));
  }
  return TextCell(VerdictName(c.verdict), "fail");
}

}  // namespace rcbench
