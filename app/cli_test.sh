#!/usr/bin/env bash
# End-to-end checks of the rcbench CLI on bad input (issue 8): each case runs the real
# binary on a malformed file or flag and asserts exit code 2, a message naming the file
# and the line/field, and that the output file was not created (or, if it existed, was
# left intact and no temporary file remains).
#   bash app/cli_test.sh build/bin/rcbench .      (CTest: rcbench_cli:end-to-end)
# A case whose subcommand or flag does not exist yet is reported as SKIP, never as a pass;
# RCBENCH_CLI_STRICT=1 turns skips into failures.
set -u
if [ $# -ne 2 ]; then
  echo "usage: $0 <rcbench binary> <source dir>" >&2
  exit 2
fi
if [ ! -x "$1" ]; then
  echo "cli_test: $1 is not an executable rcbench binary" >&2
  exit 1
fi
RCBENCH=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
BUILD=$(cd "$(dirname "$RCBENCH")/.." && pwd)
T="$BUILD/test-scratch/cli"
rm -rf "$T"
mkdir -p "$T/out"

pass=0
fail=0
skip=0
skipped=()
failed=()

# A subcommand exists if `rcbench --help` lists it (CLI11 prints the top-level help for
# `rcbench <unknown> --help`, so that exit code proves nothing).
has_command() { "$RCBENCH" --help 2>/dev/null | grep -qE "^  $1( |\$)"; }
# has_flags CMD ARGS...: every --flag among ARGS appears in `rcbench CMD --help`.
has_flags() {
  local cmd=$1 help a
  shift
  [ "${check_flags:-1}" = 0 ] && return 0
  help=$("$RCBENCH" "$cmd" --help 2>&1) || return 1
  for a in "$@"; do
    case "$a" in
      --*) grep -q -- "${a%%=*}\b" <<<"$help" || { missing_flag=${a%%=*}; return 1; } ;;
    esac
  done
  return 0
}

# expect_error NAME MODE OUT "PATTERN|PATTERN..." CMD ARGS...
#   MODE absent: OUT must not exist afterwards; MODE keep: OUT is pre-filled and must be
#   byte-identical afterwards. PATTERNs must all appear in stderr (fixed strings).
expect_error() {
  local name=$1 mode=$2 out=$3 patterns=$4 cmd=$5
  shift 5
  if ! has_command "$cmd"; then
    skip=$((skip + 1)); skipped+=("$name (no 'rcbench $cmd')")
    echo "SKIP $name: no 'rcbench $cmd' subcommand yet"
    return
  fi
  missing_flag=""
  if ! has_flags "$cmd" "$@"; then
    skip=$((skip + 1)); skipped+=("$name ('rcbench $cmd' has no $missing_flag)")
    echo "SKIP $name: 'rcbench $cmd' has no $missing_flag"
    return
  fi
  # Temporaries: a file's "<out>.tmp.*" beside it, a report's hidden ".<name>.tmp.*" sibling.
  local hidden_tmp
  hidden_tmp="$(dirname "$out")/.$(basename "$out").tmp.*"
  rm -rf "$out" "$out".tmp.* $hidden_tmp
  if [ "$mode" = keep ]; then printf 'previous result\n' >"$out"; fi
  local rc=0 why=""
  timeout 300 "$RCBENCH" "$cmd" "$@" >"$T/stdout" 2>"$T/stderr" || rc=$?
  [ $rc -eq 2 ] || why="exit code $rc, expected 2"
  local IFS='|' p
  for p in $patterns; do
    [ -z "$why" ] && ! grep -qF -- "$p" "$T/stderr" && why="stderr lacks '$p'"
  done
  unset IFS
  if [ -z "$why" ]; then
    if [ "$mode" = keep ]; then
      [ "$(cat "$out" 2>/dev/null)" = "previous result" ] || why="existing $out was modified"
    elif [ -e "$out" ]; then
      why="$out was created"
    fi
  fi
  if [ -z "$why" ] && { compgen -G "$out.tmp.*" >/dev/null || compgen -G "$hidden_tmp" >/dev/null; }; then
    why="temporary file left behind"
  fi
  if [ -z "$why" ]; then
    pass=$((pass + 1))
    echo "PASS $name: $(head -c 300 "$T/stderr" | tr '\n' ' ')"
  else
    fail=$((fail + 1)); failed+=("$name: $why")
    echo "FAIL $name: $why"
    echo "  command: rcbench $cmd $*"
    sed 's/^/  stderr: /' "$T/stderr" | head -5
  fi
}

# expect_ok NAME OUT CMD ARGS...: a good run that produces an input for later cases.
expect_ok() {
  local name=$1 out=$2 cmd=$3
  shift 3
  if ! has_command "$cmd" || ! has_flags "$cmd" "$@"; then
    echo "SKIP $name (setup): 'rcbench $cmd $*' not available"
    return 1
  fi
  local rc=0
  timeout 300 "$RCBENCH" "$cmd" "$@" >"$T/stdout" 2>"$T/stderr" || rc=$?
  if [ $rc -ne 0 ] || [ ! -s "$out" ]; then
    fail=$((fail + 1)); failed+=("$name: good input failed (exit $rc)")
    echo "FAIL $name: good input failed with exit $rc"
    sed 's/^/  stderr: /' "$T/stderr" | head -5
    return 1
  fi
  pass=$((pass + 1))
  echo "PASS $name"
  return 0
}

# ---------------------------------------------------------------------------------------
# Input files. uy.csv: u = a 4-sample-period square-ish signal, y = a delayed, scaled u;
# N = 8 samples per period, 6 periods.
gen_uy() {  # gen_uy FILE ROWS [BAD_ROW BAD_Y]
  awk -v rows="$2" -v bad_row="${3:-0}" -v bad="${4:-}" 'BEGIN {
    print "# sample_rate_hz = 10000"; print "u,y";
    for (i = 0; i < rows; i++) {
      u = sin(2 * 3.141592653589793 * (i % 8) / 8) + 0.5 * sin(6 * 3.141592653589793 * (i % 8) / 8);
      y = 0.8 * sin(2 * 3.141592653589793 * ((i + 7) % 8) / 8);
      if (i + 1 == bad_row) printf "%.17g,%s\n", u, bad; else printf "%.17g,%.17g\n", u, y;
    } }' >"$1"
}
gen_uy "$T/uy.csv" 48
gen_uy "$T/uy_nan.csv" 48 5 nan     # data row 5 = line 7 (2 metadata/header lines)
gen_uy "$T/uy_inf.csv" 48 9 -inf    # line 11
gen_uy "$T/uy_partial.csv" 44       # 5.5 periods of 8
printf '# sample_rate_hz = 10000\nu,y\n' >"$T/uy_header_only.csv"
: >"$T/uy_empty.csv"
{ printf 'u,y\n'; for i in 1 2 3; do printf '%d,%d\n' $i $i; done; printf '4\n'; } >"$T/uy_cols.csv"
# (with a rate: the reader checks the rate before identify looks for excited bins)
{ printf '# sample_rate_hz = 10000\nu,y\n'; for i in $(seq 48); do printf '0,%d\n' $((i % 5)); done; } >"$T/uy_silent.csv"
{ printf 'u,x\n'; for i in $(seq 16); do printf '%d,0\n' $i; done; } >"$T/uy_wrongname.csv"
printf '{\n  "sample_period_s": 1e-4,\n  "num": [0.1, 0.2,\n  "den": [1, -0.5]\n}\n' >"$T/model_syntax.json"
printf '{"sample_period_s": 1e-4, "num": [0.1, "x"], "den": [1, -0.5], "delay": 1}\n' >"$T/model_field.json"
printf '{"sample_period_s": 1e-4, "num": [0.1], "den": [1, -0.5], "delay": 18446744073709551615}\n' >"$T/model_delay.json"
# A model with 3 samples of dead time and one zero outside the unit circle: d + s = 4.
printf '{"sample_period_s": 1e-4, "num": [0.1, 0.25], "den": [1, -0.9], "delay": 3}\n' >"$T/model_d3s1.json"
# Unstable model: a pole at z = 1.2.
printf '{"sample_period_s": 1e-4, "num": [0.1], "den": [1, -1.2], "delay": 1}\n' >"$T/model_unstable.json"
printf '{"sample_period_s": 1e-4,\n "num": [0.1, 0.25], "den": [1, -0.9],\n "delay": 1,\n "delay": 5}\n' \
  >"$T/model_dup.json"
printf '{"sample_period_s": 1e-4, "num": [0.1], "den": [1, -0.9], "delay": 1, "dealy": 3}\n' \
  >"$T/model_typo.json"
printf '{"sample_period_s": 1e-4, "num": [0.1], "den": [1, -0.9]}\n' >"$T/model_nodelay.json"
printf 'freq_hz,re,im,var\n' >"$T/etfe_empty.csv"
printf 'freq_hz,re,im,var\n100,1,0,0\n200,nan,0,0\n' >"$T/etfe_nan.csv"
printf 'seed = 1\nno_such_key = 3\n' >"$T/config_key.toml"
printf 'seed = 1\n[identification]\nperiods = 0\n' >"$T/config_range.toml"
printf 'seed = 1\n[identification]\nperiods = "eight"\n' >"$T/config_type.toml"
printf 'seed = [1,\n' >"$T/config_syntax.toml"
printf '{"results": [' >"$T/results_syntax.json"

echo "== command-line flags"
# Unknown subcommands never "exist", so this one is checked directly.
rc=0; "$RCBENCH" frobnicate >/dev/null 2>"$T/stderr" || rc=$?
if [ $rc -eq 2 ] && grep -q "subcommand\|frobnicate" "$T/stderr"; then
  pass=$((pass + 1)); echo "PASS unknown subcommand: exit 2: $(head -1 "$T/stderr")"
else
  fail=$((fail + 1)); failed+=("unknown subcommand: exit $rc"); echo "FAIL unknown subcommand: exit $rc"
fi
expect_error "plant: unknown preset" absent "$T/out/model.json" "--preset|no-such-stage" \
  plant --preset no-such-stage --out "$T/out/model.json"
check_flags=0 expect_error "plant: unknown flag" absent "$T/out/model.json" "--bogus" \
  plant --bogus 1 --out "$T/out/model.json"
expect_error "plant: --out into a missing directory" absent "$T/missing/model.json" \
  "$T/missing/model.json" plant --out "$T/missing/model.json"
expect_error "identify: period not an integer" absent "$T/out/etfe.csv" "--period-samples|2.5" \
  identify --data "$T/uy.csv" --period-samples 2.5 --out "$T/out/etfe.csv"
expect_error "identify: negative period" absent "$T/out/etfe.csv" "period" \
  identify --data "$T/uy.csv" --period-samples -8 --out "$T/out/etfe.csv"
expect_error "excite: zero periods" absent "$T/out/u.csv" "period" \
  excite --signal multisine --period-samples 250 --periods 0 --out "$T/out/u.csv"
expect_error "excite: too many samples" absent "$T/out/u.csv" "allowed at most" \
  excite --signal multisine --period-samples 100000 --periods 100000 --out "$T/out/u.csv"
expect_error "excite: amplitude above 1 kV" absent "$T/out/u.csv" "--amplitude-v|1e308" \
  excite --signal binary --period-samples 250 --periods 2 --amplitude-v 1e308 --out "$T/out/u.csv"
expect_error "excite: NaN sample rate" absent "$T/out/u.csv" "--sample-rate-hz|nan" \
  excite --signal binary --period-samples 250 --periods 2 --sample-rate-hz nan --out "$T/out/u.csv"
gen_uy "$T/uy_huge.csv" 48 6 1e200   # line 8: finite, but its square overflows the ETFE
expect_error "identify: a sample above 1e12" absent "$T/out/etfe.csv" "uy_huge.csv:8|'y'" \
  identify --data "$T/uy_huge.csv" --period-samples 8 --out "$T/out/etfe.csv"
# A 25 kHz record: the ETFE states the rate as written, not 1 / (1 / 25000) = 24999.999999999996.
sed 's/^# sample_rate_hz = 10000$/# sample_rate_hz = 25000/' "$T/uy.csv" >"$T/uy_25k.csv"
if expect_ok "identify: a 25 kHz record" "$T/etfe_25k.csv" identify --data "$T/uy_25k.csv" \
  --period-samples 8 --out "$T/etfe_25k.csv"; then
  grep -qx '# sample_rate_hz = 25000' "$T/etfe_25k.csv" || {
    fail=$((fail + 1)); failed+=("identify: 25 kHz not written as 25000"); echo "FAIL identify 25 kHz"
    grep sample_rate "$T/etfe_25k.csv"; }
fi
# plant --experiment: the excitation through the stage, then identify reads the result.
if expect_ok "excite for plant --experiment" "$T/u_exp.csv" excite --signal binary \
  --period-samples 250 --periods 4 --out "$T/u_exp.csv" &&
  expect_ok "plant --experiment with noise" "$T/uy_exp.csv" plant --preset paper-fir-inversion \
    --experiment "$T/u_exp.csv" --noise-std-um 0.005 --seed 3 --uy "$T/uy_exp.csv"; then
  [ "$(grep -vc '^#' "$T/uy_exp.csv")" -eq 1001 ] && grep -qx 'u,y' "$T/uy_exp.csv" || {
    fail=$((fail + 1)); failed+=("plant --experiment: not 1000 rows of u,y"); echo "FAIL experiment rows"; }
  expect_ok "identify the simulated experiment" "$T/etfe_exp.csv" identify --data "$T/uy_exp.csv" \
    --period-samples 250 --out "$T/etfe_exp.csv"
fi
sed 's/^# sample_rate_hz = 10000$/# sample_rate_hz = 5000/' "$T/u_exp.csv" >"$T/u_exp_5k.csv"
expect_error "plant --experiment: excitation at another rate" absent "$T/out/uy.csv" \
  "u_exp_5k.csv:|sample_rate_hz|10000" \
  plant --preset paper-fir-inversion --experiment "$T/u_exp_5k.csv" --uy "$T/out/uy.csv"
head -n -3 "$T/u_exp.csv" >"$T/u_exp_part.csv"
expect_error "plant --experiment: not whole periods" absent "$T/out/uy.csv" \
  "u_exp_part.csv|whole number" \
  plant --preset paper-fir-inversion --experiment "$T/u_exp_part.csv" --uy "$T/out/uy.csv"
expect_error "plant --experiment: without --uy" absent "$T/out/uy.csv" "--uy" \
  plant --preset paper-fir-inversion --experiment "$T/u_exp.csv"
expect_error "identify: zero sample rate" absent "$T/out/etfe.csv" "--sample-rate-hz|got 0" \
  identify --data "$T/uy.csv" --period-samples 8 --sample-rate-hz 0 --out "$T/out/etfe.csv"
expect_error "report: empty --out" absent "$T/out/etfe.csv" "--out|directory" \
  report --out ""
expect_error "excite: unknown signal" absent "$T/out/u.csv" "--signal|chirp" \
  excite --signal chirp --period-samples 250 --periods 2 --out "$T/out/u.csv"

echo "== CSV data (identify)"
expect_error "identify: NaN sample" keep "$T/out/etfe.csv" "uy_nan.csv:7|'y'|finite" \
  identify --data "$T/uy_nan.csv" --period-samples 8 --out "$T/out/etfe.csv"
expect_error "identify: Inf sample" absent "$T/out/etfe.csv" "uy_inf.csv:11|'y'|finite" \
  identify --data "$T/uy_inf.csv" --period-samples 8 --out "$T/out/etfe.csv"
expect_error "identify: empty file" absent "$T/out/etfe.csv" "uy_empty.csv|empty" \
  identify --data "$T/uy_empty.csv" --period-samples 8 --out "$T/out/etfe.csv"
expect_error "identify: header but no data" keep "$T/out/etfe.csv" "uy_header_only.csv|no data" \
  identify --data "$T/uy_header_only.csv" --period-samples 8 --out "$T/out/etfe.csv"
expect_error "identify: wrong column count" absent "$T/out/etfe.csv" "uy_cols.csv:5|columns" \
  identify --data "$T/uy_cols.csv" --period-samples 8 --out "$T/out/etfe.csv"
expect_error "identify: missing column y" absent "$T/out/etfe.csv" "uy_wrongname.csv|'y'" \
  identify --data "$T/uy_wrongname.csv" --period-samples 8 --out "$T/out/etfe.csv"
expect_error "identify: length not whole periods" keep "$T/out/etfe.csv" "uy_partial.csv|44|8" \
  identify --data "$T/uy_partial.csv" --period-samples 8 --out "$T/out/etfe.csv"
expect_error "identify: no excited bins" absent "$T/out/etfe.csv" "uy_silent.csv|excited" \
  identify --data "$T/uy_silent.csv" --period-samples 8 --out "$T/out/etfe.csv"
expect_error "identify: missing data file" absent "$T/out/etfe.csv" "nonexistent.csv" \
  identify --data "$T/nonexistent.csv" --period-samples 8 --out "$T/out/etfe.csv"

echo "== ETFE and model files (fit, design)"
expect_error "fit: empty ETFE" absent "$T/out/model.json" "etfe_empty.csv|no data" \
  fit --etfe "$T/etfe_empty.csv" --out "$T/out/model.json"
expect_error "fit: NaN in ETFE" keep "$T/out/model.json" "etfe_nan.csv:3|'re'" \
  fit --etfe "$T/etfe_nan.csv" --out "$T/out/model.json"
expect_error "design: malformed model JSON" absent "$T/out/design.json" "model_syntax.json:4" \
  design --variant zpetc-rc --model "$T/model_syntax.json" --period-samples 250 \
  --out "$T/out/design.json"
expect_error "design: non-numeric coefficient" absent "$T/out/design.json" \
  "model_field.json|num[1]" \
  design --variant zpetc-rc --model "$T/model_field.json" --period-samples 250 \
  --out "$T/out/design.json"
expect_error "design: delay out of range (2^64-1)" absent "$T/out/design.json" \
  "model_delay.json|delay" \
  design --variant zpetc-rc --model "$T/model_delay.json" --period-samples 250 \
  --out "$T/out/design.json"
# A design error that comes from the model names the model file (it named neither).
expect_error "design: ZPETC with N <= d + s" keep "$T/out/design.json" \
  "model_d3s1.json|N = 4 must exceed d + s = 3 + 1" \
  design --variant zpetc-rc --model "$T/model_d3s1.json" --period-samples 4 \
  --out "$T/out/design.json"
expect_error "design: ZPETC cut-off above the model's Nyquist" absent "$T/out/design.json" \
  "model_d3s1.json|with --cutoff-hz 6000|h1_cutoff_hz = 6000" \
  design --variant zpetc-rc --model "$T/model_d3s1.json" --cutoff-hz 6000 \
  --out "$T/out/design.json"
# A preset of an inverse variant with options: it said "needs --model", and with --model,
# "give exactly one of --preset, --model, --etfe".
expect_error "design: zpetc-rc --preset with an option" absent "$T/out/design.json" \
  "--preset paper-noncausal-fir takes no design options|--period-samples 400|--model" \
  design --variant zpetc-rc --preset paper-noncausal-fir --period-samples 400 \
  --out "$T/out/design.json"
expect_error "design: fir-inverse-rc --preset with an option" absent "$T/out/design.json" \
  "takes no design options|--cutoff-hz 300|--etfe" \
  design --variant fir-inverse-rc --preset paper-fir-inversion --cutoff-hz 300 \
  --out "$T/out/design.json"
printf '# sample_period_s = 0.0001\n# period_samples = 8\nfreq_hz,re,im\n1250,1,0\n' \
  >"$T/etfe_grid8.csv"
# N is the ETFE's grid M: a --period-samples on another grid is refused naming both.
expect_error "design: ETFE on another grid than --period-samples" absent "$T/out/design.json" \
  "etfe_grid8.csv:2|period_samples|is 8|--period-samples 250" \
  design --variant fir-inverse-rc --etfe "$T/etfe_grid8.csv" --period-samples 250 \
  --out "$T/out/design.json"
# model.json: a key twice (nlohmann kept the last one: this model read as delay 5), a
# misspelt key (ignored), no delay (read as 0, no dead time).
expect_error "design: model key twice" absent "$T/out/design.json" \
  "model_dup.json:4|'delay'|twice|first at line 3" \
  design --variant zpetc-rc --model "$T/model_dup.json" --out "$T/out/design.json"
expect_error "design: unknown model key" absent "$T/out/design.json" \
  "model_typo.json|'dealy'|unknown key" \
  design --variant zpetc-rc --model "$T/model_typo.json" --out "$T/out/design.json"
expect_error "design: model without its delay key" absent "$T/out/design.json" \
  "model_nodelay.json|'delay'|is missing" \
  design --variant zpetc-rc --model "$T/model_nodelay.json" --out "$T/out/design.json"
expect_error "design: model without delay, for the sample period only" absent \
  "$T/out/design.json" "model_nodelay.json|'delay'|is missing" \
  design --variant standard-rc --model "$T/model_nodelay.json" --out "$T/out/design.json"
# A spec that fails at the model's rate names the model (the notch of 509 Hz is above a
# 1 kHz model's Nyquist); it said only "DesignInverseNotch: ...".
printf '{"sample_period_s": 0.001, "num": [0, 1], "den": [1, -0.5], "delay": 1}\n' \
  >"$T/model_1khz.json"
expect_error "design: pid-notch spec above a model's Nyquist" absent "$T/out/design.json" \
  "model_1khz.json|cannot design from this file|notch_freq_hz = 509" \
  design --variant pid-notch --model "$T/model_1khz.json" --out "$T/out/design.json"
expect_error "design: standard-rc spec above a model's Nyquist" keep "$T/out/design.json" \
  "model_1khz.json|cannot design from this file|notch_freq_hz = 509" \
  design --variant standard-rc --model "$T/model_1khz.json" --period-samples 25 \
  --out "$T/out/design.json"
# N without --period-samples is the variant's own stage's, a period in time only at that
# stage's rate: at another rate it is refused, at the same rate the notes say where N is from.
expect_error "design --model at another rate without --period-samples" absent \
  "$T/out/design.json" "model_1khz.json|'sample_period_s'|1000 Hz|default N = 500|--period-samples N" \
  design --variant standard-rc --model "$T/model_1khz.json" --out "$T/out/design.json"

echo "== design specifications (design)"
expect_error "design: unknown variant" absent "$T/out/design.json" "--variant|no-such-rc" \
  design --variant no-such-rc --preset paper-noncausal-fir --out "$T/out/design.json"
expect_error "design: period of 1 sample" absent "$T/out/design.json" "period" \
  design --variant standard-rc --preset paper-noncausal-fir --period-samples 1 \
  --out "$T/out/design.json"
# issue 30 item 6: N = 1e6 was written (64 MB) and verify on it ran past 120 s and 2.3 GB.
expect_error "design: N above what verify finishes" absent "$T/out/design.json" \
  "period_samples = 1e+06|outside [2, 131072]" \
  design --variant noncausal-fir-rc --preset paper-noncausal-fir --period-samples 1000000 \
  --out "$T/out/design.json"

# Design-spec flags vary by variant; the case is run with whichever cut-off flag exists.
cutoff_flag=""
if has_command design; then
  for f in --cutoff-hz --q-cutoff-hz --h1-cutoff-hz; do
    "$RCBENCH" design --help 2>&1 | grep -q -- "$f\b" && { cutoff_flag=$f; break; }
  done
fi
if [ -n "$cutoff_flag" ]; then
  expect_error "design: cut-off at Nyquist" absent "$T/out/design.json" "5000" \
    design --variant noncausal-fir-rc --preset paper-noncausal-fir "$cutoff_flag" 5000 \
    --out "$T/out/design.json"
  expect_error "design: cut-off above Nyquist" keep "$T/out/design.json" "7000" \
    design --variant noncausal-fir-rc --preset paper-noncausal-fir "$cutoff_flag" 7000 \
    --out "$T/out/design.json"
else
  skip=$((skip + 2)); skipped+=("design: cut-off at/above Nyquist (no cut-off flag)")
  echo "SKIP design: cut-off at/above Nyquist: no cut-off flag on 'rcbench design'"
fi
# Overrides start from the chosen preset's specification (paper-fir-inversion: N = 250).
if expect_ok "design: override on paper-fir-inversion" "$T/out/override.json" design \
  --variant standard-rc --preset paper-fir-inversion --cutoff-hz 150 --out "$T/out/override.json"; then
  if ! grep -q '"period_samples": *250' "$T/out/override.json"; then
    pass=$((pass - 1)); fail=$((fail + 1))
    failed+=("design: an override on paper-fir-inversion lost the preset's N = 250")
    echo "FAIL design: an override on paper-fir-inversion lost the preset's N = 250"
  fi
fi
expect_error "design: negative cut-off" absent "$T/out/design.json" "cutoff|-100" \
  design --variant noncausal-fir-rc --preset paper-noncausal-fir --cutoff-hz -100 \
  --out "$T/out/design.json"
# An explicit 0 is refused, not read as "the preset's value".
expect_error "design: zero cut-off" absent "$T/out/design.json" "cutoff|got 0" \
  design --variant noncausal-fir-rc --preset paper-noncausal-fir --cutoff-hz 0 \
  --out "$T/out/design.json"
expect_error "design: zero period" absent "$T/out/design.json" "period-samples|got 0" \
  design --variant standard-rc --preset paper-noncausal-fir --period-samples 0 \
  --out "$T/out/design.json"
expect_error "design: zero FIR length" absent "$T/out/design.json" "fir-taps|got 0" \
  design --variant noncausal-fir-rc --preset paper-noncausal-fir --fir-taps 0 \
  --out "$T/out/design.json"
expect_error "design: infeasible FIR length L > 2N-1" absent "$T/out/design.json" "2001" \
  design --variant noncausal-fir-rc --preset paper-noncausal-fir --fir-taps 2001 \
  --out "$T/out/design.json"
expect_error "design: even FIR length" absent "$T/out/design.json" "fir_taps|odd" \
  design --variant noncausal-fir-rc --preset paper-noncausal-fir --fir-taps 40 \
  --out "$T/out/design.json"
# The leads follow Q's delay within m1 + m2 <= N - 1, so a short N designs; N = 1 cannot.
expect_error "design: standard-rc period of one sample" keep "$T/out/design.json" "period" \
  design --variant standard-rc --preset paper-noncausal-fir --period-samples 1 \
  --out "$T/out/design.json"
expect_ok "design: standard-rc on a short period (leads capped)" "$T/out/short.json" design \
  --variant standard-rc --preset paper-noncausal-fir --period-samples 9 --out "$T/out/short.json"
expect_error "design: unknown window" absent "$T/out/design.json" "window|trapezoid" \
  design --variant noncausal-fir-rc --preset paper-noncausal-fir --window trapezoid \
  --out "$T/out/design.json"

expect_error "design: an option the variant does not use" absent "$T/out/design.json" \
  "--fir-taps|pid-notch|noncausal-fir-rc" \
  design --variant pid-notch --preset paper-noncausal-fir --fir-taps 99 --out "$T/out/design.json"
expect_error "design: --window for standard-rc" absent "$T/out/design.json" "--window|standard-rc" \
  design --variant standard-rc --preset paper-noncausal-fir --window hann --out "$T/out/design.json"

# --memory-order: high-order-rc's m, 2 or 3, recorded as spec.order; no other variant takes it.
expect_error "design: --memory-order for standard-rc" absent "$T/out/design.json" \
  "--memory-order does not apply to standard-rc|high-order-rc" \
  design --variant standard-rc --preset paper-noncausal-fir --memory-order 3 --out "$T/out/design.json"
expect_error "design: --memory-order 4" absent "$T/out/design.json" "--memory-order" \
  design --variant high-order-rc --preset paper-noncausal-fir --memory-order 4 --out "$T/out/design.json"
if expect_ok "design: high-order-rc --memory-order 3" "$T/horc3.json" \
  design --variant high-order-rc --preset paper-noncausal-fir --memory-order 3 --out "$T/horc3.json"; then
  if grep -q '"order": *3' "$T/horc3.json" && "$RCBENCH" verify --design "$T/horc3.json" \
    --plant paper-noncausal-fir >/dev/null 2>&1; then
    pass=$((pass + 1)); echo "PASS design: --memory-order 3 recorded and stable on its stage"
  else
    fail=$((fail + 1)); echo "FAIL design: --memory-order 3 not recorded or not proven stable"
  fi
fi

# --kaiser-beta: the beta of --window kaiser only, [0, 100], recorded in the design.
expect_error "design: --kaiser-beta without --window kaiser" absent "$T/out/design.json" \
  "--kaiser-beta|--window kaiser|got --window hann" \
  design --variant noncausal-fir-rc --preset paper-noncausal-fir --window hann --kaiser-beta 3 \
  --out "$T/out/design.json"
expect_error "design: --kaiser-beta for standard-rc" absent "$T/out/design.json" \
  "--kaiser-beta does not apply to standard-rc" \
  design --variant standard-rc --preset paper-noncausal-fir --kaiser-beta 3 --out "$T/out/design.json"
expect_error "design: --kaiser-beta out of range" keep "$T/out/design.json" \
  "kaiser_beta = 300|[0, 100]" \
  design --variant noncausal-fir-rc --preset paper-noncausal-fir --window kaiser --kaiser-beta 300 \
  --out "$T/out/design.json"
if expect_ok "design: noncausal-fir-rc --window kaiser --kaiser-beta 4" "$T/nc_kaiser4.json" \
  design --variant noncausal-fir-rc --preset paper-noncausal-fir --window kaiser --kaiser-beta 4 \
  --out "$T/nc_kaiser4.json"; then
  if grep -q '"kaiser_beta": *4' "$T/nc_kaiser4.json"; then
    pass=$((pass + 1)); echo "PASS design: --kaiser-beta recorded in the spec"
  else
    fail=$((fail + 1)); failed+=("design: --kaiser-beta not recorded"); echo "FAIL design: --kaiser-beta not recorded"
  fi
fi

echo "== design files (export, verify)"
if expect_ok "design: preset zpetc-rc" "$T/zpetc.json" \
  design --variant zpetc-rc --preset paper-fir-inversion --out "$T/zpetc.json"; then
  sed 's/"variant": *"zpetc-rc"/"variant": "standard-rc"/' "$T/zpetc.json" >"$T/design_other_variant.json"
  sed 's/"period_samples": *[0-9]*/"period_samples": -3/' "$T/zpetc.json" >"$T/design_bad_n.json"
  head -c 200 "$T/zpetc.json" >"$T/design_truncated.json"
  sed 's/"schema_version": *[0-9]*/"schema_version": 2/' "$T/zpetc.json" >"$T/design_newer.json"
  expect_error "export: design file of a newer schema version" absent "$T/out/controller.h" \
    "design_newer.json|schema_version|newer|versions 1 to 1" \
    export --design "$T/design_newer.json" --lang c --out "$T/out/controller.h"
  expect_error "export: design file of another variant" absent "$T/out/controller.h" \
    "design_other_variant.json|variant" \
    export --design "$T/design_other_variant.json" --lang c --out "$T/out/controller.h"
  if expect_ok "export: --precision float" "$T/out/controller_f.h" \
    export --design "$T/zpetc.json" --lang c --precision float --out "$T/out/controller_f.h"; then
    if grep -q "typedef float rc_real;" "$T/out/controller_f.h" &&
      ! grep -q "double" "$T/out/controller_f.h"; then
      pass=$((pass + 1)); echo "PASS export: --precision float has no double in it"
    else
      fail=$((fail + 1)); failed+=("export: --precision float header has double or no typedef")
      echo "FAIL export: --precision float header has double or no typedef"
    fi
  fi
  expect_error "export: --precision half" absent "$T/out/controller_h.h" "--precision|half" \
    export --design "$T/zpetc.json" --lang c --precision half --out "$T/out/controller_h.h"
  expect_error "verify: design file of another variant" absent "$T/out/verify.json" \
    "design_other_variant.json|variant" \
    verify --design "$T/design_other_variant.json" --plant paper-fir-inversion \
    --reference triangle:40Hz:5um --out "$T/out/verify.json"
  expect_error "verify: negative period in design" absent "$T/out/verify.json" \
    "design_bad_n.json|period_samples" \
    verify --design "$T/design_bad_n.json" --plant paper-fir-inversion \
    --reference triangle:40Hz:5um --out "$T/out/verify.json"
  expect_error "verify: truncated design file" keep "$T/out/verify.json" "design_truncated.json" \
    verify --design "$T/design_truncated.json" --plant paper-fir-inversion \
    --reference triangle:40Hz:5um --out "$T/out/verify.json"
  # design.json: a key twice, a period that disagrees with the blocks' memory (H1 H2 = 250).
  awk '!done && /"period_samples"/ { print; done = 1 } 1' "$T/zpetc.json" >"$T/design_dupkey.json"
  expect_error "export: design key twice" absent "$T/out/controller.h" \
    "design_dupkey.json:7|'period_samples'|twice|first at line 6" \
    export --design "$T/design_dupkey.json" --lang c --out "$T/out/controller.h"
  sed 's/"period_samples": *250/"period_samples": 300/' "$T/zpetc.json" >"$T/design_n300.json"
  expect_error "verify: design period disagrees with its blocks" absent "$T/out/verify.json" \
    "design_n300.json|'period_samples'|= 300|memory H1 H2 of 250" \
    verify --design "$T/design_n300.json" --plant paper-fir-inversion \
    --reference triangle:40Hz:5um --out "$T/out/verify.json"
  expect_error "verify: reference period not whole samples" absent "$T/out/verify.json" \
    "33Hz" \
    verify --design "$T/zpetc.json" --plant paper-fir-inversion \
    --reference triangle:33Hz:5um --out "$T/out/verify.json"
  expect_error "verify: malformed reference" absent "$T/out/verify.json" "reference" \
    verify --design "$T/zpetc.json" --plant paper-fir-inversion \
    --reference wobble:40Hz --out "$T/out/verify.json"
  # verify_bad_plant NAME MODEL PATTERNS: verify refuses the plant model file MODEL.
  verify_bad_plant() {
    expect_error "$1" absent "$T/out/verify.json" "$3" \
      verify --design "$T/zpetc.json" --plant "$2" --reference triangle:40Hz:5um \
      --out "$T/out/verify.json"
  }
  # A plant den above the degree whose poles verify seeks (202 coefficients).
  printf '{"sample_period_s": 1e-4, "num": [0.1], "den": [1%s], "delay": 1}\n' \
    "$(printf ', 0%.0s' $(seq 201))" >"$T/model_long_den.json"
  verify_bad_plant "verify: plant model den above degree 200" "$T/model_long_den.json" \
    "model_long_den.json|den|202 coefficients"
  verify_bad_plant "verify: plant model without its delay key" "$T/model_nodelay.json" \
    "model_nodelay.json|'delay'|is missing"
  verify_bad_plant "verify: plant model key twice" "$T/model_dup.json" \
    "model_dup.json:4|'delay'|twice"
  # A plant without its sample of delay (feedthrough), and one whose delay puts the
  # closed-loop polynomial beyond the roots verify seeks (2000 samples took 28 s).
  printf '{"sample_period_s": 1e-4, "num": [0.1], "den": [1, -0.5], "delay": 0}\n' \
    >"$T/model_delay0.json"
  verify_bad_plant "verify: plant model without delay" "$T/model_delay0.json" \
    "model_delay0.json|delay|at least one sample"
  printf '{"sample_period_s": 1e-4, "num": [0.1], "den": [1, -0.5], "delay": 2000}\n' \
    >"$T/model_delay2000.json"
  verify_bad_plant "verify: plant model delay beyond 200" "$T/model_delay2000.json" \
    "model_delay2000.json|delay|allowed 1 to 200"
  # References at Nyquist, too long to simulate, too large; a subnormal ADC step.
  expect_error "verify: reference at Nyquist" absent "$T/out/verify.json" "Nyquist" \
    verify --design "$T/zpetc.json" --plant paper-fir-inversion \
    --reference sine:5000Hz:1um --out "$T/out/verify.json"
  expect_error "verify: reference too long to simulate" absent "$T/out/verify.json" \
    "simulated samples" \
    verify --design "$T/zpetc.json" --plant paper-fir-inversion \
    --reference triangle:0.001Hz:1um --periods 5 --out "$T/out/verify.json"
  expect_error "verify: reference amplitude above 1 m" absent "$T/out/verify.json" "amplitude" \
    verify --design "$T/zpetc.json" --plant paper-fir-inversion \
    --reference sine:40Hz:1e308um --out "$T/out/verify.json"
  expect_error "verify: subnormal ADC step" absent "$T/out/verify.json" "adc-lsb-um|1e-09" \
    verify --design "$T/zpetc.json" --plant paper-fir-inversion \
    --reference triangle:40Hz:5um --adc-lsb-um 1e-320 --out "$T/out/verify.json"
  # A model at another sample rate than the design: every check would describe another loop.
  printf '{"sample_period_s": 5e-5, "num": [0.1], "den": [1, -0.5], "delay": 1}\n' \
    >"$T/model_20khz.json"
  verify_bad_plant "verify: plant model at another sample period" "$T/model_20khz.json" \
    "model_20khz.json|sample_period_s|5e-05"
  # ETFE data measured at another rate (metadata), and a descending frequency whose line is
  # counted past the metadata lines (not the row index + 2).
  printf '# sample_rate_hz = 1000\nfreq_hz,re,im\n100,1,0\n200,1,0\n' >"$T/etfe_1khz.csv"
  expect_error "verify: ETFE at another sample rate" absent "$T/out/verify.json" \
    "etfe_1khz.csv:1|sample_rate_hz|1000" \
    verify --design "$T/zpetc.json" --plant "$T/etfe_1khz.csv" --out "$T/out/verify.json"
  printf '# sample_rate_hz = 10000\n# source = test\n# note = x\nfreq_hz,re,im\n100,1,0\n# gap\n300,1,0\n200,1,0\n' \
    >"$T/etfe_descending.csv"
  expect_error "verify: ETFE frequencies not ascending, line counted" absent "$T/out/verify.json" \
    "etfe_descending.csv:8|freq_hz|ascend" \
    verify --design "$T/zpetc.json" --plant "$T/etfe_descending.csv" --out "$T/out/verify.json"
  # An unstable loop is a result, not an input error: it must be reported as such.
  if has_command verify; then
    rc=0
    timeout 300 "$RCBENCH" verify --design "$T/zpetc.json" --plant "$T/model_unstable.json" \
      --reference triangle:40Hz:5um --out "$T/out/verify_unstable.json" >"$T/stdout" 2>"$T/stderr" || rc=$?
    if [ $rc -lt 128 ] && grep -q "NOT stable" "$T/stdout" "$T/stderr"; then
      pass=$((pass + 1)); echo "PASS verify: unstable loop reported NOT stable (exit $rc)"
    else
      fail=$((fail + 1)); failed+=("verify: unstable loop not reported (exit $rc)")
      echo "FAIL verify: unstable loop not reported as NOT stable (exit $rc)"
      sed 's/^/  out: /' "$T/stdout" "$T/stderr" | head -8
    fi
  fi
else
  skip=$((skip + 8)); skipped+=("design-file cases (no 'rcbench design' to make one)")
fi
# standard-rc: a gain that disagrees with its block, a misspelt actuator limit (it was
# ignored: the controller ran unlimited).
if expect_ok "design: preset standard-rc" "$T/standard.json" \
  design --variant standard-rc --preset paper-noncausal-fir --out "$T/standard.json"; then
  awk '!done && /"Ki":/ { sub(/"Ki": *[-+0-9.eE]*/, "\"Ki\": 12345.0"); done = 1 } 1' \
    "$T/standard.json" >"$T/design_ki.json"
  expect_error "export: design gain disagrees with its block" absent "$T/out/controller.h" \
    "design_ki.json|'gains.Ki'|= 12345|block D" \
    export --design "$T/design_ki.json" --lang c --out "$T/out/controller.h"
  sed 's/"gains": {/"gains": {"u_max": 5.0,/' "$T/standard.json" >"$T/design_limit_typo.json"
  expect_error "export: misspelt actuator limit in a design" absent "$T/out/controller.h" \
    "design_limit_typo.json|'gains.u_max'|unknown key|u_max_v" \
    export --design "$T/design_limit_typo.json" --lang c --out "$T/out/controller.h"
fi

echo "== gates and report"
printf '[[gate]]\nname = "x"\nbound = \n' >"$T/gates_syntax.toml"
expect_error "gate: malformed results.json" absent "$T/out/none" "results_syntax.json" \
  gate --results "$T/results_syntax.json" --gates "$SRC/verify/gates.toml"
expect_error "gate: malformed gates.toml" absent "$T/out/none" "gates_syntax.toml:3" \
  gate --results "$T/results_syntax.json" --gates "$T/gates_syntax.toml"
# A variant whose paper's stage is not selected is refused, not left out of every table.
printf 'presets = ["paper-fir-inversion"]\nvariants = ["pid-notch", "zpetc-rc"]\n' >"$T/config_offstage.toml"
expect_error "report: variant off its stage" absent "$T/out/report" \
  "config_offstage.toml:2|variants|pid-notch|paper-noncausal-fir" \
  report --config "$T/config_offstage.toml" --out "$T/out/report"
# A name given twice is refused, not dropped silently.
printf 'variants = ["pid-notch", "standard-rc",\n  "pid-notch"]\n' >"$T/config_dupname.toml"
expect_error "report: a variant named twice" absent "$T/out/report" \
  "config_dupname.toml:2|variants|'pid-notch' twice|first at line 1" \
  report --config "$T/config_dupname.toml" --out "$T/out/report"
# A negative seed is refused; it would wrap to 18446744073709551615.
expect_error "report: negative --seed" absent "$T/out/report" "--seed" \
  report --seed -1 --out "$T/out/report"
expect_error "report: unknown config key" absent "$T/out/report" "config_key.toml:2|no_such_key" \
  report --config "$T/config_key.toml" --out "$T/out/report"
expect_error "report: config value out of range" absent "$T/out/report" \
  "config_range.toml:3|identification.periods" \
  report --config "$T/config_range.toml" --out "$T/out/report"
expect_error "report: config wrong type" absent "$T/out/report" "config_type.toml:3|identification.periods" \
  report --config "$T/config_type.toml" --out "$T/out/report"
expect_error "report: config syntax error" absent "$T/out/report" "config_syntax.toml" \
  report --config "$T/config_syntax.toml" --out "$T/out/report"
expect_error "report --data: NaN sample" absent "$T/out/report" "uy_nan.csv:7|'y'" \
  report --data "$T/uy_nan.csv" --period-samples 8 --sample-rate-hz 10000 --out "$T/out/report"
expect_error "report --data: length not whole periods" absent "$T/out/report" "uy_partial.csv" \
  report --data "$T/uy_partial.csv" --period-samples 8 --sample-rate-hz 10000 \
  --out "$T/out/report"
expect_error "report --data: no excited bins" absent "$T/out/report" "uy_silent.csv|excited" \
  report --data "$T/uy_silent.csv" --period-samples 8 --sample-rate-hz 10000 \
  --out "$T/out/report"
expect_error "report --data: a rate that disagrees with the data's" absent "$T/out/report" \
  "uy.csv:1|sample_rate_hz|20000" \
  report --data "$T/uy.csv" --period-samples 8 --sample-rate-hz 20000 --out "$T/out/report"
expect_error "report --data: a bad --reference" absent "$T/out/report" "--reference|sine:1Hz:1xm" \
  report --data "$T/uy.csv" --period-samples 8 --reference sine:1Hz:1xm --out "$T/out/report"
expect_error "report: --period-samples without a plant" absent "$T/out/report" \
  "--period-samples|--data" report --period-samples 8 --out "$T/out/report"
expect_error "report --data: sample rate 0" absent "$T/out/report" "sample" \
  report --data "$T/uy.csv" --period-samples 8 --sample-rate-hz 0 --out "$T/out/report"

echo "== good path: a pid-notch-only report, written twice into the same directory"
# Only pid-notch: the memory-pole figure has nothing to show (its empty panel must not stop
# gnuplot). The second run replaces the first report (RENAME_EXCHANGE), marker and all.
printf 'variants = ["pid-notch"]\npresets = ["paper-noncausal-fir"]\nverification = false\n[identification]\nperiods = 2\n[tracking]\nperiods = 8\n[sweep]\nenabled = false\n[bench]\nenabled = false\n[figures]\npng = false\n' \
  >"$T/config_pid_only.toml"
rm -rf "$T/out/report_pid"
for run in 1 2; do
  expect_ok "report: pid-notch only, run $run" "$T/out/report_pid/results.json" \
    report --config "$T/config_pid_only.toml" --out "$T/out/report_pid" --quiet || true
done
if [ ! -e "$T/out/report_pid/.rcbench-report" ] || compgen -G "$T/out/.report_pid.tmp.*" >/dev/null; then
  fail=$((fail + 1)); failed+=("report: marker missing or temporary left"); echo "FAIL report marker/temporary"
fi

echo "== good path: plant writes a readable model, atomically"
if expect_ok "plant --out" "$T/out/model.json" plant --preset paper-fir-inversion \
  --out "$T/out/model.json"; then
  if compgen -G "$T/out/model.json.tmp.*" >/dev/null; then
    fail=$((fail + 1)); failed+=("plant --out: temporary file left"); echo "FAIL temporary left"
  fi
fi

echo "== sweep and gate: limits, merge metadata, flag combinations (sweep-gate)"
# --threads 100000 is refused: thread creation failing mid-pool would abort (SIGABRT).
expect_error "sweep: --threads above the cap" absent "$T/out/sweep_threads.csv" \
  "--threads|256" \
  sweep --periods 5 --variant pid-notch --threads 100000 --out "$T/out/sweep_threads.csv"
# Shards carry their run on line 1 (periods, shard, points, variants, axes); --merge used
# to join shards of different runs and to read 3.5 as 3, nan as the diverged -1, and so on.
sweep_shard() {  # sweep_shard NAME OUT ARGS...
  local name=$1 out=$2
  shift 2
  expect_ok "sweep shard $name" "$out" sweep --periods 5 "$@" --out "$out"
}
sweep_shard 0/2 "$T/sw0.csv" --variant pid-notch --shard 0/2
sweep_shard 1/2 "$T/sw1.csv" --variant pid-notch --shard 1/2
sweep_shard "standard-rc 1/2" "$T/sw_src1.csv" --variant standard-rc --shard 1/2
expect_ok "sweep shard 1/2, 6 periods" "$T/sw_p6.csv" sweep --periods 6 --variant pid-notch \
  --shard 1/2 --out "$T/sw_p6.csv"
if expect_ok "sweep --merge of 0/2 and 1/2" "$T/out/sw_merged.csv" sweep --merge "$T/sw0.csv" \
  "$T/sw1.csv" --expect 180 --out "$T/out/sw_merged.csv"; then
  grep -q "wrote .*(180 points)" "$T/stdout" || {
    fail=$((fail + 1)); failed+=("sweep --merge: not 180 points"); echo "FAIL merge count"; }
fi
expect_error "sweep --merge: other variant" absent "$T/out/sw_m.csv" "sw_src1.csv:1|variants" \
  sweep --merge "$T/sw0.csv" "$T/sw_src1.csv" --out "$T/out/sw_m.csv"
expect_error "sweep --merge: other --periods" absent "$T/out/sw_m.csv" "sw_p6.csv:1|periods" \
  sweep --merge "$T/sw0.csv" "$T/sw_p6.csv" --out "$T/out/sw_m.csv"
expect_error "sweep --merge: a shard missing" absent "$T/out/sw_m.csv" "shard 1/2 is missing" \
  sweep --merge "$T/sw0.csv" --out "$T/out/sw_m.csv"
expect_error "sweep --merge: --expect -1" absent "$T/out/sw_m.csv" "--expect" \
  sweep --merge "$T/sw0.csv" "$T/sw1.csv" --expect -1 --out "$T/out/sw_m.csv"
expect_error "sweep --merge: --expect not the recorded total" absent "$T/out/sw_m.csv" \
  "--expect 900|180" sweep --merge "$T/sw0.csv" "$T/sw1.csv" --expect 900 --out "$T/out/sw_m.csv"
# sw_bad NAME FIELD VALUE: sw0.csv with FIELD (1-based column) of line 3 (point 0) set.
sw_bad() { awk -F, -v OFS=, -v c="$2" -v v="$3" 'NR == 3 { $c = v } 1' "$T/sw0.csv" >"$T/$1"; }
sw_bad sw_frac.csv 1 3.5
sw_bad sw_neg.csv 1 -4
sw_bad sw_huge.csv 1 99999999999
sw_bad sw_stable.csv 8 2
sw_bad sw_scale.csv 3 inf
sw_bad sw_nan.csv 10 nan
sw_bad sw_negerr.csv 10 -0.5
sw_bad sw_variant.csv 2 no-such-rc
for c in "sw_frac.csv index 3.5" "sw_neg.csv index -4" "sw_huge.csv index 99999999999" \
  "sw_stable.csv stable 2" "sw_scale.csv freq_scale inf" "sw_nan.csv e_rms_pct nan" \
  "sw_negerr.csv e_rms_pct -0.5" "sw_variant.csv variant no-such-rc"; do
  set -- $c
  expect_error "sweep --merge: $2 = $3" absent "$T/out/sw_m.csv" "$1:3|'$2'" \
    sweep --merge "$T/$1" "$T/sw1.csv" --out "$T/out/sw_m.csv"
done
sed '2s/,stable,/,stabel,/' "$T/sw0.csv" >"$T/sw_header.csv"
expect_error "sweep --merge: renamed header column" absent "$T/out/sw_m.csv" "sw_header.csv:2|header" \
  sweep --merge "$T/sw_header.csv" "$T/sw1.csv" --out "$T/out/sw_m.csv"
sed '1s/variants=pid-notch/variants=pid-notch;no-such-rc/' "$T/sw0.csv" >"$T/sw_unknown.csv"
expect_error "sweep --merge: unknown variant in the metadata" absent "$T/out/sw_m.csv" \
  "sw_unknown.csv:1|no-such-rc" \
  sweep --merge "$T/sw_unknown.csv" "$T/sw1.csv" --out "$T/out/sw_m.csv"
tail -n +2 "$T/sw0.csv" >"$T/sw_nometa.csv"
expect_error "sweep --merge: no metadata line" absent "$T/out/sw_m.csv" "sw_nometa.csv:1|metadata" \
  sweep --merge "$T/sw_nometa.csv" "$T/sw1.csv" --out "$T/out/sw_m.csv"
# --mismatch --periods 5 stopped in ComputeMetrics (a half-sample mismatch holds 4 complete
# periods); options a mode ignored were accepted silently; --variant x twice ran x twice;
# " 0/2" was accepted but "0/2 " refused.
expect_error "sweep --mismatch: --periods 5" absent "$T/out/sw_mm.csv" "--periods 5|--mismatch|6" \
  sweep --mismatch --variant pid-notch --periods 5 --out "$T/out/sw_mm.csv"
if expect_ok "sweep --mismatch: --periods 6" "$T/out/sw_mm6.csv" \
  sweep --mismatch --variant pid-notch --periods 6 --out "$T/out/sw_mm6.csv"; then
  # Its CSV kept 6 decimals (std::to_string): noncausal-fir-rc's 6.2e-5 % read 0.000062.
  # Now every e_rms reads back exactly: at least 12 significant digits in each of 7 rows.
  short=$(awk -F, 'NR > 1 { d = $3; gsub(/[-.]|e.*$/, "", d); sub(/^0+/, "", d);
                           if (length(d) < 12) n++ } END { print n + 0, NR - 1 }' "$T/out/sw_mm6.csv")
  if [ "$short" = "0 7" ]; then
    pass=$((pass + 1)); echo "PASS sweep --mismatch: CSV values at full precision"
  else
    fail=$((fail + 1)); failed+=("sweep --mismatch: short values / rows: $short")
    echo "FAIL sweep --mismatch: short values / rows: $short"; head -3 "$T/out/sw_mm6.csv"
  fi
fi
expect_error "sweep --mismatch with --shard" absent "$T/out/sw_mm.csv" "--mismatch|--shard" \
  sweep --mismatch --variant pid-notch --shard 0/2 --out "$T/out/sw_mm.csv"
expect_error "sweep --merge with --shard" absent "$T/out/sw_m.csv" "--merge|--shard" \
  sweep --merge "$T/sw0.csv" "$T/sw1.csv" --shard 0/2 --out "$T/out/sw_m.csv"
expect_error "sweep --merge with --variant" absent "$T/out/sw_m.csv" "--merge|--variant" \
  sweep --merge "$T/sw0.csv" "$T/sw1.csv" --variant pid-notch --out "$T/out/sw_m.csv"
expect_error "sweep --expect without --merge" absent "$T/out/sw_m.csv" "--expect|--merge" \
  sweep --variant pid-notch --periods 5 --expect 180 --out "$T/out/sw_m.csv"
expect_error "sweep: a variant twice" absent "$T/out/sw_m.csv" "pid-notch|twice" \
  sweep --periods 5 --variant pid-notch --variant pid-notch --out "$T/out/sw_m.csv"
for sh in " 0/2" "0/2 " "+0/2" "0/ 2"; do
  expect_error "sweep: --shard '$sh'" absent "$T/out/sw_m.csv" "shard '$sh'|i/n" \
    sweep --periods 5 --variant pid-notch --shard "$sh" --out "$T/out/sw_m.csv"
done
# gates.toml bounds: an integer above 2^53 read as 0, inf made a gate that cannot fail, nan
# gave exit 1 (FAIL) instead of an input error, and a repeated id was accepted.
printf '{"schema": "rcbench-results/1", "results": [{"id": "x", "value": 1}]}\n' >"$T/gate_results.json"
gate_file() { printf '[[gate]]\nid = "x"\nreason = "r"\n%s\n' "$2" >"$T/$1"; }
gate_file gates_big.toml "max = 9007199254740993"
gate_file gates_inf.toml "max = inf"
gate_file gates_nan.toml "min = nan"
gate_file gates_maxnan.toml "max = nan"
gate_file gates_dup.toml 'max = 2
[[gate]]
id = "x"
min = 0
reason = "r"'
for c in "gates_big.toml:4 2^53" "gates_inf.toml:4 finite" "gates_nan.toml:4 finite" \
  "gates_maxnan.toml:4 finite" "gates_dup.toml:6 duplicate"; do
  set -- $c
  expect_error "gate: ${1%%:*} ($2)" absent "$T/out/gate_none" "$1|$2" \
    gate --results "$T/gate_results.json" --gates "$T/${1%%:*}"
done

echo "== outputs: --out against the inputs, unwritable targets, empty --out (fix-cli-outputs)"
note_pass() { pass=$((pass + 1)); echo "PASS $1"; }
note_fail() {
  fail=$((fail + 1)); failed+=("$1"); echo "FAIL $1"
  sed 's/^/  stderr: /' "$T/stderr" | head -5
}
# stderr_has "PATTERN|PATTERN...": every fixed string is in stderr.
stderr_has() {
  local IFS='|' p
  for p in $1; do grep -qF -- "$p" "$T/stderr" || return 1; done
  return 0
}
# expect_input_kept NAME SRC FILE "PATTERNS" CMD ARGS...: FILE, a copy of SRC, is an input
# and the --out (or inside it) of one run; exit 2 with PATTERNS, FILE byte-identical to SRC.
expect_input_kept() {
  local name=$1 src=$2 file=$3 patterns=$4
  shift 4
  rm -f "$file".tmp.*
  cp "$src" "$file"
  local rc=0
  timeout 300 "$RCBENCH" "$@" >"$T/stdout" 2>"$T/stderr" || rc=$?
  if [ $rc -ne 2 ]; then
    note_fail "$name: exit code $rc, expected 2"
  elif ! stderr_has "$patterns"; then
    note_fail "$name: stderr lacks '$patterns'"
  elif ! cmp -s "$src" "$file"; then
    note_fail "$name: the input $file was modified"
  elif compgen -G "$file.tmp.*" >/dev/null; then
    note_fail "$name: temporary file left behind"
  else
    note_pass "$name: $(head -c 200 "$T/stderr" | tr '\n' ' ')"
  fi
}
# no_work NAME: the last run printed nothing on stdout (it stopped before any computation).
no_work() {
  if [ -s "$T/stdout" ]; then
    fail=$((fail + 1)); failed+=("$1: output checked only after the work"); echo "FAIL $1: stdout:"
    head -3 "$T/stdout" | sed 's/^/  /'
  else
    note_pass "$1: refused before any work"
  fi
}
S="$T/same"
mkdir -p "$S"
expect_ok "identify: an ETFE to fit" "$T/etfe_good.csv" \
  identify --data "$T/uy.csv" --period-samples 8 --out "$T/etfe_good.csv"
expect_ok "plant: a model file" "$T/model_good.json" \
  plant --preset paper-fir-inversion --out "$T/model_good.json"
if expect_ok "design --model at the own stage's rate: N from the stage" "$T/out/design_n.json" \
  design --variant zpetc-rc --model "$T/model_good.json" --out "$T/out/design_n.json"; then
  if grep -qF "N = 250: the period of zpetc-rc's own stage" "$T/stdout" &&
    grep -qF "N = 250: the period of zpetc-rc's own stage" "$T/out/design_n.json"; then
    note_pass "design --model: the note says N is the own stage's"
  else
    note_fail "design --model: no note on where N = 250 came from"
  fi
fi
printf 'r_um\n0\n1\n0\n-1\n' >"$T/ref4.csv"
expect_input_kept "identify: --out is --data" "$T/uy.csv" "$S/uy.csv" \
  "--out $S/uy.csv names the same file as --data ($S/uy.csv)" \
  identify --data "$S/uy.csv" --period-samples 8 --out "$S/uy.csv"
# The same file by another name: compared by identity, not by string.
expect_input_kept "identify: --out is --data as ./" "$T/uy.csv" "$S/uy.csv" \
  "names the same file as --data ($S/uy.csv)" \
  identify --data "$S/uy.csv" --period-samples 8 --out "$S/./uy.csv"
ln -sf uy.csv "$S/uy_link.csv"
expect_input_kept "identify: --out is a link to --data" "$T/uy.csv" "$S/uy.csv" \
  "names the same file as --data" \
  identify --data "$S/uy.csv" --period-samples 8 --out "$S/uy_link.csv"
expect_input_kept "fit: --out is --etfe" "$T/etfe_good.csv" "$S/e.csv" \
  "names the same file as --etfe ($S/e.csv)" fit --etfe "$S/e.csv" --out "$S/e.csv"
expect_input_kept "design: --out is --model" "$T/model_good.json" "$S/m.json" \
  "names the same file as --model ($S/m.json)" \
  design --variant zpetc-rc --model "$S/m.json" --out "$S/m.json"
expect_input_kept "design: --out is --etfe" "$T/etfe_good.csv" "$S/e.csv" \
  "names the same file as --etfe ($S/e.csv)" \
  design --variant fir-inverse-rc --etfe "$S/e.csv" --out "$S/e.csv"
expect_input_kept "export: --out is --design" "$T/zpetc.json" "$S/d.json" \
  "names the same file as --design ($S/d.json)" \
  export --design "$S/d.json" --out "$S/d.json"
expect_input_kept "verify: --out is --design" "$T/zpetc.json" "$S/d.json" \
  "names the same file as --design ($S/d.json)" \
  verify --design "$S/d.json" --plant paper-fir-inversion --out "$S/d.json"
expect_input_kept "verify: --out is --plant" "$T/model_good.json" "$S/m.json" \
  "names the same file as --plant ($S/m.json)" \
  verify --design "$T/zpetc.json" --plant "$S/m.json" --out "$S/m.json"
expect_input_kept "verify: --out is a csv reference" "$T/ref4.csv" "$S/r.csv" \
  "names the same file as --reference ($S/r.csv)" \
  verify --design "$T/zpetc.json" --plant paper-fir-inversion --reference "csv:$S/r.csv" \
  --out "$S/r.csv"
expect_input_kept "sweep --merge: --out is a shard" "$T/sw1.csv" "$S/sw1.csv" \
  "names the same file as --merge ($S/sw1.csv)" \
  sweep --merge "$T/sw0.csv" "$S/sw1.csv" --out "$S/sw1.csv"
# A report replaces its --out directory as a whole: an input inside it would be removed.
if [ -e "$T/out/report_pid/.rcbench-report" ]; then
  expect_input_kept "report: --config inside --out" "$T/config_pid_only.toml" \
    "$T/out/report_pid/config.toml" "--out $T/out/report_pid contains --config" \
    report --config "$T/out/report_pid/config.toml" --out "$T/out/report_pid" --quiet
  expect_input_kept "report: --data inside --out" "$T/uy.csv" "$T/out/report_pid/uy.csv" \
    "contains --data ($T/out/report_pid/uy.csv)" \
    report --data "$T/out/report_pid/uy.csv" --period-samples 8 --sample-rate-hz 10000 \
    --out "$T/out/report_pid"
  rm -f "$T/out/report_pid/config.toml" "$T/out/report_pid/uy.csv"
else
  note_fail "report: no previous report directory for the --out/input cases"
fi

# An unwritable target is a usage error naming it (it exited 1, naming the temporary).
expect_error "plant: --out in a directory that refuses files" absent "/sys/m.json" \
  "cannot write --out /sys/m.json: directory /sys is not writable" \
  plant --preset paper-fir-inversion --out /sys/m.json
expect_error "plant: --out below a regular file" absent "$T/uy.csv/m.json" \
  "cannot write --out $T/uy.csv/m.json: $T/uy.csv is not a directory" \
  plant --preset paper-fir-inversion --out "$T/uy.csv/m.json"
# An empty --out was taken, and nothing written, by plant, verify and sweep.
for c in "plant --preset paper-fir-inversion" \
  "verify --design $T/zpetc.json --plant paper-fir-inversion" \
  "verify --all --no-claims" "sweep --variant pid-notch --periods 5 --shard 0/90" \
  "sweep --merge $T/sw0.csv $T/sw1.csv" "excite --signal binary --period-samples 8 --periods 1"; do
  set -- $c
  expect_error "$1: empty --out ($*)" absent "$T/out/none_empty" "--out|must name a file" \
    "$@" --out ""
done
# The target is checked before any work (verify, verify --all and sweep wrote it last).
expect_error "verify: --out into a missing directory" absent "$T/missing/v.json" \
  "cannot write --out $T/missing/v.json" \
  verify --design "$T/zpetc.json" --plant paper-fir-inversion --reference triangle:40Hz:5um \
  --out "$T/missing/v.json"
no_work "verify: --out into a missing directory"
expect_error "verify --all: --out into a missing directory" absent "$T/missing/r.json" \
  "cannot write --out $T/missing/r.json" verify --all --out "$T/missing/r.json"
no_work "verify --all: --out into a missing directory"
expect_error "sweep: --out into a missing directory" absent "$T/missing/s.csv" \
  "cannot write --out $T/missing/s.csv" \
  sweep --variant pid-notch --periods 5 --out "$T/missing/s.csv"
no_work "sweep: --out into a missing directory"
expect_error "sweep --mismatch: --out into a missing directory" absent "$T/missing/s.csv" \
  "cannot write --out $T/missing/s.csv" \
  sweep --mismatch --variant pid-notch --periods 6 --out "$T/missing/s.csv"
no_work "sweep --mismatch: --out into a missing directory"

# A file-size limit (ulimit -f) killed the process with SIGXFSZ and left keep.json.tmp.*;
# now the write fails with EFBIG, the temporary is removed and the error names the file.
printf 'previous result\n' >"$T/out/keep.json"
rm -f "$T/out/keep.json".tmp.*
rc=0
(ulimit -f 8 && exec "$RCBENCH" design --variant zpetc-rc --preset paper-noncausal-fir \
  --out "$T/out/keep.json") >"$T/stdout" 2>"$T/stderr" || rc=$?
if [ $rc -eq 0 ] || [ $rc -ge 128 ]; then
  note_fail "design: past ulimit -f: exit $rc (128 + 25 = killed by SIGXFSZ)"
elif ! stderr_has "$T/out/keep.json|write failed|File too large"; then
  note_fail "design: past ulimit -f: stderr does not name the file and the failure"
elif [ "$(cat "$T/out/keep.json")" != "previous result" ]; then
  note_fail "design: past ulimit -f: keep.json was modified"
elif compgen -G "$T/out/keep.json.tmp.*" >/dev/null; then
  note_fail "design: past ulimit -f: temporary file left behind"
else
  note_pass "design: past ulimit -f: exit $rc, $(head -c 200 "$T/stderr")"
fi

echo "== numbers are decimal (CLI11 read 0500 as octal 320 and 0x100 as 256)"
expect_error "design: --period-samples 0500" absent "$T/out/x.json" "--period-samples|0500" \
  design --variant standard-rc --preset paper-noncausal-fir --period-samples 0500 \
  --out "$T/out/x.json"
expect_error "design: --period-samples 0x100" absent "$T/out/x.json" "--period-samples|0x100" \
  design --variant standard-rc --preset paper-noncausal-fir --period-samples 0x100 \
  --out "$T/out/x.json"
expect_error "design: --cutoff-hz 0x64" absent "$T/out/x.json" "--cutoff-hz|0x64" \
  design --variant standard-rc --preset paper-noncausal-fir --cutoff-hz 0x64 --out "$T/out/x.json"
expect_error "excite: --period-samples 0250" absent "$T/out/u.csv" "--period-samples|0250" \
  excite --signal binary --period-samples 0250 --periods 2 --out "$T/out/u.csv"
expect_error "verify: a hex reference frequency" absent "$T/out/v.json" "0x14Hz|decimal" \
  verify --design "$T/zpetc.json" --plant paper-fir-inversion --reference sine:0x14Hz:1um \
  --out "$T/out/v.json"
# Every INT / UINT / FLOAT option of every subcommand, found from its --help.
numeric=0
for cmd in $("$RCBENCH" --help | awk '/^Subcommands:/ { s = 1; next } s && /^  [a-z]/ { print $1 }'); do
  for flag in $("$RCBENCH" "$cmd" --help | awk '$1 ~ /^--/ && $2 ~ /^(U?INT|FLOAT)/ { print $1 }'); do
    for v in 0x10 010; do
      [ "$v" = 010 ] && ! "$RCBENCH" "$cmd" --help | grep -qE -- "^ *$flag +U?INT" && continue
      rc=0
      "$RCBENCH" "$cmd" "$flag" "$v" >"$T/stdout" 2>"$T/stderr" || rc=$?
      if [ $rc -eq 2 ] && stderr_has "$flag|decimal|$v"; then
        numeric=$((numeric + 1))
      else
        note_fail "$cmd $flag $v: exit $rc, not refused as not decimal"
      fi
    done
  done
done
if [ $numeric -ge 30 ]; then
  note_pass "every numeric option refuses 0x10 (and integers 010): $numeric cases"
else
  note_fail "only $numeric numeric option cases found in the --help texts"
fi

echo "== verify: options it would ignore, reference periods"
# A feedback design on data: its two values are information, not a failed check.
if expect_ok "design: pid-notch preset" "$T/pid.json" \
  design --variant pid-notch --preset paper-noncausal-fir --out "$T/pid.json" &&
  expect_ok "verify: pid-notch on an ETFE" "$T/out/v_pid.json" \
    verify --design "$T/pid.json" --plant "$T/etfe_good.csv" --out "$T/out/v_pid.json"; then
  if grep -qE "loop-on-data .* info" "$T/stdout" && grep -qE "sensitivity-on-data .* info" "$T/stdout" &&
    ! grep -q FAIL "$T/stdout" && grep -q '"informational": true' "$T/out/v_pid.json"; then
    note_pass "verify: a feedback design on data reports loop gain and sensitivity as info"
  else
    note_fail "verify: feedback design on data not reported as info"
  fi
fi
# A preset design carries its stage's actuator range into design.json and the export.
if [ -s "$T/pid.json" ] && expect_ok "export: pid-notch preset" "$T/out/pid.h" \
  export --design "$T/pid.json" --lang c --out "$T/out/pid.h"; then
  if grep -qE '"u_min_v": -10(\.0)?,?$' "$T/pid.json" && grep -qE '"u_max_v": 10(\.0)?,?$' "$T/pid.json" &&
    grep -qE 'guard\.u_min = -10(\.0)?;' "$T/out/pid.h" && grep -qE 'guard\.u_max = 10(\.0)?;' "$T/out/pid.h"; then
    note_pass "design --preset: the stage's +-10 V in design.json and the exported C"
  else
    note_fail "design --preset: the stage's actuator range missing from design.json or the C"
  fi
fi
for c in "--reference triangle:40Hz:5um" "--eigen" "--noise-um 0.1" "--adc-lsb-um 0.01" \
  "--periods 10"; do
  expect_error "verify: ETFE plant with $c" absent "$T/out/v.json" \
    "${c%% *} does not apply to an ETFE plant" \
    verify --design "$T/zpetc.json" --plant "$T/etfe_good.csv" $c --out "$T/out/v.json"
done
expect_error "verify: ETFE plant, --reference" absent "$T/out/v.json" \
  "--reference does not apply to an ETFE plant: there is no plant to simulate" \
  verify --design "$T/zpetc.json" --plant "$T/etfe_good.csv" --reference sine:40Hz:1um \
  --out "$T/out/v.json"
expect_error "verify: --no-claims without --all" absent "$T/out/v.json" \
  "--no-claims does not apply without --all" \
  verify --design "$T/zpetc.json" --plant paper-fir-inversion --no-claims --out "$T/out/v.json"
for c in "--design $T/zpetc.json" "--plant paper-fir-inversion" "--reference triangle:40Hz:5um" \
  "--noise-um 0.1" "--adc-lsb-um 0.01"; do
  expect_error "verify --all with ${c%% *}" absent "$T/out/r.json" \
    "${c%% *} does not apply to --all" verify --all $c --out "$T/out/r.json"
done
for c in "--noise-um 0.1" "--adc-lsb-um 0.01" "--periods 10"; do
  expect_error "verify: $c without --reference" absent "$T/out/v.json" \
    "${c%% *} does not apply without --reference" \
    verify --design "$T/zpetc.json" --plant paper-fir-inversion $c --out "$T/out/v.json"
done
# A period that does not divide N is a robustness study: a warning, not a refusal.
rc=0
"$RCBENCH" verify --design "$T/standard.json" --plant paper-noncausal-fir \
  --reference sine:25Hz:1um --reference triangle:20Hz:1um --out "$T/out/v_mis.json" \
  >"$T/stdout" 2>"$T/stderr" || rc=$?
warn="reference period 400 samples does not divide N = 500: the RC memory cannot learn it"
if [ $rc -eq 0 ] && stderr_has "warning|sine:25Hz:1um|$warn" &&
  grep -qF "\"warning\": \"$warn\"" "$T/out/v_mis.json" &&
  [ "$(grep -c '"warning"' "$T/out/v_mis.json")" = 1 ]; then
  note_pass "verify: a period that does not divide N warns on stderr and in the JSON"
else
  note_fail "verify: period mismatch not warned (exit $rc)"
fi
# A 4-sample csv reference ran 60 x 4 = 240 samples, under one memory of N = 500; the run
# now covers --periods memories; a reference of period N keeps --periods periods.
rc=0
"$RCBENCH" verify --design "$T/standard.json" --plant paper-noncausal-fir \
  --reference "csv:$T/ref4.csv" --reference triangle:20Hz:1um --out "$T/out/v_short.json" \
  >"$T/stdout" 2>"$T/stderr" || rc=$?
sims=$(grep -o '"simulated_periods": [0-9]*' "$T/out/v_short.json" 2>/dev/null | awk '{ print $2 }' | tr '\n' ' ')
if [ $rc -eq 0 ] && [ "$sims" = "7500 60 " ] && ! grep -q warning "$T/stderr"; then
  note_pass "verify: a short reference runs --periods RC memories (7500 x 4 = 60 x 500)"
else
  note_fail "verify: simulated periods '$sims' (exit $rc), expected '7500 60 '"
fi

echo "== help and messages"
rc=0
"$RCBENCH" design --variant standard-rc --preset paper-noncausal-fir --out "$T/out/lead.json" \
  >"$T/stdout" 2>"$T/stderr" || rc=$?
if [ $rc -eq 0 ] && grep -q "P1 *z^+8 \* \[1\]" "$T/stdout" && ! grep -q "z^--" "$T/stdout"; then
  note_pass "design: a lead prints as z^+8"
else
  note_fail "design: a lead printed as $(grep -o 'z^-*[0-9+-]*' "$T/stdout" | head -2 | tr '\n' ' ')"
fi
expect_error "report: --sample-rate-hz above 1e9" absent "$T/out/report" \
  "--sample-rate-hz|1e+09|2e9" \
  report --data "$T/uy.csv" --period-samples 8 --sample-rate-hz 2e9 --out "$T/out/report"
if grep -q "report config" "$T/stderr"; then note_fail "report: a flag named as 'report config'"; fi
sed '/^# sample_rate_hz/d' "$T/uy.csv" >"$T/uy_norate.csv"
expect_error "report: --data stating no rate, without --sample-rate-hz" absent "$T/out/report" \
  "uy_norate.csv|sample_rate_hz|--sample-rate-hz" \
  report --data "$T/uy_norate.csv" --period-samples 8 --out "$T/out/report"
if grep -q "report config" "$T/stderr"; then note_fail "report: a flag named as 'report config'"; fi
help_has() {  # help_has CMD FLAG TEXT: the --help line of FLAG shows TEXT
  # The description is on the flag's line or, after a long type, on the next one.
  if "$RCBENCH" "$1" --help | grep -A1 -E -- "^ *$2 " | tr -s ' \n' ' ' | grep -qF -- "$3"; then
    note_pass "$1 --help: $2 says '$3'"
  else
    note_fail "$1 --help: $2 does not say '$3'"
  fi
}
help_has report --sample-rate-hz "[1e-06, 1e+09]"
help_has report --period-samples "[4 - 131072]"
help_has excite --periods "1..100000"
help_has excite --period-samples ">= 4"
help_has identify --period-samples "2..10000000"
help_has design --period-samples "2..131072"
help_has verify --periods "the longer of the reference period and the RC"

echo "== input data: one ETFE reader, metadata against flags, strict results and spec"
# uy250.csv: a seeded random binary period of 250 samples, 6 periods, through
# y[n] = 1.2 y[n-1] - 0.5 y[n-2] + 0.3 u[n-2] (dead time 2); rate and period as metadata.
awk 'BEGIN { srand(1); for (i = 0; i < 250; i++) p[i] = rand() < 0.5 ? -1 : 1;
  print "# sample_rate_hz = 10000"; print "# period_samples = 250"; print "u,y";
  y1 = 0; y2 = 0; u1 = 0; u2 = 0;
  for (n = 0; n < 1500; n++) { u = p[n % 250]; y = 1.2 * y1 - 0.5 * y2 + 0.3 * u2;
    printf "%d,%.17g\n", u, y; y2 = y1; y1 = y; u2 = u1; u1 = u } }' >"$T/uy250.csv"
# identify checked --period-samples against the data's '# period_samples = 250' only by
# the row count, and let --sample-rate-hz override the data's rate.
expect_error "identify: --period-samples against the data's period_samples" absent \
  "$T/out/etfe.csv" "uy250.csv:2|period_samples|250|--period-samples is 125" \
  identify --data "$T/uy250.csv" --period-samples 125 --out "$T/out/etfe.csv"
expect_error "identify: --sample-rate-hz against the data's sample_rate_hz" absent \
  "$T/out/etfe.csv" "uy250.csv:1|sample_rate_hz|10000 Hz|--sample-rate-hz is 20000" \
  identify --data "$T/uy250.csv" --period-samples 250 --sample-rate-hz 20000 --out "$T/out/etfe.csv"
if expect_ok "identify: the 250-sample ETFE" "$T/etfe250.csv" \
  identify --data "$T/uy250.csv" --period-samples 250 --discard 2 --out "$T/etfe250.csv"; then
  # fit: a flag against the file's rate; the delay search wrapped around the 250-bin grid
  # (z^-249 = z^+1: "delay 249, CONVERGENCE" for a plant with delay 2); option errors
  # named the file and FitRational's fields ("etfe.csv: FitRational: need 0 <= min_delay").
  fit_bad() {  # fit_bad NAME PATTERNS ARGS...
    local name=$1 patterns=$2
    shift 2
    expect_error "fit: $name" absent "$T/out/fit.json" "$patterns" \
      fit --etfe "$T/etfe250.csv" "$@" --out "$T/out/fit.json"
  }
  fit_bad "--sample-rate-hz against the ETFE's rate" \
    "etfe250.csv|sample_period_s|(10000 Hz)|--sample-rate-hz 20000" --sample-rate-hz 20000
  fit_bad "--max-delay beyond the ETFE's period" \
    "--max-delay must be in [0, 124]|M = 250|got 300" \
    --num-order 6 --den-order 6 --max-freq-hz 2000 --max-delay 300
  fit_bad "--max-delay beyond half the period" "--max-delay must be in [0, 124]|got 125" \
    --max-delay 125
  fit_bad "negative --max-delay" "--max-delay must be in [0, 124]|got -4" --max-delay -4
  fit_bad "--delay at the period" "--delay must be auto or in [0, 249]|M = 250|got 250" \
    --delay 250
  fit_bad "--max-freq-hz inf" "--max-freq-hz|no hex, inf or nan|got 'inf'" --max-freq-hz inf
  fit_bad "--max-freq-hz above Nyquist" "--max-freq-hz must be 0|5000] Hz|got 6000" \
    --max-freq-hz 6000
  fit_bad "negative --den-order" "--den-order must be in [0, 30], got -5" --den-order -5
  fit_bad "--num-order above 30" "--num-order must be in [0, 30], got 35" --num-order 35
  fit_bad "--max-delay with a given --delay" "--max-delay|--delay 2" --delay 2 --max-delay 5
  fit_bad "orders with too few points in the band" \
    "orders 6/6 need at least 7 points|etfe250.csv has 5 up to --max-freq-hz 200" \
    --num-order 6 --den-order 6 --max-freq-hz 200
  fit_bad "--max-order above 30" "--max-order must be in [1, 30], got 31" --max-order 31
  fit_bad "--max-order with a given --den-order" "--max-order|--den-order 4" \
    --den-order 4 --max-order 6
  # The order search stopped at its cap with BIC still falling and said nothing.
  if expect_ok "fit: the order search up to --max-order 1" "$T/out/fit1.json" \
    fit --etfe "$T/etfe250.csv" --max-order 1 --out "$T/out/fit1.json"; then
    if stderr_has "warning: BIC was still improving|max_order = 1 reached"; then
      note_pass "fit: the order cap's warning on stderr"
    else
      note_fail "fit: no order cap warning on stderr at --max-order 1"
    fi
  fi
fi
# Issue 26's 8-mode data (hdd-pzt at 100.8 kHz, N = 840): fit's BIC search stopped at 8/8
# with BIC still falling and said nothing; with no order flags it must reach order >= 14
# (FitRational's defaults, which the report uses) and stop by its rule, without a warning.
if expect_ok "excite: the 8-mode experiment" "$T/u840.csv" \
  excite --signal binary --period-samples 840 --periods 20 --amplitude-v 0.5 \
  --sample-rate-hz 100800 --out "$T/u840.csv" &&
  expect_ok "plant: the 8-mode experiment" "$T/uy840.csv" \
    plant --preset hdd-pzt --experiment "$T/u840.csv" --uy "$T/uy840.csv" --noise-std-um 1e-3 &&
  expect_ok "identify: the 8-mode ETFE" "$T/etfe840.csv" \
    identify --data "$T/uy840.csv" --period-samples 840 --discard 4 --out "$T/etfe840.csv" &&
  expect_ok "fit: the 8-mode ETFE with no order flags" "$T/out/fit840.json" \
    fit --etfe "$T/etfe840.csv" --out "$T/out/fit840.json"; then
  n840=$(sed -n 's|^fit: orders \([0-9]*\)/\([0-9]*\),.*|\2|p' "$T/stdout")
  if [ "${n840:-0}" -ge 14 ] && grep -qF "stopped after" "$T/stdout" &&
    ! grep -qF "warning" "$T/stderr"; then
    note_pass "fit: the 8-mode ETFE gets order $n840 (>= 14), no cap warning"
  else
    note_fail "fit: the 8-mode ETFE got order '${n840}' (< 14) or a cap warning"
  fi
fi
# ETFEs the readers took with different rigour: verify gave a verdict on points beyond
# Nyquist and below 0 Hz, and on data at another sample period; design --etfe took a bin
# twice with other values, unsorted rows and a frequency that disagrees with its bin.
printf '# sample_rate_hz = 10000\nfreq_hz,re,im\n100,1,0\n15000,1,0\n' >"$T/etfe_15k.csv"
printf '# sample_rate_hz = 10000\nfreq_hz,re,im\n-10,1,0\n100,1,0\n' >"$T/etfe_neg.csv"
printf '# sample_period_s = 0.0002\nfreq_hz,re,im\n100,1,0\n200,1,0\n' >"$T/etfe_2e4.csv"
grid='# sample_period_s = 0.0001\n# period_samples = 250\nfreq_hz,re,im,bin\n'
printf "${grid}40,1,0,1\n40,2,0.5,1\n80,1,0,2\n" >"$T/etfe_dupbin.csv"
printf "${grid}80,1,0,2\n40,1,0,1\n" >"$T/etfe_unsorted.csv"
printf "${grid}40,1,0,1\n90,1,0,2\n" >"$T/etfe_binfreq.csv"
for c in "etfe_dupbin.csv:5|'bin'|twice|first at line 4" "etfe_unsorted.csv:5|freq_hz|ascending" \
  "etfe_binfreq.csv:5|freq_hz|bin 2"; do
  expect_error "design --etfe: ${c%%:*}" absent "$T/out/design.json" "$c" \
    design --variant fir-inverse-rc --etfe "$T/${c%%:*}" --out "$T/out/design.json"
done
if expect_ok "design: preset zpetc-rc (input data)" "$T/in_zpetc.json" \
  design --variant zpetc-rc --preset paper-fir-inversion --out "$T/in_zpetc.json"; then
  for c in "etfe_15k.csv:4|freq_hz|[0, 5000]" "etfe_neg.csv:3|freq_hz|= -10 Hz" \
    "etfe_2e4.csv:1|sample_period_s|0.0002 s|in_zpetc.json) is 0.0001 s"; do
    expect_error "verify --plant ${c%%:*}" absent "$T/out/verify.json" "$c" \
      verify --design "$T/in_zpetc.json" --plant "$T/${c%%:*}" --out "$T/out/verify.json"
  done
  # A csv reference's '# sample_rate_hz = 5000' was ignored for a 10 kHz design.
  awk 'BEGIN { print "# sample_rate_hz = 5000"; print "r_um";
    for (i = 0; i < 250; i++) printf "%.17g\n", sin(2 * 3.141592653589793 * i / 250) }' >"$T/r5k.csv"
  expect_error "verify: csv reference at another sample rate" absent "$T/out/verify.json" \
    "r5k.csv:1|sample_rate_hz|5000 Hz|in_zpetc.json) is 10000 Hz" \
    verify --design "$T/in_zpetc.json" --plant paper-fir-inversion --reference "csv:$T/r5k.csv" \
    --out "$T/out/verify.json"
  # --plant chose the kind by a lower-case extension: "unknown plant preset 'm000.JSON'".
  if expect_ok "plant: a model for --plant" "$T/m000.json" plant --preset paper-fir-inversion \
    --out "$T/m000.json"; then
    cp "$T/m000.json" "$T/M000.JSON"
    cp "$T/m000.json" "$T/m000_model"
    expect_ok "verify --plant M000.JSON (extension in upper case)" "$T/out/verify_upper.json" \
      verify --design "$T/in_zpetc.json" --plant "$T/M000.JSON" --out "$T/out/verify_upper.json"
    expect_ok "verify --plant a model file without extension" "$T/out/verify_noext.json" \
      verify --design "$T/in_zpetc.json" --plant "$T/m000_model" --out "$T/out/verify_noext.json"
  fi
  expect_error "verify --plant: neither a preset nor a file" absent "$T/out/verify.json" \
    "unknown plant preset 'no-such-stage'|presets: paper-fir-inversion|model .json / ETFE .csv file" \
    verify --design "$T/in_zpetc.json" --plant no-such-stage --out "$T/out/verify.json"
fi
# results.json: keys the writer does not write were ignored.
printf '{"results": [{"id": "x", "value": 1, "extra": 3}]}\n' >"$T/results_extra.json"
printf '{"schema": "rcbench-results/1", "results": [{"id": "x", "value": 1}], "junk": 1}\n' \
  >"$T/results_junk.json"
expect_error "gate: unknown key in a results entry" absent "$T/out/gate_none" \
  "results_extra.json|'results[0].extra'|unknown key" \
  gate --results "$T/results_extra.json" --gates "$SRC/verify/gates.toml"
expect_error "gate: unknown top-level results key" absent "$T/out/gate_none" \
  "results_junk.json|'junk'|unknown top-level key" \
  gate --results "$T/results_junk.json" --gates "$SRC/verify/gates.toml"
# design.json spec values no design function could have written (export exited 0).
if expect_ok "design: preset standard-rc (input data)" "$T/in_standard.json" \
  design --variant standard-rc --preset paper-noncausal-fir --out "$T/in_standard.json"; then
  for c in "q_cutoff_hz -5 (0, 5000) Hz" "notch_freq_hz 9000 (0, 5000) Hz" "notch_zeta -1 [0, 1)"; do
    set -- $c
    sed "s/\"$1\": *[-+0-9.eE]*/\"$1\": $2/" "$T/in_standard.json" >"$T/spec_$1.json"
    expect_error "export: spec.$1 = $2" absent "$T/out/controller.h" \
      "spec_$1.json|'spec.$1'|= $2|allowed $3 $4" \
      export --design "$T/spec_$1.json" --lang c --out "$T/out/controller.h"
  done
fi

echo "== issue 30: reference period, export prefix"
if [ -f "$T/zpetc.json" ]; then
  # 1e-300 Hz is 1e304 samples a period, beyond any int64: refused before it is rounded.
  expect_error "verify: a reference period beyond int64" absent "$T/out/v.json" \
    "reference 'sine:1e-300Hz:1um'|allowed at most 20000000 samples" \
    verify --design "$T/zpetc.json" --plant paper-fir-inversion --reference sine:1e-300Hz:1um \
    --out "$T/out/v.json"
  # A number beyond a double: named with its line and field.
  awk 'NR == 1 { print; next } /"sample_period_s"/ && !done { sub(/"sample_period_s": *[-+0-9.eE]*/, "\"sample_period_s\": 1e400"); done = 1 } { print }' \
    "$T/zpetc.json" >"$T/design_1e400.json"
  expect_error "export: 1e400 in design.json names line and field" absent "$T/out/controller.h" \
    "design_1e400.json:|'sample_period_s'|1e400|beyond a double's range" \
    export --design "$T/design_1e400.json" --lang c --out "$T/out/controller.h"
  # 20 MB of '[': refused at its 65th bracket, before any parsing.
  head -c 20000000 /dev/zero | tr '\0' '[' >"$T/design_deep.json"
  expect_error "export: deeply nested JSON" absent "$T/out/controller.h" \
    "design_deep.json:1|nested deeper than 64" \
    export --design "$T/design_deep.json" --lang c --out "$T/out/controller.h"
  rm -f "$T/design_deep.json"
  # "_" would make __real (a GCC keyword): a header that does not compile.
  for prefix in _ _rc rc_ r__c; do
    expect_error "export: reserved --prefix '$prefix'" absent "$T/out/controller.h" \
      "prefix '$prefix'|not ending in '_'" \
      export --design "$T/zpetc.json" --lang c --prefix "$prefix" --out "$T/out/controller.h"
  done
fi

# CR-only line ends (classic Mac OS) would read as one line: named as such.
tr '\n' '\r' <"$T/uy.csv" >"$T/uy_cr.csv"
expect_error "identify: CR-only line ends" absent "$T/out/etfe.csv" "uy_cr.csv:1|CR-only line ends" \
  identify --data "$T/uy_cr.csv" --period-samples 8 --out "$T/out/etfe.csv"

echo "== a user's plant: rate and N from the inputs, sweeps of a design around a model (usersweep)"
gen_uy "$T/uy_one.csv" 8   # one period of 8: its last row is line 10
expect_error "identify: one whole period" absent "$T/out/etfe.csv" \
  "uy_one.csv:10|rows|1 whole periods|fewer than 2" \
  identify --data "$T/uy_one.csv" --period-samples 8 --out "$T/out/etfe.csv"
expect_error "identify: one period left after --discard 5" absent "$T/out/etfe.csv" \
  "uy.csv:50|rows|5 discarded|fewer than 2" \
  identify --data "$T/uy.csv" --period-samples 8 --discard 5 --out "$T/out/etfe.csv"
if expect_ok "excite at 100.8 kHz" "$T/u_hdd.csv" excite --signal binary --period-samples 840 \
  --periods 4 --amplitude-v 0.5 --sample-rate-hz 100800 --out "$T/u_hdd.csv" &&
  expect_ok "plant hdd-pzt --experiment" "$T/uy_hdd.csv" plant --preset hdd-pzt \
    --experiment "$T/u_hdd.csv" --uy "$T/uy_hdd.csv" --noise-std-um 1e-3 &&
  expect_ok "identify at 100.8 kHz" "$T/etfe_hdd.csv" identify --data "$T/uy_hdd.csv" \
    --period-samples 840 --out "$T/etfe_hdd.csv"; then
  # Every variant takes the rate from the ETFE, and a period memory N = M from its grid.
  for v in standard-rc fir-inverse-rc pid-notch; do
    if expect_ok "design --etfe $v: rate and N from the ETFE" "$T/hdd_$v.json" design \
      --variant "$v" --etfe "$T/etfe_hdd.csv" --out "$T/hdd_$v.json"; then
      want_n=840; [ "$v" = pid-notch ] && want_n=0
      grep -qE '"sample_period_s": 9\.920634920634' "$T/hdd_$v.json" &&
        grep -q "\"period_samples\": $want_n" "$T/hdd_$v.json" || {
        fail=$((fail + 1)); failed+=("design --etfe $v: not 100.8 kHz, N = $want_n")
        echo "FAIL design --etfe $v: rate or N"; grep -E 'sample_period_s|period_samples' "$T/hdd_$v.json" | head -3; }
    fi
  done
  expect_error "design --etfe: --period-samples against the ETFE's grid" absent "$T/out/d.json" \
    "etfe_hdd.csv:|period_samples|is 840|--period-samples 500" \
    design --variant fir-inverse-rc --etfe "$T/etfe_hdd.csv" --period-samples 500 --out "$T/out/d.json"
  expect_error "design: pid-notch has no period memory" absent "$T/out/d.json" \
    "--period-samples|pid-notch|no period memory" \
    design --variant pid-notch --etfe "$T/etfe_hdd.csv" --period-samples 840 --out "$T/out/d.json"
  expect_error "design --etfe: high-order-rc needs a model" absent "$T/out/d.json" \
    "etfe_hdd.csv|high-order-rc|--model" \
    design --variant high-order-rc --etfe "$T/etfe_hdd.csv" --out "$T/out/d.json"
fi
if expect_ok "design standard-rc for a model sweep" "$T/sw_std.json" design --variant standard-rc \
  --preset paper-noncausal-fir --out "$T/sw_std.json"; then
  if expect_ok "sweep --design --plant preset, one shard" "$T/sw_model.csv" sweep --design \
    "$T/sw_std.json" --plant paper-noncausal-fir --periods 5 --shard 0/20 --out "$T/sw_model.csv"; then
    [ "$(grep -c '^[0-9]' "$T/sw_model.csv")" -eq 9 ] && grep -q "^standard-rc .*stable" "$T/stdout" || {
      fail=$((fail + 1)); failed+=("sweep --design: not 9 rows of standard-rc"); echo "FAIL sweep --design rows"; }
  fi
  expect_error "sweep --design: a design at another rate than the plant" absent "$T/out/sw.csv" \
    "sw_std.json:|sample_period_s|0.0001|hdd-pzt|9.92" \
    sweep --design "$T/sw_std.json" --plant hdd-pzt --out "$T/out/sw.csv"
  expect_error "sweep --design: one variant twice" absent "$T/out/sw.csv" \
    "sw_std.json:|variant|also the design in" \
    sweep --design "$T/sw_std.json" --design "$T/sw_std.json" --plant paper-noncausal-fir \
    --out "$T/out/sw.csv"
  expect_error "sweep --design without --plant" absent "$T/out/sw.csv" "--plant" \
    sweep --design "$T/sw_std.json" --out "$T/out/sw.csv"
  expect_error "sweep --plant: a missing model file" absent "$T/out/sw.csv" "no_model.json" \
    sweep --design "$T/sw_std.json" --plant "$T/no_model.json" --out "$T/out/sw.csv"
  printf '{"sample_period_s": 1e-4, "num": [0.1, 0.05], "den": [1, -1.8, 0.95], "delay": 0}\n' \
    >"$T/model_feedthrough.json"
  expect_error "sweep --plant: a model with feedthrough" absent "$T/out/sw.csv" \
    "model_feedthrough.json|delay|feedthrough" \
    sweep --design "$T/sw_std.json" --plant "$T/model_feedthrough.json" --out "$T/out/sw.csv"
  printf '{"sample_period_s": 1e-4, "num": [0.1], "den": [1, -0.9], "delay": 1}\n' \
    >"$T/model_no_resonance.json"
  expect_error "sweep --plant: a model without a resonance" absent "$T/out/sw.csv" \
    "model_no_resonance.json|den|no resonance" \
    sweep --design "$T/sw_std.json" --plant "$T/model_no_resonance.json" --out "$T/out/sw.csv"
fi

echo "== issue 26: frequency-response import (--frf)"
if [ -f "$T/etfe_exp.csv" ]; then
  # The simulated ETFE (N = 250, 10 kHz) as an analyzer's export in two conventions: re/im in
  # Hz without a rate, and rad/s, dB and degrees stated in bracketed header units; one
  # coherence throughout (weights 1/|G|, the coherence's variance being |G|^2 x a constant).
  awk -F, '/^#/ || /^freq_hz/ { next } { print $1 "," $2 "," $3 ",0.95" }' "$T/etfe_exp.csv" |
    { printf 'freq_hz,re,im,coherence\n'; cat; } >"$T/frf_reim.csv"
  awk -F, '/^#/ || /^freq_hz/ { next } {
      m = sqrt($2 * $2 + $3 * $3); printf "%.17g,%.17g,%.17g,0.95\n", 2 * 3.141592653589793 * $1,
      20 * log(m) / log(10), atan2($3, $2) * 180 / 3.141592653589793 }' "$T/etfe_exp.csv" |
    { printf '# sample_rate_hz = 10000\nFrequency (rad/s),Magnitude (dB),Phase (deg),Coherence\n'; cat; } \
      >"$T/frf_db.csv"
  if expect_ok "fit --frf re/im in Hz" "$T/frf_m1.json" fit --frf "$T/frf_reim.csv" \
      --sample-rate-hz 10000 --num-order 8 --den-order 8 --out "$T/frf_m1.json" &&
    fit1=$(sed -n 's/^fit: \(orders [^,]*, delay [0-9]*\).*\(fit [0-9.]* %\)$/\1 \2/p' "$T/stdout") &&
    expect_ok "fit --frf dB, degrees, rad/s" "$T/frf_m2.json" fit --frf "$T/frf_db.csv" \
      --num-order 8 --den-order 8 --out "$T/frf_m2.json"; then
    fit2=$(sed -n 's/^fit: \(orders [^,]*, delay [0-9]*\).*\(fit [0-9.]* %\)$/\1 \2/p' "$T/stdout")
    # The same response and coherence: the same fit.
    if [ -n "$fit1" ] && [ "$fit1" = "$fit2" ]; then
      pass=$((pass + 1)); echo "PASS fit --frf: two conventions, the same fit ($fit1)"
    else
      fail=$((fail + 1)); failed+=("fit --frf: '$fit1' against '$fit2'"); echo "FAIL fit --frf conventions"
    fi
  fi
  if expect_ok "design --etfe fir-inverse-rc" "$T/frf_d_etfe.json" design --variant fir-inverse-rc \
      --etfe "$T/etfe_exp.csv" --period-samples 250 --out "$T/frf_d_etfe.json" &&
    expect_ok "design --frf fir-inverse-rc" "$T/frf_d_frf.json" design --variant fir-inverse-rc \
      --frf "$T/frf_reim.csv" --sample-rate-hz 10000 --period-samples 250 \
      --out "$T/frf_d_frf.json"; then
    # The FRF's points are the ETFE's bins and values, digit for digit: the same taps; only the
    # notes differ.
    if diff <(sed '/"notes"/,/\]/d' "$T/frf_d_etfe.json") <(sed '/"notes"/,/\]/d' "$T/frf_d_frf.json") \
        >/dev/null && grep -q 'interpolated 0 of 125 bins' "$T/frf_d_frf.json"; then
      pass=$((pass + 1)); echo "PASS design --frf: the --etfe design's blocks, with the note"
    else
      fail=$((fail + 1)); failed+=("design --frf: blocks differ from --etfe's or no note")
      echo "FAIL design --frf against --etfe"
    fi
  fi
  # Bad input: exit 2, the file, line and field named, nothing written.
  expect_error "fit --frf: no sample rate" absent "$T/out/model.json" \
    "frf_reim.csv:1|'sample_rate_hz'|sample rate unknown|--sample-rate-hz" \
    fit --frf "$T/frf_reim.csv" --out "$T/out/model.json"
  expect_error "fit --frf: rate against the metadata" keep "$T/out/model.json" \
    "frf_db.csv:1|'sample_rate_hz'|--sample-rate-hz 20000" \
    fit --frf "$T/frf_db.csv" --sample-rate-hz 20000 --out "$T/out/model.json"
  sed '2s/Frequency (rad\/s)/Frequency/' "$T/frf_db.csv" >"$T/frf_nounit.csv"
  expect_error "fit --frf: a frequency column without a unit" absent "$T/out/model.json" \
    "frf_nounit.csv:2|'Frequency'|--frf-freq-unit" \
    fit --frf "$T/frf_nounit.csv" --out "$T/out/model.json"
  sed '2s/Phase (deg)/Phase (grad)/' "$T/frf_db.csv" >"$T/frf_grad.csv"
  expect_error "fit --frf: an unknown unit word" absent "$T/out/model.json" \
    "frf_grad.csv:2|'Phase (grad)'|'grad' is not recognised" \
    fit --frf "$T/frf_grad.csv" --out "$T/out/model.json"
  awk 'NR == 7 { $0 = "1000,nan,0,0.95" } { print }' "$T/frf_reim.csv" >"$T/frf_nan.csv"
  expect_error "fit --frf: a non-finite row" absent "$T/out/model.json" "frf_nan.csv:7|'re'|finite" \
    fit --frf "$T/frf_nan.csv" --sample-rate-hz 10000 --out "$T/out/model.json"
  awk 'NR == 5 { $0 = "40,1,0,0.95" } { print }' "$T/frf_reim.csv" >"$T/frf_order.csv"
  expect_error "fit --frf: frequencies not ascending" absent "$T/out/model.json" \
    "frf_order.csv:5|'freq_hz'|strictly ascending" \
    fit --frf "$T/frf_order.csv" --sample-rate-hz 10000 --out "$T/out/model.json"
  expect_error "fit --frf: a point above Nyquist" absent "$T/out/model.json" \
    "frf_reim.csv:102|'freq_hz'|= 4040 Hz|Nyquist" \
    fit --frf "$T/frf_reim.csv" --sample-rate-hz 8000 --out "$T/out/model.json"
  awk -F, 'NR == 9 { $4 = "1.5" } { print }' OFS=, "$T/frf_db.csv" >"$T/frf_coh.csv"
  expect_error "fit --frf: coherence above 1" absent "$T/out/model.json" \
    "frf_coh.csv:9|'Coherence'|(0, 1]" fit --frf "$T/frf_coh.csv" --out "$T/out/model.json"
  expect_error "fit: --frf-mag-unit without --frf" absent "$T/out/model.json" \
    "--frf-mag-unit|needs --frf" \
    fit --etfe "$T/etfe_exp.csv" --frf-mag-unit db --out "$T/out/model.json"
  expect_error "design: --sample-rate-hz without --frf" absent "$T/out/design.json" \
    "--sample-rate-hz|needs --frf" \
    design --variant standard-rc --preset paper-fir-inversion --sample-rate-hz 10000 \
    --out "$T/out/design.json"
  expect_error "fit: --etfe and --frf" absent "$T/out/model.json" "exactly one of --etfe" \
    fit --etfe "$T/etfe_exp.csv" --frf "$T/frf_db.csv" --out "$T/out/model.json"
  expect_error "design --frf: a grid the response does not cover" absent "$T/out/design.json" \
    "frf_db.csv|the 300-bin grid needs bins 1..150|not extrapolated" \
    design --variant fir-inverse-rc --frf "$T/frf_db.csv" --period-samples 300 \
    --out "$T/out/design.json"
  expect_error "design --frf: without --period-samples" absent "$T/out/design.json" \
    "--frf needs --period-samples" \
    design --variant fir-inverse-rc --frf "$T/frf_db.csv" --out "$T/out/design.json"
fi

echo "== report --etfe and report --frf on the same response give the same designs"
# The 8-mode data of issue 26 (hdd-pzt, N = 840, 100.8 kHz); the ETFE without its variance
# column, so that both fits weight the bins alike, and the same columns as an frf.csv.
if "$RCBENCH" excite --signal binary --period-samples 840 --periods 20 --amplitude-v 0.5 \
  --sample-rate-hz 100800 --out "$T/hdd_u.csv" >/dev/null &&
  "$RCBENCH" plant --preset hdd-pzt --experiment "$T/hdd_u.csv" --uy "$T/hdd_uy.csv" \
    --noise-std-um 1e-3 >/dev/null &&
  "$RCBENCH" identify --data "$T/hdd_uy.csv" --period-samples 840 --discard 4 \
    --out "$T/hdd_etfe.csv" >/dev/null; then
  awk -F, 'BEGIN { OFS = "," } /^#/ { print; next } { print $1, $2, $3 }' "$T/hdd_etfe.csv" \
    >"$T/hdd_etfe_nv.csv"
  grep -v '^# \(discard_periods\|periods\|period_samples\|sample_period_s\)' \
    "$T/hdd_etfe_nv.csv" >"$T/hdd_frf.csv"
  if expect_ok "report --etfe (8-mode data)" "$T/rep_etfe/index.html" \
    report --quiet --etfe "$T/hdd_etfe_nv.csv" --out "$T/rep_etfe" &&
    expect_ok "report --frf (the same response)" "$T/rep_frf/index.html" \
      report --quiet --frf "$T/hdd_frf.csv" --period-samples 840 --out "$T/rep_frf"; then
    same=1
    for f in "$T"/rep_etfe/designs/*.json; do
      cmp -s "$f" "$T/rep_frf/designs/$(basename "$f")" || same=0
    done
    n=$(ls "$T"/rep_etfe/designs/*.json | wc -l)
    if [ $same = 1 ] && [ "$n" -ge 7 ]; then
      pass=$((pass + 1)); echo "PASS report --etfe and --frf: $n identical design files"
    else
      fail=$((fail + 1)); failed+=("report --etfe and --frf designs differ")
      echo "FAIL report --etfe and --frf: designs differ"
    fi
  fi
  expect_error "report --frf without --period-samples" absent "$T/rep_frf2" \
    "hdd_frf.csv|period_samples|--period-samples" \
    report --quiet --frf "$T/hdd_frf.csv" --out "$T/rep_frf2"
  expect_error "report --etfe and --frf together" absent "$T/rep_frf3" "at most one of" \
    report --quiet --etfe "$T/hdd_etfe_nv.csv" --frf "$T/hdd_frf.csv" --out "$T/rep_frf3"
else
  fail=$((fail + 1)); failed+=("report --frf: the 8-mode data could not be made")
fi

echo "== issue 26: report --discard, sweep --merge names the plant it swept"
help_has report --discard "default 0, as rcbench identify"
# uy.csv holds 6 periods of 8 (its last row is line 50): at most 4 may be discarded.
expect_error "report --data: --discard leaving one period" absent "$T/out/report" \
  "uy.csv:50|--discard|is 5|6 whole periods|[0, 4]" \
  report --data "$T/uy.csv" --period-samples 8 --sample-rate-hz 10000 --discard 5 \
  --out "$T/out/report"
expect_error "report: --discard without --data" absent "$T/out/report" "--discard|--data" \
  report --model "$T/no_model.json" --discard 1 --out "$T/out/report"
if expect_ok "design pid-notch for a sharded model sweep" "$T/sw_pid.json" design \
  --variant pid-notch --preset paper-noncausal-fir --out "$T/sw_pid.json"; then
  for i in 0 1; do
    expect_ok "sweep --design --plant, shard $i/2" "$T/sw_pid$i.csv" sweep --design \
      "$T/sw_pid.json" --plant paper-noncausal-fir --reference sine:20Hz:1um --periods 5 \
      --shard $i/2 --out "$T/sw_pid$i.csv"
  done
  if expect_ok "sweep --merge of a model sweep" "$T/sw_pid_merged.csv" sweep --merge \
    "$T/sw_pid0.csv" "$T/sw_pid1.csv" --out "$T/sw_pid_merged.csv"; then
    if head -1 "$T/sw_pid_merged.csv" | grep -qF " plant=paper-noncausal-fir designs=$T/sw_pid.json" &&
      head -1 "$T/sw_pid_merged.csv" | grep -qF "shard=0/1" &&
      grep -qF "plant paper-noncausal-fir, designs $T/sw_pid.json" "$T/stdout"; then
      note_pass "sweep --merge: the merged CSV and the summary name the plant and design"
    else
      note_fail "sweep --merge: plant or design not named"; head -1 "$T/sw_pid_merged.csv"
    fi
  fi
  sed 's/ plant=paper-noncausal-fir / plant=hdd-pzt /' "$T/sw_pid1.csv" >"$T/sw_pid1_other.csv"
  expect_error "sweep --merge: shards of another plant" absent "$T/out/sw_m.csv" \
    "sw_pid1_other.csv:1|plant|hdd-pzt" \
    sweep --merge "$T/sw_pid0.csv" "$T/sw_pid1_other.csv" --out "$T/out/sw_m.csv"
fi

echo
echo "cli_test: $pass passed, $fail failed, $skip skipped"
for s in "${skipped[@]}"; do echo "  skipped: $s"; done
for f in "${failed[@]}"; do echo "  FAILED: $f"; done
if [ $fail -gt 0 ]; then exit 1; fi
if [ "${RCBENCH_CLI_STRICT:-0}" = 1 ] && [ $skip -gt 0 ]; then exit 1; fi
exit 0
