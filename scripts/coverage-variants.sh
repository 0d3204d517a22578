#!/usr/bin/env bash
# The training variants of docs/coverage.md, each trained by `kfb reproduce` on its config and
# judged by `kfb coverage` on the same 200 moving starts; rewrites the "coverage-variants" block
# of docs/coverage.md (dated, with the machine and the commit) and writes
#   docs/images/coverage-default.png, docs/images/coverage-moving-300.png
# About 12 minutes on two cores (the 1200-centre variant trains for 4).
#   bash scripts/coverage-variants.sh            (KFB=path/to/kfb to use a built binary)
set -euo pipefail
cd "$(dirname "$0")/.."
kfb=${KFB:-build/bin/kfb}
[[ -x $kfb ]] || bash scripts/build.sh --target kfb_cli >&2
command -v gnuplot >/dev/null || { echo "coverage-variants: gnuplot is needed" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

declare -A configs=(
  [default]='{}'
  [moving-100]='{"pipeline": {"moving": {"starts": 100}}}'
  [moving-300]='{"pipeline": {"moving": {"starts": 300}}}'
  [moving-300-1200-centres]='{"pipeline": {"moving": {"starts": 300}, "vkoga": {"centers": 1200}}}'
)
order=(default moving-100 moving-300 moving-300-1200-centres)
for name in "${order[@]}"; do
  echo "coverage-variants: $name" >&2
  echo "${configs[$name]}" >"$work/$name.json"
  "$kfb" reproduce --config "$work/$name.json" --out "$work/$name" >"$work/$name.reproduce.json" \
    2>"$work/$name.reproduce.err" || [[ $? == 3 ]]  # 3: a Table 1 row failed (the row says so)
  "$kfb" coverage --config "$work/$name.json" --surrogate "$work/$name/surrogate.kfbs" \
    --out "$work/$name/coverage" >/dev/null
done

PYTHONPATH=scripts python3 - "$work" "${order[@]}" <<'PY'
import json, pathlib, re, subprocess, sys
from docs_block import replace_block, stamp

work, order = pathlib.Path(sys.argv[1]), sys.argv[2:]
stamp = stamp()

rows = []
for name in order:
    rep = json.load(open(work / f"{name}.reproduce.json"))
    cov = json.load(open(work / name / "coverage" / "coverage.json"))
    table = {(r["start"], r["obstacle"]): r for r in rep["table1"]}
    sr = cov["surrogate"]
    bins = sr["by_max_relative_power"]
    near = [b for b in bins if b["from"] is not None]
    near_judged, near_ok = sum(b["judged"] for b in near), sum(b["successes"] for b in near)
    x03 = table[("x0,3", True)]
    rows.append(
        f"| {name} | {rep['data']['obstacle']['starts']} | {rep['train']['stage2']['centers']} | "
        f"{sr['successes']}/{sr['judged']} | {near_ok}/{near_judged} | "
        f"{table[('x0,1', True)]['l2_error']:.2e} | {table[('x0,2', True)]['l2_error']:.2e} | "
        f"{x03['l2_error']:.3f}, max C {x03['max_penetration_sr']:.2f} | "
        f"{rep['seconds']['total']:.0f} s |")

body = ("| variant | open loops offline | stage-2 centres | surrogate success | near the ball: successes/loops "
        "| x0,1 L2 | x0,2 L2 | x0,3 L2, max C (open loop 0.34) | `kfb reproduce` |\n"
        "|---|---|---|---|---|---|---|---|---|\n" + "\n".join(rows) +
        f"\n\nLQR law on the same starts: {json.load(open(work / 'default' / 'coverage' / 'coverage.json'))['lqr']['successes']}/200. "
        f"Measured {stamp}, by `bash scripts/coverage-variants.sh`.\n")
replace_block("docs/coverage.md", "coverage-variants", body)

for name, image in (("default", "coverage-default.png"), ("moving-300", "coverage-moving-300.png")):
    d = work / name / "coverage"
    gp = (d / "coverage.gp").read_text()
    gp = gp.replace("set output 'coverage.png'", f"set output '{pathlib.Path('docs/images', image).resolve()}'")
    gp = re.sub(r"(set multiplot layout 1,2 title ')", rf"\1{name}: ", gp)
    gp = gp.replace("' noenhanced\n", f" ({stamp})' noenhanced\n", 1)
    (d / "stamped.gp").write_text(gp)
    subprocess.run(["gnuplot", "stamped.gp"], cwd=d, check=True)
PY
echo "coverage-variants: wrote the coverage-variants block and docs/images/coverage-*.png" >&2
