#!/usr/bin/env bash
# The Craig-Bampton reduction of docs/math/model-reduction.md against the full model on four
# meshes (N = 36, 116, 420, 1604): `kfb reduce --modes …` per mesh, then the table of the
# "reduction-table" block (dated, with the machine and the commit), the plot
# docs/images/model-reduction.png (relative LQR-value and frequency errors against r) and the
# "reduction-open-loop" block (open-loop costs with the obstacle, reduced against full order).
# About 20 minutes on two cores: the full-order open-loop solves at N = 420 take 10 of them (and
# 6.6 GB), the full N = 1604 Riccati solve 2; at N = 1604 only the reduced solves run (a
# full-order one would need an estimated 70-115 GB).
#   bash scripts/measure-reduction.sh          (KFB=path/to/kfb to use a built binary)
set -euo pipefail
cd "$(dirname "$0")/.."
kfb=${KFB:-build/bin/kfb}
[[ -x $kfb ]] || bash scripts/build.sh --target kfb_cli >&2
command -v gnuplot >/dev/null || { echo "measure-reduction: gnuplot is needed" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

meshes=("3 2" "6 4" "12 8" "24 16")
for mesh in "${meshes[@]}"; do
  read -r nx ny <<<"$mesh"
  echo "measure-reduction: mesh $nx x $ny" >&2
  echo "{\"mesh\": {\"nx\": $nx, \"ny\": $ny}}" >"$work/$nx.json"
  internal=$("$kfb" model --config "$work/$nx.json" | python3 -c \
    "import json,sys; print(json.load(sys.stdin)['n_free_nodes'] * 2)")
  modes=$(python3 -c "print(','.join(str(r) for r in (2, 5, 10, 20, 40, 80) if r <= $internal))")
  open_loop=$([[ $nx -le 12 ]] && echo compare || echo reduced)
  "$kfb" reduce --config "$work/$nx.json" --modes "$modes" --open-loop "$open_loop" \
    >"$work/$nx.reduce.json"
done

PYTHONPATH=scripts python3 - "$work" "${meshes[@]}" <<'PY'
import json, pathlib, subprocess, sys
from docs_block import replace_block, stamp

work, meshes = pathlib.Path(sys.argv[1]), [m.split() for m in sys.argv[2:]]
rows, series = [], []
for nx, ny in meshes:
    d = json.load(open(work / f"{nx}.reduce.json"))
    full = d["full"]
    points = []
    for r in d["reductions"]:
        lqr = max(abs(v["relative_error"]) for v in r["lqr"])
        omega = max(r["omega"]["relative_error"]) if r["omega"]["relative_error"] else 0.0
        neglected = r["first_neglected_omega"]
        rows.append(f"| {nx} × {ny} | {full['N']} | {r['modes']} | {r['reduced_N']} | "
                    f"{'–' if neglected is None else f'{neglected:.1f}'} | "
                    f"{r['neglected_effective_mass']:.3f} | {omega:.1e} | "
                    f"{lqr:.1e} | {full['seconds']['lqr']:.3f} s | {r['seconds']['lqr']:.4f} s | "
                    f"{r['seconds']['reduction']:.3f} s |")
        compared = "open_loop" in full and all(o["converged"] for o in r["open_loop"])
        cost = max(abs(o["relative_error"]) for o in r["open_loop"]) if compared else -1.0
        points.append((r["modes"], lqr, omega, cost))
    series.append((f"{nx} x {ny} (N = {full['N']})", points, "open_loop" in full))
    (work / f"{nx}.dat").write_text("".join(f"{m} {l:.6e} {o:.6e} {c if c >= 0 else 'NaN'}\n"
                                            for m, l, o, c in points))

gp = ["set terminal pngcairo size 1000,600 font ',10'",
      f"set output '{pathlib.Path('docs/images/model-reduction.png').resolve()}'",
      "set logscale y", "set format y '10^{%L}'", "set grid", "set key top right",
      "set xlabel 'fixed-interface modes r'", "set ylabel 'relative error'",
      f"set title \"Craig-Bampton reduction of the GST model: max relative error of the LQR values "
      f"of x0,1-x0,3 (solid),\\nof their open-loop costs with the obstacle (dotted) and of the "
      f"lowest min(r, 10) elastic frequencies (dashed)\\n{stamp()}\" noenhanced"]
plots = []
for k, ((nx, ny), (label, _, compared)) in enumerate(zip(meshes, series)):
    if compared:
        plots.append(f"'{work / f'{nx}.dat'}' using 1:4 with linespoints dt 3 lw 2 "
                     f"lc {k + 1} title 'open-loop cost, {label}' noenhanced")
    plots.append(f"'{work / f'{nx}.dat'}' using 1:($2>0?$2:1e-16) with linespoints lw 2 lc {k + 1} "
                 f"title 'LQR, {label}' noenhanced")
    plots.append(f"'{work / f'{nx}.dat'}' using 1:($3>0?$3:1e-16) with linespoints dt 2 lc {k + 1} "
                 f"title 'frequencies, {label}' noenhanced")
gp.append("plot " + ", ".join(plots))
(work / "plot.gp").write_text("\n".join(gp) + "\n")
subprocess.run(["gnuplot", str(work / "plot.gp")], check=True)

body = ("| mesh | N | modes r | reduced N | ω_{r+1} | ε(r), neglected effective mass | "
        "max rel. error of the lowest min(r, 10) elastic ω | "
        "max rel. error, LQR value of x0,1–x0,3 | full LQR | reduced LQR | reduction |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n" + "\n".join(rows) +
        f"\n\nMeasured {stamp()}, by `bash scripts/measure-reduction.sh` (`kfb reduce`). "
        "The LQR times are the dense Riccati solves (CARE by matrix sign + Newton) of the full and "
        "the reduced problem; the reduction includes the fixed-interface eigenproblem.\n")
replace_block("docs/math/model-reduction.md", "reduction-table", body)

rows = []
for nx, ny in meshes:
    d = json.load(open(work / f"{nx}.reduce.json"))
    full = d["full"].get("open_loop")
    full_s = f"{max(o['seconds'] for o in full):.1f} s" if full else "not run"
    for r in d["reductions"]:
        ol = r["open_loop"]
        if not all(o["converged"] for o in ol):
            error = "**failed**"
        elif full:
            error = f"{max(abs(o['relative_error']) for o in ol):.1e}"
        else:
            error = "–"
        pen = (f"{max(abs(o['max_penetration'] - f['max_penetration']) for o, f in zip(ol, full)):.1e}"
               if full else "–")
        rows.append(f"| {nx} × {ny} | {d['full']['N']} | {r['modes']} | {r['reduced_N']} | {error} | "
                    f"{pen} | {full_s} | {max(o['seconds'] for o in ol):.3f} s |")
body = ("| mesh | N | modes r | reduced N | max rel. error, open-loop cost of x0,1–x0,3 | "
        "max abs. error, max C_i | full-order solve (slowest) | reduced solve (slowest) |\n"
        "|---|---|---|---|---|---|---|---|\n" + "\n".join(rows) +
        f"\n\nMeasured {stamp()}, by `bash scripts/measure-reduction.sh` (`kfb reduce "
        "--open-loop compare`, on 24 × 16 `--open-loop reduced`). Open-loop solves with the "
        "obstacle at the config's tolerance (1e-6), the reduced ones from the projected starts; "
        "times are of one solve each, the slowest of the three starts.\n")
replace_block("docs/math/model-reduction.md", "reduction-open-loop", body)
PY
