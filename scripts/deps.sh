#!/usr/bin/env bash
# Installs the Debian 12 packages mpsquake needs, only those missing.
#   deps.sh           everything: the program, the tests, the benchmarks
#   deps.sh program   the mpsquake program and its plots only (scripts/main-job.sh)
set -euo pipefail
# the program: compiler, build, libraries, and the plot scripts' Python modules
pkgs=(g++ cmake make libtbb-dev libeigen3-dev libxsimd-dev libhdf5-dev
      libtomlplusplus-dev libcli11-dev python3-numpy python3-matplotlib python3-h5py
      libsqlite3-dev libssl-dev libboost-dev  # campaigns: the store, content hashes, Sobol points
      libopenmpi-dev openmpi-bin             # campaigns across machines (mpirun)
      libnlopt-dev)                          # calibration: derivative-free searches
if [[ ${1:-all} != program ]]; then
  pkgs+=(catch2 libbenchmark-dev)  # tests/, bench/
  pkgs+=(calculix-ccx)  # bench/calculix: the CalculiX reference of wave-slope, tests/calculix
  pkgs+=(gfortran pkg-config)  # examples/fortran_host.f90 (the C API from Fortran), tests/package: a C consumer through mpsquake.pc
  # the Python module (sim/python), its tests (tests/python) and examples (examples/python)
  pkgs+=(python3-dev pybind11-dev python3-pytest python3-scipy python3-optuna)
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "deps: all present"
fi
