#!/usr/bin/env bash
# Cold against warm open-loop solves (issue 20): `kfb open-loop` as a new process per solve
# (its JSON "seconds" and "time" breakdown, median of 5) beside the warm in-process benchmark
# (kfb-bench-open-loop on two threads, as kfb open-loop runs by default; median of 3
# repetitions), measured one after the other; prints the
# ratio cold/warm per test start. A benchmark, not a test.
# Usage: benchmarks/cold-open-loop.sh [build dir, default build] — built with
#   scripts/build.sh -DKFB_BUILD_BENCHMARKS=ON
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build}/bin
starts=(8,4,0,0 9,0,0,0 8,4,0,-10)
cold=$(for x0 in "${starts[@]}"; do
  for _ in 1 2 3 4 5; do
    "$bin/kfb" open-loop --x0 "$x0" --tol 1e-6 | python3 -c 'import json, sys; print(json.dumps(json.load(sys.stdin)))'
  done
done)
warm=$("$bin/kfb-bench-open-loop" --benchmark_filter='obstacle:1/elimination:0/order:4/threads:2' \
  --benchmark_repetitions=3 --benchmark_report_aggregates_only=true --benchmark_format=json)
python3 - "$cold" "$warm" <<'PY'
import json, statistics, sys
cold = [json.loads(line) for line in sys.argv[1].splitlines() if line.strip()]
warm = [b for b in json.loads(sys.argv[2])["benchmarks"] if b.get("aggregate_name") == "median"]
print("| start | cold s (median of 5) | of it: factorisations / mesh / other Newton / outside | warm s | cold / warm |")
print("|---|---|---|---|---|")
for k, name in enumerate(["x0,1", "x0,2", "x0,3"]):
    runs = cold[5 * k:5 * k + 5]
    seconds = statistics.median(r["seconds"] for r in runs)
    parts = [statistics.median(r["time"][p] for r in runs)
             for p in ("factorizations", "mesh", "newton_other", "outside_collocation")]
    w = warm[k]["real_time"] / 1e3  # ms
    print(f"| {name} | {seconds:.3f} | {' / '.join(f'{p:.3f}' for p in parts)} | {w:.3f} | "
          f"{seconds / w:.2f} |")
PY
