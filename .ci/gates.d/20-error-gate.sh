#!/usr/bin/env bash
# Error gate: computes the built-in results set (every variant on both presets: stability,
# tracking metrics, the papers' claims) and checks it against the committed verify/gates.toml.
# Exits non-zero on any violated bound or missing result.
set -euo pipefail
cd "$(dirname "$0")/../.."
b=build-ci-verify
cmake -S . -B "$b" -DCMAKE_BUILD_TYPE=Release -DRCBENCH_BUILD_TESTS=OFF -DRCBENCH_BUILD_BENCH=OFF >/dev/null
cmake --build "$b" -j"$(nproc 2>/dev/null || echo 2)" --target rcbench
"$b/bin/rcbench" verify --all --out "$b/results.json" >"$b/verify-all.log"
"$b/bin/rcbench" gate --results "$b/results.json" --gates verify/gates.toml
