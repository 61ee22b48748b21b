#include "variants/pid_notch.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <tuple>
#include <vector>

#include "core/state_space.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "variants/presets.h"

namespace rcbench {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTs = 1e-4;

struct Resonance {
  double freq_hz, zeta;
};
Resonance FromZ(std::complex<double> z, double ts) {
  const std::complex<double> s = std::log(z) / ts;
  return {std::abs(s) / (2 * kPi), -s.real() / std::abs(s)};
}
std::complex<double> UpperRoot(const std::vector<std::complex<double>>& r) {
  return r[0].imag() > 0 ? r[0] : r[1];
}

TEST_CASE("inverse notch: zeros at 509 Hz, zeta 0.0045, on the ZOH plant's poles", "[pid_notch]") {
  const TransferFunction n = DesignInverseNotch(509.0, 0.0045, kTs);
  const Resonance z = FromZ(UpperRoot(n.Zeros()), kTs);
  // Matched pole-zero is exact up to the log/exp round trip.
  constexpr double kFreqTolHz = 1e-9, kZetaTol = 1e-9;
  CHECK(z.freq_hz == Approx(509.0).margin(kFreqTolHz));
  CHECK(z.zeta == Approx(0.0045).margin(kZetaTol));
  const Resonance p = FromZ(n.Poles()[0], kTs);
  CHECK(p.freq_hz == Approx(509.0).margin(1e-6));  // real double pole at s = -wz
  CHECK(p.zeta == Approx(1.0).margin(1e-6));
  CHECK(n.DcGain() == Approx(1.0).epsilon(1e-14));
  // Continuous N(j wz) = zeta exactly; matched-Z at wz Ts = 0.32 rad is close to it.
  constexpr double kDiscretisationTol = 0.05;  // relative, warping of the pole pair at 0.32 rad
  CHECK(std::abs(n.AtHz(509.0)) == Approx(0.0045).epsilon(kDiscretisationTol));
  // The stage's lightly damped poles (ZOH of the same mode) are cancelled exactly.
  const TransferFunction g =
      ToTransferFunction(ModalDiscrete(GetPlantPreset("paper-noncausal-fir").spec));
  const std::complex<double> gp = UpperRoot(g.Poles()), nz = UpperRoot(n.Zeros());
  constexpr double kRootTol = 1e-9;  // eigenvalue of the ZOH matrix exponential vs exp()
  CHECK(std::abs(gp - nz) < kRootTol);
  // The pair stays in factored (biquad) form.
  CHECK(n.num.size() == 3);
  CHECK(n.den.size() == 3);
}

TEST_CASE("printed (13), (14) as comparison data: what their digits encode", "[pid_notch]") {
  // (14): its denominator is our matched-Z double pole e^{-wz Ts} = 0.7263 after rounding
  // (a double root is ill-conditioned: 4-digit rounding splits it into two real poles).
  const TransferFunction printed = PrintedNotch14(kTs);
  const TransferFunction ours = DesignInverseNotch(509.0, 0.0045, kTs);
  const double p509 = std::sqrt(ours.den[2]);
  constexpr double kSplitTol = 0.02;  // sqrt(rounding 5e-5 / 1) * few: the split of a double root
  for (const auto& p : printed.Poles()) {
    CHECK(std::abs(p.imag()) < 1e-12);
    CHECK(std::abs(p.real() - p509) < kSplitTol);
  }
  // ... but the zeros sit at ~438 Hz with zeta ~0.018, not on the 509 Hz resonance.
  const Resonance z = FromZ(UpperRoot(printed.Zeros()), kTs);
  CHECK(z.freq_hz == Approx(438.0).margin(2.0));
  CHECK(z.zeta == Approx(0.018).margin(0.002));
  // (13): DC residue (0.01 + 0.07)/Ts = 800/s at 10 kHz, not Ki = 500 (ours: 0.05 z^-1).
  const TransferFunction pid13 = PrintedPid13(kTs);
  CHECK((pid13.num[0] + pid13.num[1]) / kTs == Approx(800.0));
  const TransferFunction pid = DesignPid(0.0, 500.0, 0.0, kTs);
  CHECK(pid.RelativeDelay() == 1);
  CHECK(pid.num.back() == Approx(0.05).epsilon(1e-15));
}

TEST_CASE("PID discretisation: forward-Euler integral, backward-difference derivative",
          "[pid_notch]") {
  const double kp = 0.2, ki = 300.0, kd = 1e-5;
  const TransferFunction pid = DesignPid(kp, ki, kd, kTs);
  // At low frequency PID(e^jw) -> Kp + Ki/(jw) + ...; compare with the continuous law at 1 Hz.
  const double w = 2 * kPi * 1.0;
  const std::complex<double> cont =
      kp + ki / std::complex<double>(0, w) + kd * std::complex<double>(0, w);
  constexpr double kLowFreqTol = 1e-3;  // Euler error ~ w Ts / 2 relative
  CHECK(std::abs(pid.AtHz(1.0) - cont) < kLowFreqTol * std::abs(cont));
  CHECK_THROWS_WITH(DesignPid(0, -1, 0, kTs), Catch::Contains("ki_per_s = -1"));
  CHECK_THROWS_WITH(DesignInverseNotch(6000, 0.0045, kTs), Catch::Contains("notch_freq_hz = 6000"));
  CHECK_THROWS_WITH(DesignInverseNotch(509, 1.0, kTs), Catch::Contains("[0, 1)"));
}

TEST_CASE("PID: finite gains whose kd/Ts overflows are rejected naming kd_s (fuzz)",
          "[pid_notch]") {
  // fuzz/corpus/design_spec/regress-pid-kd-over-ts: kd_s = 1e300, Ts = 1e-300 gave a PID
  // block with an infinite coefficient in a returned design.
  CHECK_THROWS_WITH(DesignPid(1e-300, 1e-300, 1e300, 1e-300),
                    Catch::Contains("kd_s = 1e+300") && Catch::Contains("|kd_s| / Ts finite"));
  PidNotchSpec spec;
  spec.kd_s = 1e300;
  spec.sample_period_s = 1e-300;
  spec.notch = false;
  CHECK_THROWS_WITH(DesignPidNotch(spec), Catch::Contains("kd_s"));
  // Largest kd/Ts that is still finite: accepted, with finite coefficients.
  const TransferFunction edge = DesignPid(0.0, 0.0, 1e300, 1e-7);
  for (double c : edge.num) CHECK(std::isfinite(c));
  // A finite design must also read back from design.json, which refuses coefficients
  // above kMaxCoefficientRatio x |den[0]| (fuzz: Kp = 1e300 was accepted, then refused).
  PidNotchSpec big;
  big.kp = 1e300;
  CHECK_THROWS_WITH(DesignPidNotch(big), Catch::Contains("block PID") &&
                                             Catch::Contains("num[0]") &&
                                             Catch::Contains("kMaxCoefficientRatio"));
  big.kp = 1e14;  // within the ratio: accepted
  CHECK_NOTHROW(DesignPidNotch(big));
}

TEST_CASE("pid-notch preset: closed loop with the stage is stable, |S| peak", "[pid_notch]") {
  const ControllerDesign d = DesignFromPreset("pid-notch", "paper-noncausal-fir");
  const PlantPreset pp = GetPlantPreset("paper-noncausal-fir");
  const TransferFunction g = ToTransferFunction(ModalDiscrete(pp.spec));
  const TransferFunction c = ControllerLaw(d);
  // Characteristic polynomial den_c den_g + z^-(dc+dg) num_c num_g.
  const TransferFunction loop = Series(c, g);
  const Poly cl = PolyAdd(loop.den, PolyShift(loop.num, loop.delay));
  const double radius = SpectralRadius(cl);
  CHECK(radius < 1.0);
  double peak = 0;
  for (int i = 1; i <= 20000; ++i) {
    const double f = 5000.0 * i / 20000.0;
    peak = std::max(peak, std::abs(1.0 / (1.0 + loop.AtHz(f))));
  }
  INFO("pid-notch: closed-loop spectral radius " << radius << ", |S| peak " << peak);
  CHECK(peak < 2.0);  // gain margin > 6 dB-equivalent sensitivity bound
  // Time domain: tracking a 20 Hz sine.
  ModalPlant plant(pp.spec);
  auto ctl = MakeController(d);
  double worst = 0;
  for (int n = 0; n < 20000; ++n) {
    const double r = std::sin(2 * kPi * 20.0 * n * kTs);
    const double y = plant.Output();
    plant.Step(ctl->Step(r, y));
    if (n > 15000) worst = std::max(worst, std::abs(r - y));
  }
  // Steady state of the simulated loop = |E/R| of the design's law at 20 Hz (1 um sine).
  const double expected = std::abs(1.0 / (1.0 + loop.AtHz(20.0)));
  INFO("pid-notch: 20 Hz sine, steady max |e| = " << worst << " um, |E/R(20 Hz)| = " << expected);
  constexpr double kSteadyTol = 0.02;  // peak of a 500-point-per-period sine, settled transient
  CHECK(worst == Approx(expected).epsilon(kSteadyTol));
}

TEST_CASE("pid-notch anti-windup: conditional integration leaves the limit at once",
          "[pid_notch]") {
  PidNotchSpec s = PaperNoncausalFirPidNotchSpec();
  s.u_min_v = -1.0;
  s.u_max_v = 1.0;
  PidNotchController c(DesignPidNotch(s));
  double u = 0;
  for (int n = 0; n < 5000; ++n) u = c.Step(1.0, 0.0);  // e = +1 for 0.5 s: far past the limit
  CHECK(u == 1.0);
  int leave = -1;
  for (int n = 0; n < 100 && leave < 0; ++n)
    if (c.Step(-1.0, 0.0) < 1.0) leave = n;
  // Without anti-windup the integrator would hold 5000 * 0.05 = 250 V and need ~5000 samples.
  CHECK(leave >= 0);
  CHECK(leave < 20);  // the notch's own transient (poles at 0.73) is a few samples
  CHECK_THROWS_WITH(DesignPidNotch({.u_min_v = 1.0, .u_max_v = -1.0}), Catch::Contains("u_min_v"));
}

TEST_CASE("pid-notch anti-windup freezes the integral alone: no chatter with Kp, Kd != 0",
          "[pid_notch]") {
  // Kp 0.2, Ki 500, u_max 0.5 V, a 1 um step into the paper-002 stage (DC gain 1.9): the
  // command reaches the limit after 21 samples with e still positive. Freezing the whole PID
  // input dropped u to the integral alone on every other sample (0.5, 0.464, 0.5, 0.475, 0.5,
  // ..., six one-sample dips): a Nyquist-rate chatter on the actuator.
  for (const double kd_s : {0.0, 2e-5}) {
    CAPTURE(kd_s);
    PidNotchSpec s = PaperNoncausalFirPidNotchSpec();
    s.kp = 0.2;
    s.kd_s = kd_s;
    s.u_max_v = 0.5;
    PidNotchController c(DesignPidNotch(s));
    ModalPlant plant(GetPlantPreset("paper-noncausal-fir").spec);
    std::vector<double> u(3000);
    double y = 0.0;
    for (double& un : u) {
      un = c.Step(1.0, y);
      y = plant.Step(un);
    }
    int clipped = 0, dips = 0;  // dips: at the limit, one sample below, at the limit again
    for (std::size_t n = 1; n + 1 < u.size(); ++n) {
      clipped += u[n] == s.u_max_v;
      dips += u[n - 1] == s.u_max_v && u[n] < s.u_max_v && u[n + 1] == s.u_max_v;
    }
    CHECK(clipped > 100);
    CHECK(dips == 0);
  }
}

TEST_CASE("PidTermsOf reads Kp, Ki Ts and Kd / Ts back from DesignPid's block", "[pid_notch]") {
  const double ts = 1e-4;
  for (const auto& [kp, ki, kd] : std::vector<std::tuple<double, double, double>>{
           {0.0, 500.0, 0.0}, {0.2, 500.0, 2e-5}, {-0.3, 0.0, 1e-5}, {0.7, 0.0, 0.0}, {0, 0, 0}}) {
    CAPTURE(kp, ki, kd);
    const PidTerms t = PidTermsOf(DesignPid(kp, ki, kd, ts));
    constexpr double kTermsTol = 1e-12;  // a few roundings of the coefficient sums
    CHECK(t.kp == Approx(kp).margin(kTermsTol));
    CHECK(t.ki_ts == Approx(ki * ts).margin(kTermsTol));
    CHECK(t.kd_over_ts == Approx(kd / ts).margin(kTermsTol));
  }
  CHECK_THROWS_WITH(PidTermsOf({{1.0}, {1.0, -0.9}, 0, ts}), Catch::Contains("block PID"));
  CHECK_THROWS_WITH(PidTermsOf({{1.0}, {1.0, -1.0}, 1, ts}), Catch::Contains("delay 1"));
  CHECK_THROWS_AS(PidTermsOf({{1.0, 2.0, 3.0, 4.0}, {1.0, -1.0}, 0, ts}), std::invalid_argument);
}

}  // namespace
}  // namespace rcbench
