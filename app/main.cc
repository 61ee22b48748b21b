// rcbench: repetitive-control benchmark and verification suite (see README.md).
#include <signal.h>

#include <cstdio>
#include <exception>
#include <iostream>

#include "app/commands.h"
#include "io/input_error.h"

int main(int argc, char** argv) {
  CLI::App app{"rcbench: repetitive control of piezo nanopositioners, benchmarked and verified"};
  app.require_subcommand(1);
  rcbench::cli::RegisterPlant(app);
  rcbench::cli::RegisterVerify(app);
  rcbench::cli::RegisterGate(app);
  rcbench::cli::RegisterSweep(app);
  rcbench::cli::RegisterExcite(app);
  rcbench::cli::RegisterIdentify(app);
  rcbench::cli::RegisterFit(app);
  rcbench::cli::RegisterReport(app);
  rcbench::cli::RegisterDesign(app);
  rcbench::cli::RegisterExport(app);
  rcbench::cli::RequireDecimalNumbers(app);
  // Past a file-size limit (ulimit -f) a write fails with EFBIG instead of killing the
  // process, so the atomic writer removes its temporary and reports the failure.
  ::signal(SIGXFSZ, SIG_IGN);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const rcbench::InputError& e) {
    std::cerr << "rcbench: error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "rcbench: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rcbench: failed: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
