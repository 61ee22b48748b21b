// rcbench gate --results results.json --gates verify/gates.toml
// Prints value, bound and verdict of every gate; exits 1 if any bound is violated (or a
// gated result is missing), 2 on malformed input.
#include <cstdio>
#include <cstdlib>

#include "app/commands.h"
#include "verify/gate.h"

namespace rcbench::cli {

void RegisterGate(CLI::App& app) {
  auto* cmd = app.add_subcommand("gate", "Check a results set against the committed bounds");
  auto results = std::make_shared<std::string>();
  auto gates = std::make_shared<std::string>("verify/gates.toml");
  cmd->add_option("--results", *results, "results.json (rcbench verify --all --out)")->required();
  cmd->add_option("--gates", *gates, "gates.toml")->capture_default_str();
  cmd->callback([results, gates] {
    const GateReport g = EvaluateGates(ReadResults(*results), ReadGates(*gates));
    std::fputs(FormatGateTable(g).c_str(), stdout);
    std::fflush(stdout);
    if (g.violations > 0) std::exit(1);
  });
}

}  // namespace rcbench::cli
