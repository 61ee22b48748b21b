#include "variants/c_export.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/format.h"
#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "variants/block_runtime.h"
#include "variants/inverse_presets.h"
#include "variants/long_memory.h"
#include "variants/pid_notch.h"
#include "variants/presets.h"
#include "variants/registry.h"

namespace rcbench {
namespace {

constexpr int kSamples = 100000;  // the issue's 1e5 samples
// Different summation order (the C++ Dot() keeps four accumulators) over up to 500-tap
// sums, accumulated by marginally stable memory loops for 400 periods.
constexpr double kMatchTol = 1e-12;  // relative to max |u| (the signal scale)
constexpr int kResetSamples = 2000;
// The float export in closed loop with the stage (simulated in double by the driver)
// against the C++ double loop: the steady-state e_rms may differ by this fraction of the
// reference's rms. Float's unit round-off 6e-8 on r, y and each of up to 999 products of
// a memory sum gives ~2e-6 (sqrt(999) 6e-8); the bound is 50x that and 200x below the
// sensor-noise floor of the presets (0.39-1.9 % of the range).
constexpr double kFloatTrackingRel = 1e-4;
// With limits that clip every period, the float loop's e_rms may differ from double's by
// this fraction of it: the saturated loop's steady state is path dependent. In double
// alone noncausal-fir-rc's moves by 0.2-2.4 % when r is scaled by 1 + 1e-9 ... 1 + 1e-7
// (measured; standard-rc's not at all), so float's 6e-8 round-off may move it as far.
constexpr double kSaturatedFloatRel = 0.05;

std::filesystem::path WorkDir(const std::string& name) {
  const char* env = std::getenv("RCBENCH_BUILD_DIR");
  std::filesystem::path dir = env ? std::filesystem::path(env)
                                  : std::filesystem::temp_directory_path() / "rcbench-c-export";
  dir /= "c_export_test";
  dir /= name;
  std::filesystem::create_directories(dir);
  return dir;
}

std::string D17(double x) { return FormatSignificant(x, kRoundTripDigits); }

struct Run {
  std::vector<double> r, y, u;
};

// Closed loop of the C++ controller with the stage; a few sensor faults (NaN, inf, finite
// readings beyond kSignalLimitUm).
Run ClosedLoop(const ControllerDesign& d, const ModalSpec& stage) {
  ModalPlant plant(stage);
  std::unique_ptr<Controller> c = MakeController(d);
  Run run;
  for (int n = 0; n < kSamples; ++n) {
    const double ph = 2 * M_PI * n / (d.period_samples > 0 ? d.period_samples : 500);
    const double r = std::sin(ph) + 0.3 * std::sin(3 * ph + 0.4);
    double y = plant.Output();
    if (n == 5000 || n == 5001) y = std::numeric_limits<double>::quiet_NaN();
    if (n == 60000) y = std::numeric_limits<double>::infinity();
    if (n == 70000) y = 1e308;                  // finite, but r - y would overflow
    if (n == 80000) y = -2.0 * kSignalLimitUm;  // finite, beyond the signal limit
    const double u = c->Step(r, y);
    plant.Step(u);
    run.r.push_back(r);
    run.y.push_back(y);
    run.u.push_back(u);
  }
  CHECK(c->fault_count() == 5);
  return run;
}

const char* kDriver = R"C(#include <stdio.h>
#include "controller.h"
/* Reads "r y" lines, writes u per line, then the fault count, then the first
   RESET samples again after rc_reset(). */
int main(int argc, char** argv) {
  FILE* in;
  FILE* out;
  double r, y;
  long n = 0;
  if (argc != 3) return 2;
  in = fopen(argv[1], "r");
  out = fopen(argv[2], "w");
  if (!in || !out) return 3;
  rc_init();
  while (fscanf(in, "%lf %lf", &r, &y) == 2) {
    fprintf(out, "%.17g\n", (double)rc_step((rc_real)r, (rc_real)y));
    ++n;
  }
  fprintf(out, "%ld\n", rc_fault_count());
  rc_reset();
  rewind(in);
  for (n = 0; n < RESET && fscanf(in, "%lf %lf", &r, &y) == 2; ++n)
    fprintf(out, "%.17g\n", (double)rc_step((rc_real)r, (rc_real)y));
  fclose(in);
  fclose(out);
  return 0;
}
)C";

// Compiles the (double) export of d with the driver, replays the C++ closed loop's r, y
// through it and returns max |u_c - u_cpp| / max |u_cpp|; checks the fault count and reset.
double ReplayExport(const std::string& name, const ControllerDesign& d, const Run& run) {
  const std::filesystem::path dir = WorkDir(name);
  std::ofstream(dir / "controller.h") << ExportC(d, {.prefix = "rc"});
  std::ofstream(dir / "driver.c") << kDriver;
  {
    std::ofstream in(dir / "input.txt");
    for (int n = 0; n < kSamples; ++n) in << D17(run.r[n]) << " " << D17(run.y[n]) << "\n";
  }
  const std::string cmd =
      "cc -std=c99 -Wall -Wextra -Werror -Wdouble-promotion -Wfloat-conversion -O2 -DRESET=" +
      std::to_string(kResetSamples) + " -I" + dir.string() + " " + (dir / "driver.c").string() +
      " -o " + (dir / "driver").string() + " -lm 2> " + (dir / "cc.log").string();
  INFO(cmd);
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string run_cmd = (dir / "driver").string() + " " + (dir / "input.txt").string() + " " +
                              (dir / "output.txt").string();
  REQUIRE(std::system(run_cmd.c_str()) == 0);
  std::ifstream out(dir / "output.txt");
  std::vector<double> uc(kSamples);
  for (double& v : uc) REQUIRE(out >> v);
  long faults = -1;
  REQUIRE(out >> faults);
  CHECK(faults == 5);
  double scale = 0.0, worst = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    scale = std::max(scale, std::abs(run.u[n]));
    worst = std::max(worst, std::abs(uc[n] - run.u[n]));
  }
  CAPTURE(scale, worst);
  REQUIRE(scale > 0.0);
  if (const char* env = std::getenv("RCBENCH_BUILD_DIR"))
    std::ofstream(std::string(env) + "/variantsB_measurements.txt", std::ios::app)
        << "c export " << name << ": max |u_c - u_cpp| / max |u| = " << worst / scale << " over "
        << kSamples << " samples\n";
  // After rc_reset() the C controller repeats its initial outputs.
  double reset_worst = 0.0;
  for (int n = 0; n < kResetSamples; ++n) {
    double v;
    REQUIRE(out >> v);
    reset_worst = std::max(reset_worst, std::abs(v - uc[n]));
  }
  CHECK(reset_worst == 0.0);
  return worst / scale;
}

const char* kClosedLoopDriver = R"C(#include <stdio.h>
#include <stdlib.h>
#include "controller.h"
/* Closed loop with a discrete plant x+ = A x + B u, y = C x, simulated in double.
   plant.txt: n, then A (row-major), B, C; ref.txt: r per line. Writes "y u" per sample. */
int main(int argc, char** argv) {
  FILE *pf, *rf, *out;
  int n, i, j;
  double *a, *b, *c, *x, *x2, *t;
  double r, y = 0.0, u;
  if (argc != 4) return 2;
  pf = fopen(argv[1], "r");
  rf = fopen(argv[2], "r");
  out = fopen(argv[3], "w");
  if (!pf || !rf || !out || fscanf(pf, "%d", &n) != 1 || n < 1) return 3;
  a = malloc(sizeof(double) * (size_t)(n * n));
  b = malloc(sizeof(double) * (size_t)n);
  c = malloc(sizeof(double) * (size_t)n);
  x = calloc((size_t)n, sizeof(double));
  x2 = calloc((size_t)n, sizeof(double));
  if (!a || !b || !c || !x || !x2) return 4;
  for (i = 0; i < n * n; ++i)
    if (fscanf(pf, "%lf", &a[i]) != 1) return 5;
  for (i = 0; i < n; ++i)
    if (fscanf(pf, "%lf", &b[i]) != 1) return 5;
  for (i = 0; i < n; ++i)
    if (fscanf(pf, "%lf", &c[i]) != 1) return 5;
  rc_init();
  while (fscanf(rf, "%lf", &r) == 1) {
    u = (double)rc_step((rc_real)r, (rc_real)y);
    fprintf(out, "%.17g %.17g\n", y, u);
    for (i = 0; i < n; ++i) {
      x2[i] = b[i] * u;
      for (j = 0; j < n; ++j) x2[i] += a[i * n + j] * x[j];
    }
    t = x, x = x2, x2 = t;
    y = 0.0;
    for (i = 0; i < n; ++i) y += c[i] * x[i];
  }
  fclose(out);
  return 0;
}
)C";

// Whether a command of u sits at one of the design's limits (a saturated loop).
bool Clips(const ControllerDesign& d, const std::vector<double>& u) {
  const ActuatorLimits limits = ActuatorLimits::FromDesign(d);
  return std::any_of(u.begin(), u.end(),
                     [&](double v) { return v == limits.u_max_v || v == limits.u_min_v; });
}

// RMS of r - y over the last two periods.
double SteadyErrorRms(const std::vector<double>& r, const std::vector<double>& y, int period) {
  double s = 0.0;
  const std::size_t from = r.size() - 2 * static_cast<std::size_t>(period);
  for (std::size_t n = from; n < r.size(); ++n) s += (r[n] - y[n]) * (r[n] - y[n]);
  return std::sqrt(s / static_cast<double>(r.size() - from));
}

// The float export in closed loop with the stage against the C++ double controller in
// the same loop (no sensor faults), on the steady-state tracking error.
void CheckFloatExport(const std::string& name, const ControllerDesign& d, const ModalSpec& stage) {
  const std::filesystem::path dir = WorkDir(name + "-float");
  std::ofstream(dir / "controller.h") << ExportC(d, {.prefix = "rc", .scalar = CScalar::kFloat});
  std::ofstream(dir / "driver.c") << kClosedLoopDriver;
  const int period = d.period_samples > 0 ? d.period_samples : 500;
  ModalPlant plant(stage);
  const StateSpace& m = plant.model();
  REQUIRE(m.d.norm() == 0.0);  // LtiPlant's y = C x
  {
    std::ofstream pf(dir / "plant.txt");
    pf << m.order() << "\n";
    for (int i = 0; i < m.order(); ++i)
      for (int j = 0; j < m.order(); ++j) pf << D17(m.a(i, j)) << "\n";
    for (int i = 0; i < m.order(); ++i) pf << D17(m.b(i, 0)) << "\n";
    for (int i = 0; i < m.order(); ++i) pf << D17(m.c(0, i)) << "\n";
  }
  std::unique_ptr<Controller> c = MakeController(d);
  std::vector<double> r(kSamples), y(kSamples), u(kSamples);
  {
    std::ofstream rf(dir / "ref.txt");
    for (int n = 0; n < kSamples; ++n) {
      const double ph = 2 * M_PI * n / period;
      r[n] = std::sin(ph) + 0.3 * std::sin(3 * ph + 0.4);
      rf << D17(r[n]) << "\n";
      y[n] = plant.Output();
      u[n] = c->Step(r[n], y[n]);
      plant.Step(u[n]);
    }
  }
  const std::string cmd =
      "cc -std=c99 -Wall -Wextra -Werror -Wdouble-promotion "
      "-Wfloat-conversion -O2 -I" +
      dir.string() + " " + (dir / "driver.c").string() + " -o " + (dir / "driver").string() +
      " -lm 2> " + (dir / "cc.log").string();
  INFO(cmd);
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string run_cmd = (dir / "driver").string() + " " + (dir / "plant.txt").string() + " " +
                              (dir / "ref.txt").string() + " " + (dir / "output.txt").string();
  REQUIRE(std::system(run_cmd.c_str()) == 0);
  std::ifstream out(dir / "output.txt");
  std::vector<double> yf(kSamples), uf(kSamples);
  for (int n = 0; n < kSamples; ++n) REQUIRE(out >> yf[n] >> uf[n]);
  double r_rms = 0.0;
  for (double v : r) r_rms += v * v / kSamples;
  r_rms = std::sqrt(r_rms);
  const double e_double = SteadyErrorRms(r, y, period), e_float = SteadyErrorRms(r, yf, period);
  bool differs = false;  // it really ran in float
  for (int n = 0; n < kSamples && !differs; ++n) differs = yf[n] != y[n];
  std::printf("c export %-28s float: steady e_rms / r_rms %.3g (double %.3g), difference %.3g\n",
              name.c_str(), e_float / r_rms, e_double / r_rms, (e_float - e_double) / r_rms);
  if (const char* env = std::getenv("RCBENCH_BUILD_DIR"))
    std::ofstream(std::string(env) + "/variantsB_measurements.txt", std::ios::app)
        << "c export " << name << " float: steady e_rms / r_rms " << e_float / r_rms << " (double "
        << e_double / r_rms << ")\n";
  CHECK(differs);
  if (Clips(d, u))
    CHECK(std::abs(e_float - e_double) <= kSaturatedFloatRel * e_double);
  else
    CHECK(std::abs(e_float - e_double) <= kFloatTrackingRel * r_rms);
}

// expect_clipping: the limits must be reached in the faulted closed loop (a "-limited"
// design); a stage's own range (+-10 V) is far above what these references need.
void CheckExport(const std::string& name, const ControllerDesign& d, const ModalSpec& stage,
                 bool expect_clipping) {
  CAPTURE(name);
  const Run run = ClosedLoop(d, stage);
  CHECK(ReplayExport(name, d, run) <= kMatchTol);
  CHECK(Clips(d, run.u) == expect_clipping);
  CheckFloatExport(name, d, stage);
}

// The registered variants designed from data (a model or an ETFE: paper 000's, exported
// on its stage) or from a specification alone (exported on paper 002's stage).
std::vector<std::string> InputVariants(bool from_data) {
  std::vector<std::string> out;
  for (const VariantDescriptor& v : Variants())
    if ((v.needs != DesignInput::kNone) == from_data) out.push_back(v.name);
  return out;
}

ControllerDesign Limited(ControllerDesign d, const ModalSpec& stage) {
  // Limits at 70 % of the unlimited peak command: the closed loop saturates.
  const Run free = ClosedLoop(d, stage);
  double peak = 0.0;
  for (double u : free.u) peak = std::max(peak, std::abs(u));
  d.limits = {-0.7 * peak, 0.7 * peak};
  return d;
}

TEST_CASE("C99 export of the fig2-rc variants matches the C++ controller", "[c-export]") {
  const ModalSpec stage = GetPlantPreset("paper-fir-inversion").spec;
  for (const std::string& v : InputVariants(true)) {
    const ControllerDesign d = DesignFromPreset(v, "paper-fir-inversion");
    CheckExport(v, d, stage, false);
    CheckExport(v + "-limited", Limited(d, stage), stage, true);
  }
}

TEST_CASE("C99 export of the paper-002 variants matches the C++ controller", "[c-export]") {
  const ModalSpec stage = GetPlantPreset("paper-noncausal-fir").spec;
  for (const std::string& v : InputVariants(false)) {
    const ControllerDesign d = DesignFromPreset(v, "paper-noncausal-fir");
    CheckExport(v, d, stage, false);
    CheckExport(v + "-limited", Limited(d, stage), stage, true);
  }
  // P and D beside the integral, clipped: the parallel PID and its conditional integration.
  PidNotchSpec s = PaperNoncausalFirPidNotchSpec();
  s.kp = 0.2;
  s.kd_s = 2e-5;
  CheckExport("pid-notch-kp-kd-limited", Limited(DesignPidNotch(s), stage), stage, true);
}

// Hostile samples for the export compiled with -ffast-math: the driver makes NaN and inf
// from bit patterns (arithmetic would be folded under finite-math) and checks finiteness
// on the bits, since its own isfinite() would be folded away too.
const char* kHostileDriver = R"C(#include <stdio.h>
#include <stdint.h>
#include "controller.h"
static double from_bits(uint64_t b) {
  union { uint64_t b; double d; } v;
  v.b = b;
  return v.d;
}
static int finite_bits(double x) {
  union { double d; uint64_t b; } v;
  v.d = x;
  return (v.b & UINT64_C(0x7fffffffffffffff)) < UINT64_C(0x7ff0000000000000);
}
int main(void) {
  uint64_t s = 88172645463325252u;
  long n, non_finite = 0, hostile = 0;
  rc_init();
  for (n = 0; n < 1000000; ++n) {
    double r, y, u;
    unsigned pick;
    s ^= s << 13, s ^= s >> 7, s ^= s << 17;
    pick = (unsigned)(s % 16u);
    r = (double)(int)(s >> 40 & 0xffff) / 65536.0 - 0.5;
    y = 0.9 * r;
    if (pick == 0) y = from_bits(UINT64_C(0x7ff8000000000000) | (s >> 20)); /* NaN */
    if (pick == 1) y = from_bits(UINT64_C(0xfff0000000000001));              /* -NaN */
    if (pick == 2) y = from_bits(UINT64_C(0x7ff0000000000000));              /* +inf */
    if (pick == 3) y = from_bits(UINT64_C(0xfff0000000000000));              /* -inf */
    if (pick == 4) y = 1.7e308;
    if (pick == 5) y = -1e13;
    if (pick == 6) r = from_bits(UINT64_C(0x7ff4000000000000)); /* signalling NaN as r */
    if (pick == 7) y = 4.9e-324;                                /* subnormal: accepted */
    hostile += pick <= 6;
    u = (double)rc_step((rc_real)r, (rc_real)y);
    non_finite += !finite_bits(u);
  }
  printf("%ld %ld %ld\n", non_finite, hostile, rc_fault_count());
  return 0;
}
)C";

TEST_CASE("C99 export holds every non-finite sample when compiled with -ffast-math", "[c-export]") {
  std::vector<std::pair<std::string, ControllerDesign>> designs;
  for (const std::string& v : InputVariants(false))
    designs.emplace_back(v, DesignFromPreset(v, "paper-noncausal-fir"));
  for (const std::string& v : InputVariants(true))
    designs.emplace_back(v, DesignFromPreset(v, "paper-fir-inversion"));
  for (const auto& [name, d] : designs)
    for (const CScalar scalar : {CScalar::kDouble, CScalar::kFloat})
      for (const std::string compiler : {"gcc", "clang"}) {
        const std::string tag =
            name + (scalar == CScalar::kFloat ? "-float-" : "-double-") + compiler;
        CAPTURE(tag);
        const std::filesystem::path dir = WorkDir("fast-math-" + tag);
        std::ofstream(dir / "controller.h") << ExportC(d, {.prefix = "rc", .scalar = scalar});
        std::ofstream(dir / "driver.c") << kHostileDriver;
        const std::string cmd =
            compiler + " -std=c99 -Wall -Wextra -pedantic -Wconversion -Werror -O2 -ffast-math -I" +
            dir.string() + " " + (dir / "driver.c").string() + " -o " + (dir / "driver").string() +
            " -lm 2> " + (dir / "cc.log").string();
        INFO(cmd);
        REQUIRE(std::system(cmd.c_str()) == 0);
        const std::string run_cmd =
            (dir / "driver").string() + " > " + (dir / "output.txt").string();
        REQUIRE(std::system(run_cmd.c_str()) == 0);
        std::ifstream out(dir / "output.txt");
        long non_finite = -1, hostile = -1, faults = -1;
        REQUIRE(out >> non_finite >> hostile >> faults);
        CHECK(non_finite == 0);
        CHECK(hostile > 400000);   // 7 of 16 picks
        CHECK(faults >= hostile);  // each rejected sample counted
      }
}

// A sensor stuck at a huge reading that is still accepted (|y| <= kSignalLimitUm): the
// error stays -1e12 um, every integrating memory winds towards -inf, and only the
// actuator range keeps the command physical (unlimited, standard-rc reached 4e19 V).
const char* kStuckSensorDriver = R"C(#include <stdio.h>
#include "controller.h"
int main(void) {
  long n;
  double lo = 0.0, hi = 0.0;
  rc_init();
  for (n = 0; n < STEPS; ++n) {
    const double u = (double)rc_step((rc_real)0.0, (rc_real)1e12);
    if (!(u >= lo)) lo = u;
    if (!(u <= hi)) hi = u;
  }
  printf("%.17g %.17g %ld\n", lo, hi, rc_fault_count());
  return 0;
}
)C";

TEST_CASE("C99 export of a stage preset clips a stuck 1e12 um reading to the stage's range",
          "[c-export]") {
  constexpr int kStuckSteps = 200000;  // 400 periods at N = 500: the memories wind far
  REQUIRE(1e12 <= kSignalLimitUm);     // accepted, not a fault
  for (const VariantDescriptor& v : Variants())
    for (const std::string& stage : {v.own_stage, std::string("hdd-pzt")}) {
      const ControllerDesign d = DesignFromPreset(v.name, stage);
      const PlantPreset::ActuatorRange range = GetPlantPreset(stage).actuator;
      for (const CScalar scalar : {CScalar::kDouble, CScalar::kFloat}) {
        const std::string tag =
            v.name + "-" + stage + (scalar == CScalar::kFloat ? "-float" : "-double");
        CAPTURE(tag);
        const std::filesystem::path dir = WorkDir("stuck-" + tag);
        std::ofstream(dir / "controller.h") << ExportC(d, {.prefix = "rc", .scalar = scalar});
        std::ofstream(dir / "driver.c") << kStuckSensorDriver;
        const std::string cmd =
            "cc -std=c99 -Wall -Wextra -Werror -O2 -DSTEPS=" + std::to_string(kStuckSteps) + " -I" +
            dir.string() + " " + (dir / "driver.c").string() + " -o " + (dir / "driver").string() +
            " -lm 2> " + (dir / "cc.log").string();
        INFO(cmd);
        REQUIRE(std::system(cmd.c_str()) == 0);
        REQUIRE(std::system(
                    ((dir / "driver").string() + " > " + (dir / "out.txt").string()).c_str()) == 0);
        std::ifstream out(dir / "out.txt");
        double lo = 0.0, hi = 0.0;
        long faults = -1;
        REQUIRE(out >> lo >> hi >> faults);
        CAPTURE(lo, hi);
        CHECK(faults == 0);
        CHECK(lo >= range.u_min_v);
        CHECK(hi <= range.u_max_v);
        CHECK(lo == range.u_min_v);  // it is the limit that holds the command, not the design
      }
      // The run-time controller clips the same way.
      std::unique_ptr<Controller> c = MakeController(d);
      double lo = 0.0, hi = 0.0;
      for (int n = 0; n < kStuckSteps; ++n) {
        const double u = c->Step(0.0, 1e12);
        lo = std::min(lo, u), hi = std::max(hi, u);
      }
      CHECK(lo == range.u_min_v);
      CHECK(hi <= range.u_max_v);
      CHECK(c->fault_count() == 0);
    }
}

TEST_CASE("C99 export rejects bad prefixes and unknown structures", "[c-export]") {
  ControllerDesign d = DesignFromPreset("pid-notch", "paper-noncausal-fir");
  CHECK_THROWS_AS(ExportC(d, {.prefix = "1rc"}), std::invalid_argument);
  CHECK_THROWS_AS(ExportC(d, {.prefix = "r-c"}), std::invalid_argument);
  CHECK_THROWS_AS(ExportC(d, {.prefix = ""}), std::invalid_argument);
  // Reserved: "_" makes __real (a GCC keyword); a leading '_' is reserved at file scope,
  // "__" anywhere in C++, and a trailing '_' makes "__" with the generated suffixes.
  for (const char* reserved : {"_", "_rc", "_Rc", "r__c", "rc_", "r\xc3\xa9"})
    CHECK_THROWS_WITH(ExportC(d, {.prefix = reserved}), Catch::Contains("not ending in '_'"));
  CHECK_NOTHROW(ExportC(d, {.prefix = "stage_2_rc"}));
  d.structure = "mystery";
  CHECK_THROWS_AS(ExportC(d), std::invalid_argument);
  const std::string h =
      ExportC(DesignFromPreset("pid-notch", "paper-noncausal-fir"), {.prefix = "stage_x"});
  CHECK(h.find("typedef double stage_x_real;") != std::string::npos);
  CHECK(h.find("static inline stage_x_real stage_x_step(stage_x_real r, stage_x_real y)") !=
        std::string::npos);
  const std::string f = ExportC(DesignFromPreset("standard-rc", "paper-noncausal-fir"),
                                {.prefix = "rc", .scalar = CScalar::kFloat});
  CHECK(f.find("typedef float rc_real;") != std::string::npos);
  // A coefficient beyond float's range is refused in float (it was HUGE_VALF), kept in double.
  ControllerDesign big = DesignFromPreset("pid-notch", "paper-noncausal-fir");
  TransferFunction pid = big.Block("PID");
  for (double& c : pid.num) c *= 1e40;
  big.blocks = big.blocks.With("PID", pid);
  CHECK_THROWS_WITH(ExportC(big, {.prefix = "rc", .scalar = CScalar::kFloat}),
                    Catch::Contains("beyond float's range") && Catch::Contains("double"));
  CHECK_NOTHROW(ExportC(big));
  CHECK(f.find("double") == std::string::npos);  // no double anywhere, not even a literal
  CHECK(h.find("#ifndef STAGE_X_H_") != std::string::npos);
}

TEST_CASE("C99 export refuses memories above kMaxExportMemoryTaps, naming the limit and why",
          "[c-export][long_memory]") {
  // noncausal-fir-rc's H has 2N - 1 taps: N = 8192 is at the limit, N = 8193 above it.
  const ControllerDesign at = DesignFirMemoryVariantAtPeriod("noncausal-fir-rc", 8192);
  REQUIRE(FirMemoryTaps(at) == kMaxExportMemoryTaps - 1);
  CHECK(ExportC(at).find("rc_step") != std::string::npos);
  const ControllerDesign above = DesignFirMemoryVariantAtPeriod("noncausal-fir-rc", 8193);
  CHECK_THROWS_WITH(ExportC(above), Catch::Contains("memory H has 16385 taps") &&
                                        Catch::Contains("at most 16384") &&
                                        Catch::Contains("no FFT"));
  // fir-inverse-rc: H1 has N + 1 taps at even N and H3 N taps, so H1 is refused first.
  const ControllerDesign inverse = DesignFirMemoryVariantAtPeriod("fir-inverse-rc", 16384);
  CHECK_THROWS_WITH(ExportC(inverse, {.scalar = CScalar::kFloat}),
                    Catch::Contains("fig2-rc memory H1 has 16385 taps"));
  CHECK(ExportC(DesignFirMemoryVariantAtPeriod("fir-inverse-rc", 16382)).find("rc_step") !=
        std::string::npos);
}

}  // namespace
}  // namespace rcbench
