#!/usr/bin/env bash
# Shorter online plans (docs/coverage.md, "Shorter plans"): kfb-bench-open-loop's `planHorizon`
# benchmark — one plan over H = 0.5 … 3 and over the whole T = 22 from four starts, with the LQR
# value as terminal cost or without, at the online plans' tolerance 1e-4 — median of 3
# repetitions. Rewrites the "plan-horizon" block of that page (dated, with the machine and the
# commit). About 4 minutes.
#   bash scripts/plan-horizon-study.sh     (BUILD=dir: a build with -DKFB_BUILD_BENCHMARKS=ON)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/open_loop_benchmark.sh
out=$(mktemp)
trap 'rm -f "$out"' EXIT
echo "plan-horizon: kfb-bench-open-loop --benchmark_filter=planHorizon (about 4 minutes)" >&2
open_loop_benchmark planHorizon "$out"

PYTHONPATH=scripts python3 - "$out" <<'PY'
import sys
from docs_block import benchmark_medians, replace_block, stamp

runs = {(a["start"], a["horizon_tenths"], a["terminal"]): b
        for a, b in benchmark_medians(sys.argv[1])}
starts = ["x0,1 = [8 4 0 0]", "x0,2 = [9 0 0 0]", "x0,3 = [8 4 0 −10]", "[6 3 −5 −8]"]
horizons = sorted({h for (_, h, _) in runs})
def cell(b):
    if b.get("error_occurred"):
        return "failed"
    return (f"{b['real_time']:.0f} ms, {b['factorizations']:.0f} fact., "
            f"du0 {b['du0']:.2g}")
rows = []
for s, name in enumerate(starts):
    for term in (0, 1):
        label = "x(H)ᵀPx(H)" if term else "none"
        rows.append(f"| {name} | {label} | " +
                    " | ".join(cell(runs[(s, h, term)]) for h in horizons) + " |")
head = "| start | terminal cost | " + " | ".join(f"H = {h / 10:g}" for h in horizons) + " |"
body = (head + "\n|" + "---|" * (2 + len(horizons)) + "\n" + "\n".join(rows) +
        "\n\nOne plan from the start over [0, H] at tol 1e-4, β continuation then the start "
        "homotopy from rest; du0 = ‖u(0) − u_T(0)‖/‖u_T(0)‖ against the plan over the whole "
        "horizon T = 22 without terminal cost. Median of 3 "
        "runs of `kfb-bench-open-loop --benchmark_filter=planHorizon`. Measured " + stamp() +
        ", by `bash scripts/plan-horizon-study.sh`.\n")
replace_block("docs/coverage.md", "plan-horizon", body)
PY
echo "plan-horizon: wrote the plan-horizon block of docs/coverage.md" >&2
