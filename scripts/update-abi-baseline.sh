#!/usr/bin/env bash
# Rewrites the ABI baseline in abi/ from a fresh build of libmarschner with debug
# information. Run it, and commit abi/, in the same change as any change to the
# public ABI; it refuses an incompatible change that keeps the SONAME.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-abi
[ -d "$build" ] || meson setup "$build" --buildtype=debugoptimized -Ddebug=true \
    -Dauto_features=disabled -Dtests=false >/dev/null
meson compile -C "$build" -j 2 marschner > "$build/compile.log" 2>&1 ||
  { cat "$build/compile.log"; echo "update-abi-baseline.sh: the library did not build" >&2; exit 1; }
library=$(meson introspect "$build" --targets | python3 -c '
import json, sys
print(next(t["filename"][0] for t in json.load(sys.stdin)
           if t["name"] == "marschner" and t["type"] == "shared library"))')
python3 tests/abi/abi_baseline.py update --library "$library" \
    --headers libmarschner/include/marschner --baseline-dir abi
