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

# The installed tools start without LD_LIBRARY_PATH and load the installed
# library (their run path is $ORIGIN/../libdir), from any prefix.
# A build without the tools (-Dtools=disabled, the core alone) installs none.
if [ ! -f "$build/tools/marschner-eval/marschner-eval" ]; then
  echo "installed tools: none (built without them)"
  exit 0
fi
bindir=$(dirname "$(find "$root" -name marschner-eval -type f | head -n 1)")
[ -x "$bindir/marschner-eval" ] || { echo "marschner-eval was not installed" >&2; exit 1; }
for tool in "$bindir"/marschner-*; do
  loaded=$(env -u LD_LIBRARY_PATH ldd "$tool" | awk '/libmarschner/ {print $3}')
  case "$loaded" in
    "") ;; # a tool without the library (marschner-trace)
    "$root"/*) ;;
    *) echo "$(basename "$tool") loads libmarschner from '$loaded', not the install" >&2; exit 1 ;;
  esac
done
env -u LD_LIBRARY_PATH "$bindir/marschner-eval" --sweep 0 | grep -q '^S     =' \
  || { echo "the installed marschner-eval does not run" >&2; exit 1; }
if [ -f "$build/tools/marschner-bench/marschner-bench" ]; then
  [ -x "$bindir/marschner-bench" ] || { echo "marschner-bench was not installed" >&2; exit 1; }
fi
# Every tool's help ends by naming the share folder of the install, and every
# docs/, examples/ and data/ path a help names is there.
share=$(env -u LD_LIBRARY_PATH "$bindir/marschner-eval" --help | sed -n 's/.* are installed in //p')
[ -n "$share" ] || { echo "marschner-eval --help names no share folder" >&2; exit 1; }
for f in README.md docs/fit.md docs/plan.md docs/tables.md docs/model.md data/brown-fiber.csv \
         data/README.md examples/scenes/blond-backlit.scene; do
  [ -f "$root$share/$f" ] || { echo "$share/$f was not installed" >&2; exit 1; }
done
for tool in "$bindir"/marschner-*; do
  help=$(env -u LD_LIBRARY_PATH "$tool" --help 2>&1 || true)
  grep -qF "are installed in $share" <<<"$help" \
    || { echo "$(basename "$tool") --help does not name $share" >&2; exit 1; }
  for f in $(grep -oE '(docs|data|examples)/[A-Za-z0-9_./-]*[A-Za-z0-9_]' <<<"$help" | sort -u); do
    [ -e "$root$share/$f" ] || { echo "$(basename "$tool") --help names $f, not in $share" >&2; exit 1; }
  done
done
echo "installed tools: $(ls "$bindir" | tr '\n' ' '); their help points to $share"
