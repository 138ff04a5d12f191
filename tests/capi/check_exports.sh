#!/usr/bin/env bash
# The ABI surface of libmpsquake.so (CTest capi_exports): SONAME
# libmpsquake.so.1, and no defined dynamic symbol but the C API's mpsq_*
# (in version node MPSQ_1) and the node itself: the C++ library inside
# stays hidden, so it cannot clash with a host's own.
#   check_exports.sh LIBRARY
set -euo pipefail
lib=$1
soname=$(objdump -p "$lib" | awk '/SONAME/ {print $2}')
[[ $soname == libmpsquake.so.1 ]] || { echo "FAIL: SONAME is '$soname', expected libmpsquake.so.1"; exit 1; }
others=$(nm -D --defined-only "$lib" | awk '{print $3}' | grep -vE '^(mpsq_[a-z_0-9]+@@MPSQ_1|MPSQ_1)$' || true)
if [[ -n $others ]]; then
  echo "FAIL: exported besides the C API: $(echo "$others" | head -20 | tr '\n' ' ')"
  exit 1
fi
n=$(nm -D --defined-only "$lib" | grep -c ' mpsq_')
# every function the header declares is exported
missing=$(grep -oE 'MPSQ_API [^(]*\b(mpsq_[a-z_0-9]+)\(' "$(dirname "$0")/../../include/mpsquake/mpsquake.h" \
          | grep -oE 'mpsq_[a-z_0-9]+\($' | tr -d '(' | while read -r f; do
            nm -D --defined-only "$lib" | grep -q " $f@@MPSQ_1\$" || echo "$f"; done)
[[ -z $missing ]] || { echo "FAIL: declared in mpsquake.h but not exported: $missing"; exit 1; }
declared=$(grep -c '^MPSQ_API' "$(dirname "$0")/../../include/mpsquake/mpsquake.h")
[[ $declared -gt 0 && $declared -eq $n ]] || { echo "FAIL: $declared functions declared, $n exported"; exit 1; }
echo "ok: $lib: SONAME $soname, $n symbols, all mpsq_* in MPSQ_1, every declared function exported"
