"""read_table/write_table against docs/tables.md: the bundled data/brown-fiber.csv,
round trips, the refusals, and, where the tracer is built beside the loaded
library, the files marschner-trace writes in both formats."""

import pathlib
import subprocess

import numpy as np
import pytest

import c_reference
import marschner

REPO = pathlib.Path(__file__).resolve().parents[3]
BROWN = REPO / "data" / "brown-fiber.csv"
TRACER = (pathlib.Path(c_reference.loaded_library_path()).parent.parent /
          "tools/marschner-trace/marschner-trace")


def small_table(sigma=True):
    theta_i, phi_i, theta_r, phi_r = np.meshgrid([-30.0, 0.0, 30.0], [0.0], [-45.0, 45.0],
                                                 [-90.0, 0.0, 90.0, 180.0], indexing="ij")
    n = theta_i.size
    value = np.linspace(0.01, 1.0, 3 * n).reshape(n, 3)
    return marschner.SampleTable(theta_i.ravel(), phi_i.ravel(), theta_r.ravel(),
                                 phi_r.ravel(), value=value,
                                 sigma=value / 10 if sigma else None,
                                 metadata={"quantity": "S", "units": "1/sr"})


@pytest.mark.skipif(not BROWN.exists(), reason="data/brown-fiber.csv is in the source tree only")
def test_brown_fiber(tmp_path):
    table = marschner.read_table(BROWN)
    assert table.metadata["quantity"] == "S" and table.metadata["eta"] == "1.55"
    assert table.value.shape == (len(table), 3) and len(table) > 100
    out = tmp_path / "copy.csv"
    marschner.write_table(out, table)
    again = marschner.read_table(out)
    for name in ("theta_i", "phi_i", "theta_r", "phi_r", "value", "sigma"):
        assert np.array_equal(getattr(again, name), getattr(table, name)), name
    assert again.metadata == table.metadata


def test_csv_round_trip_is_exact(tmp_path, rng):
    table = small_table()
    table.value = rng.uniform(1e-300, 1e3, table.value.shape)
    marschner.write_table(tmp_path / "t.csv", table)
    again = marschner.read_table(tmp_path / "t.csv")
    assert np.array_equal(again.value, table.value) and again.metadata == table.metadata


def test_exr_round_trip(tmp_path):
    pytest.importorskip("OpenEXR", reason="the optional openexr package")
    table = small_table()
    marschner.write_table(tmp_path / "t.exr", table)
    again = marschner.read_table(tmp_path / "t.exr")
    # EXR stores 32-bit floats; the grid order puts theta_i slowest, phi_r fastest.
    assert np.array_equal(again.value, table.value.astype(np.float32).astype(np.float64))
    assert np.array_equal(again.theta_r, table.theta_r)
    assert again.metadata == dict(sorted(table.metadata.items()))


def test_exr_refuses_a_partial_grid(tmp_path):
    pytest.importorskip("OpenEXR", reason="the optional openexr package")
    table = small_table()
    for name in ("theta_i", "phi_i", "theta_r", "phi_r", "value", "sigma"):
        setattr(table, name, getattr(table, name)[:-1])
    with pytest.raises(marschner.TableFileError, match="full grid"):
        marschner.write_table(tmp_path / "t.exr", table)
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("text, needle", [
    ("theta_i,phi_i,theta_r,phi_r,R,G\n0,0,0,0,1,1\n", "lacks the column 'B'"),
    ("theta_i,phi_i,theta_r,phi_r,R,G,B,sigma_R\n0,0,0,0,1,1,1,1\n", "some but not all"),
    ("theta_i,phi_i,theta_r,phi_r,R,G,B,R\n", "appears twice"),
    ("theta_i,phi_i,theta_r,phi_r,R,G,B\n0,0,0,0,1,1,0x1p-3\n", ":2: column B: '0x1p-3' is not a number"),
    ("theta_i,phi_i,theta_r,phi_r,R,G,B\n0,0,0,0,1,1,nan\n", "not a finite number"),
    ("theta_i,phi_i,theta_r,phi_r,R,G,B\n0,0,0,0,1,1,1e999\n", "not a finite number"),
    ("theta_i,phi_i,theta_r,phi_r,R,G,B\n91,0,0,0,1,1,1\n", "theta outside"),
    ("theta_i,phi_i,theta_r,phi_r,R,G,B\n0,0,0,0,1,1\n", "6 fields where the header names 7"),
    ("# a = 1\n# a = 2\n", ":2: metadata key 'a' appears twice"),
    ("# a b = 1\n", "metadata key 'a b'"),
    ("# just a comment\n", "no header line"),
    ("theta_i,phi_i,theta_r,phi_r,R,G,B\n", "no samples"),
])
def test_csv_refusals(tmp_path, text, needle):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(marschner.TableFileError, match=needle.replace("(", r"\(")):
        marschner.read_table(path)


# The one rule for metadata values, as tools/tables applies it (test_tables.cpp has
# the same list): refused by the writer, by the CSV reader where a line can hold
# the value, each time naming the key.
BAD_VALUES = [
    ("1.5\x005", "NUL", False),
    ("1.55\n", "line feed", False),
    ("1.5\r5", "carriage return", True),
    ("1.5\x1b[2J", "control character", True),
    ("1.5\x7f", "control character", True),
    (" 1.55", "space or tab", False),
    ("1.55\t", "space or tab", False),
]


@pytest.mark.parametrize("value, says, csv_line", BAD_VALUES)
def test_metadata_value_rule(tmp_path, value, says, csv_line):
    table = small_table()
    table.metadata["eta"] = value
    with pytest.raises(marschner.TableFileError, match=f"metadata value of 'eta' {'.*'}{says}"):
        marschner.write_table(tmp_path / "t.csv", table)
    assert not list(tmp_path.iterdir())
    if csv_line:
        path = tmp_path / "bad.csv"
        path.write_bytes(("# eta = " + value + "\ntheta_i,phi_i,theta_r,phi_r,R,G,B\n"
                          "0,0,0,0,1,1,1\n").encode())
        with pytest.raises(marschner.TableFileError, match=f":1: metadata value of 'eta'.*{says}"):
            marschner.read_table(path)


def test_metadata_value_with_a_tab_inside_round_trips(tmp_path):
    table = small_table()
    table.metadata["note"] = "a\ttab, commas = and # inside"
    marschner.write_table(tmp_path / "t.csv", table)
    assert marschner.read_table(tmp_path / "t.csv").metadata == table.metadata


def test_csv_accepts_spaces_cr_and_subnormals(tmp_path):
    path = tmp_path / "ok.csv"
    path.write_bytes(b"# k = v \r\n\r\n R, G ,B,theta_i,phi_i,theta_r,phi_r\r\n"
                     b"4.9e-324, 1 ,2,-90,360,90,-360\r\n")
    table = marschner.read_table(path)
    assert table.value.tolist() == [[5e-324, 1.0, 2.0]] and table.metadata == {"k": "v"}
    assert (table.theta_i[0], table.phi_r[0]) == (-90.0, -360.0)


def test_write_refuses_and_keeps_the_old_file(tmp_path):
    path = tmp_path / "t.csv"
    path.write_text("old")
    bad = small_table()
    bad.value[0, 0] = np.nan
    with pytest.raises(marschner.TableFileError, match="not a finite number"):
        marschner.write_table(path, bad)
    with pytest.raises(marschner.TableFileError, match="unknown table format"):
        marschner.write_table(tmp_path / "t.txt", small_table())
    assert path.read_text() == "old" and sorted(p.name for p in tmp_path.iterdir()) == ["t.csv"]


@pytest.mark.skipif(not TRACER.exists(), reason="marschner-trace is built in a meson build "
                    "tree only, not in the wheel")
def test_tracer_files(tmp_path):
    pytest.importorskip("OpenEXR", reason="the optional openexr package")
    args = [str(TRACER), "--theta-i", "-30,0,30", "--theta-bins", "6", "--phi-bins", "8",
            "--rays", "2000", "--threads", "1", "--quiet", "--digits", "17"]
    for ext in ("csv", "exr"):
        subprocess.run(args + [str(tmp_path / f"trace.{ext}")], check=True)
    csv = marschner.read_table(tmp_path / "trace.csv")
    exr = marschner.read_table(tmp_path / "trace.exr")
    # The tracer writes the same samples; EXR rounds them to 32-bit floats.
    for name in ("theta_i", "phi_i", "theta_r", "phi_r"):
        assert np.array_equal(getattr(exr, name), getattr(csv, name)), name
    assert np.array_equal(exr.value, csv.value.astype(np.float32).astype(np.float64))
    assert exr.metadata == dict(sorted(csv.metadata.items()))
    # Written back by Python: the CSV byte for byte, the EXR to the same values.
    marschner.write_table(tmp_path / "py.csv", csv)
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "trace.csv").read_bytes()
    marschner.write_table(tmp_path / "py.exr", exr)
    again = marschner.read_table(tmp_path / "py.exr")
    assert np.array_equal(again.value, exr.value) and np.array_equal(again.sigma, exr.sigma)
