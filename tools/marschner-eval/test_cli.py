#!/usr/bin/env python3
"""marschner-eval's 1.3 options and parameter-file keys: melanin gives the
sigma_a of d'Eon et al. 2011's coefficients (written out here), the new fields
parse, and wrong values or sigma_a given twice are refused with a message."""
import json
import os
import subprocess
import sys
import tempfile

evaluate = sys.argv[1]
failures = 0


def check(ok, what):
    global failures
    print(("ok  " if ok else "FAIL") + " " + what)
    failures += not ok


def run(*args):
    return subprocess.run([evaluate, "--sweep", "0", *args], capture_output=True, text=True)


def s_line(out):
    return next(line for line in out.splitlines() if line.startswith("S     ="))


eu, pheo = 1.3, 0.2
sigma = [eu * 0.419 + pheo * 0.187, eu * 0.697 + pheo * 0.4, eu * 1.37 + pheo * 1.05]
explicit = run("--sigma-a", ",".join(repr(x) for x in sigma))
by_flag = run("--melanin", f"{eu},{pheo}")
check(explicit.returncode == 0 and by_flag.returncode == 0 and
      s_line(explicit.stdout) == s_line(by_flag.stdout), "--melanin is sigma_a of the coefficients")

with tempfile.TemporaryDirectory() as work:
    def params_file(**entries):
        path = os.path.join(work, "p.json")
        with open(path, "w") as f:
            json.dump({"format": "marschner-params", "format_version": 1, **entries}, f)
        return path

    by_file = run("--params", params_file(melanin=[eu, pheo]))
    check(by_file.returncode == 0 and s_line(by_file.stdout) == s_line(explicit.stdout),
          "a parameter file's melanin is sigma_a of the coefficients")
    both = run("--params", params_file(melanin=[eu, pheo], sigma_a=sigma))
    # A file's problem is a failure (exit 1), a flag's a usage error (2).
    check(both.returncode == 1 and "both given" in both.stderr, "melanin and sigma_a refused")
    negative = run("--params", params_file(melanin=[-1, 0]))
    check(negative.returncode == 1 and "melanin" in negative.stderr, "negative melanin refused")
    for key, good, bad in (("longitudinal", "deon", "bessel"), ("glint_mode", "conserve", "k"),
                           ("features", 63, 64)):
        ok = run("--params", params_file(**{key: good}))
        check(ok.returncode == 0, f"{key} {good!r} read")
        wrong = run("--params", params_file(**{key: bad}))
        check(wrong.returncode == 1 and key in wrong.stderr, f"{key} {bad!r} refused: {wrong.stderr.strip()}")
    dup = os.path.join(work, "dup.json")
    with open(dup, "w") as f:
        f.write('{"format": "marschner-params", "format_version": 1, "eta": 1.5, "eta": 1.6}')
    r = run("--params", dup)
    check(r.returncode == 1 and "given twice" in r.stderr, f"a key given twice: {r.stderr.strip()}")
    r = run("--params", work)
    check(r.returncode == 1 and "directory" in r.stderr, f"a directory: {r.stderr.strip()}")
    # The flag and the file set the same bits.
    flag = run("--residual", "on")
    file_ = run("--params", params_file(features=63))
    check(flag.returncode == 0 and s_line(flag.stdout) == s_line(file_.stdout),
          "--residual on is features 63")

for flag, value in (("--melanin", "1"), ("--melanin", "nan,0"), ("--longitudinal", "x"),
                    ("--glint-mode", "x"), ("--residual", "yes")):
    r = run(flag, value)
    check(r.returncode == 2 and flag in r.stderr, f"{flag} {value} refused: {r.stderr.strip()}")

print(f"{failures} failed")
sys.exit(1 if failures else 0)
