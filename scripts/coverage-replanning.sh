#!/usr/bin/env bash
# The replanning sweep of docs/coverage.md ("Acting on P: replanning"): the default surrogate
# (kfb reproduce), then kfb coverage per (threshold, look-ahead) of coverage.replanning, judged on
# the same 200 moving starts. Rewrites the "coverage-replanning" block of docs/coverage.md (dated,
# with the machine and the commit) and docs/images/coverage-replanning.png (the default's plot).
# Also the surrogate of two aggregation rounds with the default settings. About 6 minutes on two
# cores.   KFB=path/to/kfb uses a built binary.
set -euo pipefail
cd "$(dirname "$0")/.."
kfb=${KFB:-build/bin/kfb}
[[ -x $kfb ]] || bash scripts/build.sh --target kfb_cli >&2
command -v gnuplot >/dev/null || { echo "coverage-replanning: gnuplot is needed" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "coverage-replanning: the default surrogate" >&2
"$kfb" reproduce --out "$work/default" >/dev/null 2>&1 || [[ $? == 3 ]]
variants=("0.5 0.5" "0.5 1.0" "0.3 1.0" "0.3 1.5" "0.1 1.5" "0.3 3.0")
for v in "${variants[@]}"; do
  read -r threshold ahead <<<"$v"
  echo "coverage-replanning: threshold $threshold, look-ahead $ahead" >&2
  echo "{\"coverage\": {\"replanning\": {\"threshold\": $threshold, \"look_ahead\": $ahead}}}" \
    >"$work/config.json"
  "$kfb" coverage --config "$work/config.json" --surrogate "$work/default/surrogate.kfbs" \
    --out "$work/coverage-$threshold-$ahead" >/dev/null 2>&1
done
echo "coverage-replanning: the surrogate of two aggregation rounds, default settings" >&2
echo '{"pipeline": {"aggregation": {"rounds": 2}}}' >"$work/aggregation.json"
"$kfb" train --config "$work/aggregation.json" --data "$work/default/data" \
  --out "$work/aggregation.kfbs" >/dev/null 2>&1
"$kfb" coverage --surrogate "$work/aggregation.kfbs" --out "$work/coverage-aggregation" \
  >/dev/null 2>&1
cp "$work/coverage-0.3-1.5/coverage.png" docs/images/coverage-replanning.png

PYTHONPATH=scripts python3 - "$work" "${variants[@]}" <<'PY'
import json, pathlib, sys
from docs_block import replace_block, stamp

work, variants = pathlib.Path(sys.argv[1]), sys.argv[2:]
rows = []
runs = [(f"coverage-{t}-{a}", "default", t, a) for t, a in (v.split() for v in variants)]
runs.append(("coverage-aggregation", "two aggregation rounds", "0.3", "1.5"))
for directory, surrogate, threshold, ahead in runs:
    c = json.load(open(work / directory / "coverage.json"))
    r, s = c["replanning"], c["surrogate"]
    default = " (default)" if (threshold, ahead) == ("0.3", "1.5") else ""
    rows.append(f"| {surrogate} ({s['successes']}/{s['judged']} alone) | {threshold} | "
                f"{ahead}{default} | {r['successes']}/{r['judged']} | "
                f"{r['median_cost_ratio']:.4f} | {r['p95_cost_ratio']:.4f} | "
                f"{r['max_excess_penetration']:.3f} | {r['online_solves']} | {r['failed_plans']} | "
                f"{r['median_plan_seconds']:.2f} | {r['max_plan_seconds']:.2f} |")
body = ("| surrogate | threshold | look-ahead | success | median J/J* | p95 J/J* | "
        "max excess penetration | online solves | failed | median s per solve | max s |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n" + "\n".join(rows) +
        f"\n\nMeasured {stamp()}, by `bash scripts/coverage-replanning.sh`.\n")
replace_block("docs/coverage.md", "coverage-replanning", body)
PY
echo "coverage-replanning: wrote the coverage-replanning block of docs/coverage.md" >&2
