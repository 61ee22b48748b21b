#include "variants/presets.h"

#include <stdexcept>

#include "variants/inverse_presets.h"

namespace rcbench {

PidNotchSpec PaperNoncausalFirPidNotchSpec() {
  PidNotchSpec s;
  s.kp = 0.0;  // Sec. IV-B: Kp = 0, Ki = 500, Kd = 0
  s.ki_per_s = 500.0;
  s.kd_s = 0.0;
  s.notch_freq_hz = 509.0;  // "tuned to 509 Hz with an estimated damping of 0.0045"
  s.notch_zeta = 0.0045;
  s.sample_period_s = 1e-4;  // 10 kHz (docs/variants.md: model (9) and N = 500 need it)
  return s;
}

StandardRcSpec PaperNoncausalFirStandardRcSpec() {
  StandardRcSpec s;
  s.period_samples = 500;  // N = 500 at 10 kHz: the 20 Hz period (docs/variants.md)
  s.q_cutoff_hz = 200.0;   // first-order Butterworth, designed at 10 kHz
  s.m1_samples = 4;        // (18)
  s.m2_samples = 4;
  s.d_ki_per_s = 200.0;  // the DC residue of (16), (0.0025 + 0.0175)/Ts at 10 kHz
  s.notch_freq_hz = 509.0;
  s.notch_zeta = 0.0045;
  s.sample_period_s = 1e-4;
  return s;
}

NoncausalFirRcSpec PaperNoncausalFirNoncausalFirRcSpec() {
  NoncausalFirRcSpec s;
  s.period_samples = 500;
  s.fir_taps = 0;  // 2N - 1 = 999 nonzero taps spanning lags 1..999 (docs)
  s.cutoff_hz = 400.0;
  s.window = Window::kHamming;  // fir1's default window
  s.rc_gain = 0.3;              // K
  s.c_ki_per_s = 1.0;           // (19): 0.0001/(z - 1) = Ki Ts/(z - 1) at Ts = 1e-4 s
  s.sample_period_s = 1e-4;
  return s;
}

std::vector<std::string> ControllerPresetNames(const std::string& variant) {
  if (variant == "pid-notch" || variant == "standard-rc" || variant == "noncausal-fir-rc")
    return {"paper-noncausal-fir"};
  if (variant == "zpetc-rc" || variant == "fir-inverse-rc") return {"paper-fir-inversion"};
  throw std::invalid_argument("unknown variant '" + variant +
                              "' (allowed: pid-notch, standard-rc, noncausal-fir-rc, zpetc-rc, "
                              "fir-inverse-rc)");
}

ControllerDesign DesignFromPreset(const std::string& variant, const std::string& preset) {
  const std::vector<std::string> names = ControllerPresetNames(variant);
  bool known = false;
  for (const std::string& n : names) known = known || n == preset;
  if (!known) {
    std::string allowed;
    for (const std::string& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown preset '" + preset + "' for variant '" + variant +
                                "' (allowed: " + allowed + ")");
  }
  if (variant == "pid-notch") return DesignPidNotch(PaperNoncausalFirPidNotchSpec());
  if (variant == "standard-rc") return DesignStandardRc(PaperNoncausalFirStandardRcSpec());
  if (variant == "noncausal-fir-rc")
    return DesignNoncausalFirRc(PaperNoncausalFirNoncausalFirRcSpec());
  return DesignInversePreset(variant, preset);  // zpetc-rc, fir-inverse-rc (variantsB)
}

}  // namespace rcbench
