#!/usr/bin/env bash
# The metric and budget study of docs/coverage.md: the default pipeline's data and coverage study
# (kfb reproduce), an aggregation of two rounds on the same data (kfb train), then
# kfb-study-metric per variant — the linear×Gaussian stage in transformed inputs, with more
# centres, or as a third stage (gated by the grid stage's power or not) — judged on the same 200
# starts. Rewrites the "coverage-metric" block of docs/coverage.md (dated, with the machine and
# the commit). About 10 minutes on two cores.
#   bash scripts/coverage-metric-study.sh     (BUILD=dir: a build with -DKFB_BUILD_BENCHMARKS=ON)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}
[[ -x $build/bin/kfb && -x $build/bin/kfb-study-metric ]] ||
  bash scripts/build.sh --target kfb_cli --target kfb-study-metric -DKFB_BUILD_BENCHMARKS=ON >&2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "coverage-metric-study: the default pipeline" >&2
"$build/bin/kfb" reproduce --out "$work/default" >"$work/default.json" 2>/dev/null || [[ $? == 3 ]]
echo '{"pipeline": {"aggregation": {"rounds": 2}}}' >"$work/aggregation.json"
echo "coverage-metric-study: two aggregation rounds" >&2
"$build/bin/kfb" train --config "$work/aggregation.json" --data "$work/default/data" \
  --out "$work/aggregation.kfbs" >/dev/null 2>&1
data="data=$work/default/data" coverage="coverage=$work/default/coverage/coverage.json"
extra="extra=$work/default/data/aggregation-samples.kfbd"
variants=(
  "grid data|"
  "grid data, velocities × 0.3|input=velocity:0.3"
  "grid data, LQR metric|input=lqr gammas=0.001,0.003,0.01,0.03,0.1"
  "aggregated data, 566 centres|$extra gamma=0.1"
  "aggregated data, 1100 centres|$extra gamma=0.1 centers=1100"
  "aggregated data, 1100 centres, γ = 0.3|$extra gamma=0.3 centers=1100"
  "aggregated data, velocities × 0.3, 1100 centres|$extra input=velocity:0.3 gammas=0.1,0.3 centers=1100"
  "aggregated data as a third stage (300 centres)|$extra stage=new gammas=0.03,0.1 centers=300"
  "third stage gated off where ρ ≤ 0.2, on where ρ ≥ 0.4 (300 centres)|$extra stage=new gamma=0.1 centers=300 gate=0.2,0.4"
  "third stage gated off where ρ ≤ 0.3, on where ρ ≥ 0.5 (300 centres)|$extra stage=new gamma=0.1 centers=300 gate=0.3,0.5"
)
for i in "${!variants[@]}"; do
  echo "coverage-metric-study: ${variants[$i]%%|*}" >&2
  # shellcheck disable=SC2086  # the variant's arguments are words
  "$build/bin/kfb-study-metric" "$data" "$coverage" ${variants[$i]#*|} >"$work/variant-$i.json"
done

PYTHONPATH=scripts python3 - "$work" "${variants[@]}" <<'PY'
import json, pathlib, sys
from docs_block import replace_block, stamp

work, variants = pathlib.Path(sys.argv[1]), sys.argv[2:]
rows = []
for i, variant in enumerate(variants):
    r = json.load(open(work / f"variant-{i}.json"))
    t = {row["start"]: row for row in r["table1"]}
    x03 = t["x0,3"]
    rows.append(f"| {variant.split('|')[0]} | {r['centers']} | {r['gamma']:g} | {r['successes']}/{r['judged']} | "
                f"{r['median_cost_ratio']:.4f} | {t['x0,1']['l2_error']:.2e} | {t['x0,2']['l2_error']:.2e} | "
                f"{x03['l2_error']:.3f}, max C {x03['max_penetration']:.2f} |")
body = ("| stage fitted on | centres | γ | success | median J/J* | x0,1 L2 | x0,2 L2 | x0,3 L2, max C (open loop 0.34) |\n"
        "|---|---|---|---|---|---|---|---|\n" + "\n".join(rows) +
        f"\n\nMeasured {stamp()}, by `bash scripts/coverage-metric-study.sh`.\n")
replace_block("docs/coverage.md", "coverage-metric", body)
PY
echo "coverage-metric-study: wrote the coverage-metric block of docs/coverage.md" >&2
