#!/usr/bin/env bash
# The main job: builds kfb and runs the GST benchmark on the default config.
# (Until the offline/online pipeline lands this is the model summary, and for the paper's three
# test starts the LQR value and the optimal open loop with the obstacle.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh >&2
kfb=build/bin/kfb
config=(${KFB_CONFIG:+--config "$KFB_CONFIG"})
echo "== kfb model" >&2
"$kfb" model "${config[@]}"
for x0 in 8,4,0,0 9,0,0,0 8,4,0,-10; do
  echo "== kfb lqr --x0 $x0" >&2
  "$kfb" lqr "${config[@]}" --x0 "$x0"
  echo "== kfb open-loop --x0 $x0" >&2
  "$kfb" open-loop "${config[@]}" --x0 "$x0"
done
