"""Output files all or none, never over an input: the rule of the C tools
(tools/common/output_files.h), for every Python call and command that writes.

Each output is checked against the inputs and the other outputs as a file (device
and inode where it exists, else the real path of its folder and its name, so
`a.png` and `sub/../a.png` or a hard link are one file), refused if it is a
directory or its folder is missing, and written to a temporary file beside it
(NAME.tmp-XXXXXXXXXXXX.EXT, created as a plain open() would create it: mode
0666 less the umask, 0644 under the usual 022). Only when every one is complete
are they renamed into place; a failed rename puts back the files already
replaced, and on any failure every temporary file is removed.
"""

from __future__ import annotations

import errno
import os
import secrets
from typing import Callable, Iterable, List, Optional, Sequence, Tuple, Union

PathLike = Union[str, "os.PathLike[str]"]
Writer = Callable[[str], object]


class OutputError(ValueError):
    """An output names an input, another output or a directory; the message names
    the paths as the caller gave them. (A missing folder is a FileNotFoundError.)"""


def _identity(path: str) -> str:
    """Which file `path` names: device and inode where it exists, else the real path
    of its folder and its name. OutputError when the folder does not exist."""
    try:
        st = os.stat(path)
    except OSError:
        folder = os.path.dirname(path) or "."
        if not os.path.isdir(folder):
            raise FileNotFoundError(errno.ENOENT, f"{path}: its folder {folder} does not "
                                                  "exist") from None
        return f"path:{os.path.realpath(folder)}/{os.path.basename(path)}"
    return f"inode:{st.st_dev}:{st.st_ino}"


def _create_beside(path: str, tag: str) -> str:
    """A new empty file in path's folder, NAME<tag>XXXXXXXXXXXX.EXT, with the mode a
    plain create gives (the kernel applies the umask to 0666)."""
    folder, name = os.path.split(path)
    stem, ext = os.path.splitext(name)
    if not stem:  # ".hidden": no extension to keep
        stem, ext = name, ""
    for _ in range(100):
        candidate = os.path.join(folder, f"{stem}{tag}{secrets.token_hex(6)}{ext}")
        try:
            fd = os.open(candidate, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        except OSError as e:
            raise OSError(e.errno, f"{path}: cannot create a file in "
                                   f"{folder or '.'}: {e.strerror}") from None
        os.close(fd)
        return candidate
    raise FileExistsError(f"{path}: no free temporary name in {folder or '.'}")


def _remove(path: str) -> None:
    try:
        os.unlink(path)
    except FileNotFoundError:
        pass


class OutputFiles:
    """The outputs of one call or command: `with OutputFiles(outputs, inputs) as
    files:`, write each to files.temporary(path), then files.commit(). Leaving the
    block without commit() removes every temporary file. `inputs` are (label, path)
    pairs or paths; a label such as "--params" names the input in messages."""

    def __init__(self, outputs: Sequence[PathLike],
                 inputs: Iterable[Union[PathLike, Tuple[str, PathLike]]] = ()) -> None:
        self._entries: List[Tuple[str, str]] = []  # (path, temporary)
        self._committed = False
        named: List[Tuple[str, str]] = []
        for item in inputs:
            label, path = item if isinstance(item, tuple) else ("", item)
            named.append((label, os.fspath(path)))
        input_ids = []
        for label, path in named:
            try:
                st = os.stat(path)
            except OSError:
                continue  # an input that does not exist is its reader's error
            input_ids.append((label, path, f"inode:{st.st_dev}:{st.st_ino}"))
        output_ids: List[Tuple[str, str]] = []
        paths = [os.fspath(p) for p in outputs]
        for path in paths:
            if os.path.isdir(path):
                raise OutputError(f"{path}: is a directory, not a file to write")
            identity = _identity(path)
            for label, given, other in input_ids:
                if other == identity:
                    what = f"{label} {given}" if label else given
                    raise OutputError(f"{path}: is the input {what}; an output may not "
                                      "overwrite an input")
            for given, other in output_ids:
                if other == identity:
                    raise OutputError(f"{path}: is also the output {given}; each output "
                                      "needs a file of its own")
            output_ids.append((path, identity))
        try:
            for path in paths:
                self._entries.append((path, _create_beside(path, ".tmp-")))
        except BaseException:
            self.discard()
            raise

    def temporary(self, path: PathLike) -> str:
        """The temporary file to write in place of the output `path` (it keeps
        path's extension, so a writer that goes by the name still works)."""
        wanted = os.fspath(path)
        for given, temporary in self._entries:
            if given == wanted:
                return temporary
        raise KeyError(f"{wanted}: not one of the outputs")

    def commit(self) -> None:
        """Renames every temporary file into place; on a failure puts back what was
        replaced, removes what was new, and raises OSError (no output written)."""
        # Each replaced file is first moved to a backup beside it, so a failed
        # rename later can put every earlier output back as it was.
        backups: List[Optional[str]] = []
        failure: Optional[Tuple[str, BaseException]] = None
        for path, temporary in self._entries:
            backup: Optional[str] = None
            try:
                if os.path.lexists(path):
                    if os.path.isdir(path):
                        raise OutputError(f"{path}: is a directory, not a file to write")
                    backup = _create_beside(path, ".old-")
                    os.replace(path, backup)
                try:
                    os.replace(temporary, path)
                except BaseException:
                    if backup is not None:
                        os.replace(backup, path)
                    raise
            except BaseException as e:
                failure = (path, e)
                break
            backups.append(backup)
        if failure is None:
            for done in backups:
                if done is not None:
                    _remove(done)
            self._committed = True
            return
        # Undo the outputs already in place, newest first, and drop the rest.
        placed = len(backups)
        for k in range(placed - 1, -1, -1):
            path, backup = self._entries[k][0], backups[k]
            if backup is not None:
                os.replace(backup, path)
            else:
                _remove(path)
        for _, temporary in self._entries[placed:]:
            _remove(temporary)
        self._committed = True  # nothing of ours is left to remove
        path, error = failure
        if isinstance(error, OSError) and not isinstance(error, OutputError):
            raise OSError(error.errno, f"{path}: cannot put the finished file in place: "
                                       f"{error.strerror or error} (no output was written)"
                          ) from error
        raise error

    def discard(self) -> None:
        """Removes every temporary file not committed."""
        if not self._committed:
            for _, temporary in self._entries:
                _remove(temporary)
            self._committed = True

    def __enter__(self) -> "OutputFiles":
        return self

    def __exit__(self, *exc: object) -> None:
        self.discard()


def write_outputs(writes: Sequence[Tuple[PathLike, Writer]],
                  inputs: Iterable[Union[PathLike, Tuple[str, PathLike]]] = ()) -> None:
    """[(path, write), ...]: calls write(temporary_path) for each output, then
    renames them all into place; a failure anywhere leaves every path as it was
    and no temporary file behind. OutputError (a ValueError) when an output is an
    input, another output or a directory; FileNotFoundError for a missing folder;
    OSError when a write or rename fails."""
    with OutputFiles([path for path, _ in writes], inputs) as files:
        for path, write in writes:
            write(files.temporary(path))
        files.commit()
