#!/usr/bin/env bash
# The main job: builds the library and kfb (nothing else) and runs the paper's whole
# offline/online pipeline on the default config (or $KFB_CONFIG): kfb reproduce — training
# data, the two-stage surrogate, the online tests — writing Table 1, Figures 2–3 and
# results/report.md. The JSON summary goes to stdout, Table 1 as Markdown to stderr. A rerun
# reuses the cached training data (results/data).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh --target kfb_cli >&2
config=(${KFB_CONFIG:+--config "$KFB_CONFIG"})
build/bin/kfb reproduce "${config[@]}" --out "${KFB_RESULTS:-results}"
echo "report: ${KFB_RESULTS:-results}/report.md" >&2
