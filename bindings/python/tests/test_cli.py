"""`python -m marschner plot|render` from a shell: files made, errors reported
with the library's message and exit status 2, and no file left on failure."""

import os
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image


def run(*args, cwd):
    return subprocess.run([sys.executable, "-m", "marschner", *args], cwd=cwd,
                          capture_output=True, text=True)


def test_plot(tmp_path):
    out = run("plot", "azimuthal", "-o", "n.png", "--theta-d", "20", "--eta", "1.6",
              "--dpi", "40", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    with Image.open(tmp_path / "n.png") as im:
        assert im.size == (200, 144)


def test_render(tmp_path):
    out = run("render", "-o", "s.png", "--size", "64x48", "--strands", "30", "--no-exr",
              "--sigma-a", "0.9,1.6,3.0", "--alpha-r", "-6", "--set",
              "glint_scale=2", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert os.listdir(tmp_path) == ["s.png"]
    with Image.open(tmp_path / "s.png") as im:
        pixels = np.asarray(im.convert("RGB"))
    assert pixels.shape == (48, 64, 3) and pixels.max() > 100


def test_render_writes_exr_when_openexr_is_present(tmp_path):
    pytest.importorskip("OpenEXR", reason="the optional openexr package")
    out = run("render", "-o", "s.png", "--size", "32x32", "--strands", "10", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert sorted(os.listdir(tmp_path)) == ["s.exr", "s.png"]


@pytest.mark.parametrize("args,message", [
    (["render", "-o", "x.png", "--eta", "0.5"],
     "eta must be finite and in (1.155, 1e6]"),
    (["render", "-o", "x.png", "--set", "beta=0.1,0,0.1"],
     "a lobe width beta must be in [1e-8, pi] radians"),
    (["plot", "bcsdf", "-o", "x.png", "--glint-limit", "5"],
     "glint_limit dh_M must be in [1e-6, 2]"),
    (["plot", "bcsdf", "-o", "x.png", "--theta-d", "95"], "theta_d"),
])
def test_library_errors(tmp_path, args, message):
    out = run(*args, cwd=tmp_path)
    assert out.returncode == 2
    assert message in out.stderr
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("args", [
    ["render", "-o", "x.png", "--set", "nope=1"],
    ["render", "-o", "x.png", "--sigma-a", "1,2"],
    ["render", "-o", "x.png", "--size", "10by10"],
    ["render", "-o", "x.png", "--eta", "nan"],
    ["plot", "polar", "-o", "x.png"],
])
def test_usage_errors(tmp_path, args):
    out = run(*args, cwd=tmp_path)
    assert out.returncode == 2 and "usage:" in out.stderr
    assert os.listdir(tmp_path) == []


def test_version(tmp_path):
    out = run("version", cwd=tmp_path)
    assert out.returncode == 0 and "libmarschner 1." in out.stdout


def test_modes_and_kinds(tmp_path):
    # eta 1.1 is valid for the exact mode only: the options apply together.
    out = run("plot", "lobes", "-o", "exact.png", "--azimuthal", "exact", "--eta", "1.1",
              "--dpi", "30", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    out = run("plot", "lobes", "-o", "cubic.png", "--eta", "1.1", cwd=tmp_path)
    assert out.returncode == 2 and "eta must be finite" in out.stderr
    out = run("render", "-o", "kk.png", "--kind", "kajiya-kay", "--kk-exponent", "20",
              "--size", "40x40", "--strands", "10", "--no-exr", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    out = run("plot", "azimuthal", "-o", "kk.svg", "--kind", "kajiya-kay", cwd=tmp_path)
    assert out.returncode == 2 and "Marschner kind" in out.stderr
    assert sorted(os.listdir(tmp_path)) == ["exact.png", "kk.png"]


def test_params_file_drives_plot_and_render(tmp_path):
    (tmp_path / "fit.json").write_text(
        '{"format": "marschner-params", "format_version": 1, "eta": 1.6, '
        '"sigma_a": [0.3, 0.6, 1.2], "glint_scale": 2.0}')
    out = run("plot", "azimuthal", "-o", "n.png", "--dpi", "30", "--params", "fit.json",
              cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    out = run("render", "-o", "s.png", "--size", "32x24", "--strands", "10", "--no-exr",
              "--params", "fit.json", "--eta", "1.5", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    out = run("render", "-o", "s.png", "--no-exr", "--params", "missing.json", cwd=tmp_path)
    assert out.returncode == 2 and "missing.json" in out.stderr


def test_render_outputs_all_or_none(tmp_path):
    # The PNG and the EXR named as one file: refused, nothing written.
    out = run("render", "-o", "s.png", "--exr", "sub/../s.png", "--size", "16x16",
              "--strands", "5", cwd=tmp_path)
    assert out.returncode == 2 and "same file" in out.stderr
    assert sorted(os.listdir(tmp_path)) == []


def test_replace_all_atomically_keeps_every_path_on_failure(tmp_path):
    from marschner.pictures import imagefile
    (tmp_path / "a.png").write_text("old")

    def fails(path):
        raise OSError("disk full")
    with pytest.raises(OSError, match="disk full"):
        imagefile.replace_all_atomically([(tmp_path / "a.png", lambda p: open(p, "w").write("new")),
                                          (tmp_path / "b.exr", fails)])
    assert (tmp_path / "a.png").read_text() == "old"
    assert sorted(os.listdir(tmp_path)) == ["a.png"]
