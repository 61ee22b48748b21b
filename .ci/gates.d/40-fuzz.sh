#!/usr/bin/env bash
# Gate: a short, seeded libFuzzer run of every target in fuzz/ (clang, ASan + UBSan) from
# its committed corpus fuzz/corpus/<target>. Any crash, sanitizer report, leak, timeout
# or broken invariant fails the gate, whether the committed corpus (seeds and regression
# reproducers) or the seeded exploration from it triggers it. New inputs go to
# build-ci-fuzz/new/<target> and reproducers to build-ci-fuzz/artifacts/, never into the
# committed corpus. FUZZ_SECONDS (default 20) sets the time per target; the seed is fixed
# (-seed=1), so a rerun on the same machine explores the same inputs first.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${FUZZ_SECONDS:-20}
jobs=$(nproc 2>/dev/null || echo 2)
start=$(date +%s)
mkdir -p build-ci-fuzz
cmake -S . -B build-ci-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DRCBENCH_BUILD_FUZZERS=ON -DRCBENCH_BUILD_TESTS=OFF \
  -DRCBENCH_BUILD_BENCH=OFF >build-ci-fuzz/configure.log 2>&1 ||
  { cat build-ci-fuzz/configure.log; exit 1; }
if ! cmake --build build-ci-fuzz -j"$jobs" --target rcbench_fuzzers >build-ci-fuzz/build.log 2>&1; then
  tail -40 build-ci-fuzz/build.log
  echo "fuzz: build failed (build-ci-fuzz/build.log)"
  exit 1
fi
built=$(date +%s)
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
total_execs=0
for corpus in fuzz/corpus/*/; do
  name=$(basename "$corpus")
  bin=build-ci-fuzz/bin/fuzz_$name
  if [ ! -x "$bin" ]; then
    # A corpus without its target is a failure: a gate that fuzzes nothing must not pass.
    echo "fuzz: $name: FAILED, target not built ($(grep "fuzz_$name: skipped" build-ci-fuzz/configure.log || echo 'see configure.log'))"
    status=1
    continue
  fi
  rm -rf "build-ci-fuzz/new/$name"
  mkdir -p "build-ci-fuzz/new/$name" build-ci-fuzz/artifacts
  log=build-ci-fuzz/$name.log
  # RSS limit 6 GiB: under ASan the allocator caches freed chunks (design_spec builds
  # designs up to N = 1e6, live heap < 25 MB yet RSS passed 2 GiB); a single allocation
  # above 2 GiB is still an error (-malloc_limit_mb), and LeakSanitizer reports leaks.
  if "$bin" -seed=1 -max_total_time="$seconds" -timeout=10 -rss_limit_mb=6144 -malloc_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="build-ci-fuzz/artifacts/$name-" \
    "build-ci-fuzz/new/$name" "$corpus" >"$log" 2>&1; then
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 || true)
    total_execs=$((total_execs + execs))
    echo "fuzz: $name: ok, $execs executions in ${seconds} s, $cov, corpus $(ls "$corpus" | wc -l) seeds"
  elif ! "$bin" -runs=0 "$corpus" >"$log.replay" 2>&1; then
    # The committed corpus (seeds and every regression reproducer) must pass: that part gates.
    status=1
    echo "fuzz: $name: FAILED on the committed corpus"
    tail -30 "$log.replay"
  else
    # A new finding of the exploration gates too: every target ran clean for 3+ minutes
    # with several seeds, so a finding within the first FUZZ_SECONDS of seed 1 is most
    # likely a bug the change under test brought in. Fix it, then add the minimised input
    # (-minimize_crash=1) as fuzz/corpus/<target>/regress-<name>.
    status=1
    echo "fuzz: $name: FAILED, NEW FINDING in exploration (corpus replay passes;" \
      "reproducer in build-ci-fuzz/artifacts/)"
    grep -E "ERROR|invariant|runtime error|SUMMARY|Test unit written" "$log" | head -20
    tail -30 "$log"
  fi
done
for bin in build-ci-fuzz/bin/fuzz_*; do
  [ -d "fuzz/corpus/$(basename "$bin" | sed 's/^fuzz_//')" ] ||
    { echo "fuzz: $bin has no committed corpus"; status=1; }
done
echo "fuzz: build $((built - start)) s, runs $(( $(date +%s) - built )) s, $total_execs executions"
exit $status
