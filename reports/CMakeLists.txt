# The comparison report (rcbench report): pipeline stages, figures (gnuplot), HTML/markdown.
rcbench_library(rcbench_reports DEPS rcbench_core rcbench_io rcbench_plant rcbench_variants
  rcbench_verify tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
