# The cffi extension needs setup(cffi_modules=...); everything else is in pyproject.toml.
# The version is meson.build's project version, written into marschner/_version.py
# of the build as the meson build of the wheel writes it.
import os
import re

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
MESON_BUILD = os.path.join(HERE, "..", "..", "meson.build")
TEMPLATE = os.path.join(HERE, "src", "marschner", "_version.py.in")


def project_version():
    with open(MESON_BUILD, encoding="utf-8") as f:
        found = re.search(r"project\([^)]*?version\s*:\s*'([^']+)'", f.read(), re.S)
    if not found:
        raise RuntimeError(f"{MESON_BUILD}: no project version")
    return found.group(1)


class BuildPyWithVersion(build_py):
    def run(self):
        super().run()
        with open(TEMPLATE, encoding="utf-8") as f:
            text = f.read().replace("@VERSION@", project_version())
        target = os.path.join(self.build_lib, "marschner", "_version.py")
        with open(target, "w", encoding="utf-8") as f:
            f.write(text)


setup(version=project_version(), cffi_modules=["ffi/build.py:ffibuilder"],
      cmdclass={"build_py": BuildPyWithVersion})
