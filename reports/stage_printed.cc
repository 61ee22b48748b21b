// Stage 2: the papers' printed numbers, recomputed. Each row states what the paper prints,
// what that number implies when computed exactly, and the consequence
// (see docs/papers.md).
#include <cmath>

#include "plant/presets.h"
#include "reports/context.h"

namespace rcbench {
namespace {

struct Mode2 {
  double freq_hz = NAN, zeta = NAN;
};

// Natural frequency and damping of the complex root pair of a polynomial in z^-1, read at
// sample period ts (s = ln(z)/ts).
Mode2 RootPairMode(const Poly& p, double ts) {
  Mode2 m;
  for (const Complex& r : Roots(p)) {
    if (r.imag() <= 0.0) continue;
    const Complex s = std::log(r) / ts;
    m.freq_hz = std::abs(s) / (2 * M_PI);
    m.zeta = -s.real() / std::abs(s);
  }
  return m;
}

// -3 dB frequency of a low-pass with unit DC gain (bisection on |H| = 1/sqrt 2).
double CutoffHz(const TransferFunction& h) {
  const double dc = std::abs(h.AtHz(0.0));
  double lo = 0.0, hi = 0.5 / h.sample_period_s;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::abs(h.AtHz(mid)) > dc / std::sqrt(2.0) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

void StagePrintedNumbers(ReportContext& ctx) {
  Section& sec = ctx.doc().AddSection("printed", "The papers' printed numbers, recomputed");
  sec.paragraphs.push_back(
      "Lightly damped dynamics do not survive two- or three-decimal rounding. The suite "
      "therefore designs every controller from the physical specification (frequency, damping, "
      "gain, cut-off) and keeps the printed coefficients only as data to check. The table below "
      "shows what each printed number implies when it is evaluated exactly.");
  const std::string jp = "report/printed";
  Table t{"tab-printed",
          "Discrepancies in the papers' printed numbers, as computed by the suite.",
          {"item (paper)", "printed", "quantity", "at 10 kHz", "at 5 kHz", "consequence"},
          {},
          "10 kHz is the rate at which paper 002's N = 500 samples per 20 Hz period and its "
          "model (9) agree with the measured 509 Hz resonance; its text says 5 kHz."};

  // Paper 000's 6th-order model.
  {
    const TransferFunction g = PrintedFirInversionModel();
    const ModelCharacteristics c = Characterize(g);
    double unstable_hz = NAN;
    for (const auto& p : c.poles)
      if (std::abs(p) >= 1.0 && p.imag() > 0)
        unstable_hz = std::arg(p) / (2 * M_PI * g.sample_period_s);
    t.rows.push_back(
        {TextCell("6th-order model (000, Sec. IV-A)"),
         TextCell("num -0.02 .. -0.10, den 1 -2.8 +3.4 -3.3 +3.2 -1.9 +0.43"),
         TextCell("spectral radius"),
         ctx.Value(jp + "/paper000_model/spectral_radius", c.spectral_radius, 5), TextCell(""),
         TextCell(c.stable ? "stable" : "UNSTABLE: cannot be the plant", c.stable ? "" : "fail")});
    t.rows.push_back({TextCell("6th-order model (000)"), TextCell("same"),
                      TextCell("unstable pole pair at (Hz)"),
                      ctx.Value(jp + "/paper000_model/unstable_pole_hz", unstable_hz, 5),
                      TextCell(""), TextCell("two-decimal rounding moved a pole outside |z| = 1")});
    t.rows.push_back({TextCell("6th-order model (000)"), TextCell("same"),
                      TextCell("DC gain (um/V)"),
                      ctx.Value(jp + "/paper000_model/dc_gain", c.dc_gain, 4), TextCell(""),
                      TextCell("sign and size wrong (stage: +1.90 um/V)", "fail")});
  }
  // Paper 002's model (9).
  {
    const TransferFunction g10 = PrintedNoncausalFirModel(1e-4);
    const TransferFunction g5 = PrintedNoncausalFirModel(2e-4);
    const Mode2 m10 = RootPairMode(g10.den, 1e-4), m5 = RootPairMode(g5.den, 2e-4);
    t.rows.push_back({TextCell("plant model (002, eq. 9)"),
                      TextCell("(0.09535 z + 0.09526)/(z^2 - 1.897 z + 0.9972)"),
                      TextCell("resonance (Hz)"),
                      ctx.Value(jp + "/paper002_model/resonance_hz_10khz", m10.freq_hz, 4),
                      ctx.Value(jp + "/paper002_model/resonance_hz_5khz", m5.freq_hz, 4),
                      TextCell("only the 10 kHz reading matches the measured 509 Hz")});
    t.rows.push_back({TextCell("plant model (002, eq. 9)"), TextCell("same"),
                      TextCell("damping ratio"),
                      ctx.Value(jp + "/paper002_model/zeta", m10.zeta, 3),
                      ctx.Value(jp + "/paper002_model/zeta_5khz", m5.zeta, 3),
                      TextCell("one mode damped 0.0044 (the ratio does not depend on the rate)")});
    t.rows.push_back({TextCell("plant model (002, eq. 9)"), TextCell("same"),
                      TextCell("DC gain (um/V)"),
                      ctx.Value(jp + "/paper002_model/dc_gain", g10.DcGain(), 4),
                      ctx.Value(jp + "/paper002_model/dc_gain_5khz", g5.DcGain(), 4),
                      TextCell("consistent with the stage's 1.9 um/V")});
  }
  // Paper 002's notch (14).
  {
    const Poly num{1.0, -1.915, 0.99}, den{1.0, -1.454, 0.5283};
    const Mode2 z10 = RootPairMode(num, 1e-4), z5 = RootPairMode(num, 2e-4);
    t.rows.push_back({TextCell("notch N(z) (002, eq. 14)"),
                      TextCell("(z^2 - 1.915 z + 0.99)/(z^2 - 1.454 z + 0.5283)"),
                      TextCell("notch zeros at (Hz)"),
                      ctx.Value(jp + "/paper002_notch/zero_hz_10khz", z10.freq_hz, 4),
                      ctx.Value(jp + "/paper002_notch/zero_hz_5khz", z5.freq_hz, 4),
                      TextCell("not at 509 Hz at either rate", "fail")});
    t.rows.push_back(
        {TextCell("notch N(z) (002, eq. 14)"), TextCell("same"), TextCell("zero damping ratio"),
         ctx.Value(jp + "/paper002_notch/zero_zeta", z10.zeta, 3), TextCell(""),
         TextCell("vs the stated 0.0045: the notch would not cancel the resonance", "fail")});
  }
  // Paper 002's Q filter (17).
  {
    const TransferFunction q10{{0.1122, 0.1122}, {1.0, -0.7757}, 0, 1e-4};
    const TransferFunction q5{{0.1122, 0.1122}, {1.0, -0.7757}, 0, 2e-4};
    const double c10 = CutoffHz(q10), c5 = CutoffHz(q5);
    t.rows.push_back(
        {TextCell("Q filter (002, eq. 17)"), TextCell("(0.1122 + 0.1122 z^-1)/(1 - 0.7757 z^-1)"),
         TextCell("-3 dB cut-off (Hz)"), ctx.Value(jp + "/paper002_q/cutoff_hz_10khz", c10, 4),
         ctx.Value(jp + "/paper002_q/cutoff_hz_5khz", c5, 4),
         TextCell("the stated 200 Hz holds at 5 kHz only")});
  }
  // Paper 002's integral gains (13), (16), (19), num (b_z z + b_1)/(z - 1): implied
  // Ki = (b_z + b_1) / Ts (the numerator at z = 1 over den'(1) = 1).
  {
    struct Integral {
      const char* item;
      const char* printed;
      double b_z, b_1;  // the printed numerator's z and constant coefficients
      const char* key;
      const char* stated;
    };
    const Integral ints[] = {
        {"PID(z) (002, eq. 13)", "(0.01 z + 0.07)/(z - 1)", 0.01, 0.07, "pid", "stated Ki = 500"},
        {"D(z) (002, eq. 16)", "(0.0025 z + 0.0175)/(z - 1)", 0.0025, 0.0175, "d", "no Ki stated"},
        {"C(z) (002, eq. 19)", "0.0001/(z - 1)", 0.0, 0.0001, "c", "no Ki stated"}};
    for (const auto& in : ints) {
      const double num_sum = in.b_z + in.b_1;
      const double k10 = num_sum / 1e-4, k5 = num_sum / 2e-4;
      const std::string p = jp + "/integral_gains/" + in.key;
      t.rows.push_back({TextCell(in.item), TextCell(in.printed),
                        TextCell("implied integral gain Ki (1/s)"),
                        ctx.Value(p + "/ki_10khz", k10, 4), ctx.Value(p + "/ki_5khz", k5, 4),
                        TextCell(in.stated)});
    }
    // The zero of (13) and (16), z = -b_1 / b_z (outside the unit circle); the same for both,
    // as (16) is (13) scaled by 1/4.
    for (const auto& in : ints) {
      if (in.b_z == 0.0) continue;
      t.rows.push_back(
          {TextCell(in.item), TextCell("zero at -b1/b0"), TextCell("controller zero (z)"),
           ctx.Value(jp + "/integral_gains/" + in.key + "/zero_z", -in.b_1 / in.b_z, 3),
           TextCell(""), TextCell("non-minimum-phase zero; a discretised integrator has none")});
    }
  }
  sec.tables.push_back(std::move(t));
}

}  // namespace rcbench
