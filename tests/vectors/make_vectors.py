#!/usr/bin/env python3
"""Writes the shared test vectors, bcsdf.csv and validation.csv, from closed forms.

Nothing here calls libmarschner: every value comes from the formulas below, in
double precision with Python's math module, written in a different form from the
library's (3D Fresnel at the true incidence angle instead of the 2D Fresnel with
Bravais' virtual indices). The C test (check_vectors.c) and the Rust consumer
(tests/consumer-rust) both read these files.

bcsdf.csv, lobe R: an opaque fiber (sigma_a = +inf), so TT and TRT vanish and the
whole S is S_R = M_R(theta_h) N_R(phi) / cos^2(theta_d), where
    M_R = g(beta_R; theta_h - alpha_R), g the normalised Gaussian,
    N_R(phi) = F(eta, chi) cos(phi/2) / 4
(h = sin gamma_i with phi = -2 gamma_i, so |2 dphi/dh| = 4 / cos gamma_i), and F is
the unpolarised Fresnel reflectance of a dielectric at the true incidence angle
chi, cos chi = cos(theta_d) cos(phi/2). At theta_i = theta_r = 0 this is the
paper's N_R with eta' = eta'' = eta.

bcsdf.csv, lobe TT: the backward direction phi = pi, where the paper's cubic
phi^(1, gamma) = (6c/pi - 2) gamma - (8c/pi^3) gamma^3 + pi has the single root
gamma_i = 0, so
    N_TT(pi) = (1 - F(eta, theta_d))^2 exp(-2 sigma_a / cos theta_t) / (2 |6c/pi - 2|)
with c = asin(1/eta'), eta' = sqrt(eta^2 - sin^2 theta_d) / cos theta_d, and
sin theta_t = sin theta_d / eta (a chord of length 2 through the axis, made 3D).
S_TT = M_TT(theta_h) N_TT(pi) / cos^2(theta_d), with alpha_TT = -alpha_R/2 and
beta_TT = beta_R/2 (the lobes tied as the paper ties them).

validation.csv: one field or angle set to a bad (or edge) value on the defaults,
and the code result.h documents for it.

usage: make_vectors.py [--out DIR]     write the files
       make_vectors.py --check DIR     compare the committed files with a fresh run
"""
import argparse
import math
import os
import sys

DEG = math.pi / 180.0
INF = math.inf
NAN = math.nan

BCSDF_COLUMNS = ["lobe", "eta", "alpha_r", "beta_r", "sigma_a_r", "sigma_a_g", "sigma_a_b",
                 "theta_i", "phi_i", "theta_r", "phi_r", "s_r", "s_g", "s_b"]
VALIDATION_COLUMNS = ["field", "value", "code_name", "code"]


def gaussian(beta, x):
    return math.exp(-0.5 * (x / beta) ** 2) / (beta * math.sqrt(2.0 * math.pi))


def fresnel(eta, cos_chi):
    """Unpolarised Fresnel reflectance from outside a dielectric of index eta."""
    sin_chi = math.sqrt(max(0.0, 1.0 - cos_chi * cos_chi))
    cos_t = math.sqrt(1.0 - (sin_chi / eta) ** 2)
    rs = (cos_chi - eta * cos_t) / (cos_chi + eta * cos_t)
    rp = (eta * cos_chi - cos_t) / (eta * cos_chi + cos_t)
    return 0.5 * (rs * rs + rp * rp)


def wrapped(phi):
    """phi_r - phi_i wrapped to (-pi, pi]."""
    r = math.remainder(phi, 2.0 * math.pi)
    return r + 2.0 * math.pi if r <= -math.pi else r


def s_r(eta, alpha_r, beta_r, theta_i, phi_i, theta_r, phi_r):
    theta_h = 0.5 * (theta_i + theta_r)
    theta_d = 0.5 * (theta_r - theta_i)
    half = 0.5 * wrapped(phi_r - phi_i)
    n_r = fresnel(eta, math.cos(theta_d) * math.cos(half)) * math.cos(half) / 4.0
    return gaussian(beta_r, theta_h - alpha_r) * n_r / math.cos(theta_d) ** 2


def s_tt_backward(eta, alpha_r, beta_r, sigma_a, theta_i, theta_r):
    theta_h = 0.5 * (theta_i + theta_r)
    theta_d = 0.5 * (theta_r - theta_i)
    sd, cd = math.sin(theta_d), math.cos(theta_d)
    eta_prime = math.sqrt(eta * eta - sd * sd) / cd
    c = math.asin(1.0 / eta_prime)
    cos_theta_t = math.sqrt(1.0 - (sd / eta) ** 2)
    transmit = (1.0 - fresnel(eta, cd)) ** 2
    slope = abs(6.0 * c / math.pi - 2.0)
    m_tt = gaussian(0.5 * beta_r, theta_h + 0.5 * alpha_r)
    out = []
    for s in sigma_a:
        absorbed = 0.0 if s == INF else math.exp(-2.0 * s / cos_theta_t)
        out.append(m_tt * transmit * absorbed / (2.0 * slope) / cd ** 2)
    return out


def bcsdf_rows():
    rows = []
    fibers = [(1.55, -7.5 * DEG, 7.5 * DEG), (1.3, -5.0 * DEG, 5.0 * DEG),
              (2.0, -10.0 * DEG, 10.0 * DEG), (1.2, -6.0 * DEG, 8.0 * DEG)]
    # theta_i = theta_r = 0 across phi, the paper's N_R with eta' = eta.
    for eta, a, b in fibers:
        for phi in [0.0, 0.3, -0.7, 1.5, -2.4, 3.0, math.pi]:
            rows.append(["R", eta, a, b, INF, INF, INF, 0.0, 0.0, 0.0, phi])
    # Tilted directions: theta_d up to 75 degrees, phi_i off zero, phi wrapping.
    tilted = [(20.0, 0.0, -35.0, 30.0), (-40.0, 1.0, 25.0, 2.5), (60.0, -0.5, -80.0, 0.9),
              (5.0, 3.0, -10.0, -3.0), (-70.0, 0.2, 80.0, -1.1), (30.0, 2.0, 30.0, 2.0)]
    for eta, a, b in fibers:
        for ti, pi_, tr, pr in tilted:
            rows.append(["R", eta, a, b, INF, INF, INF, ti * DEG, pi_, tr * DEG, pr])
    for r in rows:
        r += [s_r(r[1], r[2], r[3], r[7], r[8], r[9], r[10])] * 3
    # TT backward, phi = pi, per channel absorption, opaque and clear channels.
    sigmas = [(0.5, 0.8, 1.4), (0.0, 0.2, INF), (3.0, 0.05, 10.0)]
    angles = [(0.0, 0.0), (10.0, -5.0), (-30.0, 45.0), (50.0, -70.0), (15.0, 15.0)]
    for (eta, a, b), sig in zip(fibers, sigmas + [sigmas[0]]):
        for ti, tr in angles:
            row = ["TT", eta, a, b, *sig, ti * DEG, 0.0, tr * DEG, math.pi]
            row += s_tt_backward(eta, a, b, sig, ti * DEG, tr * DEG)
            rows.append(row)
    return rows


# Codes of result.h.
CODES = {"MARSCHNER_SUCCESS": 0, "MARSCHNER_ERROR_STRUCT_SIZE": 2,
         "MARSCHNER_ERROR_INVALID_ETA": 4, "MARSCHNER_ERROR_INVALID_SIGMA_A": 5,
         "MARSCHNER_ERROR_INVALID_ECCENTRICITY": 6, "MARSCHNER_ERROR_INVALID_ALPHA": 7,
         "MARSCHNER_ERROR_INVALID_BETA": 8, "MARSCHNER_ERROR_INVALID_GLINT_SCALE": 9,
         "MARSCHNER_ERROR_INVALID_GLINT_WIDTH": 10, "MARSCHNER_ERROR_INVALID_GLINT_FADE": 11,
         "MARSCHNER_ERROR_INVALID_GLINT_LIMIT": 12, "MARSCHNER_ERROR_INVALID_ANGLE": 13}


def validation_rows():
    """(field, value, code name): the ranges documented in result.h, and their edges."""
    ok = "MARSCHNER_SUCCESS"
    cases = [
        ("size", 0.0, "MARSCHNER_ERROR_STRUCT_SIZE"),
        ("size", 8.0, "MARSCHNER_ERROR_STRUCT_SIZE"),
        ("size", 1048576.0, "MARSCHNER_ERROR_STRUCT_SIZE"),
        ("eta", 1.0, "MARSCHNER_ERROR_INVALID_ETA"),
        ("eta", 1.15, "MARSCHNER_ERROR_INVALID_ETA"),  # below 2/sqrt(3)
        ("eta", 1.155, "MARSCHNER_ERROR_INVALID_ETA"),  # the cubic's limit, excluded
        ("eta", 1.1551, ok),
        ("eta", 1e6, ok),
        ("eta", 1.000001e6, "MARSCHNER_ERROR_INVALID_ETA"),
        ("eta", NAN, "MARSCHNER_ERROR_INVALID_ETA"),
        ("eta", INF, "MARSCHNER_ERROR_INVALID_ETA"),
        ("sigma_a[0]", -1.0, "MARSCHNER_ERROR_INVALID_SIGMA_A"),
        ("sigma_a[1]", NAN, "MARSCHNER_ERROR_INVALID_SIGMA_A"),
        ("sigma_a[2]", -INF, "MARSCHNER_ERROR_INVALID_SIGMA_A"),
        ("sigma_a[2]", INF, ok),
        ("sigma_a[0]", 0.0, ok),
        ("eccentricity", 0.7, "MARSCHNER_ERROR_INVALID_ECCENTRICITY"),  # below 1/sqrt(2)
        ("eccentricity", 0.71, ok),
        ("eccentricity", 1.0, ok),
        ("eccentricity", 1.01, "MARSCHNER_ERROR_INVALID_ECCENTRICITY"),
        ("eccentricity", NAN, "MARSCHNER_ERROR_INVALID_ECCENTRICITY"),
        ("alpha[0]", 1.6, "MARSCHNER_ERROR_INVALID_ALPHA"),
        ("alpha[1]", NAN, "MARSCHNER_ERROR_INVALID_ALPHA"),
        ("alpha[2]", -INF, "MARSCHNER_ERROR_INVALID_ALPHA"),
        ("alpha[0]", 1.5, ok),
        ("beta[0]", 0.0, "MARSCHNER_ERROR_INVALID_BETA"),
        ("beta[1]", 1e-9, "MARSCHNER_ERROR_INVALID_BETA"),
        ("beta[2]", 3.2, "MARSCHNER_ERROR_INVALID_BETA"),
        ("beta[0]", NAN, "MARSCHNER_ERROR_INVALID_BETA"),
        ("beta[0]", 1e-8, ok),
        ("beta[2]", 3.14, ok),
        ("glint_scale", -1.0, "MARSCHNER_ERROR_INVALID_GLINT_SCALE"),
        ("glint_scale", INF, "MARSCHNER_ERROR_INVALID_GLINT_SCALE"),
        ("glint_scale", NAN, "MARSCHNER_ERROR_INVALID_GLINT_SCALE"),
        ("glint_scale", 0.0, ok),
        ("glint_scale", 2e6, "MARSCHNER_ERROR_INVALID_GLINT_SCALE"),
        ("glint_width", 0.0, "MARSCHNER_ERROR_INVALID_GLINT_WIDTH"),
        ("glint_width", 3.2, "MARSCHNER_ERROR_INVALID_GLINT_WIDTH"),
        ("glint_width", NAN, "MARSCHNER_ERROR_INVALID_GLINT_WIDTH"),
        ("glint_fade", 0.0, "MARSCHNER_ERROR_INVALID_GLINT_FADE"),
        ("glint_fade", -1.0, "MARSCHNER_ERROR_INVALID_GLINT_FADE"),
        ("glint_fade", INF, "MARSCHNER_ERROR_INVALID_GLINT_FADE"),
        ("glint_fade", 1e-7, "MARSCHNER_ERROR_INVALID_GLINT_FADE"),
        ("glint_limit", 0.0, "MARSCHNER_ERROR_INVALID_GLINT_LIMIT"),
        ("glint_limit", 2.5, "MARSCHNER_ERROR_INVALID_GLINT_LIMIT"),
        ("glint_limit", NAN, "MARSCHNER_ERROR_INVALID_GLINT_LIMIT"),
        ("glint_limit", 2.0, ok),
        ("glint_limit", 1e-7, "MARSCHNER_ERROR_INVALID_GLINT_LIMIT"),
        # Angles, on the default fiber at theta_i 0.1, phi_i 0, theta_r -0.2, phi_r 1.
        ("theta_i", 1.6, "MARSCHNER_ERROR_INVALID_ANGLE"),
        ("theta_r", -1.6, "MARSCHNER_ERROR_INVALID_ANGLE"),
        ("theta_i", NAN, "MARSCHNER_ERROR_INVALID_ANGLE"),
        ("phi_i", INF, "MARSCHNER_ERROR_INVALID_ANGLE"),
        ("phi_r", NAN, "MARSCHNER_ERROR_INVALID_ANGLE"),
        ("theta_i", math.pi / 2, ok),
        ("theta_r", -math.pi / 2, ok),
        ("phi_r", 1e300, ok),
    ]
    return [[f, v, name, CODES[name]] for f, v, name in cases]


def text(x):
    if isinstance(x, str):
        return x
    if isinstance(x, int):
        return str(x)
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return repr(x)


def render(columns, rows, header):
    lines = [f"# {line}" if line else "#" for line in header]
    lines.append(",".join(columns))
    lines += [",".join(text(x) for x in row) for row in rows]
    return "\n".join(lines) + "\n"


BCSDF_HEADER = [
    "Written by make_vectors.py from closed forms (see its docstring); not by libmarschner.",
    "Angles in radians. Every other parameter at marschner_params_init's default, with",
    "the lobes tied (marschner_params_tie_lobes). Lobe R rows: sigma_a is +inf, and the",
    "expected s_r, s_g, s_b are both the R lobe and the whole S. Lobe TT rows: phi = pi,",
    "expected values are the TT lobe alone. Compare with relative tolerance 1e-12.",
]
VALIDATION_HEADER = [
    "Written by make_vectors.py. One field of marschner_params_init's defaults (or one",
    "angle of marschner_eval_angles at theta_i 0.1, phi_i 0, theta_r -0.2, phi_r 1) set to",
    "value, and the code result.h documents for it. size is the params->size in bytes.",
]


def files():
    return {"bcsdf.csv": render(BCSDF_COLUMNS, bcsdf_rows(), BCSDF_HEADER),
            "validation.csv": render(VALIDATION_COLUMNS, validation_rows(), VALIDATION_HEADER)}


def same(a, b):
    """Cells equal as text, or as numbers to 4 ulps (another libm may round apart)."""
    if a == b:
        return True
    try:
        x, y = float(a), float(b)
    except ValueError:
        return False
    return abs(x - y) <= 4 * sys.float_info.epsilon * max(abs(x), abs(y))


def check(folder):
    bad = 0
    for name, fresh in files().items():
        with open(os.path.join(folder, name)) as f:
            committed = f.read().splitlines()
        fresh = fresh.splitlines()
        if len(committed) != len(fresh):
            print(f"FAIL: {name}: {len(committed)} lines committed, {len(fresh)} generated")
            bad += 1
            continue
        for k, (c, g) in enumerate(zip(committed, fresh), 1):
            cc, gc = c.split(","), g.split(",")
            if len(cc) != len(gc) or not all(same(x, y) for x, y in zip(cc, gc)):
                print(f"FAIL: {name}:{k}: committed\n  {c}\ngenerated\n  {g}")
                bad += 1
        print(f"{name}: {len(committed)} lines checked")
    return 1 if bad else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--check", metavar="DIR")
    a = ap.parse_args()
    if a.check:
        return check(a.check)
    for name, content in files().items():
        path = os.path.join(a.out, name)
        with open(path + ".tmp", "w") as f:
            f.write(content)
        os.replace(path + ".tmp", path)
        print("wrote", path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
