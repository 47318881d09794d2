#!/usr/bin/env bash
# The hardening configurations, each in a build folder of its own:
#   1. valgrind memcheck over every compiled test of the normal build (build-test),
#   2. AddressSanitizer + UndefinedBehaviorSanitizer (gcc) over the same tests,
#   3. ThreadSanitizer (gcc) over the threads suite,
#   4. every libFuzzer target (clang, with ASan + UBSan) for FUZZ_SECONDS each,
#      starting from its committed corpus.
# Expects scripts/install-deps.sh to have run (scripts/run-tests.sh runs it first).
# FUZZ_SECONDS (default 45) bounds each fuzzer's run; 0 skips fuzzing.
set -euo pipefail
cd "$(dirname "$0")/.."

fuzz_seconds=${FUZZ_SECONDS:-45}
jobs=(-j 2)
# Sanitizers stop at the first report, and UB is an error, not a warning.
sanitize_args=(-Dconsumer_rust=disabled -Dabi_check=disabled)
no_recover=-fno-sanitize-recover=all

step() { printf '\n=== %s (at %d s)\n' "$*" "$SECONDS"; }
# A failing configuration is reported and the others still run; the script
# fails at the end if any did.
failed=()

step "valgrind memcheck (build-test)"
[ -d build-test ] || meson setup build-test -Dwerror=true -Dabi_check=enabled -Dconsumer_rust=enabled
meson compile -C build-test "${jobs[@]}"
# Every test of the valgrind setup but these: test_exit_roots, test_frame,
# test_longitudinal and test_vmath check against long double, which valgrind computes in double only; test_energy_integral,
# fit_statistics, fit_traced, the furnace and the power integrals' tests need
# minutes each under memcheck (the furnace 28 s, the power test 16 s natively).
# All run under ASan + UBSan below.
valgrind_skip=" test_exit_roots test_frame test_longitudinal test_vmath test_energy_integral fit_statistics fit_traced test_furnace test_power test_power_energy tables_hostile "
valgrind_tests=()
while read -r name; do
  [[ "$valgrind_skip" == *" $name "* ]] || valgrind_tests+=("$name")
done < <(meson test -C build-test --setup valgrind --list 2>/dev/null | sed -n 's|^[^ ]* / ||p')
meson test -C build-test --setup valgrind --print-errorlogs "${valgrind_tests[@]}" ||
  failed+=(valgrind)

# gcc links its sanitizer runtimes into the shared library itself, so the library
# keeps -Wl,--no-undefined and needs no package beyond gcc; clang is kept for
# libFuzzer, which only it has.
step "AddressSanitizer + UndefinedBehaviorSanitizer, gcc (build-asan)"
[ -d build-asan ] || CC=gcc CXX=g++ meson setup build-asan "${sanitize_args[@]}" -Dwerror=true \
    -Db_sanitize=address,undefined \
    "-Dc_args=$no_recover -fsanitize=float-cast-overflow" \
    "-Dcpp_args=$no_recover -fsanitize=float-cast-overflow"
meson compile -C build-asan "${jobs[@]}"
meson test -C build-asan --setup asan --print-errorlogs || failed+=(asan)

step "ThreadSanitizer, gcc (build-tsan)"
[ -d build-tsan ] || CC=gcc CXX=g++ meson setup build-tsan "${sanitize_args[@]}" -Dwerror=true \
    -Db_sanitize=thread "-Dc_args=$no_recover" "-Dcpp_args=$no_recover"
# Only the threads suite runs here, so only its program is built.
meson compile -C build-tsan "${jobs[@]}" shared-model
meson test -C build-tsan --no-rebuild --setup tsan --suite threads --print-errorlogs ||
  failed+=(tsan)

finish() {
  echo "hardening finished in $SECONDS s"
  if [ ${#failed[@]} -gt 0 ]; then
    echo "hardening: FAILED: ${failed[*]}" >&2
    exit 1
  fi
  echo "hardening: every configuration passed"
  exit 0
}

if [ "$fuzz_seconds" = 0 ]; then
  step "fuzzing skipped (FUZZ_SECONDS=0)"
  finish
fi

step "libFuzzer, clang with ASan + UBSan (build-fuzz), ${fuzz_seconds} s a target"
# clang links its sanitizer runtimes into executables only: the shared library is
# left with undefined sanitizer symbols, hence -Db_lundef=false. No -Dwerror here:
# clang warns inside OpenEXR's headers, which are not the project's to fix.
[ -d build-fuzz ] || CC=clang CXX=clang++ meson setup build-fuzz "${sanitize_args[@]}" \
    -Db_sanitize=address,undefined -Db_lundef=false "-Dc_args=$no_recover" \
    "-Dcpp_args=$no_recover" -Dfuzzing=enabled
# Every fuzz-NAME executable of tests/fuzz/meson.build, as "NAME PATH" lines.
fuzzers=$(meson introspect build-fuzz --targets | python3 -c '
import json, sys
for t in json.load(sys.stdin):
    name = t["name"]
    if t["type"] == "executable" and name.startswith("fuzz-") \
            and not name.startswith("fuzz-replay-"):
        print(name[len("fuzz-"):], t["filename"][0])')
[ -n "$fuzzers" ] || { echo "no fuzz target built"; exit 1; }
# shellcheck disable=SC2046
meson compile -C build-fuzz "${jobs[@]}" $(echo "$fuzzers" | sed 's/^\([^ ]*\) .*/fuzz-\1/')

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
while read -r name exe; do
  fuzzer=fuzz-$name
  corpus=tests/fuzz/corpus/$name
  [ -d "$corpus" ] || { echo "$fuzzer: no corpus folder $corpus"; failed+=("$fuzzer"); continue; }
  mkdir -p "$work/$name/new" "$work/$name/artifacts"
  # New inputs go to a scratch folder; the committed corpus is only read. The
  # memory limit leaves room for OpenEXR, which allocates what a header's
  # attribute sizes claim (up to 2 GiB) before finding the file too short.
  if "$exe" -max_total_time="$fuzz_seconds" -timeout=10 -rss_limit_mb=4096 \
      -print_final_stats=1 -artifact_prefix="$work/$name/artifacts/" \
      "$work/$name/new" "$corpus" < /dev/null > "$work/$name/log" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$name/log")
    echo "$fuzzer: ${runs:-?} inputs in ${fuzz_seconds} s, no finding"
  else
    failed+=("$fuzzer")
    echo "$fuzzer: FINDING"
    grep -v '^#[0-9]' "$work/$name/log" | head -n 40
    for artifact in "$work/$name/artifacts"/*; do
      [ -f "$artifact" ] || continue
      echo "input $(basename "$artifact") ($(wc -c < "$artifact") bytes), base64:"
      base64 -w 76 "$artifact"
    done
  fi
done <<< "$fuzzers"
finish
