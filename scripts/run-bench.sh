#!/usr/bin/env bash
# Error against run time: installs what is needed, builds optimised, runs
# marschner-bench on its workloads (with the traced fiber of data/brown-fiber.csv as the
# physical reference) and writes docs/bench/ (table, CSV, JSON, PNG).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
[ -d build-bench ] || meson setup build-bench --buildtype=release -Dtests=true
meson compile -C build-bench marschner-bench
mkdir -p docs/bench
./build-bench/tools/marschner-bench/marschner-bench --out docs/bench \
    --trace data/brown-fiber.csv --trace data/rough-circular.csv \
    --trace data/smooth-circular.csv --trace data/smooth-elliptical.csv \
    --scene examples/scenes/blond-backlit.scene --scene examples/scenes/dark-front.scene \
    --scene examples/scenes/mixed-head.scene "$@" | tee docs/bench/bench.txt
/usr/bin/python3 tools/marschner-bench/plot.py docs/bench/bench.json docs/bench/bench.png
./build-bench/tools/marschner-bench/marschner-bench --sampling | tee docs/bench/sampling.txt
