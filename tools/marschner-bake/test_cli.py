#!/usr/bin/env python3
"""marschner-bake from the files users have: a scene file (its theta ranges give
the |theta_d| range) and marschner-fit's parameter file; every baked file records
the whole parameter set (meta: attributes, found in the file's header bytes);
a |theta_d| range past 90 degrees is refused, not clamped; and a bake writes all
of its files or none.

usage: test_cli.py MARSCHNER_BAKE SCENE_FILE WORKDIR
"""
import json
import os
import shutil
import subprocess
import sys

bake, scene, work = (os.path.abspath(a) for a in sys.argv[1:4])
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = 0


def check(ok, what):
    global failures
    print(("ok: " if ok else "FAILED: ") + what)
    failures += not ok


def run(*args):
    return subprocess.run([bake, *args], capture_output=True, text=True, timeout=120)


def files(prefix):
    return sorted(f for f in os.listdir(work) if f.startswith(prefix))


r = run("--scene", scene, "-o", os.path.join(work, "scene"))
check(r.returncode == 0 and len(files("scene")) == 4, f"a scene file bakes: {r.stderr.strip()} {files('scene')}")

fit = os.path.join(work, "fit.json")
params = {"format": "marschner-params", "format_version": 1, "azimuthal": "cubic", "eta": 1.57,
          "sigma_a": [0.3, 0.5, 0.9], "eccentricity": 1, "alpha": [-0.1, 0.04, 0.16],
          "beta": [0.12, 0.07, 0.2], "glint_scale": 1.25, "glint_width": 0.3, "glint_fade": 0.25,
          "glint_limit": 0.4}
with open(fit, "w") as f:
    json.dump(params, f)
r = run("--params", fit, "--tolerance", "1e-2", "-o", os.path.join(work, "fit"))
check(r.returncode == 0 and len(files("fit-")) == 4, f"a parameter file bakes: {r.stderr.strip()}")


def meta(header, key):
    """A meta: string attribute of an EXR header: name, type "string", 4-byte size, value."""
    tag = b"meta:" + key.encode() + b"\0string\0"
    at = header.find(tag)
    if at < 0:
        return None
    at += len(tag)
    size = int.from_bytes(header[at:at + 4], "little")
    return header[at + 4:at + 4 + size].decode()


if r.returncode == 0:
    keys = ("eta", "sigma_a", "eccentricity", "alpha", "beta", "glint_scale", "glint_width",
            "glint_fade", "glint_limit", "kind", "azimuthal", "features", "longitudinal",
            "glint_mode")
    for name in files("fit-"):
        header = open(os.path.join(work, name), "rb").read()[:65536]
        values = {k: meta(header, k) for k in keys}
        missing = [k for k, v in values.items() if v is None]
        # The file's own lobes, not re-tied to R: alpha_TRT 0.16 as given.
        alpha = [float(x) for x in values["alpha"].split(",")] if values["alpha"] else []
        check(not missing and alpha == params["alpha"] and float(values["glint_scale"]) == 1.25
              and values["longitudinal"] == "gaussian",
              f"{name} records the parameter set (missing {missing}, alpha {alpha})")

# An input named as an output: refused before anything is written.
os.rename(fit, os.path.join(work, "in-M.exr"))
r = run("--params", os.path.join(work, "in-M.exr"), "-o", os.path.join(work, "in"))
check(r.returncode != 0 and "overwrite" in r.stderr and files("in") == ["in-M.exr"],
      f"an output over the parameter file refused: '{r.stderr.strip()}'")

r = run("--theta-d", "0..100", "-o", os.path.join(work, "range"))
check(r.returncode == 2 and "100 is outside [0, 90] degrees" in r.stderr and not files("range"),
      f"--theta-d 0..100 refused: {r.stderr.strip()}")
os.mkdir(os.path.join(work, "blocked-N_TRT.exr"))
r = run("--tolerance", "1e-2", "-o", os.path.join(work, "blocked"))
check(r.returncode != 0 and "blocked-N_TRT.exr" in r.stderr and ".tmp" not in r.stderr and
      files("blocked") == ["blocked-N_TRT.exr"],
      f"one output a directory: none written ({files('blocked')}), '{r.stderr.strip()}'")
shutil.rmtree(work)
print(f"test_cli: {failures} failed")
sys.exit(1 if failures else 0)
