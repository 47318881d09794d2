#!/usr/bin/env bash
# The core alone: builds and tests with -Dauto_features=disabled (a C compiler,
# meson and libm; no tools, no Python, no C++), then checks that installing it
# installs only the library, its headers and its .pc. Then the same core built
# with -Dsimd=disabled, the scalar path alone (what other architectures build),
# and its tests.
set -euo pipefail
cd "$(dirname "$0")/.."
# The library's sources and flags are the full build's (build-test), which runs
# every test, these included, on every ISA: here the slowest tests, a minute each
# of which goes to making elliptical models or to long-double references, are left
# out of both builds (about 240 of 410 s of tests each), and every other test runs.
slow_tests=" test_stability test_gradient test_furnace_ellipse test_power_energy test_power fuzz-corpus-eval-gradient "
# Every test of build folder $1 but slow_tests (and, with $2, but suite $2's).
core_tests() {
  meson test -C "$1" --list ${2:+--no-suite "$2"} 2>/dev/null | sed -n 's|^[^ ]* / ||p' |
    while read -r name; do [[ "$slow_tests" == *" $name "* ]] || echo "$name"; done
}
build=build-core
[ -d "$build" ] || meson setup "$build" -Dauto_features=disabled -Dwerror=true
meson compile -C "$build" -j 2
# Each test once, on the dispatched path: the per-ISA reruns of the same code are
# the full build's (scripts/run-tests.sh).
mapfile -t tests < <(core_tests "$build" isa-rerun)
meson test -C "$build" --num-processes 2 --print-errorlogs --no-suite isa-rerun "${tests[@]}"

root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
meson install -C "$build" --destdir "$root" --quiet
unexpected=$(cd "$root" && find . \( -type f -o -type l \) | grep -Ev \
  '/lib/([^/]+/)?(libmarschner\.so(\.[0-9]+)*|pkgconfig/marschner\.pc)$|/include/marschner/[a-z_]+\.h$' || true)
if [ -n "$unexpected" ]; then
  echo "run-core.sh: the core install holds more than the library, headers and .pc:" >&2
  echo "$unexpected" >&2
  exit 1
fi
echo "run-core.sh: core-only build, tests and install are fine"

scalar=build-core-scalar
[ -d "$scalar" ] || meson setup "$scalar" -Dauto_features=disabled -Dwerror=true -Dsimd=disabled
meson compile -C "$scalar" -j 2
# A scalar-only library holds no kernel table (kernels.h's simd_kernels_<isa>).
lib="$scalar/libmarschner/libmarschner.so"
symbols=$(nm "$lib")
if grep -Eq ' simd_kernels_(sse2|avx2|avx512)$' <<<"$symbols"; then
  echo "run-core.sh: $lib was built with -Dsimd=disabled but holds vector kernels" >&2
  exit 1
fi
mapfile -t tests < <(core_tests "$scalar")
meson test -C "$scalar" --num-processes 2 --print-errorlogs "${tests[@]}"
echo "run-core.sh: the scalar-only build (-Dsimd=disabled) and its tests are fine"
