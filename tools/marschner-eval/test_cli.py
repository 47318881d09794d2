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

    # What the Python binding's to_json writes (bindings/python, Params.to_json): an
    # opaque channel's sigma_a as 1e999, a number past the double range, and the
    # Kajiya-Kay kind with its coefficients. 1.3's reader refused both.
    def lobe(out, name):
        line = next(l for l in out.splitlines() if l.startswith(f"S_{name:<3} ="))
        return [float(x) for x in line.split("(")[1].split(")")[0].split(",")]

    def raw_file(text):
        path = os.path.join(work, "raw.json")
        with open(path, "w") as f:
            f.write('{"format": "marschner-params", "format_version": 1, ' + text + '}')
        return path

    opaque = run("--params", raw_file('"sigma_a": [1e999, 0.5, 1e999]'))
    # e^{-inf L} = 0: the opaque channels keep R alone, the finite one its TRT.
    check(opaque.returncode == 0 and lobe(opaque.stdout, "TT")[0] == 0 and
          lobe(opaque.stdout, "TRT")[2] == 0 and lobe(opaque.stdout, "TRT")[1] > 0 and
          lobe(opaque.stdout, "R")[0] > 0, f"sigma_a 1e999 is an opaque channel: {opaque.stderr.strip()}")
    for bad in ('"sigma_a": [-1e999, 0.5, 0.5]', '"alpha": [1e999, 0, 0]', '"sigma_a": [1e99e9, 0, 0]'):
        r = run("--params", raw_file(bad))
        check(r.returncode == 1 and ("sigma_a" in r.stderr or "alpha" in r.stderr),
              f"{bad} refused: {r.stderr.strip()}")
    kk_flag = run("--kind", "kajiya-kay")
    kk_file = run("--params", raw_file('"kind": "kajiya_kay"'))
    check(kk_flag.returncode == 0 and kk_file.returncode == 0 and
          s_line(kk_flag.stdout) == s_line(kk_file.stdout), "kind kajiya_kay is --kind kajiya-kay")
    # Kajiya-Kay is linear in K_d and K_s: twice the defaults (0.1, 0.07, 0.05; 0.3) is twice S.
    doubled = run("--params", raw_file('"kind": "kajiya_kay", "kk_diffuse": [0.2, 0.14, 0.1], '
                                       '"kk_specular": [0.6, 0.6, 0.6], "kk_exponent": 40'))
    s1 = [float(x) for x in s_line(kk_flag.stdout).split("(")[1].split(")")[0].split(",")]
    s2 = [float(x) for x in s_line(doubled.stdout).split("(")[1].split(")")[0].split(",")]
    check(doubled.returncode == 0 and all(abs(b - 2 * a) <= 1e-8 * abs(b) for a, b in zip(s1, s2)),
          f"kk_diffuse and kk_specular read: S {s1} doubled to {s2}")
    r = run("--params", raw_file('"kind": "phong"'))
    check(r.returncode == 1 and "kind" in r.stderr, f"kind phong refused: {r.stderr.strip()}")

for flag, value in (("--melanin", "1"), ("--melanin", "nan,0"), ("--longitudinal", "x"),
                    ("--glint-mode", "x"), ("--residual", "yes")):
    r = run(flag, value)
    check(r.returncode == 2 and flag in r.stderr, f"{flag} {value} refused: {r.stderr.strip()}")

print(f"{failures} failed")
sys.exit(1 if failures else 0)
