"""The plan geometry of one taxiway curve: its frame, its edges, and fillet edges on it.

A :class:`TurnFrame` is a circular centerline arc between two straights and the
taxiway of width X around it. It builds the old edges (the *reference taxiway*: the
same turn with no fillet), fillet edges (an arc concentric with the centerline arc,
tangent lines, points on the straight edges) and the fill polygon between a fillet
edge and the old inner edge. Edges come back as :class:`dxfturn.geom.segments.Line` and
:class:`dxfturn.geom.segments.Arc` segments (exact, for drawing) beside a polygon (for the
proofs). Polygon arcs of a fillet edge are flattened from *outside* the arc
(:func:`dxfturn.geom.segments.arc_points`): the polygon proved never paves more than the
arcs drawn.

Curves not drawn as one arc get an idealised arc (:func:`fitted_frame`).

Metres, local coordinates, radians; core: no DXF, no click.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import shapely
from shapely.geometry import Polygon

from dxfturn.errors import DxfturnError
from dxfturn.geom.segments import Arc, Line, arc_points
from dxfturn.geom.vectors import line_intersection, unit, wrap_angle

if TYPE_CHECKING:
    from collections.abc import Sequence
    from dxfturn.geom.guideline import Guideline
    from dxfturn.motion.sweep import CurveInfo

#: Largest chord sagitta when arcs are flattened for polygons (metres).
SAGITTA = 5e-4


@dataclass
class TurnFrame:
    """Plan geometry of one circular curve of a taxiway, and the edges around it.

    Parameters
    ----------
    center : (x, y)
        Centre O of the centerline arc.
    radius : float
        Centerline radius R.
    sign : float
        +1 for a left (counter-clockwise) turn, -1 for a right turn.
    theta_pc : float
        Polar angle of the curve start (PC) seen from O, radians.
    delta : float
        Change of direction, radians (unsigned).
    width : float
        Taxiway width X.
    entry_len, exit_len : float
        Lengths of the straights drawn before the PC and after the PT.
    """

    center: np.ndarray
    radius: float
    sign: float
    theta_pc: float
    delta: float
    width: float
    entry_len: float
    exit_len: float

    def __post_init__(self) -> None:
        self.center = np.asarray(self.center, float)
        if self.width / 2.0 >= self.radius:
            raise DxfturnError(
                f"taxiway half width {self.width / 2:g} m is not smaller than the centerline radius "
                f"{self.radius:g} m: the inner edge of the curve does not exist; use a larger radius"
            )

    # -- basic points and directions ---------------------------------------------
    @property
    def a(self) -> float:
        """Radius of the inner edge of the curve without fillet, R - X/2."""
        return self.radius - self.width / 2.0

    def polar(self, phi: float | np.ndarray, rho: float | np.ndarray) -> np.ndarray:
        """Point at turn angle ``phi`` after the PC (radians) and distance ``rho`` from O."""
        return self.center + rho * unit(self.theta_pc + self.sign * np.asarray(phi, float))

    def theta(self, phi: float) -> float:
        return self.theta_pc + self.sign * phi

    def phi_of(self, p: Sequence[float] | np.ndarray) -> float:
        """Turn angle (after the PC) of point p, wrapped around the middle of the curve."""
        q = np.asarray(p, float) - self.center
        ang = math.atan2(q[1], q[0])
        mid = self.theta(self.delta / 2.0)
        return float(wrap_angle(self.sign * (ang - mid))) + self.delta / 2.0

    @property
    def e_in(self) -> np.ndarray:
        """Outward radial unit vector at the PC."""
        return unit(self.theta_pc)

    @property
    def e_out(self) -> np.ndarray:
        return unit(self.theta(self.delta))

    @property
    def t_in(self) -> np.ndarray:
        """Direction of travel along the entry straight."""
        return self.sign * unit(self.theta_pc + math.pi / 2.0)

    @property
    def t_out(self) -> np.ndarray:
        return self.sign * unit(self.theta(self.delta) + math.pi / 2.0)

    @property
    def pc(self) -> np.ndarray:
        return self.polar(0.0, self.radius)

    @property
    def pt(self) -> np.ndarray:
        return self.polar(self.delta, self.radius)

    def edge_point(self, end: str, l: float, depth: float = 0.0, outer: bool = False) -> np.ndarray:
        """A point of the old taxiway edge ``l`` beyond a curve end.

        Parameters
        ----------
        end : {"entry", "exit"}
            ``l`` is measured back from the PC along the entry straight, or on from the
            PT along the exit straight. A negative ``l`` lies on the old edge arc, at arc
            length ``-l`` inside the curve.
        depth : float
            Offset from the edge towards the turn centre (away from the taxiway).
        outer : bool
            The outer edge instead of the inner one (depth then points outwards).
        """
        half = self.width / 2.0
        rho_edge = self.radius + half if outer else self.a
        if l < 0:
            phi = -l / rho_edge if end == "entry" else self.delta + l / rho_edge
            return self.polar(phi, rho_edge + depth if outer else rho_edge - depth)
        if end == "entry":
            base, t, e = self.pc, -self.t_in, self.e_in
        else:
            base, t, e = self.pt, self.t_out, self.e_out
        off = (half + depth) if outer else -(half + depth)
        return base + off * e + l * t

    # -- reference taxiway ----------------------------------------------------------
    def reference_taxiway(self, extension: float = 0.0) -> Polygon:
        """The same turn with no fillet: two straight strips and the arc strip, width X.

        Parameters
        ----------
        extension : float
            Length added to both straights beyond their drawn ends, so that an aircraft
            near the ends of the route is never measured against a strip's end cap.
        """
        half = self.width / 2.0
        e_in, e_out = self.e_in, self.e_out
        a0 = self.pc - (self.entry_len + extension) * self.t_in
        a1 = self.pt + (self.exit_len + extension) * self.t_out
        # the strips overlap the arc strip by 1 mm so that their union has no seams from
        # rounding (a seam would be a boundary through the pavement)
        b0 = self.pc + 1e-3 * self.t_in
        b1 = self.pt - 1e-3 * self.t_out
        entry = Polygon([a0 + half * e_in, b0 + half * e_in, b0 - half * e_in, a0 - half * e_in])
        exit_ = Polygon([b1 + half * e_out, a1 + half * e_out, a1 - half * e_out, b1 - half * e_out])
        t0, t1 = self.theta(0.0), self.theta(self.delta)
        outer = arc_points(self.center, self.radius + half, t0, t1, SAGITTA)
        inner = arc_points(self.center, self.a, t1, t0, SAGITTA, outside=True)
        strip = shapely.make_valid(Polygon(np.vstack([outer, inner])))
        return shapely.union_all([entry, exit_, strip]).buffer(0)

    def old_inner_path(self, l_entry: float, l_exit: float, inset: float = 0.0) -> np.ndarray:
        """The inner edge without fillet from Q1 (``l_entry``) to Q2 (``l_exit``).

        ``inset`` moves the path that far into the taxiway (away from O).
        """
        pts = []
        if l_entry > 0:
            pts.append(self.edge_point("entry", l_entry, -inset))
        phi0 = max(0.0, -l_entry / self.a)
        phi1 = self.delta - max(0.0, -l_exit / self.a)
        if phi1 > phi0:
            pts.extend(arc_points(self.center, self.a + inset, self.theta(phi0), self.theta(phi1), SAGITTA))
        else:  # both ends inside the arc and overlapping: a single point
            pts.append(self.polar((phi0 + phi1) / 2.0, self.a + inset))
        if l_exit > 0:
            pts.append(self.edge_point("exit", l_exit, -inset))
        return np.asarray(pts)

    # -- fillet edges -------------------------------------------------------------------
    def _tangent_angle(self, p: Sequence[float] | np.ndarray, r: float, leaving: bool) -> float | None:
        """Polar angle of the point where a line through p touches the circle (O, r).

        ``leaving``: the edge runs along the circle in the turn direction and leaves it
        towards p (exit side); otherwise it arrives from p (entry side).
        """
        q = np.asarray(p, float) - self.center
        dist = math.hypot(q[0], q[1])
        if dist <= r:
            return None
        alpha = math.acos(min(1.0, r / dist)) if r > 0 else math.pi / 2.0
        ang = math.atan2(q[1], q[0])
        return ang - self.sign * alpha if leaving else ang + self.sign * alpha

    def fillet_edge(self, r: float, before: list, after: list) -> tuple[np.ndarray, list, list]:
        """A fillet edge: points, tangent to an arc of radius r about O, points.

        Parameters
        ----------
        r : float
            Fillet arc radius (0 puts the corner at O).
        before, after : list of points
            Edge points before the arc (from Q1 towards the curve) and after it (from the
            curve to Q2).

        Returns
        -------
        (coords, segments, notes)
            ``coords`` the edge as a polyline for polygons (its arc flattened from
            outside, see the module docstring); ``segments`` the exact edge as
            :class:`~dxfturn.geom.segments.Line` and :class:`~dxfturn.geom.segments.Arc`
            segments from Q1 to Q2, for drawing.
        """
        notes = []
        r = max(0.0, float(r))
        before = [np.asarray(p, float) for p in before]
        after = [np.asarray(p, float) for p in after]
        # drop points the arc already passes outside of (they would need no tangent)
        inside = lambda p: math.hypot(*(p - self.center)) <= r  # noqa: E731
        if any(inside(p) for p in before + after):
            notes.append("an edge point lies inside the fillet arc: dropped")
            before = [p for p in before if not inside(p)]
            after = [p for p in after if not inside(p)]
        if not before or not after:
            raise DxfturnError("fillet edge needs a point on each side of the arc")
        a, b = before[-1], after[0]
        th1 = self._tangent_angle(a, r, leaving=False)
        th2 = self._tangent_angle(b, r, leaving=True)
        phi1 = self.phi_of(self.center + unit(th1))
        phi2 = self.phi_of(self.center + unit(th2))
        t1, t2 = self.center + r * unit(th1), self.center + r * unit(th2)
        arc = None
        if r == 0.0:
            corner = [self.center.copy()]
            mid = corner
        elif phi2 > phi1:
            corner = [t1, t2]
            mid = list(arc_points(self.center, r, self.theta(phi1), self.theta(phi2), SAGITTA, outside=True))
            arc = Arc(tuple(self.center), r, float(th1), self.sign * (phi2 - phi1))
        else:
            # the tangents cross before reaching the arc (short curve, long tangents):
            # the edge is the two tangent lines up to where they meet
            z = line_intersection(a, t1 - a, b, t2 - b)
            corner = [z if z is not None else (t1 + t2) / 2.0]
            mid = corner
            notes.append("the two tangents meet before touching the fillet arc: edge is their corner")
        segments = [Line(tuple(p), tuple(q)) for p, q in zip(before, before[1:] + [corner[0]])]
        if arc is not None:
            segments.append(arc)
        segments += [Line(tuple(p), tuple(q)) for p, q in zip([corner[-1]] + after[:-1], after)]
        coords = np.vstack(before + mid + after)
        return coords, [sg for sg in segments if sg.length > 0], notes

    def fill_polygon(self, edge: np.ndarray, l_entry: float, l_exit: float) -> Polygon:
        """Pavement between a fillet edge (from Q1 to Q2) and the old inner edge.

        The closing side runs 5 cm inside the taxiway, so that uniting it with the
        taxiway leaves no seam along the old edge.
        """
        old = self.old_inner_path(l_entry, l_exit, inset=0.05)
        ring = np.vstack([edge, old[::-1]])
        poly = shapely.make_valid(Polygon(ring))
        parts = [g for g in getattr(poly, "geoms", [poly]) if g.geom_type == "Polygon" and g.area > 0]
        return shapely.union_all(parts) if parts else Polygon()

    @staticmethod
    def added_part(fill: shapely.Geometry, reference: shapely.Geometry) -> Polygon:
        """The part of a fill polygon outside the reference taxiway (slivers dropped)."""
        added = fill.difference(reference).buffer(-1e-4).buffer(1e-4)
        return added if not added.is_empty else Polygon()


def frame_from_curve(guideline: Guideline, curve: CurveInfo, width: float, centerline: Guideline | None = None,
                     entry_straight: float = 0.0) -> TurnFrame | None:
    """The :class:`TurnFrame` of a sweep curve that is one circular arc, else ``None``.

    The taxiway edges are offsets of the *centerline*: when the guideline is an offset
    of it, the centerline arc with the same centre is used.
    """
    if curve.radius is None:
        return None
    if curve.compound or len(curve.segments) != 1 or not isinstance(guideline.segments[curve.segments[0]], Arc):
        return fitted_frame(centerline or guideline, curve, width, entry_straight)
    i = curve.segments[0]
    segs = guideline.segments
    arc = segs[i]
    if not isinstance(arc, Arc):
        return None
    if centerline is not None and centerline is not guideline:
        same = [sg for sg in centerline.segments if isinstance(sg, Arc)
                and math.hypot(sg.center[0] - arc.center[0], sg.center[1] - arc.center[1]) < 1e-6
                and sg.sign == arc.sign]
        if same:
            arc = same[0]
    entry_len = segs[i - 1].length if i > 0 and isinstance(segs[i - 1], Line) else 0.0
    exit_len = segs[i + 1].length if i + 1 < len(segs) and isinstance(segs[i + 1], Line) else 0.0
    return TurnFrame(np.asarray(arc.center, float), arc.radius, arc.sign, arc.start_angle,
                     arc.deflection, float(width), entry_len, exit_len)


def fitted_frame(guideline: Guideline, curve: CurveInfo, width: float,
                 entry_straight: float = 0.0) -> TurnFrame | None:
    """An idealised arc-between-straights for a curve drawn otherwise (several arcs,
    short chords, a spline), so that the fillet constructions apply to real drawings.

    The entry and exit straights are the tangent lines of the guideline at the curve's
    ends; they meet at the vertex PI with the curve's deflection. The radius is the one
    whose arc, tangent to both, passes as far from PI as the drawn curve does (external
    distance ``E = R (sec(Delta/2) - 1)``), so the ideal arc matches the drawing at the
    apex, where the fillet matters. ``entry_straight`` is the length of guideline
    drawn before the curve since the previous one. Returns None for deflections under 5
    or above 175 degrees, where the vertex is ill-defined, when that radius is not
    within a factor 2 of the curve's length / deflection (not a near-circular curve),
    or when it is not larger than half the taxiway width.
    """
    delta = math.radians(curve.deflection_deg)
    if not math.radians(5.0) <= delta <= math.radians(175.0):
        return None
    s0, s1 = curve.station_start, curve.station_end
    p0, p1 = guideline.point(np.array([s0, s1]))
    h0, h1 = guideline.heading(np.array([s0, s1]))
    u0, u1 = unit(h0), unit(h1)
    den = u0[0] * u1[1] - u0[1] * u1[0]
    if abs(den) < 1e-9:
        return None
    t = ((p1 - p0)[0] * u1[1] - (p1 - p0)[1] * u1[0]) / den
    pi = p0 + t * u0
    pts = guideline.point(np.linspace(s0, s1, 201))
    ext = float(np.min(np.hypot(*(pts - pi).T)))
    radius = ext / (1.0 / math.cos(delta / 2.0) - 1.0)
    # a drawn "curve" that is not near-circular (a kinked start, an S made of jitter) has
    # an apex radius far from its length / deflection: no idealised arc then
    equivalent = (s1 - s0) / delta
    if not np.isfinite(radius) or not 0.5 * equivalent <= radius <= 2.0 * equivalent or radius <= width / 2.0:
        return None
    sign = 1.0 if curve.direction == "left" else -1.0
    tangent = radius * math.tan(delta / 2.0)
    pc = pi - tangent * u0
    center = pc + sign * radius * np.array([-u0[1], u0[0]])
    theta_pc = math.atan2(pc[1] - center[1], pc[0] - center[0])
    # straights available: back to the previous curve, on to the next (from PC and PT)
    pt = pi + tangent * u1
    entry_len = max(0.0, entry_straight + (t - tangent))
    exit_len = max(0.0, (curve.exit_end - s1) - float((pt - p1) @ u1))
    return TurnFrame(center, radius, sign, theta_pc, delta, float(width), entry_len, exit_len)
