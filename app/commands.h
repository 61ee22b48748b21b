// Subcommand registry for the rcbench CLI. Each cmd_*.cc defines one Register*()
// function that adds its CLI11 subcommand and callback; main.cc calls them all.
// A callback throws InputError (exit 2) for bad input; anything else is exit 1.
#pragma once

#include <CLI/CLI.hpp>

namespace rcbench::cli {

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
