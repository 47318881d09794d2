#!/usr/bin/env bash
# The main job: installs what is needed (scripts/install-deps.sh main: the
# compilers, meson, OpenEXR, Ceres and matplotlib; no test or hardening tool),
# builds the library and the tools without the tests, fits the model to the
# bundled measured table (data/brown-fiber.csv) and prints the fit's report, then
# S and its lobes for the default fiber. Arguments go to marschner-eval.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh main
[ -d build ] || meson setup build -Dtests=false
meson compile -C build
# Unweighted: the model's own error against the traced fiber is far above the
# table's Monte Carlo sigma, which would make the fit chase the smallest values
# (docs/fit.md, "The bundled table").
./build/tools/marschner-fit/marschner-fit data/brown-fiber.csv --weights none \
    --output build/brown-fiber-fit.json --plot build/brown-fiber-fit.png
echo
./build/tools/marschner-eval/marschner-eval "$@"
