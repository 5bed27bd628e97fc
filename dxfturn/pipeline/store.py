"""The incremental store's files: each entry one file in a directory, written atomically,
read only when whole and of this dxfturn version.

A file is :data:`MAGIC`, the SHA-256 of its body and the body: the pickled (name, value).
A file that is damaged, of another version or not the entry asked for is ignored with a
warning (:attr:`CacheStats.warnings`) and rewritten, never trusted. What the entries hold
and how they are keyed is :mod:`dxfturn.pipeline.cache`'s; :func:`remembered` keeps any
value made from inputs that have a canonical form (:mod:`dxfturn.digest`).
"""
from __future__ import annotations

import hashlib
import os
import pickle
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from dxfturn import __version__
from dxfturn.collector import no_collection
from dxfturn.digest import digest

#: What a cache file starts with; a file of another version or format is not read.
MAGIC = f"dxfturn-cache 2 {__version__}\n".encode()


@dataclass
class CacheStats:
    """What an analysis through the store did.

    Attributes
    ----------
    total, analysed, reused : int
        Movements (or routes) in all; re-analysed; taken from the store.
    obstacles_only : int
        Of those re-analysed, those whose obstacles alone changed
        (:func:`dxfturn.pipeline.cache._recheck_obstacles`).
    unstored : int
        Movements analysed whose result is not stored (a gear margin beyond its window).
    warnings : list of str
        Store files ignored and why.
    """

    total: int = 0
    analysed: int = 0
    reused: int = 0
    unstored: int = 0
    warnings: list = field(default_factory=list)
    obstacles_only: int = 0

    def line(self, what: str = "movements") -> str:
        """The one line the terminal prints."""
        only = f" ({self.obstacles_only} for their obstacles only)" if self.obstacles_only else ""
        text = (f"re-analysed {self.analysed} of {self.total} {what}{only}; {self.reused} from the cache "
                "(inputs unchanged)")
        return text + (f"; {self.unstored} not cached (a gear margin beyond its window)" if self.unstored else "")

    def entry(self) -> dict:
        """The report's ``cache`` entry."""
        return {"movements": self.total, "analysed": self.analysed, "reused": self.reused,
                "not_stored": self.unstored, "warnings": list(self.warnings), "summary": self.line()}


def store_digest(*parts: Any, skip: tuple = (), memo: dict | None = None) -> str:
    """The SHA-256 of ``parts`` in their canonical form (:func:`dxfturn.digest.digest`),
    after this store's :data:`MAGIC` (its format and dxfturn's version)."""
    return digest(*parts, skip=skip, memo=memo, prefix=MAGIC)


class Store:
    """The entries in the directory ``path``; what is wrong with a file goes to ``stats``."""

    def __init__(self, path: str | Path, stats: CacheStats) -> None:
        self.path, self.stats = Path(path), stats

    def _file(self, name: str) -> Path:
        return self.path / f"{name}.pickle"

    def load(self, name: str) -> Any:
        """The object stored under ``name``, or None (a bad file ignored with a warning)."""
        p = self._file(name)
        if not p.is_file():
            return None
        try:
            blob = p.read_bytes()
            head, checksum, body = blob[:len(MAGIC)], blob[len(MAGIC):len(MAGIC) + 64], blob[len(MAGIC) + 64:]
            if head != MAGIC:
                raise ValueError("written by another dxfturn version or not a dxfturn cache file")
            if hashlib.sha256(body).hexdigest().encode() != checksum:
                raise ValueError("its checksum does not match (damaged)")
            stored_name, value = _unpickled(body)
            if stored_name != name:
                raise ValueError("it holds another entry")
        except Exception as exc:       # whatever is wrong with it, it is not trusted
            self.stats.warnings.append(f"cache file {p} ignored: {exc}; it is analysed again and rewritten")
            return None
        try:
            os.utime(p)       # used: a run that saves expected results keeps it (regress.store.prune)
        except OSError:
            pass
        return value

    def save(self, name: str, value: Any) -> None:
        """Store ``value`` under ``name`` (a failure to write is a warning, not an error).

        Atomic by a rename, but not :func:`dxfturn.io.files.replace_atomically`: an
        entry needs no durability (a lost one is analysed again, a damaged one is
        caught by its checksum), so it is not flushed to the disk, nor held back until
        a :class:`~dxfturn.io.files.FileSet`'s outputs are in place, and the folder is
        not searched for stale temporaries at each of a run's hundreds of entries.
        """
        try:
            body = pickle.dumps((name, value), protocol=pickle.HIGHEST_PROTOCOL)
            self.path.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=self.path, prefix=".tmp-")
            try:
                with os.fdopen(fd, "wb") as f:
                    f.write(MAGIC + hashlib.sha256(body).hexdigest().encode() + body)
                os.replace(tmp, self._file(name))
            finally:
                if os.path.exists(tmp):
                    os.unlink(tmp)
        except (OSError, pickle.PicklingError, TypeError, AttributeError) as exc:
            self.stats.warnings.append(f"cache entry not written to {self.path}: {exc}")


def remembered(path: str | Path, what: str, reads: tuple, make: Callable[[], Any]) -> tuple[Any, list[str]]:
    """``make()``, kept in the store at ``path`` under ``what`` and the digest of ``reads``
    (everything ``make`` reads: the caller's to give): loaded when kept, else made and
    kept. Returns the value and the store's warnings (a file ignored or not written;
    inputs with no canonical form, which make it without the store)."""
    stats = CacheStats()
    try:
        name = f"{what}-{store_digest(what, *reads)}"
    except ValueError as exc:
        return make(), [f"the cache is not used for the {what}: {exc}"]
    store = Store(path, stats)
    value = store.load(name)
    if value is None:
        value = make()
        store.save(name, value)
    return value, stats.warnings


def _unpickled(body: bytes) -> Any:
    # no collection while a file's objects are made: each would count towards a
    # collection of the whole heap (the run's drawing and network), which cost twice the
    # loading itself in a re-check of Krakow (0.5 against 0.2 CPU s, gc.callbacks)
    with no_collection():
        return pickle.loads(body)
