# The comparison report (rcbench report): pipeline, figures (gnuplot), HTML/markdown.
# Optional libraries are linked when their folders exist in this build; the sources test
# for them with RCBENCH_HAVE_VARIANTS / RCBENCH_HAVE_VERIFY.
set(_deps rcbench_core rcbench_io rcbench_plant tomlplusplus::tomlplusplus
  nlohmann_json::nlohmann_json)
set(_defs "")
if(TARGET rcbench_variants)
  list(APPEND _deps rcbench_variants)
  list(APPEND _defs RCBENCH_HAVE_VARIANTS=1)
endif()
if(TARGET rcbench_verify)
  list(APPEND _deps rcbench_verify)
  list(APPEND _defs RCBENCH_HAVE_VERIFY=1)
endif()
rcbench_library(rcbench_reports DEPS ${_deps})
target_compile_definitions(rcbench_reports PUBLIC ${_defs})
