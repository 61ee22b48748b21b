#include "variants/noncausal_fir_rc.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>

#include "core/state_space.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "testing/controller_probe.h"
#include "variants/presets.h"
#include "variants/structure.h"

namespace rcbench {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTs = 1e-4;

TransferFunction Stage() {
  return ToTransferFunction(ModalDiscrete(GetPlantPreset("paper-noncausal-fir").spec));
}

TEST_CASE("H = z^-N F: symmetric about lag N, zero phase, no lag-0 tap", "[noncausal_fir_rc]") {
  const int taps = GENERATE(0, 201, 1);
  CAPTURE(taps);
  NoncausalFirRcSpec s = PaperNoncausalFirNoncausalFirRcSpec();
  s.fir_taps = taps;
  const ControllerDesign d = DesignNoncausalFirRc(s);
  const TransferFunction& h = d.Block("H");
  const int l = static_cast<int>(h.num.size());
  CHECK(l == (taps == 0 ? 999 : taps));
  CHECK(h.delay >= 1);                  // strictly causal memory loop
  CHECK(h.delay + (l - 1) / 2 == 500);  // centred on the N-sample delay
  for (int k = 0; k < l; ++k) REQUIRE(h.num[k] == h.num[l - 1 - k]);
  constexpr double kPhaseRoundoff = 1e-12;  // sum of ~1000 taps in double
  for (double f = 0; f <= 5000; f += 7.1) {
    const std::complex<double> zero_phase = h.AtHz(f) * std::polar(1.0, 2 * kPi * f * kTs * 500);
    REQUIRE(std::abs(zero_phase.imag()) < kPhaseRoundoff);
  }
  CHECK(h.DcGain() == Approx(1.0).margin(1e-13));
}

TEST_CASE("ControllerLaw: 1 - H ~ 0 at the 20 Hz harmonics in the pass band",
          "[noncausal_fir_rc]") {
  const ControllerDesign d = DesignFromPreset("noncausal-fir-rc", "paper-noncausal-fir");
  const TransferFunction& h = d.Block("H");
  // Hamming windowed sinc: pass-band ripple ~0.002 (its -53 dB side lobes).
  constexpr double kRipple = 4e-3;
  for (int k = 0; k * 20.0 < 360.0; ++k) {
    CAPTURE(k);
    CHECK(std::abs(1.0 - h.AtHz(20.0 * k)) < kRipple);
    CHECK(std::abs(1.0 - h.AtHz(20.0 * k + 10.0)) > 2.0 - kRipple);  // between: H ~ -1
  }
  // Above the cut-off the memory is off: H ~ 0 at the 509 Hz resonance.
  CHECK(std::abs(h.AtHz(509.0)) < 1e-2);
  const TransferFunction c = ControllerLaw(d);
  CHECK(std::abs(c.AtHz(100.0)) > 50.0 * std::abs(c.AtHz(110.0)));
}

// Worst |H (1 - K G S)| (parallel) and |H (1 - K T)| (plug-in before C) on a dense grid.
struct SmallGain {
  double parallel = 0, parallel_f = 0, series = 0, series_f = 0;
};
SmallGain Evaluate(const ControllerDesign& d, const TransferFunction& g) {
  SmallGain r;
  const double k = d.blocks.As<ParallelRcBlocks>("test").k_gain;
  auto consider = [&](double f) {
    const std::complex<double> gf = g.AtHz(f), cf = d.Block("C").AtHz(f), hf = d.Block("H").AtHz(f);
    const std::complex<double> s = 1.0 / (1.0 + gf * cf);
    const double par = std::abs(hf * (1.0 - k * gf * s));
    const double ser = std::abs(hf * (1.0 - k * gf * cf * s));
    if (par > r.parallel) r.parallel = par, r.parallel_f = f;
    if (ser > r.series) r.series = ser, r.series_f = f;
  };
  for (int i = 0; i <= 400; ++i) consider(0.01 * std::pow(10.0, 3.0 * i / 400.0));  // 0.01-10 Hz
  for (int i = 1; i <= 100000; ++i) consider(5000.0 * i / 100000.0);
  return r;
}

TEST_CASE("parallel-rc is the realisation that satisfies small gain with K = 0.3, eq. (19)",
          "[noncausal_fir_rc]") {
  const ControllerDesign d = DesignFromPreset("noncausal-fir-rc", "paper-noncausal-fir");
  const SmallGain sg = Evaluate(d, Stage());
  INFO("parallel |H(1-KGS)| max " << sg.parallel << " at " << sg.parallel_f
                                  << " Hz; plug-in |H(1-KT)| max " << sg.series << " at "
                                  << sg.series_f << " Hz");
  CHECK(sg.parallel < 1.0);
  // The plug-in reading (RC before C = 0.0001/(z-1)) learns through T ~ 0 above ~0.3 Hz:
  // 1 - K T ~ 1 and the FIR's pass-band ripple above 1 breaks the condition.
  CHECK(sg.series >= 1.0);
  // Condition 1: the loop without RC, S = 1/(1 + G C), is stable.
  const TransferFunction loop = Series(d.Block("C"), Stage());
  CHECK(SpectralRadius(PolyAdd(loop.den, PolyShift(loop.num, loop.delay))) < 1.0);
  // C's integrator and the RC's DC mode (1 - H(1) = 0) are two integrators in parallel:
  // their common root z = 1 is cancelled in ControllerLaw, which keeps one integrator.
  const TransferFunction law = ControllerLaw(d);
  constexpr double kCancelTol = 1e-12;  // sum of ~1000 coefficients of size <= 1
  double den_size = 0, den_at_one = 0, num_at_one = 0;
  for (double c : law.den) den_size += std::abs(c), den_at_one += c;
  for (double c : law.num) num_at_one += c;
  CHECK(std::abs(den_at_one) < kCancelTol * den_size);  // one integrator left ...
  CHECK(std::abs(num_at_one) > 1e-6);                   // ... and no zero left at z = 1
  CHECK(law.den.size() == d.Block("H").num.size() + d.Block("H").delay);  // 1 - H: degree 2N-1
  // The reduced closed loop has no root at z = 1: (1 - H) den_G + num_G (...) at z = 1.
  const TransferFunction cl_loop = Series(law, Stage());
  const Poly cl = PolyAdd(cl_loop.den, PolyShift(cl_loop.num, cl_loop.delay));
  double cl_at_one = 0, cl_size = 0;
  for (double c : cl) cl_at_one += c, cl_size += std::abs(c);
  CHECK(std::abs(cl_at_one) > 1e-6 * cl_size);
  // Shorter FIRs centred in the delay keep the property.
  NoncausalFirRcSpec s = PaperNoncausalFirNoncausalFirRcSpec();
  s.fir_taps = 201;
  CHECK(Evaluate(DesignNoncausalFirRc(s), Stage()).parallel < 1.0);
}

TEST_CASE("noncausal-fir-rc: a short FIR runs on the delayed memory and is the law's",
          "[noncausal_fir_rc]") {
  // L < 2N - 1 puts H's first tap at lag lo = N - (L - 1)/2 > 1: the run-time delays x by
  // lo - 1 samples and runs the L taps alone. Its response at z0 = rho e^jw is the law's,
  // for the default L (no delay) and for short ones.
  constexpr double kRho = 1.001;    // transient rho^-25000 ~ 1e-11 relative
  constexpr double kRelTol = 1e-6;  // round-off relative to |C|, as in controller_test.cc
  for (const int taps : {0, 201, 51, 1}) {
    NoncausalFirRcSpec s = PaperNoncausalFirNoncausalFirRcSpec();
    DropActuatorRange(s);  // the probe grows beyond the stage's range: the linear law
    s.fir_taps = taps;
    const ControllerDesign d = DesignNoncausalFirRc(s);
    NoncausalFirRcController c(d);
    const TransferFunction law = ControllerLaw(d);
    for (double f_hz : {7.3, 20.0 + 1e-3, 311.0}) {
      CAPTURE(taps, f_hz);
      const std::complex<double> z0 = std::polar(kRho, 2.0 * kPi * f_hz * d.sample_period_s);
      const std::complex<double> expected = law.AtZ(z0),
                                 got = testing::MeasuredResponse(c, z0, 25000);
      CAPTURE(expected, got);
      CHECK(std::abs(got - expected) < kRelTol * std::abs(expected));
    }
    // A rejected sample holds the command and keeps NaN out of the delayed memory.
    c.Reset();
    for (int n = 0; n < 2000; ++n) {
      const double y = n == 700 ? std::nan("") : 0.0;
      CHECK(std::isfinite(c.Step(std::sin(2 * kPi * n / 500.0), y)));
    }
    CHECK(c.fault_count() == 1);
  }
}

TEST_CASE("noncausal-fir-rc tracks a 20 Hz sine better than standard-rc", "[noncausal_fir_rc]") {
  auto run = [](const std::string& variant) {
    ModalPlant plant(GetPlantPreset("paper-noncausal-fir").spec);
    auto ctl = MakeController(DesignFromPreset(variant, "paper-noncausal-fir"));
    std::vector<double> period_max;
    double m = 0;
    for (int n = 0; n < 60 * 500; ++n) {
      const double r = std::sin(2 * kPi * 20.0 * n * kTs);
      const double y = plant.Output();
      plant.Step(ctl->Step(r, y));
      m = std::max(m, std::abs(r - y));
      if ((n + 1) % 500 == 0) period_max.push_back(m), m = 0;
    }
    return period_max;
  };
  const auto fir = run("noncausal-fir-rc"), std_rc = run("standard-rc");
  const ControllerDesign d = DesignFromPreset("noncausal-fir-rc", "paper-noncausal-fir");
  const double expected = std::abs(1.0 / (1.0 + ControllerLaw(d).AtHz(20.0) * Stage().AtHz(20.0)));
  INFO("max |e| in period 60: noncausal-fir-rc " << fir.back() << ", standard-rc " << std_rc.back()
                                                 << "; |E/R(20 Hz)| " << expected);
  CHECK(fir.back() < 0.01 * fir[1]);
  CHECK(fir.back() < std_rc.back());
  // The settled error is the law's: the peak of a 500-point sine of amplitude |E/R(20 Hz)|.
  constexpr double kSteadyTol = 0.02;  // as standard-rc's test: sampled peak, residual transient
  CHECK(fir.back() == Approx(expected).epsilon(kSteadyTol));
}

TEST_CASE("noncausal-fir-rc rejects infeasible specifications", "[noncausal_fir_rc]") {
  NoncausalFirRcSpec s = PaperNoncausalFirNoncausalFirRcSpec();
  s.fir_taps = 1000;  // even: no integer centre
  CHECK_THROWS_WITH(DesignNoncausalFirRc(s),
                    Catch::Contains("fir_taps = 1000") && Catch::Contains("2N-1 = 999"));
  s.fir_taps = 1001;  // would need a lag-0 tap
  CHECK_THROWS_AS(DesignNoncausalFirRc(s), std::invalid_argument);
  s = PaperNoncausalFirNoncausalFirRcSpec();
  s.rc_gain = 2.5;
  CHECK_THROWS_WITH(DesignNoncausalFirRc(s), Catch::Contains("rc_gain = 2.5"));
  s = PaperNoncausalFirNoncausalFirRcSpec();
  s.cutoff_hz = 6000;
  CHECK_THROWS_WITH(DesignNoncausalFirRc(s), Catch::Contains("cutoff_hz = 6000"));
  // A hand-made H with a lag-0 tap is refused by the run-time (algebraic loop).
  ControllerDesign d = DesignFromPreset("noncausal-fir-rc", "paper-noncausal-fir");
  TransferFunction h = d.Block("H");
  h.delay = 0;
  d.blocks = d.blocks.With("H", h);
  CHECK_THROWS_WITH(NoncausalFirRcController(d), Catch::Contains("lag >= 1"));
}

TEST_CASE("noncausal-fir-rc anti-windup: bounded command, recovery after saturation",
          "[noncausal_fir_rc]") {
  NoncausalFirRcSpec s = PaperNoncausalFirNoncausalFirRcSpec();
  s.u_min_v = -0.6;
  s.u_max_v = 0.6;
  ModalPlant plant(GetPlantPreset("paper-noncausal-fir").spec);
  NoncausalFirRcController c(DesignNoncausalFirRc(s));
  double umax = 0, last_err = 0;
  for (int n = 0; n < 60 * 500; ++n) {
    const double r = (n < 10000 ? 2.0 : 1.0) * std::sin(2 * kPi * 20.0 * n * kTs);
    const double y = plant.Output();
    const double u = c.Step(r, y);
    plant.Step(u);
    umax = std::max(umax, std::abs(u));
    if (n >= 59 * 500) last_err = std::max(last_err, std::abs(r - y));
  }
  CHECK(umax <= 0.6);
  // 40 periods after the infeasible phase the loop is the unsaturated one again (1 um at
  // 20 Hz needs ~0.53 V): its last-period error is the law's |E/R(20 Hz)|, not merely small.
  const ControllerDesign d = DesignNoncausalFirRc(s);
  const double expected = std::abs(1.0 / (1.0 + ControllerLaw(d).AtHz(20.0) * Stage().AtHz(20.0)));
  INFO("last-period max |e| after the infeasible phase: " << last_err << ", |E/R| " << expected);
  constexpr double kSteadyTol = 0.02;  // sampled peak and residual transient, as above
  CHECK(last_err == Approx(expected).epsilon(kSteadyTol));
}

}  // namespace
}  // namespace rcbench
