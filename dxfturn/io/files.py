"""Safe file writing: every file dxfturn writes goes through :func:`replace_atomically`.

The new content goes to an unpredictable temporary file created exclusively
(``O_EXCL``, by :func:`tempfile.mkstemp`) in the target's own folder, is flushed to disk
(``fsync``), gets the mode the target had (or a new file's mode under the umask), and
then replaces the target in one rename: a reader sees the old file or the new one,
never half of one, and a planted link or a device node is never written through.
"""
from __future__ import annotations

import contextvars
import json
import os
import re
import stat
import tempfile
import time
from pathlib import Path
from typing import TYPE_CHECKING

from dxfturn.errors import DxfturnError

if TYPE_CHECKING:
    from collections.abc import Callable
    from types import TracebackType


def check_target(path: Path) -> None:
    """Refuse to replace anything but a regular file (a device node, a folder, a FIFO)."""
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return
    except OSError as exc:
        raise DxfturnError(f"cannot write {path}: {exc.strerror or exc}") from None
    if not stat.S_ISREG(st.st_mode) and not stat.S_ISLNK(st.st_mode):
        raise DxfturnError(f"{path} is not a regular file (a device, folder or pipe): dxfturn writes only "
                           "regular files; give another output name")


#: Temporary files are named ``.STEM-PID-RANDOM.dxfturn.tmp`` in the target's folder.
TEMP_SUFFIX = ".dxfturn.tmp"
_TEMP = re.compile(r"^\..*-(\d+)-[^-]+" + re.escape(TEMP_SUFFIX) + "$")
#: A temporary file of a dead process older than this (seconds) is an interrupted run's.
STALE_AFTER = 60.0

_active: contextvars.ContextVar = contextvars.ContextVar("dxfturn_file_set", default=None)


class FileSet:
    """Write several files as one set: all of them or none.

    Inside ``with FileSet():`` every :func:`replace_atomically` only stages its file
    (written, flushed and given its mode, under a temporary name beside the target);
    leaving the block without an error renames them all into place, and an error
    removes every staged file, so that a failing report or preview never leaves a new
    drawing beside an old report. The renames come last and one after the other: a
    crash between two of them (a power cut) can still leave a mixed set, but no write
    or rendering failure can.
    """

    def __init__(self) -> None:
        self.staged = []
        self._token = None

    def __enter__(self) -> FileSet:
        self._token = _active.set(self)
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> bool:
        _active.reset(self._token)
        if kind is None:
            self.commit()
        else:
            self.discard()
        return False

    def stage(self, path: Path, write: Callable[[str], object]) -> None:
        self.staged.append((_staged(path, write), path))

    def commit(self) -> None:
        try:
            for tmp, path in self.staged:
                os.replace(tmp, path)
        except OSError as exc:
            self.discard()
            raise DxfturnError(f"cannot write {path}: {exc.strerror or exc}") from None
        self.staged = []

    def discard(self) -> None:
        for tmp, _ in self.staged:
            Path(tmp).unlink(missing_ok=True)
        self.staged = []


def replace_atomically(path: str | Path, write: Callable[[str], object]) -> None:
    """Write ``path`` through ``write(tmp_path)`` and an atomic rename (inside a
    :class:`FileSet`, at the end of the set).

    Raises
    ------
    DxfturnError
        When the folder cannot be written or ``path`` is not a regular file.
    """
    path = Path(path)
    files = _active.get()
    if files is not None:
        files.stage(path, write)
        return
    tmp = _staged(path, write)
    try:
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise DxfturnError(f"cannot write {path}: {exc.strerror or exc}") from None


def remove_stale_temporaries(folder: Path) -> int:
    """Remove the temporary files interrupted dxfturn runs left in ``folder`` (a process
    killed before its rename); returns how many. Only files named as dxfturn names them,
    of processes no longer running, older than :data:`STALE_AFTER`, are touched."""
    removed = 0
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return 0
    now = time.time()
    for e in entries:
        m = _TEMP.match(e.name)
        if not m or not e.is_file(follow_symlinks=False):
            continue
        pid = int(m.group(1))
        try:
            if now - e.stat(follow_symlinks=False).st_mtime < STALE_AFTER or _alive(pid):
                continue
            os.unlink(e.path)
            removed += 1
        except OSError:
            continue
    return removed


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True        # exists, owned by someone else
    return True


def _staged(path: Path, write: Callable[[str], object]) -> str:
    """``path``'s new content under a temporary name beside it, flushed, with its mode."""
    check_target(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        remove_stale_temporaries(path.parent)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}-{os.getpid()}-", suffix=TEMP_SUFFIX, dir=path.parent)
    except OSError as exc:
        raise DxfturnError(f"cannot write {path}: {exc.strerror or exc}") from None
    os.close(fd)
    try:
        write(tmp)
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        # mkstemp makes the file private (0600): give it the mode the target had, or the
        # one a new file gets under the user's umask
        if path.exists():
            mode = path.stat().st_mode & 0o777
        else:
            umask = os.umask(0)
            os.umask(umask)
            mode = 0o666 & ~umask
        os.chmod(tmp, mode)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise DxfturnError(f"cannot write {path}: {exc.strerror or exc}") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return tmp


def write_report(report: dict, path: Path) -> None:
    """Write a JSON report, indented, atomically (:func:`replace_atomically`).

    ``allow_nan=False``: a NaN or infinity in a report is a bug upstream, and JSON
    readers would take it differently; it fails here instead of being written.
    """
    text = json.dumps(report, indent=2, allow_nan=False) + "\n"
    try:
        replace_atomically(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))
    except DxfturnError as exc:
        raise DxfturnError(f"cannot write the report: {exc}") from None
