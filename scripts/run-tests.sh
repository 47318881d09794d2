#!/usr/bin/env bash
# Every test: installs what is needed (scripts/install-deps.sh main tests), builds
# with warnings as errors and runs the meson suite, the Python suite in the build's
# venv and the installed wheel's suite (scripts/run-wheel.sh). Each suite runs even
# if one before it failed; the last line adds them up, "N passed, N failed,
# N skipped", and the exit status is non-zero if any test failed.
#
# The meson suite runs each test once, on the dispatched path, and the tests of
# vector code (suite 'isa', tests/meson.build) again on every narrower instruction
# set this CPU runs, through MARSCHNER_ISA; the slowest tests run in their fast
# form (.ci/run adds their full forms, `meson test --suite full`).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh main tests
# The ABI and second-language tests are required here, not skipped when a tool is missing.
[ -d build-test ] || meson setup build-test -Dwerror=true -Dabi_check=enabled -Dconsumer_rust=enabled
meson compile -C build-test
results=build-test/test-results
rm -rf "$results"
mkdir -p "$results"

meson_rc=0
meson test -C build-test --print-errorlogs || meson_rc=$?
cp build-test/meson-logs/testlog.json "$results/meson.json" 2>/dev/null || true
# Which instruction sets the tests of vector code ran on, from meson's log: the
# reruns NAME@ISA and test_vmath_ISA (a skip's first line says why).
python3 - "$results/meson.json" <<'PY' || true
import json, re, sys
by_isa = {}
for line in open(sys.argv[1]):
    t = json.loads(line)
    m = re.search(r"(?:@|test_vmath_)(scalar|sse2|avx2|avx512)$", t["name"])
    if m:
        r = by_isa.setdefault(m.group(1), {"ran": 0, "skipped": 0, "why": ""})
        if t["result"] == "SKIP":
            r["skipped"] += 1
            r["why"] = r["why"] or t["stdout"].strip().splitlines()[-1]
        else:
            r["ran"] += 1
for isa in ("scalar", "sse2", "avx2", "avx512"):
    r = by_isa.get(isa)
    if r:
        print(f"run-tests.sh: {isa}: {r['ran']} per-ISA tests ran, {r['skipped']} skipped"
              + (f" ({r['why']})" if r["skipped"] else ""))
PY

# The Python bindings, built against the library above and installed into a venv
# that sees Debian's packages (Debian's python3 is externally managed).
pytest_rc=0
if bash scripts/python-venv.sh build-test; then
  # mitsuba comes from PyPI (python-venv.sh); here its tests fail, not skip, without it.
  MARSCHNER_REQUIRE_MITSUBA=1 build-test/python-venv/bin/python -m pytest -p no:cacheprovider \
    --junitxml="$results/pytest.xml" bindings/python/tests || pytest_rc=$?
  if [ "$pytest_rc" -eq 5 ]; then
    echo "run-tests.sh: pytest collected no tests from bindings/python/tests" >&2
  fi
else
  pytest_rc=1
fi

# The wheel of `pip install .` from a clean clone, tested installed with the clone gone.
wheel_rc=0
WHEEL_JUNIT_XML="$PWD/$results/wheel.xml" bash scripts/run-wheel.sh || wheel_rc=$?

echo
echo "run-tests.sh: totals (meson exit $meson_rc, pytest exit $pytest_rc, wheel exit $wheel_rc)"
totals_rc=0
python3 scripts/test-totals.py "meson=$results/meson.json" "pytest=$results/pytest.xml" \
  "wheel=$results/wheel.xml" || totals_rc=$?
# A suite that failed outside its tests (a build, an install) fails the run too.
[ "$meson_rc" -eq 0 ] && [ "$pytest_rc" -eq 0 ] && [ "$wheel_rc" -eq 0 ] && [ "$totals_rc" -eq 0 ]
