"""mypy --strict over the installed package, and over a user's script that calls
it: 1.3 had untyped functions and **kwargs signatures (a script calling
marschner.Table got `Call to untyped function "Table" in typed context`).

mypy comes from PyPI (scripts/python-venv.sh installs it where an index is
reachable); without it these tests skip, unless MARSCHNER_REQUIRE_MYPY=1 makes
them fail."""

import os
import pkgutil
import textwrap

import pytest

import marschner

if os.environ.get("MARSCHNER_REQUIRE_MYPY") == "1":
    import mypy.api as mypy_api
else:
    mypy_api = pytest.importorskip("mypy.api", reason="mypy is not installed (PyPI: mypy)")

# marschner.mitsuba (the Mitsuba 3 plugin, subclassing Mitsuba's BSDF) is not annotated
# yet: left out of the strict check.
NOT_YET_CHECKED = {"marschner.mitsuba"}

CONFIG = """\
[mypy]
strict = True
cache_dir = {cache}

[mypy-matplotlib.*,OpenEXR,mitsuba,drjit]
ignore_missing_imports = True
"""

USER_SCRIPT = '''\
import numpy as np
import numpy.typing as npt
import marschner

Array = npt.NDArray[np.float64]
params = marschner.Params(eta=1.6, melanin=(0.8, 0.1), azimuthal="exact")
params.eta = 1.58
eta: float = params.eta
sigma: tuple[float, float, float] = params.sigma_a
kind: marschner.Kind = params.kind
with marschner.Model(params, glint_scale=1.0) as model, \\
        marschner.Table(model, lobes=["R", "TT"], tolerance=1e-2) as table:
    phi = np.linspace(-np.pi, np.pi, 9)
    rgb: Array = model.eval_angles(0.2, 0.0, -0.1, phi)
    pair: tuple[Array, Array] = model.eval_angles(0.2, 0.0, -0.1, phi, lobes=True)
    tabulated: Array = table.eval_angles(0.2, 0.0, -0.1, phi)
    info: marschner.TableInfo = table.info
    wi, pdf, weight = model.sample_dirs([0.0, 0.0, 1.0], [0.0, 1.0, 0.0], u=[0.1, 0.2, 0.3, 0.4])
    density: Array = model.pdf_dirs(wi, [0.0, 0.0, 1.0], [0.0, 1.0, 0.0])
with marschner.Plan(theta_i=(-0.5, 0.5), sigma_a=(0.2, 2.0), tolerance=1e-2) as plan:
    bound: float = plan.info.error_bound
    planned = plan.model(params)
absorption: Array = marschner.sigma_a_from_melanin(np.array([0.5, 1.0]), 0.0)
one: tuple[float, float, float] = marschner.sigma_a_from_melanin(0.5, 0.0)
'''


def run_mypy(tmp_path, args):
    config = tmp_path / "mypy.ini"
    config.write_text(CONFIG.format(cache=tmp_path / "cache"))
    cwd = os.getcwd()
    os.chdir(tmp_path)  # nothing of the repository on mypy's path
    try:
        stdout, stderr, status = mypy_api.run(["--config-file", str(config), *args])
    finally:
        os.chdir(cwd)
    return status, stdout + stderr


def test_package_is_strict_clean(tmp_path):
    modules = sorted(name for _, name, _ in pkgutil.walk_packages(marschner.__path__, "marschner.")
                     if name not in NOT_YET_CHECKED and not name.endswith("._native"))
    assert "marschner.params" in modules and "marschner.pictures.render" in modules
    args = ["-m", "marschner"]
    for name in modules:
        args += ["-m", name]
    status, report = run_mypy(tmp_path, args)
    assert status == 0, report


def test_a_users_script_is_strict_clean(tmp_path):
    script = tmp_path / "user.py"
    script.write_text(USER_SCRIPT)
    status, report = run_mypy(tmp_path, [str(script)])
    assert status == 0, report


def test_mypy_sees_a_wrong_call(tmp_path):
    # The check can fail: a misspelt keyword and a wrong lobes flag are reported.
    script = tmp_path / "wrong.py"
    script.write_text(textwrap.dedent("""\
        import marschner
        marschner.Params(etta=1.6)
        with marschner.Model() as model:
            model.eval_angles(0.1, 0.0, 0.1, 0.0, lobes="TRRT")
        """))
    status, report = run_mypy(tmp_path, [str(script)])
    assert status == 1
    assert 'Unexpected keyword argument "etta"' in report, report
    assert "eval_angles" in report and "lobes" in report, report
