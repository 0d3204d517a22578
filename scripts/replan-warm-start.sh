#!/usr/bin/env bash
# The receding plan's solve (docs/math/bvp-collocation.md §4, item 5): kfb-bench-open-loop's
# `replan` benchmark — from x0,3's plan, a state moved off it at t1 solved over the time that
# remains, warm-started by the plan's remainder or cold — median of 3 repetitions. Rewrites the
# "replan-warm-start" block of that page (dated, with the machine and the commit). About 3 minutes.
#   bash scripts/replan-warm-start.sh     (BUILD=dir: a build with -DKFB_BUILD_BENCHMARKS=ON)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/open_loop_benchmark.sh
out=$(mktemp)
trap 'rm -f "$out"' EXIT
echo "replan-warm-start: kfb-bench-open-loop --benchmark_filter=replan (about 3 minutes)" >&2
open_loop_benchmark replan "$out"

PYTHONPATH=scripts python3 - "$out" <<'PY'
import sys
from docs_block import benchmark_medians, replace_block, stamp

runs = {}
for args, b in benchmark_medians(sys.argv[1]):
    runs.setdefault((args["t1"], args["deviation"]), {})[(args["warm"], args["tol_exp"])] = b
t1s = [0.2, 0.6, 1.5]
def cell(b, warm):
    if b.get("error_occurred"):
        return "failed"
    fallback = " (fell back to cold)" if warm and not b["from_remainder"] else ""
    return f"{b['real_time']:.0f} ms, {b['factorizations']:.0f} fact.{fallback}"
rows = []
for (t, dev), r in sorted(runs.items()):
    rows.append(f"| {t1s[t]} | {dev / 10:g} % | " +
                " | ".join(cell(r[(w, e)], w) for e in (6, 4) for w in (0, 1)) + " |")
body = ("| t1 | state off the plan | cold, tol 1e-6 | from the remainder, tol 1e-6 | cold, tol 1e-4 | "
        "from the remainder, tol 1e-4 |\n|---|---|---|---|---|---|\n" + "\n".join(rows) +
        "\n\nMedian of 3 runs of `kfb-bench-open-loop --benchmark_filter=replan`; cold: the β "
        "continuation, then the start homotopy from rest. Measured " + stamp() +
        ", by `bash scripts/replan-warm-start.sh`.\n")
replace_block("docs/math/bvp-collocation.md", "replan-warm-start", body)
PY
echo "replan-warm-start: wrote the replan-warm-start block of docs/math/bvp-collocation.md" >&2
