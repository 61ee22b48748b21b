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

#include "plant/modal_plant.h"
#include "plant/presets.h"
#include "variants/block_runtime.h"
#include "variants/inverse_presets.h"
#include "variants/pid_notch.h"
#include "variants/presets.h"

namespace rcbench {
namespace {

constexpr int kSamples = 100000;  // the issue's 1e5 samples
// Different summation order (the C++ Dot() keeps four accumulators) over up to 500-tap
// sums, accumulated by marginally stable memory loops for 400 periods.
constexpr double kMatchTol = 1e-12;  // relative to max |u| (the signal scale)
constexpr int kResetSamples = 2000;

std::filesystem::path WorkDir(const std::string& name) {
  const char* env = std::getenv("RCBENCH_BUILD_DIR");
  std::filesystem::path dir = env ? std::filesystem::path(env)
                                  : std::filesystem::temp_directory_path() / "rcbench-c-export";
  dir /= "c_export_test";
  dir /= name;
  std::filesystem::create_directories(dir);
  return dir;
}

std::string D17(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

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
    fprintf(out, "%.17g\n", rc_step(r, y));
    ++n;
  }
  fprintf(out, "%ld\n", rc_fault_count());
  rc_reset();
  rewind(in);
  for (n = 0; n < RESET && fscanf(in, "%lf %lf", &r, &y) == 2; ++n)
    fprintf(out, "%.17g\n", rc_step(r, y));
  fclose(in);
  fclose(out);
  return 0;
}
)C";

void CheckExport(const std::string& name, const ControllerDesign& d, const ModalSpec& stage) {
  CAPTURE(name);
  const std::filesystem::path dir = WorkDir(name);
  const Run run = ClosedLoop(d, stage);
  std::ofstream(dir / "controller.h") << ExportC(d, {.prefix = "rc"});
  std::ofstream(dir / "driver.c") << kDriver;
  {
    std::ofstream in(dir / "input.txt");
    for (int n = 0; n < kSamples; ++n) in << D17(run.r[n]) << " " << D17(run.y[n]) << "\n";
  }
  const std::string cmd =
      "cc -std=c99 -Wall -Wextra -Werror -O2 -DRESET=" + std::to_string(kResetSamples) + " -I" +
      dir.string() + " " + (dir / "driver.c").string() + " -o " + (dir / "driver").string() +
      " -lm 2> " + (dir / "cc.log").string();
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
  CHECK(worst <= kMatchTol * scale);
  if (d.gains.count("u_max_v")) {  // the limits were exercised
    const double top = d.gains.at("u_max_v");
    CHECK(std::count(run.u.begin(), run.u.end(), top) > 0);
  }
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
}

ControllerDesign Limited(ControllerDesign d, const ModalSpec& stage) {
  // Limits at 70 % of the unlimited peak command: the closed loop saturates.
  const Run free = ClosedLoop(d, stage);
  double peak = 0.0;
  for (double u : free.u) peak = std::max(peak, std::abs(u));
  d.gains["u_min_v"] = -0.7 * peak;
  d.gains["u_max_v"] = 0.7 * peak;
  return d;
}

TEST_CASE("C99 export of the fig2-rc variants matches the C++ controller", "[c-export]") {
  const ModalSpec stage = GetPlantPreset("paper-fir-inversion").spec;
  for (const std::string v : {"zpetc-rc", "fir-inverse-rc"}) {
    const ControllerDesign d = DesignInversePreset(v, "paper-fir-inversion");
    CheckExport(v, d, stage);
    CheckExport(v + "-limited", Limited(d, stage), stage);
  }
}

TEST_CASE("C99 export of the paper-002 variants matches the C++ controller", "[c-export]") {
  const ModalSpec stage = GetPlantPreset("paper-noncausal-fir").spec;
  for (const std::string v : {"pid-notch", "standard-rc", "noncausal-fir-rc"}) {
    const ControllerDesign d = DesignFromPreset(v, "paper-noncausal-fir");
    CheckExport(v, d, stage);
    CheckExport(v + "-limited", Limited(d, stage), stage);
  }
  // P and D beside the integral, clipped: the parallel PID and its conditional integration.
  PidNotchSpec s = PaperNoncausalFirPidNotchSpec();
  s.kp = 0.2;
  s.kd_s = 2e-5;
  CheckExport("pid-notch-kp-kd-limited", Limited(DesignPidNotch(s), stage), stage);
}

TEST_CASE("C99 export rejects bad prefixes and unknown structures", "[c-export]") {
  ControllerDesign d = DesignFromPreset("pid-notch", "paper-noncausal-fir");
  CHECK_THROWS_AS(ExportC(d, {.prefix = "1rc"}), std::invalid_argument);
  CHECK_THROWS_AS(ExportC(d, {.prefix = "r-c"}), std::invalid_argument);
  CHECK_THROWS_AS(ExportC(d, {.prefix = ""}), std::invalid_argument);
  d.structure = "mystery";
  CHECK_THROWS_AS(ExportC(d), std::invalid_argument);
  const std::string h =
      ExportC(DesignFromPreset("pid-notch", "paper-noncausal-fir"), {.prefix = "stage_x"});
  CHECK(h.find("static inline double stage_x_step(double r, double y)") != std::string::npos);
  CHECK(h.find("#ifndef STAGE_X_H_") != std::string::npos);
}

}  // namespace
}  // namespace rcbench
