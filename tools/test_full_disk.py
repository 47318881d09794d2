#!/usr/bin/env python3
"""A tool that cannot write its outputs fails: the disk is "filled" by limiting
the file size (RLIMIT_FSIZE of 512, 1024 and 1536 bytes, SIGXFSZ ignored, so
that a write past the limit returns EFBIG as on a full disk). Each run must exit
1 with a message naming the output and the error, leave every existing output
as it was (all outputs or none) and leave no temporary file behind. In 1.3
marschner-trace exited 0 on EXR output and replaced t.exr by a truncated
512-byte file.

usage: test_full_disk.py TOOL EXECUTABLE WORKDIR DATA_TABLE exr|csv
(the last: whether this build writes OpenEXR tables)
"""
import os
import resource
import shutil
import signal
import subprocess
import sys

tool, exe, work = sys.argv[1], os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
data = os.path.abspath(sys.argv[4])
ext = sys.argv[5]
failures = 0


def check(ok, what):
    global failures
    print(("ok: " if ok else "FAILED: ") + what)
    failures += not ok


def limited(size):
    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (size, size))
    return limit


def p(name):
    return os.path.join(work, name)


# Per tool: runs of (arguments, the outputs that exist before it, written here
# with old contents). Every output is larger than 1536 bytes.
RUNS = {
    "marschner-trace": [
        (["--rays", "2000", "--theta-bins", "30", "--phi-bins", "30", "--quiet", "--threads", "1",
          p("t." + ext)], [p("t." + ext)]),
        (["--rays", "2000", "--theta-bins", "30", "--phi-bins", "30", "--quiet", "--threads", "1",
          p("t.csv")], [p("t.csv")]),
        (["--rays", "2000", "--theta-bins", "30", "--phi-bins", "30", "--quiet", "--threads", "1",
          "--lobes", p("l." + ext)], [p("l." + ext), p("l-TRT." + ext)]),
    ],
    "marschner-fit": [
        ([data, "--output", p("fit.json"), "--curves", p("curves.csv")], [p("fit.json"), p("curves.csv")]),
    ],
    "marschner-bench": [
        # one table row, at 1e-1: the tables at 1e-2 and 1e-3 take most of a full run's time
        (["--repeats", "1", "--points", "20", "--tables", "1e-1", "--out", work],
         [p("bench.csv"), p("bench.json")]),
    ],
    "marschner-bake": [
        (["--tolerance", "1e-2", "-o", p("b")], [p("b-M.exr"), p("b-N_TT.exr")]),
    ],
    "marschner-compare": [
        (["--rays", "1000", "--bins", "64", "--curves", work], [p("theta0_a1_phi0-trace-all.csv")]),
    ],
}
# The bench takes some 20 s a run even so: one limit for it.
limits = [1024] if tool == "marschner-bench" else [512, 1024, 1536]

for args, existing in RUNS[tool]:
    for size in limits:
        shutil.rmtree(work, ignore_errors=True)
        os.makedirs(work)
        old = {}
        for k, path in enumerate(existing):
            old[path] = f"old output {k} of an earlier run\n".encode() * 8
            with open(path, "wb") as f:
                f.write(old[path])
        r = subprocess.run([exe, *args], preexec_fn=limited(size), capture_output=True, text=True,
                           timeout=600)
        message = r.stderr.strip()
        kept = all(open(path, "rb").read() == old[path] for path in existing)
        left = sorted(set(os.listdir(work)) - {os.path.basename(path) for path in existing})
        check(r.returncode == 1 and message.startswith(tool + ": ") and "File too large" in message
              and ".tmp-" not in message and kept and not left,
              f"{tool} {os.path.basename(args[-1])} at {size} bytes: exit {r.returncode}, outputs "
              f"{'kept' if kept else 'CHANGED'}, new files {left[:5]}, '{message[:200]}'")
shutil.rmtree(work, ignore_errors=True)
print(f"test_full_disk {tool}: {failures} failed")
sys.exit(1 if failures else 0)
