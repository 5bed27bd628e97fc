"""Entities to segments: lines, exact arcs and sampled curves, in local metres.

:class:`Plane` maps an entity's object coordinate system onto the plan;
:func:`entity_segments` turns one linear entity (LINE, ARC, CIRCLE, LWPOLYLINE, 2D and
3D POLYLINE, SPLINE, ELLIPSE) into :mod:`dxfturn.geom.segments` pieces, polyline
bulges into exact arcs, splines and ellipses into curves sampled by
:func:`sample_curve`; :func:`flatten` turns segments into polygon vertices. Entities
that no designer drew (absurd bulges, millions of vertices) raise
:class:`~dxfturn.io.read.accounting.Refused`.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ezdxf.math import Vec3

from dxfturn.errors import DxfturnError
from dxfturn.geom.chain import JOIN_EPS
from dxfturn.geom.segments import Arc, Curve, Line, arc_points, bulge_arc
from dxfturn.io.read.accounting import Refused
from dxfturn.io.read.document import Drawing

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence
    from ezdxf.entities import Arc as DXFArc, Circle, DXFGraphic, Ellipse, LWPolyline, Polyline, Spline
    from ezdxf.math import OCS

#: Chord error allowed when arcs and curves are flattened to polygons (metres).
FLATTEN_TOL = 0.01

#: Largest arc-length step of a sampled curve (metres), and the fraction of its length.
CURVE_STEP = 0.25
CURVE_FRACTION = 1.0 / 200.0

#: A bulge arc with a radius above this is drawn straight (metres): its sagitta is
#: far below anything measurable and the arc's centre would lose precision.
STRAIGHT_RADIUS = 1e7

#: A polyline bulge above this (a sweep beyond 359.77 degrees) is no drawn arc.
MAX_BULGE = 1.0e3

#: More vertices than this in one entity is no drawing a designer made.
MAX_VERTICES = 1_000_000


class Plane:
    """Maps an entity's object coordinate system (OCS) onto the plan, in local metres.

    2D entities (LWPOLYLINE, 2D POLYLINE, ARC, CIRCLE, HATCH) store their points in
    the OCS of their extrusion vector. For extrusion +Z the OCS is the WCS; for -Z it
    is the WCS mirrored in x (the arbitrary-axis algorithm gives x = (-1, 0, 0)), so
    arcs stay exact arcs with the sense of rotation flipped. A tilted plane projects
    arcs to elliptic arcs, which become sampled curves.
    """

    def __init__(self, ocs: OCS, elevation: float, d: Drawing) -> None:
        uz = Vec3(ocs.uz)
        self.d = d
        self.flat = abs(abs(uz.z) - 1.0) <= 1e-9
        self.sign = -1.0 if uz.z < 0 else 1.0
        ux, uy = Vec3(ocs.ux), Vec3(ocs.uy)
        self.A = np.array([[ux.x, uy.x], [ux.y, uy.y]], dtype=float)
        self.offset = np.array([uz.x, uz.y], dtype=float) * float(elevation)

    @classmethod
    def of(cls, entity: DXFGraphic, d: Drawing, elevation: float = 0.0) -> "Plane":
        return cls(entity.ocs(), elevation, d)

    def points(self, xy: np.ndarray | Sequence[Sequence[float]]) -> np.ndarray:
        """OCS points (n, 2) to local metres (n, 2)."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        if self.flat:
            # exact: no products with the big absolute coordinates, only a sign
            return self.d.to_local(xy * np.array([self.sign, 1.0]))
        return self.d.to_local(xy @ self.A.T + self.offset)

    def vectors(self, v: np.ndarray) -> np.ndarray:
        """OCS vectors (n, 2) to local metres (n, 2)."""
        v = np.asarray(v, dtype=float).reshape(-1, 2)
        if self.flat:
            return v * np.array([self.sign, 1.0]) * self.d.metres_per_unit
        return (v @ self.A.T) * self.d.metres_per_unit

    def arc(self, centre: Sequence[float], radius: float, start: float, sweep: float) -> Arc | Curve:
        """An OCS circular arc (radians, ``sweep`` signed, + counter-clockwise in the OCS)."""
        if self.flat:
            c = self.points([centre])[0]
            a0 = start if self.sign > 0 else math.pi - start
            return Arc((float(c[0]), float(c[1])), radius * self.d.metres_per_unit, a0, self.sign * sweep)
        centre = np.asarray(centre, dtype=float)

        def evaluate(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            ang = start + sweep * t
            cs, sn = np.cos(ang)[:, None], np.sin(ang)[:, None]
            p = centre + radius * np.hstack([cs, sn])
            d1 = sweep * radius * np.hstack([-sn, cs])
            d2 = -(sweep**2) * radius * np.hstack([cs, sn])
            return self.points(p), self.vectors(d1), self.vectors(d2)

        return sample_curve(evaluate, 0.0, 1.0)

    def polyline(self, xy: np.ndarray | Sequence[Sequence[float]], bulges: Sequence[float], closed: bool) -> list:
        """Lines and exact arcs (sampled curves when tilted) of an OCS polyline."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        local = self.points(xy)
        segments = []
        n = len(xy)
        pairs = [(i, i + 1) for i in range(n - 1)]
        if closed and n > 1:
            pairs.append((n - 1, 0))
        for i, j in pairs:
            chord = math.hypot(*(local[j] - local[i]))
            if chord <= 1e-12:
                continue
            b = float(bulges[i])
            if b == 0.0 or chord / (4.0 * abs(b)) > STRAIGHT_RADIUS:
                segments.append(Line(tuple(local[i]), tuple(local[j])))
            elif self.flat:
                # the bulge is computed on local points: the arc centre never sees
                # the big absolute coordinates; a mirror reverses the sense of rotation
                segments.append(bulge_arc(local[i], local[j], self.sign * b))
            else:
                arc = bulge_arc(xy[i], xy[j], b)
                segments.append(self.arc(arc.center, arc.radius, arc.start_angle, arc.sweep))
        return segments


def _polyline_segments(entity: LWPolyline | Polyline, d: Drawing) -> tuple[list, bool]:
    """Segments (local metres) and closed flag of a LWPOLYLINE or 2D POLYLINE."""
    if entity.dxftype() == "LWPOLYLINE":
        raw = list(entity.get_points("xyb"))
        plane = Plane.of(entity, d, float(entity.dxf.get("elevation", 0.0)))
        xy = [(x, y) for x, y, _ in raw]
        bulges = [b for _, _, b in raw]
        closed = bool(entity.closed)
    else:
        if entity.is_polygon_mesh or entity.is_poly_face_mesh:
            raise Refused("a mesh is an area, not a line; draw the line as a polyline")
        if entity.is_3d_polyline:
            # vertices are in WCS; the plan is their projection (heights: see _heights)
            pts = d.to_local([(v.dxf.location[0], v.dxf.location[1]) for v in entity.vertices
                              if not v.dxf.get("flags", 0) & 16])
            check_size(len(pts))
            closed = bool(entity.is_closed)
            n = len(pts)
            pairs = [(i, i + 1) for i in range(n - 1)] + ([(n - 1, 0)] if closed and n > 1 else [])
            return [Line(tuple(pts[i]), tuple(pts[j])) for i, j in pairs
                    if math.hypot(*(pts[j] - pts[i])) > 1e-12], closed
        plane = Plane.of(entity, d, Vec3(entity.dxf.get("elevation", (0, 0, 0))).z)
        xy, bulges = [], []
        for v in entity.vertices:
            if v.dxf.get("flags", 0) & 16:  # spline frame control point, not on the curve
                continue
            loc = Vec3(v.dxf.location)
            xy.append((loc.x, loc.y))
            bulges.append(float(v.dxf.get("bulge", 0.0)))
        closed = bool(entity.is_closed)
    check_size(len(xy))
    bad = [k for k, b in enumerate(bulges) if not (math.isfinite(b) and abs(b) <= MAX_BULGE)]
    if bad:
        raise Refused(f"vertex {bad[0] + 1} has the bulge {bulges[bad[0]]:.4g}, which is no drawn arc "
                      f"(|bulge| must be below {MAX_BULGE:g}); redraw that segment")
    return plane.polyline(xy, bulges, closed), closed


def check_size(n: int) -> None:
    if n > MAX_VERTICES:
        raise Refused(f"it has {n} vertices, more than the {MAX_VERTICES} dxfturn reads in one entity; "
                      "simplify it in CAD (AutoCAD: PEDIT, Decurve, or OVERKILL)")


def _arc_segment(entity: DXFArc | Circle, d: Drawing, full: bool = False) -> Arc | Curve:
    """An ARC (or, with ``full``, a CIRCLE) as an exact Arc in local metres."""
    plane = Plane.of(entity, d)
    c = Vec3(entity.dxf.center)
    if full:
        a0, sweep = 0.0, 2.0 * math.pi
    else:
        a0 = math.radians(entity.dxf.start_angle)
        sweep = math.radians((entity.dxf.end_angle - entity.dxf.start_angle) % 360.0)
        if sweep == 0.0:
            raise DxfturnError("it is an arc of zero sweep")
    return plane.arc((c.x, c.y), float(entity.dxf.radius), a0, sweep)


def sample_curve(evaluate: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]], t0: float,
                 t1: float) -> Curve:
    """A Curve from a parametric curve given as ``evaluate(t) -> (r, r', r'')``.

    ``evaluate`` takes an array of parameters and returns three (n, 2) arrays in local
    metres. The step is chosen from a pre-sampling so that consecutive samples are at
    most CURVE_STEP and 1/200 of the length apart in arc length, and close enough for
    a chord error below FLATTEN_TOL where the curve is tight.
    """
    pre = np.linspace(t0, t1, 2001)
    p, d1, d2 = evaluate(pre)
    speed = np.hypot(d1[:, 0], d1[:, 1])
    length = float(np.sum(np.hypot(*np.diff(p, axis=0).T)))
    if length <= 0:
        raise DxfturnError("it has no length")
    with np.errstate(divide="ignore", invalid="ignore"):
        kappa = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / speed**3
    kmax = float(np.nanmax(kappa)) if np.any(np.isfinite(kappa)) else 0.0
    step = min(CURVE_STEP, length * CURVE_FRACTION)
    if kmax > 0:
        step = min(step, math.sqrt(8.0 * FLATTEN_TOL / kmax))
    # the parameter step is set by the fastest part of the curve, +5% for the
    # pre-sampling missing the true maximum of the speed
    n = int(math.ceil(1.05 * float(speed.max()) * (t1 - t0) / step))
    n = min(max(n, 200), 400_000)
    return Curve.from_derivatives(*evaluate(np.linspace(t0, t1, n + 1)))


def _spline_curve(entity: Spline, d: Drawing) -> tuple[Curve, bool]:
    """A SPLINE as a densely sampled Curve in local metres, and its closed flag."""
    tool = entity.construction_tool()
    knots = tool.knots()
    t0, t1 = float(knots[tool.order - 1]), float(knots[tool.count])
    order = min(2, tool.degree)
    mpu = d.metres_per_unit

    def evaluate(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        rows = list(tool.derivatives(t, n=order))
        p = d.to_local([(r[0].x, r[0].y) for r in rows])
        d1 = np.array([(r[1].x, r[1].y) for r in rows]) * mpu
        d2 = np.array([(r[2].x, r[2].y) for r in rows]) * mpu if order >= 2 else np.zeros_like(d1)
        return p, d1, d2

    curve = sample_curve(evaluate, t0, t1)
    closed = bool(entity.closed) or float(np.hypot(*(curve.xy[0] - curve.xy[-1]))) <= JOIN_EPS
    return curve, closed


def _ellipse_curve(entity: Ellipse, d: Drawing) -> tuple[Curve, bool]:
    """An ELLIPSE (arc) as a densely sampled Curve in local metres, and its closed flag."""
    major = Vec3(entity.dxf.major_axis)
    uz = Vec3(entity.dxf.get("extrusion", (0, 0, 1))).normalize()
    minor = uz.cross(major).normalize(major.magnitude * float(entity.dxf.ratio))
    # projecting both axes onto the plan handles mirrored (extrusion -Z) ellipses too
    centre = d.to_local(tuple(Vec3(entity.dxf.center)))
    a = np.array([major.x, major.y]) * d.metres_per_unit
    b = np.array([minor.x, minor.y]) * d.metres_per_unit
    t0 = float(entity.dxf.start_param)
    t1 = float(entity.dxf.end_param)
    while t1 <= t0 + 1e-12:
        t1 += 2.0 * math.pi
    closed = abs((t1 - t0) - 2.0 * math.pi) < 1e-9

    def evaluate(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        c, s = np.cos(t)[:, None], np.sin(t)[:, None]
        return centre + a * c + b * s, -a * s + b * c, -a * c - b * s

    return sample_curve(evaluate, t0, t1), closed


def entity_segments(entity: DXFGraphic, d: Drawing) -> tuple[list, bool, bool] | None:
    """Segments (local metres), closed flag and chainable flag of one linear entity.

    Returns ``None`` for entity types that are not linear.
    """
    kind = entity.dxftype()
    if kind in ("LWPOLYLINE", "POLYLINE"):
        segments, closed = _polyline_segments(entity, d)
        return segments, closed, False
    if kind == "LINE":
        p0 = d.to_local(tuple(entity.dxf.start))
        p1 = d.to_local(tuple(entity.dxf.end))
        return [Line(tuple(p0), tuple(p1))], False, True
    if kind == "ARC":
        return [_arc_segment(entity, d)], False, True
    if kind == "CIRCLE":
        return [_arc_segment(entity, d, full=True)], True, False
    if kind == "SPLINE":
        curve, closed = _spline_curve(entity, d)
        return [curve], closed, not closed
    if kind == "ELLIPSE":
        curve, closed = _ellipse_curve(entity, d)
        return [curve], closed, not closed
    return None


def flatten(segments: list, tol: float = FLATTEN_TOL) -> np.ndarray:
    """Vertices (n, 2) of segments with a chord error of at most ``tol``, ends included."""
    out = []
    for sg in segments:
        if isinstance(sg, Arc):
            pts = arc_points(sg.center, sg.radius, sg.start_angle, sg.start_angle + sg.sweep, tol)
        elif isinstance(sg, Curve):
            pts = sg.xy
        else:
            pts = np.array([sg.start, sg.end])
        out.append(pts[:-1])
    out.append(np.asarray(segments[-1].end, float)[None, :])
    return np.vstack(out)
