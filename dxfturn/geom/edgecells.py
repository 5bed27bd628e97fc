"""The nearest of many segments to many points, through a grid of cells: GEOS's own
segment distances, measured in numpy.

A gear check asks the distance from some half a million tyre-edge points per aircraft to
the nearest of a pavement's edge segments. A tree search per point costs some 8 us.
The cells share that search among the points that fall near one another. The points of
other aircraft fall in the same cells too: the tracks of a fleet cover the same
pavement.

The grid is square, with cells :data:`CELL` metres a side. For a cell of centre ``c``
and half-diagonal ``r``, let ``D`` be the distance from ``c`` to its nearest segment. Any
point ``p`` of the cell is then at most ``D + r`` from a segment (the triangle
inequality). Its nearest segment ``s`` is so within ``D + r`` of ``p``, hence within
``D + 2r`` of ``c``. The cell keeps every segment within ``D + 2r`` of its centre (plus a
round-off slack, :func:`_slack`), found once by the tree. A point's distance is the
least of its cell's segments' distances. These are computed by GEOS's own
point-to-segment formula (:func:`segment_distance`). So the nearest segment is among them,
every segment left out is farther by more than the slack, and the number is the least of
GEOS's distances to the single segments, bit for bit (``tests/test_fast_paths.py``).

That is the number the tree's nearest search (``STRtree.query_nearest``) gives too, but
for ties. The search prunes by the segments' boxes, and where a point's foot falls
within some 1e-8 of a vertex between two segments (axis-parallel edges with round
coordinates, near the origin), it can return the neighbouring segment's distance, an
ulp or two larger: 4.000000000000028 for 4.0000000000000275. A review found such points
only in drawings constructed for it (49 in 300,000); on real and random drawings, and on
Krakow's whole library run, the numbers are the tree's.

A cell whose centre is farther than ``r`` (plus the slack) from every segment holds no
edge at all: all of its points lie on the same side as its centre. The cell remembers
that side, so the sign of a signed distance needs no point-in-polygon test there.

A chord (a short segment a-b, a gear check's track between two samples) is nearest to
some segment at most ``m = min(d(a), d(b))`` away, and every segment that near lies
within ``m + |ab|`` of ``a``. The cell of ``a`` keeps all segments within ``D + r`` of
``a``, so when ``m + |ab| <= D + r`` its segments hold the chord's nearest one, and
their least distance is the chord's, computed by GEOS's segment-to-segment formula
(:func:`chord_segment_distance`; the same tie holds as for points). The cell of ``b``
is tried too; a chord for which neither holds is left to the tree.

Cells are made on first use and kept: memory grows with the pavement the points cover,
never with the drawing's extent.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import shapely

from dxfturn.geom.growing import put

if TYPE_CHECKING:
    from collections.abc import Callable
    from shapely import STRtree

#: Side of a grid cell (metres). A cell's segments lie within its centre's distance plus
#: twice its half-diagonal; 4 m keeps 4 or 5 segments a point on a real airport's edges,
#: and makes some 9,000 cells for an A320's whole network (Krakow), against 20,000
#: at 2 m (measured on the points of a compat run).
CELL = 4.0
#: A cell key is ``i * KEY_SHIFT + j`` of its column i and row j: one for each cell of
#: columns and rows within +-2**31 (a grid 1.7e10 m wide at 4 m cells).
KEY_SHIFT = 1 << 32
#: Most cells (entries) the dense table of the cells' rows may hold (:meth:`EdgeCells._row`):
#: 16 MB, a window of some 8 by 8 km at 4 m cells; beyond it the rows are looked up by
#: key.
TABLE_CELLS = 1 << 22
#: Cells added on each side when the table grows to take in new ones.
TABLE_PAD = 64
#: Relative round-off slack of the cells' reaches (the distances are found to some
#: 1e-16 of the coordinates; this is a million times more).
SLACK = 1e-10


def segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance of each point p[k] to the segment a[k]-b[k], by the formula of GEOS's
    ``Distance::pointToSegment`` (square roots of sums, not hypot), so that it gives
    the numbers shapely's distances give (tested bit for bit)."""
    return _to_segments(p[:, 0], p[:, 1], *segment_terms(a, b))


def segment_terms(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, ...]:
    """What :func:`segment_distance` works out of each segment a[k]-b[k] alone: its ends'
    coordinates, its run and rise, their squared length and its root. Worked out once for
    segments measured many times (a pavement's edges, a chord against its candidates) and
    indexed, they are the same numbers."""
    dx, dy = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    len2 = dx * dx + dy * dy
    return a[:, 0], a[:, 1], b[:, 0], b[:, 1], dx, dy, len2, np.sqrt(len2)


def _to_segments(x: np.ndarray, y: np.ndarray, ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray,
                 dx: np.ndarray, dy: np.ndarray, len2: np.ndarray, root: np.ndarray) -> np.ndarray:
    """:func:`segment_distance` of the points (x, y) from the segments' terms
    (:func:`segment_terms`)."""
    px, py = x - ax, y - ay
    qx, qy = x - bx, y - by
    with np.errstate(divide="ignore", invalid="ignore"):
        r = (px * dx + py * dy) / len2
        s = ((ay - y) * dx - (ax - x) * dy) / len2
    across = np.abs(s) * root
    return np.where((len2 == 0) | (r <= 0.0), np.sqrt(px * px + py * py),
                    np.where(r >= 1.0, np.sqrt(qx * qx + qy * qy), across))


def chord_segment_distance(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Distance of each segment a[k]-b[k] to the segment c[k]-d[k], by the formula of
    GEOS's ``Distance::segmentToSegment``: 0 where they meet (by its own test), else the
    least of the four end-to-segment distances (:func:`segment_distance`). Tested bit
    for bit against shapely, touching and crossing pairs included."""
    return _chord_to_segments(segment_terms(a, b), segment_terms(c, d))


def _chord_to_segments(ab: tuple, cd: tuple) -> np.ndarray:
    """:func:`chord_segment_distance` from the two segments' terms (:func:`segment_terms`),
    their ends' coordinates read from them."""
    ax, ay, bx, by = ab[:4]
    cx, cy, dx, dy = cd[:4]
    out = np.minimum(np.minimum(_to_segments(ax, ay, *cd), _to_segments(bx, by, *cd)),
                     np.minimum(_to_segments(cx, cy, *ab), _to_segments(dx, dy, *ab)))
    boxes = ((np.minimum(ax, bx) <= np.maximum(cx, dx)) & (np.maximum(ax, bx) >= np.minimum(cx, dx))
             & (np.minimum(ay, by) <= np.maximum(cy, dy)) & (np.maximum(ay, by) >= np.minimum(cy, dy)))
    denom = (bx - ax) * (dy - cy) - (by - ay) * (dx - cx)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = ((ay - cy) * (dx - cx) - (ax - cx) * (dy - cy)) / denom
        s = ((ay - cy) * (bx - ax) - (ax - cx) * (by - ay)) / denom
    out = np.where(boxes & (denom != 0) & (r >= 0) & (r <= 1) & (s >= 0) & (s <= 1), 0.0, out)
    # a segment of length 0 is a point (GEOS tests a-b first)
    out = np.where((cx == dx) & (cy == dy), _to_segments(dx, dy, *ab), out)
    return np.where((ax == bx) & (ay == by), _to_segments(ax, ay, *cd), out)


def _slack(reach: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """Round-off slack of a reach from a cell centre: relative to the reach and to the
    coordinates (a point's cell is found by a rounded division)."""
    return SLACK * (1.0 + reach + np.abs(centre).max(axis=1))


class EdgeCells:
    """Exact distance from points to the nearest of ``segments``, and the side of the
    points far from every segment (see the module docstring).

    Parameters
    ----------
    tree : STRtree
        The tree of ``segments``.
    segments : array of 2-point LineStrings
    nearest : callable
        Distance from each of an array of points (shapely) to its nearest segment, as the
        tree finds it (:meth:`dxfturn.geom.pavement.PavementIndex.edge_distance`).
    area : shapely geometry, optional
        The region the segments bound (prepared: its cells' sides are tested with
        :func:`shapely.intersects_xy`). None: no sides are kept.
    cell : float
        :data:`CELL`.
    """

    def __init__(self, tree: STRtree, segments: np.ndarray, nearest: Callable[[np.ndarray], np.ndarray],
                 area: shapely.Geometry | None = None, cell: float = CELL) -> None:
        self.tree, self.nearest, self.area, self.cell = tree, nearest, area, float(cell)
        self.half = self.cell * np.sqrt(0.5)        # the cells' half-diagonal
        self.ends = shapely.get_coordinates(segments).reshape(-1, 2, 2)
        self.terms = tuple(np.ascontiguousarray(t) for t in segment_terms(self.ends[:, 0], self.ends[:, 1]))
        self.rows: dict[int, int] = {}
        # per cell (row): where its segments start in ``cand``, how many, its side (+1
        # inside, -1 outside, 0 an edge may cross it)
        self.start = np.zeros(0, np.int64)
        self.count = np.zeros(0, np.int64)
        self.side = np.zeros(0, np.int8)
        self.near = np.zeros(0)             # the distance from its centre to its nearest segment
        self.cand = np.zeros(0, np.int64)
        self.ij = np.zeros((0, 2), np.int64)     # each row's column and row of the grid
        self.n_rows = self.n_cand = 0
        # the rows by cell over a window of the grid (-1: not made), while it is small
        self.table: np.ndarray | None = None
        self.origin = np.zeros(2, np.int64)

    def distance(self, xy: np.ndarray, row: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Distance of each point (n, 2) to the nearest segment, and the side of its
        cell (+1 inside, -1 outside, 0 unknown: an edge may cross the cell); ``row``:
        the points' cells when :meth:`bounds` found them."""
        row = self._row(xy) if row is None else row
        j, at, count = self._candidates(row)
        member = np.repeat(np.arange(len(xy)), count)
        d = _to_segments(xy[member, 0], xy[member, 1], *(t[j] for t in self.terms))
        # every cell keeps its centre's nearest segment: no point has an empty run
        return np.minimum.reduceat(d, at), self.side[row]

    def bounds(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Bounds of each point's distance from its cell alone, nothing measured: the
        point is within the half-diagonal ``r`` of its cell's centre, whose distance ``D``
        is known, so its distance is at most ``D + r`` (``hi``) and at least ``D - r``
        (``lo``, signed: given only where the cell lies inside, -inf elsewhere), each
        widened by the slack (:func:`_slack`) to hold for the numbers :meth:`distance`
        works out. Also the points' rows, for :meth:`distance`."""
        row = self._row(xy)
        near = self.near[row]
        slack = _slack(near + self.half, xy)
        lo = np.where(self.side[row] > 0, near - self.half - slack, -np.inf)
        return row, lo, near + self.half + slack

    def chord_distance(self, a: np.ndarray, b: np.ndarray, near: np.ndarray) -> np.ndarray:
        """Distance of each chord a[k]-b[k] to the nearest segment, given ``near``: the
        distance of one of its ends, or an upper bound of it (see the module docstring).
        NaN for the chords whose cells cannot tell (the caller asks the tree)."""
        reach = near + np.hypot(*(b - a).T)
        row = np.full(len(a), -1, np.int64)
        for end in (b, a):          # a's cell where both tell, as the docstring has it
            r = self._row(end)
            tells = reach + _slack(reach, end) <= self.near[r] + self.half
            row[tells] = r[tells]
        out = np.full(len(a), np.nan)
        k = np.flatnonzero(row >= 0)
        if len(k):
            j, at, count = self._candidates(row[k])
            at_k = np.repeat(np.arange(len(k)), count)
            chords = segment_terms(a[k], b[k])
            d = _chord_to_segments(tuple(t[at_k] for t in chords), tuple(t[j] for t in self.terms))
            out[k] = np.minimum.reduceat(d, at)
        return out

    def _row(self, xy: np.ndarray) -> np.ndarray:
        """The row of each point's cell, the missing cells made: from the dense table of
        rows where it covers them (an index, no search), else by key."""
        ij = np.floor(xy / self.cell).astype(np.int64)
        if len(ij) and self._covers(ij):
            at = ij - self.origin
            rows = self.table[at[:, 0], at[:, 1]].astype(np.int64)
            miss = np.flatnonzero(rows < 0)
            if len(miss):
                # the missing cells once each, in key order (as the search by key makes them)
                keys, first, back = np.unique(ij[miss, 0] * KEY_SHIFT + ij[miss, 1], return_index=True,
                                              return_inverse=True)
                rows[miss] = self._add(keys, ij[miss[first]])[back.ravel()]
            return rows
        keys, first, back = np.unique(ij[:, 0] * KEY_SHIFT + ij[:, 1], return_index=True, return_inverse=True)
        rows = np.fromiter((self.rows.get(k, -1) for k in keys.tolist()), np.int64, len(keys))
        miss = np.flatnonzero(rows < 0)
        if len(miss):
            rows[miss] = self._add(keys[miss], ij[first[miss]])
        return rows[back.ravel()]

    def _covers(self, ij: np.ndarray) -> bool:
        """Whether the table covers the cells ``ij``, grown to if it stays within
        :data:`TABLE_CELLS`."""
        lo, hi = ij.min(axis=0), ij.max(axis=0)
        if self.table is not None:
            end = self.origin + self.table.shape
            if (lo >= self.origin).all() and (hi < end).all():
                return True
            lo, hi = np.minimum(lo, self.origin), np.maximum(hi, end - 1)
        lo, hi = lo - TABLE_PAD, hi + TABLE_PAD
        shape = hi - lo + 1
        if int(shape[0]) * int(shape[1]) > TABLE_CELLS:
            return False
        self.table = np.full(tuple(int(n) for n in shape), -1, np.int32)
        self.origin = lo
        # the cells made so far that the window holds; those beyond it (made by key while
        # the table could not have grown to them) are found by key, as they were
        made = self.ij[:self.n_rows] - lo
        inside = np.flatnonzero(((made >= 0) & (made < shape)).all(axis=1))
        self.table[made[inside, 0], made[inside, 1]] = inside
        return True

    def _candidates(self, row: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The segments of the cells ``row``, cell after cell; where each cell's start
        among them, and how many each has."""
        count = self.count[row]
        at = np.cumsum(count) - count
        j = self.cand[np.arange(int(count.sum())) + np.repeat(self.start[row] - at, count)]
        return j, at, count

    def _add(self, keys: np.ndarray, ij: np.ndarray) -> np.ndarray:
        """Make the cells of ``keys`` (columns and rows ``ij``); their rows."""
        centre = (ij + 0.5) * self.cell
        points = shapely.points(centre)
        near = self.nearest(points)
        reach = near + 2.0 * self.half
        ci, sj = self.tree.query(points, predicate="dwithin", distance=reach + _slack(reach, centre))
        order = np.argsort(ci, kind="stable")
        ci, sj = ci[order], sj[order]
        count = np.bincount(ci, minlength=len(keys))
        side = np.zeros(len(keys), np.int8)
        if self.area is not None:
            clear = near > self.half + _slack(self.half, centre)
            if clear.any():
                side[clear] = np.where(shapely.intersects_xy(self.area, centre[clear, 0], centre[clear, 1]), 1, -1)
        rows = self.n_rows + np.arange(len(keys))
        self.start = put(self.start, self.n_rows, self.n_cand + np.cumsum(count) - count)
        self.count = put(self.count, self.n_rows, count)
        self.side = put(self.side, self.n_rows, side)
        self.near = put(self.near, self.n_rows, near)
        self.cand = put(self.cand, self.n_cand, sj)
        self.n_rows += len(keys)
        self.n_cand += len(sj)
        self.ij = put(self.ij, self.n_rows - len(keys), ij)
        self.rows.update(zip(keys.tolist(), rows.tolist()))
        if self.table is not None:
            at = ij - self.origin
            inside = ((at >= 0) & (at < self.table.shape)).all(axis=1)
            self.table[at[inside, 0], at[inside, 1]] = rows[inside]
        return rows
