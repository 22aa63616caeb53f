#!/usr/bin/env bash
# The main job on the bundled default mesh: install, build (Release), then run hpdsmt on it.
# SPDX-License-Identifier: GPL-3.0-or-later
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh" "$root/build"
hpdsmt="$root/build/bin/hpdsmt"
mesh=${1:-$root/data/trefoil.off}
out="$root/out"
mkdir -p "$out"
echo "== hpdsmt info $mesh"
"$hpdsmt" info "$mesh"
echo "== hpdsmt stats $mesh"
"$hpdsmt" stats "$mesh"
"$hpdsmt" stats "$mesh" --json > "$out/stats.json"
echo "== hpdsmt sample $mesh -o $out/samples.ply"
"$hpdsmt" sample "$mesh" -o "$out/samples.ply"
echo "== hpdsmt build $mesh -o $out/model.hmt"
"$hpdsmt" build "$mesh" -o "$out/model.hmt"
echo "== wrote $out/stats.json, $out/samples.ply and $out/model.hmt"
