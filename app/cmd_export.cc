// rcbench export --design design.json --lang c --out controller.h [--prefix rc]
//                [--precision double|float]
// Writes a dependency-free C99 header for a real-time target (variants/c_export.h):
// the coefficients and <prefix>_init(), <prefix>_step(r, y), <prefix>_reset(), all in
// one scalar type <prefix>_real.
#include <cstdio>
#include <memory>
#include <string>

#include "app/commands.h"
#include "io/atomic_file.h"
#include "variants/c_export.h"
#include "variants/design_file.h"

namespace rcbench::cli {
namespace {

struct ExportOptions {
  std::string design, lang = "c", out, prefix = "rc", precision = "double";
};

}  // namespace

void RegisterExport(CLI::App& app) {
  auto* cmd = app.add_subcommand("export", "Export a design as C99 code for a real-time target");
  auto o = std::make_shared<ExportOptions>();
  cmd->add_option("--design", o->design, "design.json (rcbench design)")->required();
  cmd->add_option("--lang", o->lang, "target language")->check(CLI::IsMember({"c"}));
  AddOutOption(cmd, o->out, "header to write, e.g. controller.h")->required();
  cmd->add_option("--prefix", o->prefix, "C identifier prefix of the generated functions");
  cmd->add_option("--precision", o->precision,
                  "the generated code's scalar: double, or float for a single-precision FPU")
      ->check(CLI::IsMember({"double", "float"}));
  cmd->callback([o] {
    CheckOutputFile("--out", o->out, {{"--design", o->design}});
    const ControllerDesign d = ReadDesignFile(o->design);
    const std::string header =
        ExportC(d, {.prefix = o->prefix,
                    .scalar = o->precision == "float" ? CScalar::kFloat : CScalar::kDouble});
    WriteFileAtomic(o->out, header);
    std::printf("%s (%s): wrote %s (%zu bytes, %s): %s_init(), %s_step(r, y), %s_reset()\n",
                d.variant.c_str(), d.structure.c_str(), o->out.c_str(), header.size(),
                o->precision.c_str(), o->prefix.c_str(), o->prefix.c_str(), o->prefix.c_str());
  });
}

}  // namespace rcbench::cli
