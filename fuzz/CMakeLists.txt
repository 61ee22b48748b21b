# libFuzzer targets, one per parser (CSV, model.json, design.json, report config, gates
# TOML, results.json, sweep shard CSV, reference text, ETFE CSV, FRF CSV) plus design from random specifications (clang only):
#   cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
#         -DRCBENCH_BUILD_FUZZERS=ON -DRCBENCH_BUILD_TESTS=OFF -DRCBENCH_BUILD_BENCH=OFF
#   cmake --build build-fuzz --target rcbench_fuzzers
#   build-fuzz/bin/fuzz_csv -max_total_time=600 new-units/ fuzz/corpus/csv
# Every library the fuzzers link is instrumented for coverage (fuzzer-no-link) and built
# with ASan + UBSan, so only the fuzz targets (not the tests or the CLI) link in this build.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RCBENCH_BUILD_FUZZERS=ON needs clang: "
                      "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
endif()

set(_rcbench_san -fsanitize=address,undefined -fno-sanitize-recover=undefined
                 -fno-omit-frame-pointer)
foreach(lib rcbench_core rcbench_io rcbench_plant rcbench_variants rcbench_verify
            rcbench_reports)
  if(TARGET ${lib})
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${_rcbench_san})
  endif()
endforeach()

add_custom_target(rcbench_fuzzers)

# rcbench_fuzzer(NAME DEPS libs...): fuzz/NAME_fuzz.cc -> bin/fuzz_NAME, corpus
# fuzz/corpus/NAME. Skipped (with a message) while a library it needs does not exist.
function(rcbench_fuzzer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  foreach(dep ${ARG_DEPS})
    if(dep MATCHES "^rcbench_" AND NOT TARGET ${dep})
      message(STATUS "fuzz_${name}: skipped, ${dep} not built yet")
      return()
    endif()
  endforeach()
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cc)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${_rcbench_san})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${_rcbench_san})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_DEPS})
  add_dependencies(rcbench_fuzzers fuzz_${name})
endfunction()

rcbench_fuzzer(csv DEPS rcbench_io)
rcbench_fuzzer(model_json DEPS rcbench_io)
rcbench_fuzzer(design_json DEPS rcbench_variants)
rcbench_fuzzer(report_config DEPS rcbench_reports)
rcbench_fuzzer(design_spec DEPS rcbench_variants rcbench_plant)
rcbench_fuzzer(gates_toml DEPS rcbench_verify)
rcbench_fuzzer(sweep_csv DEPS rcbench_verify)
rcbench_fuzzer(reference DEPS rcbench_verify)
rcbench_fuzzer(results_json DEPS rcbench_verify)
rcbench_fuzzer(etfe_csv DEPS rcbench_plant)
rcbench_fuzzer(frf_csv DEPS rcbench_plant)

# Seed generator for fuzz/corpus/design_json (not a fuzzer; run by hand, see its header).
if(TARGET rcbench_variants)
  add_executable(rcbench_make_design_seeds ${CMAKE_CURRENT_SOURCE_DIR}/make_design_seeds.cc)
  target_include_directories(rcbench_make_design_seeds PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(rcbench_make_design_seeds PRIVATE ${_rcbench_san})
  target_link_options(rcbench_make_design_seeds PRIVATE -fsanitize=fuzzer-no-link ${_rcbench_san})
  target_link_libraries(rcbench_make_design_seeds PRIVATE rcbench_variants)
endif()
