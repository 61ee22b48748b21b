// Small-gain stability conditions of each structure, evaluated on a dense frequency grid
// (FFT, >= 16x oversampled relative to the longest block, then refined around the peaks
// by golden-section search on the continuous frequency), against a plant model or
// against raw frequency-response data (ETFE) on its own bins.
//   std::vector<CheckResult> c = SmallGainChecks(design, plant_tf);
//   for (auto& r : c) std::printf("%s %g < %g %s\n", r.name.c_str(), r.value, r.bound, ...);
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/transfer_function.h"
#include "plant/frequency_response_data.h"
#include "variants/controller.h"
#include "variants/structure.h"

namespace rcbench {

// The verdict a report shows for a check (verify/verdict.h).
enum class Verdict {
  kPass,
  kInconclusive,  // a sufficient condition missed while stability is proven otherwise
  kFail,          // a real failure
  kInfo,          // informational: compared with a guideline only
};

// The outcome of one check: value against bound (pass iff value < bound, and any side
// condition the check names in its message), and where it was worst.
struct CheckResult {
  std::string name;  // e.g. "cond2", "S-stable", "small-gain"
  double value = 0.0;
  double bound = 1.0;
  bool pass = false;
  double worst_freq_hz = 0.0;  // NaN when not a frequency-domain check
  std::string message;
  // Reported for information: pass compares with a guideline bound, not a stability
  // condition, and AllPass and the report's verdicts skip it.
  bool informational = false;
  CheckRole role = CheckRole::kRequired;
  std::string serves{};  // kImplies: the name of the check this one serves to imply
  // Set by ClassifyChecks; SmallGainChecks* classify without an exact test, callers that
  // run one classify again with its answer.
  Verdict verdict = Verdict::kFail;
};

struct GridOptions {
  int oversample = 16;   // grid points per sample of the longest block span, >= 16
  int min_grid = 4096;   // smallest FFT size
  int refine_peaks = 8;  // local maxima refined by golden-section search
};

// Peak of |f(omega)| over [0, pi]: f is evaluated on the FFT grid through `grid_values`
// (the function's values at omega_k = 2 pi k / M, k = 0..M/2) and refined with `at`.
struct Peak {
  double value = 0.0;
  double omega_rad_per_sample = 0.0;
};
Peak RefinedPeak(const std::vector<double>& grid_abs, int fft_size,
                 const std::function<double(double)>& abs_at, int refine_peaks);

// The conditions of the design's structure (paper 000 eqs. (2)-(4); paper 002 eq. (4)
// and its side conditions; the derived parallel-rc condition; closed-loop stability and
// margins for feedback), against a plant model.
std::vector<CheckResult> SmallGainChecks(const ControllerDesign& d, const TransferFunction& plant,
                                         const GridOptions& opt = {});
// The same frequency-domain conditions on raw data: evaluated on the data's own bins only
// (no interpolation); conditions that need a model (pole locations) are reported as
// model-only checks of the controller parts alone. A feedback design has no small-gain
// condition (its integrator makes |C G| > 1): it gets two informational values instead,
// the loop gain |C G| and the sensitivity peak |1/(1 + C G)| on the bins (guideline
// kSensitivityPeakGuideline), since its stability needs the Nyquist criterion on a model.
inline constexpr double kSensitivityPeakGuideline = 2.0;  // 6 dB: a modulus margin of 0.5
std::vector<CheckResult> SmallGainChecksOnData(const ControllerDesign& d,
                                               const FrequencyResponseData& plant);

// Peak of one named condition of SmallGainChecks restricted to [f_lo_hz, f_hi_hz] (same
// grid and refinement; refinement is clipped to the band). Throws for an unknown name.
CheckResult ConditionInBand(const ControllerDesign& d, const TransferFunction& plant,
                            const std::string& name, double f_lo_hz, double f_hi_hz,
                            const GridOptions& opt = {});

// Gain and phase margins of the loop L = C G (feedback structure), refined by bisection.
struct Margins {
  double gain_margin = 0.0;  // 1/|L| at the phase crossover (inf if none)
  double gain_crossover_hz = 0.0;
  double phase_margin_deg = 0.0;  // 180 + arg L at |L| = 1, in (-180, 180] (inf if none)
  double phase_crossover_hz = 0.0;
};
Margins LoopMargins(const TransferFunction& loop, const GridOptions& opt = {});

// Spectral radius of the closed loop of c and g in negative feedback, from the roots of
// the characteristic polynomial den_c den_g + z^-d num_c num_g (for small orders).
double FeedbackSpectralRadius(const TransferFunction& c, const TransferFunction& g);

bool AllPass(const std::vector<CheckResult>& r);

}  // namespace rcbench
