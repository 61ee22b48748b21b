#include "core/float_fir.h"

#include <algorithm>
#include <stdexcept>

#include "core/dot.h"

namespace rcbench {

FloatFirFilter::FloatFirFilter(std::span<const double> taps)
    : taps_(taps.begin(), taps.end()), buf_(2 * taps.size(), 0.0f) {
  if (taps_.empty()) throw std::invalid_argument("FloatFirFilter: taps is empty (need >= 1)");
}

double FloatFirFilter::Step(double x) noexcept {
  const std::size_t n = taps_.size();
  pos_ = (pos_ == 0 ? n : pos_) - 1;
  buf_[pos_] = buf_[pos_ + n] = static_cast<float>(x);
  return Dot(taps_.data(), buf_.data() + pos_, n);
}

void FloatFirFilter::Reset() noexcept {
  std::fill(buf_.begin(), buf_.end(), 0.0f);
  pos_ = 0;
}

}  // namespace rcbench
