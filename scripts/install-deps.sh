#!/usr/bin/env bash
# Installs, from Debian bookworm's packages, everything the build and the tests
# use. Run as root. Safe to run again.
set -euo pipefail

packages=(
  # the core and its tests
  gcc meson ninja-build pkg-config
  # the tracer, the report and the table module (C++17, OpenEXR tables)
  g++ libopenexr-dev
  # plots of the report (scripts/plot-compare.py)
  python3-numpy python3-matplotlib
)

export DEBIAN_FRONTEND=noninteractive
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
