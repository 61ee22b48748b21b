# Google Benchmark binaries: every bench/<name>_bench.cc becomes build/bin/rcbench_<name>.
# bench_util.cc is shared by all of them, with testing/alloc_counter.cc (the operator-new
# counter the tests use) for allocs_per_step. liquid-dsp is a benchmark-only dependency
# (Debian ships no pkg-config file for it), used as an anchor when found.
find_path(LIQUID_INCLUDE_DIR liquid/liquid.h)
find_library(LIQUID_LIBRARY NAMES libliquid.a liquid)

set(_bench_libs rcbench_core rcbench_io rcbench_plant)
foreach(_opt rcbench_variants rcbench_verify)
  if(TARGET ${_opt})
    list(APPEND _bench_libs ${_opt})
  endif()
endforeach()

add_library(rcbench_bench_util STATIC ${CMAKE_CURRENT_SOURCE_DIR}/bench_util.cc
  ${PROJECT_SOURCE_DIR}/testing/alloc_counter.cc)
target_link_libraries(rcbench_bench_util PUBLIC rcbench_core benchmark::benchmark)

# The harness's own tests (bench_util_test.cc: what MeasureStepLatency sets aside).
if(RCBENCH_BUILD_TESTS)
  add_executable(rcbench_bench_tests ${CMAKE_CURRENT_SOURCE_DIR}/bench_util_test.cc)
  target_link_libraries(rcbench_bench_tests PRIVATE rcbench_bench_util rcbench_catch_main)
  catch_discover_tests(rcbench_bench_tests TEST_PREFIX "rcbench_bench:" EXTRA_ARGS -w NoTests)
endif()

file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(_src ${_benches})
  get_filename_component(_name ${_src} NAME_WE)
  string(REGEX REPLACE "_bench$" "" _name ${_name})
  # A library already named rcbench_<name> (e.g. rcbench_verify) gets rcbench_<name>_bench.
  set(_target rcbench_${_name})
  if(TARGET ${_target})
    set(_target rcbench_${_name}_bench)
  endif()
  set(_name ${_target})
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE rcbench_bench_util ${_bench_libs}
    benchmark::benchmark_main)
  if(LIQUID_INCLUDE_DIR AND LIQUID_LIBRARY)
    target_include_directories(${_name} PRIVATE ${LIQUID_INCLUDE_DIR})
    target_link_libraries(${_name} PRIVATE ${LIQUID_LIBRARY} m)
    target_compile_definitions(${_name} PRIVATE RCBENCH_HAVE_LIQUID=1)
  endif()
endforeach()

# Deterministic driver for the callgrind gate (.ci/gates.d/30-callgrind.sh): no Google
# Benchmark timing loop, a fixed number of steps per kernel.
add_executable(rcbench_callgrind_driver ${CMAKE_CURRENT_SOURCE_DIR}/callgrind_driver.cc)
target_link_libraries(rcbench_callgrind_driver PRIVATE rcbench_core rcbench_io rcbench_plant
  rcbench_variants)
