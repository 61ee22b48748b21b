#include "core/format.h"

#include <algorithm>
#include <cstdio>

namespace rcbench {

std::string FormatSignificant(double v, int significant_digits) {
  char buf[40];  // sign, 17 digits, point, exponent: 25 at most
  std::snprintf(buf, sizeof buf, "%.*g", std::clamp(significant_digits, 1, kRoundTripDigits), v);
  return buf;
}

}  // namespace rcbench
