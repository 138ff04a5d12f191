#!/usr/bin/env bash
# Builds step_loop against the release build's libraries (run from the
# repository's root after `cmake --build --preset release --target mpsquake`):
# build/release/bench/step_loop_python.
set -euo pipefail
here=$(dirname "$0")
mkdir -p build/release/bench
g++ -O3 -DNDEBUG -std=c++20 -ffp-contract=off -Iinclude "$here/step_loop.cpp" -o build/release/bench/step_loop_python \
    build/release/sim/libmpsquake_sim.a build/release/kernels/libmpsquake_kernels.a \
    -ltbb -ltomlplusplus -L/usr/lib/x86_64-linux-gnu/hdf5/serial -Wl,-rpath,/usr/lib/x86_64-linux-gnu/hdf5/serial -lhdf5
