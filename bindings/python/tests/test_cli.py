"""`python -m marschner plot|render` from a shell: files made; errors reported with
the library's message, or in the flag's own unit, and exit status 2 for a command
line that cannot be carried out, 1 for a failure (a file that cannot be read); no
file left on failure, none written over an input, all outputs or none."""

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
    (["plot", "bcsdf", "-o", "x.png", "--theta-d", "95"], "--theta-d 95: outside (-90, 90) degrees"),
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
    # An input that cannot be read is a failure (1), not a usage error.
    out = run("render", "-o", "s.png", "--no-exr", "--params", "missing.json", cwd=tmp_path)
    assert out.returncode == 1 and "missing.json" in out.stderr


def test_render_outputs_all_or_none(tmp_path):
    # The PNG and the EXR named as one file: refused, nothing written.
    (tmp_path / "sub").mkdir()
    out = run("render", "-o", "s.png", "--exr", "sub/../s.png", "--size", "16x16",
              "--strands", "5", cwd=tmp_path)
    assert out.returncode == 2 and "is also the output s.png" in out.stderr, out.stderr
    assert sorted(os.listdir(tmp_path)) == ["sub"]


def test_write_outputs_keeps_every_path_on_failure(tmp_path):
    from marschner._outputs import write_outputs
    (tmp_path / "a.png").write_text("old")

    def fails(path):
        raise OSError("disk full")
    with pytest.raises(OSError, match="disk full"):
        write_outputs([(tmp_path / "a.png", lambda p: open(p, "w").write("new")),
                       (tmp_path / "b.exr", fails)])
    assert (tmp_path / "a.png").read_text() == "old"
    assert sorted(os.listdir(tmp_path)) == ["a.png"]


PARAMS = '{"format": "marschner-params", "format_version": 1, "eta": 1.6}'


@pytest.mark.parametrize("command", [
    ["render", "--size", "16x16", "--strands", "5", "--no-exr"],
    ["plot", "azimuthal", "--dpi", "20"],
])
@pytest.mark.parametrize("how", ["same name", "dot dot", "hard link", "symbolic link"])
def test_no_output_over_an_input(tmp_path, command, how):
    # 1.3 wrote the PNG over keep.json, printed "wrote keep.json" and exited 0.
    (tmp_path / "keep.json").write_text(PARAMS)
    (tmp_path / "sub").mkdir()
    output = {"same name": "keep.json", "dot dot": "sub/../keep.json",
              "hard link": "link.json", "symbolic link": "symlink.json"}[how]
    if how == "hard link":
        os.link(tmp_path / "keep.json", tmp_path / "link.json")
    if how == "symbolic link":
        os.symlink("keep.json", tmp_path / "symlink.json")
    before = sorted(os.listdir(tmp_path))
    out = run(*command, "--params", "keep.json", "-o", output, cwd=tmp_path)
    assert out.returncode == 2, (out.returncode, out.stderr)
    assert "is the input --params keep.json" in out.stderr and "wrote" not in out.stdout
    assert (tmp_path / "keep.json").read_text() == PARAMS
    assert sorted(os.listdir(tmp_path)) == before  # no temporary file left


def test_render_exr_over_the_input_writes_neither(tmp_path):
    pytest.importorskip("OpenEXR", reason="the optional openexr package")
    (tmp_path / "keep.json").write_text(PARAMS)
    out = run("render", "--size", "16x16", "--strands", "5", "--params", "keep.json",
              "-o", "s.png", "--exr", "keep.json", cwd=tmp_path)
    assert out.returncode == 2 and "is the input --params keep.json" in out.stderr
    assert sorted(os.listdir(tmp_path)) == ["keep.json"]


def test_outputs_are_replaced_all_or_none(tmp_path):
    # An old PNG is replaced only when the EXR beside it can be written too: a
    # folder in the EXR's place makes the run fail before anything is renamed.
    pytest.importorskip("OpenEXR", reason="the optional openexr package")
    (tmp_path / "s.png").write_bytes(b"old png")
    (tmp_path / "s.exr").mkdir()
    out = run("render", "--size", "16x16", "--strands", "5", "-o", "s.png", cwd=tmp_path)
    assert out.returncode == 2 and "s.exr: is a directory" in out.stderr
    assert (tmp_path / "s.png").read_bytes() == b"old png"
    assert sorted(os.listdir(tmp_path)) == ["s.exr", "s.png"]


def test_outputs_follow_the_umask(tmp_path):
    out = subprocess.run(["sh", "-c", f"umask 022 && exec {sys.executable} -m marschner "
                          "render --size 8x8 --strands 3 --no-exr -o s.png"],
                         cwd=tmp_path, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "s.png").stat().st_mode & 0o777 == 0o644


@pytest.mark.parametrize("args", [
    ["--light", "-1,1,1"], ["--light", "-.5,-1,1"], ["--alpha-r", "-6"],
    ["--set", "alpha=-0.1,0.05,0.15"], ["--sigma-a", "0.5,0.8,1.4", "--light", "-1,-0.5,1"],
])
def test_negative_numbers(tmp_path, args):
    # 1.3: argument --light: expected one argument.
    out = run("render", "-o", "s.png", "--size", "16x16", "--strands", "5", "--no-exr",
              *args, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert os.listdir(tmp_path) == ["s.png"]


@pytest.mark.parametrize("args,message", [
    (["--alpha-r", "100"], "--alpha-r 100: outside [-60, 60] degrees"),
    (["--alpha-r", "70"], "--alpha-r 70: outside [-60, 60] degrees"),
    (["--beta-r", "95"], "--beta-r 95: outside [1.15e-6, 90] degrees"),
    (["--glint-width", "200"], "--glint-width 200: outside [5.73e-7, 180] degrees"),
    (["--exposure", "-1"], "--exposure -1: must be > 0"),
    (["--light", "0,0,0"], "--light 0,0,0"),
    (["--supersample", "0"], "0 is outside [1, 16]"),
    (["--strands", "0"], "0 is outside [1, 100000]"),
])
def test_usage_errors_in_the_flags_unit(tmp_path, args, message):
    out = run("render", "-o", "s.png", "--size", "16x16", "--no-exr", *args, cwd=tmp_path)
    assert out.returncode == 2, (out.returncode, out.stderr)
    assert message in out.stderr, out.stderr
    assert "pi/2" not in out.stderr  # not the library's radians for a flag in degrees
    assert os.listdir(tmp_path) == []


def test_exit_status_and_help(tmp_path):
    for args in (["--help"], ["render", "--help"], ["plot", "--help"]):
        out = run(*args, cwd=tmp_path)
        assert out.returncode == 0 and out.stdout.startswith("usage:") and not out.stderr
    assert "0 done, 1 failed, 2 usage" in " ".join(run("--help", cwd=tmp_path).stdout.split())
    assert run(cwd=tmp_path).returncode == 2
    assert run("render", "-o", "x.png", "--bogus", cwd=tmp_path).returncode == 2
    # A malformed input file: a failure.
    (tmp_path / "bad.json").write_text("{")
    out = run("render", "-o", "x.png", "--params", "bad.json", cwd=tmp_path)
    assert out.returncode == 1 and "bad.json: not JSON" in out.stderr
    assert sorted(os.listdir(tmp_path)) == ["bad.json"]


def test_missing_packages_name_what_to_install():
    # Never the marschner[plot] extra of a package that is not on the index.
    import marschner.pictures.imagefile as imagefile
    import marschner.pictures.plots as plots
    import marschner.tablefile as tablefile
    for module in (imagefile, plots, tablefile):
        source = open(module.__file__, encoding="utf-8").read()
        assert "marschner[" not in source, module.__name__
    assert "pip install matplotlib" in open(plots.__file__, encoding="utf-8").read()
    assert "pip install openexr" in open(imagefile.__file__, encoding="utf-8").read()
