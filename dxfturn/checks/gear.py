"""Gear margins: the signed distance of every gear tyre edge to the pavement edge along a route."""
from __future__ import annotations

from typing import TYPE_CHECKING


import numpy as np

from dxfturn.motion.sampling import sample_stations

from dxfturn.checks.engine import (MAX_STEP, TOL_VALUE, _add_overall, _initial, _Kinematic, _may_keep, _place, _refine,
                                   _required, _summaries)
from dxfturn.geom.pavement import PavementIndex
from dxfturn.model import Violation

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence
    import shapely
    from dxfturn.motion.kinematics import Motion
    from dxfturn.rules.aircraft import Aircraft


# --------------------------------------------------------------------------- gear


def _leg_part(name: str) -> str:
    name = str(name).strip()
    return name if "gear" in name.lower() else f"main gear {name} leg"


def tyre_edges(aircraft: Aircraft, side: str | None = None) -> list[tuple[str, str, float, float]]:
    """The outer tyre edge points of the main gear: every leg, both sides.

    Parameters
    ----------
    side : {"left", "right"}, optional
        Only that side.

    Returns
    -------
    list of (part, side, x, y)
        Body frame, metres; one leg at U of half the main gear width when the aircraft
        gives no legs.
    """
    pts = []
    legs = tuple(aircraft.gear_legs)
    if not legs:
        half = float(aircraft.main_gear_width) / 2.0
        pts += [("main gear", "left", 0.0, half), ("main gear", "right", 0.0, -half)]
    for leg in legs:
        part = _leg_part(leg.name)
        y = abs(float(leg.y_outer))
        pts += [(part, "left", float(leg.x), y), (part, "right", float(leg.x), -y)]
    return [p for p in pts if side is None or p[1] == side]


def gear_points(aircraft: Aircraft) -> list[tuple[str, str, float, float]]:
    """The tyre edge points checked against the pavement edge.

    Returns
    -------
    list of (part, side, x, y)
        Body frame, metres. :func:`tyre_edges` of the main gear, then the nose gear on
        the axis, or at +-nose_gear_width/2 when the aircraft has it.
    """
    pts = tyre_edges(aircraft)
    w = float(aircraft.nose_gear_to_main_gear)
    nw = aircraft.nose_gear_width
    if nw:
        pts += [("nose gear", "left", w, float(nw) / 2.0), ("nose gear", "right", w, -float(nw) / 2.0)]
    else:
        pts.append(("nose gear", "", w, 0.0))
    return pts


class _GearProblem:
    def __init__(self, kin: _Kinematic, pts: Sequence[tuple[float, float]], index: PavementIndex) -> None:
        self.kin = kin
        self.pts = np.asarray(pts, float).reshape(-1, 2)
        self.r = np.hypot(self.pts[:, 0], self.pts[:, 1])
        self.index = index

    def positions(self, ch: np.ndarray, s: np.ndarray) -> np.ndarray:
        u, e, n = self.kin.frames(s)
        p = self.pts[ch]
        return u + p[:, :1] * e + p[:, 1:] * n

    def values(self, ch: np.ndarray, s: np.ndarray) -> np.ndarray:
        return self.index.signed_distance(self.positions(ch, s))

    def grid_values(self, stations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`values` of every channel at every station, channel after channel (as the
        engine's first samples are), or lower bounds of them where a tyre edge cannot
        come nearest the edge of all its stations (``lower``: see
        :meth:`PavementIndex.signed_distance_or_bound`). The stations' frames are looked
        up once, each position the same sum in the same order as :meth:`positions`."""
        placed = _place(*self.kin.frames(stations), self.pts)      # (station, channel, 2)
        return self.index.signed_distance_or_bound(placed.transpose(1, 0, 2).reshape(-1, 2),
                                                   np.repeat(np.arange(len(self.pts)), len(stations)))

    def cheap_bound(self, ch: np.ndarray, sa: np.ndarray, sb: np.ndarray, fa: np.ndarray,
                    fb: np.ndarray) -> np.ndarray:
        return 0.5 * (fa + fb - (sb - sa) * self.kin.speed(self.r[ch]))

    def fine_bound(self, ch: np.ndarray, sa: np.ndarray, sb: np.ndarray, fa: np.ndarray,
                   fb: np.ndarray, need: np.ndarray) -> np.ndarray:
        pa, pb = self.positions(ch, sa), self.positions(ch, sb)
        e = self.kin.deviation(sa, sb, self.r[ch])
        lb = 0.5 * (fa + fb - np.hypot(*(pb - pa).T)) - e
        # a chord that does not touch the edge and starts inside lies inside; its distance
        # is at most its nearer end's, so where even that leaves the bound below ``need``
        # the interval is split whatever the chord's distance (see _refine): not measured
        near = np.minimum(fa, fb)
        ask = (fa > 0) & (fb > 0) & _may_keep(np.maximum(lb, near - e), near, need)
        dc = self.index.chord_distance(pa[ask], pb[ask], near[ask])
        lb[ask] = np.where(dc > 0, np.maximum(lb[ask], dc - e[ask]), lb[ask])
        return lb


def gear_margins(motion: Motion, aircraft: Aircraft,
                 pavement: shapely.Geometry | Sequence[shapely.Geometry] | PavementIndex,
                 margin: float | Mapping[str, float] | None = None,
                 station_range: tuple[float, float] | None = None, step: float = 1.0,
                 max_step: float | None = MAX_STEP, stations: np.ndarray | None = None,
                 points: Sequence[tuple[str, str, float, float]] | None = None,
                 kinematic: _Kinematic | None = None) -> tuple[dict, list[Violation], list[str]]:
    """Pavement-edge margin of every gear tyre edge point along the route.

    Parameters
    ----------
    motion : Motion
    aircraft : Aircraft
    pavement : shapely geometry, sequence of polygons, or PavementIndex
    margin : float or mapping, optional
        Required margin M (m); a mapping gives it by part name (``"nose gear"``,
        ``"main gear wing leg"``, ``"default"``). None: measure only.
    station_range, step, max_step :
        See :func:`sample_stations`.
    stations : array, optional
        Precomputed sample stations (overrides step).
    points : list of (part, side, x, y), optional
        The tyre edges to measure; default :func:`gear_points` (main and nose gear).
    kinematic : _Kinematic, optional
        The motion's poses shared with its other checks (made here when not given).

    Returns
    -------
    minima : dict
        See :attr:`CheckResult.min_gear_edge_margin`.
    violations : list of Violation
    notes : list of str
    """
    index = pavement if isinstance(pavement, PavementIndex) else PavementIndex(pavement)
    pts = gear_points(aircraft) if points is None else list(points)
    notes = []
    if pts[-1][0] == "nose gear" and pts[-1][1] == "":
        notes.append("nose gear tyre width unknown: the nose gear is checked as a point on the axis")
    kin = _Kinematic(motion) if kinematic is None else kinematic
    problem = _GearProblem(kin, [(p[2], p[3]) for p in pts], index)
    st = sample_stations(motion, step, station_range, max_step) if stations is None else stations
    required = _required(margin, [p[0] for p in pts])
    ch, s, f, gap, lower = _initial(problem, len(pts), st)
    ch, s, f, gap = _refine(problem, ch, s, f, gap, required, np.arange(len(pts)), TOL_VALUE, lower=lower)
    minima, runs = _summaries(ch, s, f, gap, required, len(pts))
    # where each minimum and each run's worst point are, in one call
    found = [c for c in range(len(pts)) if minima[c] is not None]
    where = problem.positions(np.array(found + [r[0] for r in runs], int),
                              np.array([minima[c][1] for c in found] + [r[4] for r in runs], float))
    out = {}
    for c, (x, y) in zip(found, where):
        part, side, bx, by = pts[c]
        value, sta = minima[c]
        req = None if not np.isfinite(required[c]) else float(required[c])
        out[f"{part} {side}".strip()] = dict(part=part, side=side, value=value, station=sta, x=float(x),
                                             y=float(y), required=req, body_x=bx, body_y=by)
    _add_overall(out)
    violations = []
    for (c, st0, st1, worst, sta), (x, y) in zip(runs, where[len(found):]):
        part, side, bx, by = pts[c]
        violations.append(Violation("pavement", part, side, st0, st1, worst, sta, float(x), float(y),
                                    float(required[c]), None, "violation", bx, by))
    return out, violations, notes


