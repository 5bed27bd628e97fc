"""The area a rigid polygon sweeps through a sequence of poses, from its edges' ribbons.

A swept envelope used to be the union of the outline at dense poses (0.5 m apart, 2
degrees of heading): hundreds of overlapping polygons per curve. The area a moving
polygon sweeps is the polygon where it starts and the area its edges sweep (a point
the polygon reaches later is crossed by its boundary on the way). Between two poses
close enough that every vertex moves along its chord (to ``tolerance``,
:func:`chord_poses`), an edge sweeps the quadrilateral of its two positions; the
quadrilaterals of one edge over consecutive steps that turn the same way tile a
ribbon (:func:`edge_ribbons`), one polygon for a whole curve. So a route's envelope is
a few dozen polygons per edge instead of a polygon per half metre.

Metres and local coordinates; nothing here knows of the motion or the aircraft.
"""
from __future__ import annotations

import math

import numpy as np
import shapely

#: How far (metres) a vertex's path may leave the chord between two poses kept.
SWEEP_TOLERANCE = 0.01
#: Poses looked ahead at most when choosing the next kept pose (a vertex's path is not
#: followed further without a pose kept).
WINDOW = 256
#: Poses looked ahead first; the look doubles until a span exceeds the tolerance (on
#: Krakow's movements a kept pose is 4 poses from the last on average).
LOOK = 8


def chord_poses(rings: np.ndarray, tolerance: float = SWEEP_TOLERANCE) -> np.ndarray:
    """Indices of the poses to keep from ``rings`` (n, k, 2), the first and last among
    them: between two kept poses every vertex's path, sampled by the rings, stays within
    ``tolerance`` of its chord.

    A path of length l whose direction turns by theta in all stays within
    l sin(theta) / 2 of its chord (every direction is within theta of the chord's);
    the samples' polyline gives l and theta, and each kept pose is the furthest one
    this bound allows from the one before.
    """
    n, k = rings.shape[:2]
    if n <= 2:
        return np.arange(n)
    d = np.diff(rings, axis=0)                                    # (n-1, k, 2)
    seg = np.hypot(d[..., 0], d[..., 1])
    ang = np.arctan2(d[..., 1], d[..., 0])
    turn = np.abs((np.diff(ang, axis=0) + math.pi) % (2.0 * math.pi) - math.pi)     # at rings 1 .. n-2
    turn = np.where((seg[1:] == 0.0) | (seg[:-1] == 0.0), 0.0, turn)   # a vertex at rest turns nothing
    length = np.concatenate([np.zeros((1, k)), np.cumsum(seg, axis=0)])
    turned = np.concatenate([np.zeros((2, k)), np.cumsum(turn, axis=0)])
    keep, i = [0], 0
    while i < n - 1:
        hi = min(n, i + WINDOW)
        # the first span i .. j (j = i+1 .. hi-1) over the tolerance ends the step at
        # j - 1, else the window does at hi - 1; the spans are bounded a few at a time
        # (most steps end within a few poses) in the same arithmetic as all at once
        lo, ahead, step = i + 1, LOOK, hi - i - 1
        while lo < hi:
            top = min(hi, lo + ahead)
            # span i .. j: its length, and its turning at rings i+1 .. j-1
            bound = (length[lo:top] - length[i]) * np.sin(np.minimum(turned[lo:top] - turned[i + 1], math.pi / 2)) / 2
            over = np.flatnonzero(bound.max(axis=1) > tolerance)
            if len(over):
                step = lo + int(over[0]) - i - 1
                break
            lo, ahead = top, 2 * ahead
        i += max(1, step)
        keep.append(i)
    return np.asarray(keep)


def _cross(p: np.ndarray, q: np.ndarray, r: np.ndarray) -> np.ndarray:
    """(q - p) x (r - p), elementwise over the leading axes."""
    return (q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0])


def _crossing(p1: np.ndarray, p2: np.ndarray, q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Segments p1 p2 and q1 q2 cross (properly), elementwise."""
    return ((_cross(p1, p2, q1) * _cross(p1, p2, q2) < 0.0)
            & (_cross(q1, q2, p1) * _cross(q1, q2, p2) < 0.0))


def edge_ribbons(rings: np.ndarray) -> list[shapely.Geometry]:
    """Polygons whose union is the area the edges of ``rings`` (m, k, 2: a polygon at
    successive poses) sweep, each vertex moving along its chord from pose to pose.

    Over one step an edge sweeps the quadrilateral of its two positions. Over a run of
    steps whose quadrilaterals are simple and turn the same way, those tile the polygon
    bounded by the paths of the edge's two ends (its ribbon): their winding numbers add
    up to the ribbon's, which a simple ring keeps at 0 or 1, so none overlaps another.
    A ribbon that is not simple (a run that comes back over itself) gives its
    quadrilaterals instead, and a quadrilateral that crosses itself (the edge turning
    about a point of its own) is made valid on its own: two triangles.
    """
    m, k = rings.shape[:2]
    if m < 2:
        return []
    a, b = rings, np.roll(rings, -1, axis=1)                  # edge e runs from a[:, e] to b[:, e]
    a0, b0, a1, b1 = a[:-1], b[:-1], a[1:], b[1:]
    area = _cross(a0, b0, b1) + _cross(a0, b1, a1)            # twice the signed area of a0 b0 b1 a1
    bow = _crossing(a0, b0, b1, a1) | _crossing(b0, b1, a1, a0)
    sign = np.where(bow | (area == 0.0), 0, np.sign(area)).astype(int)      # 0: on its own
    runs, lone = [], []
    for e in range(k):
        s = sign[:, e]
        cuts = np.flatnonzero(np.diff(s)) + 1
        for lo, hi in zip(np.concatenate([[0], cuts]), np.concatenate([cuts, [m - 1]])):
            if s[lo] == 0 or hi - lo == 1:
                lone += [(j, e) for j in range(lo, hi)]
            else:
                runs.append((int(lo), int(hi), e))
    ribbons = [shapely.Polygon(np.concatenate([a[lo:hi + 1, e], b[lo:hi + 1, e][::-1]])) for lo, hi, e in runs]
    ok = shapely.is_valid(ribbons) if ribbons else np.zeros(0, bool)
    for (lo, hi, e), good in zip(runs, ok):
        if not good:
            lone += [(j, e) for j in range(lo, hi)]
    out = [r for r, good in zip(ribbons, ok) if good]
    if lone:
        j, e = np.asarray(lone).T
        quads = np.stack([a0[j, e], b0[j, e], b1[j, e], a1[j, e]], axis=1)
        out += list(shapely.make_valid(shapely.polygons(quads)))
    return out


def swept_area(rings: np.ndarray, tolerance: float = SWEEP_TOLERANCE) -> shapely.Geometry:
    """The area the polygon ``rings`` (n, k, 2, a rigid outline at successive poses in
    order, dense enough that its vertices' paths are known) sweeps, as one union.

    Within ``tolerance`` of the area swept by the motion the rings sample: the kept
    poses' chords leave no vertex's path by more (:func:`chord_poses`), and an edge
    between its ends is a rigid combination of them. Pieces thinner than a hundredth
    of ``tolerance`` (the two triangles of an edge that barely turns) are left out, as
    are holes smaller than ``tolerance`` squared: slivers that only upset the union.
    """
    rings = np.asarray(rings, float)
    if not len(rings):
        return shapely.Polygon()
    kept = rings[chord_poses(rings, tolerance)]
    parts = shapely.get_parts(np.concatenate([shapely.polygons(kept[[0, -1]]),
                                              np.asarray(edge_ribbons(kept), object)]))
    parts = parts[shapely.get_type_id(parts) == 3]
    # thickness ~ 2 area / perimeter
    parts = parts[2.0 * shapely.area(parts) > 0.01 * tolerance * shapely.length(parts)]
    chunks = [shapely.union_all(parts[i:i + 200]) for i in range(0, len(parts), 200)]
    return without_slivers(shapely.union_all(chunks), tolerance * tolerance)


def without_slivers(area: shapely.Geometry, smallest: float) -> shapely.Geometry:
    """``area`` without its holes smaller than ``smallest`` (square metres)."""
    polys = [g for g in getattr(area, "geoms", [area]) if isinstance(g, shapely.Polygon) and not g.is_empty]
    if not any(len(g.interiors) for g in polys):
        return area
    out = [shapely.Polygon(g.exterior, [r for r in g.interiors if shapely.Polygon(r).area >= smallest])
           for g in polys]
    return out[0] if len(out) == 1 else shapely.MultiPolygon(out)
