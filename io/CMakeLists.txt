rcbench_library(rcbench_io DEPS rcbench_core nlohmann_json::nlohmann_json)
