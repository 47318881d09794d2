#!/usr/bin/env bash
# Installs, from Debian bookworm's packages, everything the build and the tests
# use. Run as root. Safe to run again.
set -euo pipefail

packages=(
  # the core and its tests
  gcc meson ninja-build pkg-config
  # the Python bindings (bindings/python), their pictures and their tests
  python3 python3-dev python3-venv python3-setuptools python3-wheel
  python3-cffi python3-numpy python3-pytest python3-matplotlib python3-pil
  # the tracer, the report and the table module (C++17, OpenEXR tables)
  g++ libopenexr-dev
  # the fit (tools/marschner-fit): Ceres Solver, found as a library beside glog and Eigen
  libceres-dev libgoogle-glog-dev libeigen3-dev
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
