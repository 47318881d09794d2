#!/usr/bin/env bash
# Rewrites the ABI baseline in abi/ from a fresh build of libmarschner with debug
# information. Run it, and commit abi/, in the same change as any change to the
# public ABI; it refuses an incompatible change that keeps the SONAME.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-abi
[ -d "$build" ] || meson setup "$build" --buildtype=debugoptimized -Ddebug=true \
    -Dauto_features=disabled -Dtests=false >/dev/null
meson compile -C "$build" -j 2 marschner >/dev/null
library=$(ls "$build"/libmarschner/libmarschner.so.*.*.* | head -n 1)
python3 tests/abi/abi_baseline.py update --library "$library" \
    --headers libmarschner/include/marschner --baseline-dir abi
