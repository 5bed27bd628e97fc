"""Obstacle clearance: the distance from each part of the moving plan outline to each
obstacle, in three dimensions.

The plan check measures every part against every object in reach, exactly, through the
refinement engine. Heights then decide what the plan shortfalls mean
(:mod:`dxfturn.rules.standards.vertical`): a part and an object whose height bands are
apart by at least the required vertical clearance cannot touch, so a stretch closer
than the horizontal clearance is an :class:`~dxfturn.model.Overflight` (the part passes
over or under it), not a violation, and does not count in the part's minimum. Any
other shortfall is a violation, marked with the clearance that failed: ``vertical``
where one band lies above the other (both its ends higher) by too little or with a
small overlap, ``horizontal`` where one stands over the other's whole height, they
stand on the same ground, or a height is unknown (an object of unknown height is a wall from the ground up without limit, a
part of unknown height reaches from the ground to the fin top).
"""
from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

import numpy as np
import shapely
from shapely import STRtree

from dxfturn.motion.sampling import sample_stations

from dxfturn.checks.engine import (MAX_STEP, TOL_VALUE, _add_overall, _Kinematic, _may_keep, _place, _refine, _required,
                                   _summaries)
from dxfturn.checks.parts import aircraft_parts
from dxfturn.model import HeightBand, Overflight, Violation

if TYPE_CHECKING:
    from collections.abc import Iterable, Iterator, Sequence
    from dxfturn.checks.parts import Part
    from dxfturn.model import Obstacle

#: Obstacles within clearance + this distance of a part are measured for it (metres).
SEARCH_EXTRA = 10.0

#: What an unknown height is taken as: from the ground up, without limit.
WALL = HeightBand(0.0, math.inf, "height unknown: a wall from the ground up", known=False)



class _ObstacleProblem:
    def __init__(self, kin: _Kinematic, parts: Sequence[Part], geoms: np.ndarray, pair_part: np.ndarray,
                 pair_obs: np.ndarray) -> None:
        self.kin, self.parts, self.geoms = kin, parts, geoms
        self.pair_part, self.pair_obs = pair_part, pair_obs
        self.speed = np.array([kin.speed(p.r_max) for p in parts])

    def _by_part(self, ch: np.ndarray) -> Iterator[tuple[int, np.ndarray]]:
        pp = self.pair_part[ch]
        for p in np.unique(pp):
            yield p, np.flatnonzero(pp == p)

    def values(self, ch: np.ndarray, s: np.ndarray) -> np.ndarray:
        out = np.full(len(ch), np.inf)
        u, e, n = self.kin.frames(s)
        for p, m in self._by_part(ch):
            obs = self.geoms[self.pair_obs[ch[m]]]
            for piece in self.parts[p].pieces:
                polys = shapely.polygons(_place(u[m], e[m], n[m], piece))
                out[m] = np.minimum(out[m], shapely.distance(polys, obs))
        return out

    def cheap_bound(self, ch: np.ndarray, sa: np.ndarray, sb: np.ndarray, fa: np.ndarray,
                    fb: np.ndarray) -> np.ndarray:
        return 0.5 * (fa + fb - (sb - sa) * self.speed[self.pair_part[ch]])

    def fine_bound(self, ch: np.ndarray, sa: np.ndarray, sb: np.ndarray, fa: np.ndarray,
                   fb: np.ndarray, need: np.ndarray) -> np.ndarray:
        out = np.full(len(ch), -np.inf)
        ua, ea, na = self.kin.frames(sa)
        ub, eb, nb = self.kin.frames(sb)
        for p, m in self._by_part(ch):
            part = self.parts[p]
            dev = self.kin.deviation(sa[m], sb[m], part.r_max)
            # the hull holds the part at sa and at sb (its triangles cover it): it is no
            # farther from the object than either, so where even that leaves the bound
            # below ``need`` the interval is split whatever the hull's distance (_refine)
            near = np.minimum(fa[m], fb[m])
            ask = _may_keep(near - dev, near, need[m])
            m, dev = m[ask], dev[ask]
            if not len(m):
                continue
            tri = part.triangles.reshape(-1, 2)
            nt = len(part.triangles)
            pa = _place(ua[m], ea[m], na[m], tri).reshape(len(m), nt, 3, 2)
            pb = _place(ub[m], eb[m], nb[m], tri).reshape(len(m), nt, 3, 2)
            hull = shapely.convex_hull(shapely.multipoints(np.concatenate([pa, pb], axis=2).reshape(-1, 6, 2)))
            obs = np.repeat(self.geoms[self.pair_obs[ch[m]]], nt)
            dist = shapely.distance(hull, obs).reshape(len(m), nt).min(axis=1)
            out[m] = dist - dev
        return out

    def closest(self, c: int, s: float) -> tuple[np.ndarray, tuple[float, float]]:
        """World and body coordinates of the point of the part nearest the obstacle."""
        p = self.pair_part[c]
        u, e, n = self.kin.frames(np.array([s]))
        obs = self.geoms[self.pair_obs[c]]
        best = None
        for piece in self.parts[p].pieces:
            poly = shapely.Polygon(_place(u, e, n, piece)[0])
            d = shapely.distance(poly, obs)
            if best is None or d < best[0]:
                best = (d, np.asarray(shapely.shortest_line(poly, obs).coords)[0])
        xy = best[1]
        rel = xy - u[0]
        return xy, (float(rel @ e[0]), float(rel @ n[0]))


def _obstacle_items(obstacles: Iterable[Obstacle | shapely.Geometry]) -> tuple[np.ndarray, list[str], list]:
    """The obstacles' geometries, handles and height bands (:data:`WALL` when unknown)."""
    geoms, handles, bands = [], [], []
    for i, ob in enumerate(obstacles):
        g = getattr(ob, "geometry", ob)
        if g is None or g.is_empty:
            continue
        geoms.append(g)
        h = getattr(ob, "handle", None)
        handles.append(str(h) if h is not None else f"#{i}")
        bands.append(getattr(ob, "band", None) or WALL)
    return np.asarray(geoms, dtype=object), handles, bands


def _vertical_gaps(parts: Sequence[Part], bands: Sequence[HeightBand], ch_part: np.ndarray,
                   ch_obs: np.ndarray) -> np.ndarray:
    """Per channel (part, obstacle), how far apart their height bands are (metres;
    negative by their overlap, -inf when a band is unbounded towards the other)."""
    out = np.empty(len(ch_part))
    for c, (p, o) in enumerate(zip(ch_part, ch_obs)):
        gap = (parts[p].band or WALL).gap_to(bands[o])
        out[c] = gap if math.isfinite(gap) else -math.inf
    return out


#: Beyond this many (station, obstacle) pairs a part's stations are not screened by the
#: obstacles' boxes (:func:`_near_boxes`) but all asked of the tree.
SCREEN_PAIRS = 2_000_000


def _near_boxes(centre: np.ndarray, reach: float, boxes: np.ndarray) -> np.ndarray:
    """The stations (indices of ``centre``) whose disc of radius ``reach`` may touch an
    obstacle: those whose square of side ``2 reach`` meets an obstacle's box.

    A point within ``reach`` of an obstacle has its square over the obstacle's box, so
    the tree, asked of these stations only, finds the same pairs in the same order (it
    answers station by station); a round-off slack keeps every such square.
    """
    lo, hi = centre.min(axis=0), centre.max(axis=0)
    slack = 1e-9 * (1.0 + reach + float(np.abs(centre).max(initial=0.0)))
    r = reach + slack
    b = boxes[(boxes[:, 0] <= hi[0] + r) & (boxes[:, 2] >= lo[0] - r) & (boxes[:, 1] <= hi[1] + r)
              & (boxes[:, 3] >= lo[1] - r)]
    if not len(b):
        return np.zeros(0, int)
    if len(b) * len(centre) > SCREEN_PAIRS:
        return np.arange(len(centre))
    x, y = centre[:, :1], centre[:, 1:]
    meets = (x + r >= b[:, 0]) & (x - r <= b[:, 2]) & (y + r >= b[:, 1]) & (y - r <= b[:, 3])
    return np.flatnonzero(meets.any(axis=1))


def _boxes_near_track(u: np.ndarray, parts: Sequence[Part], reaches: Sequence[float], boxes: np.ndarray) -> bool:
    """Whether any obstacle's box may meet the square :func:`_near_boxes` makes for some
    part at some station: False only where every part's screen would find no box.

    A part's centre ``u + x e + y n`` (``e``, ``n`` unit vectors) lies within
    ``|x| + |y|`` of U in each coordinate, so the box of the centres lies in the box of U
    grown by that much; grown again by the part's reach and more than its round-off
    slack, it holds every square :func:`_near_boxes` tests. Most movements pass no object
    at all (some 99 % of a fleet's checks on an airport): their parts need not be placed.
    """
    if not len(boxes) or not len(u):
        return bool(len(boxes))
    lo, hi = u.min(axis=0), u.max(axis=0)
    size = float(np.abs(u).max())
    grow = max(abs(float(p.centre[0])) + abs(float(p.centre[1])) + float(r) for p, r in zip(parts, reaches))
    # round-off: far above _near_boxes' slack (1e-9 of the reach and the coordinates)
    r = grow * (1.0 + 1e-6) + 1e-6 * (1.0 + size)
    return bool(((boxes[:, 0] <= hi[0] + r) & (boxes[:, 2] >= lo[0] - r) & (boxes[:, 1] <= hi[1] + r)
                 & (boxes[:, 3] >= lo[1] - r)).any())


def _reaches(kin: _Kinematic, parts: Sequence[Part], st: np.ndarray, req_part: np.ndarray,
             search_extra: float) -> list[float]:
    """How far from each part's centre an obstacle is looked for on stations ``st``
    (:func:`_pairs_in_reach`)."""
    hmax = float(np.max(np.diff(st))) if len(st) > 1 else 0.0
    reaches = []
    for i, p in enumerate(parts):
        c = max(float(req_part[i]), 0.0) if np.isfinite(req_part[i]) else 0.0
        reaches.append(p.radius + c + search_extra + 0.5 * hmax * kin.speed(p.r_max))
    return reaches


def _clear_of_known(kin: _Kinematic, parts: Sequence[Part], st: np.ndarray, reaches: Sequence[float],
                    boxes: np.ndarray) -> bool:
    """Whether no part comes within its reach of an obstacle's box at stations ``st``,
    shown from the poses already made (a stretch's ends are new stations): U is at most
    speed(0) per metre of station from the nearest one, doubled for the numerical
    curves' slack (the engine's). False when it cannot be shown so."""
    known = kin.nearest_known(st)
    if known is None:
        return False
    u0, off = known
    extra = 2.0 * float(off.max()) * float(np.max(kin.speed(0.0)))
    return not _boxes_near_track(u0, parts, [r + extra for r in reaches], boxes)


def stretches_clear(kin: _Kinematic, parts: Sequence[Part], obstacles: Sequence, stations: Sequence[np.ndarray],
                    clearances: Sequence, search_extra: float) -> bool:
    """Whether the screen of :func:`_pairs_in_reach` finds nothing near on every one of
    the stretches (its stations and clearance each): shown once for all of them, on all
    their stations with the largest clearance and step of any (each stretch's own
    screen tests a smaller box grown by less, so it finds nothing either)."""
    geoms, _, _ = _obstacle_items(obstacles)
    if not len(geoms) or not stations:
        return False
    req = np.max([_required(c, [p.name for p in parts]) for c in clearances], axis=0)
    st = np.concatenate(stations)
    reaches = np.max([_reaches(kin, parts, s, req, search_extra) for s in stations], axis=0)
    return _clear_of_known(kin, parts, st, list(reaches), shapely.bounds(geoms))


def _pairs_in_reach(kin: _Kinematic, parts: Sequence[Part], geoms: np.ndarray, st: np.ndarray,
                    req_part: np.ndarray, search_extra: float) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """(part index, obstacle index, station index) of every sample where an obstacle
    may come within a part's required clearance plus ``search_extra``, each block of
    such samples padded by one sample on each side; None when none comes near.

    A part's reach covers its own size, the clearance, ``search_extra`` and how far it
    can move in half the largest step, so that an obstacle out of reach at two
    neighbouring samples is clear by more than C + ``search_extra`` between them.
    """
    boxes = shapely.bounds(geoms)
    reaches = _reaches(kin, parts, st, req_part, search_extra)
    if _clear_of_known(kin, parts, st, reaches, boxes):
        return None
    u, e, n = kin.frames(st)
    if not _boxes_near_track(u, parts, reaches, boxes):
        return None
    tree = STRtree(geoms)
    pair_part, pair_obs, key_station = [], [], []
    for i, p in enumerate(parts):
        centre = u + p.centre[0] * e + p.centre[1] * n
        reach = reaches[i]
        near = _near_boxes(centre, reach, boxes)
        if not len(near):
            continue
        si, oi = tree.query(shapely.points(centre[near]), predicate="dwithin", distance=reach)
        if not len(si):
            continue
        si = near[si]
        si = np.concatenate([si - 1, si, si + 1])
        oi = np.concatenate([oi, oi, oi])
        ok = (si >= 0) & (si < len(st))
        pair_part.append(np.full(ok.sum(), i))
        pair_obs.append(oi[ok])
        key_station.append(si[ok])
    if not pair_part:
        return None
    return tuple(np.concatenate(a) for a in (pair_part, pair_obs, key_station))


def obstacle_clearances(motion, aircraft, obstacles, clearance=None, station_range=None, step=1.0,
                        max_step=MAX_STEP, stations=None, search_extra=SEARCH_EXTRA, parts=None,
                        vertical=None, overflights=None, kinematic=None, clear=False):
    """Clearance from each part of the moving plan outline to the obstacles.

    Parameters
    ----------
    motion : Motion
    aircraft : Aircraft
    obstacles : iterable
        ``Obstacle`` objects (``.handle``, ``.geometry``, ``.band``) or bare shapely
        geometries, local metres.
    clearance : float or mapping, optional
        Required clearance C (m), or by part name (``"wingtip"``, ``"horizontal
        stabiliser"``, ``"fuselage"``, ``"default"``). None: measure only.
    station_range, step, max_step, stations :
        See :func:`gear_margins`.
    search_extra : float
        Obstacles farther than C + search_extra from a part at every station are not
        measured for that part.
    parts : list of Part, optional
        Default :func:`aircraft_parts`.
    vertical : float, optional
        The required vertical clearance (m, :mod:`dxfturn.rules.standards.vertical`).
        None: heights are not used, every object is a wall at every part's height.
    overflights : list, optional
        Where each :class:`~dxfturn.model.Overflight` found is appended (a part and an
        object closer in plan than C, their heights apart by ``vertical`` or more).
    kinematic : _Kinematic, optional
        See :func:`~dxfturn.checks.gear.gear_margins`.
    clear : bool
        No obstacle comes near, already shown (:func:`stretches_clear`): none is measured.

    Returns
    -------
    minima : dict
        See :attr:`CheckResult.min_obstacle_clearance`: per part, the smallest plan
        distance to an object it could touch (objects it passes over or under left out).
    violations : list of Violation
    notes : list of str
    """
    parts = aircraft_parts(aircraft, heights=vertical is not None) if parts is None else parts
    geoms, handles, bands = _obstacle_items(obstacles)
    kin = _Kinematic(motion) if kinematic is None else kinematic
    st = sample_stations(motion, step, station_range, max_step) if stations is None else stations
    req_part = _required(clearance, [p.name for p in parts])
    notes = []
    out = {p.label: dict(part=p.name, side=p.side, value=None, station=None, x=None, y=None, obstacle=None,
                         required=None if not np.isfinite(req_part[i]) else float(req_part[i]))
           for i, p in enumerate(parts)}
    if not len(geoms) or len(st) == 0:
        return out, [], notes
    pairs = None if clear else _pairs_in_reach(kin, parts, geoms, st, req_part, search_extra)
    if pairs is None:
        return out, [], [none_near_note(lab, search_extra) for lab in out]
    pp, po, ps = pairs
    chan_key = pp * len(geoms) + po
    keys, chan = np.unique(chan_key, return_inverse=True)
    ch_part, ch_obs = keys // len(geoms), keys % len(geoms)
    order = np.unique(chan * len(st) + ps)
    ch, si = order // len(st), order % len(st)
    gap = np.zeros(len(ch), bool)
    gap[:-1] = (ch[:-1] == ch[1:]) & (si[1:] - si[:-1] > 1)
    problem = _ObstacleProblem(kin, parts, geoms, ch_part, ch_obs)
    s = st[si]
    f = problem.values(ch, s)
    required = req_part[ch_part]
    ch, s, f, gap = _refine(problem, ch, s, f, gap, required, ch_part, TOL_VALUE)
    minima, runs = _summaries(ch, s, f, gap, required, len(keys))
    heights = _vertical_gaps(parts, bands, ch_part, ch_obs)
    clear = heights >= vertical if vertical is not None else np.zeros(len(keys), bool)
    _part_minima(out, problem, minima, clear, handles)
    notes += [none_near_note(lab, search_extra) for lab, v in out.items() if v["value"] is None]
    _add_overall(out)
    found: list = []
    violations = _coalesced(_judged(problem, runs, heights, clear, bands, handles, required, vertical, found),
                            "worst")
    if overflights is not None:
        overflights += _coalesced(found, "plan_distance")
    return out, violations, notes


def none_near_note(label: str, search_extra: float) -> str:
    """The note of a part that no obstacle comes near."""
    return f"no obstacle within {search_extra:g} m beyond the required clearance of the {label}"


def _coalesced(items: list, worst: str) -> list:
    """The violations (or overflights) of the wing's strips as one per part, side and
    object: stretches that overlap or touch are one, with the record of its smallest
    ``worst`` (the strips are one part to the designer; without strips nothing merges)."""
    items = sorted(items, key=lambda v: (v.part, v.side, v.obstacle, v.station_start))
    out: list = []
    for v in items:
        last = out[-1] if out else None
        if (last is not None and (last.part, last.side, last.obstacle) == (v.part, v.side, v.obstacle)
                and v.station_start <= last.station_end + 1e-9):
            keep = v if getattr(v, worst) < getattr(last, worst) else last
            out[-1] = dataclasses.replace(keep, station_start=min(last.station_start, v.station_start),
                                          station_end=max(last.station_end, v.station_end))
        else:
            out.append(v)
    return out


def _part_minima(out: dict, problem: _ObstacleProblem, minima: list, clear: np.ndarray, handles: list[str]) -> None:
    """Each part's smallest plan distance in ``out``, over the objects it could touch
    (the channels not ``clear`` vertically)."""
    for c, m in enumerate(minima):
        if m is None or clear[c]:
            continue
        lab = problem.parts[problem.pair_part[c]].label
        if out[lab]["value"] is None or m[0] < out[lab]["value"]:
            xy, body = problem.closest(c, m[1])
            out[lab].update(value=m[0], station=m[1], x=float(xy[0]), y=float(xy[1]),
                            obstacle=handles[problem.pair_obs[c]], body_x=body[0], body_y=body[1])


def _judged(problem: _ObstacleProblem, runs: list, heights: np.ndarray, clear: np.ndarray, bands: list,
            handles: list[str], required: np.ndarray, vertical: float | None,
            overflights: list) -> list[Violation]:
    """The plan shortfalls (``runs``) judged by height: an overflight where the channel
    is clear vertically (appended to ``overflights``), else a violation naming the
    clearance that failed."""
    violations = []
    for c, st0, st1, worst, sta in runs:
        part = problem.parts[problem.pair_part[c]]
        xy, body = problem.closest(c, sta)
        band = bands[problem.pair_obs[c]]
        obstacle = handles[problem.pair_obs[c]]
        if clear[c]:
            how = "over" if band.top <= (part.band or WALL).bottom else "under"
            overflights.append(Overflight(part.name, part.side, obstacle, how, st0, st1, sta, float(xy[0]),
                                          float(xy[1]), worst, float(required[c]), part.band, band,
                                          float(heights[c]), float(vertical)))
            continue
        # the vertical clearance failed where one lies above the other, both its ends
        # higher (a fin under a bridge, a wingtip over a sign too tall): heights would
        # clear them; the horizontal one where one stands over the other's whole height
        # or they stand on the same ground (a wingtip reaching the ground, a building),
        # or a height is unknown
        pb = part.band or WALL
        known = vertical is not None and band.known and part.band is not None and math.isfinite(heights[c])
        staggered = ((band.bottom > pb.bottom and band.top > pb.top)
                     or (band.bottom < pb.bottom and band.top < pb.top))
        violations.append(Violation("obstacle", part.name, part.side, st0, st1, worst, sta, float(xy[0]),
                                    float(xy[1]), float(required[c]), obstacle, "violation", body[0], body[1],
                                    clearance="vertical" if known and staggered else "horizontal",
                                    vertical=float(heights[c]) if known else None,
                                    required_vertical=None if vertical is None else float(vertical),
                                    part_band=part.band, object_band=band if vertical is not None else None))
    return violations
