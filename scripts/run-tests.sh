#!/usr/bin/env bash
# Every test: installs what is needed, builds with warnings as errors, runs them.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# The ABI and second-language tests are required here, not skipped when a tool is missing.
[ -d build-test ] || meson setup build-test -Dwerror=true -Dabi_check=enabled -Dconsumer_rust=enabled
meson compile -C build-test
meson test -C build-test --print-errorlogs
# The same tests on the scalar path of the same library: MARSCHNER_ISA caps the
# vector kernels when a model is made (docs/simd.md), so every model these tests
# make evaluates item by item; the build without kernels runs in run-core.sh.
MARSCHNER_ISA=scalar meson test -C build-test --no-rebuild --print-errorlogs

# The Python bindings, built against the library above and installed into a venv
# that sees Debian's packages (Debian's python3 is externally managed).
bash scripts/python-venv.sh build-test
rc=0
# mitsuba comes from PyPI (python-venv.sh); here its tests fail, not skip, without it.
MARSCHNER_REQUIRE_MITSUBA=1 build-test/python-venv/bin/python -m pytest -p no:cacheprovider \
  bindings/python/tests || rc=$?
if [ "$rc" -eq 5 ]; then
  echo "run-tests.sh: pytest collected no tests from bindings/python/tests" >&2
  exit 1
fi
[ "$rc" -eq 0 ] || exit "$rc"

# The wheel of `pip install .` from a clean clone, tested installed with the clone gone.
bash scripts/run-wheel.sh
