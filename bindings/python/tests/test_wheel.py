"""Versions and the bundled library: __version__ (meson.build's project version)
equals the loaded library's, and a wheel's import uses the library inside it
whatever else is on the system (LD_LIBRARY_PATH holding another libmarschner.so.1
is the case shown)."""

import os
import pathlib
import shutil
import subprocess
import sys
import textwrap

import pytest

import c_reference
import marschner
from marschner import _bundled


def test_version_equals_library_version():
    assert marschner.__version__ == marschner.library_version()
    assert tuple(map(int, marschner.__version__.split("."))) == marschner.HEADER_VERSION


@pytest.mark.skipif(marschner.BUNDLED_LIBRARY is None,
                    reason="the package was built against a library outside it (setup.py)")
def test_the_bundled_library_is_the_loaded_one():
    assert os.path.samefile(c_reference.loaded_library_path(), _bundled.PATH)
    assert pathlib.Path(_bundled.PATH).parent == pathlib.Path(marschner.__file__).parent


@pytest.mark.skipif(marschner.BUNDLED_LIBRARY is None,
                    reason="the package was built against a library outside it (setup.py)")
def test_another_libmarschner_on_the_path_is_ignored(tmp_path):
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.skip("no C compiler to build the stand-in library")
    source = tmp_path / "other.c"
    source.write_text(textwrap.dedent("""\
        unsigned marschner_version_number(void) { return 19900; }
        const char *marschner_version_string(void) { return "1.99.0"; }
        """))
    subprocess.run([cc, "-shared", "-fPIC", "-Wl,-soname,libmarschner.so.1", "-o",
                    str(tmp_path / "libmarschner.so.1"), str(source)], check=True)
    env = dict(os.environ, LD_LIBRARY_PATH=str(tmp_path))
    child = subprocess.run([sys.executable, "-c",
                            "import marschner; print(marschner.library_version())"],
                           env=env, capture_output=True, text=True, cwd=tmp_path)
    assert child.returncode == 0, child.stderr
    assert child.stdout.strip() == marschner.__version__
