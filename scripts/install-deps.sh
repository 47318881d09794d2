#!/usr/bin/env bash
# Installs, from Debian bookworm's packages, what one or more jobs need. Run as
# root. Safe to run again.
# Usage: scripts/install-deps.sh [main] [tests] [hardening]   (no argument: all three)
#   main       builds the library and the tools and runs them (scripts/run-main.sh)
#   tests      runs the test suite (scripts/run-tests.sh installs main and tests)
#   hardening  sanitizers, valgrind, fuzzing (scripts/run-hardening.sh, .ci/run)
# Only the hardening packages pin libc6 to the archive's newest point release
# (valgrind depends on libc6-dbg, libclang-rt-14-dev on libc6-i386, each of the
# same version as libc6), so that only they can upgrade libc6 on a machine whose
# libc6 is older than the archive's; main and tests leave it as it is.
set -euo pipefail

groups=("$@")
[ ${#groups[@]} -gt 0 ] || groups=(main tests hardening)
packages=()
for group in "${groups[@]}"; do
  case "$group" in
    main) packages+=(
      # the core, and the reference model of marschner-bench (GCC's libquadmath)
      gcc meson ninja-build pkg-config
      # the tracer, the report and the table module (C++17, OpenEXR tables)
      g++ libopenexr-dev
      # the fit (tools/marschner-fit): Ceres Solver, found as a library beside glog
      # and Eigen; its --plot draws with matplotlib through /usr/bin/python3
      libceres-dev libgoogle-glog-dev libeigen3-dev python3 python3-matplotlib
    ) ;;
    tests) packages+=(
      # the Python bindings (bindings/python), their pictures and their tests
      python3-dev python3-venv python3-setuptools python3-wheel
      python3-cffi python3-numpy python3-pytest python3-pil
      # the check that i0e's committed coefficients are what their fit gives
      python3-mpmath
      # the ABI baseline test (abidw, abidiff)
      abigail-tools
      # Mitsuba 3's llvm_* variants (the wavefront plugin, marschner.mitsuba, and its
      # tests): Dr.Jit 1.5 needs an LLVM newer than bookworm's default 15, which aborts
      # on its code
      libllvm19
    )
      # The Rust consumer needs only rustc; Debian's (1.63 on bookworm) builds it. A
      # toolchain already on PATH (rustup's, say) is used as it is.
      command -v rustc >/dev/null 2>&1 || packages+=(rustc) ;;
    hardening) packages+=(
      # sanitizers (gcc's own), valgrind memcheck, libFuzzer (clang and its runtimes)
      valgrind clang libclang-rt-14-dev
    ) ;;
    *) echo "install-deps.sh: unknown group '$group' (main, tests, hardening)" >&2; exit 2 ;;
  esac
done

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
