# rcbench_library(NAME DEPS ...): one library per folder.
#   Sources: every *.cc in the folder except *_test.cc (tests) and *_fuzz.cc (fuzzers).
#   Tests:   every *_test.cc, linked into one Catch2 binary NAME_tests, registered with CTest.
# Headers are included as "folder/file.h" from the repository root.
function(rcbench_library name)
  cmake_parse_arguments(ARG "" "" "DEPS;TEST_DEPS" ${ARGN})
  file(GLOB _all CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
  file(GLOB _fuzz CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cc)
  set(_srcs ${_all})
  if(_tests)
    list(REMOVE_ITEM _srcs ${_tests})
  endif()
  if(_fuzz)
    list(REMOVE_ITEM _srcs ${_fuzz})
  endif()
  add_library(${name} STATIC ${_srcs})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  if(RCBENCH_BUILD_TESTS AND _tests)
    add_executable(${name}_tests ${_tests} ${PROJECT_SOURCE_DIR}/testing/alloc_counter.cc)
    target_link_libraries(${name}_tests PRIVATE ${name} ${ARG_TEST_DEPS} rcbench_catch_main)
    target_compile_definitions(${name}_tests PRIVATE RCBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    if(RCBENCH_TEST_COMPILE_FLAGS)
      separate_arguments(_test_flags UNIX_COMMAND "${RCBENCH_TEST_COMPILE_FLAGS}")
      target_compile_options(${name}_tests PRIVATE ${_test_flags})
    endif()
    # -w NoTests: a ctest entry whose name matches no test case fails instead of passing
    # empty (a ';' in a test name once split six tests into twelve entries that ran
    # nothing). Catch2 v2 takes one -w only.
    catch_discover_tests(${name}_tests TEST_PREFIX "${name}:" EXTRA_ARGS -w NoTests
      PROPERTIES ENVIRONMENT "RCBENCH_BUILD_DIR=${CMAKE_BINARY_DIR}")
  endif()
endfunction()
