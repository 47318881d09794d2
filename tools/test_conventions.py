#!/usr/bin/env python3
"""Every tool follows one command-line convention (tools/common/cli.h, README.md
"Command-line tools"): --help prints the usage to stdout and exits 0; an unknown
option, a missing value, a malformed number, a value outside the flag's range
(said in the flag's unit, never in radians for a flag in degrees) and an unknown
word (the valid ones listed) exit 2 with a message naming the flag and the value.

usage: test_conventions.py NAME=EXECUTABLE ...   (the tools this build has)
"""
import os
import subprocess
import sys

failures = 0


def check(ok, what):
    global failures
    print(("ok: " if ok else "FAILED: ") + what)
    failures += not ok


# Per tool: (arguments, the words the message must hold) for a malformed number,
# an out-of-range value in the flag's unit and, where the tool has one, a word
# option given an unknown word. A value the message quotes is the user's.
CASES = {
    "marschner-eval": [
        (["--eta", "abc"], ["--eta", "'abc'", "not a number"]),
        (["--theta-i", "100"], ["--theta-i", "100", "[-90, 90] degrees"]),
        (["--alpha-r", "70"], ["--alpha-r", "70", "[-60, 60] degrees"]),
        (["--glint-width", "200"], ["--glint-width", "200", "180] degrees"]),
        (["--kind", "phong"], ["--kind", "marschner or kajiya-kay", "'phong'"]),
        # A misspelt flag is an unknown option, not a bad value of another one.
        (["--sigmaa", "0.5,0.8,1.4"], ["unknown option '--sigmaa'"]),
        (["--sigma-a", "0.5,0.8"], ["--sigma-a", "3 comma-separated numbers"]),
        (["--sweep", "1.5"], ["--sweep", "'1.5'", "whole number"]),
    ],
    "marschner-plan": [
        (["--verify", "abc", "x.scene"], ["--verify", "'abc'", "whole number"]),
        (["--verify", "0", "x.scene"], ["--verify", "'0'", "[1, 10000000]"]),
        ([], ["no scene file"]),
    ],
    "marschner-bench": [
        (["--repeats", "abc"], ["--repeats", "'abc'", "whole number"]),
        (["--repeats", "65"], ["--repeats", "'65'", "[1, 64]"]),
        (["--repeats", "3x"], ["--repeats", "'3x'"]),  # atoi took 3 in 1.3
        (["--points", "5"], ["--points", "[10, 100000]"]),
    ],
    "marschner-trace": [
        (["--eta", "abc", "t.csv"], ["--eta", "'abc'", "not a number"]),
        (["--theta-i", "100", "t.csv"], ["--theta-i", "100", "(-90, 90) degrees"]),
        (["--roughness", "40", "t.csv"], ["--roughness", "40", "degrees"]),
        (["--tilt", "45", "t.csv"], ["--tilt", "45", "[-30, 30] degrees"]),
        (["--quantity", "Q", "t.csv"], ["--quantity", "S or N", "'Q'"]),
        (["--rays", "1e5", "t.csv"], ["--rays", "'1e5'", "whole number"]),
    ],
    "marschner-bake": [
        (["--eta", "abc", "-o", "b"], ["--eta", "'abc'", "not a number"]),
        (["--alpha-r", "70", "-o", "b"], ["--alpha-r", "70", "[-60, 60] degrees"]),
        (["--theta-d", "0..100", "-o", "b"], ["--theta-d", "100", "[0, 90] degrees"]),
        (["--lobes", "R,TRRT", "-o", "b"], ["--lobes", "'TRRT'", "R, TT or TRT"]),
        # bake read 1e999 as inf and took it (no ERANGE check) in 1.3.
        (["--eta", "1e999", "-o", "b"], ["--eta", "'1e999'", "beyond the range"]),
        ([], ["-o PREFIX"]),
    ],
    "marschner-fit": [
        (["--loss-scale", "abc", "t.csv"], ["--loss-scale", "'abc'", "not a number"]),
        (["--start", "alpha_R=100", "t.csv"], ["alpha_R = 100", "deg", "[-60", "60"]),
        (["--loss", "l2", "t.csv"], ["--loss", "huber, cauchy or none", "'l2'"]),
        (["--threads", "0", "t.csv"], ["--threads", "'0'", "[1, 256]"]),
        ([], ["no table given"]),
    ],
    "marschner-compare": [
        (["--rays", "abc"], ["--rays", "'abc'", "whole number"]),
        (["--bins", "4"], ["--bins", "'4'", "[8, 3600]"]),
    ],
}


def run(exe, args):
    try:
        return subprocess.run([exe, *args], capture_output=True, text=True, timeout=60)
    except subprocess.TimeoutExpired:  # it took the bad value and started working
        return subprocess.CompletedProcess(args, None, "", "(still running after 60 s)")


tools = dict(a.split("=", 1) for a in sys.argv[1:])
for name, exe in sorted(tools.items()):
    r = run(exe, ["--help"])
    check(r.returncode == 0 and r.stdout.startswith("usage: " + name) and not r.stderr,
          f"{name} --help: exit {r.returncode}, usage on stdout ({len(r.stdout)} bytes), "
          f"stderr '{r.stderr.strip()[:80]}'")
    r = run(exe, ["--no-such-option"])
    check(r.returncode == 2 and f"{name}: unknown option '--no-such-option'" in r.stderr,
          f"{name} --no-such-option: exit {r.returncode}, '{r.stderr.strip()[:160]}'")
    flag = CASES[name][0][0][0]
    r = run(exe, [flag])
    check(r.returncode == 2 and f"{flag} needs a value" in r.stderr,
          f"{name} {flag} (no value): exit {r.returncode}, '{r.stderr.strip()[:160]}'")
    for args, needles in CASES[name]:
        r = run(exe, args)
        message = r.stderr.strip()
        # A flag in degrees answers in degrees: no radians, no pi.
        in_degrees = "degrees" not in " ".join(needles) or ("pi" not in message and "rad" not in message)
        check(r.returncode == 2 and message.startswith(name + ": ") and in_degrees
              and all(n in message for n in needles),
              f"{name} {' '.join(args)}: exit {r.returncode}, '{message[:200]}'")
print(f"test_conventions: {len(tools)} tools, {failures} failed")
sys.exit(1 if failures else 0)
