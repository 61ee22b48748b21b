// Numbers as text, the one printf-%g formatter below reports/ (which adds its table
// conventions, reports/document.h FormatNumber):
//   FormatSignificant(0.1, 3) == "0.1";  FormatSignificant(x, kRoundTripDigits) reads back as x
#pragma once

#include <string>

namespace rcbench {

// Significant digits that make any double read back exactly (IEEE binary64: 17).
inline constexpr int kRoundTripDigits = 17;

// "%.*g" with `significant_digits` in [1, kRoundTripDigits] (clamped); "nan", "inf", "-inf"
// for the non-finite values.
std::string FormatSignificant(double v, int significant_digits);

}  // namespace rcbench
