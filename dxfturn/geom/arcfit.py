"""Arcs through points: a densely sampled curve as lines and circular arcs (bulges).

A drawn track is the path of one body point, known exactly at dense stations. Drawn
as chords it needs a vertex every few metres on a curve; drawn as arcs (a polyline's
bulges) a few vertices hold a whole turn. :func:`fit_arcs` fits them greedily: from
each vertex, the longest arc (or line, where the points are straight) through the next
samples whose every sample lies within the tolerance of it. The vertices are samples,
so the drawn path passes through the exact track at each of them.

Metres and local coordinates; nothing here knows about DXF. The bulge of a piece is
DXF's: tan(sweep / 4), positive counter-clockwise (:func:`dxfturn.geom.segments.bulge_arc`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

#: Largest |bulge| fitted: a half circle. A track never turns more in one arc that
#: stays within a chord tolerance of it, and the limit keeps the centre well defined.
MAX_BULGE = 1.0


@dataclass(frozen=True)
class ArcPath:
    """A path of lines and arcs: vertices and the bulge of each piece between them.

    Attributes
    ----------
    vertices : array (n, 2)
        Local metres; a closed ring repeats its first vertex last.
    bulges : array (n - 1,)
        The bulge of the piece from vertex ``i`` to ``i + 1`` (0: a line).
    """

    vertices: np.ndarray
    bulges: np.ndarray

    @property
    def closed(self) -> bool:
        """The path ends where it starts (a ring)."""
        return len(self.vertices) > 2 and bool(np.all(self.vertices[0] == self.vertices[-1]))

    def points(self, sagitta: float) -> np.ndarray:
        """The path as a polyline whose chords leave each arc by at most ``sagitta``
        metres (the vertices included)."""
        out = [self.vertices[:1]]
        for p0, p1, b in zip(self.vertices[:-1], self.vertices[1:], self.bulges):
            out.append(_arc_samples(p0, p1, float(b), sagitta)[1:])
        return np.vstack(out)


def _arc_samples(p0: np.ndarray, p1: np.ndarray, bulge: float, sagitta: float) -> np.ndarray:
    """Points along the piece from ``p0`` to ``p1`` of ``bulge``, both ends included."""
    if bulge == 0.0:
        return np.array([p0, p1])
    centre, radius, start, sweep = _circle(p0, p1, bulge)
    step = 2.0 * math.acos(max(0.0, 1.0 - sagitta / radius)) if sagitta < radius else math.pi / 2
    n = max(1, math.ceil(abs(sweep) / max(step, 1e-9)))
    ang = start + np.linspace(0.0, sweep, n + 1)
    pts = centre + radius * np.column_stack([np.cos(ang), np.sin(ang)])
    pts[0], pts[-1] = p0, p1
    return pts


def _circle(p0: np.ndarray, p1: np.ndarray, bulge: float) -> tuple[np.ndarray, float, float, float]:
    """Centre, radius, start angle and signed sweep of a bulge piece."""
    # in floats, not numpy scalars (this runs some hundred thousand times a drawing);
    # the same operations, in the same order, as on the arrays
    x0, y0, x1, y1 = float(p0[0]), float(p0[1]), float(p1[0]), float(p1[1])
    cx, cy = x1 - x0, y1 - y0
    c = math.hypot(cx, cy)
    sweep = 4.0 * math.atan(bulge)
    radius = c / (2.0 * abs(math.sin(sweep / 2.0)))
    k = math.copysign(1.0, bulge) * (radius * math.cos(sweep / 2.0))
    centre = np.array([(x0 + x1) / 2.0 + k * (-cy / c), (y0 + y1) / 2.0 + k * (cx / c)])
    return centre, radius, math.atan2(y0 - centre[1], x0 - centre[0]), sweep


def three_point_bulge(a: np.ndarray, m: np.ndarray, b: np.ndarray) -> float:
    """The bulge of the arc from ``a`` to ``b`` through ``m`` (0 when they are in line).

    The inscribed angle at ``m`` is pi - sweep / 2, so tan(sweep / 4) = cot(angle / 2),
    signed by the turn a -> m -> b (left: counter-clockwise, positive).
    """
    u0, u1, v0, v1 = a[0] - m[0], a[1] - m[1], b[0] - m[0], b[1] - m[1]
    cross = u0 * v1 - u1 * v0
    dot = u0 * v0 + u1 * v1
    angle = math.atan2(abs(cross), dot)          # the angle a-m-b, in [0, pi]
    if angle <= 0.0:
        return math.inf
    # cross(u, v) > 0: seen from m, b is left of a, so the path a -> m -> b turns right
    return -math.copysign(1.0, cross) / math.tan(angle / 2.0) if cross else 0.0


def _line_fits(pts: np.ndarray, tolerance: float) -> bool:
    """Every point within ``tolerance`` of the segment from the first to the last."""
    a, b = pts[0], pts[-1]
    d = b - a
    length2 = float(d @ d)
    if length2 == 0.0:
        return bool(np.all(np.hypot(*(pts - a).T) <= tolerance))
    if _far_middle(pts, d, length2, tolerance):
        return False
    # clipped to [0, 1] by minimum and maximum: np.clip's own values, without its
    # wrapper's cost (this runs some hundred thousand times a drawing)
    t = np.minimum(np.maximum((pts - a) @ d / length2, 0.0), 1.0)
    gap = pts - (a + t[:, None] * d)
    return bool((np.einsum("ij,ij->i", gap, gap) <= tolerance * tolerance).all())


def _far_middle(pts: np.ndarray, d: np.ndarray, length2: float, tolerance: float) -> bool:
    """The middle point is clearly (beyond rounding) further than ``tolerance`` from the
    segment from the first point along ``d``: no line fits, known without the others
    (on a curve, most spans tried are not lines)."""
    ax, ay = float(pts[0, 0]), float(pts[0, 1])
    mx, my = float(pts[len(pts) // 2, 0]) - ax, float(pts[len(pts) // 2, 1]) - ay
    dx, dy = float(d[0]), float(d[1])
    t = min(max((mx * dx + my * dy) / length2, 0.0), 1.0)
    gx, gy = mx - t * dx, my - t * dy
    # a margin far above the rounding of either way of computing it
    return gx * gx + gy * gy > tolerance * tolerance * (1.0 + 1e-6) + 1e-18


def _arc_fits(pts: np.ndarray, bulge: float, tolerance: float) -> bool:
    """Every point within ``tolerance`` of the arc of ``bulge`` from the first point to
    the last, met in order along it (the arc follows the points, never doubles back)."""
    if bulge == 0.0 or not abs(bulge) <= MAX_BULGE:
        return False        # (a bulge of 0 is the line, an arc of no sweep, with no centre)
    centre, radius, start, sweep = _circle(pts[0], pts[-1], bulge)
    rel = pts - centre
    # angle of each point along the arc from its start, in the arc's own sense
    t = np.mod(math.copysign(1.0, sweep) * (np.arctan2(rel[:, 1], rel[:, 0]) - start), 2.0 * math.pi)
    t[0] = 0.0
    t[-1] = abs(sweep)
    span = abs(sweep)
    # a point just before the start wraps to near 2 pi: it lies before the arc
    t = np.where(t > span + 0.5 * (2.0 * math.pi - span), t - 2.0 * math.pi, t)
    on = (t >= 0.0) & (t <= span)
    radial = np.abs(np.hypot(rel[:, 0], rel[:, 1]) - radius)
    if not (radial[on] <= tolerance).all():
        return False
    off = ~on
    if off.any():       # a point beyond the arc's ends is measured from the nearer end
        out = pts[off]
        if not (np.minimum(np.hypot(*(out - pts[0]).T), np.hypot(*(out - pts[-1]).T)) <= tolerance).all():
            return False
    return bool((t[1:] - t[:-1] >= -tolerance / radius).all())


def _bulges_through(a: np.ndarray, b: np.ndarray, m: np.ndarray) -> np.ndarray:
    """The bulge of the arc from ``a`` to ``b`` through each of the points ``m`` (n, 2)
    (:func:`three_point_bulge`, vectorised: cot(angle / 2) = (|u| |v| + u.v) / |u x v|);
    infinite where a point is in line with the chord but off it."""
    m0, m1 = m[:, 0], m[:, 1]
    u0, u1, v0, v1 = a[0] - m0, a[1] - m1, b[0] - m0, b[1] - m1
    cross = u0 * v1 - u1 * v0
    top = np.hypot(u0, u1) * np.hypot(v0, v1) + (u0 * v0 + u1 * v1)
    if cross.all():     # no point in line with the chord: the usual case, in one division
        return -top / cross
    line = cross == 0.0
    # dividing by 1 where in line, replaced below: no division by zero to silence
    out = -top / np.where(line, 1.0, cross)
    return np.where(line, np.where(top <= 0.0, 0.0, np.inf), out)


def _arc_bulge(pts: np.ndarray, tolerance: float) -> float | None:
    """A bulge whose arc from the first point to the last passes within ``tolerance``
    of every point, or None.

    The arcs from ``a`` to ``b`` are one family: an arc passes within ``tolerance`` of a
    point when it crosses the point's stroke of that length either side of it, in any
    direction (conservative: a stroke off the radius reaches less far). Each stroke
    admits the bulges between those of its two ends; the middle of what all admit is
    checked exactly (:func:`_arc_fits`).
    """
    a, b = pts[0], pts[-1]
    d = b - a
    c = math.hypot(d[0], d[1])
    if c == 0.0:
        return None
    inner = pts[1:-1]
    # strokes along the radii of the arc through the middle point (nearly the fitted
    # arc's own radii, the shortest strokes), across the chord where that is a line
    # (in floats: the same values as on the arrays, without numpy scalars' cost)
    guess = three_point_bulge(a.tolist(), inner[len(inner) // 2].tolist(), b.tolist())
    if 1e-6 < abs(guess) <= MAX_BULGE:
        rel = inner - _circle(a, b, guess)[0]
        n = rel / np.maximum(np.hypot(rel[:, 0], rel[:, 1]), 1e-300)[:, None]
    else:
        n = np.array([-d[1], d[0]]) / c
    # both ends of every stroke in one call (the same values as two)
    reach = tolerance * n
    ends = _bulges_through(a, b, np.concatenate([inner - reach, inner + reach]))
    lo, hi = ends[:len(inner)], ends[len(inner):]
    # (the cheaper of the two tests that reject first; method calls skip numpy's wrappers)
    bottom, top = float(np.minimum(lo, hi).max()), float(np.maximum(lo, hi).min())
    if not bottom <= top:
        return None
    # a stroke crossing the chord's line outside the chord admits only huge arcs
    t = (inner - a) @ d / (c * c)
    if (((t <= 0.0) | (t >= 1.0)) & (np.sign(lo) != np.sign(hi))).any():
        return None
    bulge = min(max((bottom + top) / 2.0, -MAX_BULGE), MAX_BULGE)
    return bulge if _arc_fits(pts, bulge, tolerance) else None


def _piece(pts: np.ndarray, tolerance: float) -> float | None:
    """The bulge of a line or arc from the first point to the last within
    ``tolerance`` of every point (None: neither fits); a line where one fits."""
    if len(pts) <= 2 or _line_fits(pts, tolerance):
        return 0.0
    return _arc_bulge(pts, tolerance)


def fit_arcs(points: np.ndarray, tolerance: float) -> ArcPath:
    """Lines and arcs within ``tolerance`` of every one of ``points``, greedily.

    From each vertex, the longest piece through the next points that fits (every point
    within ``tolerance`` of it: :func:`_piece`): the span is doubled while a piece
    fits, then bisected between the longest that fitted and the shortest that did not.
    Each vertex is one of ``points``; two neighbours always fit (a line).

    Parameters
    ----------
    points : array (n, 2)
        Dense samples of the curve, in order (local metres). A closed ring repeats its
        first point last, and so does the result.
    tolerance : float
        Largest distance (metres) of a sample from the fitted path.

    Returns
    -------
    ArcPath
    """
    pts = np.asarray(points, dtype=float)
    keep = np.concatenate([[True], np.any(np.diff(pts, axis=0) != 0.0, axis=1)])
    pts = pts[keep]
    n = len(pts)
    if n < 3:
        return ArcPath(pts, np.zeros(max(n - 1, 0)))
    vertices, bulges = [0], []
    i, guess = 0, 2
    while i < n - 1:
        def fits(j: int) -> float | None:
            return _piece(pts[i:j + 1], tolerance)

        good, bulge, bad = i + 1, 0.0, None
        j = min(i + guess, n - 1)
        while True:
            b = fits(j)
            if b is None:
                bad = j
                break
            good, bulge = j, b
            if j == n - 1:
                break
            j = min(i + 2 * (j - i), n - 1)
        while bad is not None and bad - good > 1:
            mid = (good + bad) // 2
            b = fits(mid)
            if b is None:
                bad = mid
            else:
                good, bulge = mid, b
        vertices.append(good)
        bulges.append(bulge)
        guess = max(2, (good - i) // 2)
        i = good
    return ArcPath(pts[vertices], np.asarray(bulges, dtype=float))


def ring_arcs(geometry: object, tolerance: float, spacing: float) -> tuple[tuple[ArcPath, ...], ...]:
    """Each polygon of ``geometry`` (a shapely Polygon or MultiPolygon) as its rings of
    lines and arcs within ``tolerance``: per polygon its exterior, then its holes.

    The rings are first sampled at most ``spacing`` apart (their own vertices kept), so
    that an arc is fitted to the ring's whole length and not only to its corners.
    """
    out = []
    for poly in getattr(geometry, "geoms", [geometry]):
        if not isinstance(poly, shapely.Polygon) or poly.is_empty:
            continue
        rings = [poly.exterior, *poly.interiors]
        out.append(tuple(fit_arcs(np.asarray(shapely.segmentize(r, spacing).coords), tolerance) for r in rings))
    return tuple(out)
