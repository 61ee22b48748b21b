// Exact closed-loop stability without O(n^3): the argument principle on the return
// difference of the interconnection, Delta(z) = det(I - M G(z)) (G = diag of the block
// responses), on the circle |z| = rho = 1 + kContourMargin. With P open-loop block poles
// outside the contour, the closed loop has Z = P - wind(Delta) poles outside it
// (det(zI - A_cl) = prod det(zI - A_i) Delta(z) / det(I - M D)). Delta is evaluated by FFT
// on a grid >= 16x the longest block span, and every interval whose phase step is
// >= pi/4 is bisected with direct evaluation until it is not (or a depth limit is hit,
// which is reported as an unresolved grid).
//   ArgumentPrincipleResult a = ArgumentPrincipleTest(BuildLoop(design, plant));
#pragma once

#include "verify/loop.h"

namespace rcbench {

// Two contours, rho = 1 +- margin: Z(1 + margin) poles are unstable, and
// Z(1 - margin) - Z(1 + margin) are marginal (on the unit circle to within the margin).
// "stable" allows only the loop's structurally hidden modes at z = 1 among the marginal
// ones (input-output stability; see LoopModel::hidden_modes_at_one). Block poles on the unit circle
// (integrators) lie between the contours and are counted by the pole count of each.
inline constexpr double kContourMargin = 1e-8;

struct ArgumentPrincipleResult {
  bool stable = false;
  int unstable_closed_loop = 0;   // Z on |z| = 1 + margin
  int marginal = 0;               // Z(1 - margin) - Z(1 + margin)
  int hidden_marginal = 0;        // of those, structurally hidden modes at z = 1 (loop.h)
  int unstable_open_loop = 0;     // P (block poles outside 1 + margin)
  int winding = 0;                // of Delta on |z| = 1 + margin, counter-clockwise
  int grid_points = 0;            // FFT size M
  int refined_points = 0;         // extra direct evaluations
  double max_phase_step_rad = 0;  // largest accepted phase step after refinement
  bool grid_ok = false;           // every step < pi/4 and the winding is an integer
  double min_abs_delta = 0.0;     // distance of the Nyquist curve from 0 (robustness)
  double seconds = 0.0;
};

struct ArgumentPrincipleOptions {
  int oversample = 16;  // grid points per sample of the longest block span, >= 16
  int min_grid = 1024;
  int max_depth = 40;                      // bisection levels per grid interval
  double contour_margin = kContourMargin;  // (0, 0.1)
  bool check_marginal = true;              // also run the inner contour
};

ArgumentPrincipleResult ArgumentPrincipleTest(const LoopModel& loop,
                                              const ArgumentPrincipleOptions& opt = {});

// One contour |z| = rho: Z = P - winding (fields as above, marginal = 0).
ArgumentPrincipleResult CountOutside(const LoopModel& loop, double rho,
                                     const ArgumentPrincipleOptions& opt);

// Response of g at z = rho e^{j 2 pi k / M}, k = 0..M/2, by FFT of the scaled coefficients.
std::vector<Complex> ResponseOnCircle(const TransferFunction& g, int fft_size, double rho);

}  // namespace rcbench
