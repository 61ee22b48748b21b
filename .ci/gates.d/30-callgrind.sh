#!/usr/bin/env bash
# Callgrind gate (issue 6): deterministic instructions per step of the kernels, filters and
# every controller, against bench/callgrind_baseline.json; fails above +10 %.
# Own build dir, x86-64-v3 (valgrind 3.19 cannot run AVX-512). Pass --update to rewrite
# the baseline after an intended change.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=build-ci-callgrind
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DRCBENCH_ARCH_FLAGS=-march=x86-64-v3 \
  -DRCBENCH_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j2 --target rcbench_callgrind_driver >/dev/null
python3 bench/callgrind_gate.py --driver "$build/bin/rcbench_callgrind_driver" \
  --baseline bench/callgrind_baseline.json "$@"
