"""Versions: the loaded library's against the header's, and the refusal to load
a library of another major version (shown with a stand-in version function
preloaded into a child Python process)."""

import os
import shutil
import subprocess
import sys
import textwrap

import pytest

import marschner
from marschner import _library
from marschner._native import lib
import c_reference


def test_versions_agree():
    number = c_reference.version_number()
    assert marschner.LIBRARY_VERSION == (number // 10000, number // 100 % 100, number % 100)
    assert marschner.library_version() == ".".join(map(str, marschner.LIBRARY_VERSION))
    assert marschner.HEADER_VERSION == (lib.MARSCHNER_VERSION_MAJOR,
                                        lib.MARSCHNER_VERSION_MINOR,
                                        lib.MARSCHNER_VERSION_PATCH)
    assert marschner.ABI_VERSION == marschner.HEADER_VERSION[0]


@pytest.mark.parametrize("library,ok", [
    ((1, 0, 0), True), ((1, 0, 7), True), ((1, 3, 0), True),
    ((2, 0, 0), False), ((0, 9, 0), False),
])
def test_check_versions(library, ok):
    if ok:
        _library.check_versions((1, 0, 0), library)
    else:
        with pytest.raises(marschner.LibraryVersionError, match="major versions differ"):
            _library.check_versions((1, 0, 0), library)


def test_older_minor_is_refused():
    with pytest.raises(marschner.LibraryVersionError, match="older than the header"):
        _library.check_versions((1, 2, 0), (1, 1, 9))


def test_version_error_is_an_import_error():
    assert issubclass(marschner.LibraryVersionError, ImportError)
    assert issubclass(marschner.LibraryVersionError, marschner.MarschnerError)


def test_import_refuses_a_library_of_another_major_version(tmp_path):
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.fail("a C compiler is needed to build the stand-in library")
    source = tmp_path / "fake_version.c"
    source.write_text(textwrap.dedent("""\
        unsigned marschner_version_number(void) { return 20000; }
        const char *marschner_version_string(void) { return "2.0.0"; }
        """))
    fake = tmp_path / "libfakeversion.so"
    subprocess.run([cc, "-shared", "-fPIC", "-o", str(fake), str(source)], check=True)
    env = dict(os.environ, LD_PRELOAD=str(fake))
    child = subprocess.run([sys.executable, "-c", "import marschner"], env=env,
                           capture_output=True, text=True, cwd=tmp_path)
    assert child.returncode != 0
    assert "LibraryVersionError" in child.stderr
    assert "libmarschner 2.0.0 was loaded but this package was built against 1." \
        in child.stderr
    # Without the stand-in the same child imports fine.
    ok = subprocess.run([sys.executable, "-c", "import marschner"], capture_output=True,
                        text=True, cwd=tmp_path)
    assert ok.returncode == 0, ok.stderr
