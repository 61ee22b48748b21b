#include "variants/fir_inverse_rc.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "core/fft.h"
#include "core/format.h"
#include "plant/presets.h"
#include "variants/inverse_presets.h"
#include "variants/registry.h"
#include "variants/structure.h"

namespace rcbench {

int InverseShift(int period_samples) { return period_samples / 2; }

InverseSpectrum InverseOnGrid(const FrequencyResponseData& g, int m, double max_hz) {
  if (m < 4)
    throw std::invalid_argument("fir-inverse-rc: period_samples = " + std::to_string(m) +
                                ", allowed >= 4");
  if (g.period_samples != m)
    throw std::invalid_argument(
        "fir-inverse-rc: the ETFE is on an M = " + std::to_string(g.period_samples) +
        "-bin grid, allowed only M = N = " + std::to_string(m));
  if (g.bin.size() != g.size() || g.value.size() != g.size())
    throw std::invalid_argument("fir-inverse-rc: the ETFE needs one bin index per point");
  if (!(g.sample_period_s > 0.0))
    throw std::invalid_argument("fir-inverse-rc: ETFE sample_period_s = " +
                                FormatForMessage(g.sample_period_s) + ", allowed > 0");
  const int half = m / 2;
  InverseSpectrum inv;
  inv.value.assign(static_cast<size_t>(half) + 1, Complex(0.0, 0.0));
  inv.measured.assign(static_cast<size_t>(half) + 1, false);
  for (size_t i = 0; i < g.size(); ++i) {
    const int k = g.bin[i];
    if (k < 0 || k > half)
      throw std::invalid_argument("fir-inverse-rc: ETFE bin " + std::to_string(k) +
                                  ", allowed 0.." + std::to_string(half));
    const Complex v = g.value[i];
    if (!std::isfinite(v.real()) || !std::isfinite(v.imag()))
      throw std::invalid_argument("fir-inverse-rc: ETFE value at bin " + std::to_string(k) +
                                  " is not finite");
    // Cannot be inverted (0, or so small that 1/G overflows: fuzz finding): unexcited.
    const Complex inverse = 1.0 / v;
    if (!std::isfinite(inverse.real()) || !std::isfinite(inverse.imag())) continue;
    if (max_hz > 0.0 && k / (m * g.sample_period_s) > max_hz) continue;
    inv.value[static_cast<size_t>(k)] = inverse;
    inv.measured[static_cast<size_t>(k)] = true;
  }
  std::vector<int> ks;
  for (int k = 0; k <= half; ++k)
    if (inv.measured[static_cast<size_t>(k)]) ks.push_back(k);
  if (ks.empty())
    throw std::invalid_argument("fir-inverse-rc: the ETFE has no usable bin below inverse_max_hz");
  // Unwrapped phase and log-magnitude on the measured bins.
  std::vector<double> phase(ks.size()), logmag(ks.size());
  for (size_t j = 0; j < ks.size(); ++j) {
    const Complex v = inv.value[static_cast<size_t>(ks[j])];
    logmag[j] = std::log(std::abs(v));
    phase[j] = std::arg(v);
    if (j > 0) phase[j] += 2.0 * M_PI * std::round((phase[j - 1] - phase[j]) / (2.0 * M_PI));
  }
  // Interior gaps: linear in k between the neighbouring measured bins.
  for (size_t j = 0; j + 1 < ks.size(); ++j) {
    for (int k = ks[j] + 1; k < ks[j + 1]; ++k) {
      const double t = double(k - ks[j]) / double(ks[j + 1] - ks[j]);
      const double lm = (1 - t) * logmag[j] + t * logmag[j + 1];
      const double ph = (1 - t) * phase[j] + t * phase[j + 1];
      inv.value[static_cast<size_t>(k)] = std::polar(std::exp(lm), ph);
      ++inv.filled;
    }
  }
  // Below the first measured bin: |1/G| even in f (a + b k^2 through the first two measured
  // bins), phase linear to the nearest multiple of pi at DC (1/G(1) is real).
  const int k1 = ks[0];
  if (k1 > 0) {
    const double m1 = std::exp(logmag[0]);
    double a = m1, b = 0.0;
    if (ks.size() >= 2) {
      const double k2 = ks[1], m2 = std::exp(logmag[1]);
      b = (m2 - m1) / (k2 * k2 - double(k1) * k1);
      a = m1 - b * k1 * k1;
    }
    const double phase0 = M_PI * std::round(phase[0] / M_PI);
    for (int k = 0; k < k1; ++k) {
      double mag = a + b * k * k;
      if (!(mag > 0.0)) mag = m1;
      const double ph = phase0 + (phase[0] - phase0) * k / k1;
      inv.value[static_cast<size_t>(k)] = std::polar(mag, ph);
      ++inv.filled;
    }
  }
  inv.zeroed = half - ks.back();  // above the last measured bin: left at 0
  // Hermitian symmetry of a real impulse response: DC and Nyquist (even M) are real.
  inv.value[0] = inv.value[0].real();
  if (m % 2 == 0)
    inv.value[static_cast<size_t>(half)] = inv.value[static_cast<size_t>(half)].real();
  return inv;
}

std::vector<double> InverseWindow(Window w, int m, double kaiser_beta) {
  std::vector<double> out(static_cast<size_t>(m));
  if (m % 2 == 0) {
    const std::vector<double> sym = WindowCoefficients(w, m + 1, kaiser_beta);
    for (int n = 0; n < m; ++n) out[static_cast<size_t>(n)] = sym[static_cast<size_t>(n)];
  } else {
    const std::vector<double> sym = WindowCoefficients(w, m + 2, kaiser_beta);
    for (int n = 0; n < m; ++n) out[static_cast<size_t>(n)] = sym[static_cast<size_t>(n) + 1];
  }
  return out;
}

std::vector<double> FirInverseTaps(const InverseSpectrum& inv, int m, Window w,
                                   double kaiser_beta) {
  if (static_cast<int>(inv.value.size()) != m / 2 + 1)
    throw std::invalid_argument("FirInverseTaps: spectrum has " + std::to_string(inv.value.size()) +
                                " bins, allowed M/2 + 1 = " + std::to_string(m / 2 + 1));
  RealFft fft(m);
  std::vector<double> gi(static_cast<size_t>(m));
  fft.Inverse(inv.value, gi);  // g_i(n) = (1/M) sum_k 1/G(k) e^{j 2 pi k n / M}
  const int shift = InverseShift(m);
  const std::vector<double> win = InverseWindow(w, m, kaiser_beta);
  std::vector<double> h(static_cast<size_t>(m));
  for (int n = 0; n < m; ++n)
    h[static_cast<size_t>(n)] =
        win[static_cast<size_t>(n)] * gi[static_cast<size_t>((n - shift + m) % m)];
  return h;
}

const std::vector<SpecField<FirInverseRcRecord>>& FirInverseRcRecord::SpecFields() {
  using S = FirInverseRcRecord;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  static const std::vector<SpecField<S>> fields = [] {
    std::vector<SpecField<S>> f = H1SpecFields<S>("DesignFirInverseRc");
    f.insert(
        f.end(),
        {SpecValue<S>(&S::inverse_window, Unranged("inverse_window", "DesignFirInverseRc")),
         SpecValue<S>(&S::inverse_kaiser_beta, {"inverse_kaiser_beta", 0, kMaxKaiserBeta, false,
                                                false, false, false, "", "DesignFirInverseRc"}),
         SpecValue<S>(&S::inverse_max_hz, {"inverse_max_hz", 0, kInf, false, true, false, false,
                                           " Hz", "DesignFirInverseRc"}),
         SpecValue<S>(&S::inverse_shift_samples,
                      Unranged("inverse_shift_samples", "DesignFirInverseRc")),
         SpecValue<S>(&S::h1_taps, Unranged("h1_taps", "DesignFirInverseRc")),
         SpecValue<S>(&S::filled_bins, Unranged("filled_bins", "InverseOnGrid")),
         SpecValue<S>(&S::zeroed_bins, Unranged("zeroed_bins", "InverseOnGrid")),
         SpecValue<S>(&S::snr_db, Unranged("snr_db", "IdentifyStage"))});
    AddDesignHeldFields(f);
    return f;
  }();
  return fields;
}

ControllerDesign DesignFirInverseRc(const FirInverseRcSpec& spec,
                                    const FrequencyResponseData& etfe) {
  const double ts = etfe.sample_period_s;
  const int n = spec.period_samples;
  // At most kMaxPeriodSamples: bounds the grid allocation and 2 (N - N/2) + 1 in int.
  if (n < 4 || n > kMaxPeriodSamples)
    throw std::invalid_argument("fir-inverse-rc: period_samples = " + std::to_string(n) +
                                ", allowed [4, " + std::to_string(kMaxPeriodSamples) +
                                "] (kMaxPeriodSamples)");
  // Before the cutoff's check, whose range it sets (a NaN period read "allowed (0, 0)").
  if (!(ts > 0.0 && std::isfinite(ts)))
    throw std::invalid_argument("fir-inverse-rc: ETFE sample_period_s = " + FormatForMessage(ts) +
                                ", allowed finite > 0");
  const double nyquist_hz = 0.5 / ts;
  if (!(spec.h1_cutoff_hz > 0.0 && spec.h1_cutoff_hz < nyquist_hz))
    throw std::invalid_argument(
        "fir-inverse-rc: h1_cutoff_hz = " + FormatForMessage(spec.h1_cutoff_hz) + ", allowed (0, " +
        FormatForMessage(nyquist_hz) + ")");
  // Finite: the spec is stored in design.json, which rejects Inf (fuzz finding).
  if (!(spec.inverse_max_hz >= 0.0 && std::isfinite(spec.inverse_max_hz)))
    throw std::invalid_argument(
        "fir-inverse-rc: inverse_max_hz = " + FormatForMessage(spec.inverse_max_hz) +
        ", allowed finite >= 0 (0 = all bins)");
  if (!(spec.u_min_v < spec.u_max_v))
    throw std::invalid_argument(
        "fir-inverse-rc: actuator limits u_min_v = " + FormatForMessage(spec.u_min_v) +
        ", u_max_v = " + FormatForMessage(spec.u_max_v) + ", allowed u_min_v < u_max_v");
  // Checked even for other windows: the values are stored in the design.
  for (const auto& [field, beta] : {std::pair{"h1_kaiser_beta", spec.h1_kaiser_beta},
                                    std::pair{"inverse_kaiser_beta", spec.inverse_kaiser_beta}})
    if (!(beta >= 0.0 && beta <= kMaxKaiserBeta))
      throw std::invalid_argument(std::string("fir-inverse-rc: ") + field + " = " +
                                  FormatForMessage(beta) + ", allowed [0, 100] (kMaxKaiserBeta)");
  const InverseSpectrum inv = InverseOnGrid(etfe, n, spec.inverse_max_hz);
  const std::vector<double> h3 =
      FirInverseTaps(inv, n, spec.inverse_window, spec.inverse_kaiser_beta);
  // A finite 1/G near DBL_MAX still overflows the IDFT sum (fuzz: |G| = 1.3e-308).
  for (double c : h3)
    if (!std::isfinite(c)) {
      double max_inverse = 0.0;
      for (const Complex& v : inv.value)
        if (std::abs(v) > max_inverse) max_inverse = std::abs(v);
      throw std::invalid_argument(
          "fir-inverse-rc: the inverse FIR H3 of this ETFE overflows "
          "(max |1/G| = " +
          FormatForMessage(max_inverse) + "), allowed: an ETFE whose inverse taps are finite");
    }
  const int shift = InverseShift(n);
  const int h1_taps = 2 * (n - shift) + 1;  // N + 1 for even N, N + 2 for odd N

  ControllerDesign d;
  d.variant = kFirInverseRcName;
  d.structure = kFig2RcStructure;
  d.sample_period_s = ts;
  d.period_samples = n;
  d.limits = {spec.u_min_v, spec.u_max_v};
  FirInverseRcRecord record;
  static_cast<FirInverseRcSpec&>(record) = spec;
  record.inverse_shift_samples = shift;
  record.h1_taps = h1_taps;
  record.filled_bins = inv.filled;
  record.zeroed_bins = inv.zeroed;
  d.spec = record;
  std::vector<double> h1 = DesignLowPassFir({.taps = h1_taps,
                                             .cutoff_hz = spec.h1_cutoff_hz,
                                             .sample_period_s = ts,
                                             .window = spec.h1_window,
                                             .kaiser_beta = spec.h1_kaiser_beta,
                                             .unit_dc_gain = true});
  // Condition (3), ||H1||inf < 1, by construction: the windowed sinc's pass-band ripple
  // rises above its unit DC gain (docs/inverse-rc.md).
  const double h1_scale = ScaleToPeakGainAtMostOne(h1);
  d.notes.push_back("H1 scaled by " + FormatForMessage(h1_scale) +
                    " so that its peak gain is at most 1 (condition (3) by construction); "
                    "DC gain " +
                    FormatForMessage(std::accumulate(h1.begin(), h1.end(), 0.0)));
  d.blocks = Fig2RcBlocks{TransferFunction::Fir(h1, 0, ts), TransferFunction::Delay(shift, ts),
                          TransferFunction::Fir(h3, 0, ts)};
  d.notes.push_back("H3: IDFT of 1/G_hat on the " + std::to_string(n) +
                    "-bin grid, circular shift " + std::to_string(shift) + ", " +
                    WindowName(spec.inverse_window) + " window");
  d.notes.push_back(std::to_string(inv.filled) + " unmeasured bins interpolated/extrapolated, " +
                    std::to_string(inv.zeroed) + " bins above the last used bin set to 0");
  d.notes.push_back("H1: " + std::to_string(h1_taps) + " taps (" + WindowName(spec.h1_window) +
                    "-windowed sinc), group delay " + std::to_string(n - shift) +
                    "; H1 H2 delay = N");
  CheckBlockScale(d);
  return d;
}

FirInverseRc::FirInverseRc(ControllerDesign design, FirPrecision precision)
    : Fig2RcController(std::move(design), precision) {
  if (this->design().variant != kFirInverseRcName)
    throw std::invalid_argument("FirInverseRc: variant '" + this->design().variant +
                                "', allowed 'fir-inverse-rc'");
}

}  // namespace rcbench

namespace rcbench {
namespace {

ControllerDesign FirInverseRcFromRequest(const DesignRequest& r) {
  if (!r.etfe) throw std::invalid_argument("fir-inverse-rc needs --etfe etfe.csv");
  FirInverseRcSpec s;  // paper 000's specification
  if (r.period_samples) s.period_samples = *r.period_samples;
  if (r.cutoff_hz) s.h1_cutoff_hz = *r.cutoff_hz;
  if (r.window) s.inverse_window = *r.window;
  if (r.kaiser_beta) s.inverse_kaiser_beta = *r.kaiser_beta;
  return DesignFirInverseRc(s, *r.etfe);
}

ControllerDesign FirInverseRcFromData(const MeasuredPlant& m) {
  FirInverseRcSpec s;
  s.period_samples = m.period_samples;
  s.h1_cutoff_hz = DataCutoffHz(m, kDataH1CutoffOfFirstMode);
  return DesignFirInverseRc(s, *m.etfe);
}

// Paper 000's pipeline on a stage: its identification, then the FIR inverse of the ETFE
// with a Hann window (variants/inverse_presets.h).
ControllerDesign FirInverseRcFromStage(const std::string& stage) {
  const InversePresetIdentification id = InversePresetIdentificationFor(stage);
  const InversePresetData data = IdentifyStage(stage, id);
  const PlantPreset::ActuatorRange& actuator = GetPlantPreset(stage).actuator;
  ControllerDesign d = DesignFirInverseRc({.period_samples = id.period_samples,
                                           .h1_cutoff_hz = kPaper000H1CutoffHz,
                                           .inverse_window = Window::kHann,
                                           .u_min_v = actuator.u_min_v,
                                           .u_max_v = actuator.u_max_v},
                                          data.etfe);
  AddIdentificationNotes(stage, id, data, stage == kPaperFirInversionStage, d);
  StateIdentificationSnr<FirInverseRcRecord>(d, id.snr_db);
  return d;
}

// At another period N: the stage's identification experiment run at M = N (the ETFE grid
// is the period), the FIR inverse at N.
ControllerDesign FirInverseRcAtPeriod(const std::string& stage, int period_samples) {
  InversePresetIdentification id = InversePresetIdentificationFor(stage);
  id.period_samples = period_samples;
  return DesignFirInverseRc({.period_samples = period_samples}, IdentifyStage(stage, id).etfe);
}

}  // namespace

VariantDescriptor FirInverseRcVariant() {
  VariantDescriptor v;
  v.name = kFirInverseRcName;
  v.structure = kFig2RcStructure;
  v.own_stage = kPaperFirInversionStage;
  v.paper = "paper 000 Sec. III-B, eq. (1)";
  v.needs = DesignInput::kEtfe;
  v.options = kOptionPeriod | kOptionCutoff | kOptionWindow | kOptionKaiserBeta;
  v.design_from_stage = &FirInverseRcFromStage;
  v.design_at_period = &FirInverseRcAtPeriod;
  v.design_from_request = &FirInverseRcFromRequest;
  v.design_from_data = &FirInverseRcFromData;
  v.make = [](const ControllerDesign& d, FirPrecision p) -> std::unique_ptr<Controller> {
    return std::make_unique<FirInverseRc>(d, p);
  };
  v.spec = SpecSchemaOf<FirInverseRcRecord>();
  v.check_file = [](const DesignFileCheck& c) {
    const ControllerDesign& d = c.design();
    const int n = d.period_samples;
    // The filled and zeroed bins are counts among the N/2 + 1 bins.
    for (const char* key : {"filled_bins", "zeroed_bins"})
      c.WholeAtMost(key, n / 2 + 1, "the N/2 + 1 bins of N = " + std::to_string(n));
    const long h2_delay = c.Fig2Memory();
    if (h2_delay >= 0)
      c.Exact("spec", "inverse_shift_samples", h2_delay,
              "block H2 has delay " + std::to_string(h2_delay));
  };
  return v;
}

}  // namespace rcbench
