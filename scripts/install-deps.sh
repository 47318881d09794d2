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
  # the ABI baseline test, sanitizers, valgrind and fuzzing
  abigail-tools clang libclang-rt-14-dev valgrind
)
# Mitsuba 3's llvm_* variants (the wavefront plugin, marschner.mitsuba, and its tests):
# Dr.Jit 1.5 needs an LLVM newer than bookworm's default 15, which aborts on its code.
packages+=(libllvm19)
# The Rust consumer needs only rustc; Debian's (1.63 on bookworm) builds it. A
# toolchain already on PATH (rustup's, say) is used as it is.
command -v rustc >/dev/null 2>&1 || packages+=(rustc)

export DEBIAN_FRONTEND=noninteractive
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  apt-get update -qq
  # Wait for another apt run to let go of the lock rather than failing at once.
  apt-get install -o DPkg::Lock::Timeout=600 -y -qq --no-install-recommends "${missing[@]}"
fi
