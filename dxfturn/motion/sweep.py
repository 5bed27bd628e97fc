"""Sweeping an aircraft along a guideline: tracks, curve table, swept envelope.

Everything is rigid-body geometry on top of :class:`dxfturn.motion.kinematics.Motion`, so
each track point is exact at its station; the step only sets how densely tracks are
drawn. Maxima (deviation, steering) are refined between samples.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import shapely

from dxfturn.geom.extrema import refine_max
from dxfturn.geom.segments import Arc, Curve
from dxfturn.geom.sweeparea import swept_area
from dxfturn.geom.guideline import Guideline
from dxfturn.motion.kinematics import Motion, place
from dxfturn.motion.sampling import even_stations, sample_stations, split_turns
from dxfturn.motion.towing import TowedMotion

if TYPE_CHECKING:
    from collections.abc import Callable, Mapping
    from dxfturn.rules.aircraft import Aircraft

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


@dataclass(frozen=True)
class CurveFigures:
    """What the aircraft does on one curve (:class:`CurveInfo`), measured from the motion."""

    influence_end: float
    lambda_max: float
    lambda_max_station: float
    beta_end_deg: float
    max_nose_steering_deg: float


@dataclass
class CurveInfo:
    """One curve of a route and what the aircraft does on it.

    A curve is a run of tangent arcs (or numeric curve segments) turning the same
    way; a vertex drawn without an arc is a curve with ``radius=None``.

    ``lambda_max`` is the curve's own deviation (ICAO Doc 9157 lambda): the largest
    distance of the main gear turn centre U from the guideline *towards the curve's
    inner side* (``direction``), from the curve's start to ``influence_end``: the first
    station after the curve's end, and after the largest such deviation following it,
    where that deviation has decayed below :data:`DECAY`; or the start of the next curve
    turning the same way (which takes the deviation over on the same side), or the
    route's end. A curve that follows at
    once in the other direction does not cut it off: overlapping curves of opposite
    hand each report their own inner-side maximum.

    The figures (``influence_end``, ``lambda_max``, ``lambda_max_station``,
    ``beta_end_deg``, ``max_nose_steering_deg``: :class:`CurveFigures`) are measured
    when one of them is first read, by ``measure``. They cost a third of a movement's
    analysis and no check reads them, so a compatibility study, which reports none of
    them, never measures them.
    """

    index: int
    station_start: float
    station_end: float
    radius: float | None
    deflection_deg: float
    direction: str                  # "left" | "right"
    segments: tuple                 # indices into guideline.segments
    exit_end: float                 # end of the straight after the curve (the next curve's start)
    compound: bool = False
    note: str = ""
    #: measures the figures (Sweep's, with what it needs); let go once they are measured
    measure: Callable[[CurveInfo], CurveFigures] | None = field(default=None, repr=False, compare=False)
    _figures: CurveFigures | None = field(default=None, repr=False, compare=False)

    @property
    def figures(self) -> CurveFigures:
        if self._figures is None:
            self._figures, self.measure = self.measure(self), None
        return self._figures

    @property
    def influence_end(self) -> float:
        return self.figures.influence_end

    @property
    def lambda_max(self) -> float:
        return self.figures.lambda_max

    @property
    def lambda_max_station(self) -> float:
        return self.figures.lambda_max_station

    @property
    def beta_end_deg(self) -> float:
        return self.figures.beta_end_deg

    @property
    def max_nose_steering_deg(self) -> float:
        return self.figures.max_nose_steering_deg


#: Turning elements (arcs, sharp vertices) closer than this along the route belong to
#: one curve: digitised curves are often drawn as many short straight pieces.
CURVE_GAP = 5.0
#: A run of arcs and vertices turning less than this in all is not reported as a curve
#: (digitising noise, nearly straight arcs); it still steers the aircraft.
MIN_POLYGONAL_TURN = math.radians(2.0)
#: A curve's inner-side deviation has decayed once it is below this (metres).
DECAY = 0.01
#: Station spacing of the samples behind the per-curve maxima (refined between them).
CURVE_SPACING = 0.5


def _curves(guideline: Guideline) -> tuple[list[CurveInfo], int]:
    """Group a guideline's turning elements into curves, with the exit stretch of each.

    Returns
    -------
    curves : list of CurveInfo
    ignored : int
        Number of arcs and sharp vertices left out because their run turns less than
        MIN_POLYGONAL_TURN in all (drawing noise, or a straight drawn with a huge radius).
    """
    segs = guideline.segments
    # (start, end, turn, segment index, kind, smallest radius); kind: vertex, arc, curve
    elements = [(k.station, k.station, k.angle, k.index, "vertex", None) for k in guideline.kinks]
    for i, seg in enumerate(segs):
        st = float(guideline.starts[i])
        if isinstance(seg, Arc):
            elements.append((st, st + seg.length, seg.sweep, i, "arc", seg.radius))
        elif isinstance(seg, Curve):
            elements += [(st + a, st + b, turn, i, "curve", r) for a, b, turn, r in _bends(seg)]
    elements.sort(key=lambda e: (e[0], e[1]))
    runs = []
    for el in elements:
        if runs:
            last = runs[-1]
            # a tiny direction change (digitising jitter) joins its neighbour whatever its sign
            tiny = abs(el[2]) < MIN_POLYGONAL_TURN / 2
            if el[0] - last[-1][1] <= CURVE_GAP and (tiny or np.sign(el[2]) == np.sign(sum(e[2] for e in last))):
                last.append(el)
                continue
        runs.append([el])
    found, ignored = [], 0
    for run in runs:
        arcs = [e for e in run if e[4] != "vertex"]
        vertices = [e for e in run if e[4] == "vertex"]
        turn = sum(e[2] for e in run)
        start, end = run[0][0], max(e[1] for e in run)
        if abs(turn) < MIN_POLYGONAL_TURN:
            ignored += len(run)
            continue
        if not arcs and len(vertices) == 1:
            radius, compound, note = None, False, (
                "vertex drawn without an arc: the turn has no radius, so the aircraft "
                "pivots on the spot; draw the curve as an arc")
        elif vertices:
            radius = (end - start) / abs(turn) if end > start else None
            compound = True
            note = (f"curve drawn with {len(vertices)} sharp vertices"
                    + (f" and {len(arcs)} arcs" if arcs else "")
                    + "; radius is the equivalent arc radius (length / deflection)")
        else:
            radii = [e[5] for e in arcs]
            radius = min(radii)
            numeric = any(e[4] == "curve" for e in arcs)
            compound = numeric or len(set(np.round(radii, 6))) > 1
            note = ("curve drawn as a spline or ellipse: radius is the smallest" if numeric else
                    "compound curve: radius is the smallest" if compound else "")
        found.append(dict(start=start, end=end, turn=turn, radius=radius, compound=compound,
                          note=note, segs=tuple(e[3] for e in (arcs or vertices))))
    out = []
    for n, c in enumerate(found):
        exit_end = found[n + 1]["start"] if n + 1 < len(found) else guideline.length
        out.append(CurveInfo(
            index=n, station_start=c["start"], station_end=c["end"], radius=c["radius"],
            deflection_deg=abs(math.degrees(c["turn"])),
            direction="left" if c["turn"] > 0 else "right", segments=c["segs"],
            exit_end=exit_end, compound=c["compound"], note=c["note"]))
    return out, ignored


def _bends(curve: Curve) -> list[tuple[float, float, float, float]]:
    """Split a numeric curve where its curvature changes sign (an S-bend is two curves).

    Returns
    -------
    list of (start, end, turn, smallest radius), stations local to the curve
    """
    k = curve.kappa
    sign = np.sign(np.where(np.abs(k) < 1e-9, 0.0, k))
    out, j0 = [], 0
    for j in range(1, len(k) + 1):
        if j == len(k) or (sign[j] != 0 and sign[j0] != 0 and sign[j] != sign[j0]):
            seg_k = np.abs(k[j0:j])
            kmax = float(seg_k.max()) if len(seg_k) else 0.0
            end = min(j, len(k) - 1)
            out.append((float(curve.s[j0]), float(curve.s[end]), float(curve.phi[end] - curve.phi[j0]),
                        math.inf if kmax == 0 else 1.0 / kmax))
            j0 = j
        elif sign[j0] == 0:
            j0 = j if sign[j] != 0 else j0
    return out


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
    beta0 : float, optional
        The steering angle at the start (radians), nose-guided only.
    tug : (k, 2) array, optional
        A push-back: the guideline is the main gear's path, travelled tail first
        (:class:`dxfturn.motion.towing.TowedMotion`, ``guide`` is not used), and this is
        the tug's outline in its own frame (:meth:`TowedMotion.tug_points`), swept
        with the aircraft in :meth:`envelope`.
    """

    def __init__(self, guideline: Guideline, aircraft: Aircraft, guide: str = "cockpit", step: float = 1.0,
                 margin: float | Mapping[str, float] | None = None,
                 clearance: float | Mapping[str, float] | None = None, centerline: Guideline | None = None,
                 beta0: float = 0.0, tug: np.ndarray | None = None) -> None:
        self.guideline = guideline
        self.centerline = centerline or guideline
        self.aircraft = aircraft
        self.guide = guide
        self.step = float(step)
        self.margin = margin
        self.clearance = clearance
        self.tug = None if tug is None else np.asarray(tug, float)
        self.motion = (Motion(guideline, aircraft.datum_length(guide), beta0) if tug is None
                       else TowedMotion(guideline, aircraft.nose_gear_to_main_gear, reverse=True))
        self.wheelbase = aircraft.nose_gear_to_main_gear
        # nose gear body x: with the cockpit guided, U is the origin and the nose gear is w ahead
        self.curves, self.ignored_turns = _curves(guideline)
        for c in self.curves:
            c.measure = self._measure_curve

    # -- sampling ---------------------------------------------------------------
    @functools.cached_property
    def stations(self) -> np.ndarray:
        """The stations the tracks are drawn at (made when first read: a run that draws
        nothing, a compatibility study, never needs them; no check reads them)."""
        base = self.guideline.drawing_stations(self.step)
        # add stations where the heading changes fast (tight turns at a coarse step)
        return split_turns(base, self.motion.heading(base), MAX_HEADING_STEP)

    def dense_stations(self, spacing: float = 0.5) -> np.ndarray:
        """Stations at most ``spacing`` apart (and 2 degrees of heading), for measuring."""
        return sample_stations(self.motion, spacing, max_step=None)

    # -- per-curve figures ------------------------------------------------------
    def inner_deviation(self, curve: CurveInfo) -> Callable[[np.ndarray], np.ndarray]:
        """Signed deviation of U from the guideline towards ``curve``'s inner side.

        A vectorised function of station. Each batch of stations is measured against
        the guideline segments from three datum lengths behind its first station to its
        last (U trails S by about d), so that a route that comes back near itself is
        not measured against its other part.
        """
        g, d = self.guideline, self.motion.d
        sigma = 1.0 if curve.direction == "left" else -1.0

        def lam(s: np.ndarray) -> np.ndarray:
            s = np.atleast_1d(np.asarray(s, dtype=float))
            if not len(s):
                return np.zeros(0)
            # batches of 64 stations, each with its window, measured in one call
            starts = np.arange(0, len(s), 64)
            first, _ = g.locate(np.minimum.reduceat(s, starts) - 3.0 * d)
            last, _ = g.locate(np.maximum.reduceat(s, starts))
            batch = np.arange(len(s)) // 64
            u, _ = self.motion.pose(s)
            return sigma * g.signed_distance(u, first[batch], last[batch], extend=True)
        return lam

    def _measure_curve(self, c: CurveInfo) -> CurveFigures:
        lam = self.inner_deviation(c)
        g = self.guideline
        a, b = c.station_start, max(c.station_end, c.station_start + 1e-9)
        # the deviation carries on after the curve: follow it until it has decayed, or
        # to the next curve turning the same way
        same = [o.station_start for o in self.curves[c.index + 1:] if o.direction == c.direction]
        cap = max(min(same[0] if same else g.length, g.length), b)
        after = sample_stations(self.motion, CURVE_SPACING, (b, cap), None)
        tail = lam(after)
        # the inner-side swing may build up only after the curve (a reverse curve, whose
        # first swing-out lasts into this one): decay counts after the swing's peak
        peak = int(np.argmax(tail))
        low = np.flatnonzero((tail < DECAY) & (after > b) & (np.arange(len(tail)) >= peak))
        influence_end = float(after[low[0]]) if len(low) else cap
        inside, keep = sample_stations(self.motion, CURVE_SPACING, (a, b), None)[:-1], after <= influence_end
        grid = np.concatenate([inside, after[keep]])
        values = np.concatenate([lam(inside), tail[keep]])
        lambda_max_station, lambda_max = refine_max(lam, grid, values)
        # at a sharp vertex beta jumps there: report the value just after the jump
        end = c.station_end if c.radius is not None else c.station_end + 1e-9
        beta_end = math.degrees(float(self.motion.beta(np.array([end]))[0]))
        steer = lambda s: np.abs(self.nose_steering_deg(s))  # noqa: E731
        _, steering = refine_max(steer, grid)
        return CurveFigures(influence_end, lambda_max, lambda_max_station, beta_end, steering)

    # -- steering -----------------------------------------------------------------
    def nose_steering_deg(self, s: np.ndarray) -> np.ndarray:
        """Nose-wheel steering angle (degrees, + left) at stations ``s``."""
        return np.degrees(self.motion.nose_steering(s, self.wheelbase))

    # -- tracks -------------------------------------------------------------------
    def tracks(self) -> list[Track]:
        """Every track a designer gets in the drawing, in local metres."""
        ac = self.aircraft
        # every track at the one pose of the drawing stations (body_points is place at
        # the pose: the same numbers as a pose per track)
        u, psi = self.motion.pose(self.stations)

        def at(x: float, y: float) -> np.ndarray:
            return place(u, psi, x, y)

        out = [Track("nose_gear", "nose gear", "", at(ac.nose_gear_to_main_gear, 0.0)),
               Track("main_gear_centre", "main gear centre", "", at(0.0, 0.0))]
        outer = max(ac.gear_legs, key=lambda g: g.y_outer)
        for side, sgn in (("left", 1.0), ("right", -1.0)):
            out.append(Track("main_gear_outer", f"outer main wheel, {side}", side,
                             at(outer.x, sgn * outer.y_outer)))
            if len(ac.gear_legs) > 1:
                for leg in ac.gear_legs:
                    out.append(Track("main_gear_legs", f"{leg.name} gear outer wheel, {side}", side,
                                     at(leg.x, sgn * leg.y_outer)))
            tip = at(ac.wingtip[0], sgn * ac.wingtip[1])
            out.append(Track("wingtip", f"wingtip, {side}", side, tip))
            out.append(Track("stabiliser", f"horizontal stabiliser tip, {side}", side,
                             at(ac.stabiliser_tip[0], sgn * ac.stabiliser_tip[1])))
            if self.margin is not None:
                # main gear points move along the aircraft axis (no side slip), so the
                # sideways body offset is the true normal offset of the wheel track
                for leg in ac.gear_legs:
                    out.append(Track("gear_margin", f"{leg.name} gear edge margin {self.margin:g} m, {side}",
                                     side, at(leg.x, sgn * (leg.y_outer + self.margin))))
            if self.clearance is not None:
                out.append(Track("wingtip_clearance", f"wingtip clearance {self.clearance:g} m, {side}",
                                 side, normal_offset(tip, sgn * self.clearance)))
        return out

    # -- envelope and snapshots -------------------------------------------------------
    def envelope(self, spacing: float = 0.5, start: float = 0.0, end: float = math.inf,
                 tug_area: shapely.Geometry | None = None) -> shapely.Geometry:
        """The area swept by the whole plan outline, as a shapely Polygon.

        The outline's vertices are placed at most ``spacing`` metres (and 2 degrees of
        heading, :data:`dxfturn.motion.sampling.MAX_TURN`) apart, and the area its
        edges sweep between them is unioned (:func:`dxfturn.geom.sweeparea.swept_area`):
        within :data:`~dxfturn.geom.sweeparea.SWEEP_TOLERANCE` (0.01 m) of the area
        the moving outline sweeps, without the scallops a union of outlines has. A
        push-back's tug is swept with the aircraft: ``tug_area``, when given, is
        :meth:`tug_area` over the same stations (the drawing draws it on its own layer
        too, so it is swept once), else it is computed here.
        """
        st = self.dense_stations(spacing)
        st = st[(st >= start) & (st <= end)]
        ol = np.asarray(self.aircraft.outline, dtype=float)
        env = swept_area(self.motion.body_points(st, ol[:, 0], ol[:, 1]))
        if self.tug is not None:
            env = shapely.union(env, self.tug_area(spacing, start, end) if tug_area is None else tug_area)
        return env.simplify(0.01)

    def tug_area(self, spacing: float = 0.5, start: float = 0.0, end: float = math.inf) -> shapely.Geometry:
        """The area a push-back's tug sweeps between stations ``start`` and ``end``
        (empty without a tug): the union of :meth:`tug_outlines` at the stations
        :meth:`envelope` places the aircraft at. (The tug's nose-wheel angle jumps
        where a line meets an arc, so its outlines are unioned, not swept as the
        aircraft's edges are: a chord across a pivot would cut the corner.)"""
        st = self.dense_stations(spacing)
        st = st[(st >= start) & (st <= end)]
        if self.tug is None or not len(st):
            return shapely.Polygon()
        return shapely.union_all(shapely.make_valid(shapely.polygons(self.tug_outlines(st))))

    def tug_outlines(self, stations: np.ndarray) -> np.ndarray:
        """The tug's outline (n, k, 2) at ``stations``, and where the nose-wheel angle
        jumps (a line meeting an arc) between the first and the last of them, the tug
        pivoting between its two angles, in steps of at most 2 degrees."""
        m = self.motion
        out = [m.tug_points(stations, self.tug)]
        if not len(stations):
            return out[0]
        lo, hi = float(np.min(stations)), float(np.max(stations))
        # only the pivots on the stretch asked for: a drawn tug area ends where its stretch does
        for b in self.guideline.starts[1:][(self.guideline.starts[1:] >= lo) & (self.guideline.starts[1:] <= hi)]:
            before, after = m.beta(np.array([b - 1e-9, b + 1e-9]))
            if abs(after - before) > 1e-9:
                n = int(np.ceil(abs(after - before) / math.radians(2.0))) + 1
                out.append(m.tug_points(np.full(n, b), self.tug, np.linspace(before, after, n)))
        return np.concatenate(out)

    def snapshots(self, every: float) -> list[tuple[float, np.ndarray, float]]:
        """(station, U, heading) every ``every`` metres, ends included."""
        st = even_stations(0.0, self.guideline.length, every, nearest=True)
        u, psi = self.motion.pose(st)
        return [(float(s), p, float(h)) for s, p, h in zip(st, u, psi)]


def normal_offset(points: np.ndarray, e: float) -> np.ndarray:
    """Offset a polyline sideways by ``e`` (left positive) along its local normals."""
    p = np.asarray(points, dtype=float)
    if len(p) < 2:
        return p.copy()
    t = np.gradient(p, axis=0)
    norm = np.hypot(t[:, 0], t[:, 1])
    norm[norm == 0] = 1.0
    n = np.stack([-t[:, 1], t[:, 0]], axis=1) / norm[:, None]
    return p + e * n
