#!/usr/bin/env bash
# Solves the open-loop problem from every start of the training grid (docs/benchmark.md §5) with the
# kfb CLI and prints one JSON line per start: "dx dy <summary>". Usage:
#   scripts/solve-training-grid.sh [build/bin/kfb] [extra kfb open-loop flags] > grid.jsonl
set -euo pipefail
kfb=${1:-build/bin/kfb}
shift || true
python3 - "$kfb" "$@" <<'PY'
import json, subprocess, sys
kfb, extra = sys.argv[1], sys.argv[2:]
cx, cy, r = 5.0, -1.5, 2.0
nodes = [(i * 1.0, j * 1.0) for i in range(4) for j in range(3)]  # default 3 x 2 mesh
for ix in range(19):
    for iy in range(16):
        dx, dy = 2 + 0.5 * ix, -1.5 + 0.5 * iy
        if any(r * r - ((cx - x - dx) ** 2 + (cy - y - dy) ** 2) >= 0 for x, y in nodes):
            continue
        out = subprocess.run([kfb, "open-loop", "--x0", f"{dx},{dy},0,0", *extra],
                             capture_output=True, text=True)
        line = {"dx": dx, "dy": dy, "exit": out.returncode}
        if out.returncode == 0:
            line.update(json.loads(out.stdout))
        else:
            line["stderr"] = out.stderr.strip()
        print(json.dumps(line), flush=True)
PY
