#!/usr/bin/env bash
# The open-loop solver against scipy's solve_bvp on the same exported problem (the paper's test
# starts, tolerance 1e-5 for both, β continuation 1 → 4 → 10 for both). Installs python3-scipy
# if missing; needs a built kfb (scripts/build.sh). A benchmark, not a test: scipy takes minutes.
# Usage: benchmarks/scipy/compare.sh [build/bin/kfb] [timeout seconds per scipy solve, 900]
set -euo pipefail
cd "$(dirname "$0")/../.."
kfb=${1:-build/bin/kfb}
limit=${2:-900}
py=/usr/bin/python3  # Debian's, where python3-scipy installs (not a python3 of another PATH entry)
if ! "$py" -c "import scipy" 2> /dev/null; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update && apt-get install -y --no-install-recommends python3-scipy
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$kfb" model --export "$work" > /dev/null
echo "| start | kfb s | kfb nodes | kfb cost | kfb max C | scipy s | scipy nodes (per β) | scipy cost | scipy max C | scipy peak RSS MB |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for x0 in 8,4,0,0 9,0,0,0 8,4,0,-10; do
  ours=$("$kfb" open-loop --x0 "$x0" --tol 1e-5)
  status=0
  theirs=$(timeout "$limit" "$py" benchmarks/scipy/solve-bvp-compare.py "$work" "$x0" --tol 1e-5) \
    || status=$?
  if [ $status -eq 124 ]; then
    theirs="{\"converged\": false, \"status\": \"over ${limit} s\"}"
  elif [ -z "$theirs" ]; then
    theirs="{\"converged\": false, \"status\": \"crashed (exit $status)\"}"
  fi
  "$py" - "$x0" "$ours" "$theirs" <<'PY'
import json, sys
x0, a, b = sys.argv[1], json.loads(sys.argv[2]), json.loads(sys.argv[3].strip().splitlines()[-1])
def f(v, fmt): return fmt % v if isinstance(v, (int, float)) else "–"
if b.get("converged"):
    s = (f(b["seconds"], "%.1f"), "/".join(map(str, b["nodes"])), f(b["cost"], "%.4f"),
         f(b["max_penetration"], "%.4f"), f(b["peak_rss_mb"], "%.0f"))
else:
    s = (f(b.get("seconds"), "%.1f"), b.get("status", "failed"), "–", "–", "–")
print(f"| [{x0.replace(',', ' ')}] | {a['seconds']:.2f} | {a['mesh_nodes']} | {a['cost']:.4f} | "
      f"{a['max_penetration']:.4f} | {s[0]} | {s[1]} | {s[2]} | {s[3]} | {s[4]} |")
PY
done
