#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Seed sweep of the Table 1 "Ours" bunny00 rows (issue 5): for each seed, hpdsmt build, then
# hpdsmt extract --triangles 148 / 388 / 736 (the uniform front closest to the count) and
# hpdsmt stats --reference (min angle, max aspect ratio, two-sided Hausdorff in % of the
# diagonal). Prints one line per seed and count. Usage:
#   bench/seed_sweep.sh [SEED ...]        # default: seeds 1..12
# Environment: BUILD_DIR (default build), HPDSMT_DATA_DIR (default ../shared/data),
# OUT_DIR (default a temporary folder, removed at the end), BUILD_ARGS (more options for
# hpdsmt build, e.g. "--void-filling exact"), EXTRACT_ARGS (more options for hpdsmt extract,
# e.g. "--shape-search"), ROW_SHAPES=1 (add the row's shape to each extraction as
# `--min-angle A --max-aspect Q`, for `--distance-search`: 33.58 / 2.24, 34.24 / 2.38 and
# 30.04 / 2.96).
set -euo pipefail
cd "$(dirname "$0")/.."
hpdsmt="${BUILD_DIR:-build}/bin/hpdsmt"
input="${HPDSMT_DATA_DIR:-../shared/data}/bunny00.off"
[ -x "$hpdsmt" ] || { echo "seed_sweep: $hpdsmt not built" >&2; exit 1; }
[ -f "$input" ] || { echo "seed_sweep: $input not found (set HPDSMT_DATA_DIR)" >&2; exit 1; }
out="${OUT_DIR:-$(mktemp -d)}"
[ -n "${OUT_DIR:-}" ] || trap 'rm -rf "$out"' EXIT
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3 4 5 6 7 8 9 10 11 12)
read -r -a build_args <<< "${BUILD_ARGS:-}"
read -r -a extract_args <<< "${EXTRACT_ARGS:-}"
echo "seed requested triangles min_angle max_aspect hausdorff_percent drain"
for seed in "${seeds[@]}"; do
  drain=$("$hpdsmt" build "$input" -o "$out/s$seed.hmt" --seed "$seed" -q --json "${build_args[@]}" |
    python3 -c "import json, sys; print(json.load(sys.stdin)['drain_triangles'])")
  for n in 148 388 736; do
    row_shape=()
    if [ "${ROW_SHAPES:-0}" = 1 ]; then
      case $n in
        148) row_shape=(--min-angle 33.58 --max-aspect 2.24) ;;
        388) row_shape=(--min-angle 34.24 --max-aspect 2.38) ;;
        736) row_shape=(--min-angle 30.04 --max-aspect 2.96) ;;
      esac
    fi
    "$hpdsmt" extract "$out/s$seed.hmt" -o "$out/s${seed}_$n.off" --triangles "$n" "${extract_args[@]}" \
      "${row_shape[@]}" > /dev/null
    "$hpdsmt" stats "$out/s${seed}_$n.off" --reference "$input" --json | python3 -c "
import json, sys
s = json.load(sys.stdin)
print($seed, $n, s['triangles'], round(s['min_angle']['min'], 2), round(s['aspect_ratio']['max'], 3),
      round(s['hausdorff']['max'], 3), $drain)"
  done
done
