#!/usr/bin/env bash
# The main job on the bundled defaults: installs what is needed, builds, and prints
# S and its lobes for the default fiber.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
[ -d build ] || meson setup build
meson compile -C build
./build/tools/marschner-eval/marschner-eval "$@"
