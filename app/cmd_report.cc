// rcbench report: the main job. Until reports/ lands, prints the presets.
#include "app/commands.h"

namespace rcbench::cli {

void PrintPresets();

void RegisterReport(CLI::App& app) {
  auto* cmd = app.add_subcommand("report", "Run the whole comparison and write the report");
  cmd->callback([] { PrintPresets(); });
}

}  // namespace rcbench::cli
