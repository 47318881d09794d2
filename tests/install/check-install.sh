#!/usr/bin/env bash
# Installs the build into a scratch root, then builds tests/install/consumer.c
# with nothing but the installed header and `pkg-config marschner`, and runs it.
# Usage: check-install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
meson install -C "$build" --destdir "$root" --quiet
pc=$(dirname "$(find "$root" -name marschner.pc | head -n 1)")
[ -n "$pc" ] || { echo "marschner.pc was not installed" >&2; exit 1; }
export PKG_CONFIG_PATH=$pc PKG_CONFIG_SYSROOT_DIR=$root
libdir=$(pkg-config --variable=libdir marschner) # sysroot-prefixed already
# Only the public headers may be reachable: the consumer sees no source tree.
cc -std=c99 -Wall -Wextra -Werror -pedantic -o "$root/consumer" "$src/tests/install/consumer.c" \
  -iquote "$src/tests" $(pkg-config --cflags --libs marschner) -lm
readelf -d "$libdir/libmarschner.so" | grep -q 'SONAME.*libmarschner\.so\.1\]' \
  || { echo "installed soname is not libmarschner.so.1" >&2; exit 1; }
LD_LIBRARY_PATH=$libdir "$root/consumer"
