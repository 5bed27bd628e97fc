"""The input drawing under the preview: its lines, without dxfturn's own layers.

Which layers are dxfturn's is :func:`dxfturn.io.marks.is_ours`; ezdxf is loaded on use.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from dxfturn.io.marks import is_ours

if TYPE_CHECKING:
    from collections.abc import Iterable
    from ezdxf.entities import DXFGraphic
    from dxfturn.io.read.document import Drawing


def underlay(drawing: Drawing, tol: float, max_entities: int = 200_000) -> list:
    """The input drawing's lines as polylines in drawing coordinates (dxfturn's own
    layers left out), curves flattened to ``tol`` drawing units, block references
    exploded; at most ``max_entities`` of them."""
    from ezdxf import path as ezpath

    doc = drawing.doc
    ours = {layer.dxf.name.upper() for layer in doc.layers if is_ours(layer)}
    out = []

    def add(entities: Iterable[DXFGraphic], depth: int) -> None:
        for e in entities:
            if len(out) > max_entities:
                return
            if e.dxf.get("layer", "0").upper() in ours:
                continue
            t = e.dxftype()
            if t == "INSERT":
                if depth < 4:
                    try:
                        add(e.virtual_entities(), depth + 1)
                    except Exception:  # noqa: BLE001 - a broken block only loses its preview
                        pass
                continue
            if t not in ("LINE", "LWPOLYLINE", "POLYLINE", "ARC", "CIRCLE", "ELLIPSE", "SPLINE", "SOLID", "TRACE",
                         "3DFACE"):
                continue
            try:
                p = ezpath.make_path(e)
                for sub in p.sub_paths():
                    pts = np.array([(v.x, v.y) for v in sub.flattening(tol, segments=4)])
                    if len(pts) >= 2 and np.isfinite(pts).all():
                        out.append(pts)
            except Exception:  # noqa: BLE001 - what cannot be drawn is left out of the preview only
                pass

    add(doc.modelspace(), 0)
    return out
