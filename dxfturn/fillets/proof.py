"""Proofs: how close the gear comes to the pavement edge over the motions a run swept.

A fillet is *proved* by measuring, on the very motions the run swept (same guideline,
guide offset and direction), the smallest distance from the gear's tyre edges to the
edge of the pavement it would give. Two measurements serve:

:func:`measure` and :func:`shortfalls`
    The proof itself: :func:`dxfturn.checks.gear.gear_margins`, the route check's own branch
    and bound (minima to 1 mm whatever the sampling), so a proof and the check of the
    paved drawing cannot disagree. A requirement is met within
    :data:`dxfturn.rules.criteria.TOLERANCE`, the one tolerance of checks and proofs.
:class:`Tracks`
    Tyre edge tracks sampled every :data:`FAST_SPACING`: the fast, unrefined margin the
    design searches (bisections) compare, and the disc-union *envelope* of the tracks,
    the least pavement that keeps a margin (:func:`envelope`).

Distances need the pavement only near the gear: :func:`window` clips it
:data:`LOCAL_WINDOW` beyond the tracks, which leaves every distance below that exact
(adding or removing pavement farther away cannot change them) and keeps each proof
cheap on a whole airport's pavement.

Metres, local coordinates; core: no DXF, no click.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np
import shapely
from shapely import STRtree
from shapely.geometry import LineString, Polygon

from dxfturn import checks
from dxfturn.rules.criteria import TOLERANCE, passes
from dxfturn.geom.pavement import PavementIndex
from dxfturn.motion.kinematics import Motion
from dxfturn.motion.sampling import sample_stations

if TYPE_CHECKING:
    from collections.abc import Iterable, Sequence
    from dxfturn.rules.aircraft import Aircraft

#: Extra margin the designs aim at (metres), so that the samples between which the
#: fast checks do not look can never put a design below ``M - TOLERANCE``.
DESIGN_SAFETY = 0.003

#: Station spacing of the fast (unrefined) tracks (metres).
FAST_SPACING = 0.25

#: Pavement farther than this from every track is left out of a proof (metres).
LOCAL_WINDOW = 60.0

__all__ = ["TOLERANCE", "DESIGN_SAFETY", "Run", "MarginResult", "passes", "measure",
           "shortfalls", "Tracks", "FastMargin", "envelope", "window"]


@dataclass
class Run:
    """One motion of the run over one stretch of its stations.

    Attributes
    ----------
    motion : Motion
        As swept by the run (its guideline is the guided point's path).
    start, end : float
        Stations of that guideline.
    direction : str
        ``"FWD"`` (as drawn) or ``"REV"``.
    side : {"left", "right"} or None
        Only that side's tyre edges (the inner side of a curve); None both.
    """

    motion: Motion
    start: float
    end: float
    direction: str = "FWD"
    side: str | None = None


@dataclass
class MarginResult:
    """The smallest margin found, and where.

    Attributes
    ----------
    min_margin : float
        Metres; negative when a tyre edge is off the pavement.
    station : float
        Station of the run's guideline at the minimum.
    point : (x, y)
        Position of the tyre edge there.
    leg : str
        Gear leg and side, e.g. ``"main gear wing leg left"``.
    direction : str
    """

    min_margin: float
    station: float
    point: tuple
    leg: str
    direction: str = "FWD"


def _index(pavement: shapely.Geometry | PavementIndex) -> PavementIndex:
    return pavement if isinstance(pavement, PavementIndex) else PavementIndex(pavement)


def measure(runs: Iterable[Run], aircraft: Aircraft, pavement: shapely.Geometry | PavementIndex) -> MarginResult:
    """Smallest margin of the main gear tyre edges over the runs (refined to 1 mm).

    Parameters
    ----------
    runs : iterable of Run
    aircraft : Aircraft
    pavement : shapely geometry or PavementIndex
    """
    index = _index(pavement)
    best = None
    for run in runs:
        mins, _, _ = checks.gear_margins(run.motion, aircraft, index, None, station_range=(run.start, run.end),
                                         points=checks.tyre_edges(aircraft, run.side))
        for key, v in mins.items():
            if key != "overall" and (best is None or v["value"] < best.min_margin):
                best = MarginResult(float(v["value"]), float(v["station"]), (float(v["x"]), float(v["y"])),
                                    key, run.direction)
    return best


def shortfalls(runs: Iterable[Run], aircraft: Aircraft, pavement: shapely.Geometry | PavementIndex,
               margin: float) -> tuple[MarginResult, list]:
    """Every gear point the route check judges (main and nose gear, both sides) over the
    runs: the smallest margin and each stretch that fails ``margin``, as the check's own
    :class:`dxfturn.model.Violation` with its run's ``direction``.

    This is the route check's pavement test itself, so pavement with no shortfall here
    gives no pavement violation when the drawing is checked.
    """
    index = _index(pavement)
    best, out = None, []
    for run in runs:
        mins, viol, _ = checks.gear_margins(run.motion, aircraft, index, margin,
                                            station_range=(run.start, run.end))
        for key, v in mins.items():
            if key != "overall" and (best is None or v["value"] < best.min_margin):
                best = MarginResult(float(v["value"]), float(v["station"]), (float(v["x"]), float(v["y"])),
                                    key, run.direction)
        out += [replace(v, direction=run.direction) for v in viol]
    return best, out


class Tracks:
    """Tyre edge tracks of runs, sampled every :data:`FAST_SPACING` (unrefined).

    Parameters
    ----------
    runs : iterable of Run
    aircraft : Aircraft
    points : list of (part, side, x, y), optional
        Body points; default each run's :func:`dxfturn.checks.gear.tyre_edges` (its side).
    """

    def __init__(self, runs: Iterable[Run], aircraft: Aircraft, points: Sequence[tuple] | None = None,
                 spacing: float = FAST_SPACING) -> None:
        self.tracks = []
        for run in runs:
            pts = checks.tyre_edges(aircraft, run.side) if points is None else points
            st = sample_stations(run.motion, spacing, (run.start, run.end), None)
            xs, ys = np.array([p[2] for p in pts]), np.array([p[3] for p in pts])
            body = run.motion.body_points(st, xs, ys)          # (n, k, 2)
            self.tracks += [body[:, k, :] for k in range(body.shape[1])]
        self.points = np.concatenate([t for t in self.tracks]) if self.tracks else np.zeros((0, 2))

    def min_margin(self, pavement: shapely.Geometry | PavementIndex) -> float:
        """Smallest sampled signed distance to the pavement edge (fast, no refinement)."""
        return float(np.min(_index(pavement).signed_distance(self.points)))

    def envelope(self, radius: float) -> Polygon:
        """:func:`envelope` of these tracks."""
        return envelope(self.tracks, radius)


class FastMargin:
    """:meth:`Tracks.min_margin` over a fixed base united with one fill after another.

    Adding pavement never lowers a signed distance to its edge, so each point's
    distance to the base, measured once, bounds its distance with any fill from below.
    The points are measured on the union in the order of their bounds, a batch at a
    time, until the next bound is no lower than the smallest distance found: the
    minimum is :meth:`Tracks.min_margin` of the union exactly, from a fraction of the
    points (the tests compare the two).

    Parameters
    ----------
    tracks : Tracks
    base : shapely geometry
    """

    #: Points measured in the first batch; each later batch is twice as large.
    BATCH = 64

    def __init__(self, tracks: Tracks, base: shapely.Geometry) -> None:
        self.base = base
        bound = _index(base).signed_distance(tracks.points)
        order = np.argsort(bound, kind="stable")
        self.points, self.bound = tracks.points[order], bound[order]

    def __call__(self, fill: shapely.Geometry | None) -> float:
        """Smallest sampled signed distance to the edge of the base united with ``fill``."""
        if fill is None or fill.is_empty or not len(self.points):
            return float(np.min(self.bound, initial=np.inf))
        index = _index(shapely.union_all([self.base, fill]))
        best, start, size = np.inf, 0, self.BATCH
        while start < len(self.points) and self.bound[start] < best:
            best = min(best, float(np.min(index.signed_distance(self.points[start:start + size]))))
            start, size = start + size, 2 * size
        return best


def envelope(tracks: Sequence[np.ndarray], radius: float) -> shapely.Geometry:
    """The disc union of tracks: every point within ``radius`` of one of them.

    The Minkowski sum of each track with a disc, the exact region a margin of
    ``radius`` asks to be paved (with the sideways slip of legs ahead of or behind U).
    Buffer polygons are inscribed in their circles, so the region is never overstated.
    """
    parts = [LineString(t).buffer(radius, quad_segs=16) for t in tracks if len(t) >= 2]
    return shapely.union_all(parts) if parts else Polygon()


def window(geometry: shapely.Geometry, points: np.ndarray, pad: float = LOCAL_WINDOW) -> shapely.Geometry:
    """``geometry`` clipped to the box around ``points`` grown by ``pad``.

    A geometry of many parts (a whole airport's pavement) is clipped from only the
    parts whose boxes meet the window, found in an STRtree kept for the last such
    geometry: the same clip, at a cost that does not grow with the airport.
    """
    pts = np.asarray(points, float).reshape(-1, 2)
    lo, hi = pts.min(axis=0) - pad, pts.max(axis=0) + pad
    box = shapely.box(lo[0], lo[1], hi[0], hi[1])
    return _parts_near(geometry, box).intersection(box)


#: Geometries of at least this many parts are windowed through an STRtree of them.
WINDOW_TREE_PARTS = 64
_windowed = {"geometry": None, "parts": None, "tree": None}


def _parts_near(geometry: shapely.Geometry, box: Polygon) -> shapely.Geometry:
    if shapely.get_type_id(geometry) != 6 or shapely.get_num_geometries(geometry) < WINDOW_TREE_PARTS:
        return geometry
    if _windowed["geometry"] is not geometry:
        parts = shapely.get_parts(geometry)
        _windowed.update(geometry=geometry, parts=parts, tree=STRtree(parts))
    near = np.sort(_windowed["tree"].query(box))
    return shapely.MultiPolygon(list(_windowed["parts"][near]))
