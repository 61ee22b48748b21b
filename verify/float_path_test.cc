// The tracking-error cost of the float FIR path (FirPrecision::kFloat): every FIR-based
// variant on both stages, the paper's reference, ideal and with the identification's
// sensor noise, double against float in the same closed loop.
#include <catch2/catch.hpp>
#include <cstdio>
#include <string>

#include "variants/presets.h"
#include "verify/claims.h"
#include "verify/reference.h"

namespace rcbench {
namespace {

const char* PaperReference(const std::string& preset) {
  return preset == "paper-fir-inversion" ? "triangle:40Hz:5um" : "sine:20Hz:1um";
}

}  // namespace

TEST_CASE("float path: tracking-error cost against double", "[verify][float]") {
  // Noise-free: float stores taps and samples with a unit round-off of 6e-8; on references
  // of 1-5 um through memories of up to 1000 taps that is an error floor of order
  // 6e-8 * 5 um * sqrt(1000) ~ 1e-5 um. The bound is ten times that: 0.1 nm, a tenth of
  // the 1 nm the papers' tables resolve.
  constexpr double kMaxFloatFloorUm = 1e-4;
  // With sensor noise (sigma 38.8 nm) the float round-off is far below the noise floor:
  // the e_rms of the two paths must agree within 1 %.
  constexpr double kMaxNoisyRelDiff = 0.01;
  constexpr int kPeriods = 40;
  for (const std::string variant : {"noncausal-fir-rc", "zpetc-rc", "fir-inverse-rc"}) {
    for (const std::string& preset : ControllerPresetNames(variant)) {
      const ControllerDesign d = DesignFromPreset(variant, preset);
      const ReferenceSpec ref = ParseReference(PaperReference(preset));
      for (const ClaimConditions& cond : {IdealConditions(), SensorConditions(preset)}) {
        CAPTURE(variant, preset, cond.name);
        const SimulationResult sd = RunTracking(d, preset, ref, cond, kPeriods, 7);
        const SimulationResult sf =
            RunTracking(d, preset, ref, cond, kPeriods, 7, FirPrecision::kFloat);
        REQUIRE(sd.metrics.finite);
        REQUIRE(sf.metrics.finite);
        const double ed = sd.metrics.e_rms_um, ef = sf.metrics.e_rms_um;
        std::printf("float path %-17s %-20s %-6s e_rms double %.4g um, float %.4g um (%+.3g um)\n",
                    variant.c_str(), preset.c_str(), cond.name.c_str(), ed, ef, ef - ed);
        if (cond.name == "ideal") {
          CHECK(std::abs(ef - ed) < kMaxFloatFloorUm);  // float neither worse nor (oddly) better
        } else {
          CHECK(std::abs(ef - ed) < kMaxNoisyRelDiff * ed);
        }
      }
    }
  }
}

}  // namespace rcbench
