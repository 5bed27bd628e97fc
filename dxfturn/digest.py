"""The canonical form of typed data, hashed: equal data, equal digest.

Floats by their bits, arrays by their dtype, shape and bytes, shapely geometry by its
WKB, containers in order (sets and dicts sorted by their members' digests),
dataclasses and plain objects field by field. An object known only by its address
cannot be hashed (``ValueError``): it would never be the same twice. Two users: the
incremental store's keys (:mod:`dxfturn.pipeline.cache`) and the aircraft whose
analyses are one (:func:`dxfturn.rules.aircraft.twins.analysis_key`).
"""
from __future__ import annotations

import functools
import hashlib
import struct
from dataclasses import fields, is_dataclass
from pathlib import Path
from typing import Any

import numpy as np
import shapely


def feed(h: Any, x: Any, skip: tuple = (), depth: int = 0, memo: dict | None = None) -> None:
    """Feed ``x`` to the hash ``h`` in a canonical form (``skip``: dataclass fields left out).

    ``memo`` (id -> (object, digest)) hashes an object met again (a guideline shared by a
    route and its movement, the run's aircraft) once: its digest stands for it.
    """
    # the leaves first: most of what is fed is numbers, which no memo holds; the exact
    # types are looked up at once, their subclasses (an IntEnum) take the same form below
    kind = type(x)
    if kind is float:
        h.update(b"f" + _pack(x))
        return
    if kind in _PLAIN or x is None or isinstance(x, (bool, int, str, bytes)):
        h.update(repr((kind.__name__, x)).encode())
        return
    if isinstance(x, float):
        h.update(b"f" + _pack(x))
        return
    if depth > 40:
        raise ValueError("structure too deep to hash")
    names = _field_names(kind)
    if memo is not None and not skip and names is not None:
        got = memo.get(id(x))
        if got is None and id(x) not in memo:
            memo[id(x)] = None          # x itself is hashed below, its parts through the memo
            sub = hashlib.sha256()
            feed(sub, x, (), depth, memo)
            got = memo[id(x)] = (x, sub.digest())
        if got is not None:
            h.update(b"m" + got[1])
            return
    if isinstance(x, np.ndarray):
        h.update(f"nd{x.dtype.str}{x.shape}".encode())
        h.update(np.ascontiguousarray(x).tobytes())
    elif isinstance(x, np.generic):
        feed(h, x.item(), (), depth + 1, memo)
    elif isinstance(x, shapely.Geometry):
        h.update(b"g" + shapely.to_wkb(x, output_dimension=3, include_srid=False))
    elif isinstance(x, (list, tuple)):
        h.update(f"[{kind.__name__}{len(x)}".encode())
        for v in x:
            if type(v) is float:        # inline: a guideline's points are tuples of floats
                h.update(b"f" + _pack(v))
            else:
                feed(h, v, (), depth + 1, memo)
    elif isinstance(x, (set, frozenset)):
        h.update(f"{{{len(x)}".encode())
        for d in sorted(_order(v) for v in x):
            h.update(d.encode())
    elif isinstance(x, dict):
        h.update(f"{{d{len(x)}".encode())
        # most dicts fed are small (one or two entries): one entry needs no order
        for k, v in (x.items() if len(x) < 2 else sorted(x.items(), key=lambda kv: _order(kv[0]))):
            feed(h, k, (), depth + 1, memo)
            feed(h, v, (), depth + 1, memo)
    elif names is not None:
        h.update(f"<{kind.__qualname__}".encode())
        for name in names:
            if name not in skip:
                h.update(name.encode())
                feed(h, getattr(x, name), (), depth + 1, memo)
    elif isinstance(x, Path):
        feed(h, str(x), (), depth + 1)
    elif hasattr(x, "__dict__"):
        h.update(f"<{kind.__qualname__}".encode())
        # a cached property's value is a function of the rest, kept once first read: left
        # out, so that reading it does not change the object's digest
        for k in sorted(k for k in vars(x) if not isinstance(getattr(kind, k, None), functools.cached_property)):
            h.update(k.encode())
            feed(h, vars(x)[k], (), depth + 1, memo)
    else:
        text = repr(x)
        if " at 0x" in text:      # an object known only by its address: never the same twice
            raise ValueError(f"cannot hash {kind.__name__}")
        h.update(f"r{kind.__qualname__}:{text}".encode())


_pack = struct.Struct("<d").pack
#: The leaf types fed by their repr, looked up exactly before the isinstance tests.
_PLAIN = frozenset({bool, int, str, bytes, type(None)})


def _order(x: Any) -> str:
    """The digest that orders ``x`` among a set's members or a dict's keys."""
    return _text_digest(x) if type(x) is str else digest(x)


@functools.lru_cache(maxsize=4096)
def _text_digest(text: str) -> str:
    # a dict's keys are mostly the same few names (fields, edge ids): each digested once
    return digest(text)


@functools.lru_cache(maxsize=None)
def _field_names(kind: type) -> tuple[str, ...] | None:
    """A dataclass type's field names in order (None for any other type)."""
    if not is_dataclass(kind):
        return None
    return tuple(f.name for f in fields(kind))


def digest(*parts: Any, skip: tuple = (), memo: dict | None = None, prefix: bytes = b"") -> str:
    """The SHA-256 (hex) of ``parts`` in their canonical form, after ``prefix``
    (``skip``: dataclass fields of each part left out; ``memo``: see :func:`feed`)."""
    h = hashlib.sha256(prefix)
    for p in parts:
        feed(h, p, skip, 0, memo)
    return h.hexdigest()
