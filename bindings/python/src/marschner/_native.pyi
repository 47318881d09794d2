# The cffi extension compiled from ffi/declarations.h: `ffi` is its cffi.FFI and
# `lib` its functions, constants and enumerators, typed by cffi at run time only.
from typing import Any

ffi: Any
lib: Any
