#!/usr/bin/env bash
# Builds the Python package against the library in a meson build directory and
# installs it into BUILD_DIR/python-venv, a venv that also sees Debian's
# packages (cffi, numpy, matplotlib, pytest). Usage: scripts/python-venv.sh BUILD_DIR
# The optional openexr package (EXR output), mypy (the --strict check of
# tests/test_typing.py) and mitsuba (the Mitsuba 3 plugin, marschner.mitsuba) are
# added from PyPI when reachable.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=$(cd "${1:?usage: scripts/python-venv.sh BUILD_DIR}" && pwd)
venv="$build_dir/python-venv"
[ -x "$venv/bin/python" ] || /usr/bin/python3 -m venv --system-site-packages "$venv"
# Build dependencies come from Debian (no build isolation), nothing from an index.
MARSCHNER_BUILD_DIR="$build_dir" "$venv/bin/python" -m pip install --quiet \
  --no-build-isolation --no-deps --no-index --force-reinstall ./bindings/python
if ! "$venv/bin/python" -c 'import OpenEXR' 2>/dev/null; then
  "$venv/bin/python" -m pip install --quiet --retries 1 --timeout 30 openexr \
    || echo "python-venv.sh: openexr not installed; EXR output and its tests are skipped" >&2
fi
if ! "$venv/bin/python" -c 'import mypy' 2>/dev/null; then
  "$venv/bin/python" -m pip install --quiet --retries 1 --timeout 30 mypy \
    || echo "python-venv.sh: mypy not installed; tests/test_typing.py (mypy --strict) is" \
            "skipped" >&2
fi
if ! "$venv/bin/python" -c 'import mitsuba' 2>/dev/null; then
  "$venv/bin/python" -m pip install --quiet --retries 1 --timeout 60 mitsuba \
    || echo "python-venv.sh: mitsuba not installed; tests/test_mitsuba.py fails where" \
            "MARSCHNER_REQUIRE_MITSUBA=1 (scripts/run-tests.sh) and skips elsewhere" >&2
fi
