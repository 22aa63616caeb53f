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
# Three uniform meshes by triangle budget and a magnifying lens at the finest resolution over
# the coarsest of them (the lens sphere is placed for the default trefoil; another mesh gets
# none), each with its Table 1 measures against the input.
for n in 400 700 1000; do
  echo "== hpdsmt extract $out/model.hmt -o $out/uniform_$n.ply --triangles $n"
  "$hpdsmt" extract "$out/model.hmt" -o "$out/uniform_$n.ply" --triangles "$n"
  "$hpdsmt" stats "$out/uniform_$n.ply" --reference "$mesh"
done
# The best-shaped front the shape search finds within 15 % of 700 triangles, with no larger
# Hausdorff distance to the input than the uniform front's.
echo "== hpdsmt extract $out/model.hmt -o $out/shaped_700.ply --triangles 700 --shape-search --mesh $mesh"
"$hpdsmt" extract "$out/model.hmt" -o "$out/shaped_700.ply" --triangles 700 --shape-search --mesh "$mesh"
"$hpdsmt" stats "$out/shaped_700.ply" --reference "$mesh"
# The front within 15 % of 700 triangles closest to the input that the distance search finds,
# no worse shaped than the uniform front.
echo "== hpdsmt extract $out/model.hmt -o $out/near_700.ply --triangles 700 --distance-search --mesh $mesh"
"$hpdsmt" extract "$out/model.hmt" -o "$out/near_700.ply" --triangles 700 --distance-search --mesh "$mesh"
"$hpdsmt" stats "$out/near_700.ply" --reference "$mesh"
if [ "$mesh" = "$root/data/trefoil.off" ]; then
  echo "== hpdsmt extract $out/model.hmt -o $out/lens.ply --triangles 400 --lens-sphere 2,0,0,1.2 --lens-radius 0.01"
  "$hpdsmt" extract "$out/model.hmt" -o "$out/lens.ply" --triangles 400 --lens-sphere 2,0,0,1.2 --lens-radius 0.01
  "$hpdsmt" stats "$out/lens.ply" --reference "$mesh"
fi
echo "== wrote $out/stats.json, $out/samples.ply, $out/model.hmt and the extracted meshes in $out"
