// Exact closed-loop stability: the state matrix of plant + every controller block (each
// realised minimally: FIRs and delays as shift registers, IIR parts as small
// controllable-canonical state spaces, the plant from its own state space), assembled as
//   A_cl = A + B M (I - D M)^-1 C,
// and its spectral radius from Eigen's real Schur-based EigenSolver (O(n^3)).
//   ClosedLoopSpectrum s = ClosedLoopEigen(BuildLoop(design, plant));
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "verify/loop.h"

namespace rcbench {

struct ClosedLoopMatrix {
  Eigen::MatrixXd a;       // n x n
  Eigen::VectorXd b;       // from r
  Eigen::RowVectorXd c_y;  // plant output y
  double d_y = 0.0;
  std::vector<int> block_states;  // states per block
};
// Throws std::invalid_argument if the loop is not well posed (I - D M singular).
ClosedLoopMatrix AssembleClosedLoop(const LoopModel& loop);

struct ClosedLoopSpectrum {
  int states = 0;
  double spectral_radius = 0.0;
  int unstable = 0;  // eigenvalues with |lambda| > 1 + marginal_band
  int marginal = 0;  // eigenvalues with ||lambda| - 1| <= marginal_band
  std::vector<std::complex<double>> eigenvalues;
  double seconds = 0.0;  // time of the eigenvalue computation
};
// marginal_band: eigenvalues this close to the unit circle are reported as marginal (the
// accuracy of eigenvalues of a non-normal matrix with long shift registers).
inline constexpr double kEigenMarginalBand = 1e-8;
ClosedLoopSpectrum ClosedLoopEigen(const LoopModel& loop, bool keep_eigenvalues = false,
                                   double marginal_band = kEigenMarginalBand);

}  // namespace rcbench
