#!/usr/bin/env bash
# Exploratory fuzzing, to run before each release (and whenever a fuzz target or
# what it reaches changes): every libFuzzer target of tests/fuzz from its committed
# corpus with a random seed, for SECONDS each (default 20), under ASan + UBSan.
# CI does not run this: .ci/run's fuzzing (scripts/run-hardening.sh) uses fixed
# seeds and run counts so that its verdict depends on the commit alone.
#
# Usage: scripts/fuzz-explore.sh [--merge] [SECONDS [TARGET...]]
#   --merge  afterwards adds to tests/fuzz/corpus/<target>/ the new inputs that
#            reach new coverage (libFuzzer's -merge=1), to be committed
# A finding (a crash, a broken requirement, a leak, a timeout) is kept in
# build-fuzz/explore/<target>/artifacts/ and printed with its seed and base64.
# Fix it, then put the input into tests/fuzz/corpus/<target>/ (named by its
# sha1sum, as libFuzzer names inputs): the corpus replay test fuzz-corpus-<target>
# runs it in every build from then on, and CI's fixed-seed runs start from it.
set -euo pipefail
cd "$(dirname "$0")/.."
merge=0
if [ "${1:-}" = --merge ]; then merge=1; shift; fi
seconds=${1:-20}
shift || true
bash scripts/install-deps.sh main tests hardening
fuzzers=$(bash scripts/fuzz-build.sh)
if [ $# -gt 0 ]; then
  wanted=" $* "
  fuzzers=$(while read -r name exe; do
    [[ "$wanted" == *" $name "* ]] && echo "$name $exe"; done <<< "$fuzzers")
  [ -n "$fuzzers" ] || { echo "fuzz-explore.sh: no such target: $*" >&2; exit 2; }
fi

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
findings=0
while read -r name exe; do
  corpus=tests/fuzz/corpus/$name
  out=build-fuzz/explore/$name
  mkdir -p "$out/new" "$out/artifacts"
  # -seed=0: libFuzzer draws a seed and prints it ("Seed: N"), so that a finding
  # can be replayed with -seed=N.
  if "$exe" -seed=0 -max_total_time="$seconds" -timeout=180 -rss_limit_mb=4096 \
      -print_final_stats=1 -artifact_prefix="$out/artifacts/" \
      "$out/new" "$corpus" < /dev/null > "$out/log" 2>&1; then
    result="no finding"
  else
    result=FINDING
    findings=$((findings + 1))
  fi
  seed=$(sed -n 's/.*Seed: \([0-9]*\).*/\1/p' "$out/log" | head -n 1)
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/log")
  echo "fuzz-$name: ${runs:-?} inputs in $seconds s from seed ${seed:-?}: $result"
  if [ "$result" = FINDING ]; then
    grep -v '^#[0-9]' "$out/log" | head -n 40
    for artifact in "$out/artifacts"/*; do
      [ -f "$artifact" ] || continue
      echo "input $artifact ($(wc -c < "$artifact") bytes), base64:"
      base64 -w 76 "$artifact"
    done
  elif [ "$merge" = 1 ]; then
    before=$(ls "$corpus" | wc -l)
    "$exe" -merge=1 "$corpus" "$out/new" > "$out/merge.log" 2>&1
    echo "fuzz-$name: corpus $before -> $(ls "$corpus" | wc -l) inputs"
  fi
done <<< "$fuzzers"
echo "fuzz-explore.sh: $findings target(s) with a finding"
[ "$findings" -eq 0 ]
