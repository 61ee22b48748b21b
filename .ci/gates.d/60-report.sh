#!/usr/bin/env bash
# Report gate: the main job on the built-in defaults must finish, produce a complete report
# directory, and its results.json must pass the committed verify/gates.toml; the same seed
# must give a byte-identical results.json.
set -euo pipefail
cd "$(dirname "$0")/../.."
b=build-ci-report
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B "$b" -DCMAKE_BUILD_TYPE=Release -DRCBENCH_BUILD_BENCH=OFF >/dev/null
if ! cmake --build "$b" -j"$jobs" --target rcbench >"$b/build.log" 2>&1; then
  tail -40 "$b/build.log"
  echo "report: build failed ($b/build.log)"
  exit 1
fi
rm -rf "$b/report-a" "$b/report-b"
start=$(date +%s)
"$b/bin/rcbench" report --quiet --out "$b/report-a"
end=$(date +%s)
"$b/bin/rcbench" report --quiet --out "$b/report-b"
for f in index.html summary.md results.json bench.json; do
  test -s "$b/report-a/$f" || { echo "report: $f missing or empty"; exit 1; }
done
cmp "$b/report-a/results.json" "$b/report-b/results.json" ||
  { echo "report: results.json differs between two runs with the same seed"; exit 1; }
"$b/bin/rcbench" gate --results "$b/report-a/results.json" --gates verify/gates.toml
echo "report: default run $((end - start)) s"
