"""The taxiway width X beside a curve, for its fillets, and the plain taxiway band.

Contract: :func:`taxiway_width_for` gives X and where it came from (the option, the
drawing's pavement measured across the centerline, or the standard);
:func:`taxiway_band` is the pavement assumed when the drawing has none.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import shapely

from dxfturn.analysis.settings import Settings
from dxfturn.fillets import proof
from dxfturn.motion.sweep import Sweep
from dxfturn.rules import standards

if TYPE_CHECKING:
    from dxfturn.motion.sweep import CurveInfo


def taxiway_band(sw: Sweep, settings: Settings) -> shapely.Geometry:
    """The plain taxiway along a route when the drawing has no pavement: width X (the
    standard's, or ``--taxiway-width``), its straight ends run on by d + X."""
    width = settings.taxiway_width or float(standards.taxiway_width(settings.aircraft, settings.standard).value)
    g = sw.centerline
    run_on = sw.motion.d + width
    pts = g.point(g.drawing_stations(0.5))
    h0, h1 = g.heading(np.array([0.0, g.length]))
    pts = np.vstack([pts[0] - run_on * np.array([math.cos(h0), math.sin(h0)]), pts,
                     pts[-1] + run_on * np.array([math.cos(h1), math.sin(h1)])])
    return shapely.LineString(pts).buffer(width / 2.0, cap_style="flat", quad_segs=32)



#: Widths measured wider than this are an apron or a runway beside the curve, not the
#: taxiway: the standard's width is used instead.
MAX_MEASURED_WIDTH = 60.0


def taxiway_width_for(sw: Sweep, curve: CurveInfo, settings: Settings,
                      pavement: shapely.Geometry | None) -> tuple[float, str]:
    """Taxiway width X for a curve's fillets, and where it came from.

    ``--taxiway-width`` first; else the narrowest paved width across the centerline at
    10, 20 and 30 m before the curve and after it (on its straights); else the
    standard's width for the aircraft.
    """
    if settings.taxiway_width is not None:
        return settings.taxiway_width, "--taxiway-width"
    if pavement is not None:
        g = sw.centerline
        st = [curve.station_start - k for k in (10.0, 20.0, 30.0)] + [curve.station_end + k for k in (10.0, 20.0, 30.0)]
        st = np.array([x for x in st if 0.0 <= x <= g.length])
        widths = []
        if len(st):
            pts, phi = g.point(st), g.heading(st)
            near = proof.window(pavement, pts, 201.0)
            for p, h in zip(pts, phi):
                n = np.array([-math.sin(h), math.cos(h)])
                cut = shapely.LineString([p - 200.0 * n, p + 200.0 * n]).intersection(near)
                here = shapely.Point(p)
                for piece in getattr(cut, "geoms", [cut]):
                    if piece.length > 0 and piece.distance(here) < 1e-6:
                        widths.append(piece.length)
        if widths and min(widths) <= MAX_MEASURED_WIDTH:
            return round(min(widths), 3), "measured from the drawing's pavement beside the curve"
    sv = standards.taxiway_width(settings.aircraft, settings.standard)
    return float(sv.value), f"{sv.provenance.source}: {sv.provenance.row}"

