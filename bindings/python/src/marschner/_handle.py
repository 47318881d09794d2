"""A C object owned by Python: freed by close() (or leaving a `with` block) or,
failing that, when collected; calls in flight on other threads keep it alive
until the last one returns (as Model does)."""

from __future__ import annotations

import threading
from typing import Any, Callable, TypeVar

from ._native import ffi

_Self = TypeVar("_Self", bound="Owned")


class Owned:
    """Holds `handle` (a cdata pointer) freed by `destroy`; subclasses call
    _acquire()/_release() around every C call that uses it."""

    _kind = "object"
    _handle: Any
    _lock: threading.Lock
    _calls: int
    _closing: bool

    def _own(self, handle: Any, destroy: Callable[[Any], None]) -> None:
        self._handle = ffi.gc(handle, destroy)
        self._lock = threading.Lock()
        self._calls = 0
        self._closing = False

    def close(self) -> None:
        """Frees the C object now (or when the last call in flight returns).
        Calling it again does nothing."""
        with self._lock:
            if self._closing:
                return
            self._closing = True
            if self._calls == 0:
                self._free_locked()

    @property
    def closed(self) -> bool:
        return self._closing

    def __enter__(self: "_Self") -> "_Self":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _free_locked(self) -> None:
        handle, self._handle = self._handle, None
        if handle is not None:
            ffi.release(handle)

    def _acquire(self) -> Any:
        with self._lock:
            if self._closing:
                raise ValueError(f"the {self._kind} is closed")
            self._calls += 1
            return self._handle

    def _release(self) -> None:
        with self._lock:
            self._calls -= 1
            if self._closing and self._calls == 0:
                self._free_locked()

    def _call(self, function: Callable[..., Any], *args: Any) -> Any:
        """function(handle, *args) with the handle kept alive for the call."""
        handle = self._acquire()
        try:
            return function(handle, *args)
        finally:
            self._release()
