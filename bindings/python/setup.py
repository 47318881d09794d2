# The cffi extension needs setup(cffi_modules=...); everything else is in pyproject.toml.
from setuptools import setup

setup(cffi_modules=["ffi/build.py:ffibuilder"])
