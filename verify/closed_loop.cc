#include "verify/closed_loop.h"

#include <chrono>
#include <stdexcept>

namespace rcbench {

ClosedLoopMatrix AssembleClosedLoop(const LoopModel& loop) {
  const int k = static_cast<int>(loop.blocks.size());
  std::vector<StateSpace> ss;
  ss.reserve(k);
  int n = 0;
  ClosedLoopMatrix out;
  for (const LoopBlock& b : loop.blocks) {
    ss.push_back(b.ss ? *b.ss : ToStateSpace(b.tf));
    out.block_states.push_back(ss.back().order());
    n += ss.back().order();
  }
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n), bb = Eigen::MatrixXd::Zero(n, k),
                  cc = Eigen::MatrixXd::Zero(k, n), dd = Eigen::MatrixXd::Zero(k, k);
  int off = 0;
  std::vector<int> offs;
  for (int i = 0; i < k; ++i) {
    const int ni = ss[i].order();
    offs.push_back(off);
    a.block(off, off, ni, ni) = ss[i].a;
    bb.block(off, i, ni, 1) = ss[i].b;
    cc.block(i, off, 1, ni) = ss[i].c;
    dd(i, i) = ss[i].d(0, 0);
    off += ni;
  }
  // Block outputs y = C x + D v, inputs v = M y + ext r  =>  y = (I - D M)^-1 (C x + D ext r).
  const Eigen::MatrixXd idm = Eigen::MatrixXd::Identity(k, k) - dd * loop.m;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(idm);
  if (!lu.isInvertible())
    throw std::invalid_argument(
        "closed loop is not well posed: I - D M is singular (algebraic loop)");
  const Eigen::MatrixXd yx = lu.solve(cc);             // y from x
  const Eigen::VectorXd yr = lu.solve(dd * loop.ext);  // y from r
  out.a = a + bb * (loop.m * yx);
  out.b = bb * (loop.m * yr + loop.ext);
  out.c_y = yx.row(0);
  out.d_y = yr(0);
  return out;
}

ClosedLoopSpectrum ClosedLoopEigen(const LoopModel& loop, bool keep, double band) {
  const ClosedLoopMatrix m = AssembleClosedLoop(loop);
  ClosedLoopSpectrum s;
  s.states = static_cast<int>(m.a.rows());
  const auto t0 = std::chrono::steady_clock::now();
  Eigen::EigenSolver<Eigen::MatrixXd> es(m.a, /*computeEigenvectors=*/false);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (es.info() != Eigen::Success)
    throw std::runtime_error("closed-loop eigenvalues did not converge");
  for (int i = 0; i < s.states; ++i) {
    const double r = std::abs(es.eigenvalues()(i));
    s.spectral_radius = std::max(s.spectral_radius, r);
    if (r > 1.0 + band)
      ++s.unstable;
    else if (r >= 1.0 - band)
      ++s.marginal;
    if (keep) s.eigenvalues.push_back(es.eigenvalues()(i));
  }
  return s;
}

}  // namespace rcbench
