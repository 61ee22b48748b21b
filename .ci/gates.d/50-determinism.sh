#!/usr/bin/env bash
# Gate: two full `rcbench report` runs with the same seed write byte-identical
# results.json (timings live in bench.json, which is not compared). Uses the README
# build (build/bin/rcbench, made by scripts/bootstrap before the gates run).
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/bin/rcbench
[ -x "$bin" ] || { echo "determinism: $bin missing (run scripts/bootstrap)"; exit 1; }
out=build-ci-determinism
rm -rf "$out"
mkdir -p "$out"
start=$(date +%s)
for run in a b; do
  "$bin" report --seed 7 --quiet --out "$out/$run" >"$out/$run.log" 2>&1 ||
    { echo "determinism: report run $run failed"; tail -20 "$out/$run.log"; exit 1; }
done
if cmp -s "$out/a/results.json" "$out/b/results.json"; then
  echo "determinism: results.json identical ($(wc -c <"$out/a/results.json") bytes," \
    "$(( $(date +%s) - start )) s for two runs)"
else
  echo "determinism: results.json differs between two runs with --seed 7:"
  diff <(tr ',' '\n' <"$out/a/results.json") <(tr ',' '\n' <"$out/b/results.json") | head -20
  exit 1
fi
