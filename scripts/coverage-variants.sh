#!/usr/bin/env bash
# The training variants of docs/coverage.md, each trained by `kfb reproduce` on its config and
# judged by its coverage study on the same 200 moving starts; rewrites a generated block of
# docs/coverage.md (dated, with the machine and the commit) and writes its images:
#   bash scripts/coverage-variants.sh              moving training starts: block "coverage-variants",
#                                                  coverage-default.png, coverage-moving-300.png
#                                                  (about 10 minutes on two cores)
#   bash scripts/coverage-variants.sh aggregation  aggregation rounds: block "coverage-aggregation",
#                                                  coverage-aggregation-2.png (about 11 minutes)
#   bash scripts/coverage-variants.sh metric       stage 2's input map (velocity_scale): block
#                                                  "coverage-velocity-scale" (about 13 minutes)
#   bash scripts/coverage-variants.sh gamma        how the aggregation chooses γ: block
#                                                  "coverage-gamma-selection" (about 30 minutes)
#   bash scripts/coverage-variants.sh keep-best    four rounds, the best-validated fit kept:
#                                                  block "coverage-keep-best-fit" (about 15 minutes)
#   bash scripts/coverage-variants.sh ridge        stage 2's ridge λ, fixed and chosen by the
#                                                  validation starts: block "coverage-ridge"
#                                                  (about 35 minutes)
#   bash scripts/coverage-variants.sh ridge-keep-best  λ by validation with the best-validated
#                                                  fit kept, two and three rounds on a pool of
#                                                  400: block "coverage-ridge-keep-best-fit"
#                                                  (about 11 minutes)
#   bash scripts/coverage-variants.sh noise        stage 2's noise reference with more picks per
#                                                  loop: block "coverage-noise-reference"
#                                                  (about 25 minutes)
#   bash scripts/coverage-variants.sh noise-grid   the noise reference chosen by the validation
#                                                  starts with γ and λ: block
#                                                  "coverage-noise-reference-grid" (about 30 minutes)
#   bash scripts/coverage-variants.sh initial-noise  the training data as the more accurate
#                                                  samples (initial_data_noise), and the centre
#                                                  budget, on the 184/200 law: block
#                                                  "coverage-initial-data-noise" (about 35 minutes)
#   bash scripts/coverage-variants.sh refit        the 184/200 law's kept fit refitted with the
#                                                  validation optima: block
#                                                  "coverage-refit-with-validation" (about 5 minutes)
# KFB=path/to/kfb uses a built binary.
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
  [aggregation-2]='{"pipeline": {"aggregation": {"rounds": 2}}}'
  [aggregation-4]='{"pipeline": {"aggregation": {"rounds": 4}}}'
  [control]='{"pipeline": {"vkoga": {"select_on": "control"}}}'
  [aggregation-2-control]='{"pipeline": {"aggregation": {"rounds": 2}, "vkoga": {"select_on": "control"}}}'
  [velocity-0.3]='{"pipeline": {"vkoga": {"velocity_scale": 0.3}}}'
  [aggregation-2-velocity-0.3]='{"pipeline": {"aggregation": {"rounds": 2}, "vkoga": {"velocity_scale": 0.3, "gamma_grid": [0.03, 0.1, 0.3]}}}'
  [aggregation-2-velocity-0.3-gamma-0.3]='{"pipeline": {"aggregation": {"rounds": 2}, "vkoga": {"velocity_scale": 0.3, "gamma_grid": [0.3]}}}'
  [aggregation-2-velocity-0.3-gamma-0.3-1100-centres]='{"pipeline": {"aggregation": {"rounds": 2}, "vkoga": {"velocity_scale": 0.3, "gamma_grid": [0.3], "centers": 1100}}}'
  [velocity-0.5-control]='{"pipeline": {"vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.1], "select_on": "control"}}}'
  [aggregation-2-velocity-0.5-gamma-0.1]='{"pipeline": {"aggregation": {"rounds": 2}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.1]}}}'
  [aggregation-2-velocity-0.5-gamma-0.1-control]='{"pipeline": {"aggregation": {"rounds": 2}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.1], "select_on": "control"}}}'
  [aggregation-2-pool-cost]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "pool_cost"}}}'
  [aggregation-2-velocity-0.3-pool-cost]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "pool_cost"}, "vkoga": {"velocity_scale": 0.3, "gamma_grid": [0.03, 0.1, 0.3]}}}'
  [aggregation-2-velocity-0.5-control-pool-cost]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "pool_cost"}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control"}}}'
  [aggregation-2-pool-cost-validation]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "pool_cost", "validation": {"starts": 200}}}}'
  [aggregation-2-validation-success]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "validation": {"starts": 200}}}}'
  [aggregation-2-velocity-0.3-validation-success]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "validation": {"starts": 200}}, "vkoga": {"velocity_scale": 0.3, "gamma_grid": [0.03, 0.1, 0.3]}}}'
  [aggregation-2-velocity-0.5-control-validation-success]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "validation": {"starts": 200}}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control"}}}'
  [aggregation-4-validation-success]='{"pipeline": {"aggregation": {"rounds": 4, "gamma_selection": "validation_success", "validation": {"starts": 200}}}}'
  [aggregation-4-validation-success-keep-best]='{"pipeline": {"aggregation": {"rounds": 4, "gamma_selection": "validation_success", "keep_best_fit": true, "validation": {"starts": 200}}}}'
  [aggregation-4-velocity-0.5-control-validation-success]='{"pipeline": {"aggregation": {"rounds": 4, "gamma_selection": "validation_success", "validation": {"starts": 200}}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control"}}}'
  [aggregation-4-velocity-0.5-control-validation-success-keep-best]='{"pipeline": {"aggregation": {"rounds": 4, "gamma_selection": "validation_success", "keep_best_fit": true, "validation": {"starts": 200}}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control"}}}'
  [aggregation-3-velocity-0.5-control-pool-cost]='{"pipeline": {"aggregation": {"rounds": 3, "gamma_selection": "pool_cost"}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control"}}}'
  [aggregation-2-velocity-0.5-gamma-0.1-1100-centres]='{"pipeline": {"aggregation": {"rounds": 2}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.1], "centers": 1100}}}'
  [ridge-1]='{"pipeline": {"vkoga": {"regularization": 1}}}'
  [aggregation-2-velocity-0.5-control-validation-success-ridge-1]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "validation": {"starts": 200}}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control", "regularization": 1}}}'
  [aggregation-2-velocity-0.5-control-validation-success-ridge-10]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "validation": {"starts": 200}}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control", "regularization": 10}}}'
  [aggregation-2-velocity-0.5-control-validation-success-ridge-100]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "validation": {"starts": 200}}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control", "regularization": 100}}}'
  [aggregation-2-velocity-0.5-control-validation-success-ridge-10-1100-centres]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "validation": {"starts": 200}}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control", "regularization": 10, "centers": 1100}}}'
  [aggregation-2-validation-success-ridge-grid]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "validation": {"starts": 200}, "regularization_grid": [1, 10, 100]}}}'
  [aggregation-2-velocity-0.5-control-validation-success-ridge-grid]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "validation": {"starts": 200}, "regularization_grid": [1, 10, 100]}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control"}}}'
  [moving-300-aggregation-2-velocity-0.5-control-validation-success-ridge-grid]='{"pipeline": {"moving": {"starts": 300}, "aggregation": {"rounds": 2, "gamma_selection": "validation_success", "validation": {"starts": 200}, "regularization_grid": [1, 10, 100]}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control"}}}'
  [pool-400-aggregation-2-velocity-0.5-control-validation-success-ridge-10]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "validation": {"starts": 200}, "pool": {"starts": 400}, "max_solves_per_round": 400}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control", "regularization": 10}}}'
  [pool-400-aggregation-2-velocity-0.5-control-validation-success-ridge-grid]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "validation": {"starts": 200}, "pool": {"starts": 400}, "max_solves_per_round": 400, "regularization_grid": [1, 10, 100]}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control"}}}'
  [pool-400-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "keep_best_fit": true, "validation": {"starts": 200}, "pool": {"starts": 400}, "max_solves_per_round": 400, "regularization_grid": [1, 10, 100]}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control"}}}'
  [pool-400-aggregation-3-velocity-0.5-control-validation-success-ridge-grid-keep-best]='{"pipeline": {"aggregation": {"rounds": 3, "gamma_selection": "validation_success", "keep_best_fit": true, "validation": {"starts": 200}, "pool": {"starts": 400}, "max_solves_per_round": 400, "regularization_grid": [1, 10, 100]}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control"}}}'
  [pool-400-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-30]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "keep_best_fit": true, "validation": {"starts": 200}, "pool": {"starts": 400}, "max_solves_per_round": 400, "regularization_grid": [1, 10, 100]}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control", "noise_reference": 30}}}'
  [pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "keep_best_fit": true, "validation": {"starts": 200}, "pool": {"starts": 400}, "max_solves_per_round": 800, "regularization_grid": [1, 10, 100], "states_per_loop": 4}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control"}}}'
  [pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-30]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "keep_best_fit": true, "validation": {"starts": 200}, "pool": {"starts": 400}, "max_solves_per_round": 800, "regularization_grid": [1, 10, 100], "states_per_loop": 4}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control", "noise_reference": 30}}}'
  [pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "keep_best_fit": true, "validation": {"starts": 200}, "pool": {"starts": 400}, "max_solves_per_round": 800, "states_per_loop": 4, "regularization_grid": [1, 10, 100], "noise_reference_grid": [10, 30, 100]}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1, 0.3], "select_on": "control"}}}'
  [pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-wide]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "keep_best_fit": true, "validation": {"starts": 200}, "pool": {"starts": 400}, "max_solves_per_round": 800, "states_per_loop": 4, "regularization_grid": [30, 100, 300], "noise_reference_grid": [30, 100, 300]}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.01, 0.03, 0.1], "select_on": "control"}}}'
  [pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-gamma-0.03-0.1]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "keep_best_fit": true, "validation": {"starts": 200}, "pool": {"starts": 400}, "max_solves_per_round": 800, "states_per_loop": 4, "regularization_grid": [1, 10, 100], "noise_reference_grid": [10, 30, 100]}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1], "select_on": "control"}}}'
  [pool-400-4-per-loop-aggregation-3-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-gamma-0.03-0.1]='{"pipeline": {"aggregation": {"rounds": 3, "gamma_selection": "validation_success", "keep_best_fit": true, "validation": {"starts": 200}, "pool": {"starts": 400}, "max_solves_per_round": 800, "states_per_loop": 4, "regularization_grid": [1, 10, 100], "noise_reference_grid": [10, 30, 100]}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1], "select_on": "control"}}}'
  [pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-gamma-0.03-0.1-initial-noise-0.1]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "keep_best_fit": true, "validation": {"starts": 200}, "pool": {"starts": 400}, "max_solves_per_round": 800, "states_per_loop": 4, "regularization_grid": [1, 10, 100], "noise_reference_grid": [10, 30, 100], "initial_data_noise": 0.1}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1], "select_on": "control"}}}'
  [pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-gamma-0.03-0.1-initial-noise-0.3]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "keep_best_fit": true, "validation": {"starts": 200}, "pool": {"starts": 400}, "max_solves_per_round": 800, "states_per_loop": 4, "regularization_grid": [1, 10, 100], "noise_reference_grid": [10, 30, 100], "initial_data_noise": 0.3}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1], "select_on": "control"}}}'
  [pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-gamma-0.03-0.1-400-centres]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "keep_best_fit": true, "validation": {"starts": 200}, "pool": {"starts": 400}, "max_solves_per_round": 800, "states_per_loop": 4, "regularization_grid": [1, 10, 100], "noise_reference_grid": [10, 30, 100]}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1], "select_on": "control", "centers": 400}}}'
  [pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-gamma-0.03-0.1-1100-centres]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "keep_best_fit": true, "validation": {"starts": 200}, "pool": {"starts": 400}, "max_solves_per_round": 800, "states_per_loop": 4, "regularization_grid": [1, 10, 100], "noise_reference_grid": [10, 30, 100]}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1], "select_on": "control", "centers": 1100}}}'
  [pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-gamma-0.03-0.1-refit-with-validation]='{"pipeline": {"aggregation": {"rounds": 2, "gamma_selection": "validation_success", "keep_best_fit": true, "refit_with_validation": true, "validation": {"starts": 200}, "pool": {"starts": 400}, "max_solves_per_round": 800, "states_per_loop": 4, "regularization_grid": [1, 10, 100], "noise_reference_grid": [10, 30, 100]}, "vkoga": {"velocity_scale": 0.5, "gamma_grid": [0.03, 0.1], "select_on": "control"}}}'
)
case ${1:-moving} in
  moving) block=coverage-variants order=(default moving-100 moving-300 moving-300-1200-centres)
    images=(default moving-300) ;;
  aggregation) block=coverage-aggregation
    order=(default aggregation-2 aggregation-4 control aggregation-2-control)
    images=(aggregation-2) ;;
  metric) block=coverage-velocity-scale
    order=(default velocity-0.3 velocity-0.5-control aggregation-2 aggregation-2-velocity-0.3
      aggregation-2-velocity-0.3-gamma-0.3 aggregation-2-velocity-0.3-gamma-0.3-1100-centres
      aggregation-2-velocity-0.5-gamma-0.1 aggregation-2-velocity-0.5-gamma-0.1-control
      aggregation-2-velocity-0.5-gamma-0.1-1100-centres)
    images=() ;;
  gamma) block=coverage-gamma-selection
    order=(aggregation-2 aggregation-2-pool-cost aggregation-2-pool-cost-validation
      aggregation-2-validation-success aggregation-2-velocity-0.3
      aggregation-2-velocity-0.3-pool-cost aggregation-2-velocity-0.3-validation-success
      aggregation-2-velocity-0.5-gamma-0.1-control aggregation-2-velocity-0.5-control-pool-cost
      aggregation-3-velocity-0.5-control-pool-cost
      aggregation-2-velocity-0.5-control-validation-success)
    images=() ;;
  keep-best) block=coverage-keep-best-fit
    order=(aggregation-4-validation-success aggregation-4-validation-success-keep-best
      aggregation-4-velocity-0.5-control-validation-success
      aggregation-4-velocity-0.5-control-validation-success-keep-best)
    images=() ;;
  ridge) block=coverage-ridge
    order=(default ridge-1 aggregation-2-velocity-0.5-control-validation-success
      aggregation-2-velocity-0.5-control-validation-success-ridge-1
      aggregation-2-velocity-0.5-control-validation-success-ridge-10
      aggregation-2-velocity-0.5-control-validation-success-ridge-100
      aggregation-2-velocity-0.5-control-validation-success-ridge-10-1100-centres
      aggregation-2-validation-success-ridge-grid
      aggregation-2-velocity-0.5-control-validation-success-ridge-grid
      moving-300-aggregation-2-velocity-0.5-control-validation-success-ridge-grid
      pool-400-aggregation-2-velocity-0.5-control-validation-success-ridge-10
      pool-400-aggregation-2-velocity-0.5-control-validation-success-ridge-grid)
    images=(pool-400-aggregation-2-velocity-0.5-control-validation-success-ridge-grid) ;;
  ridge-keep-best) block=coverage-ridge-keep-best-fit
    order=(pool-400-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best
      pool-400-aggregation-3-velocity-0.5-control-validation-success-ridge-grid-keep-best)
    images=() ;;
  noise) block=coverage-noise-reference
    order=(pool-400-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best
      pool-400-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-30
      pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best
      pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-30)
    images=(pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-30) ;;
  noise-grid) block=coverage-noise-reference-grid
    order=(pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-30
      pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid
      pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-wide
      pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-gamma-0.03-0.1
      pool-400-4-per-loop-aggregation-3-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-gamma-0.03-0.1)
    images=(pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-gamma-0.03-0.1) ;;
  initial-noise) block=coverage-initial-data-noise
    order=(pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-gamma-0.03-0.1-initial-noise-0.3
      pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-gamma-0.03-0.1-initial-noise-0.1
      pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-gamma-0.03-0.1-400-centres
      pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-gamma-0.03-0.1-1100-centres)
    images=() ;;
  refit) block=coverage-refit-with-validation order=(pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-gamma-0.03-0.1-refit-with-validation)
    images=(pool-400-4-per-loop-aggregation-2-velocity-0.5-control-validation-success-ridge-grid-keep-best-noise-grid-gamma-0.03-0.1-refit-with-validation) ;;
  *) echo "coverage-variants: unknown set '$1' (moving, aggregation, metric, gamma, keep-best, ridge, ridge-keep-best, noise, noise-grid, initial-noise or refit)" >&2
    exit 2 ;;
esac
for name in "${order[@]}"; do
  echo "coverage-variants: $name" >&2
  echo "${configs[$name]}" >"$work/$name.json"
  "$kfb" reproduce --config "$work/$name.json" --out "$work/$name" >"$work/$name.reproduce.json" \
    2>"$work/$name.reproduce.err" || [[ $? == 3 ]]  # 3: a Table 1 row failed (the row says so)
done

PYTHONPATH=scripts python3 - "$work" "$block" "${images[*]}" "${order[@]}" <<'PY'
import json, pathlib, re, subprocess, sys
from docs_block import replace_block, stamp

work, block, images, order = pathlib.Path(sys.argv[1]), sys.argv[2], sys.argv[3].split(), sys.argv[4:]
SET_ARGUMENT = {"coverage-variants": "", "coverage-aggregation": " aggregation",
                "coverage-velocity-scale": " metric", "coverage-gamma-selection": " gamma",
                "coverage-keep-best-fit": " keep-best", "coverage-ridge": " ridge",
                "coverage-ridge-keep-best-fit": " ridge-keep-best", "coverage-noise-reference": " noise",
                "coverage-noise-reference-grid": " noise-grid",
                "coverage-initial-data-noise": " initial-noise",
                "coverage-refit-with-validation": " refit"}
# These blocks say which γ (and λ) each fit kept.
GAMMAS = block in ("coverage-gamma-selection", "coverage-keep-best-fit", "coverage-ridge",
                   "coverage-ridge-keep-best-fit", "coverage-noise-reference",
                   "coverage-noise-reference-grid", "coverage-initial-data-noise",
                   "coverage-refit-with-validation")


def kept_gammas(train):
    fits = train.get("aggregation", {}).get("gamma_selection")
    if fits:
        def ridge(c):
            return c.get("regularization", 0)

        def noise(c):
            return c.get("noise_reference", 0)
        kept = [next(c for c in f["candidates"] if c["gamma"] == f["gamma"] and ridge(c) == ridge(f)
                     and noise(c) == noise(f)) for f in fits]
        # With a grid of ridges each fit's pick is a pair γ/λ, with noise references a triple.
        pairs = len({ridge(c) for c in fits[0]["candidates"]}) > 1
        triples = len({noise(c) for c in fits[0]["candidates"]}) > 1
        picks = [f"{f['gamma']:g}/{ridge(f):g}/{noise(f):g}" if triples else
                 f"{f['gamma']:g}/{ridge(f):g}" if pairs else f"{f['gamma']:g}" for f in fits]
        if "successes" in kept[-1]:  # judged on the validation starts: each fit's successes
            kept_fit = train["aggregation"].get("kept_fit", "")
            return (" → ".join(picks) + " (validation success: " +
                    " → ".join(str(k["successes"]) for k in kept) +
                    f" of {kept[-1]['judged']}; kept: {kept_fit})")
        held_out = train["aggregation"].get("validation_starts", 0) > 0
        return " → ".join(picks) + (" (cost on validation starts)" if held_out else " (pool cost)")
    # Without aggregation the pipeline's own cross-validation (or a one-γ grid) chose it.
    source = train.get("aggregation", train)
    cv = source.get("cross_validation") or {}
    how = "cross-validation" if len(cv.get("gammas", [])) > 1 else "fixed"
    gamma = source["gamma"] if "gamma" in source else cv["best_gamma"]
    return f"{gamma:g} ({how})"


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
    offline = rep["data"]["obstacle"]["starts"] + rep["train"].get("aggregation", {}).get("open_loop_solves", 0)
    rows.append(
        f"| {name} | {offline} | {rep['train']['stage2']['centers']} | "
        f"{sr['successes']}/{sr['judged']} | {near_ok}/{near_judged} | "
        f"{table[('x0,1', True)]['l2_error']:.2e} | {table[('x0,2', True)]['l2_error']:.2e} | "
        f"{x03['l2_error']:.3f}, max C {x03['max_penetration_sr']:.2f} | "
        + (f"{kept_gammas(rep['train'])} | " if GAMMAS else "") +
        f"{rep['seconds']['total']:.0f} s |")

body = ("| variant | open loops offline | stage-2 centres | surrogate success | near the ball: successes/loops "
        "| x0,1 L2 | x0,2 L2 | x0,3 L2, max C (open loop 0.34) | "
        + ("γ kept (each fit) | " if GAMMAS else "") + "`kfb reproduce` |\n"
        "|---|---|---|---|---|---|---|---|" + ("---|" if GAMMAS else "") + "---|\n" + "\n".join(rows) +
        f"\n\nLQR law on the same starts: {json.load(open(work / order[0] / 'coverage' / 'coverage.json'))['lqr']['successes']}/200. "
        f"Measured {stamp}, by `bash scripts/coverage-variants.sh{SET_ARGUMENT[block]}`.\n")
replace_block("docs/coverage.md", block, body)

for name in images:
    image = f"coverage-{name}.png"
    d = work / name / "coverage"
    gp = (d / "coverage.gp").read_text()
    gp = gp.replace("set output 'coverage.png'", f"set output '{pathlib.Path('docs/images', image).resolve()}'")
    gp = re.sub(r"(set multiplot layout 1,2 title ')", rf"\1{name}: ", gp)
    gp = gp.replace("' noenhanced\n", f" ({stamp})' noenhanced\n", 1)
    (d / "stamped.gp").write_text(gp)
    subprocess.run(["gnuplot", "stamped.gp"], cwd=d, check=True)
PY
echo "coverage-variants: wrote the $block block and docs/images/coverage-*.png" >&2
