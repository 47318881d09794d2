"""Loads the extension and refuses a library whose major version differs.

The extension was compiled against one header (its MARSCHNER_VERSION_*); the
shared library loaded at run time reports its own version. A different major
version means a different ABI; an older minor version may lack what the header
declares (a smaller params struct, say). Either is refused at import.
"""

from __future__ import annotations

from typing import Tuple

from ._native import ffi, lib
from .errors import LibraryVersionError


def _split(number: int) -> Tuple[int, int, int]:
    return (number // 10000, number // 100 % 100, number % 100)


HEADER_VERSION: Tuple[int, int, int] = (lib.MARSCHNER_VERSION_MAJOR, lib.MARSCHNER_VERSION_MINOR,
                  lib.MARSCHNER_VERSION_PATCH)
LIBRARY_VERSION = _split(lib.marschner_version_number())
LIBRARY_VERSION_STRING: str = ffi.string(lib.marschner_version_string()).decode("ascii")
# The ABI is the major version (the library's soversion).
ABI_VERSION: int = HEADER_VERSION[0]


def check_versions(header: Tuple[int, int, int], library: Tuple[int, int, int]) -> None:
    """Raises LibraryVersionError unless `library` (major, minor, patch) can serve
    an extension built against `header`."""
    h = ".".join(map(str, header))
    got = ".".join(map(str, library))
    if library[0] != header[0]:
        raise LibraryVersionError(
            f"libmarschner {got} was loaded but this package was built against {h}: "
            f"major versions differ (ABI {library[0]} is not {header[0]}); rebuild the "
            "package against the library it is to use")
    if library[:2] < header[:2]:
        raise LibraryVersionError(
            f"libmarschner {got} was loaded but this package was built against {h}: "
            "the library is older than the header; install a library at least as new")


check_versions(HEADER_VERSION, LIBRARY_VERSION)

__all__ = ["ffi", "lib", "HEADER_VERSION", "LIBRARY_VERSION", "LIBRARY_VERSION_STRING",
           "ABI_VERSION", "check_versions"]
