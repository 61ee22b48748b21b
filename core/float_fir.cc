#include "core/float_fir.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/dot.h"

namespace rcbench {

namespace {
constexpr std::size_t kVectorFloats = 16;  // one AVX-512 register of floats
}

FloatFirFilter::FloatFirFilter(std::span<const double> taps)
    : taps_(taps.begin(), taps.end()),
      capacity_(std::max<std::size_t>(taps.size(), 1) - 1 + kVectorFloats),
      buf_(2 * capacity_, 0.0f) {
  if (taps_.empty()) throw std::invalid_argument("FloatFirFilter: taps is empty (need >= 1)");
  // A finite double tap beyond float's range rounds to inf, and every output to inf or NaN.
  for (std::size_t k = 0; k < taps.size(); ++k)
    if (!(std::abs(taps[k]) <= std::numeric_limits<float>::max())) {
      std::ostringstream os;
      os << "FloatFirFilter: tap " << k << " = " << taps[k]
         << " is outside float's range; allowed |tap| <= " << std::numeric_limits<float>::max()
         << " (use the double precision for this filter)";
      throw std::invalid_argument(os.str());
    }
}

double FloatFirFilter::Output() const noexcept {
  const std::size_t n = taps_.size() - 1;
  const float past = n == 0 ? 0.0f : Dot(taps_.data() + 1, buf_.data() + pos_, n);
  return past + taps_[0] * pending_;
}

void FloatFirFilter::Reset() noexcept {
  std::fill(buf_.begin(), buf_.end(), 0.0f);
  pos_ = 0;
  pending_ = 0.0f;
}

}  // namespace rcbench
