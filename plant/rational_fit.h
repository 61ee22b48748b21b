// Rational fit G(z) = z^-d B(z^-1) / A(z^-1) to frequency-response data: linear initial
// values (Levy, then Sanathanan-Koerner iterations in the z^-k basis, column-scaled and
// solved by pivoted QR), then Ceres Levenberg-Marquardt on Re/Im residuals weighted by
// 1/sigma with A kept stable and factored (second-order sections in reflection coefficients
// k = tanh(theta), |k| < 1; analytic Jacobian), then Gauss-Newton steps from LM's result to
// the stationary point. Orders not given are searched from 1 up until the criterion stops
// improving (kOrderSearchPatience), at most kMaxFitOrder (docs/identification.md).
//   RationalFitResult r = FitRational(etfe, {});  // orders by BIC
//   if (r.order_cap_reached) warn(r.order_cap_warning);
//   if (r.success) WriteModelFile("model.json", r.model);
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "core/transfer_function.h"
#include "plant/frequency_response_data.h"

namespace rcbench {

enum class FitWeighting {
  kInverseSigma,  // 1/sqrt(variance) per point; kUniform if any sigma <= 1e-9 |G| (noise-free)
  kUniform,       // absolute error
  kRelative,      // 1/|G_data|: relative error
};

enum class OrderCriterion { kAic, kBic };

// The highest numerator or denominator order a fit takes or an order search reaches: 15
// second-order sections, room for a stage with a dozen lightly damped modes plus the
// zero-order hold's and the delay's extra zeros (docs/identification.md).
constexpr int kMaxFitOrder = 30;
// The order search stops once this many consecutive orders after the best one have not
// lowered the criterion (docs/identification.md): one order adds 2 parameters, so a
// mode (a pole pair) needs two steps to pay off, and a third guards against one step of
// LM landing in a poorer local minimum.
constexpr int kOrderSearchPatience = 3;

struct RationalFitOptions {
  int num_order = -1;  // m (B has m+1 coefficients), 0..kMaxFitOrder; -1 = chosen with den_order
  int den_order = -1;  // n, 0..kMaxFitOrder; -1 = chosen by `criterion` from n = 1 up
  int delay = -1;      // d in [0, 1000] (< M on a grid); -1 = searched over min_delay..max_delay
  int min_delay = 0;   // >= 0
  int max_delay = 10;  // [min_delay, 1000], on a grid at most MaxSearchDelay(M)
  // Upper n of the search, 1..kMaxFitOrder (m = n when searched); it stops earlier once
  // kOrderSearchPatience orders in a row have not improved the criterion.
  int max_order = kMaxFitOrder;
  OrderCriterion criterion = OrderCriterion::kBic;
  double max_freq_hz = 0.0;  // use points with freq_hz <= this; 0 = all
  FitWeighting weighting = FitWeighting::kInverseSigma;
  int sk_iterations = 30;       // Sanathanan-Koerner iterations after Levy, >= 0
  int max_lm_iterations = 200;  // Ceres LM iterations, >= 0 (0 = linear fit only)
};

// One order the search tried (RationalFitResult::order_trials), for a report's table.
struct OrderTrial {
  int num_order = 0, den_order = 0, delay = 0;
  double criterion = 0.0;         // AIC/BIC of the fit at these orders
  double cost = 0.0;              // as RationalFitResult::final_cost
  double fit_percent = 0.0;       // as RationalFitResult::fit_percent
  double linear_condition = 0.0;  // as RationalFitResult::linear_condition
  bool success = false;           // finite and stable (only these can be chosen)
};

struct RationalFitResult {
  TransferFunction model;  // z^-delay num/den, den[0] = 1, sample period of the data
  int num_order = 0, den_order = 0, delay = 0;
  std::vector<Complex> poles;  // from the fitted second-order sections (accurate)
  bool success = false;        // a finite, stable model was produced
  std::string termination;     // Ceres termination type of the LM result, or "LINEAR_ONLY"
                               // when the linear fit is returned (no LM, or LM discarded)
  std::string message;         // human-readable summary (Ceres message, criterion, ...)
  double initial_cost = 0.0;   // 1/2 sum of squared weighted residuals, before LM
  double final_cost = 0.0;     // after LM
  int iterations = 0;          // LM iterations used
  // Standard deviations of [b_0..b_m, a_1..a_n] from the Jacobian at the optimum
  // (cov = s^2 (J^T J)^-1, s^2 = weighted residual variance, ~1/2 when weighted by 1/sigma).
  // Empty if the Jacobian is rank deficient.
  std::vector<double> parameter_std;
  // 100 (1 - ||G_fit - G_data|| / ||G_data - mean(G_data)||) over the fitted points.
  double fit_percent = 0.0;
  double criterion_value = 0.0;  // AIC/BIC of the chosen model
  // Condition number estimate of the linear (Levy/SK) fit's column-scaled matrix at the
  // chosen delay (docs/identification.md).
  double linear_condition = 0.0;
  // The order search (den_order = -1): every order tried, in order; empty otherwise.
  std::vector<OrderTrial> order_trials;
  // The search ended at max_order (or at the most parameters the points allow) while the
  // criterion was still improving: the data may need a higher order. The warning says so
  // (also appended to `message`); empty when false.
  bool order_cap_reached = false;
  std::string order_cap_warning;
};

// The largest delay a search may reach on an M-bin grid, (M - 1) / 2: there z^-M = 1, so a
// delay d is the lead M - d, and beyond M/2 the lead is the shorter reading
// (docs/identification.md).
int MaxSearchDelay(int period_samples);

// Never throws on non-convergence (see success/termination/message). Throws
// std::invalid_argument for bad options or data (fewer points than parameters,
// non-finite values, negative variances, a delay >= M or a search beyond MaxSearchDelay(M)
// on data with period_samples M).
RationalFitResult FitRational(const FrequencyResponseData& data, const RationalFitOptions& options);

// The fit's residual on each data point with freq_hz <= max_freq_hz (0 = all), for a
// residual plot.
struct FitResidualPoint {
  double freq_hz = 0.0;
  Complex error;                // G_fit - G_data
  double relative_error = 0.0;  // |G_fit - G_data| / |G_data|
};
std::vector<FitResidualPoint> FitResiduals(const TransferFunction& g,
                                           const FrequencyResponseData& data,
                                           double max_freq_hz = 0.0);

// The largest relative_error of FitResiduals: max_k |G_fit - G_data| / |G_data|.
double MaxRelativeError(const TransferFunction& g, const FrequencyResponseData& data,
                        double max_freq_hz = 0.0);

}  // namespace rcbench
