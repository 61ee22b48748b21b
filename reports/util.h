// Internal to reports/: small helpers shared by the stages (seeds, grids).
//   std::uint64_t s = DeriveSeed(config.seed, "ident-noise/paper-fir-inversion");
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "reports/document.h"
#include "reports/gnuplot.h"
#include "verify/stability.h"

namespace rcbench {

// A seed for one named random stream of a run: SplitMix64 of the run seed and an FNV-1a
// hash of the name, so streams are independent and stable when stages are added.
std::uint64_t DeriveSeed(std::uint64_t run_seed, const std::string& stream);

// Logarithmic frequency grid from 10 Hz (or 1/100 of the top, below 2 kHz sampling) to just
// below Nyquist (points >= 2).
std::vector<double> ResponseGridHz(double sample_period_s, int points);

// The phase panel beside a Bode magnitude panel: the same series and axes, column 5 (the
// phase in degrees of ReportContext::WriteResponseCsv) instead of 4.
Plot PhasePanelOf(const Plot& magnitude);

// The verdict cell of a classified check (verify/verdict.h): "pass", "inconclusive
// (sufficient test)", "FAIL" or "info", coloured pass / fail / none.
Cell CheckVerdictCell(const CheckResult& c);

}  // namespace rcbench
