#!/usr/bin/env python3
"""marschner-bench reads a traced table through tools/tables, every bin of it
(1.3 parsed the CSV itself and stopped at 8192 bins without a word; it read no
EXR), and writes bench.csv and bench.json both or neither: with the file size
limited to 8192 bytes bench.csv fits and bench.json does not, and both earlier
files must stay as they were (1.3 renamed bench.csv into place before it opened
bench.json).

usage: test_cli.py MARSCHNER_BENCH MARSCHNER_TRACE WORKDIR exr|csv
(the last: the table format, EXR where this build has OpenEXR)
"""
import os
import resource
import shutil
import signal
import subprocess
import sys

bench, trace, work = (os.path.abspath(a) for a in sys.argv[1:4])
ext = sys.argv[4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = 0


def check(ok, what):
    global failures
    print(("ok: " if ok else "FAILED: ") + what)
    failures += not ok


# 60 x 72 bins at two incident directions: 8640 bins, in EXR (1.3's bench read
# CSV only) where the build has OpenEXR.
table = os.path.join(work, "wide." + ext)
r = subprocess.run([trace, "--rays", "2000", "--theta-bins", "60", "--phi-bins", "72",
                    "--theta-i", "-30,30", "--tilt", "-3", "--roughness", "5", "--quiet",
                    "--threads", "1", table], capture_output=True, text=True)
check(r.returncode == 0, f"the traced table: {r.stderr.strip()}")

out = os.path.join(work, "out")
os.makedirs(out)
old = {name: f"the {name} of an earlier run\n".encode() for name in ("bench.csv", "bench.json")}
for name, text in old.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(text)


def limit():
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (8192, 8192))


# One table row (--tables, named as given): the tables at 1e-2 and 1e-3 take most
# of a full run's time.
r = subprocess.run([bench, "--repeats", "1", "--points", "20", "--tables", "5e-2", "--trace", table,
                    "--out", out], preexec_fn=limit, capture_output=True, text=True, timeout=600)
bins = [line for line in r.stdout.splitlines() if line.startswith("phys 1:")]
check(bins and "8640 bins" in bins[0], f"every bin of the {ext} table read: {bins}")
kept = all(open(os.path.join(out, n), "rb").read() == t for n, t in old.items())
left = sorted(os.listdir(out))
check(r.returncode == 1 and "bench.json" in r.stderr and "File too large" in r.stderr and kept
      and left == ["bench.csv", "bench.json"],
      f"bench.json cannot be written: exit {r.returncode}, both earlier files "
      f"{'kept' if kept else 'CHANGED'}, files {left}, '{r.stderr.strip()}'")
calls = {line.split()[2] + " " + line.split()[3] for line in r.stdout.splitlines()
         if line.startswith("circular ") and " table " in line}
check(calls == {"table 5e-2"}, f"--tables 5e-2: the table rows {sorted(calls)}")
# A bad list is a usage error naming it, before any work.
for bad, said in (("0", "outside"), ("1e-1,1e-2,1e-3,1e-4", "at most 3"), ("1e-1,", "not a list"),
                  ("nan", "not a number")):
    r = subprocess.run([bench, "--tables", bad], capture_output=True, text=True, timeout=60)
    check(r.returncode == 2 and "--tables" in r.stderr and said in r.stderr and not r.stdout,
          f"--tables {bad}: exit {r.returncode}, '{r.stderr.strip()}'")
shutil.rmtree(work)
print(f"test_cli: {failures} failed")
sys.exit(1 if failures else 0)
