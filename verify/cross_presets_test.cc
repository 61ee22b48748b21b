// Every variant on every stage (variants/presets.h, docs/variants.md "Cross-stage
// presets"): each (variant, preset) design is proved stable on its own stage
// by the exact tests (argument principle and the closed-loop state matrix) and checked
// against its structure's sufficient small-gain conditions.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "plant/presets.h"
#include "variants/controller.h"
#include "variants/inverse_presets.h"
#include "variants/presets.h"
#include "variants/zpetc_rc.h"
#include "verify/argument_principle.h"
#include "verify/closed_loop.h"
#include "verify/loop.h"
#include "verify/stability.h"

namespace rcbench {
namespace {

std::vector<std::pair<std::string, std::string>> AllCombinations() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& v : VariantNames())
    for (const std::string& p : ControllerPresetNames(v)) out.emplace_back(v, p);
  return out;
}

// The measurements log, written only under ctest (which sets RCBENCH_BUILD_DIR), so that
// a test binary run by hand leaves nothing in its working directory.
std::ofstream MeasurementsLog() {
  std::ofstream log;  // unopened: writes go nowhere
  if (const char* dir = std::getenv("RCBENCH_BUILD_DIR"))
    log.open(std::string(dir) + "/cross_presets_measurements.txt");
  return log;
}

TEST_CASE("every variant has a preset on every stage", "[verify][presets]") {
  const std::vector<std::string> stages = PlantPresetNames();
  for (const std::string& v : VariantNames()) {
    CAPTURE(v);
    const std::vector<std::string> names = ControllerPresetNames(v);
    CHECK(names.size() == stages.size());
    for (const std::string& s : stages)
      CHECK(std::find(names.begin(), names.end(), s) != names.end());
  }
  CHECK(AllCombinations().size() == VariantNames().size() * stages.size());
  CHECK_THROWS_AS(DesignFromPreset("pid-notch", "paper-xyz"), std::invalid_argument);
  CHECK_THROWS_AS(PresetPeriodSamples("paper-xyz"), std::invalid_argument);
}

TEST_CASE("cross-stage specs follow the stated rules", "[verify][presets]") {
  const PlantPreset stage = GetPlantPreset("paper-fir-inversion");
  const PidNotchSpec pid = PidNotchPresetSpec("paper-fir-inversion");
  const StandardRcSpec rc = StandardRcPresetSpec("paper-fir-inversion");
  const NoncausalFirRcSpec fir = NoncausalFirRcPresetSpec("paper-fir-inversion");
  // Notch from the stage's first mode, N = 250, the stage's rate.
  CHECK(pid.notch_freq_hz == stage.spec.modes.front().freq_hz);
  CHECK(pid.notch_zeta == stage.spec.modes.front().zeta);
  CHECK(rc.notch_freq_hz == stage.spec.modes.front().freq_hz);
  CHECK(rc.period_samples == 250);
  CHECK(fir.period_samples == 250);
  CHECK(pid.sample_period_s == stage.spec.sample_period_s);
  // Loop-gain rule: Ki G(1) and K G(1) are paper 002's (both stages have 1.90 um/V, so
  // the gains agree to round-off).
  double dc = 0.0;
  for (const Mode& m : stage.spec.modes) dc += m.dc_gain;
  constexpr double kRoundoff = 1e-12;  // one division of two O(1) doubles
  CHECK(pid.ki_per_s * dc == Approx(500.0 * 1.9).epsilon(kRoundoff));
  CHECK(rc.d_ki_per_s * dc == Approx(200.0 * 1.9).epsilon(kRoundoff));
  CHECK(fir.rc_gain * dc == Approx(0.3 * 1.9).epsilon(kRoundoff));
  // Unchanged: Q and FIR cut-offs in Hz, the lead time of (18), the window.
  CHECK(rc.q_cutoff_hz == 200.0);
  CHECK(rc.m1_samples == 8);
  CHECK(rc.m2_samples == 8);
  CHECK(fir.cutoff_hz == 400.0);
  CHECK(fir.fir_taps == 0);  // 2N - 1 = 499 taps at N = 250
  // The own-stage specs are unchanged by the rules (gain scale exactly 1).
  const PidNotchSpec own = PaperNoncausalFirPidNotchSpec();
  CHECK(own.ki_per_s == 500.0);
  CHECK(PaperNoncausalFirStandardRcSpec().d_ki_per_s == 200.0);
  CHECK(PaperNoncausalFirNoncausalFirRcSpec().rc_gain == 0.3);
  CHECK(PaperNoncausalFirNoncausalFirRcSpec().c_ki_per_s == 1.0);
}

TEST_CASE("fig2-rc presets meet condition (3) by construction, keeping the papers' taps",
          "[verify][presets][cond3]") {
  for (const std::string variant : {"zpetc-rc", "fir-inverse-rc"}) {
    CAPTURE(variant);
    const ControllerDesign d = DesignFromPreset(variant, "paper-fir-inversion");
    // Paper 000's lengths: N + 1 = 251 for the FIR inverse, 2 (N - d - s) + 1 for ZPETC.
    const std::size_t taps =
        variant == "fir-inverse-rc"
            ? 251
            : 2 * (250 - static_cast<std::size_t>(d.spec.As<ZpetcRcRecord>("test").d +
                                                  d.spec.As<ZpetcRcRecord>("test").s)) +
                  1;
    CHECK(d.Block("H1").num.size() == taps);
    const PlantModel pm = PlantModelFromSpec(GetPlantPreset("paper-fir-inversion").spec);
    bool seen = false;
    for (const CheckResult& c : SmallGainChecks(d, pm.tf)) {
      if (c.name != "cond3") continue;
      seen = true;
      CAPTURE(c.value, c.worst_freq_hz);
      CHECK(c.pass);
      CHECK(c.value < 1.0);
      // The scaling costs at most the ripple it removes: the peak stays within 0.3 %.
      constexpr double kRippleOfHamming251 = 3e-3;
      CHECK(c.value > 1.0 - kRippleOfHamming251);
    }
    CHECK(seen);
  }
}

TEST_CASE("every (variant, stage) preset is stable on its stage (exact and small-gain)",
          "[verify][presets]") {
  std::ofstream log = MeasurementsLog();
  for (const auto& [variant, preset] : AllCombinations()) {
    CAPTURE(variant, preset);
    const ControllerDesign d = DesignFromPreset(variant, preset);
    const PlantPreset stage = GetPlantPreset(preset);
    if (d.structure != "feedback") CHECK(d.period_samples == PresetPeriodSamples(preset));
    CHECK(d.sample_period_s == stage.spec.sample_period_s);
    const PlantModel pm = PlantModelFromSpec(stage.spec);
    const LoopModel loop = BuildLoop(d, pm);

    // Exact test 1: argument principle (no pole outside, marginal only the hidden mode).
    const ArgumentPrincipleResult ap = ArgumentPrincipleTest(loop);
    CHECK(ap.grid_ok);
    CHECK(ap.unstable_closed_loop == 0);
    CHECK(ap.marginal == loop.hidden_modes_at_one);
    CHECK(ap.stable);

    // Exact test 2: eigenvalues of the closed-loop state matrix agree.
    const ClosedLoopSpectrum eig = ClosedLoopEigen(loop, /*keep_eigenvalues=*/true);
    CHECK(eig.unstable == 0);
    CHECK(eig.marginal == loop.hidden_modes_at_one);
    double rho_without_hidden = 0.0;  // largest |lambda| not at the hidden z = 1 mode
    for (const auto& l : eig.eigenvalues)
      if (std::abs(l - 1.0) > kEigenMarginalBand)
        rho_without_hidden = std::max(rho_without_hidden, std::abs(l));
    CHECK(rho_without_hidden < 1.0);

    // Sufficient conditions of the structure and its side conditions.
    std::string summary;
    for (const CheckResult& c : SmallGainChecks(d, pm.tf)) {
      CAPTURE(c.name, c.value, c.worst_freq_hz, c.message);
      // A kImplies condition only serves to imply another (paper 000's cond3/cond4 split of
      // (2), docs/inverse-rc.md; high-order-rc's plain bound): not required. parallel-rc's
      // small gain, its DC mode removed, is (docs/verification.md).
      const bool required = c.role != CheckRole::kImplies;
      if (required) CHECK(c.pass);
      char buf[96];
      std::snprintf(buf, sizeof buf, " %s %.6g@%.4gHz", c.name.c_str(), c.value, c.worst_freq_hz);
      summary += buf;
    }
    char head[200];
    std::snprintf(head, sizeof head,
                  "%-16s %-19s N=%d states=%d rho=%.9f (without hidden %.9f) AP winding=%d "
                  "marginal=%d min|Delta|=%.3g:",
                  variant.c_str(), preset.c_str(), d.period_samples, eig.states,
                  eig.spectral_radius, rho_without_hidden, ap.winding, ap.marginal,
                  ap.min_abs_delta);
    std::printf("%s%s\n", head, summary.c_str());
    log << head << summary << "\n";
  }
}

TEST_CASE("ZPETC fit order rule: the stage's own paper's model order, confirmed by BIC",
          "[verify][presets]") {
  // Paper 000 fits order 6 to its stage; paper 002's model (9) of its stage is order 2.
  CHECK(InversePresetIdentificationFor("paper-fir-inversion").fit_order == 6);
  InversePresetIdentification id = InversePresetIdentificationFor("paper-noncausal-fir");
  CHECK(id.fit_order == 2);
  CHECK(id.period_samples == 500);
  // The fitter's own order criterion on the same ETFE picks the same order.
  id.fit_order = -1;
  const InversePresetData bic = IdentifyStage("paper-noncausal-fir", id);
  CAPTURE(bic.fit_message);
  CHECK(bic.fitted_model.den.size() == 3);
}

}  // namespace
}  // namespace rcbench
