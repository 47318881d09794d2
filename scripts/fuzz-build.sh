#!/usr/bin/env bash
# Configures and builds the libFuzzer targets (clang, ASan + UBSan) in build-fuzz
# and prints one "NAME EXECUTABLE" line per target of tests/fuzz/meson.build, for
# scripts/run-hardening.sh (fixed seeds and run counts) and scripts/fuzz-explore.sh
# (random seeds, longer). Needs clang and libclang-rt-14-dev
# (scripts/install-deps.sh hardening). Build output goes to stderr.
set -euo pipefail
cd "$(dirname "$0")/.."
no_recover=-fno-sanitize-recover=all
# clang links its sanitizer runtimes into executables only: the shared library is
# left with undefined sanitizer symbols, hence -Db_lundef=false. Warnings are
# errors: OpenEXR's headers are system includes (tools/tables/meson.build) and the
# kernels' "loop not vectorized" under UBSan is silenced where it arises
# (libmarschner/meson.build), so any warning left is the project's. Optimised
# (-O2, with debug info for the reports) as the library ships: the targets that
# make elliptical models are compute-bound.
[ -d build-fuzz ] || CC=clang CXX=clang++ meson setup build-fuzz -Dconsumer_rust=disabled \
    -Dabi_check=disabled -Dwerror=true -Db_sanitize=address,undefined -Db_lundef=false \
    -Dbuildtype=debugoptimized \
    "-Dc_args=$no_recover" "-Dcpp_args=$no_recover" -Dfuzzing=enabled >&2
# Every fuzz-NAME executable of tests/fuzz/meson.build, as "NAME PATH" lines.
fuzzers=$(meson introspect build-fuzz --targets | python3 -c '
import json, sys
for t in json.load(sys.stdin):
    name = t["name"]
    if t["type"] == "executable" and name.startswith("fuzz-") \
            and not name.startswith("fuzz-replay-"):
        print(name[len("fuzz-"):], t["filename"][0])')
[ -n "$fuzzers" ] || { echo "fuzz-build.sh: no fuzz target is configured in build-fuzz" >&2; exit 1; }
# shellcheck disable=SC2046
meson compile -C build-fuzz -j 2 $(echo "$fuzzers" | sed 's/^\([^ ]*\) .*/fuzz-\1/') >&2
echo "$fuzzers"
