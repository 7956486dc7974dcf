#!/usr/bin/env bash
# Build and run the magnetics benchmark; its table goes to
# benchmarks/results/magnetics.txt.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
cmake --build "$build" --target magnetics_benchmark -j2
mkdir -p "$here/../results"
{
  echo "# benchmarks/magnetics, $(date -u +%Y-%m-%d), $(git -C "$here" rev-parse --short HEAD)"
  echo "# $(lscpu | grep 'Model name' | sed 's/  */ /g'), $(nproc) cores"
  "$build/benchmarks/magnetics_benchmark"
} | tee "$here/../results/magnetics.txt"
