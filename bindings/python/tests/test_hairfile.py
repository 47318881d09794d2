"""marschner.hairfile: Cem Yuksel's .hair format, read against bytes laid out by
hand here from the format's description (struct, not the module's writer), round
trips through the writer, hostile files refused with HairFileError, and the
Mitsuba curve file it writes loaded by Mitsuba 3 (where mitsuba is installed;
required where MARSCHNER_REQUIRE_MITSUBA=1, as in scripts/run-tests.sh)."""

import os
import struct
import time

import numpy as np
import pytest

from marschner import hairfile
from marschner.hairfile import HairFileError


def _header(strands, points, arrays, segments=0, thickness=1.0, transparency=0.0,
            color=(1.0, 1.0, 1.0), info=b"", signature=b"HAIR"):
    # The 128-byte header, field by field as the format lays it out.
    head = signature + struct.pack("<IIII", strands, points, arrays, segments)
    head += struct.pack("<ff", thickness, transparency) + struct.pack("<3f", *color)
    head += info.ljust(88, b"\0")
    assert len(head) == 128
    return head


def _two_strands():
    """Two strands, of 2 and 3 points, every array present."""
    segments = [1, 2]
    points = np.array([[0, 0, 0], [0, 1, 0], [1, 0, 0], [1, 1, 0.5], [1, 2, 1]], np.float32)
    thickness = np.array([0.1, 0.05, 0.2, 0.15, 0.1], np.float32)
    transparency = np.array([0, 0.5, 0, 0.25, 1], np.float32)
    color = np.arange(15, dtype=np.float32).reshape(5, 3) / 15
    data = _header(2, 5, 31, info=b"two strands") + struct.pack("<2H", *segments)
    data += points.tobytes() + thickness.tobytes() + transparency.tobytes() + color.tobytes()
    return data, segments, points, thickness, transparency, color


def test_reads_every_array_as_laid_out(tmp_path):
    data, segments, points, thickness, transparency, color = _two_strands()
    path = tmp_path / "two.hair"
    path.write_bytes(data)
    hair = hairfile.read(path)
    assert hair.segments.tolist() == segments and hair.info == "two strands"
    assert hair.offsets.tolist() == [0, 2, 5]
    np.testing.assert_array_equal(hair.points, points)
    np.testing.assert_array_equal(hair.thickness, thickness)
    np.testing.assert_array_equal(hair.transparency, transparency)
    np.testing.assert_array_equal(hair.color, color)
    assert [len(s) for s in hair.strands()] == [2, 3]


def test_defaults_stand_in_for_missing_arrays():
    points = np.arange(18, dtype=np.float32).reshape(6, 3)
    data = _header(3, 6, hairfile.POINTS, segments=1, thickness=0.02, transparency=0.3,
                   color=(0.5, 0.25, 0.125)) + points.tobytes()
    hair = hairfile.parse(data)
    assert hair.segments.tolist() == [1, 1, 1]
    assert np.all(hair.thickness == np.float32(0.02))
    assert np.all(hair.transparency == np.float32(0.3))
    np.testing.assert_array_equal(hair.color, np.tile([0.5, 0.25, 0.125], (6, 1)))


def test_writer_round_trips(tmp_path, rng):
    strands = [rng.normal(size=(n, 3)) for n in (2, 7, 30, 4)]
    n = sum(len(s) for s in strands)
    thickness = rng.uniform(0.01, 0.1, n)
    color = rng.random((n, 3))
    path = tmp_path / "lock.hair"
    hairfile.write(path, strands, thickness=thickness, color=color, info="a lock")
    hair = hairfile.read(path)
    assert hair.arrays == hairfile.SEGMENTS | hairfile.POINTS | hairfile.THICKNESS | \
        hairfile.COLOR
    assert hair.segments.tolist() == [1, 6, 29, 3] and hair.info == "a lock"
    np.testing.assert_array_equal(hair.points, np.concatenate(strands).astype(np.float32))
    np.testing.assert_array_equal(hair.thickness, thickness.astype(np.float32))
    np.testing.assert_array_equal(hair.color, color.astype(np.float32))
    # Strands of one length: no segments array, the header's default instead.
    hairfile.write(path, [rng.normal(size=(5, 3)) for _ in range(3)], default_thickness=0.3)
    hair = hairfile.read(path)
    assert hair.arrays == hairfile.POINTS and hair.segments.tolist() == [4, 4, 4]
    assert os.path.getsize(path) == 128 + 15 * 12


@pytest.mark.parametrize("cut", [0, 3, 127, 128, 129, 131, 200, -1])
def test_a_truncated_file_is_refused(cut):
    data = _two_strands()[0]
    with pytest.raises(HairFileError, match="shorter|truncated"):
        hairfile.parse(data[:cut] if cut >= 0 else data[:-1])


def test_a_longer_file_is_refused():
    with pytest.raises(HairFileError, match="longer than its header says"):
        hairfile.parse(_two_strands()[0] + b"\0")


def test_counts_that_lie_are_refused():
    data, segments, points, thickness, transparency, color = _two_strands()
    body = data[128:]
    # More points than the arrays hold: the size does not match.
    with pytest.raises(HairFileError, match="truncated"):
        hairfile.parse(_header(2, 6, 31) + body)
    # Segments that add up to other than the points: 1 + 3 + 2 strands = 6, not 5.
    lying = _header(2, 5, 31) + struct.pack("<2H", 1, 3) + body[4:]
    with pytest.raises(HairFileError, match="makes 6 points for 2 strands, but the header says 5"):
        hairfile.parse(lying)
    # A default segment count that does not make the points.
    with pytest.raises(HairFileError, match="default of 2 segments a strand"):
        hairfile.parse(_header(2, 5, hairfile.POINTS, segments=2) + points.tobytes())


def test_huge_counts_are_refused_before_any_allocation():
    start = time.perf_counter()
    for strands, points in ((2**32 - 1, 2**32 - 1), (1, 2**32 - 1), (2**32 - 1, 2)):
        with pytest.raises(HairFileError, match="truncated"):
            hairfile.parse(_header(strands, points, 31) + b"\0" * 64)
    assert time.perf_counter() - start < 1.0, "the counts were acted on before checked"


def test_bad_signatures_and_flags_are_refused():
    data = _two_strands()[0]
    with pytest.raises(HairFileError, match="not a .hair file"):
        hairfile.parse(b"HAIX" + data[4:])
    with pytest.raises(HairFileError, match="unknown array flags 0x20"):
        hairfile.parse(_header(2, 5, 31 | 32) + data[128:])
    with pytest.raises(HairFileError, match="no points array"):
        hairfile.parse(_header(1, 2, hairfile.SEGMENTS) + struct.pack("<H", 1))


@pytest.mark.parametrize("field, index, value, message", [
    ("points", 7, np.nan, "position of point 2 is not finite"),
    ("points", 0, np.inf, "position of point 0 is not finite"),
    ("thickness", 3, np.nan, "thickness of point 3 is not finite"),
    ("thickness", 1, -0.5, "thickness of point 1 is -0.5, not > 0"),
    ("transparency", 4, np.inf, "transparency of point 4 is not finite"),
    ("color", 5, np.nan, "colour of point 1 is not finite"),
])
def test_non_finite_values_are_refused(field, index, value, message):
    data, segments, points, thickness, transparency, color = _two_strands()
    arrays = {"points": points, "thickness": thickness, "transparency": transparency,
              "color": color}
    arrays[field] = arrays[field].copy()
    arrays[field].reshape(-1)[index] = value
    bad = data[:132] + b"".join(arrays[k].tobytes() for k in
                                ("points", "thickness", "transparency", "color"))
    with pytest.raises(HairFileError, match=message):
        hairfile.parse(bad)


def test_a_bad_default_thickness_is_refused():
    points = np.zeros((2, 3), np.float32)
    with pytest.raises(HairFileError, match=r"thickness of point 0 is 0.0, not > 0 \(the header"):
        hairfile.parse(_header(1, 2, hairfile.POINTS, segments=1, thickness=0.0)
                       + points.tobytes())


def test_mitsuba_curve_file(tmp_path):
    data, segments, points, thickness, transparency, color = _two_strands()
    hair = hairfile.parse(data)
    path = tmp_path / "curves.txt"
    assert hair.write_mitsuba_curves(path, scale=2.0) == 2
    blocks = path.read_text().strip().split("\n\n")
    rows = [np.array([[float(x) for x in line.split()] for line in b.splitlines()])
            for b in blocks]
    # The first and last points repeated: 4 and 5 control points, then the far curve.
    assert [len(r) for r in rows] == [4, 5, 4]
    np.testing.assert_allclose(rows[1][1:-1, :3], 2.0 * points[2:], rtol=1e-6)
    np.testing.assert_allclose(rows[1][1:-1, 3], thickness[2:], rtol=1e-6)  # r = 2 t / 2
    np.testing.assert_array_equal(rows[1][0], rows[1][1])
    with pytest.raises(ValueError, match="scale"):
        hair.write_mitsuba_curves(path, scale=float("nan"))
    # Nothing half-written where the folder does not exist.
    with pytest.raises(OSError):
        hair.write_mitsuba_curves(tmp_path / "no" / "curves.txt")
    assert not (tmp_path / "no").exists()


def test_mitsuba_loads_the_curves(tmp_path, rng):
    try:
        import marschner.mitsuba  # noqa: F401  (before mitsuba: Dr.Jit's LLVM)
        import mitsuba as mi
    except ImportError as e:
        if os.environ.get("MARSCHNER_REQUIRE_MITSUBA") == "1":
            pytest.fail(f"mitsuba is not installed: {e}", pytrace=False)
        pytest.skip(f"mitsuba is not installed here ({e})")
    mi.set_variant("scalar_rgb")
    strands = [np.cumsum(rng.normal(0, 0.1, (12, 3)), axis=0) + [k, 0, 0] for k in range(5)]
    path = tmp_path / "five.hair"
    hairfile.write(path, strands, default_thickness=0.02)
    curves = tmp_path / "five.txt"
    hairfile.read(path).write_mitsuba_curves(curves)
    shape = mi.load_dict({"type": "bsplinecurve", "filename": str(curves)})
    box = shape.bbox()
    lo = np.concatenate(strands).min(axis=0)
    hi = np.concatenate(strands).max(axis=0)
    # The B-spline stays inside its control points' hull; the far end curve widens
    # the box beyond the strands, so compare the near corner only.
    assert np.all(np.array(box.min) >= lo - 0.02)
    assert np.all(np.array(box.min) <= lo + 0.2)
    assert np.all(np.array(box.max) >= hi - 0.2)
