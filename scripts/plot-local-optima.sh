#!/usr/bin/env bash
# The local optima of a few hard starts (moving fast towards the ball): for each start,
# `kfb open-loop --all-strategies` with two anchors, the start at rest (its optimum passes over
# the ball) and the same dx at rest below the ball (dy = -7, under it). Writes
#   docs/images/local-optima.png   the path of the body's bottom-left node for each class
# and rewrites the "local-optima" block of docs/math/bvp-collocation.md (costs and strategies),
# dated with the machine and the commit. Needs gnuplot; about a minute on two cores.
#   bash scripts/plot-local-optima.sh            (KFB=path/to/kfb to use a built binary)
set -euo pipefail
cd "$(dirname "$0")/.."
kfb=${KFB:-build/bin/kfb}
[[ -x $kfb ]] || bash scripts/build.sh --target kfb_cli >&2
command -v gnuplot >/dev/null || { echo "plot-local-optima: gnuplot is needed" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

starts=(9.00,0.34,1.20,-8.30 7.3104,-1.1302,1.3697,-9.7635 8.7133,-0.2649,4.3180,-8.6250
  10.0948,-0.3040,7.3547,-9.4559)
for k in "${!starts[@]}"; do
  x0=${starts[$k]}
  echo "plot-local-optima: start $x0" >&2
  "$kfb" open-loop --x0 "$x0" --all-strategies --anchor "${x0%%,*},-7,0,0" \
    --out "$work/start-$k.csv" >"$work/start-$k.json"
done

PYTHONPATH=scripts python3 - "$work" "${starts[@]}" <<'PY'
import csv, json, pathlib, subprocess, sys
from docs_block import replace_block, stamp

work, starts = pathlib.Path(sys.argv[1]), sys.argv[2:]

def side(path):
    # Over or under: the bottom-left node's height (columns x0, x1) while the body is above or
    # below the ball's middle (centre (5, -1.5), radius 2: dx in (1, 6)).
    heights = [float(r["x1"]) for r in csv.DictReader(open(path)) if 1 < float(r["x0"]) < 6]
    if not heights: return "beside"
    return "over" if min(heights) > -1.5 else "under" if max(heights) + 1 < -1.5 else "through"

rows, plots = [], []
for k, start in enumerate(starts):
    result = json.load(open(work / f"start-{k}.json"))
    panel = []
    for o in result["local_optima"]:
        if o["status"] != "converged":
            rows.append(f"| {start} | {o['strategy']} | – | – | – | {o['message'][:70]} |")
            continue
        cls = side(o["csv"])
        best = " (returned)" if o["cost"] == result["cost"] else ""
        rows.append(f"| {start} | {o['strategy']} | {cls} | {o['cost']:.2f}{best} | "
                    f"{o['max_penetration']:.3f} | {o['seconds']:.2f} s |")
        panel.append((o["csv"], f"{cls}: J = {o['cost']:.1f}"))
    plots.append(panel)

gp = [f"set terminal pngcairo size 1200,900 font ',10'",
      f"set output '{pathlib.Path('docs/images/local-optima.png').resolve()}'",
      "set datafile separator ','", "set size ratio -1", "set key top right",
      "set xrange [-1:13]", "set yrange [-6:5]", "set grid",
      "set xlabel 'x of the node (its displacement dx)'", "set ylabel 'y (dy)'",
      "set object 1 circle at 5,-1.5 size 2 fc rgb '#cccccc' fs solid 0.6 border lc rgb '#777777'",
      f"set multiplot layout 2,2 title 'local optima of hard starts: the bottom-left node of the body "
      f"(ball grey); {stamp()}' noenhanced"]
for k, panel in enumerate(plots):
    gp.append(f"set title 'start [{starts[k]}]' noenhanced")
    gp.append("plot " + ", ".join(
        f"'{path}' using 'x0':'x1' with lines lw 2 title '{label}' noenhanced"
        for path, label in panel))
gp.append("unset multiplot")
(work / "plot.gp").write_text("\n".join(gp) + "\n")
subprocess.run(["gnuplot", str(work / "plot.gp")], check=True)

body = ("| start | strategy | class | cost J | max C | time |\n|---|---|---|---|---|---|\n" +
        "\n".join(rows) + "\n\nTimes are each strategy's own; the strategies of a start run one "
        f"after the other.\nMeasured {stamp()}, by `bash scripts/plot-local-optima.sh`.\n")
replace_block("docs/math/bvp-collocation.md", "local-optima", body)
PY
echo "plot-local-optima: wrote docs/images/local-optima.png and the local-optima block" >&2
