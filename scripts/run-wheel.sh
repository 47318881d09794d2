#!/usr/bin/env bash
# The Python package as a user gets it. From a clean clone of the committed tree:
# `pip install .` and `pip wheel .` in bare venvs (no system site packages; the
# build dependencies come from the package index, as pip fetches them), the wheel
# installed into another bare venv, the clone deleted, then the Python suite run
# against the installed wheel, __version__ checked against the loaded library's,
# and `auditwheel show` asked for the wheel's platform tag.
# Usage: scripts/run-wheel.sh   (needs python3-venv and the package index)
# WHEEL_JUNIT_XML=FILE also writes the suite's results there (scripts/run-tests.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(mktemp -d "${TMPDIR:-/tmp}/marschner-wheel.XXXXXX")
trap 'rm -rf "$work"' EXIT
git clone --quiet --no-local . "$work/clone"
# The wheel's venvs are bare and get no mitsuba: tests/test_mitsuba.py skips here,
# saying so (scripts/run-tests.sh runs it, required, in the build's venv).
unset LD_LIBRARY_PATH PYTHONPATH MARSCHNER_REQUIRE_MITSUBA
pip_flags=(--quiet --disable-pip-version-check --retries 2 --timeout 60)

# The user's command, timed, in a bare venv.
/usr/bin/python3 -m venv "$work/user"
start=$(date +%s%N)
(cd "$work/clone" && "$work/user/bin/pip" install "${pip_flags[@]}" .)
install_ms=$(( ($(date +%s%N) - start) / 1000000 ))

# The wheel, and what auditwheel says of it.
/usr/bin/python3 -m venv "$work/build"
"$work/build/bin/pip" wheel "${pip_flags[@]}" --no-deps -w "$work/dist" "$work/clone"
wheel=$(echo "$work"/dist/marschner-*.whl)
"$work/build/bin/pip" install "${pip_flags[@]}" auditwheel patchelf
audit=$(PATH="$work/build/bin:$PATH" "$work/build/bin/auditwheel" show "$wheel" 2>&1)
tag=$(echo "$audit" | tr '\n' ' ' | grep -o 'platform tag: *"[^"]*"' | head -1 | grep -o 'manylinux[^"]*' || true)
if [ -z "$tag" ]; then
  echo "$audit" >&2
  echo "run-wheel.sh: auditwheel reports no manylinux tag for $(basename "$wheel")" >&2
  exit 1
fi

# The wheel holds the library, the extension and every Python file of the package
# (its modules, the extension's stub _native.pyi, py.typed).
python3 - "$wheel" "$work/clone/bindings/python/src" <<'PY'
import pathlib, sys, zipfile
names = set(zipfile.ZipFile(sys.argv[1]).namelist())
src = pathlib.Path(sys.argv[2])
want = {str(p.relative_to(src)) for p in src.rglob("*") if p.suffix in (".py", ".pyi", ".typed")}
missing = sorted(want - names)
extra = sorted(n for n in names if not n.startswith("marschner-") and n not in want
               and n != "marschner/_version.py" and not n.endswith(".so")
               and not n.endswith(".so.1"))
libs = sorted(n for n in names if ".so" in n)
assert not missing, f"the wheel lacks {missing} (bindings/python/meson.build lists the files)"
assert not extra, f"the wheel has unexpected files {extra}"
assert "marschner/libmarschner.so.1" in names and len(libs) == 2, libs
PY

# The suite, against the wheel installed, with the clone gone.
/usr/bin/python3 -m venv "$work/test"
"$work/test/bin/pip" install "${pip_flags[@]}" "$wheel[test,exr]"
mkdir -p "$work/suite"
cp -r "$work/clone/bindings/python/tests" "$work/clone/bindings/python/README.md" "$work/suite/"
rm -rf "$work/clone"
cd "$work/suite"
for venv in user test; do
  "$work/$venv/bin/python" - <<'PY'
import marschner, os
assert marschner.__version__ == marschner.library_version(), \
    (marschner.__version__, marschner.library_version())
assert marschner.BUNDLED_LIBRARY and "site-packages" in marschner.BUNDLED_LIBRARY
PY
done
start=$(date +%s%N)
rc=0
junit=()
[ -z "${WHEEL_JUNIT_XML:-}" ] || junit=(--junitxml="$WHEEL_JUNIT_XML")
"$work/test/bin/python" -m pytest -q -p no:cacheprovider "${junit[@]}" tests || rc=$?
tests_ms=$(( ($(date +%s%N) - start) / 1000000 ))
size=$(stat -c %s "$wheel")
echo "run-wheel.sh: $(basename "$wheel"): $size bytes, auditwheel: $tag;" \
     "pip install . took ${install_ms} ms; the suite took ${tests_ms} ms (exit $rc);" \
     "marschner $( "$work/test/bin/python" -c 'import marschner; print(marschner.__version__)')"
exit "$rc"
