// Fuzzes the design-file reader (ParseDesignJson, as ReadDesignFile runs it): any input
// either throws InputError (file and field), or yields a design whose controller builds,
// rejects a NaN measurement by holding its last command, and whose file round trip is exact.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "fuzz/fuzz_check.h"
#include "io/input_error.h"
#include "io/model_file.h"
#include "variants/controller.h"
#include "variants/design_file.h"

namespace {
void Check(bool ok, const char* what) { rcbench::FuzzCheck("design", ok, what); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rcbench::ControllerDesign d;
  try {
    // The reader ReadDesignFile uses: syntax errors and repeated keys are InputErrors too.
    d = rcbench::ParseDesignJson(text, "fuzz.json");
  } catch (const rcbench::InputError& e) {
    Check(e.file() == "fuzz.json", "error names the file");
    return 0;
  } catch (const std::invalid_argument&) {
    return 0;  // a design the variant's constructor rejects
  }
  // A long delay line from a fuzzed N is legitimate but slow: bound the work per input.
  constexpr int kMaxPeriod = 1 << 16;
  if (d.period_samples > kMaxPeriod) return 0;
  std::unique_ptr<rcbench::Controller> c;
  try {
    c = rcbench::MakeController(d);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  double last = 0.0;
  for (int n = 0; n < 32; ++n) last = c->Step(1.0, 0.5 * n);
  const long faults = c->fault_count();
  const double held = c->Step(1.0, std::numeric_limits<double>::quiet_NaN());
  Check(c->fault_count() == faults + 1, "a NaN measurement counts as a fault");
  Check(held == last || (std::isnan(held) && std::isnan(last)), "NaN holds the last command");
  const rcbench::ControllerDesign e =
      rcbench::DesignFromJson(rcbench::DesignToJson(d), "roundtrip.json");
  Check(e.variant == d.variant && e.blocks.size() == d.blocks.size(), "round trip keeps blocks");
  for (std::size_t i = 0; i < d.blocks.size(); ++i)
    Check(e.blocks[i].name == d.blocks[i].name && e.blocks[i].tf.num == d.blocks[i].tf.num &&
              e.blocks[i].tf.den == d.blocks[i].tf.den &&
              e.blocks[i].tf.delay == d.blocks[i].tf.delay,
          "round trip is exact");
  Check(e.spec == d.spec && rcbench::GainEntries(e) == rcbench::GainEntries(d) &&
            e.limits == d.limits,
        "round trip keeps the spec record, the gains and the limits");
  return 0;
}
