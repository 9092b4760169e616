#!/usr/bin/env bash
# Runs the benchmarks of two builds side by side, interleaved, in one run on the same machine:
#   bench/compare.sh OLD_BENCH NEW_BENCH [FILTER] [REPETITIONS]
# (OLD_BENCH: a rotorftc_bench built from an earlier commit, e.g. in a `git worktree`).
# Each repetition runs the old binary, then the new one, pinned to one core; the medians of the
# repetitions (CPU time) are printed per benchmark.
set -euo pipefail
old="$1"; new="$2"
filter="${3:-BM_PhysicsStepRk4Turbulence|BM_ClosedLoopStep|BM_ControllerStep|BM_PaperScenario40s}"
reps="${4:-5}"
core=$(( $(nproc) - 1 ))
tmp=$(mktemp -d)
for r in $(seq "$reps"); do
  for which in old new; do
    bin=$old; [ "$which" = new ] && bin=$new
    taskset -c "$core" "$bin" --benchmark_filter="$filter" --benchmark_min_time=0.3 \
      --benchmark_format=json 2>/dev/null > "$tmp/$which.$r.json"
  done
done
python3 - "$tmp" <<'PY'
import glob, json, statistics, sys
def load(which):
    d = {}
    for p in glob.glob(f"{sys.argv[1]}/{which}.*.json"):
        for b in json.load(open(p))["benchmarks"]:
            scale = {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}[b["time_unit"]]
            d.setdefault(b["name"], []).append(b["cpu_time"] * scale)
    return d
old, new = load("old"), load("new")
print(f"{'benchmark':40s} {'old (median)':>14s} {'new (median)':>14s} {'new/old':>8s}")
for name in sorted(set(old) | set(new)):
    o = statistics.median(old[name]) if name in old else float('nan')
    n = statistics.median(new[name]) if name in new else float('nan')
    fmt = lambda v: "-" if v != v else (f"{v/1e6:.3f} ms" if v > 1e5 else f"{v:.1f} ns")
    print(f"{name:40s} {fmt(o):>14s} {fmt(n):>14s} {n/o if o == o and n == n else float('nan'):8.3f}")
PY
rm -rf "$tmp"
