#!/usr/bin/env python3
"""Callgrind gate: instructions per step of every rcbench_callgrind_driver case, compared
with bench/callgrind_baseline.json. Fails if any case exceeds its baseline by more than
--tolerance (default 10 %). --update rewrites the baseline from this run.

  python3 bench/callgrind_gate.py --driver build-ci-callgrind/bin/rcbench_callgrind_driver
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor


def measure(driver, case, steps, workdir):
    out = os.path.join(workdir, f"callgrind.{case}.out")
    env = dict(os.environ, RCBENCH_ISA="avx2")  # valgrind 3.19 cannot run AVX-512
    cmd = ["valgrind", "--tool=callgrind", "--collect-atstart=no",
           "--toggle-collect=rcbench_cg_run", f"--callgrind-out-file={out}", driver, case]
    run = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError(f"{case}: driver failed ({run.returncode}):\n{run.stderr[-2000:]}")
    with open(out) as f:
        m = re.search(r"^totals:\s+(\d+)", f.read(), re.M)
    if not m:
        raise RuntimeError(f"{case}: no totals line in {out}")
    return int(m.group(1)) / steps


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--driver", required=True)
    ap.add_argument("--baseline", default="bench/callgrind_baseline.json")
    ap.add_argument("--tolerance", type=float, default=0.10)
    ap.add_argument("--update", action="store_true")
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()

    listing = subprocess.run([args.driver, "--list"], capture_output=True, text=True, check=True)
    cases = [(name, int(steps)) for name, steps in (l.split() for l in listing.stdout.splitlines())]
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(args.jobs) as pool:
        futures = {name: pool.submit(measure, args.driver, name, steps, tmp) for name, steps in cases}
        got = {name: f.result() for name, f in futures.items()}

    if args.update:
        doc = {
            "about": "Instructions per step under callgrind (valgrind 3.19, Debian 12 GCC 12), "
                     "build-ci-callgrind with -march=x86-64-v3, RCBENCH_ISA=avx2. "
                     "Regenerate: .ci/gates.d/30-callgrind.sh --update",
            "tolerance": args.tolerance,
            "ir_per_step": {k: round(v, 2) for k, v in sorted(got.items())},
        }
        with open(args.baseline, "w") as f:
            json.dump(doc, f, indent=2)
            f.write("\n")
        print(f"callgrind gate: wrote {args.baseline} ({len(got)} cases)")
        return 0

    with open(args.baseline) as f:
        base = json.load(f)["ir_per_step"]
    failed = False
    print(f"{'case':52s} {'baseline':>10s} {'now':>10s} {'change':>8s}")
    for name, now in sorted(got.items()):
        if name not in base:
            print(f"{name:52s} {'(new)':>10s} {now:10.1f}  -- not in baseline; run --update")
            continue
        change = now / base[name] - 1.0
        flag = ""
        if change > args.tolerance:
            flag, failed = "  FAIL", True
        elif change < -args.tolerance:
            flag = "  (faster: consider --update)"
        print(f"{name:52s} {base[name]:10.1f} {now:10.1f} {100 * change:+7.1f}%{flag}")
    for name in sorted(set(base) - set(got)):
        print(f"{name:52s} missing from the driver (baseline has it)")
    print("callgrind gate:", "FAILED" if failed else "passed",
          f"(limit +{100 * args.tolerance:.0f} % instructions per step)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
