#!/usr/bin/env bash
# The whole test suite: install, build (Release) and run every test, then rebuild the
# input-handling, MT and extraction tests under AddressSanitizer + UBSan and run them again.
# Environment: HPDSMT_DATA_DIR overrides the shared test meshes folder (default ../shared/data).
# SPDX-License-Identifier: GPL-3.0-or-later
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/install-deps.sh"
data_args=()
[ -n "${HPDSMT_DATA_DIR:-}" ] && data_args=(-DHPDSMT_DATA_DIR="$HPDSMT_DATA_DIR")

echo "== Release build and full test suite"
bash "$root/scripts/build.sh" "$root/build" "${data_args[@]}"
(cd "$root/build" && ctest --output-on-failure --parallel "$(nproc)")

echo "== AddressSanitizer + UBSan build of the input-handling, MT and extraction tests"
san="$root/build-sanitize"
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
[ -f "$san/CMakeCache.txt" ] || cmake -S "$root" -B "$san" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHPDSMT_SANITIZE=ON -DHPDSMT_BUILD_BENCH=OFF "${data_args[@]}" >/dev/null
cmake --build "$san" --parallel "$(nproc)" --target hpdsmt_io_tests hpdsmt_mesh_tests hpdsmt_cli_tests \
  hpdsmt_mt_tests hpdsmt_extract_tests
# The MT builds of the large data meshes run in the Release pass only (minutes under ASan).
(cd "$san" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --output-on-failure --parallel "$(nproc)" -L '^(io|mesh|cli|mt|extract)$' \
  -E 'BuildMtData|BuildMtRecovery|ExtractKitten|Bunny00Seed3')
