// The frequency-response import's options (plant/frf_file.h) on any subcommand that reads a
// frf.csv: --frf FILE, its column and unit options, and the subcommand's --sample-rate-hz.
//   std::shared_ptr<FrfCliOptions> frf = AddFrfOptions(cmd);
//   if (frf->Given()) g = ReadFrfFile(frf->path, FrfReadOptionsOf(*frf));
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "plant/frf_file.h"

namespace rcbench::cli {

struct FrfCliOptions {
  std::string path;  // --frf; empty = not given
  FrfReadOptions read;
  std::string freq_unit, mag_unit, phase_unit;  // as typed ("" = from the header)
  CLI::Option* rate = nullptr;                  // the subcommand's --sample-rate-hz
  double own_rate_hz = 0.0;                     // its value if added by AddFrfOptions
  std::vector<CLI::Option*> sub_options;        // the options that need --frf
  bool Given() const { return !path.empty(); }
};

// Adds --frf and the --frf-* options (names from plant/frf_file.h) to cmd. The sample rate is
// the subcommand's --sample-rate-hz: the one it has, else one added here (call this after the
// subcommand's own options).
std::shared_ptr<FrfCliOptions> AddFrfOptions(CLI::App* cmd);

// The reader's options from the parsed command line: units as enums, the sample period from
// --sample-rate-hz if given. Throws std::invalid_argument if a --frf-* option (or the
// --sample-rate-hz AddFrfOptions added) is given without --frf.
FrfReadOptions FrfReadOptionsOf(const FrfCliOptions& o);

}  // namespace rcbench::cli
