#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Builds and runs the sampling benchmark (bench/sampling_bench.cpp). Assumes ./build is
# configured (cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release). Writes the
# Google Benchmark JSON to bench/results/sampling.json; extra arguments go to the benchmark.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${BUILD_DIR:-build}"
ninja -C "$build_dir" sampling_bench
mkdir -p bench/results
cmd=("$build_dir/bench/sampling_bench" --benchmark_format=console
     --benchmark_out=bench/results/sampling.json --benchmark_out_format=json "$@")
echo "+ ${cmd[*]}"
"${cmd[@]}"
