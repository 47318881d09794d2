#!/usr/bin/env bash
# The core on aarch64, the scalar path (the vector kernels are x86-64 only):
# installs Debian's cross compiler and qemu-user, cross-builds the core with
# -Dauto_features=disabled -Dwerror=true in build-aarch64 and runs its tests under
# qemu. Emulation is 20 to 60 times slower than native: with no arguments it runs
# the tests that take under a few seconds natively; name tests to run others
# (`bash scripts/run-aarch64.sh test_furnace`). Not part of CI. Run as root.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(gcc-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user meson ninja-build pkg-config)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}"
fi

build=build-aarch64
cross=$(mktemp)
trap 'rm -f "$cross"' EXIT
cat > "$cross" <<'INI'
[binaries]
c = 'aarch64-linux-gnu-gcc'
ar = 'aarch64-linux-gnu-ar'
strip = 'aarch64-linux-gnu-strip'
exe_wrapper = ['qemu-aarch64', '-L', '/usr/aarch64-linux-gnu']

[host_machine]
system = 'linux'
cpu_family = 'aarch64'
cpu = 'aarch64'
endian = 'little'
INI
[ -d "$build" ] || meson setup "$build" --cross-file "$cross" -Dauto_features=disabled -Dwerror=true
meson compile -C "$build"
tests=("$@")
if [ ${#tests[@]} -eq 0 ]; then
  tests=(test_r_lobe test_continuity test_bad_input test_batch test_check_batch test_version
         test_kajiya_kay test_gradient test_features test_plan test_params_1_3 test_simd
         test_vmath test_frame test_longitudinal test_normal test_table_simd test_symmetry
         vectors-c threads-shared-model fuzz-corpus-eval-angles fuzz-corpus-eval-dirs
         fuzz-corpus-sample fuzz-corpus-table-eval)
fi
meson test -C "$build" --no-rebuild --num-processes 1 --timeout-multiplier 40 --print-errorlogs "${tests[@]}"
echo "run-aarch64.sh: the core's tests named pass on aarch64 under qemu"
