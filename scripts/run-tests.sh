#!/usr/bin/env bash
# Every test: installs what is needed, builds with warnings as errors, runs them.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
[ -d build-test ] || meson setup build-test -Dwerror=true
meson compile -C build-test
meson test -C build-test --print-errorlogs
