// State-space models and zero-order-hold discretisation.
// Discrete semantics: x[n+1] = A x[n] + B u[n], y[n] = C x[n] + D u[n].
//   ContinuousStateSpace mode = SecondOrderMode(2*pi*509, 0.0045, 1.9);
//   StateSpace g = DiscretizeZoh(mode, 1e-4);
#pragma once

#include <Eigen/Dense>

#include "core/transfer_function.h"

namespace rcbench {

struct ContinuousStateSpace {
  Eigen::MatrixXd a, b, c, d;  // SISO: b is n x 1, c is 1 x n, d is 1 x 1
  int order() const { return static_cast<int>(a.rows()); }
  Complex AtS(Complex s) const;
  Complex AtHz(double f_hz) const;
};

struct StateSpace {
  Eigen::MatrixXd a, b, c, d;
  double sample_period_s = 1.0;
  int order() const { return static_cast<int>(a.rows()); }
  Complex AtZ(Complex z) const;
  Complex AtHz(double f_hz) const;
};

// k wn^2 / (s^2 + 2 zeta wn s + wn^2) in modal (position, velocity) coordinates.
ContinuousStateSpace SecondOrderMode(double wn_rad_s, double zeta, double dc_gain);
// wc / (s + wc) * dc_gain.
ContinuousStateSpace FirstOrderLowPass(double wc_rad_s, double dc_gain = 1.0);
// Series connection: first a, then b (y = b(a(u))).
ContinuousStateSpace SeriesCt(const ContinuousStateSpace& a, const ContinuousStateSpace& b);
// Parallel sum (block diagonal A).
ContinuousStateSpace ParallelCt(const ContinuousStateSpace& a, const ContinuousStateSpace& b);

// Exact ZOH: [Ad Bd; 0 I] = expm([A B; 0 0] Ts) (Eigen's MatrixFunctions, Pade with
// scaling and squaring). Cd = C, Dd = D.
StateSpace DiscretizeZoh(const ContinuousStateSpace& sys, double sample_period_s);

// Appends an integer input delay of `samples` (as extra states).
StateSpace AddInputDelay(const StateSpace& sys, int samples);

// SISO transfer function of a discrete state space: den from the eigenvalues of A
// (factored form, accurate for lightly damped poles), num = den * Markov parameters
// truncated at order n. Structural zeros stay exact; leading zeros of num become delay;
// a trailing root at z = 0 (from a delay state) is kept in den.
TransferFunction ToTransferFunction(const StateSpace& sys);

// Controllable-canonical realisation of a proper transfer function with delay >= 0.
StateSpace ToStateSpace(const TransferFunction& g);

}  // namespace rcbench
