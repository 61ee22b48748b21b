// Paper 000 Sec. III-B: repetitive control of Fig. 2 with the model-less FIR inverse,
// H3 = window * (IDFT of 1/G_hat(k) on the N-bin ETFE grid, circularly shifted by
// D = floor(N/2)), H2 = z^-D, H1 a linear-phase low-pass with 2(N - D) + 1 taps: N + 1 for
// even N, N + 2 for odd N (docs/inverse-rc.md).
//   FrequencyResponseData g = Etfe(u, y, {.period_samples = 250});
//   ControllerDesign d = DesignFirInverseRc({.period_samples = 250}, g);
//   FirInverseRc c(d);   double u = c.Step(r, y);
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "plant/frequency_response_data.h"
#include "variants/controller.h"
#include "variants/fir_design.h"
#include "variants/zpetc_rc.h"

namespace rcbench {

// The variant's registered name (variants/registry.h).
inline constexpr const char* kFirInverseRcName = "fir-inverse-rc";

struct FirInverseRcSpec {
  int period_samples = 250;               // N = M, the ETFE's DFT grid, [4, kMaxPeriodSamples]
  double h1_cutoff_hz = 1000.0;           // H1 low-pass cut-off, (0, fs/2)
  Window h1_window = Window::kHamming;    // window of H1's windowed-sinc design
  Window inverse_window = Window::kHann;  // window on the shifted inverse impulse response
  double h1_kaiser_beta = 8.0;            // [0, kMaxKaiserBeta], Window::kKaiser only
  double inverse_kaiser_beta = 8.0;       // [0, kMaxKaiserBeta], Window::kKaiser only
  // 1/G(k) is set to 0 above this frequency (0 = keep every bin up to the last measured one).
  double inverse_max_hz = 0.0;                                // Hz, finite >= 0
  double u_min_v = -std::numeric_limits<double>::infinity();  // actuator limits, min < max
  double u_max_v = std::numeric_limits<double>::infinity();
};

// 1/G(k) on k = 0..floor(M/2) with the documented fills: interior bins missing from the
// FRD are interpolated (log-magnitude and unwrapped phase, linear in k); bins below the
// first measured bin (DC when the ETFE omits it) take an even-quadratic magnitude
// extrapolation and a phase going linearly to the nearest multiple of pi at DC; bins above
// the last measured bin or above max_hz are 0; DC and Nyquist are made real.
struct InverseSpectrum {
  std::vector<Complex> value;  // k = 0..M/2
  std::vector<bool> measured;  // the bin came from the FRD
  int filled = 0, zeroed = 0;  // bins interpolated/extrapolated, bins set to 0
};
// Throws std::invalid_argument if the FRD is not on the M-bin grid (period_samples, bin,
// sample period) or has no usable bin.
InverseSpectrum InverseOnGrid(const FrequencyResponseData& etfe, int period_samples, double max_hz);

// Shift of the inverse impulse response: floor(M/2) (M/2 as in the paper for even M).
int InverseShift(int period_samples);
// Window weights for the shifted response, symmetric about InverseShift(M): even M uses
// the first M points of the symmetric (M+1)-point window (periodic window), odd M the
// inner M points of the (M+2)-point window.
std::vector<double> InverseWindow(Window w, int period_samples, double kaiser_beta = 8.0);
// H3 taps (lag 0 first, M taps): w(n) * g_i((n - M/2) mod M).
std::vector<double> FirInverseTaps(const InverseSpectrum& inv, int period_samples, Window w,
                                   double kaiser_beta = 8.0);

// A fir-inverse-rc design's spec record (variants/design_spec.h): its FirInverseRcSpec and
// what the design derived from it and the ETFE; design.json's spec object.
struct FirInverseRcRecord : FirInverseRcSpec {
  int inverse_shift_samples = 0;  // H2's delay, InverseShift(N)
  int h1_taps = 0;
  int filled_bins = 0, zeroed_bins = 0;  // InverseSpectrum's counts
  std::optional<double> snr_db;          // the identification's SNR (a stage preset's design)
  static constexpr const char* kKind = "fir-inverse-rc spec";
  static const std::vector<SpecField<FirInverseRcRecord>>& SpecFields();
};

// The model-less design: only the ETFE, never a model. Throws std::invalid_argument for
// bad spec fields or an FRD that is not on the N-bin grid.
ControllerDesign DesignFirInverseRc(const FirInverseRcSpec& spec,
                                    const FrequencyResponseData& etfe);

class FirInverseRc final : public Fig2RcController {
 public:
  // Throws unless variant == kFirInverseRcName.
  explicit FirInverseRc(ControllerDesign design, FirPrecision precision = FirPrecision::kDouble);
};

}  // namespace rcbench
