"""Safe file writing: every file dxfturn writes goes through :func:`replace_atomically`.

The new content goes to an unpredictable temporary file created exclusively
(``O_EXCL``, by :func:`tempfile.mkstemp`) in the target's own folder, is flushed to disk
(``fsync``), gets the mode the target had (or a new file's mode under the umask), and
then replaces the target in one rename: a reader sees the old file or the new one,
never half of one, and a planted link or a device node is never written through.
"""
from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path

from .errors import DxfturnError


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


def replace_atomically(path, write) -> None:
    """Write ``path`` through ``write(tmp_path)`` and an atomic rename.

    Raises
    ------
    DxfturnError
        When the folder cannot be written or ``path`` is not a regular file.
    """
    path = Path(path)
    check_target(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}-", suffix=".dxfturn.tmp", dir=path.parent)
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
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise DxfturnError(f"cannot write {path}: {exc.strerror or exc}") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
