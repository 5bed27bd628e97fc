"""The aircraft's plan outline cut into the parts whose obstacle clearance is reported."""
from __future__ import annotations

import functools
from collections.abc import Hashable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import shapely

from dxfturn.rules.aircraft.heights import part_band
from dxfturn.rules.aircraft.strips import wing_strips

if TYPE_CHECKING:
    from dxfturn.model import HeightBand
    from dxfturn.rules.aircraft import Aircraft


#: Outer fraction of the wing semi-span that is "wingtip".
WINGTIP_FRACTION = 0.2
#: Outer fraction of the stabiliser semi-span that is "horizontal stabiliser".
STABILISER_FRACTION = 0.5


# --------------------------------------------------------------------------- obstacles


@dataclass
class Part:
    """A region of the plan outline, in the body frame.

    Attributes
    ----------
    name, side : str
    pieces : list of (k, 2) arrays
        Simple polygons (exterior rings, not closed) that make up the part.
    triangles : (m, 3, 2) array
        The part cut into triangles (for the swept-hull lower bound).
    centre : (2,) array
        Centre of the part's bounding circle.
    radius : float
        Its radius.
    r_max : float
        Largest distance of a vertex from U.
    band : HeightBand, optional
        The heights the part occupies (:mod:`dxfturn.rules.aircraft.heights`); None:
        unknown, from the ground up without limit (every object is at its height).
    """

    name: str
    side: str
    pieces: list
    triangles: np.ndarray
    centre: np.ndarray
    radius: float
    r_max: float
    band: HeightBand | None = None

    @property
    def label(self) -> str:
        return f"{self.name} {self.side}".strip()


def aircraft_parts(aircraft: Aircraft, wingtip_fraction: float = WINGTIP_FRACTION,
                   stabiliser_fraction: float = STABILISER_FRACTION, heights: bool = False) -> list[Part]:
    """Cut the aircraft's plan outline into the parts whose clearance is reported.

    Parameters
    ----------
    aircraft : Aircraft
        Needs ``outline`` (n, 2), ``wingtip`` (x, y left) and, optionally,
        ``stabiliser_tip`` (x, y left).
    wingtip_fraction, stabiliser_fraction : float
        Outer fraction of the wing / stabiliser semi-span assigned to the tip part.
    heights : bool
        Give each part its height band (:func:`dxfturn.rules.aircraft.heights.part_band`),
        and cut the wing into strips across its span, each with its own band
        (:func:`dxfturn.rules.aircraft.strips.wing_strips`).

    Returns
    -------
    list of Part
        Wingtip left/right, horizontal stabiliser left/right (when the stabiliser tip is
        known and lies aft of the wingtip), wing left/right (outboard of the fuselage
        side, the outline's smallest non-zero half-width, and ahead of the tail),
        fuselage (everything else: fuselage, nose, tail, stabiliser roots).

    Notes
    -----
    Cut once per aircraft and options, and remembered (every movement's check asks for
    them; an :class:`~dxfturn.rules.aircraft.Aircraft` is frozen and compared by
    identity). The parts are shared: read them, do not change them.
    """
    cut = _cut if isinstance(aircraft, Hashable) else _cut.__wrapped__     # (a test's stand-in)
    return list(cut(aircraft, wingtip_fraction, stabiliser_fraction, heights))


@functools.lru_cache(maxsize=16)
def _cut(aircraft: Aircraft, wingtip_fraction: float, stabiliser_fraction: float, heights: bool) -> tuple[Part, ...]:
    """:func:`aircraft_parts`, remembered."""
    outline = np.asarray(aircraft.outline, float)
    poly = shapely.Polygon(outline)
    if not poly.is_valid:
        poly = shapely.make_valid(poly)
        poly = max(shapely.get_parts(poly), key=lambda g: g.area if g.geom_type == "Polygon" else 0)
    minx, miny, maxx, maxy = poly.bounds
    big = 10.0 * max(maxx - minx, maxy - miny, 1.0)
    regions = []
    wx, wy = (float(v) for v in aircraft.wingtip)
    wy = abs(wy)
    cut = wy * (1.0 - wingtip_fraction)
    regions.append(("wingtip", "left", shapely.box(minx - big, cut, maxx + big, maxy + big)))
    regions.append(("wingtip", "right", shapely.box(minx - big, miny - big, maxx + big, -cut)))
    st = aircraft.stabiliser_tip
    if st is not None:
        sx, sy = float(st[0]), abs(float(st[1]))
        if sx < wx and sy < cut:
            xs = 0.5 * (sx + wx)     # between the wing and the tail: no wing behind it
            c2 = sy * (1.0 - stabiliser_fraction)
            regions.append(("horizontal stabiliser", "left", shapely.box(minx - big, c2, xs, maxy + big)))
            regions.append(("horizontal stabiliser", "right", shapely.box(minx - big, miny - big, xs, -c2)))
    # the rest of the wing (outboard of the fuselage side, ahead of the tail) is a part
    # of its own: a wing root passing an obstacle is not "the fuselage"
    ys = np.abs(outline[:, 1])
    ys = ys[ys > 1e-9]
    body = float(ys.min()) if len(ys) else 0.0
    xs_tail = regions[2][2].bounds[2] if len(regions) > 2 else minx - big
    if 0.0 < body < cut:
        regions.append(("wing", "left", shapely.box(xs_tail, body, maxx + big, cut)))
        regions.append(("wing", "right", shapely.box(xs_tail, -cut, maxx + big, -body)))
    parts = []
    used = []
    for name, side, box in regions:
        used.append(box)
        for piece, band in _banded(aircraft, name, side, box, heights):
            parts.append(_make_part(name, side, shapely.intersection(poly, piece), band))
    rest = shapely.difference(poly, shapely.union_all(used))
    parts.append(_make_part("fuselage", "", rest, part_band(aircraft, "fuselage") if heights else None))
    return tuple(p for p in parts if p is not None)


def _banded(aircraft: Aircraft, name: str, side: str, box: shapely.Polygon,
            heights: bool) -> list[tuple[shapely.Polygon, HeightBand | None]]:
    """A part's region with its band; the wing's cut across its span into strips."""
    if not heights:
        return [(box, None)]
    whole = part_band(aircraft, name, side)
    if name != "wing":
        return [(box, whole)]
    minx, miny, maxx, maxy = box.bounds
    y0, y1 = (miny, maxy) if side == "left" else (-maxy, -miny)
    out = []
    for ya, yb, band in wing_strips(aircraft, y0, y1, whole):
        lo, hi = (ya, yb) if side == "left" else (-yb, -ya)
        out.append((shapely.box(minx, lo, maxx, hi), band))
    return out


def _make_part(name: str, side: str, geom: shapely.Geometry, band: HeightBand | None = None) -> Part | None:
    polys = [p for p in shapely.get_parts(geom) if p.geom_type == "Polygon" and p.area > 1e-9]
    polys = [q for p in polys for q in shapely.get_parts(shapely.make_valid(shapely.Polygon(p.exterior)))
             if q.geom_type == "Polygon"]
    if not polys:
        return None
    pieces = [np.asarray(p.exterior.coords)[:-1] for p in polys]
    tris = []
    for p in polys:
        for t in shapely.get_parts(shapely.constrained_delaunay_triangles(p)):
            tris.append(np.asarray(t.exterior.coords)[:3])
    xy = np.concatenate(pieces)
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    centre = 0.5 * (lo + hi)
    return Part(name, side, pieces, np.asarray(tris), centre, float(np.max(np.hypot(*(xy - centre).T))),
                float(np.max(np.hypot(xy[:, 0], xy[:, 1]))), band)

