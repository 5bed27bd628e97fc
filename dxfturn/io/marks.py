"""Which layers and entities of a drawing are dxfturn's: the one test, :func:`is_ours`.

Contract
--------
dxfturn marks everything it writes with XDATA of the application :data:`APP`
(``DXFTURN``, one group ``1070`` holding the marker's format version) and gives each
layer it creates a description starting with :data:`MARK` (``dxfturn:``; R12 drawings
have no layer descriptions, so there the XDATA alone marks them).

A layer or entity is dxfturn's when it carries that XDATA, or, for a layer, when its
description starts with :data:`MARK`: versions of dxfturn before the XDATA marker
described their layers but did not mark them (the README's note on re-runs), and
such a *legacy* layer (:func:`is_legacy`) is dxfturn's as a whole, every entity on it
included. What a designer draws on a marked layer carries no XDATA and is not ours.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from ezdxf.lldxf.const import DXFValueError

if TYPE_CHECKING:
    from ezdxf.entities import DXFEntity, Layer

#: Application name of the XDATA that marks what dxfturn wrote.
APP = "DXFTURN"
#: Every layer dxfturn creates has a description starting with this.
MARK = "dxfturn:"
#: The marker's XDATA: its format version.
XDATA = [(1070, 1)]


def has_marker(obj: DXFEntity) -> bool:
    """True when a layer or entity carries dxfturn's XDATA."""
    try:
        return obj.has_xdata(APP)
    except (AttributeError, DXFValueError):
        return False


def _described(layer: Layer) -> bool:
    """True for a layer whose description says dxfturn made it."""
    try:
        return (layer.description or "").startswith(MARK)
    except (AttributeError, DXFValueError, TypeError):
        # an entity has no description; an unreadable one is not ours
        return False


def is_ours(obj: DXFEntity) -> bool:
    """True for a layer or entity that dxfturn wrote.

    Parameters
    ----------
    obj : ezdxf layer or entity
        Anything else (no XDATA, no description) is not ours.

    Returns
    -------
    bool
        It carries XDATA of :data:`APP`, or it is a layer described ``dxfturn: ...``
        (the layers of versions before the XDATA marker, :func:`is_legacy`).
    """
    return has_marker(obj) or _described(obj)


def is_legacy(layer: Layer) -> bool:
    """True for a layer made by a dxfturn before the XDATA marker: described, not marked."""
    return _described(layer) and not has_marker(layer)


def mark(obj: DXFEntity) -> None:
    """Mark a layer or entity as dxfturn's (the drawing must know :data:`APP`)."""
    obj.set_xdata(APP, XDATA)
