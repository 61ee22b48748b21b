# The controllers: design functions, parameter structs, run-time objects (docs/variants.md).
rcbench_library(rcbench_variants DEPS rcbench_core rcbench_io rcbench_plant
  nlohmann_json::nlohmann_json)
