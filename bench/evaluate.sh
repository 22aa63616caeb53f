#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The evaluation of §7 of the seed paper (issue 6), from a clean clone, in one command:
#   bash bench/evaluate.sh [--meshes bunny00,kitten,...] [--quick] [--aip auto|all|none] [--reuse-mt]
# installs what it needs (Debian packages, idempotent; as root), configures and builds
# hpdsmt and the peers tool (Release, in BUILD_DIR, default ./build), then runs
# bench/evaluate.py, which writes docs/results/: table1.csv, table1.md, timing.{md,csv},
# fig10.{png,md}, fig11.{png,md}, fig12_bunny00.png, evaluation.json. Intermediate meshes go to
# BUILD_DIR/eval. Options (passed to bench/evaluate.py, see its --help):
#   --meshes a,b     only these meshes (stems: bunny00 kitten fertility elephant spot ChineseDragon-10kv
#                    armadillo igea; ChineseDragon's two small holes are filled, --fill-holes, for every method)
#   --quick          skip the large meshes (armadillo; igea, whose build takes 3-7 min and ~1.5 GB)
#   --aip MODE       MeshLab AIP: auto (bunny00 only, default), all, none (minutes per mesh)
#   --reuse-mt       reuse the .hmt files of an earlier run in BUILD_DIR/eval (development only)
#   --no-param       skip the parametrization results (bench/param_figures.py, bench/param_aip.py),
#                    which otherwise follow: docs/results/param_*.{md,png}
# Environment: BUILD_DIR, HPDSMT_DATA_DIR (default ../shared/data), JOBS (ninja -j, default 2).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
build_dir="${BUILD_DIR:-build}"
command_line="bench/evaluate.sh $(printf '%q ' "$@")"

want_aip=1
want_param=1
eval_args=()
prev=""
for arg in "$@"; do
  if [ "$arg" = "--no-param" ]; then want_param=0; continue; fi
  eval_args+=("$arg")
  if [ "$prev" = "--aip" ] && [ "$arg" = "none" ]; then want_aip=0; fi
  case "$arg" in --aip=none) want_aip=0 ;; esac
  prev="$arg"
done

# -- packages ------------------------------------------------------------------------------
packages=(python3 python3-numpy python3-matplotlib)
[ "$want_aip" = 1 ] && packages+=(meshlab xvfb xauth)
bash scripts/install-deps.sh "${packages[@]}"
# -- build ---------------------------------------------------------------------------------
data_args=()
[ -n "${HPDSMT_DATA_DIR:-}" ] && data_args=(-DHPDSMT_DATA_DIR="$HPDSMT_DATA_DIR")
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "${data_args[@]}"
fi
ninja -C "$build_dir" -j "${JOBS:-2}" hpdsmt_cli hpdsmt_peers

# -- run -----------------------------------------------------------------------------------
# Debian's interpreter, which has the packages installed above (not a pyenv/venv python3 on PATH).
/usr/bin/python3 bench/evaluate.py --build-dir "$build_dir" --command "$command_line" "${eval_args[@]}"
if [ "$want_param" = 1 ]; then
  # The parametrization's results in docs/results/ (issue 7): drain maps and pictures, then
  # MeshLab AIP at the same base sizes (a few minutes per mesh; skipped with --aip none).
  /usr/bin/python3 bench/param_figures.py --build-dir "$build_dir"
  if [ "$want_aip" = 1 ]; then
    /usr/bin/python3 bench/param_aip.py --build-dir "$build_dir" --meshes kitten,fertility,elephant
  fi
fi
