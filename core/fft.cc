#include "core/fft.h"

#include <fftw3.h>

#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

namespace rcbench {
namespace {
std::mutex& PlannerMutex() {
  static std::mutex m;
  return m;
}
}  // namespace

RealFft::RealFft(int size) : size_(size) {
  if (size < 1) throw std::invalid_argument("RealFft: size must be >= 1");
  std::lock_guard<std::mutex> lock(PlannerMutex());
  real_ = static_cast<double*>(fftw_malloc(sizeof(double) * size));
  auto* spec = static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * (size / 2 + 1)));
  spec_ = spec;
  // FFTW_ESTIMATE: plans are deterministic (no timing), so results are reproducible.
  if (real_ && spec) {
    fwd_ = fftw_plan_dft_r2c_1d(size, real_, spec, FFTW_ESTIMATE);
    inv_ = fftw_plan_dft_c2r_1d(size, spec, real_, FFTW_ESTIMATE);
  }
  if (!real_ || !spec || !fwd_ || !inv_) {
    Release();  // the destructor does not run for a constructor that throws
    throw std::runtime_error("RealFft: FFTW allocation or planning failed for size " +
                             std::to_string(size));
  }
}

RealFft::~RealFft() {
  std::lock_guard<std::mutex> lock(PlannerMutex());
  Release();
}

void RealFft::Release() noexcept {
  if (fwd_) fftw_destroy_plan(static_cast<fftw_plan>(fwd_));
  if (inv_) fftw_destroy_plan(static_cast<fftw_plan>(inv_));
  fftw_free(real_);  // fftw_free(nullptr) is a no-op, as free()
  fftw_free(spec_);
  fwd_ = inv_ = spec_ = nullptr;
  real_ = nullptr;
}

void RealFft::Forward(std::span<const double> x, std::span<std::complex<double>> X) {
  if (static_cast<int>(x.size()) != size_ || static_cast<int>(X.size()) != size_ / 2 + 1)
    throw std::invalid_argument("RealFft::Forward: wrong buffer sizes");
  std::memcpy(real_, x.data(), sizeof(double) * size_);
  fftw_execute(static_cast<fftw_plan>(fwd_));
  std::memcpy(X.data(), spec_, sizeof(fftw_complex) * (size_ / 2 + 1));
}

void RealFft::Inverse(std::span<const std::complex<double>> X, std::span<double> x) {
  if (static_cast<int>(x.size()) != size_ || static_cast<int>(X.size()) != size_ / 2 + 1)
    throw std::invalid_argument("RealFft::Inverse: wrong buffer sizes");
  std::memcpy(spec_, X.data(), sizeof(fftw_complex) * (size_ / 2 + 1));
  fftw_execute(static_cast<fftw_plan>(inv_));  // c2r destroys its input; spec_ is scratch
  const double scale = 1.0 / size_;
  for (int i = 0; i < size_; ++i) x[i] = real_[i] * scale;
}

}  // namespace rcbench
