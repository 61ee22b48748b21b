#include "core/float_fir.h"

#include <algorithm>
#include <stdexcept>

#include "core/dot.h"

namespace rcbench {

FloatFirFilter::FloatFirFilter(std::span<const double> taps)
    : taps_(taps.begin(), taps.end()), buf_(2 * taps.size(), 0.0f) {
  if (taps_.empty()) throw std::invalid_argument("FloatFirFilter: taps is empty (need >= 1)");
}

double FloatFirFilter::Output() const noexcept {
  return Dot(taps_.data(), buf_.data() + pos_, taps_.size());
}

void FloatFirFilter::Reset() noexcept {
  std::fill(buf_.begin(), buf_.end(), 0.0f);
  pos_ = 0;
}

}  // namespace rcbench
