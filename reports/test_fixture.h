// Internal to the reports tests: one reduced (fast) report, generated once per test binary
// and shared by the tests that read it.
//   const std::string& dir = ReducedReportDir();   // contains index.html, results.json ...
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "reports/report.h"

namespace rcbench::testing {

// A configuration that exercises every stage and figure kind but runs in seconds: both
// stages, all five variants, short simulations, a 2 x 2 sweep, no verification set.
inline ReportConfig ReducedConfig() {
  ReportConfig c;
  c.seed = 3;
  c.ident_periods = 2;
  c.tracking_periods = 8;
  c.sweep_points = 2;
  c.bench_budget_ms = 20.0;
  c.verification = false;
  return c;
}

inline std::string TestOutputRoot() {
  const char* b = std::getenv("RCBENCH_BUILD_DIR");
  const std::filesystem::path root =
      std::filesystem::path(b ? b : std::filesystem::temp_directory_path().string()) /
      "reports-test";
  std::filesystem::create_directories(root);
  return root.string();
}

inline const std::string& ReducedReportDir() {
  static const std::string dir = [] {
    ReportOptions o;
    // One directory per process: ctest runs test cases in parallel processes.
    o.out_dir = TestOutputRoot() + "/reduced-" + std::to_string(::getpid());
    o.config = ReducedConfig();
    return RunReport(o).out_dir;
  }();
  return dir;
}

}  // namespace rcbench::testing
