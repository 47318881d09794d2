#!/usr/bin/env bash
# Installs, from Debian bookworm's packages, everything the build and the tests
# use. Run as root. Safe to run again.
set -euo pipefail

packages=(
  # the core and its tests
  gcc meson ninja-build pkg-config
  # the ABI baseline test, the C++17 header test, sanitizers, valgrind and fuzzing
  abigail-tools g++ clang libclang-rt-14-dev valgrind
)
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
