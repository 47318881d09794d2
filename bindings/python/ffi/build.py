"""Builds the extension module marschner._native with cffi in out-of-line API mode,
against a libmarschner built or installed beforehand (bindings/python/setup.py;
scripts/python-venv.sh). The wheel of `pip install .` at the repository's top
builds the library itself instead (pyproject.toml, bindings/python/meson.build).

The C compiler compiles ffi/declarations.h against the real <marschner/marschner.h>,
so a declaration that disagrees with the header fails the build. The library and
its header are found, in this order, from:

1. MARSCHNER_BUILD_DIR: a meson build directory of this repository;
2. MARSCHNER_INCLUDE_DIR and MARSCHNER_LIBRARY_DIR, both set;
3. pkg-config's `marschner` (an installed library; PKG_CONFIG_PATH is honoured);
4. the repository's own `build` directory, as scripts/run-main.sh makes it.

The library directory is recorded as the extension's run path, so the module
loads the library it was built against without LD_LIBRARY_PATH.
"""

import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from emit import new_builder  # noqa: E402  (ffi/ is not a package)

REPO_ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
REPO_INCLUDE = os.path.join(REPO_ROOT, "libmarschner", "include")
LIBRARY = "libmarschner.so"


class LibraryNotFound(RuntimeError):
    pass


def _from_meson_build_dir(build_dir):
    build_dir = os.path.abspath(build_dir)
    lib_dir = os.path.join(build_dir, "libmarschner")
    if not os.path.exists(os.path.join(lib_dir, LIBRARY)):
        raise LibraryNotFound(
            f"MARSCHNER_BUILD_DIR={build_dir}: no libmarschner/{LIBRARY} there; "
            "run `meson compile -C` on it first")
    return [REPO_INCLUDE], [lib_dir]


def _from_pkg_config():
    pkg_config = shutil.which("pkg-config")
    if not pkg_config:
        return None
    query = subprocess.run([pkg_config, "--cflags-only-I", "--libs-only-L", "marschner"],
                           capture_output=True, text=True)
    if query.returncode != 0:
        return None
    flags = query.stdout.split()
    include_dirs = [f[2:] for f in flags if f.startswith("-I")]
    library_dirs = [f[2:] for f in flags if f.startswith("-L")]
    if not library_dirs:
        libdir = subprocess.run([pkg_config, "--variable=libdir", "marschner"],
                                capture_output=True, text=True).stdout.strip()
        library_dirs = [libdir] if libdir else []
    return include_dirs, library_dirs


def locate_library():
    """Returns (include_dirs, library_dirs) holding the header and the library."""
    build_dir = os.environ.get("MARSCHNER_BUILD_DIR")
    if build_dir:
        return _from_meson_build_dir(build_dir)
    include_dir = os.environ.get("MARSCHNER_INCLUDE_DIR")
    library_dir = os.environ.get("MARSCHNER_LIBRARY_DIR")
    if include_dir or library_dir:
        if not (include_dir and library_dir):
            raise LibraryNotFound(
                "set both MARSCHNER_INCLUDE_DIR and MARSCHNER_LIBRARY_DIR, or neither")
        return [os.path.abspath(include_dir)], [os.path.abspath(library_dir)]
    found = _from_pkg_config()
    if found is not None:
        return found
    repo_build = os.path.join(REPO_ROOT, "build")
    if os.path.exists(os.path.join(repo_build, "libmarschner", LIBRARY)):
        return _from_meson_build_dir(repo_build)
    raise LibraryNotFound(
        "libmarschner not found: build it with meson and set MARSCHNER_BUILD_DIR to the "
        "build directory, or install it (`meson install`) so that pkg-config finds "
        "`marschner`, or set MARSCHNER_INCLUDE_DIR and MARSCHNER_LIBRARY_DIR")


def make_builder():
    include_dirs, library_dirs = locate_library()
    # --enable-new-dtags writes DT_RUNPATH, which LD_LIBRARY_PATH may override.
    run_path = [f"-Wl,-rpath,{d}" for d in library_dirs]
    return new_builder(
        os.path.join(HERE, "declarations.h"),
        include_dirs=include_dirs,
        library_dirs=library_dirs,
        libraries=["marschner"],
        extra_link_args=["-Wl,--enable-new-dtags", *run_path],
    )


ffibuilder = make_builder()

if __name__ == "__main__":
    ffibuilder.compile(verbose=True)
