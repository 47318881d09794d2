#!/usr/bin/env python3
"""marschner-trace's sizes and outputs: bin counts whose product (or the memory it
implies) is too large are refused before anything is allocated, with a message
and exit 2, never a crash; contradictory options are refused before any file is
made; and a run writes all of its outputs or none (an output it cannot make is
a failure, exit 1).

usage: test_cli.py MARSCHNER_TRACE WORKDIR
"""
import os
import shutil
import subprocess
import sys

trace, work = (os.path.abspath(a) for a in sys.argv[1:3])
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = 0


def check(ok, what):
    global failures
    print(("ok: " if ok else "FAILED: ") + what)
    failures += not ok


def run(*args):
    return subprocess.run([trace, "--quiet", "--threads", "1", *args], capture_output=True,
                          text=True, timeout=60)


out = os.path.join(work, "t.csv")
r = run("--phi-bins", "100000", "--theta-bins", "100000", out)
check(r.returncode == 2 and "bins" in r.stderr and not os.listdir(work),
      f"10^10 bins refused: exit {r.returncode}, {r.stderr.strip()}")
r = run("--phi-bins", "2000", "--theta-bins", "2000", "--theta-i", "0:10:200", out)
check(r.returncode == 2 and "GiB" in r.stderr and not os.listdir(work),
      f"memory beyond the limit refused: exit {r.returncode}, {r.stderr.strip()}")

# --lobes writes five files; one of them a directory: none is written.
os.mkdir(os.path.join(work, "t-TRT.csv"))
r = run("--rays", "2000", "--theta-bins", "4", "--phi-bins", "8", "--lobes", out)
left = sorted(os.listdir(work))
check(r.returncode == 1 and "t-TRT.csv" in r.stderr and left == ["t-TRT.csv"],
      f"a lobe output that is a directory: exit {r.returncode}, left {left}, {r.stderr.strip()}")
os.rmdir(os.path.join(work, "t-TRT.csv"))
r = run("--rays", "2000", "--theta-bins", "4", "--phi-bins", "8", "--lobes", out)
left = sorted(os.listdir(work))
check(r.returncode == 0 and left == ["t-P3.csv", "t-R.csv", "t-TRT.csv", "t-TT.csv", "t.csv"],
      f"--lobes writes the five files: {left}")
r = run("--rays", "2000", "/nonexistent/t.csv")
check(r.returncode == 1 and "/nonexistent" in r.stderr and ".tmp" not in r.stderr,
      f"a missing folder is named: {r.stderr.strip()}")

# N on the specular cone needs a smooth, untilted fiber: refused as contradictory
# flags before any temporary file is made (1.3 left OUTPUT.tmp-XXXXXX files, five
# with --lobes).
for flags in (["--tilt", "-3"], ["--roughness", "4"], ["--tilt", "-3", "--lobes"]):
    for name in ("n.csv", "n.exr"):
        r = run("--quantity", "N", *flags, os.path.join(work, name))
        left = sorted(f for f in os.listdir(work) if f.startswith("n"))
        check(r.returncode == 2 and "contradictory" in r.stderr and "--tilt" in r.stderr
              and not left, f"--quantity N {' '.join(flags)} {name}: exit {r.returncode}, "
              f"left {left}, {r.stderr.strip()}")
shutil.rmtree(work)
print(f"test_cli: {failures} failed")
sys.exit(1 if failures else 0)
