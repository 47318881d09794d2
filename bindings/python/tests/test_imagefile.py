"""The PNG writer against an independent decoder (Pillow), sRGB encoding
against IEC 61966-2-1's formula, and the all-or-nothing file write."""

import math
import os

import numpy as np
import pytest
from PIL import Image

from marschner._outputs import write_outputs
from marschner.pictures import imagefile


def test_png_decodes_to_the_same_pixels(tmp_path, rng):
    for shape in [(1, 1, 3), (7, 13, 3), (64, 5, 3)]:
        pixels = rng.integers(0, 256, shape, dtype=np.uint8)
        path = tmp_path / "p.png"
        imagefile.write_png(path, pixels)
        with Image.open(path) as im:
            im.verify()  # CRCs and structure
        with Image.open(path) as im:
            assert im.mode == "RGB" and im.size == (shape[1], shape[0])
            assert np.array_equal(np.asarray(im), pixels)


@pytest.mark.parametrize("pixels", [np.zeros((4, 4, 3), np.float64),
                                    np.zeros((4, 4), np.uint8),
                                    np.zeros((0, 4, 3), np.uint8)])
def test_png_refuses_bad_pixels(pixels):
    with pytest.raises(ValueError):
        imagefile.png_bytes(pixels)


def test_srgb_encoding():
    x = np.array([0.0, 0.0031308, 0.5, 1.0, 2.0, -1.0])
    expected = [0.0, 12.92 * 0.0031308, 1.055 * 0.5 ** (1 / 2.4) - 0.055, 1.0, 1.0, 0.0]
    np.testing.assert_allclose(imagefile.srgb_encode(x), expected, rtol=1e-12, atol=1e-15)
    # The two pieces meet at the threshold (to the standard's rounding).
    assert abs(1.055 * 0.0031308 ** (1 / 2.4) - 0.055 - 12.92 * 0.0031308) < 1e-4


def test_tone_mapping_refuses_nan():
    with pytest.raises(ValueError, match="non-finite"):
        imagefile.to_srgb8(np.array([[[math.nan, 0.0, 0.0]]]), 1.0)


def test_failed_write_leaves_the_old_file(tmp_path):
    path = tmp_path / "image.png"
    path.write_bytes(b"old")

    def failing(tmp):
        with open(tmp, "wb") as f:
            f.write(b"half")
        raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"):
        write_outputs([(path, failing)])
    assert path.read_bytes() == b"old"
    assert sorted(os.listdir(tmp_path)) == ["image.png"]


def test_write_into_missing_directory_fails_cleanly(tmp_path):
    with pytest.raises(OSError):
        imagefile.write_png(tmp_path / "missing" / "x.png", np.zeros((2, 2, 3), np.uint8))
    assert os.listdir(tmp_path) == []


def test_written_files_follow_the_umask(tmp_path):
    old = os.umask(0o022)
    try:
        imagefile.write_png(tmp_path / "x.png", np.zeros((2, 2, 3), np.uint8))
    finally:
        os.umask(old)
    assert (tmp_path / "x.png").stat().st_mode & 0o777 == 0o644
