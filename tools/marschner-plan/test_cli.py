#!/usr/bin/env python3
"""marschner-plan reads the example scenes, and refuses hostile scene files with a
message naming the file, the line and the problem: a key given twice, a NUL byte,
a hex float or nan, a directory, an over-long line.

usage: test_cli.py MARSCHNER_PLAN EXAMPLES_DIR WORKDIR
"""
import os
import shutil
import subprocess
import sys

plan, examples, work = (os.path.abspath(a) for a in sys.argv[1:4])
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = 0


def check(ok, what):
    global failures
    print(("ok: " if ok else "FAILED: ") + what)
    failures += not ok


scenes = sorted(os.path.join(examples, f) for f in os.listdir(examples) if f.endswith(".scene"))
r = subprocess.run([plan, *scenes], capture_output=True, text=True)
check(r.returncode == 0 and r.stdout.count("keeps") + r.stdout.count("features") >= len(scenes),
      f"the {len(scenes)} example scenes plan: exit {r.returncode} {r.stderr.strip()}")

# A fitted fiber's file in place of a scene's fiber ranges: its values are the plan's.
fit = os.path.join(work, "fit.json")
with open(fit, "w") as f:
    f.write('{"format": "marschner-params", "format_version": 1, "eta": 1.61, '
            '"sigma_a": [0.3, 0.5, 0.9], "glint_scale": 1.5}')
r = subprocess.run([plan, "--params", fit, scenes[0]], capture_output=True, text=True)
check(r.returncode == 0 and "1.61" in r.stdout, f"--params gives the scene its fiber: {r.stderr.strip()}")
r = subprocess.run([plan, "--params", os.path.join(work, "missing.json"), scenes[0]],
                   capture_output=True, text=True)
check(r.returncode == 1 and "missing.json" in r.stderr, f"--params missing (a failure, exit 1): {r.stderr.strip()}")

GOOD = "eta = 1.55\nsigma_a = 0.5 0.8 1.4\ntheta_i = -30..30\ntolerance = 0.01\n"


def refuses(name, content, *needles):
    path = os.path.join(work, name)
    with open(path, "wb") as f:
        f.write(content)
    r = subprocess.run([plan, path], capture_output=True, text=True)
    check(r.returncode != 0 and all(n in r.stderr for n in (name, *needles)),
          f"{name}: exit {r.returncode}, '{r.stderr.strip()}'")


refuses("twice.scene", (GOOD + "eta = 1.6\n").encode(), ":5:", "given twice")
refuses("tolerance-twice.scene", (GOOD + "tolerance = 0.1\n").encode(), "given twice")
refuses("nul.scene", (GOOD + "theta_r = 0\x00..10\n").encode(), ":5:", "NUL")
refuses("hex.scene", (GOOD + "floor = 0x1p-3\n").encode(), ":5:", "floor")
refuses("nan.scene", (GOOD + "phi = nan\n").encode(), ":5:", "phi")
refuses("long.scene", (GOOD + "# " + "x" * 5000 + "\n").encode(), ":5:", "longer")
os.mkdir(os.path.join(work, "dir.scene"))
r = subprocess.run([plan, os.path.join(work, "dir.scene")], capture_output=True, text=True)
check(r.returncode != 0 and "directory" in r.stderr, f"a directory: '{r.stderr.strip()}'")
shutil.rmtree(work)
print(f"test_cli: {failures} failed")
sys.exit(1 if failures else 0)
