#!/usr/bin/env bash
# The hardening configurations, each in a build folder of its own:
#   1. valgrind memcheck over every compiled test of the normal build (build-test),
#   2. AddressSanitizer + UndefinedBehaviorSanitizer (gcc) over the same tests,
#   3. ThreadSanitizer (gcc) over the threads suite,
#   4. every libFuzzer target (clang, with ASan + UBSan) from its committed corpus,
#      with a fixed seed for a fixed number of inputs, so that the verdict is the
#      same for the same commit (scripts/fuzz-explore.sh fuzzes with random seeds
#      for longer, to find what these runs cannot).
# Installs what it needs (scripts/install-deps.sh main tests hardening).
# FUZZ_RUNS (default below) is the number of inputs each fuzzer runs, 0 skips
# fuzzing; FUZZ_SEED (default 2) is libFuzzer's -seed.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh main tests hardening
# Inputs a target: 7 to 120 s each on one core of this machine under ASan + UBSan
# at -O2 (scripts/fuzz-build.sh), two targets at once, 3.5 minutes with the
# build. The targets that make models run a few inputs a second: an elliptical
# model in the cubic tabulates its TRT power when it is made (up to 26 s for one
# input here), so most of their time goes to replaying the committed corpus (the
# count includes it: params 277 inputs, eval-angles 174, eval-dirs 180,
# check-batch 134, eval-gradient 129, plan 112, sample 115, table-eval 109); the
# table readers run about 2 600 inputs a second. FUZZ_RUNS sets one count for
# every target (0 skips fuzzing).
declare -A fuzz_runs_of=([params]=1000 [eval-dirs]=300 [check-batch]=600
  [table-eval]=400 [eval-gradient]=200 [sample]=300 [eval-angles]=300
  [plan]=1200 [table-csv]=50000 [table-exr]=50000)
fuzz_runs=${FUZZ_RUNS:-}
fuzz_seed=${FUZZ_SEED:-2}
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
# test_longitudinal, test_trt_power and test_vmath_* check against long double,
# which valgrind computes in double only; test_energy_integral,
# fit_statistics, fit_traced, the furnaces, the power integrals' and the gradient's
# tests need minutes each under memcheck (natively: the furnace 28 s, the ellipse's
# 39 s, the power test 20 s, the gradient test 72 s and its fuzz corpus 25 s, both
# making elliptical models whose TRT power is tabulated at creation; under memcheck
# the gradient test ran past 6 minutes). For CI's time, test_plan and test_features
# (241 and 203 s under memcheck) and the fuzz corpora's replays (minutes each) too:
# the fuzzers' findings are ASan's and UBSan's. All run under ASan + UBSan below.
valgrind_skip=" test_exit_roots test_frame test_longitudinal test_trt_power test_vmath test_vmath_sse2 test_vmath_avx2 test_vmath_avx512 test_energy_integral fit_statistics fit_traced test_furnace test_furnace_ellipse test_power test_power_energy test_gradient test_plan test_features tables_hostile "
valgrind_tests=()
while read -r name; do
  [[ "$valgrind_skip" == *" $name "* || "$name" == fuzz-corpus-* ]] || valgrind_tests+=("$name")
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

# One line a fuzzer, PASS or FAIL, for the totals of .ci/run (scripts/test-totals.py).
fuzz_results=build-results/fuzz.txt
mkdir -p build-results
rm -f "$fuzz_results"
if [ "$fuzz_runs" = 0 ]; then
  step "fuzzing skipped (FUZZ_RUNS=0)"
  echo "SKIP fuzzing (FUZZ_RUNS=0)" > "$fuzz_results"
  finish
fi

step "libFuzzer, clang with ASan + UBSan (build-fuzz), a fixed number of inputs a target from seed ${fuzz_seed}"
fuzzers=$(bash scripts/fuzz-build.sh) || { failed+=(fuzz-build); echo "FAIL fuzz-build" > "$fuzz_results"; finish; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# One target: its verdict and report go to $work/NAME/{verdict,report}.
fuzz_one() {
  local name=$1 exe=$2 corpus=tests/fuzz/corpus/$1 runs begin ran
  mkdir -p "$work/$name/new" "$work/$name/artifacts"
  if [ ! -d "$corpus" ]; then
    echo "fuzz-$name: no corpus folder $corpus" > "$work/$name/report"
    echo FAIL > "$work/$name/verdict"
    return
  fi
  # A fixed seed and a fixed number of inputs: the same commit fuzzes the same
  # inputs on every run and machine, whatever the load (a wall-clock budget would
  # not). New inputs go to a scratch folder; the committed corpus is only read.
  # The memory limit leaves room for OpenEXR, which allocates what a header's
  # attribute sizes claim (up to 2 GiB) before finding the file too short; the
  # time limit is for one input, several times the slowest input's time here.
  runs=${fuzz_runs:-${fuzz_runs_of[$name]:-1000}}
  begin=$SECONDS
  if "$exe" -seed="$fuzz_seed" -runs="$runs" -timeout=180 -rss_limit_mb=4096 \
      -print_final_stats=1 -artifact_prefix="$work/$name/artifacts/" \
      "$work/$name/new" "$corpus" < /dev/null > "$work/$name/log" 2>&1; then
    ran=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$name/log")
    echo "fuzz-$name: ${ran:-?} inputs from seed $fuzz_seed in $((SECONDS - begin)) s, no finding" \
      > "$work/$name/report"
    echo PASS > "$work/$name/verdict"
    return
  fi
  {
    echo "fuzz-$name: FINDING (seed $fuzz_seed; bash scripts/fuzz-explore.sh explains how to keep it)"
    grep -v '^#[0-9]' "$work/$name/log" | head -n 40
    for artifact in "$work/$name/artifacts"/*; do
      [ -f "$artifact" ] || continue
      echo "input $(basename "$artifact") ($(wc -c < "$artifact") bytes), base64:"
      base64 -w 76 "$artifact"
    done
  } > "$work/$name/report"
  echo FAIL > "$work/$name/verdict"
}
# Two lanes, one a core, each taking the next target from one queue, the longest
# first (about the seconds each took here, fuzz_seconds_of), so that neither lane
# ends long after the other; each target's inputs and verdict stay the same.
# Reports print in the targets' order.
declare -A fuzz_seconds_of=([plan]=26 [sample]=25 [eval-dirs]=21 [eval-angles]=20
  [check-batch]=15 [table-eval]=15 [table-exr]=14 [table-csv]=13 [eval-gradient]=10
  [params]=7)
names=() exes=()
while read -r name exe; do names+=("$name"); exes+=("$exe"); done <<< "$fuzzers"
mapfile -t order < <(for k in "${!names[@]}"; do
  echo "${fuzz_seconds_of[${names[k]}]:-0} $k"; done | sort -rn | cut -d' ' -f2)
echo 0 > "$work/next"
for lane in 0 1; do
  (while :; do
    k=$(flock "$work/next" sh -c 'read -r i < "$1"; echo $((i + 1)) > "$1"; echo "$i"' \
      sh "$work/next")
    [ "$k" -lt "${#order[@]}" ] || break
    fuzz_one "${names[order[k]]}" "${exes[order[k]]}"
  done) &
done
wait
for name in "${names[@]}"; do
  cat "$work/$name/report" 2>/dev/null || echo "fuzz-$name: no report"
  verdict=$(cat "$work/$name/verdict" 2>/dev/null || echo FAIL)
  echo "$verdict fuzz-$name" >> "$fuzz_results"
  [ "$verdict" = PASS ] || failed+=("fuzz-$name")
done
finish
