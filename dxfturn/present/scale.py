"""Lengths, areas, angles and coordinates of the core as the report writes them.

The core works in local metres; the report is in the drawing's units and coordinates
(:class:`Scale`). Lengths are rounded to 6 decimals, areas to 2, angles to 6
(:func:`deg`); :func:`quantities` converts a dict of fillet figures by the names of
its keys.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from dxfturn.units import DrawingLengths

if TYPE_CHECKING:
    from collections.abc import Sequence
    from dxfturn.io.read.document import Drawing


class Scale(DrawingLengths):
    """Conversion from the core's local metres to the drawing's units and coordinates.

    Without a drawing (the fillet calculator) coordinates stay as they are.
    """

    def __init__(self, drawing: Drawing | None = None, metres_per_unit: float = 1.0, units: str = "m") -> None:
        if drawing is not None:
            metres_per_unit, units = drawing.metres_per_unit, drawing.units
        super().__init__(metres_per_unit, units)
        self.drawing = drawing

    def xy(self, x: float, y: float) -> tuple[float, float]:
        if self.drawing is None:
            return round(float(x) * self.per_metre, 6), round(float(y) * self.per_metre, 6)
        p = self.drawing.to_drawing(np.array([[x, y]]))[0]
        return round(float(p[0]), 6), round(float(p[1]), 6)

    def coords(self, pts: np.ndarray | Sequence[Sequence[float]]) -> list[list[float]]:
        return [list(self.xy(x, y)) for x, y in np.asarray(pts, float).reshape(-1, 2)]


def deg(x: float | None) -> float | None:
    """An angle (or a plain figure) rounded to 6 decimals; None when missing or not finite."""
    return None if x is None or not math.isfinite(x) else round(float(x), 6)


def quantities(q: dict, scale: Scale) -> dict:
    """Fillet quantities in drawing units: *_deg stay degrees, *area* become areas."""
    out = {}
    for k, v in q.items():
        if isinstance(v, dict):
            out[k] = quantities(v, scale)
        elif isinstance(v, (list, tuple)):
            out[k] = [quantities(x, scale) if isinstance(x, dict) else x for x in v]
        elif isinstance(v, bool) or not isinstance(v, (int, float, np.floating)) or k.endswith("_deg") \
                or k in ("R_over_d", "factor", "scale"):
            out[k] = v if not isinstance(v, (float, np.floating)) else deg(v)
        elif "area" in k:
            out[k] = scale.area(v)
        else:
            out[k] = scale.length(v)
    return out
