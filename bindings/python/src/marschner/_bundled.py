"""Loads the libmarschner.so.1 that a wheel holds beside the extension, before the
extension itself.

The extension asks the dynamic linker for the soname libmarschner.so.1 and finds
it through its run path $ORIGIN; LD_LIBRARY_PATH, which comes first for a
DT_RUNPATH, could still hand it another library of that soname. Loading this
package's copy first by its full path settles it: the linker reuses an object
already loaded under the wanted soname. A package built against a library
elsewhere (bindings/python/setup.py) has no copy here and loads nothing.
"""

from __future__ import annotations

import ctypes
import os
from typing import Optional

SONAME = "libmarschner.so.1"
PATH = os.path.join(os.path.dirname(os.path.abspath(__file__)), SONAME)


def load() -> Optional[str]:
    """The bundled library's path once loaded, or None when the package has none."""
    if not os.path.exists(PATH):
        return None
    ctypes.CDLL(PATH, mode=ctypes.RTLD_GLOBAL)
    return PATH


BUNDLED_LIBRARY = load()
