"""marschner-fit's bad input: each case exits non-zero with a message naming the
file and the line, pixel or parameter, and writes no output file. Also a good
run: the JSON it writes loads into marschner-eval with the fitted values.

usage: test_cli.py MARSCHNER_FIT MARSCHNER_EVAL MARSCHNER_TRACE DATA_CSV WORKDIR
"""
import json
import math
import os
import shutil
import subprocess
import sys

fit, evaluate, trace, data, work = (os.path.abspath(a) for a in sys.argv[1:6])
os.makedirs(work, exist_ok=True)
failures = 0


def check(ok, what):
    global failures
    print(("ok: " if ok else "FAILED: ") + what)
    failures += not ok


def path(name):
    return os.path.join(work, name)


def write(name, text):
    with open(path(name), "w") as f:
        f.write(text)
    return path(name)


HEADER = "theta_i,phi_i,theta_r,phi_r,R,G,B\n"
ROWS = "".join(f"0,0,{t},{p},0.1,0.1,0.1\n" for t in (-10, 0, 10) for p in (-90, 0, 90))


def refuses(name, args, *needles):
    out = path("out.json")
    if os.path.exists(out):
        os.remove(out)
    r = subprocess.run([fit, *args, "--output", out], capture_output=True, text=True)
    message = r.stderr.strip()
    ok = r.returncode != 0 and all(n in message for n in needles) and not os.path.exists(out)
    leftovers = [f for f in os.listdir(work) if ".tmp" in f]
    check(ok and not leftovers, f"{name}: exit {r.returncode}, '{message}'")


refuses("missing column", [write("missing.csv", "theta_i,phi_i,theta_r,R,G,B\n0,0,0,1,1,1\n")],
        "missing.csv", "phi_r")
refuses("unknown column", [write("unknown.csv", HEADER.strip() + ",X\n" + "0,0,0,0,1,1,1,1\n")],
        "unknown.csv", "X")
refuses("NaN value", [write("nan.csv", HEADER + ROWS + "0,0,5,5,nan,1,1\n")], "nan.csv:11")
refuses("negative value", [write("negative.csv", HEADER + ROWS + "0,0,5,5,0.1,-0.2,0.1\n")],
        "negative.csv", "sample 10", "negative G")
refuses("empty table", [write("empty.csv", HEADER)], "empty.csv")
refuses("no such file", [path("absent.csv")], "absent.csv")
refuses("N table", [write("n.csv", "# quantity = N\n" + HEADER + ROWS)], "n.csv", "quantity")
good = write("good.csv", HEADER + ROWS)
refuses("unknown parameter", [good, "--free", "eta,gamma"], "gamma")
refuses("unknown start parameter", [good, "--start", "zeta=1"], "zeta")
refuses("free and fixed", [good, "--free", "eta", "--fix", "eta"], "contradictory", "eta")
refuses("start of a tied lobe", [good, "--start", "alpha_TT=2"], "contradictory", "alpha_TT")
refuses("tie a non-lobe", [good, "--tie", "eta"], "eta")
refuses("start out of bounds", [good, "--start", "eccentricity=1.2"], "eccentricity")
refuses("bench with tables", [good, "--bench", "1000"], "contradictory")
refuses("output over input", [good, "--plot", good], "overwrite")
refuses("nothing free", [good, "--fix", "sigma_a,alpha_R,beta_R"], "no parameter is free")
# A value whose square overflows: refused naming the sample and the value, never
# a NaN cost (1.3: "no start gave a usable fit (...nan)").
huge = write("huge.csv", HEADER + ROWS + "0,0,5,5,1.797e308,0.1,0.1\n")
r = subprocess.run([fit, huge], capture_output=True, text=True)
check(r.returncode == 1 and "huge.csv: sample 10" in r.stderr and "R value 1.797e+308" in r.stderr
      and "nan" not in r.stderr.lower(), f"R = 1.797e308: exit {r.returncode}, '{r.stderr.strip()}'")

# EXR: a small traced table, then truncated and corrupted copies.
exr = path("small.exr")
r = subprocess.run([trace, "--rays", "2000", "--theta-bins", "6", "--phi-bins", "8", "--quiet",
                    "--threads", "1", exr], capture_output=True, text=True)
if r.returncode == 0:
    blob = open(exr, "rb").read()
    with open(path("truncated.exr"), "wb") as f:
        f.write(blob[: len(blob) // 2])
    refuses("truncated EXR", [path("truncated.exr")], "truncated.exr")
    corrupt = bytearray(blob)
    for k in range(len(corrupt) - 48, len(corrupt)):  # inside the last compressed chunk
        corrupt[k] ^= 0x5A
    with open(path("corrupt.exr"), "wb") as f:
        f.write(bytes(corrupt))
    refuses("corrupt EXR", [path("corrupt.exr")], "corrupt.exr")
    header_only = bytearray(blob)
    header_only[0:4] = b"XXXX"
    with open(path("notexr.exr"), "wb") as f:
        f.write(bytes(header_only))
    refuses("not an EXR", [path("notexr.exr")], "notexr.exr")
else:
    check("OpenEXR" in r.stderr or "exr" in r.stderr.lower(),
          "this build writes no EXR; the tracer says so: " + r.stderr.strip())

# A good run: the JSON loads into marschner-eval and gives the fitted fiber.
out = path("fit.json")
r = subprocess.run([fit, data, "--weights", "none", "--output", out, "--curves",
                    path("curves.csv")], capture_output=True, text=True)
check(r.returncode == 0 and os.path.exists(out), f"bundled fit: exit {r.returncode} {r.stderr.strip()}")

def report_sigmas(stdout, name):
    """The report's '+- 1 sigma' (jackknife) and '(Ceres)' columns of a parameter."""
    for line in stdout.splitlines():
        words = line.split()
        if words and words[0] == name:
            rest = words[2:] if words[2] != "deg" else words[3:]
            return float(rest[0]), float(rest[1].strip("()"))
    return None, None


if r.returncode == 0:
    params = json.load(open(out))
    check(params["format"] == "marschner-params" and params["format_version"] == 2,
          f"the JSON names its format, version 2: {params['format_version']}")
    # The sigma the report tells users to quote is the JSON's: stddev_ is the
    # jackknife's (0.38 deg for alpha_R; 1.3 wrote Ceres' 0.015 there), Ceres'
    # beside it as fit_covariance_stddev_.
    for name in ("sigma_a_R", "sigma_a_G", "sigma_a_B", "alpha_R", "beta_R"):
        jk, ceres = report_sigmas(r.stdout, name)
        unit = 180 / math.pi if name[0] in "ab" else 1.0
        sd, cov = params.get("stddev_" + name), params.get("fit_covariance_stddev_" + name)
        ok = (jk is not None and sd is not None and cov is not None
              and math.isclose(sd * unit, jk, rel_tol=5e-3) and math.isclose(cov * unit, ceres, rel_tol=5e-3)
              and sd > 3 * cov)
        check(ok, f"{name}: stddev_ {sd} is the report's jackknife sigma {jk}, Ceres' {cov} "
                  f"is its ({ceres}) under fit_covariance_stddev_")
    check(params.get("fit_stddev_method") == "jackknife" and params.get("fit_undetermined") == [],
          f"the method is named and nothing is undetermined: {params.get('fit_stddev_method')}, "
          f"{params.get('fit_undetermined')}")
    e = subprocess.run([evaluate, "--params", out, "--sweep", "0"], capture_output=True, text=True)
    first = e.stdout.splitlines()[0] if e.stdout else ""
    want = "sigma_a (%.6g, %.6g, %.6g)" % tuple(params["sigma_a"])
    check(e.returncode == 0 and want in first, f"marschner-eval --params reads it: '{first}'")
    lines = open(path("curves.csv")).read().splitlines()
    check(lines[0].startswith("incident,panel,x_deg,data_R") and len(lines) > 100,
          f"curves CSV: {len(lines)} lines")

# A dark fiber (sigma_a 2.5, 3.6, 5.2: TT absorbed, TRT faint) traced at four
# incident angles: the data do not determine sigma_a. Each such parameter is
# flagged, warned about and given no sigma (1.3: sigma_a 16.6 / 214 / 509 with
# sigma 10.4 / 3.7e-13 / 5.0e-13, and the JSON without them); no free parameter
# carries a sigma below 1e-6 of its value.
dark, dark_json = path("dark.csv"), path("dark.json")
r = subprocess.run([trace, "--sigma-a", "2.5,3.6,5.2", "--tilt", "-6", "--roughness", "4",
                    "--theta-i", "-40,-15,10,35", "--rays", "40000", "--theta-bins", "36",
                    "--phi-bins", "36", "--quiet", "--threads", "1", dark], capture_output=True, text=True)
check(r.returncode == 0, f"the dark fiber traces: {r.stderr.strip()}")
r = subprocess.run([fit, dark, "--output", dark_json], capture_output=True, text=True)
check(r.returncode == 0, f"the dark fiber fits: exit {r.returncode} {r.stderr.strip()}")
if r.returncode == 0:
    params = json.load(open(dark_json))
    undetermined = params.get("fit_undetermined", [])
    warned = [w for w in r.stdout.splitlines() if "not determined by these data" in w]
    for name in ("sigma_a_G", "sigma_a_B"):
        check(name in undetermined and params.get("stddev_" + name, 0) is None
              and "stddev_" + name in params and any(name in w for w in warned),
              f"dark fiber: {name} is undetermined, null in the JSON and warned about "
              f"(undetermined {undetermined}, stddev {params.get('stddev_' + name, 'absent')})")
    values = dict(zip(("sigma_a_R", "sigma_a_G", "sigma_a_B"), params["sigma_a"]))
    values.update(alpha_R=params["alpha"][0], beta_R=params["beta"][0])
    tiny = [n for n, v in values.items() if params.get("stddev_" + n) is not None
            and params["stddev_" + n] < 1e-6 * abs(v)]
    check(not tiny and all(("stddev_" + n) in params for n in values),
          f"dark fiber: every free parameter has a sigma or null, none below 1e-6 of its value: {tiny}")
    e = subprocess.run([evaluate, "--params", dark_json, "--sweep", "0"], capture_output=True, text=True)
    check(e.returncode == 0, f"marschner-eval reads a file with null sigmas: {e.stderr.strip()}")

# Outputs are compared with the inputs and each other as files, not strings, and a
# failed run writes none of them (all outputs or none).
def no_outputs(name, args, written, *needles, cwd=None):
    before = open(good).read()
    for w in written:
        if os.path.exists(w) and w != good:
            os.remove(w)
    r = subprocess.run([fit, *args], capture_output=True, text=True, cwd=cwd)
    message = r.stderr.strip()
    left = [w for w in written if os.path.exists(w) and w != good]
    temps = [f for f in os.listdir(work) if ".tmp" in f or ".old-" in f]
    check(r.returncode != 0 and all(n in message for n in needles) and not left and not temps
          and open(good).read() == before and ".tmp" not in message,
          f"{name}: exit {r.returncode}, '{message}', left {left + temps}")


os.makedirs(path("sub"), exist_ok=True)
no_outputs("output ./good.csv", ["good.csv", "--output", "./good.csv"], [], "overwrite", cwd=work)
no_outputs("output sub/../good.csv", [good, "--output", path("sub/../good.csv")], [], "overwrite")
no_outputs("output by absolute path", ["good.csv", "--output", os.path.abspath(good)], [],
           "overwrite", cwd=work)
os.link(good, path("hardlink.csv"))
no_outputs("output a hard link of the input", [good, "--output", path("hardlink.csv")], [],
           "overwrite")
no_outputs("output and curves the same file", [good, "--output", path("x.json"), "--curves",
           path("sub/../x.json")], [path("x.json")], "each output")
no_outputs("curves in a missing folder", [good, "--output", path("fit2.json"), "--curves",
           "/nonexistent/c.csv"], [path("fit2.json")], "/nonexistent/c.csv")
no_outputs("plot in a missing folder", [good, "--output", path("fit2.json"), "--plot",
           "/nonexistent/p.png"], [path("fit2.json")], "/nonexistent/p.png")
no_outputs("output is a directory", [good, "--curves", path("c.csv"), "--output", path("sub")],
           [path("c.csv")], "directory")

shutil.rmtree(work)
print(f"test_cli: {failures} failed")
sys.exit(1 if failures else 0)
