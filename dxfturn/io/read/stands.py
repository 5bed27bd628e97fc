"""Stand positions: the POINTs and INSERTs on the stands layers, in local metres.

A stand is read as its parking position: a POINT's location or an INSERT's insertion
point (its block content is not read). Its name is the first ``name=...`` (or
``stand=...``) string of the entity's XDATA, else an INSERT's ``NAME``/``STAND``/``ID``
attribute, else its handle; a ``heading=...`` or ``heading_true=...`` string gives its
parked heading. Other entities on a stands layer (the heading ticks, labels) are not
positions: they are counted, never refused, since no check depends on them.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from dxfturn.io.read.accounting import Refused
from dxfturn.io.read.document import Drawing, layer_of
from dxfturn.model import Stand

if TYPE_CHECKING:
    from collections.abc import Iterable

_NAME_KEYS = ("name", "stand", "id")
_HEADING_KEYS = ("heading_true", "heading")


def read_stands(drawing: Drawing, layers: Iterable[str]) -> tuple[list[Stand], dict]:
    """The stand positions on ``layers`` (matched without regard to case).

    Returns
    -------
    stands : list of Stand
        In drawing order.
    counts : dict
        Entity type -> how many entities of it were on the layers (what was read:
        POINT and INSERT are positions, the rest is not).
    """
    wanted = {str(n).lower() for n in layers}
    stands, counts = [], {}
    if not wanted:
        return stands, counts
    for e in drawing.doc.modelspace():
        if layer_of(e).lower() not in wanted:
            continue
        kind = e.dxftype()
        counts[kind] = counts.get(kind, 0) + 1
        if kind not in ("POINT", "INSERT"):
            continue
        at = e.dxf.location if kind == "POINT" else e.dxf.insert
        try:
            local = drawing.to_local(np.array([[float(at[0]), float(at[1])]]))[0]
        except Refused:     # a position off the Earth is no stand: counted, not used
            counts[f"{kind} (refused)"] = counts.get(f"{kind} (refused)", 0) + 1
            continue
        handle = str(e.dxf.get("handle", "?"))
        tags = _xdata_strings(e)
        name = _first(tags, _NAME_KEYS) or _attribute(e) or handle
        heading = _number(_first(tags, _HEADING_KEYS))
        stands.append(Stand(name, float(local[0]), float(local[1]), handle, layer_of(e), kind, heading))
    return stands, counts


def _xdata_strings(entity: object) -> dict:
    """``key=value`` strings of every XDATA application of the entity, keys lower case."""
    out = {}
    xdata = getattr(entity, "xdata", None)
    if xdata is None:
        return out
    for app in list(xdata.data):
        for tag in xdata.get(app):
            if tag.code == 1000 and "=" in str(tag.value):
                key, _, value = str(tag.value).partition("=")
                out.setdefault(key.strip().lower(), value.strip())
    return out


def _first(tags: dict, keys: tuple) -> str | None:
    return next((tags[k] for k in keys if tags.get(k)), None)


def _attribute(insert: object) -> str | None:
    """A name from an INSERT's attributes, if it has one."""
    for att in getattr(insert, "attribs", ()):
        if str(att.dxf.tag).upper() in ("NAME", "STAND", "ID") and str(att.dxf.text).strip():
            return str(att.dxf.text).strip()
    return None


def _number(text: str | None) -> float | None:
    try:
        v = float(text) if text is not None else None
    except ValueError:
        return None
    return v if v is not None and math.isfinite(v) else None
