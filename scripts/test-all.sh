#!/usr/bin/env bash
# Installs what is missing, builds and runs the whole test suite:
#  1. release preset (SIMD kernels dispatched at run time): every CTest label
#     (unit, verification, long, package, campaign: campaigns and calibration
#     end to end, run once here: they exercise no SIMD path of their own);
#  2. no-simd preset (scalar kernels only, the path of a CPU without SIMD):
#     unit tests;
#  3. asan-ubsan preset (address and undefined-behaviour sanitizers): the C API test and
#     program alone and the hostile cases (CTest label hostile: bad fields,
#     absurd sizes, signals at every phase, full disks, busy folders).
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
echo "== asan-ubsan build of the program (the hostile cases)"
cmake --preset asan-ubsan >/dev/null
cmake --build --preset asan-ubsan --target mpsquake test_capi  # test_capi: capi_unit is a hostile case too
(cd build/asan-ubsan && ctest --output-on-failure -j2 -L hostile)
echo "== all suites passed in $(( $(date +%s) - start )) s"
