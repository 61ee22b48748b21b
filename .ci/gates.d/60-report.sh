#!/usr/bin/env bash
# Report gate: the main job on the built-in defaults (the binary the README's commands
# build) writes every output, and its results.json passes the committed gates.
# Determinism (two runs, same seed) is checked by 50-determinism.sh.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/bin/rcbench
[ -x "$bin" ] || { echo "report: $bin missing (run scripts/bootstrap)"; exit 1; }
out=build-ci-report
rm -rf "$out"
mkdir -p "$out"
start=$(date +%s)
"$bin" report --quiet --out "$out/report"
end=$(date +%s)
for f in index.html summary.md results.json bench.json; do
  test -s "$out/report/$f" || { echo "report: $f missing or empty"; exit 1; }
done
"$bin" gate --results "$out/report/results.json" --gates verify/gates.toml
echo "report: default run $((end - start)) s"
