"""A C object owned by Python: freed by close() (or leaving a `with` block) or,
failing that, when collected; calls in flight on other threads keep it alive
until the last one returns (as Model does)."""

import threading

from ._native import ffi


class Owned:
    """Holds `handle` (a cdata pointer) freed by `destroy`; subclasses call
    _acquire()/_release() around every C call that uses it."""

    _kind = "object"

    def _own(self, handle, destroy):
        self._handle = ffi.gc(handle, destroy)
        self._lock = threading.Lock()
        self._calls = 0
        self._closing = False

    def close(self):
        """Frees the C object now (or when the last call in flight returns).
        Calling it again does nothing."""
        with self._lock:
            if self._closing:
                return
            self._closing = True
            if self._calls == 0:
                self._free_locked()

    @property
    def closed(self):
        return self._closing

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _free_locked(self):
        handle, self._handle = self._handle, None
        if handle is not None:
            ffi.release(handle)

    def _acquire(self):
        with self._lock:
            if self._closing:
                raise ValueError(f"the {self._kind} is closed")
            self._calls += 1
            return self._handle

    def _release(self):
        with self._lock:
            self._calls -= 1
            if self._closing and self._calls == 0:
                self._free_locked()

    def _call(self, function, *args):
        """function(handle, *args) with the handle kept alive for the call."""
        handle = self._acquire()
        try:
            return function(handle, *args)
        finally:
            self._release()
