#!/usr/bin/env bash
# Builds and runs tests/package/consumer against mpsquake.
#   run_consumer.sh find_package BUILD_DIR SOURCE_DIR WORK_DIR
#   run_consumer.sh add_subdirectory BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
mode=$1 build=$2 src=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
if [ "$mode" = find_package ]; then
  cmake --install "$build" --prefix "$work/prefix" >/dev/null
  cmake -S "$src/tests/package/consumer" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
        -DUSE_FIND_PACKAGE=ON -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
else
  cmake -S "$src/tests/package/consumer" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
        -DUSE_FIND_PACKAGE=OFF -DMPSQUAKE_SOURCE="$src" -DMPSQUAKE_BUILD_SIM=OFF >/dev/null
fi
cmake --build "$work/build" -j2 >/dev/null
"$work/build/consumer"
