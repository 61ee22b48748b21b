// Internal to the reports tests: one reduced (fast) report, generated once per build of the
// test binary and shared by the tests (and test processes) that read it.
//   const std::string& dir = ReducedReportDir();   // contains index.html, results.json ...
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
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

// The reduced report of this build of the test binary, generated once and shared by the
// test processes ctest runs in parallel: the first to take the lock (flock) writes it (the
// report moves its directory into place only when complete); the others wait and read it.
// Keyed by the binary's modification time, so that a rebuilt binary writes a fresh one.
inline const std::string& ReducedReportDir() {
  static const std::string dir = [] {
    namespace fs = std::filesystem;
    const auto stamp = fs::last_write_time("/proc/self/exe").time_since_epoch().count();
    const fs::path out = fs::path(TestOutputRoot()) / ("reduced-" + std::to_string(stamp));
    const std::string lock = out.string() + ".lock";
    const int fd = ::open(lock.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd < 0 || ::flock(fd, LOCK_EX) != 0)
      throw std::runtime_error("reports test fixture: cannot lock " + lock);
    try {
      if (!fs::exists(out / "results.json")) {
        ReportOptions o;
        o.out_dir = out.string();
        o.config = ReducedConfig();
        RunReport(o);
      }
    } catch (...) {
      ::close(fd);  // releases the lock
      throw;
    }
    ::close(fd);
    return out.string();
  }();
  return dir;
}

}  // namespace rcbench::testing
