// Subcommand registry for the rcbench CLI. Each cmd_*.cc defines one Register*()
// function that adds its CLI11 subcommand and callback; main.cc calls them all.
// A callback throws InputError (exit 2) for bad input; anything else is exit 1.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <string>

namespace rcbench::cli {

// Sample rates the files accept: a sample period of [1e-12, 1e6] s (io/model_file.h), so a
// rate given on the command line always gives files that read back.
inline constexpr double kMinSampleRateHz = 1e-6, kMaxSampleRateHz = 1e12;

// A finite value in [lo, hi]. CLI::Range lets NaN through (both comparisons are false).
inline CLI::Validator FiniteRange(double lo, double hi) {
  const std::string range =
      "[" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& v) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (end == v.c_str() || *end != '\0' || !(x >= lo && x <= hi))
          return "must be a finite number in " + range + ", got " + v;
        return "";
      },
      "FLOAT in " + range);
}

// --out FILE of every subcommand: an empty name is refused when parsing (it was taken, and
// nothing written). Before any work a command calls CheckOutputFile (io/atomic_file.h).
CLI::Option* AddOutOption(CLI::App* cmd, std::string& out, const std::string& help);
// Called on the whole app after registration: every integer and floating-point option
// takes decimal text only (CLI11 read 0500 as octal 320, 0x100 as 256).
void RequireDecimalNumbers(CLI::App& app);

void RegisterPlant(CLI::App& app);
void RegisterVerify(CLI::App& app);
void RegisterGate(CLI::App& app);
void RegisterSweep(CLI::App& app);
void RegisterExcite(CLI::App& app);
void RegisterIdentify(CLI::App& app);
void RegisterFit(CLI::App& app);
void RegisterReport(CLI::App& app);
void RegisterDesign(CLI::App& app);
void RegisterExport(CLI::App& app);

}  // namespace rcbench::cli
