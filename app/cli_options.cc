// Option rules shared by every subcommand (app/commands.h).
#include <regex>
#include <string>

#include "app/commands.h"

namespace rcbench::cli {
namespace {

// CLI11 converts integers with base 0 (--period-samples 0500 read 320, 0x100 256) and
// floats with strtold (0x64 read 100, also inf and nan): numbers are decimal text only.
CLI::Validator DecimalInteger() {
  static const std::regex re("[+-]?(0|[1-9][0-9]*)");
  return CLI::Validator(
      [](std::string& v) -> std::string {
        if (std::regex_match(v, re)) return "";
        return "must be a decimal integer (no leading zero, hex or octal), got '" + v + "'";
      },
      "");
}

CLI::Validator DecimalNumber() {
  static const std::regex re("[+-]?([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][+-]?[0-9]+)?");
  return CLI::Validator(
      [](std::string& v) -> std::string {
        if (std::regex_match(v, re)) return "";
        return "must be a decimal number such as 12, 0.5 or 1e-3 (no hex, inf or nan), got '" + v +
               "'";
      },
      "");
}

}  // namespace

CLI::Option* AddOutOption(CLI::App* cmd, std::string& out, const std::string& help) {
  return cmd->add_option("--out", out, help)
      ->check(CLI::Validator(
          [](std::string& v) -> std::string { return v.empty() ? "must name a file, got ''" : ""; },
          ""));
}

void RequireDecimalNumbers(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    const std::string type = opt->get_type_name();
    const std::string base = type.substr(0, type.find(':'));
    if (base == "INT" || base == "UINT")
      opt->check(DecimalInteger());
    else if (base == "FLOAT")
      opt->check(DecimalNumber());
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    RequireDecimalNumbers(*sub);
}

}  // namespace rcbench::cli
