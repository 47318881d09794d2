#!/usr/bin/env bash
# Every test: installs what is needed, builds with warnings as errors, runs them.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# The ABI and second-language tests are required here, not skipped when a tool is missing.
[ -d build-test ] || meson setup build-test -Dwerror=true -Dabi_check=enabled -Dconsumer_rust=enabled
meson compile -C build-test
meson test -C build-test --print-errorlogs
