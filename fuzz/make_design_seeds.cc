// Writes the seed corpus of fuzz_design_json: the design.json of every variant's paper
// presets (the files `rcbench design --preset` writes), one per file.
//   build-fuzz/bin/rcbench_make_design_seeds fuzz/corpus/design_json
#include <cstdio>
#include <string>

#include "variants/controller.h"
#include "variants/design_file.h"
#include "variants/presets.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output directory>\n", argv[0]);
    return 2;
  }
  int written = 0;
  for (const std::string& v : rcbench::VariantNames()) {
    for (const std::string& p : rcbench::ControllerPresetNames(v)) {
      try {
        const std::string path = std::string(argv[1]) + "/" + v + "--" + p + ".json";
        rcbench::WriteDesignFile(path, rcbench::DesignFromPreset(v, p));
        std::printf("wrote %s\n", path.c_str());
        ++written;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s / %s: %s\n", v.c_str(), p.c_str(), e.what());
      }
    }
  }
  return written > 0 ? 0 : 1;
}
