"""Fillet proposals for taxiway curves, and their proof by re-sweeping the aircraft.

For one curve of a route (a circular arc between two straights) and a taxiway of width
X this module computes, per ``../shared/reference/kinematics.md``:

``icao``
    ICAO Doc 9157 Part 2 arc-and-tangent fillet: an arc of radius ``r`` concentric with
    the centerline arc and tangents to points Q1, Q2 on the inner straight edges at the
    tangent distance ``l`` beyond the curve ends. ``lambda_max`` and ``beta_max`` come
    from the exact engine (:class:`dxfturn.sweep.Sweep`), not from charts.
``icao-composite``
    The same with an intermediate point found with a reduced margin ``M1``, which the
    edge passes ``M - M1`` beyond the straight edge.
``faa``
    The old FAA analytic method (AC 150/5300-13, 1989): fillet radius ``F`` concentric
    with the centerline arc and straight tapers meeting the straight edge at the
    lead-in length ``L`` beyond the PT and the PC. The 13A TDG table row is reported
    beside it as table values.
``exact``
    The inner envelope of the outer tyre edge tracks of every gear leg plus the margin M
    (the theoretical minimum pavement), simplified to a constructible edge: the largest
    concentric arc that keeps every track at least M away, joined by tangent lines to
    the nearest points of the old inner edge that still keep them M away (found by
    bisection). The theoretical envelope area is reported beside it.

Every proposal is then *proved*: the same :class:`~dxfturn.kinematics.Motion` is run
against pavement = existing pavement (or, without a drawing, the plain taxiway) united
with the fillet polygon, and the smallest distance from any outer tyre edge (every
leg, both sides) to the pavement boundary over the curve and its exit is found to
1 mm by :func:`dxfturn.checks.gear_margins` (branch and bound between samples, so the
minimum holds whatever the sampling). A proposal is ``verified`` when that margin is at least
``M - VERIFY_TOL`` (5 mm: below drawing precision, and far below the handbook
approximations this check exists to catch). Where a handbook method falls short, the
smallest verifying correction (longer tangents, or a smaller arc radius, by bisection)
is offered beside it.

Definitions used in every report
--------------------------------
*Reference taxiway* (the "same turn with no fillet"): the union of the two straight
strips of width X centred on the entry and exit straights and the annular strip of width
X centred on the centerline arc (inner edge radius ``R - X/2``, outer ``R + X/2``).
*Added area* of a proposal: area of its fillet polygon outside the reference taxiway.
*Missing area*: area of the fillet polygon not covered by the drawing's existing
pavement (``None`` when no pavement was given).

The R/d < 1 rule
----------------
Doc 9157 says "if d > R, use R/d = 1": its charts stop at R/d = 1. dxfturn applies it
exactly where the charts would be read: for the ICAO formulae, when R < d the values
``lambda_max`` and ``beta_max`` are taken from the exact engine on a turn of the same
deflection with radius R' = d (R/d = 1), and ``r = R - (lambda_max + M + T/2)`` keeps
the actual centerline radius R, because the fillet arc is drawn concentric with the
drawn arc. The exact motion on the actual radius is reported beside them and the proof
uses the actual motion, so whether the rule is good enough is checked, not assumed.

Everything here is in metres, local coordinates and radians (degrees in reports); the
core imports neither ezdxf nor click.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon

from . import checks
from .errors import DxfturnError
from .geometry import Arc, Line, turn, unit, wrap_angle
from .kinematics import Motion
from .sweep import Sweep

#: Methods understood by :func:`propose` and :func:`calculate`, in report order.
METHODS = ("icao", "icao-composite", "faa", "exact")

#: A proof passes when the smallest margin is at least ``M - VERIFY_TOL`` (metres).
VERIFY_TOL = 0.005

#: Extra margin the exact fillet and the corrections are designed to (metres), so that
#: sampling between stations can never push a design below ``M - VERIFY_TOL``.
DESIGN_SAFETY = 0.003

#: Reduced margin M1 of the ICAO composite fillet when none is given (metres).
DEFAULT_M1 = 1.5

#: FAA design practice flags nose-gear steering angles above this (degrees).
FAA_STEERING_WARNING_DEG = 50.0

#: Station spacing of the margin samples (metres); minima are refined between them.
PROOF_SPACING = 0.5

#: Station spacing of the fast (unrefined) checks inside the bisections (metres).
FAST_SPACING = 0.25

#: The fast checks inside bisections see the pavement only this far (metres) beyond
#: the inner tyre edges; margins they compare are a few metres.
LOCAL_WINDOW = 60.0

#: Largest chord sagitta when arcs are drawn as polylines (metres).
SAGITTA = 5e-4

FT = 0.3048


# ------------------------------------------------------------------------------------
# handbook formulae (pure functions: exact where the handbooks read charts)
# ------------------------------------------------------------------------------------


def tangent_distance(beta_max: float, lambda_allowed: float, d: float) -> tuple[float, float]:
    """ICAO distance F travelled on the exit straight and tangent length l.

    Parameters
    ----------
    beta_max : float
        Steering angle at the end of the curve, radians.
    lambda_allowed : float
        Deviation of U allowed on the straight without fillet, metres (> 0).
    d : float
        Datum length.

    Returns
    -------
    (F, l)
        ``F = d ln(tan(beta_max/2) / tan(beta_res/2))`` with ``beta_res = asin(lambda_a/d)``
        (the tractrix distance for beta to decay from beta_max to beta_res), and
        ``l = F - d``. ``F = 0`` when beta_max <= beta_res (no tangent needed).
    """
    beta_res = math.asin(min(1.0, lambda_allowed / d))
    if beta_max <= beta_res:
        return 0.0, -d
    f = d * math.log(math.tan(beta_max / 2.0) / math.tan(beta_res / 2.0))
    return f, f - d


def icao_quantities(lambda_max: float, beta_max: float, d: float, radius: float,
                    gear_width: float, width: float, margin: float) -> dict:
    """ICAO Doc 9157 arc-and-tangent quantities.

    Parameters
    ----------
    lambda_max : float
        Largest deviation of U from the guideline over the curve and its exit (m).
    beta_max : float
        Steering angle at the end of the curve (radians).
    d, radius, gear_width, width, margin : float
        Datum length, centerline radius R, outer main gear width T, taxiway width X and
        clearance M, metres.

    Returns
    -------
    dict
        ``lambda_max, r, lambda_allowed, beta_max_deg, beta_residual_deg, F, l`` (m and
        degrees), ``feasible`` (False when ``lambda_allowed <= 0``: the taxiway is too
        narrow for the aircraft even on the straight) and ``required_width`` (T + 2M,
        the width that gives ``lambda_allowed = 0``). ``F``, ``l`` and
        ``beta_residual_deg`` are ``None`` when not feasible.
    """
    lam_a = width / 2.0 - (margin + gear_width / 2.0)
    out = {
        "lambda_max": lambda_max,
        "r": radius - (lambda_max + margin + gear_width / 2.0),
        "lambda_allowed": lam_a,
        "beta_max_deg": math.degrees(beta_max),
        "beta_residual_deg": None,
        "F": None,
        "l": None,
        "feasible": lam_a > 0,
        "required_width": gear_width + 2.0 * margin,
    }
    out["notes"] = []
    if lam_a > 0:
        f, l = tangent_distance(beta_max, lam_a, d)
        out.update(beta_residual_deg=math.degrees(math.asin(min(1.0, lam_a / d))), F=f, l=max(l, 0.0))
        if l < 0:
            # Q cannot lie before the curve end: the tangents start at the PC and PT
            out["notes"].append(
                f"l = F - d = {l:.2f} m < 0: no tangent beyond the curve end is needed (beta at the curve "
                f"end {math.degrees(beta_max):.2f} deg, residual {out['beta_residual_deg']:.2f} deg); l taken as 0")
    return out


def composite_quantities(beta_max: float, d: float, gear_width: float, width: float,
                         margin: float, m1: float = DEFAULT_M1) -> dict:
    """ICAO composite fillet: the intermediate point found with a reduced margin M1.

    Returns
    -------
    dict
        ``m1``, ``lambda_allowed_m1 = X/2 - (M1 + T/2)``, ``beta_residual_m1_deg``,
        ``F1``, ``l1`` (distance of the intermediate point beyond the curve end along the
        straight) and ``offset = M - M1`` (how far beyond the straight edge, towards the
        turn centre, the fillet edge passes at that point). ``l1`` is ``None`` when
        ``lambda_allowed_m1 <= 0``.
    """
    lam1 = width / 2.0 - (m1 + gear_width / 2.0)
    out = {"m1": m1, "lambda_allowed_m1": lam1, "beta_residual_m1_deg": None,
           "F1": None, "l1": None, "offset": margin - m1}
    if lam1 > 0:
        f1, l1 = tangent_distance(beta_max, lam1, d)
        out.update(beta_residual_m1_deg=math.degrees(math.asin(min(1.0, lam1 / d))), F1=f1, l1=l1)
    return out


def faa_quantities(d: float, wheelbase: float, radius: float, width: float, gear_width: float,
                   margin: float, a_t: float) -> dict:
    """FAA AC 150/5300-13 (1989) analytic fillet quantities.

    Parameters
    ----------
    d : float
        Cockpit to main gear (CMG), metres.
    wheelbase : float
        Nose gear to main gear w, metres.
    radius, width, gear_width, margin : float
        Centerline radius R, taxiway width W, main gear width u, edge margin M (m).
    a_t : float
        Steering angle A at the PT, radians (from the exact engine, or a chart).

    Returns
    -------
    dict
        ``A_max_deg = asin(d/R)``, ``B_max_deg = atan((w/d) tan A_max)``,
        ``F = sqrt(R^2 + d^2 - 2 R d sin A_max) - u/2 - M`` (fillet radius),
        ``L = d ln(4 d tan(A_t/2) / (W - u - 2M)) - d`` (lead-in length beyond the PT),
        ``A_t_deg`` and ``warnings``. When d >= R there is no steady state (A_max is set
        to 90 degrees); when ``W <= u + 2M``, ``L`` is ``None``.
    """
    warnings = []
    if d < radius:
        a_max = math.asin(d / radius)
    else:
        a_max = math.pi / 2.0
        warnings.append(f"d {d:.2f} m >= R {radius:.2f} m: no steady state on the curve "
                        "(A_max = 90 deg); the nose-wheel steering limit governs")
    b_max = math.atan2(wheelbase * math.sin(a_max), d * math.cos(a_max))
    f = math.sqrt(max(radius**2 + d**2 - 2.0 * radius * d * math.sin(a_max), 0.0)) - gear_width / 2.0 - margin
    if math.degrees(b_max) > FAA_STEERING_WARNING_DEG:
        warnings.append(f"B_max {math.degrees(b_max):.1f} deg exceeds {FAA_STEERING_WARNING_DEG:g} deg "
                        "(FAA design practice: tyre scrubbing)")
    free = width - gear_width - 2.0 * margin
    l_in = None
    if free <= 0:
        warnings.append(f"W {width:g} m <= u + 2M = {gear_width + 2 * margin:g} m: the lead-in length "
                        "is undefined (taxiway too narrow on the straight)")
    elif a_t > 0:
        l_in = d * math.log(4.0 * d * math.tan(a_t / 2.0) / free) - d
        if l_in < 0:
            warnings.append(f"L = {l_in:.2f} m < 0: no lead-in beyond the PT is needed; L taken as 0")
            l_in = 0.0
    if f <= 0:
        warnings.append(f"fillet radius F = {f:.2f} m <= 0: the fillet fills the inside of the curve")
    return {"A_max_deg": math.degrees(a_max), "B_max_deg": math.degrees(b_max), "F": f, "L": l_in,
            "A_t_deg": math.degrees(a_t), "warnings": warnings}


# ------------------------------------------------------------------------------------
# aircraft helpers (duck-typed on dxfturn.aircraft.Aircraft)
# ------------------------------------------------------------------------------------


def _legs(aircraft) -> list[tuple[str, float, float]]:
    """(name, x, y_outer) of every main gear leg; one leg at U when none are given."""
    legs = [(str(g.name), float(g.x), float(g.y_outer)) for g in (getattr(aircraft, "gear_legs", None) or [])]
    if not legs:
        legs = [("main", 0.0, aircraft.main_gear_width / 2.0)]
    return legs


def _tdg_row(aircraft, deflection_deg: float) -> dict | None:
    """The 13A TDG fillet row for the aircraft's TDG, as plain data (or None)."""
    from . import standards

    cls = getattr(aircraft, "classification", None) or {}
    tdg = cls.get("faa_tdg")
    how = "FAA-assigned TDG"
    if not tdg:
        try:
            tdg = standards.faa_tdg(aircraft.main_gear_width, aircraft.cockpit_to_main_gear).value
            how = "TDG computed from MGW and CMG [unverified]"
        except Exception:  # noqa: BLE001 - a missing classification is reported, not fatal
            return None
    try:
        row = standards.tdg_fillet_row(str(tdg), deflection_deg).as_dict()
    except DxfturnError as exc:
        return {"tdg": str(tdg), "error": str(exc)}
    row["label"] = "table values (FAA AC 150/5300-13A TDG fillet tables, feet), not geometry"
    row["tdg_source"] = how
    return row


# ------------------------------------------------------------------------------------
# geometry of one turn
# ------------------------------------------------------------------------------------


def _arc_points(center, radius: float, a0: float, a1: float) -> np.ndarray:
    """Polyline of an arc from polar angle a0 to a1 (signed), chord sagitta <= SAGITTA.

    Chords lie inside the circle, so a fillet edge drawn with them is slightly deeper
    (more paved) than the true arc: the safe side.
    """
    span = abs(a1 - a0)
    if radius <= SAGITTA or span == 0:
        n = 1
    else:
        step = 2.0 * math.acos(max(-1.0, 1.0 - SAGITTA / radius))
        n = max(1, int(math.ceil(span / step)))
    ang = np.linspace(a0, a1, n + 1)
    return np.asarray(center, float) + radius * unit(ang)


def _line_cross(p, u, q, v):
    """Intersection of the lines p + s u and q + t v (None when parallel)."""
    den = u[0] * v[1] - u[1] * v[0]
    if abs(den) < 1e-12:
        return None
    s = ((q[0] - p[0]) * v[1] - (q[1] - p[1]) * v[0]) / den
    return np.asarray(p, float) + s * np.asarray(u, float)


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

    def __post_init__(self):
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

    def polar(self, phi, rho):
        """Point at turn angle ``phi`` after the PC (radians) and distance ``rho`` from O."""
        return self.center + rho * unit(self.theta_pc + self.sign * np.asarray(phi, float))

    def theta(self, phi):
        return self.theta_pc + self.sign * phi

    def phi_of(self, p) -> float:
        """Turn angle (after the PC) of point p, wrapped around the middle of the curve."""
        q = np.asarray(p, float) - self.center
        ang = math.atan2(q[1], q[0])
        mid = self.theta(self.delta / 2.0)
        return float(wrap_angle(self.sign * (ang - mid))) + self.delta / 2.0

    @property
    def e_in(self):
        """Outward radial unit vector at the PC."""
        return unit(self.theta_pc)

    @property
    def e_out(self):
        return unit(self.theta(self.delta))

    @property
    def t_in(self):
        """Direction of travel along the entry straight."""
        return self.sign * unit(self.theta_pc + math.pi / 2.0)

    @property
    def t_out(self):
        return self.sign * unit(self.theta(self.delta) + math.pi / 2.0)

    @property
    def pc(self):
        return self.polar(0.0, self.radius)

    @property
    def pt(self):
        return self.polar(self.delta, self.radius)

    def edge_point(self, end: str, l: float, depth: float = 0.0, outer: bool = False):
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
        outer = _arc_points(self.center, self.radius + half, t0, t1)
        inner = _arc_points(self.center, self.a, t1, t0)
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
            pts.extend(_arc_points(self.center, self.a + inset, self.theta(phi0), self.theta(phi1)))
        else:  # both ends inside the arc and overlapping: a single point
            pts.append(self.polar((phi0 + phi1) / 2.0, self.a + inset))
        if l_exit > 0:
            pts.append(self.edge_point("exit", l_exit, -inset))
        return np.asarray(pts)

    # -- fillet edges -------------------------------------------------------------------
    def _tangent_angle(self, p, r: float, leaving: bool):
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
        (coords, primitives, notes)
            ``primitives`` is a list of ``{"type": "line", "start", "end"}`` and
            ``{"type": "arc", "center", "radius", "start_angle_deg", "end_angle_deg"}``
            (arcs counter-clockwise from start to end, as in DXF).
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
        prims = []

        def line(p, q):
            prims.append({"type": "line", "start": [float(p[0]), float(p[1])],
                          "end": [float(q[0]), float(q[1])]})

        mid = []
        if r == 0.0:
            mid = [self.center.copy()]
        elif phi2 >= phi1:
            mid = list(_arc_points(self.center, r, self.theta(phi1), self.theta(phi2)))
        else:
            # the tangents cross before reaching the arc (short curve, long tangents):
            # the edge is the two tangent lines up to where they meet
            t1 = self.center + r * unit(th1)
            t2 = self.center + r * unit(th2)
            z = _line_cross(a, t1 - a, b, t2 - b)
            mid = [z if z is not None else (t1 + t2) / 2.0]
            notes.append("the two tangents meet before touching the fillet arc: edge is their corner")
        chain = before + [mid[0]]
        for p, q in zip(chain[:-1], chain[1:]):
            line(p, q)
        if r > 0 and len(mid) > 1:
            s, e = (th1, th2) if self.sign > 0 else (th2, th1)
            sd, ed = math.degrees(s) % 360.0, math.degrees(e) % 360.0
            prims.append({"type": "arc", "center": [float(self.center[0]), float(self.center[1])],
                          "radius": r, "start_angle_deg": sd, "end_angle_deg": ed})
        chain = [mid[-1]] + after
        for p, q in zip(chain[:-1], chain[1:]):
            line(p, q)
        coords = np.vstack(before + mid + after)
        return coords, prims, notes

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
    def added_part(fill, reference) -> Polygon:
        """The part of a fill polygon outside the reference taxiway (slivers dropped)."""
        added = fill.difference(reference).buffer(-1e-4).buffer(1e-4)
        return added if not added.is_empty else Polygon()


# ------------------------------------------------------------------------------------
# proof: margins of the outer tyre edges to the pavement boundary
# ------------------------------------------------------------------------------------


@dataclass
class MarginResult:
    """Smallest distance of any outer tyre edge to the pavement boundary.

    Attributes
    ----------
    min_margin : float
        Metres; negative when a tyre edge is off the pavement.
    station : float
        Station of the guideline (of the run that gave it) at the minimum.
    point : (x, y)
        Position of the tyre edge there.
    leg : str
        Gear leg and side, e.g. ``"wing gear, left"``.
    run : str
        ``"forward"`` or ``"reverse"`` (the route travelled the other way).
    """

    min_margin: float
    station: float
    point: tuple
    leg: str
    run: str = "forward"


class MarginProbe:
    """The outer tyre edge tracks of an aircraft over stretches of its motion.

    Parameters
    ----------
    runs : list of (Motion, s0, s1, label) or (Motion, s0, s1, label, flip)
        Motions and the station ranges over which to measure. ``flip = -1`` marks a run
        that turns the other way (the route travelled backwards), whose inner side is
        the other side.
    legs : list of (name, x, y_outer)
        Gear legs; each is taken on both sides (y and -y).
    spacing : float
        Sample spacing in stations; minima are refined between samples.
    only_side : float, optional
        +1 / -1: keep only the left / right tyre edges (times the run's ``flip``): the
        inner side of the turn, for the fast checks inside bisections.
    aircraft : Aircraft, optional
        Needed by :func:`margin_check` (the proof); the fast probes go without.
    """

    def __init__(self, runs, legs, spacing=PROOF_SPACING, only_side=None, aircraft=None):
        self.aircraft = aircraft
        self.only_side = only_side
        self.runs = []
        for run in runs:
            motion, s0, s1, label = run[:4]
            flip = run[4] if len(run) > 4 else 1.0
            names, xs, ys = [], [], []
            for name, x, y in legs:
                for side, sgn in (("left", 1.0), ("right", -1.0)):
                    if only_side is not None and sgn != only_side * flip:
                        continue
                    names.append(f"{name} gear outer wheel edge, {side}")
                    xs.append(x)
                    ys.append(sgn * y)
            xs, ys = np.array(xs), np.array(ys)
            n = max(2, int(math.ceil((s1 - s0) / spacing)) + 1)
            st = np.linspace(s0, s1, n)
            pts = motion.body_points(st, xs, ys)          # (n, k, 2)
            self.runs.append((motion, st, pts, label, xs, ys, names, flip))
        self.all_points = np.concatenate([r[2].reshape(-1, 2) for r in self.runs])
        self._geoms = shapely.points(self.all_points)

    def run_specs(self):
        """The runs as given to the constructor, for building a sibling probe."""
        return [(r[0], float(r[1][0]), float(r[1][-1]), r[3], r[7]) for r in self.runs]

    @staticmethod
    def signed_distance(pavement, boundary, pts, geoms=None) -> np.ndarray:
        """Distance to the pavement boundary, positive inside the pavement."""
        geoms = shapely.points(pts) if geoms is None else geoms
        dist = shapely.distance(boundary, geoms)
        inside = shapely.contains_xy(pavement, pts[:, 0], pts[:, 1])
        return np.where(inside, dist, -dist)

    def sampled_min(self, pavement, boundary=None) -> float:
        """Smallest sampled margin (fast, no refinement)."""
        shapely.prepare(pavement)
        boundary = pavement.boundary if boundary is None else boundary
        return float(np.min(self.signed_distance(pavement, boundary, self.all_points, self._geoms)))


def margin_check(probe: MarginProbe, pavement) -> MarginResult:
    """The proof of a pavement: :func:`dxfturn.checks.gear_margins` (branch and bound, 1 mm).

    Main gear tyre edges only (every leg, both sides), over each run's station range.
    """
    index = checks.PavementIndex(pavement)
    best = None
    for run in probe.runs:
        motion, st, label, flip = run[0], run[1], run[3], run[7]
        side = None if probe.only_side is None else ("left" if probe.only_side * flip > 0 else "right")
        mins, _, _ = checks.gear_margins(motion, probe.aircraft, index, None,
                                         station_range=(float(st[0]), float(st[-1])))
        for key, v in mins.items():
            if key == "overall" or not str(v["part"]).startswith("main gear"):
                continue
            if side is not None and v["side"] != side:
                continue
            if best is None or v["value"] < best.min_margin:
                best = MarginResult(float(v["value"]), float(v["station"]), (float(v["x"]), float(v["y"])),
                                    key, label)
    return best


# ------------------------------------------------------------------------------------
# proposals
# ------------------------------------------------------------------------------------


@dataclass
class FilletProposal:
    """One fillet proposal for one curve, with its proof.

    Attributes
    ----------
    method : str
        ``icao``, ``icao-composite``, ``faa`` or ``exact``.
    side : str
        ``inner`` (towards the turn centre) or ``outer``.
    edge : LineString or None
        The new pavement edge, from the entry straight to the exit straight (local
        metres); ``None`` when the method is not applicable.
    added : Polygon
        The added pavement (fillet polygon outside the reference taxiway).
    quantities : dict
        The method's numbers (metres, degrees).
    verified : bool or None
        The re-sweep keeps every outer tyre edge at least ``M - VERIFY_TOL`` inside the
        pavement; ``None`` when not proved.
    min_margin : float or None
        Smallest tyre-edge-to-pavement-edge distance found by the proof (metres).
    where_short : (station, x, y) or None
        Where the smallest margin occurs, when not verified.
    added_area : float
        m2, relative to the reference taxiway.
    missing_area : float or None
        m2 of the fillet not already paved in the drawing (None without a drawing).
    correction : dict or None
        The smallest change that verifies, when the method falls short.
    notes : list of str
    primitives : list of dict
        The edge as DXF-ready lines and arcs.
    """

    method: str
    edge: LineString | None
    added: Polygon
    quantities: dict
    verified: bool | None = None
    min_margin: float | None = None
    where_short: tuple | None = None
    added_area: float = 0.0
    missing_area: float | None = None
    correction: dict | None = None
    notes: list = field(default_factory=list)
    side: str = "inner"
    primitives: list = field(default_factory=list)
    margin_at: MarginResult | None = None

    def as_dict(self) -> dict:
        """Plain data (geometry as coordinate lists) for the JSON report."""
        corr = None
        if self.correction is not None:
            corr = {k: v for k, v in self.correction.items() if k not in ("edge", "added")}
            corr["edge"] = _coords(self.correction.get("edge"))
        return {
            "method": self.method,
            "side": self.side,
            "quantities": _plain(self.quantities),
            "verified": self.verified,
            "min_margin": self.min_margin,
            "where_short": list(self.where_short) if self.where_short else None,
            "min_margin_at": None if self.margin_at is None else {
                "station": self.margin_at.station, "x": self.margin_at.point[0],
                "y": self.margin_at.point[1], "leg": self.margin_at.leg, "run": self.margin_at.run},
            "added_area": self.added_area,
            "missing_area": self.missing_area,
            "correction": _plain(corr),
            "notes": list(self.notes),
            "edge": _coords(self.edge),
            "primitives": self.primitives,
        }


def _coords(geom):
    """Coordinates of a line (list of [x, y]) or of a multi-line (list of such lists)."""
    if geom is None or geom.is_empty:
        return None
    if hasattr(geom, "geoms"):
        return [_coords(g) for g in geom.geoms]
    return [[float(x), float(y)] for x, y in geom.coords]


def _plain(obj):
    if isinstance(obj, dict):
        return {k: _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    return obj


class _Design:
    """Everything the constructions and proofs of one curve share."""

    def __init__(self, frame: TurnFrame, runs, legs, margin, existing=None, extension=0.0, aircraft=None):
        self.frame = frame
        self.margin = float(margin)
        self.existing = existing
        self.reference = frame.reference_taxiway(extension)
        self.base = existing if existing is not None else self.reference
        self.legs = legs
        # a fillet serves the inner side of its curve: the proof counts those tyre edges
        # (the outer side is the outer proposal's, and the next curve's inner side its own)
        self.probe = MarginProbe(runs, legs, aircraft=aircraft, only_side=frame.sign)
        # fast probe for bisections: inner-side tyre edges only, against the inner edge
        self.inner_probe = MarginProbe(runs, legs, spacing=FAST_SPACING, only_side=frame.sign)
        self.extension = extension
        # the bisections only need the pavement near the inner tyre edges: clipping it
        # LOCAL_WINDOW beyond them keeps every distance below that exact and makes each
        # of the thousands of fast checks cheap on a large airport's pavement
        pts = self.inner_probe.all_points
        lo, hi = pts.min(axis=0) - LOCAL_WINDOW, pts.max(axis=0) + LOCAL_WINDOW
        self.local_base = self.base.intersection(shapely.box(lo[0], lo[1], hi[0], hi[1]))

    # -- building ------------------------------------------------------------------
    def build(self, r, l_entry, l_exit, mids_entry=(), mids_exit=()):
        """(edge coords, added polygon, primitives, notes) for an arc-and-tangent edge."""
        f = self.frame
        before = [f.edge_point("entry", l_entry)] + [f.edge_point("entry", l, dep) for l, dep in mids_entry]
        after = [f.edge_point("exit", l, dep) for l, dep in mids_exit] + [f.edge_point("exit", l_exit)]
        coords, prims, notes = f.fillet_edge(r, before, after)
        fill = f.fill_polygon(coords, l_entry, l_exit)
        return coords, fill, prims, notes

    def pavement(self, fill):
        """Pavement for a proof: the base (existing or reference) united with a fill."""
        if fill is None or fill.is_empty:
            return self.base
        return shapely.union_all([self.base, fill])

    def fast_margin(self, fill) -> float:
        """Sampled smallest margin of the inner-side tyre edges (for bisections; exact
        while below LOCAL_WINDOW, which every margin these bisections compare is)."""
        base = self.local_base
        pav = base if fill is None or fill.is_empty else shapely.union_all([base, fill])
        return self.inner_probe.sampled_min(pav)

    def prove(self, fill) -> MarginResult:
        return margin_check(self.probe, self.pavement(fill))

    def added(self, fill) -> Polygon:
        return TurnFrame.added_part(fill, self.reference)

    # -- proposal ----------------------------------------------------------------------
    def no_fillet(self, method, quantities, notes) -> FilletProposal:
        """A proposal that adds nothing, proved on the pavement as it is."""
        res = self.prove(None)
        verified = res.min_margin >= self.margin - VERIFY_TOL
        return FilletProposal(
            method=method, edge=None, added=Polygon(), quantities=quantities, verified=verified,
            min_margin=res.min_margin,
            where_short=None if verified else (res.station, res.point[0], res.point[1]),
            added_area=0.0, missing_area=None if self.existing is None else 0.0,
            notes=list(notes), margin_at=res)

    def proposal(self, method, r, l_entry, l_exit, quantities, notes, mids_entry=(), mids_exit=(),
                 correct=True):
        try:
            coords, fill, prims, edge_notes = self.build(r, l_entry, l_exit, mids_entry, mids_exit)
        except DxfturnError as exc:
            return self.no_fillet(method, quantities, list(notes) + [f"no fillet edge built: {exc}"])
        res = self.prove(fill)
        added = self.added(fill)
        verified = res.min_margin >= self.margin - VERIFY_TOL
        prop = FilletProposal(
            method=method, edge=LineString(coords), added=added, quantities=quantities,
            verified=verified, min_margin=res.min_margin,
            where_short=None if verified else (res.station, res.point[0], res.point[1]),
            added_area=float(added.area),
            missing_area=None if self.existing is None else float(added.difference(self.existing).area),
            notes=list(notes) + edge_notes, primitives=prims, margin_at=res)
        if not verified:
            prop.notes.append(
                f"falls short: smallest margin {res.min_margin:.3f} m < M {self.margin:g} m "
                f"({res.leg}, station {res.station:.2f}, {res.run} run)")
            if correct:
                prop.correction = self.correction(method, r, l_entry, l_exit, mids_entry, mids_exit)
                if prop.correction is not None:
                    prop.notes.append("correction offered: " + prop.correction["description"])
                else:
                    prop.notes.append("no correction of r or l verifies: see the exact fillet")
        return prop

    def correction(self, method, r, l_entry, l_exit, mids_entry, mids_exit):
        """Smallest verifying change: longer tangents (all distances scaled) or smaller r.

        The bisections use the fast sampled check; the winner is then proved, and if the
        proof finds it short the target is raised by the shortfall and the search redone
        (sampling can only overestimate a minimum).
        """
        # aim at what the proof accepts, less 2 mm for the sampling of the fast check: a
        # handbook arc gives exactly M at its deepest point, so M itself may be out of reach
        target = self.margin - VERIFY_TOL + 0.002
        for _ in range(4):
            out = self._correction(r, l_entry, l_exit, mids_entry, mids_exit, target)
            if out is None or out["verified"]:
                return out
            target += (self.margin - VERIFY_TOL - out["min_margin"]) + 0.001
        return out

    def _correction(self, r, l_entry, l_exit, mids_entry, mids_exit, target):
        f = self.frame
        options = []
        cap = max(0.0, min(f.exit_len, f.entry_len) - f.width)

        def build_scaled(k):
            me = [(l * k, dep) for l, dep in mids_entry]
            mx = [(l * k, dep) for l, dep in mids_exit]
            le = min(l_entry * k, cap)
            lx = min(l_exit * k, cap)
            return self.build(r, le, lx, me, mx), (le, lx)

        def ok_scaled(k):
            (_, fill, _, _), _ = build_scaled(k)
            return self.fast_margin(fill) >= target

        lmax = max(l_entry, l_exit)
        kmax = cap / lmax if lmax > 0 else 1.0
        if kmax > 1.0 and ok_scaled(kmax):
            k = _bisect(ok_scaled, 1.0, kmax, tol=0.01 / lmax)
            (coords, fill, prims, _), (le, lx) = build_scaled(k)
            options.append(("longer tangents", {"l_entry": le, "l_exit": lx, "r": r, "scale": k},
                            coords, fill, prims,
                            f"tangent lengths x{k:.3f} (l_entry {le:.2f} m, l_exit {lx:.2f} m), r kept {r:.2f} m"))

        def ok_r(rr):
            _, fill, _, _ = self.build(rr, l_entry, l_exit, mids_entry, mids_exit)
            return self.fast_margin(fill) >= target

        if r > 0 and ok_r(0.0):
            cut = _bisect(lambda x: ok_r(r - x), 0.0, r, tol=0.01)
            rr = r - cut
            coords, fill, prims, _ = self.build(rr, l_entry, l_exit, mids_entry, mids_exit)
            options.append(("smaller arc radius", {"r": rr, "l_entry": l_entry, "l_exit": l_exit},
                            coords, fill, prims, f"fillet arc radius {rr:.2f} m (was {r:.2f} m), tangents kept"))
        if not options:
            return None
        areas = [self.added(o[3]).area for o in options]
        best = int(np.argmin(areas))
        kind, params, coords, fill, prims, text = options[best]
        added = self.added(fill)
        res = self.prove(fill)
        return {"kind": kind, **params, "description": text + f"; added area {added.area:.1f} m2",
                "min_margin": res.min_margin, "verified": res.min_margin >= self.margin - VERIFY_TOL,
                "added_area": float(added.area), "edge": LineString(coords), "added": added,
                "primitives": prims,
                "alternatives": [{"kind": o[0], "added_area": float(a), **o[1]} for o, a in zip(options, areas)]}


def _bisect(ok, lo, hi, tol):
    """Smallest x in [lo, hi] with ok(x), for ok monotone (False then True); ok(hi) holds."""
    if ok(lo):
        return lo
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if ok(mid):
            hi = mid
        else:
            lo = mid
    return hi


# ------------------------------------------------------------------------------------
# method constructions
# ------------------------------------------------------------------------------------


def _icao_proposal(design: _Design, q: dict, method="icao", comp: dict | None = None):
    notes = list(q.get("notes", []))
    f = design.frame
    if not q["feasible"]:
        notes.append(f"no fillet possible: lambda allowed {q['lambda_allowed']:.3f} m <= 0, the taxiway "
                     f"is too narrow for the aircraft even on the straight; required width "
                     f"{q['required_width']:.2f} m")
        return FilletProposal(method, None, Polygon(), q, None, notes=notes)
    r = q["r"]
    if r >= f.a:
        notes.append(f"no fillet required by the {method} formula: r {r:.2f} m is not inside the curve's "
                     f"inner edge (radius {f.a:.2f} m)")
        return design.no_fillet(method, q, notes)
    if r <= 0:
        notes.append(f"r = {r:.2f} m <= 0: the fillet fills the inside of the curve (corner at the centre)")
        r = 0.0
    l = max(q["l"], 0.0)
    if l > min(f.entry_len, f.exit_len):
        notes.append(f"tangent length l {l:.1f} m is longer than a straight beside the curve")
    mids_e = mids_x = ()
    if comp is not None:
        if comp["l1"] is None or comp["l1"] <= 0:
            notes.append("composite: no intermediate point beyond the curve end (reduced margin M1 already "
                         "met at the curve end); the edge is the plain arc-and-tangent")
        else:
            mids_e = mids_x = ((comp["l1"], comp["offset"]),)
    return design.proposal(method, r, l, l, q, notes, mids_e, mids_x)


def _faa_proposal(design: _Design, q: dict):
    notes = list(q["warnings"])
    if q["L"] is None:
        notes.append("no FAA fillet: the lead-in length is undefined")
        return FilletProposal("faa", None, Polygon(), q, None, notes=notes)
    if q["F"] >= design.frame.a:
        notes.append(f"no fillet required by the FAA formula: F {q['F']:.2f} m is not inside the curve's "
                     f"inner edge (radius {design.frame.a:.2f} m)")
        return design.no_fillet("faa", q, notes)
    r = max(q["F"], 0.0)
    return design.proposal("faa", r, max(q["L"], 0.0), max(q["L"], 0.0), q, notes)


def _exact_proposal(design: _Design, both_directions: bool):
    """The exact fillet: concentric arc and tangents hugging the tyre-edge envelope."""
    f = design.frame
    straight = f.width / 2.0 - max(y for _, _, y in design.legs)
    if straight < design.margin:
        return FilletProposal("exact", None, Polygon(), {"straight_margin": straight}, None, notes=[
            f"no fillet possible: on the straight the outer tyre edges are {straight:.3f} m from the "
            f"edge, less than M {design.margin:g} m; required width "
            f"{2 * (max(y for _, _, y in design.legs) + design.margin):.2f} m"])
    prop = None
    safety = DESIGN_SAFETY
    for _ in range(4):
        prop = _exact_design(design, both_directions, design.margin + safety)
        if prop.verified is not False:
            return prop
        # the fast check sampled past a sharper minimum: design to the shortfall more
        safety += (design.margin - VERIFY_TOL - prop.min_margin) + 0.002
    return prop


def _exact_design(design: _Design, both_directions: bool, m: float):
    """One exact design keeping every sampled inner tyre edge ``m`` from the edge."""
    f = design.frame
    pts = design.inner_probe.all_points
    rel = pts - f.center
    rho = np.hypot(rel[:, 0], rel[:, 1])
    phi = _phis(f, pts)
    # depth of each tyre edge towards O: radial inside the curve's sector, perpendicular
    # to the straight beyond its ends (where a tangent line parallel to the straight
    # is the limit of the construction)
    perp_in = rel @ f.e_in
    perp_out = rel @ f.e_out
    depth = np.where(phi < 0, perp_in, np.where(phi > f.delta, perp_out, rho))
    r0 = float(np.min(depth)) - m
    notes = []
    quantities = {"envelope_min_radius": r0 + m}
    env = _envelope(design)
    quantities["envelope_added_area"] = float(env.area)
    if r0 >= f.a:
        notes.append("no fillet required: every inner tyre edge stays M inside the curve's inner edge")
        return design.proposal("exact", f.a, 0.0, 0.0,
                               {**quantities, "r": f.a, "l_entry": 0.0, "l_exit": 0.0}, notes, correct=False)
    r = max(r0, 0.0)
    cap = max(0.0, min(f.entry_len, f.exit_len) - f.width)
    lo = -0.49 * f.a * f.delta   # the tangent may start inside the curve, on the old edge arc
    target = m

    def ok(r_, le, lx):
        _, fill, _, _ = design.build(r_, le, lx)
        return design.fast_margin(fill) >= target

    # shrink the arc until long tangents verify (they always do unless the arc is too big
    # for the envelope near the tangent points)
    while not ok(r, cap, cap):
        if r <= 0:
            # the tyres pass closer than M to the arc centre itself (tight turns, R < d):
            # no concentric arc can do; pave the envelope itself
            return _envelope_proposal(design, quantities, notes + [
                "no arc-and-tangent edge keeps the margin (the tyre edges pass within M of the "
                "arc centre): the edge is the tyre-edge envelope + M as a polyline"])
        r = max(0.0, r - max(0.05, 0.02 * r))
    l_exit = _bisect(lambda x: ok(r, cap, x), lo, cap, tol=0.01)
    l_entry = _bisect(lambda x: ok(r, x, l_exit), lo, cap, tol=0.01)
    if not both_directions and l_entry < 0:
        notes.append(f"one-way turn: the entry tangent starts {-l_entry:.2f} m inside the curve")
    quantities.update(r=r, l_entry=l_entry, l_exit=l_exit)
    prop = design.proposal("exact", r, l_entry, l_exit, quantities, notes, correct=False)
    prop.notes.append(f"theoretical minimum (tyre-edge envelope + M) adds {env.area:.1f} m2; this "
                      f"constructible edge adds {prop.added_area:.1f} m2")
    return prop


def _envelope_proposal(design: _Design, quantities: dict, notes: list) -> FilletProposal:
    """Fallback exact fillet: the disc-union envelope itself, grown 2 cm, simplified 1 cm."""
    parts = [LineString(run[2][:, k, :]).buffer(design.margin + DESIGN_SAFETY, quad_segs=16)
             for run in design.inner_probe.runs for k in range(run[2].shape[1])]
    need = shapely.union_all(parts)
    # holes of the envelope (pockets the tyres never approach) are paved too: a fillet is
    # one piece of pavement
    polys = [Polygon(g.exterior) for g in getattr(need, "geoms", [need]) if g.geom_type == "Polygon"]
    fill = shapely.union_all(polys).buffer(0.02).simplify(0.01)
    added = design.added(fill)
    res = design.prove(fill)
    ok = res.min_margin >= design.margin - VERIFY_TOL
    edge = shapely.line_merge(added.boundary) if not added.is_empty else None
    if edge is not None and edge.geom_type != "LineString":
        edge = max(getattr(edge, "geoms", [edge]), key=lambda g: g.length)
    return FilletProposal(
        "exact", edge, added, {**quantities, "r": None, "l_entry": None, "l_exit": None, "polyline": True},
        ok, res.min_margin, where_short=None if ok else (res.station, res.point[0], res.point[1]),
        added_area=float(added.area),
        missing_area=None if design.existing is None else float(added.difference(design.existing).area),
        notes=list(notes), margin_at=res,
        primitives=[] if edge is None else [
            {"type": "polyline", "points": [[float(x), float(y)] for x, y in edge.coords]}])


def _phis(f: TurnFrame, pts) -> np.ndarray:
    rel = pts - f.center
    ang = np.arctan2(rel[:, 1], rel[:, 0])
    mid = f.theta(f.delta / 2.0)
    return wrap_angle(f.sign * (ang - mid)) + f.delta / 2.0


def _envelope(design: _Design):
    """Theoretical minimum added pavement: union of M-discs along the inner tyre edges.

    The disc union (Minkowski sum of each track with a disc of radius M) is the exact
    region the margin requires, including the sideways slip of legs ahead of or behind
    U; its part outside the reference taxiway is the least pavement any fillet can add.
    """
    parts = []
    for run in design.inner_probe.runs:
        pts = run[2]
        for k in range(pts.shape[1]):
            parts.append(LineString(pts[:, k, :]).buffer(design.margin, quad_segs=16))
    req = shapely.union_all(parts)
    return req.difference(design.reference)


def _outer_proposal(design: _Design) -> FilletProposal:
    """Outer side of the curve: is widening needed, and if so the envelope polygon.

    With the datum point on the guideline the main gear cuts inside the turn, so the
    outer edge normally needs nothing; when it does (an outward guideline offset, say),
    the proposal is the tyre-edge envelope + M itself as a polyline polygon, which is
    constructible but not arc-and-tangent.
    """
    f = design.frame
    straight = f.width / 2.0 - max(y for _, _, y in design.legs)
    if straight < design.margin:
        return FilletProposal("exact", None, Polygon(), {"straight_margin": straight}, None, side="outer",
                              notes=["outer side: no widening proposed, the taxiway is too narrow on the straight"])
    outer = MarginProbe(design.probe.run_specs(), design.legs, only_side=-f.sign, aircraft=design.probe.aircraft)
    pav = design.base
    shapely.prepare(pav)
    low = float(np.min(MarginProbe.signed_distance(pav, pav.boundary, outer.all_points)))
    q = {"outer_min_margin_without_widening": low}
    if low >= design.margin - VERIFY_TOL:
        return FilletProposal("exact", None, Polygon(), q, True, low, side="outer", notes=[
            f"outer side: no widening needed (smallest outer-side tyre edge margin {low:.3f} m)"])
    parts = [LineString(run[2][:, k, :]).buffer(design.margin + DESIGN_SAFETY, quad_segs=16)
             for run in outer.runs for k in range(run[2].shape[1])]
    need = shapely.union_all(parts).difference(design.base)
    # grow by 2 cm then simplify by 1 cm: the polyline still contains the envelope
    fill = need.buffer(0.02).simplify(0.01)
    added = design.added(fill)
    res = margin_check(outer, design.pavement(fill))
    ok = res.min_margin >= design.margin - VERIFY_TOL
    return FilletProposal(
        "exact", added.boundary if not added.is_empty else None, added, q, ok, res.min_margin,
        where_short=None if ok else (res.station, res.point[0], res.point[1]),
        added_area=float(added.area),
        missing_area=None if design.existing is None else float(added.difference(design.existing).area),
        notes=["outer side widening: tyre-edge envelope + M as a polyline polygon"], side="outer",
        margin_at=res)


# ------------------------------------------------------------------------------------
# public API
# ------------------------------------------------------------------------------------


def frame_from_curve(guideline, curve, width: float, centerline=None, entry_straight: float = 0.0) -> TurnFrame | None:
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


def fitted_frame(guideline, curve, width: float, entry_straight: float = 0.0) -> TurnFrame | None:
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


def curve_quantities(sweep: Sweep, curve, width: float, margin: float, m1: float = DEFAULT_M1) -> dict:
    """Every handbook number for one curve, from the exact engine.

    Returns
    -------
    dict
        Blocks ``motion`` (exact values on the drawn radius), ``icao``, ``composite``,
        ``faa`` and ``tdg_table``, plus ``notes``.
    """
    ac = sweep.aircraft
    d = sweep.motion.d
    gear = float(ac.main_gear_width)
    wheelbase = float(ac.nose_gear_to_main_gear)
    radius = curve.radius
    notes = []
    limit = getattr(ac, "max_steering_angle", None)
    motion = {
        "datum_length": d, "radius": radius, "deflection_deg": curve.deflection_deg,
        "direction": curve.direction,
        "lambda_max": curve.lambda_max,
        "lambda_max_after_curve_end": curve.lambda_max_station - curve.station_end,
        # unsigned: a right turn is the mirror image of a left one
        "beta_max_deg": abs(curve.beta_end_deg),
        "max_nose_steering_deg": curve.max_nose_steering_deg,
        "steering_limit_deg": limit,
        "steering_exceeded": [],
    }
    if limit is not None and curve.max_nose_steering_deg > limit:
        # the same stretches the route's steering check reports, over this curve and exit
        _, found, _ = checks.steering_checks(sweep.motion, ac, station_range=(
            curve.station_start, max(curve.exit_end, curve.station_start + 1e-9)))
        spans = [(v.station_start, v.station_end) for v in found if v.severity == "violation"]
        motion["steering_exceeded"] = spans
        notes.append(f"nose-wheel steering reaches {curve.max_nose_steering_deg:.1f} deg, above the "
                     f"aircraft's maximum {limit:g} deg, between stations "
                     + ", ".join(f"{a:.1f}-{b:.1f}" for a, b in spans)
                     + ": this guideline cannot be flown as drawn")
    out = {"motion": motion, "notes": notes}
    if radius is None:
        notes.append(curve.note or "curve has no radius")
        return out
    beta_end = math.radians(abs(curve.beta_end_deg))
    lam, beta = curve.lambda_max, beta_end
    icao_notes = []
    if radius < d:
        # Doc 9157: if d > R use R/d = 1 (the charts stop there); evaluate the chart
        # quantities exactly on a turn of radius d with the same deflection
        ref = Sweep(turn(d, curve.deflection_deg, 2.0 * d, 12.0 * d), ac, sweep.guide)
        c1 = ref.curves[0]
        lam, beta = c1.lambda_max, math.radians(abs(c1.beta_end_deg))
        icao_notes.append(f"R/d = {radius / d:.3f} < 1: lambda_max {lam:.2f} m and beta_max "
                          f"{math.degrees(beta):.2f} deg taken at R/d = 1 (Doc 9157); on the drawn radius "
                          f"they are {curve.lambda_max:.2f} m and {math.degrees(beta_end):.2f} deg")
    icao = icao_quantities(lam, beta, d, radius, gear, width, margin)
    icao["R_over_d"] = radius / d
    icao["rule_R_over_d"] = "R/d = 1 used (Doc 9157)" if radius < d else "not needed (R >= d)"
    icao["notes"] = icao_notes + icao["notes"]
    out["icao"] = icao
    out["composite"] = composite_quantities(beta, d, gear, width, margin, m1)
    out["faa"] = faa_quantities(d, wheelbase, radius, width, gear, margin, beta_end)
    if sweep.guide != "cockpit":
        out["faa"]["warnings"].append("the FAA method assumes the cockpit over the centerline; "
                                      f"d here is the {sweep.guide} datum length")
    out["tdg_table"] = _tdg_row(ac, curve.deflection_deg)
    return out


def propose(sweep: Sweep, curve, width: float, margin: float, methods=METHODS, m1: float = DEFAULT_M1,
            pavement=None, sides=("inner",), both_directions: bool = False,
            quantities: dict | None = None) -> list[FilletProposal]:
    """Fillet proposals for one curve of a swept route, each proved by re-sweeping.

    Parameters
    ----------
    sweep : Sweep
        The aircraft swept along the route; its motion is the one proved.
    curve : CurveInfo
        One of ``sweep.curves``.
    width, margin : float
        Taxiway width X and gear edge margin M, metres.
    methods : iterable of str
        Any of :data:`METHODS`.
    m1 : float
        Reduced margin of the composite fillet.
    pavement : shapely geometry, optional
        The drawing's existing pavement (local metres). Without it the proof uses the
        reference taxiway (see the module docstring).
    sides : iterable of {"inner", "outer"}
        ``outer`` adds a check (and if needed an envelope widening) of the outer edge.
    both_directions : bool
        Two-way taxiway: the exact fillet must also serve the route travelled backwards,
        and every proof re-sweeps both ways. The handbook fillets are symmetric anyway.
    quantities : dict, optional
        :func:`curve_quantities` result when already computed.

    Returns
    -------
    list of FilletProposal
        In the order of ``methods`` (then the outer side, when asked).
    """
    methods = [m.lower() for m in methods]
    bad = [m for m in methods if m not in METHODS]
    if bad:
        raise DxfturnError(f"unknown fillet method {bad[0]!r}; use one of {', '.join(METHODS)}")
    prev_end = max([c.station_end for c in sweep.curves if c.station_end <= curve.station_start] or [0.0])
    frame = frame_from_curve(sweep.guideline, curve, width, sweep.centerline, curve.station_start - prev_end)
    fitted = frame is not None and (curve.compound or abs(frame.radius - curve.radius) > 1e-9)
    if fitted:
        # the handbook formulae take the idealised arc's radius; the proof still uses
        # the motion on the curve as drawn
        quantities = curve_quantities(sweep, replace(curve, radius=frame.radius), width, margin, m1)
        quantities["notes"].append(
            f"curve not drawn as one arc: fillets built on an idealised arc R {frame.radius:.2f} m tangent "
            "to the straights either side and passing the drawn curve's apex; proofs use the drawn curve")
    q = quantities or curve_quantities(sweep, curve, width, margin, m1)
    if frame is None or "icao" not in q:
        why = ("fillet constructions need a curve drawn as one circular arc between straights"
               + (f" ({curve.note})" if curve.note else ""))
        return [FilletProposal(m, None, Polygon(), {}, None, notes=[why]) for m in methods]
    d = sweep.motion.d
    # the first datum length of a run is the aircraft still entering the route (its main
    # gear behind the first station): not the fillet's business, so proofs start after it
    runs = [(sweep.motion, max(curve.station_start, min(d, curve.exit_end)), curve.exit_end, "forward")]
    if both_directions:
        rev = Motion(sweep.guideline.reversed(), d)
        length = sweep.guideline.length
        r0, r1 = length - curve.station_end, length - prev_end
        runs.append((rev, max(r0, min(d, r1)), r1, "reverse", -1.0))
    design = _Design(frame, runs, _legs(sweep.aircraft), margin, pavement, extension=d + width,
                     aircraft=sweep.aircraft)
    out = []
    for m in methods:
        if m == "icao":
            out.append(_icao_proposal(design, q["icao"]))
        elif m == "icao-composite":
            out.append(_icao_proposal(design, {**q["icao"], **q["composite"]}, "icao-composite", q["composite"]))
        elif m == "faa":
            out.append(_faa_proposal(design, {**q["faa"], "tdg_table": q.get("tdg_table")}))
        else:
            out.append(_exact_proposal(design, both_directions))
    for p in out:
        p.notes.extend(q["notes"])
        p.quantities = {**p.quantities, "design_radius": frame.radius}
    if "outer" in sides:
        out.append(_outer_proposal(design))
    return out


def _units_factor(units: str) -> float:
    key = str(units).strip().lower()
    if key in ("m", "metre", "metres", "meter", "meters"):
        return 1.0
    if key in ("ft", "foot", "feet"):
        return FT
    raise DxfturnError(f"unknown units {units!r}; use 'm' or 'ft'")


def calculate(aircraft, angle_deg: float, radius: float, width: float, margin: float | None = None,
              method: str = "all", guide: str = "cockpit", standard: str = "icao",
              m1: float = DEFAULT_M1, left: bool = True, units: str = "m",
              both_directions: bool = False, sides=("inner",), geometry: bool = True,
              keep_geometry: bool = False) -> dict:
    """Fillet calculator for a textbook turn, without a drawing.

    The turn is straight - arc of radius R and change of direction ``angle_deg`` -
    straight, with straights long enough for the aircraft to settle; the aircraft starts
    aligned on the entry centerline.

    Parameters
    ----------
    aircraft : Aircraft
    angle_deg : float
        Change of direction Delta, degrees.
    radius, width : float
        Centerline radius R and taxiway width X, in ``units``.
    margin : float, optional
        Gear edge margin M in ``units``; default ``standards.gear_margin(aircraft,
        standard, on_curve=True)``, whose provenance goes in ``margin_source``.
    method : str
        ``"all"`` or one of :data:`METHODS`.
    guide : {"cockpit", "nose"}
    standard : str
        For the default margin.
    m1 : float
        Composite reduced margin, in ``units``.
    left : bool
        Turn direction (a right turn is the mirror image: same numbers).
    units : {"m", "ft"}
        Units of the lengths given. Results are always metres and degrees.
    both_directions : bool
        Two-way taxiway (see :func:`propose`).
    sides : iterable of {"inner", "outer"}
    geometry : bool
        False: numbers only, no construction and no proof (fast).
    keep_geometry : bool
        Also return the :class:`FilletProposal` objects (shapely geometry, not plain
        data) under ``"_proposals"``; leave False for JSON.

    Returns
    -------
    dict
        ``inputs``, ``aircraft``, ``margin_source``, ``motion``, ``icao``, ``composite``,
        ``faa``, ``tdg_table``, ``exact`` (each method block holds its ``proposal``
        when ``geometry``), ``notes``. Metres and degrees.
    """
    k = _units_factor(units)
    radius, width, m1 = radius * k, width * k, m1 * k
    if radius <= 0 or width <= 0 or not (0 < angle_deg <= 360):
        raise DxfturnError("radius and width must be positive and the angle in (0, 360] degrees")
    if margin is None:
        from . import standards

        sv = standards.gear_margin(aircraft, standard, on_curve=True)
        margin = float(sv.value)
        margin_source = sv.as_dict()
    else:
        margin = float(margin) * k
        margin_source = {"value": margin, "unit": "m", "provenance": {"rule": "given by the user"}}
    methods = list(METHODS) if method in (None, "all") else [method.lower()]
    d = aircraft.datum_length(guide)
    # settle the straights' length: long enough for the tangent points and the decay of
    # the deviation below what the straight allows
    probe = Sweep(turn(radius, angle_deg, 2.0 * d, 6.0 * d, left), aircraft, guide)
    q0 = curve_quantities(probe, probe.curves[0], width, margin, m1)
    need = [6.0 * d, 60.0]
    if "icao" in q0 and q0["icao"]["F"] is not None:
        need.append(q0["icao"]["F"] + 2.0 * d + width)
    if "faa" in q0 and q0["faa"]["L"] is not None:
        need.append(q0["faa"]["L"] + 3.0 * d + width)
    lead = min(max(need), 40.0 * d)
    g = turn(radius, angle_deg, lead, lead, left)
    sweep = Sweep(g, aircraft, guide)
    curve = sweep.curves[0]
    q = curve_quantities(sweep, curve, width, margin, m1)
    result = {
        "inputs": {"angle_deg": angle_deg, "radius": radius, "width": width, "margin": margin, "m1": m1,
                   "guide": guide, "standard": standard, "direction": "left" if left else "right",
                   "both_directions": both_directions, "units": "m", "input_units": units},
        "aircraft": {"name": getattr(aircraft, "name", "?"), "datum_length": d,
                     "main_gear_width": aircraft.main_gear_width,
                     "nose_gear_to_main_gear": aircraft.nose_gear_to_main_gear,
                     "max_steering_angle": getattr(aircraft, "max_steering_angle", None),
                     "gear_legs": [{"name": n, "x": x, "y_outer": y} for n, x, y in _legs(aircraft)]},
        "margin_source": margin_source,
        "motion": q["motion"],
        "notes": list(q["notes"]),
        "definitions": {
            "added_area": "fillet area outside the reference taxiway: straight strips of width X on "
                          "the entry and exit straights and the arc strip of width X (inner edge "
                          "radius R - X/2)",
            "margin": "smallest distance from any outer main wheel edge (every leg, both sides) to "
                      "the pavement edge over the curve and its exit, by re-sweeping",
            "verified": f"min_margin >= M - {VERIFY_TOL * 1000:g} mm",
        },
    }
    # result blocks are named like the methods (and the drawing report's fillet keys)
    for key in methods:
        source = "composite" if key == "icao-composite" else key
        if key == "exact":
            result["exact"] = {"lambda_max": q["motion"]["lambda_max"], "beta_max_deg": q["motion"]["beta_max_deg"]}
        elif source in q:
            result[key] = _plain({kk: vv for kk, vv in q[source].items()})
            if key == "icao-composite":
                result[key]["lambda_max"] = q["icao"]["lambda_max"]
                result[key]["r"] = q["icao"]["r"]
                result[key]["l"] = q["icao"]["l"]
    if "faa" in methods or method in (None, "all"):
        result["tdg_table"] = q.get("tdg_table")
    if geometry and "icao" in q:
        props = propose(sweep, curve, width, margin, methods, m1, None, sides, both_directions, q)
        for p in props:
            key = "outer" if p.side == "outer" else p.method
            result.setdefault(key, {})["proposal"] = p.as_dict()
        if keep_geometry:
            result["_proposals"] = props
            frame = frame_from_curve(sweep.guideline, curve, width)
            result["_context"] = {"sweep": sweep, "curve": curve, "frame": frame,
                                  "reference": frame.reference_taxiway(d + width)}
    return result


def _fmt(v, nd=2):
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)):
        return f"{v:.{nd}f}"
    return str(v)


def format_table(result: dict) -> str:
    """A plain-text summary of a :func:`calculate` result for the terminal."""
    inp, ac = result["inputs"], result["aircraft"]
    lines = [f"{ac['name']}: {inp['direction']} turn {inp['angle_deg']:g} deg, R {inp['radius']:.2f} m, "
             f"taxiway {inp['width']:.2f} m, M {inp['margin']:.2f} m, guide {inp['guide']} "
             f"(d {ac['datum_length']:.3f} m, T {ac['main_gear_width']:.3f} m)"]
    src = result["margin_source"].get("provenance", {})
    lines.append(f"  margin M from: {src.get('source', src.get('rule', '?'))} {src.get('row', '')}".rstrip())
    mo = result["motion"]
    lines.append(f"  exact motion: lambda_max {mo['lambda_max']:.3f} m ({mo['lambda_max_after_curve_end']:.1f} m "
                 f"after the curve end), beta at curve end {mo['beta_max_deg']:.2f} deg, max nose steering "
                 f"{mo['max_nose_steering_deg']:.1f} deg")
    rows = []
    if "icao" in result and "r" in result["icao"]:
        i = result["icao"]
        rows += [("ICAO arc-and-tangent", ""), ("  lambda_max (m)", _fmt(i["lambda_max"], 3)),
                 ("  r (m)", _fmt(i["r"])), ("  lambda allowed (m)", _fmt(i["lambda_allowed"], 3)),
                 ("  beta_max (deg)", _fmt(i["beta_max_deg"])),
                 ("  beta residual (deg)", _fmt(i["beta_residual_deg"], 3)),
                 ("  F (m)", _fmt(i["F"])), ("  l (m)", _fmt(i["l"]))]
        if not i["feasible"]:
            rows.append(("  required width (m)", _fmt(i["required_width"])))
    if "icao-composite" in result and "l1" in result["icao-composite"]:
        c = result["icao-composite"]
        rows += [("ICAO composite", ""), ("  M1 (m)", _fmt(c["m1"])),
                 ("  lambda allowed M1 (m)", _fmt(c["lambda_allowed_m1"], 3)),
                 ("  beta residual M1 (deg)", _fmt(c["beta_residual_m1_deg"])),
                 ("  intermediate point l1 (m)", _fmt(c["l1"])), ("  offset M - M1 (m)", _fmt(c["offset"]))]
    if "faa" in result and "A_max_deg" in result["faa"]:
        f = result["faa"]
        rows += [("FAA analytic (1989)", ""), ("  A_max (deg)", _fmt(f["A_max_deg"])),
                 ("  B_max (deg)", _fmt(f["B_max_deg"])), ("  A_t (deg)", _fmt(f["A_t_deg"])),
                 ("  F fillet radius (m)", _fmt(f["F"])), ("  L lead-in (m)", _fmt(f["L"]))]
    if "exact" in result and "proposal" in result["exact"]:
        e = result["exact"]["proposal"]["quantities"]
        rows += [("Exact fillet", ""), ("  arc radius (m)", _fmt(e.get("r"))),
                 ("  tangent start, entry (m)", _fmt(e.get("l_entry"))),
                 ("  tangent start, exit (m)", _fmt(e.get("l_exit"))),
                 ("  envelope area (m2)", _fmt(e.get("envelope_added_area"), 1))]
    width = max(len(a) for a, _ in rows) if rows else 0
    lines += [f"  {a.ljust(width)}  {b}" for a, b in rows]
    proofs = []
    for key, label in (("icao", "icao"), ("icao-composite", "icao-composite"), ("faa", "faa"),
                       ("exact", "exact"), ("outer", "outer side")):
        p = result.get(key, {}).get("proposal")
        if p is None:
            continue
        mm = "-" if p["min_margin"] is None else f"{p['min_margin']:.3f}"
        v = {True: "verified", False: "SHORT", None: "not proved"}[p["verified"]]
        proofs.append(f"  {label:15s} {v:10s} min margin {mm:>7s} m  added {p['added_area']:8.1f} m2")
        if p["correction"]:
            proofs.append(f"  {'':15s} correction: {p['correction']['description']}")
    if proofs:
        lines.append("  proof (re-sweep):")
        lines += proofs
    tdg = result.get("tdg_table")
    if tdg and "values_ft" in tdg:
        vals = ", ".join(f"{k} {v:g}" for k, v in tdg["values_ft"].items() if v is not None)
        lines.append(f"  FAA 13A TDG {tdg['table_group']} table, Delta {tdg['table_deflection_deg']} deg "
                     f"(table values, ft): {vals}")
    notes = list(result.get("notes", []))
    for key in ("icao", "faa"):
        notes += result.get(key, {}).get("notes", []) if key == "icao" else result.get(key, {}).get("warnings", [])
    for n in dict.fromkeys(notes):
        lines.append(f"  note: {n}")
    return "\n".join(lines)
