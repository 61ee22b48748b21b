// Fuzzes the sweep shard reader (verify/sweep.h SweepRowsFromCsv, what `rcbench sweep
// --merge` reads): any input either throws InputError naming the file, or yields a shard
// that SweepRowsToCsv writes back into a file read as the same rows.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz/fuzz_check.h"
#include "io/input_error.h"
#include "verify/sweep.h"

namespace {
void Check(bool ok, const char* what) { rcbench::FuzzCheck("sweep csv", ok, what); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rcbench::SweepShardFile f;
  try {
    f = rcbench::SweepRowsFromCsv(text, "fuzz.csv");
  } catch (const rcbench::InputError& e) {
    Check(e.file() == "fuzz.csv", "error names the file");
    return 0;
  }
  const std::string again = rcbench::SweepRowsToCsv(f.meta, f.rows);
  rcbench::SweepShardFile g;
  try {
    g = rcbench::SweepRowsFromCsv(again, "rt.csv");
  } catch (const rcbench::InputError&) {
    Check(false, "what the writer writes reads back");
  }
  Check(g.rows.size() == f.rows.size(), "round trip keeps the rows");
  for (size_t i = 0; i < f.rows.size(); ++i) {
    const rcbench::SweepRow &a = f.rows[i], &b = g.rows[i];
    Check(a.point.index == b.point.index && a.point.variant == b.point.variant,
          "round trip keeps each point");
    Check(a.stable == b.stable && a.unstable_poles == b.unstable_poles,
          "round trip keeps stability");
    Check(rcbench::SameDouble(a.e_rms_pct, b.e_rms_pct) &&
              rcbench::SameDouble(a.e_max_pct, b.e_max_pct),
          "round trip keeps the errors exactly");
  }
  return 0;
}
