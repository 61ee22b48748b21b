// Fuzzes design from random specifications: every design function, every registered
// variant's design_from_request, and the ETFE that feeds the FIR inverse, gets specification fields
// drawn from wide ranges (including NaN, Inf, zero, negative and out-of-range values) and random
// models. Each call must either throw std::invalid_argument or return a valid design whose
// controller builds, steps, rejects a NaN measurement by holding its command, and round-trips
// through design.json. Any other exception or a sanitizer report is a finding.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "core/state_space.h"
#include "fuzz/fuzz_check.h"
#include "plant/etfe.h"
#include "plant/frequency_response_data.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "variants/controller.h"
#include "variants/design_file.h"
#include "variants/fir_inverse_rc.h"
#include "variants/high_order_rc.h"
#include "variants/noncausal_fir_rc.h"
#include "variants/pid_notch.h"
#include "variants/registry.h"
#include "variants/standard_rc.h"
#include "variants/zpetc_rc.h"

namespace rcbench {
namespace {

void Check(bool ok, const char* what) { rcbench::FuzzCheck("design-spec", ok, what); }

constexpr double kInf = std::numeric_limits<double>::infinity();
// Periods are kept short so that one input runs in milliseconds (the design code paths
// do not change with N beyond a few thousand).
constexpr int kMaxPeriod = 3000;

// A value in [lo, hi] most of the time, otherwise one of the edge cases.
double Wild(FuzzedDataProvider& in, double lo, double hi) {
  static constexpr double kEdges[] = {
      std::numeric_limits<double>::quiet_NaN(), kInf, -kInf, 0.0, -0.0, 1e-300, -1.0, 1e300,
      std::numeric_limits<double>::denorm_min()};
  if (in.ConsumeIntegralInRange<int>(0, 7) == 0) return in.PickValueInArray(kEdges);
  // A fuzzed sample period can make the range empty or infinite (hi = 1.2 fs/2).
  if (!std::isfinite(hi) || !(hi > lo)) hi = lo + 1e4;
  return in.ConsumeFloatingPointInRange<double>(lo, hi);
}

int WildInt(FuzzedDataProvider& in, int lo, int hi) {
  if (in.ConsumeIntegralInRange<int>(0, 15) == 0)
    return in.PickValueInArray(
        {-1, 0, 1, 2, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()});
  return in.ConsumeIntegralInRange<int>(lo, hi);
}

Window AnyWindow(FuzzedDataProvider& in) {
  return in.PickValueInArray(
      {Window::kRectangular, Window::kHann, Window::kHamming, Window::kBlackman, Window::kKaiser});
}

void Limits(FuzzedDataProvider& in, double& lo, double& hi) {
  if (in.ConsumeBool()) {
    lo = Wild(in, -20.0, 0.0);
    hi = Wild(in, -1.0, 20.0);
  }
}

// A random plant model: a ZOH modal stage or raw coefficients.
TransferFunction AnyModel(FuzzedDataProvider& in, double ts) {
  if (in.ConsumeBool()) {
    ModalSpec s;
    const int modes = in.ConsumeIntegralInRange<int>(0, 3);
    for (int i = 0; i < modes; ++i)
      s.modes.push_back({Wild(in, 1.0, 6000.0), Wild(in, 0.0, 0.9), Wild(in, -3.0, 3.0)});
    const int poles = in.ConsumeIntegralInRange<int>(0, 2);
    for (int i = 0; i < poles; ++i) s.filter_poles_hz.push_back(Wild(in, 10.0, 1e5));
    s.delay_samples = WildInt(in, 0, 4);
    s.sample_period_s = ts;
    return ToTransferFunction(ModalDiscrete(s));
  }
  TransferFunction g;
  g.sample_period_s = ts;
  g.num.assign(in.ConsumeIntegralInRange<int>(1, 7), 0.0);
  for (double& b : g.num) b = Wild(in, -2.0, 2.0);
  g.den.assign(in.ConsumeIntegralInRange<int>(1, 7), 0.0);
  for (double& a : g.den) a = Wild(in, -3.0, 3.0);
  g.delay = WildInt(in, -2, 5);
  g.Validate();
  return g;
}

StandardRcSpec WildStandardRc(FuzzedDataProvider& in, double ts) {
  StandardRcSpec s;
  s.period_samples = WildInt(in, -5, kMaxPeriod);
  s.q_cutoff_hz = Wild(in, -10.0, 1.2 / (2 * ts));
  s.m1_samples = WildInt(in, -2, 40);
  s.m2_samples = WildInt(in, -2, 40);
  s.d_ki_per_s = Wild(in, -10.0, 2e6);
  s.notch = in.ConsumeBool();
  s.notch_freq_hz = Wild(in, -10.0, 1.2 / (2 * ts));
  s.notch_zeta = Wild(in, -0.1, 1.1);
  s.sample_period_s = ts;
  Limits(in, s.u_min_v, s.u_max_v);
  return s;
}

// Any registered variant through its descriptor's design_from_request: the options it
// takes drawn wild, on a random stage or none, with a random model or ETFE when it needs one.
// A variant added to the registry is fuzzed here without an edit.
ControllerDesign DesignFromRegistry(FuzzedDataProvider& in, double ts) {
  const std::vector<VariantDescriptor>& all = Variants();
  const VariantDescriptor& v = all[in.ConsumeIntegralInRange<size_t>(0, all.size() - 1)];
  DesignRequest r;
  const std::vector<std::string> stages = PlantPresetNames();
  if (in.ConsumeBool()) r.stage = stages[in.ConsumeIntegralInRange<size_t>(0, stages.size() - 1)];
  if (v.Takes(kOptionPeriod) && in.ConsumeBool()) r.period_samples = WildInt(in, -5, kMaxPeriod);
  if (v.Takes(kOptionFirTaps) && in.ConsumeBool()) r.fir_taps = WildInt(in, -3, 2 * kMaxPeriod);
  if (v.Takes(kOptionCutoff) && in.ConsumeBool()) r.cutoff_hz = Wild(in, -10.0, 1.2 / (2 * ts));
  if (v.Takes(kOptionWindow) && in.ConsumeBool()) r.window = AnyWindow(in);
  if (v.Takes(kOptionKaiserBeta) && in.ConsumeBool()) r.kaiser_beta = Wild(in, -1.0, 20.0);
  if (v.Takes(kOptionMemoryOrder) && in.ConsumeBool()) r.memory_order = WildInt(in, 0, 5);
  TransferFunction model;
  FrequencyResponseData etfe;
  if (v.needs == DesignInput::kModel || in.ConsumeBool()) {
    model = AnyModel(in, ts);
    r.model = &model;
  }
  if (v.needs == DesignInput::kEtfe) {
    const int grid = std::max(1, std::min(r.period_samples.value_or(250), kMaxPeriod));
    etfe = SampleOnGrid(r.model ? *r.model : AnyModel(in, ts), grid);
    r.etfe = &etfe;
  }
  return v.design_from_request(r);
}

ControllerDesign DesignOne(FuzzedDataProvider& in) {
  const double ts = in.ConsumeBool() ? 1e-4 : Wild(in, 1e-6, 1e-2);
  switch (in.ConsumeIntegralInRange<int>(0, 6)) {
    case 6:
      return DesignFromRegistry(in, ts);
    case 0: {
      PidNotchSpec s;
      s.kp = Wild(in, -1.0, 1.0);
      s.ki_per_s = Wild(in, -10.0, 2e6);
      s.kd_s = Wild(in, -1e-3, 1e-3);
      s.notch = in.ConsumeBool();
      s.notch_freq_hz = Wild(in, -10.0, 1.2 / (2 * ts));
      s.notch_zeta = Wild(in, -0.1, 1.1);
      s.sample_period_s = ts;
      Limits(in, s.u_min_v, s.u_max_v);
      return DesignPidNotch(s);
    }
    case 1:
      return DesignStandardRc(WildStandardRc(in, ts));
    case 5:
      return DesignHighOrderRc({WildStandardRc(in, ts), in.ConsumeBool()
                                                            ? HighOrderWeights::kSecondOrder
                                                            : HighOrderWeights::kThirdOrder});
    case 2: {
      NoncausalFirRcSpec s;
      s.period_samples = WildInt(in, -5, kMaxPeriod);
      s.fir_taps = WildInt(in, -3, 2 * kMaxPeriod);
      s.cutoff_hz = Wild(in, -10.0, 1.2 / (2 * ts));
      s.window = AnyWindow(in);
      s.kaiser_beta = Wild(in, -1.0, 20.0);
      s.rc_gain = Wild(in, -0.5, 2.5);
      s.c_ki_per_s = Wild(in, -10.0, 2e6);
      s.sample_period_s = ts;
      Limits(in, s.u_min_v, s.u_max_v);
      return DesignNoncausalFirRc(s);
    }
    case 3: {
      ZpetcRcSpec s;
      s.period_samples = WildInt(in, -5, kMaxPeriod);
      s.h1_cutoff_hz = Wild(in, -10.0, 1.2 / (2 * ts));
      s.h1_window = AnyWindow(in);
      s.unacceptable_radius = Wild(in, -0.1, 1.2);
      Limits(in, s.u_min_v, s.u_max_v);
      const TransferFunction model = AnyModel(in, ts);
      return DesignZpetcRc(s, model);
    }
    default: {
      FirInverseRcSpec s;
      s.period_samples = WildInt(in, -5, kMaxPeriod);
      s.h1_cutoff_hz = Wild(in, -10.0, 1.2 / (2 * ts));
      s.h1_window = AnyWindow(in);
      s.inverse_window = AnyWindow(in);
      s.inverse_max_hz = Wild(in, -10.0, 1.2 / (2 * ts));
      Limits(in, s.u_min_v, s.u_max_v);
      const TransferFunction model = AnyModel(in, ts);
      const int grid = std::max(1, std::min(s.period_samples, kMaxPeriod));
      FrequencyResponseData g = SampleOnGrid(model, grid);
      // Damage the ETFE as real data can be: drop bins, zero or blow up values.
      const int damage = in.ConsumeIntegralInRange<int>(0, 4);
      for (int i = 0; i < damage && g.size() > 0; ++i) {
        const size_t k = in.ConsumeIntegralInRange<size_t>(0, g.size() - 1);
        switch (in.ConsumeIntegralInRange<int>(0, 2)) {
          case 0:
            g.value[k] = 0.0;
            break;
          case 1:
            g.value[k] *= Wild(in, 1e-12, 1e12);
            break;
          default:
            g.bin.erase(g.bin.begin() + k);
            g.freq_hz.erase(g.freq_hz.begin() + k);
            g.value.erase(g.value.begin() + k);
            g.variance.erase(g.variance.begin() + k);
        }
      }
      return DesignFirInverseRc(s, g);
    }
  }
}

void FuzzEtfe(FuzzedDataProvider& in) {
  EtfeOptions o;
  o.period_samples = WildInt(in, -2, 600);
  o.sample_period_s = Wild(in, 1e-6, 1e-2);
  o.discard_periods = WildInt(in, -1, 3);
  o.min_relative_bin_energy = Wild(in, -0.1, 1.1);
  o.include_dc = in.ConsumeBool();
  const size_t n = in.ConsumeIntegralInRange<size_t>(0, 4096);
  std::vector<double> u(n), y(n);
  const bool silent = in.ConsumeIntegralInRange<int>(0, 7) == 0;  // no excitation at all
  for (size_t i = 0; i < n; ++i) {
    u[i] = silent ? 0.0 : Wild(in, -1.0, 1.0);
    y[i] = Wild(in, -1.0, 1.0);
  }
  FrequencyResponseData g;
  try {
    g = Etfe(u, y, o);
  } catch (const std::invalid_argument&) {
    return;
  }
  Check(g.size() > 0, "an accepted ETFE has at least one excited bin");
  for (size_t k = 0; k < g.size(); ++k)
    Check(std::isfinite(g.value[k].real()) && std::isfinite(g.value[k].imag()) &&
              std::isfinite(g.variance[k]) && g.variance[k] >= 0.0,
          "ETFE values and variances are finite");
}

}  // namespace
}  // namespace rcbench

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rcbench;
  FuzzedDataProvider in(data, size);
  if (in.ConsumeIntegralInRange<int>(0, 5) == 0) {
    FuzzEtfe(in);
    return 0;
  }
  ControllerDesign d;
  try {
    d = DesignOne(in);
  } catch (const std::invalid_argument&) {
    return 0;  // rejected specification: the expected outcome for bad fields
  }
  for (const NamedBlock& b : d.blocks) {
    try {
      b.tf.Validate();
    } catch (const std::invalid_argument& err) {
      std::fprintf(stderr, "%s block %s: %s\n", d.variant.c_str(), b.name.c_str(), err.what());
      Check(false, "a returned design has only valid blocks");
    }
  }
  std::unique_ptr<Controller> c;
  try {
    c = MakeController(d);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s design does not build: %s\n", d.variant.c_str(), e.what());
    Check(false, "a returned design builds its controller");
  }
  double last = 0.0;
  for (int n = 0; n < 64; ++n) last = c->Step(std::sin(0.1 * n), 0.0);
  // Faults so far: none from the inputs; a command that came out non-finite (a wild but
  // accepted design) is replaced by the held one and counted too.
  const long before = c->fault_count();
  const double held = c->Step(1.0, std::numeric_limits<double>::quiet_NaN());
  Check(c->fault_count() == before + 1, "a NaN measurement counts as one fault");
  Check(held == last || (std::isnan(held) && std::isnan(last)), "NaN holds the last command");
  ControllerDesign e;
  try {
    e = DesignFromJson(DesignToJson(d), "roundtrip.json");
  } catch (const std::invalid_argument& err) {
    std::fprintf(stderr, "%s: design.json of an accepted design is rejected: %s\n",
                 d.variant.c_str(), err.what());
    Check(false, "design.json round trip of an accepted design");
  }
  Check(e.blocks.size() == d.blocks.size() && e.period_samples == d.period_samples,
        "design.json round trip keeps the design");
  return 0;
}
