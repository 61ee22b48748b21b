// Paper 000 Sec. III-A: repetitive control of Fig. 2 with the ZPETC inverse of a fitted
// model G = z^-d B/A, and the shared run-time of the fig2-rc structure
// u = H1 (H2 u + H3 e) used by zpetc-rc and fir-inverse-rc (docs/inverse-rc.md).
//   ControllerDesign d = DesignZpetcRc({.period_samples = 250}, fitted_model);
//   ZpetcRc c(d);   double u = c.Step(r, y);
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "core/aligned_fir.h"
#include "core/filters.h"
#include "core/transfer_function.h"
#include "variants/block_runtime.h"
#include "variants/controller.h"
#include "variants/fir_design.h"

namespace rcbench {

// The variant's registered name (variants/registry.h).
inline constexpr const char* kZpetcRcName = "zpetc-rc";

struct ZpetcRcSpec {
  int period_samples = 250;      // N, (d + s, kMaxPeriodSamples] (samples per reference period)
  double h1_cutoff_hz = 1000.0;  // H1 low-pass cut-off, (0, fs/2)
  Window h1_window = Window::kHamming;  // window of H1's windowed-sinc design
  double h1_kaiser_beta = 8.0;          // [0, kMaxKaiserBeta], Window::kKaiser only
  // Zeros of B with |z| >= this radius are unacceptable (B_u, reversed); the others are
  // cancelled (B_a, poles of H3). (0, 1]: above 1 H3 would be unstable.
  double unacceptable_radius = 1.0;
  double u_min_v = -std::numeric_limits<double>::infinity();  // actuator limits, u_min < u_max
  double u_max_v = std::numeric_limits<double>::infinity();
};

// The ZPETC factors of a model, for tests and reports.
struct ZpetcFactors {
  int d = 0;            // dead time: delay + leading zeros of the numerator
  int s = 0;            // number of unacceptable zeros (degree of B_u)
  Poly a;               // A, a0 = 1
  Poly b_a;             // acceptable factor, carries b0
  Poly b_u;             // unacceptable factor, monic (b_u[0] = 1)
  Poly b_u_reversed;    // B̄_u = z^-s B_u(z)
  double b_u_dc = 1.0;  // B_u(1)
  std::vector<Complex> acceptable_zeros, unacceptable_zeros;  // in z
};

// Throws std::invalid_argument for a zero numerator or a radius outside (0, 1].
ZpetcFactors FactorForZpetc(const TransferFunction& model, double unacceptable_radius);

// C_ZPETC without its lead: A B̄_u / (B_a B_u(1)^2) (= H3; C_ZPETC = z^{d+s} H3).
TransferFunction ZpetcInverse(const ZpetcFactors& f, double sample_period_s);

// A zpetc-rc design's spec record (variants/design_spec.h): its ZpetcRcSpec and the
// model's ZPETC factors it used; design.json's spec object.
struct ZpetcRcRecord : ZpetcRcSpec {
  int d = 0, s = 0;  // ZpetcFactors' dead time and unacceptable zeros (H2 = z^-(d+s))
  int h1_taps = 0;
  double b_u_dc = 1.0;           // B_u(1)
  std::optional<double> snr_db;  // the identification's SNR (a stage preset's design)
  static constexpr const char* kKind = "zpetc-rc spec";
  static const std::vector<SpecField<ZpetcRcRecord>>& SpecFields();
};

// Blocks H1 (2(N-d-s)+1 taps, linear phase), H2 = z^-(d+s), H3 = z^-(d+s) C_ZPETC.
// Throws std::invalid_argument naming N, d and s if N <= d + s, and for bad spec fields.
ControllerDesign DesignZpetcRc(const ZpetcRcSpec& spec, const TransferFunction& model);

// Run-time of fig2-rc: u = H1 v, v = H2 u_sat + H3 e. H1 is an FIR, H2 = c z^-D (D >= 1,
// so the memory loop is strictly causal), H3 = FIR numerator then 1/den as SOS. The
// saturated command enters H2 (anti-windup). Limits come from the design's limits.
class Fig2RcController : public Controller {
 public:
  // Throws std::invalid_argument if the blocks are not of that form.
  explicit Fig2RcController(ControllerDesign design,
                            FirPrecision precision = FirPrecision::kDouble);
  void Reset() noexcept override;
  double Step(double reference, double measurement) noexcept override;
  const ControllerDesign& design() const noexcept override { return design_; }
  std::size_t state_bytes() const noexcept override;
  long fault_count() const noexcept override { return guard_.faults(); }

 private:
  ControllerDesign design_;
  bool h3_has_den_ = false;
  bool fused_h3_h1_ = false;  // no H3 denominator and MemoryFir::FusesSeries(h3_num_, h1_)
  SosFilter h3_den_;
  double h2_gain_ = 1.0;
  std::size_t h2_delay_ = 1;
  std::size_t sos_state_bytes_ = 0;
  StepGuard guard_;
  MemoryFir h1_, h3_num_;  // H1 over v; H3's numerator over e
  MirroredWindow u_past_;  // At(k) = u_sat[n-1-k]
};

class ZpetcRc final : public Fig2RcController {
 public:
  // Throws unless variant == kZpetcRcName.
  explicit ZpetcRc(ControllerDesign design, FirPrecision precision = FirPrecision::kDouble);
};

}  // namespace rcbench
