// RAII wrappers for FFTW plans: the plan and its fftw_malloc buffers are made once in
// the constructor; Forward/Inverse copy in, execute, copy out. Planning is serialised
// by a global mutex (FFTW's planner is not thread-safe); execution is.
//   RealFft fft(512);
//   fft.Forward(x, X);  // x: 512 reals, X: 257 complex bins
#pragma once

#include <complex>
#include <span>

namespace rcbench {

class RealFft {
 public:
  explicit RealFft(int size);
  ~RealFft();
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  int size() const { return size_; }
  // X[k] = sum_n x[n] e^{-j 2 pi k n / size}, k = 0..size/2.
  void Forward(std::span<const double> x, std::span<std::complex<double>> X);
  // x[n] = (1/size) sum_k X[k] e^{+j 2 pi k n / size} over the full Hermitian spectrum.
  void Inverse(std::span<const std::complex<double>> X, std::span<double> x);

 private:
  void Release() noexcept;  // frees what exists; the caller holds the planner mutex

  int size_;
  double* real_ = nullptr;
  void* spec_ = nullptr;  // fftw_complex*
  void* fwd_ = nullptr;   // fftw_plan
  void* inv_ = nullptr;   // fftw_plan
};

}  // namespace rcbench
