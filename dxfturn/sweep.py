"""Sweeping an aircraft along a guideline: tracks, curve table, swept envelope.

Everything is rigid-body geometry on top of :class:`dxfturn.kinematics.Motion`, so
each track point is exact at its station; the step only sets how densely tracks are
drawn. Maxima (deviation, steering) are refined between samples.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely

from .extrema import intervals_above, refine_max
from .geometry import Arc, Curve, Guideline, wrap_angle
from .kinematics import Motion

#: Heading change between drawn samples, at most (radians); keeps tracks smooth.
MAX_HEADING_STEP = math.radians(1.0)


@dataclass
class Track:
    """The path of one aircraft point (or its margin offset) along the route.

    Attributes
    ----------
    key : str
        Layer template key: ``nose_gear``, ``main_gear_centre``, ``main_gear_outer``,
        ``main_gear_legs``, ``wingtip``, ``stabiliser``, ``gear_margin``,
        ``wingtip_clearance``.
    name : str
        What a designer reads, e.g. "outer main wheel, left".
    side : str
        "left", "right" or "".
    points : (n, 2) array, local metres.
    """

    key: str
    name: str
    side: str
    points: np.ndarray


@dataclass
class CurveInfo:
    """One curve of a route and what the aircraft does on it.

    A curve is a run of tangent arcs (or numeric curve segments) turning the same
    way; a vertex drawn without an arc is a curve with ``radius=None``.
    """

    index: int
    station_start: float
    station_end: float
    radius: float | None
    deflection_deg: float
    direction: str                  # "left" | "right"
    segments: tuple                 # indices into guideline.segments
    exit_end: float                 # end of the exit stretch used for lambda_max
    lambda_max: float = float("nan")
    lambda_max_station: float = float("nan")
    beta_end_deg: float = float("nan")
    max_nose_steering_deg: float = float("nan")
    compound: bool = False
    note: str = ""


def _curves(guideline: Guideline) -> list[CurveInfo]:
    """Group a guideline's segments into curves, with the exit stretch of each."""
    segs = guideline.segments
    kinks = {k.index: k for k in guideline.kinks}
    found = []
    i = 0
    while i < len(segs):
        if i in kinks:
            k = kinks[i]
            found.append(dict(start=k.station, end=k.station, segs=(i,), radius=None,
                              turn=k.angle))
        seg = segs[i]
        if isinstance(seg, (Arc, Curve)):
            run = [i]
            turn = _turn(seg)
            j = i + 1
            while j < len(segs) and j not in kinks and isinstance(segs[j], (Arc, Curve)) \
                    and np.sign(_turn(segs[j])) == np.sign(turn):
                run.append(j)
                turn += _turn(segs[j])
                j += 1
            radii = [_min_radius(segs[r]) for r in run]
            found.append(dict(start=float(guideline.starts[i]),
                              end=float(guideline.starts[run[-1]] + segs[run[-1]].length),
                              segs=tuple(run), radius=min(radii), turn=turn,
                              compound=len(set(np.round(radii, 6))) > 1))
            i = j
        else:
            i += 1
    out = []
    for n, c in enumerate(found):
        exit_end = found[n + 1]["start"] if n + 1 < len(found) else guideline.length
        info = CurveInfo(
            index=n, station_start=c["start"], station_end=c["end"], radius=c["radius"],
            deflection_deg=abs(math.degrees(c["turn"])),
            direction="left" if c["turn"] > 0 else "right", segments=c["segs"],
            exit_end=exit_end, compound=c.get("compound", False))
        if c["radius"] is None:
            info.note = ("vertex drawn without an arc: the turn has no radius, so the "
                         "aircraft pivots on the spot; draw the curve as an arc")
        out.append(info)
    return out


def _turn(seg) -> float:
    if isinstance(seg, Arc):
        return seg.sweep
    return float(seg.phi[-1] - seg.phi[0])


def _min_radius(seg) -> float:
    if isinstance(seg, Arc):
        return seg.radius
    kmax = float(np.max(np.abs(seg.kappa)))
    return math.inf if kmax == 0 else 1.0 / kmax


class Sweep:
    """An aircraft swept along a guideline.

    Parameters
    ----------
    guideline : Guideline
        The path of the datum point (already offset for ``--guide-offset``).
    aircraft : Aircraft
    guide : {"cockpit", "nose"}
        Which aircraft point follows the guideline.
    step : float
        Drawing density in metres (never changes a value).
    margin, clearance : float, optional
        Gear edge margin M and wingtip clearance C, for the offset tracks.
    centerline : Guideline, optional
        The drawn centerline, for deviations when the guideline is an offset of it.
    """

    def __init__(self, guideline, aircraft, guide="cockpit", step=1.0, margin=None,
                 clearance=None, centerline=None, beta0=0.0):
        self.guideline = guideline
        self.centerline = centerline or guideline
        self.aircraft = aircraft
        self.guide = guide
        self.step = float(step)
        self.margin = margin
        self.clearance = clearance
        self.motion = Motion(guideline, aircraft.datum_length(guide), beta0)
        self.wheelbase = aircraft.nose_gear_to_main_gear
        # nose gear body x: with the cockpit guided, U is the origin and the nose gear is w ahead
        self.stations = self._drawing_stations()
        self.curves = _curves(guideline)
        for c in self.curves:
            self._measure_curve(c)

    # -- sampling ---------------------------------------------------------------
    def _drawing_stations(self):
        base = self.guideline.drawing_stations(self.step)
        # add stations where the heading changes fast (tight turns at a coarse step)
        psi = self.motion.heading(base)
        dpsi = np.abs(np.diff(psi))
        extra = []
        for i in np.nonzero(dpsi > MAX_HEADING_STEP)[0]:
            n = int(math.ceil(dpsi[i] / MAX_HEADING_STEP))
            extra.append(np.linspace(base[i], base[i + 1], n + 1)[1:-1])
        return np.unique(np.concatenate([base, *extra])) if extra else base

    def dense_stations(self, spacing=0.5):
        """Stations at most ``spacing`` apart (and 1 degree of heading), for measuring."""
        if self.step <= spacing:
            return self.stations
        parts = [np.linspace(a, b, max(2, int(math.ceil((b - a) / spacing)) + 1))
                 for a, b in zip(self.stations[:-1], self.stations[1:])]
        return np.unique(np.concatenate(parts))

    # -- per-curve figures ------------------------------------------------------
    def _deviation_fn(self, curve):
        first = max(curve.segments[0] - 1, 0)
        last_station = min(curve.exit_end, self.guideline.length)
        last, _ = self.guideline.locate(np.array([last_station]))
        last = int(last[0])

        def lam(s):
            u, _ = self.motion.pose(s)
            return self.guideline.distance(u, first, last)
        return lam

    def _measure_curve(self, c: CurveInfo):
        lam = self._deviation_fn(c)
        a, b = c.station_start, max(c.exit_end, c.station_start + 1e-9)
        grid = np.linspace(a, b, max(3, int(math.ceil((b - a) / 0.5)) + 1))
        c.lambda_max_station, c.lambda_max = refine_max(lam, grid)
        c.beta_end_deg = math.degrees(float(self.motion.beta(np.array([c.station_end]))[0]))
        if c.radius is None:
            # at a sharp vertex beta jumps there: report the value just after the jump
            c.beta_end_deg = math.degrees(float(self.motion.beta(np.array([c.station_end + 1e-9]))[0]))
        steer = lambda s: np.abs(self.nose_steering_deg(s))  # noqa: E731
        _, c.max_nose_steering_deg = refine_max(steer, grid)

    # -- steering -----------------------------------------------------------------
    def nose_steering_deg(self, s):
        """Nose-wheel steering angle (degrees, + left) at stations ``s``."""
        return np.degrees(self.motion.nose_steering(s, self.wheelbase))

    def max_nose_steering(self):
        """(station, |angle| in degrees) of the largest nose-wheel steering angle."""
        f = lambda s: np.abs(self.nose_steering_deg(s))  # noqa: E731
        return refine_max(f, self.dense_stations())

    def steering_exceeded(self, limit_deg: float):
        """Station intervals where |nose-wheel steering| exceeds ``limit_deg``."""
        f = lambda s: np.abs(self.nose_steering_deg(s))  # noqa: E731
        grid = self.dense_stations()
        return intervals_above(f, grid, f(grid), limit_deg)

    # -- tracks -------------------------------------------------------------------
    def track(self, x, y, stations=None):
        """Drawing positions of body point (x, y) at the drawing stations."""
        return self.motion.body_points(self.stations if stations is None else stations, x, y)

    def tracks(self) -> list[Track]:
        """Every track a designer gets in the drawing, in local metres."""
        ac = self.aircraft
        out = [Track("nose_gear", "nose gear", "", self.track(ac.nose_gear_to_main_gear, 0.0)),
               Track("main_gear_centre", "main gear centre", "", self.track(0.0, 0.0))]
        outer = max(ac.gear_legs, key=lambda g: g.y_outer)
        for side, sgn in (("left", 1.0), ("right", -1.0)):
            out.append(Track("main_gear_outer", f"outer main wheel, {side}", side,
                             self.track(outer.x, sgn * outer.y_outer)))
            if len(ac.gear_legs) > 1:
                for leg in ac.gear_legs:
                    out.append(Track("main_gear_legs", f"{leg.name} gear outer wheel, {side}", side,
                                     self.track(leg.x, sgn * leg.y_outer)))
            out.append(Track("wingtip", f"wingtip, {side}", side, self.track(ac.wingtip[0], sgn * ac.wingtip[1])))
            out.append(Track("stabiliser", f"horizontal stabiliser tip, {side}", side,
                             self.track(ac.stabiliser_tip[0], sgn * ac.stabiliser_tip[1])))
            if self.margin is not None:
                # main gear points move along the aircraft axis (no side slip), so the
                # sideways body offset is the true normal offset of the wheel track
                for leg in ac.gear_legs:
                    out.append(Track("gear_margin", f"{leg.name} gear edge margin {self.margin:g} m, {side}",
                                     side, self.track(leg.x, sgn * (leg.y_outer + self.margin))))
            if self.clearance is not None:
                tip = self.track(ac.wingtip[0], sgn * ac.wingtip[1])
                out.append(Track("wingtip_clearance", f"wingtip clearance {self.clearance:g} m, {side}",
                                 side, normal_offset(tip, sgn * self.clearance)))
        return out

    # -- envelope and snapshots -------------------------------------------------------
    def outline_at(self, stations):
        """Aircraft plan outlines (list of (m, 2) arrays) at ``stations``."""
        ol = np.asarray(self.aircraft.outline, dtype=float)
        pts = self.motion.body_points(np.atleast_1d(stations), ol[:, 0], ol[:, 1])
        return list(pts)

    def envelope(self, spacing=0.5):
        """The area swept by the whole plan outline, as a shapely Polygon.

        Outlines placed at most ``spacing`` metres (and 1 degree) apart overlap, so their
        union is the swept area up to scallops of the order of spacing^2 / tip chord.
        """
        st = self.dense_stations(spacing)
        ol = np.asarray(self.aircraft.outline, dtype=float)
        pts = self.motion.body_points(st, ol[:, 0], ol[:, 1])
        polys = shapely.make_valid(shapely.polygons(pts))
        chunks = [shapely.union_all(polys[i:i + 200]) for i in range(0, len(polys), 200)]
        env = shapely.union_all(chunks)
        return env.simplify(0.01)

    def snapshots(self, every: float):
        """(station, U, heading) every ``every`` metres, ends included."""
        n = max(1, int(round(self.guideline.length / every)))
        st = np.linspace(0.0, self.guideline.length, n + 1)
        u, psi = self.motion.pose(st)
        return [(float(s), p, float(h)) for s, p, h in zip(st, u, psi)]


def normal_offset(points, e):
    """Offset a polyline sideways by ``e`` (left positive) along its local normals."""
    p = np.asarray(points, dtype=float)
    if len(p) < 2:
        return p.copy()
    t = np.gradient(p, axis=0)
    norm = np.hypot(t[:, 0], t[:, 1])
    norm[norm == 0] = 1.0
    n = np.stack([-t[:, 1], t[:, 0]], axis=1) / norm[:, None]
    return p + e * n


def heading_change(psi) -> float:
    """Total absolute heading change of a sampled heading, radians."""
    return float(np.sum(np.abs(wrap_angle(np.diff(psi)))))
