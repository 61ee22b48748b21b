#!/usr/bin/env bash
# Gate: the whole test suite built with AddressSanitizer + UndefinedBehaviorSanitizer
# (-DRCBENCH_SANITIZE=ON, gcc) into build-ci-asan must pass clean: leaks are detected,
# the first ASan or UBSan report aborts the test that caused it.
set -euo pipefail
cd "$(dirname "$0")/../.."
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
jobs=$(nproc 2>/dev/null || echo 2)
start=$(date +%s)
# Benchmarks are timing code, not tests; callgrind cannot run under ASan.
# Compile time is most of this gate: line tables only (-g1) still give file:line in every
# report's stack, and the Catch2 test files (a third of the code, the slowest to compile)
# build at -O1, while the library the tests spend their time in stays at -O2.
cmake -S . -B build-ci-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRCBENCH_SANITIZE=ON \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" -DRCBENCH_TEST_COMPILE_FLAGS=-O1 \
  -DRCBENCH_BUILD_TESTS=ON -DRCBENCH_BUILD_BENCH=OFF >/dev/null
if ! cmake --build build-ci-asan -j"$jobs" >build-ci-asan/build.log 2>&1; then
  tail -40 build-ci-asan/build.log
  echo "sanitizers: build failed (build-ci-asan/build.log)"
  exit 1
fi
built=$(date +%s)
# Tests that drive valgrind cannot run on an ASan binary. Four more run in the Release suite
# only, each a sweep over every variant on every stage (21 cases) whose per-case code ASan
# already sees in lighter tests: the cross-stage stability test (dense eigenvalue problems:
# 65 s in Release, 695 s under ASan with 15 cases), the two fault-episode sweeps (NaN and
# Inf dropouts, saturation: 59 s and 64 s in Release; each variant's NaN hold and
# anti-windup are tested under ASan in its own test file and by the design_spec fuzzer),
# and the report's second full run for byte identity (206 s under ASan; the determinism
# gate runs it again in Release).
ctest --test-dir build-ci-asan --output-on-failure -j"$jobs" \
  -E 'valgrind|callgrind|preset is stable on its stage|gives a byte-identical results|faults: saturation episode|faults: a NaN or Inf dropout'
end=$(date +%s)
echo "sanitizers: build $((built - start)) s, ctest $((end - built)) s"
