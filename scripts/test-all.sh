#!/usr/bin/env bash
# Installs what is missing, builds and runs the whole test suite:
#  1. release preset (SIMD kernels dispatched at run time): every CTest label
#     (unit, verification, long, package);
#  2. no-simd preset (scalar kernels only, the path of a CPU without SIMD):
#     unit tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
start=$(date +%s)
echo "== release build"
cmake --preset release >/dev/null
cmake --build --preset release
echo "== release tests"
(cd build/release && ctest --output-on-failure -j2 --timeout 1200)
echo "== no-simd build (scalar path)"
cmake --preset no-simd >/dev/null
cmake --build --preset no-simd
(cd build/no-simd && ctest --output-on-failure -j2 -L unit)
echo "== all suites passed in $(( $(date +%s) - start )) s"
