#!/usr/bin/env bash
# Solver medians of two arcik_bench binaries, run alternately (docs/performance.md):
#   scripts/bench_compare.sh BEFORE_BENCH AFTER_BENCH [ROUNDS=6] [SECTIONS=solvers]
# Prints, per solver, the median over the rounds of each round's median time, the range over the
# rounds, and after / before.
set -euo pipefail
before=$1 after=$2 rounds=${3:-6} only=${4:-solvers}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for r in $(seq 1 "$rounds"); do
  "$before" --only "$only" --json "$out/before_$r.json" > /dev/null
  "$after" --only "$only" --json "$out/after_$r.json" > /dev/null
done
/usr/bin/python3 - "$out" "$rounds" <<'PY'
import json, statistics, sys
d, n = sys.argv[1], int(sys.argv[2])
def load(kind):
    res = {}
    for r in range(1, n + 1):
        for s in json.load(open(f"{d}/{kind}_{r}.json")).get("solvers", []):
            res.setdefault(s["name"], []).append(s["median_time_ns"] / 1e3)
    return res
b, a = load("before"), load("after")
print("| solver | before (us) | after (us) | after / before |")
print("|---|---|---|---|")
for k in b:
    if k in a:
        mb, ma = statistics.median(b[k]), statistics.median(a[k])
        print(f"| {k} | {mb:.1f} ({min(b[k]):.1f}-{max(b[k]):.1f}) | {ma:.1f} ({min(a[k]):.1f}-{max(a[k]):.1f}) | {ma / mb:.3f} |")
PY
