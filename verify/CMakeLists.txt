# rcbench_verify: stability checks, closed-loop simulation, metrics, sweeps, claims, gates.
set(_verify_deps rcbench_core rcbench_io rcbench_plant tomlplusplus::tomlplusplus
    nlohmann_json::nlohmann_json Threads::Threads)
if(TARGET rcbench_variants)
  list(APPEND _verify_deps rcbench_variants)
endif()
rcbench_library(rcbench_verify DEPS ${_verify_deps})
