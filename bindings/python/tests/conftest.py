"""Shared fixtures. The independent side of the value tests is the C library
itself, called through ctypes (tests/c_reference.py), never this package."""

import math

import numpy as np
import pytest

import marschner


@pytest.fixture
def model():
    with marschner.Model() as m:
        yield m


@pytest.fixture
def rng():
    return np.random.default_rng(20030727)


DEG = math.pi / 180.0
