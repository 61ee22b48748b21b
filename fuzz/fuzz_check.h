// The fuzz targets' invariant check: a violated invariant prints the target and the
// invariant, then aborts, which libFuzzer reports as a crash with its input.
//   FuzzCheck("csv", rows_equal, "round trip is exact");
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace rcbench {

inline void FuzzCheck(const char* target, bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "%s fuzz invariant violated: %s\n", target, what);
    std::abort();
  }
}

// Equal, or both NaN: what an exact round trip of a double keeps.
inline bool SameDouble(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

}  // namespace rcbench
