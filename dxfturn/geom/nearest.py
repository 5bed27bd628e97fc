"""The nearest piece of a chain of segments to many points, exactly and fast.

Straight pieces and arcs are measured as arrays; beyond :data:`NEAREST_BRUTE` pieces a
tree of the pieces' boxes leaves only those that can be nearest. Used by
:meth:`dxfturn.geom.guideline.Guideline.distance`.
"""
from __future__ import annotations

from typing import TYPE_CHECKING


import numpy as np
import shapely


from dxfturn.geom.segments import Arc, Line
from dxfturn.geom.vectors import TAU, unit

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence
    from dxfturn.geom.segments import Segment


def _signed(pts: np.ndarray, pieces: Sequence[Segment], j: np.ndarray, dist: np.ndarray,
            lines: _Lines | None = None, arcs: _Arcs | None = None) -> np.ndarray:
    """``dist`` signed by the side of each point's nearest piece ``pieces[j]``; with the
    pieces' ``lines`` and ``arcs`` as arrays, those sides all at once (each piece's own
    ``side``, operation for operation)."""
    sides = np.full(len(pts), np.nan)
    if lines is not None:
        for kind in (lines, arcs):
            rows = kind.row[j]
            m = rows >= 0
            if m.any():
                sides[m] = kind.side(rows[m], pts[m])
    rest = np.flatnonzero(np.isnan(sides))
    for k in np.unique(j[rest]):
        m = rest[j[rest] == k]
        sides[m] = pieces[k].side(pts[m])
    return sides * dist


#: Up to this many pieces, a distance query measures every piece.
NEAREST_BRUTE = 48

#: Beyond NEAREST_BRUTE pieces, windows of at most this many pieces a point (on
#: average) are measured pair by pair rather than through the tree of boxes.
WINDOW_PAIRS = 48


def _rows_of(pieces: Sequence[Segment], kind: type[Segment]) -> tuple[np.ndarray, list[tuple[int, Segment]]]:
    """(row of each piece among those of ``kind``, or -1; the [(index, piece)] of that kind)."""
    row = np.full(len(pieces), -1, dtype=int)
    chosen = [(k, sg) for k, sg in enumerate(pieces) if isinstance(sg, kind)]
    for r, (k, _) in enumerate(chosen):
        row[k] = r
    return row, chosen


def _line_side(p0: np.ndarray, u: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """``Line.side`` of each point for the line through p0[k] along unit u[k]."""
    rel = pts - p0
    return np.where(u[:, 0] * rel[:, 1] - u[:, 1] * rel[:, 0] >= 0.0, 1.0, -1.0)


class _Lines:
    """The straight segments of a list of pieces as arrays (``row[k]`` is piece k's row, or -1)."""

    def __init__(self, pieces: Sequence[Segment]) -> None:
        self.row, lines = _rows_of(pieces, Line)
        self.p0 = np.array([sg.p0 for _, sg in lines], float).reshape(-1, 2)
        self.phi = np.array([sg._phi for _, sg in lines], float)
        self.u = unit(self.phi).reshape(-1, 2)
        self.length = np.array([sg.length for _, sg in lines], float)

    def evaluate(self, method: str, rows: np.ndarray, local: np.ndarray) -> np.ndarray:
        """``Line.point``, ``heading`` or ``curvature`` of rows ``rows`` at local stations."""
        if method == "point":
            return self.p0[rows] + local[:, None] * self.u[rows]
        if method == "heading":
            return self.phi[rows]
        return np.zeros(len(rows))

    def side(self, rows: np.ndarray, pts: np.ndarray) -> np.ndarray:
        """``Line.side`` of each point for the line of the same position in ``rows``."""
        return _line_side(self.p0[rows], self.u[rows], pts)

    def distances(self, pts: np.ndarray) -> np.ndarray:
        """(pieces, points) array: ``Line.distance`` of every point to every straight
        piece (rows of other pieces are left undefined)."""
        out = np.empty((len(self.row), len(pts)))
        straight = self.row >= 0
        rows = self.row[straight]
        pairs = self.distance(np.repeat(rows, len(pts)), np.tile(pts, (len(rows), 1)))
        out[straight] = pairs.reshape(len(rows), len(pts))
        return out

    def distance(self, rows: np.ndarray, pts: np.ndarray) -> np.ndarray:
        """``Line.distance`` of each point to the line of the same position in ``rows``."""
        rel = pts - self.p0[rows]
        u = self.u[rows]
        t = np.clip(rel[:, 0] * u[:, 0] + rel[:, 1] * u[:, 1], 0.0, self.length[rows])
        return np.hypot(rel[:, 0] - t * u[:, 0], rel[:, 1] - t * u[:, 1])


class _Arcs:
    """The arcs of a list of pieces as arrays (``row[k]`` is piece k's row, or -1)."""

    def __init__(self, pieces: Sequence[Segment]) -> None:
        self.row, arcs = _rows_of(pieces, Arc)
        self._pieces, self._tangents = [sg for _, sg in arcs], None
        self.center = np.array([sg.center for _, sg in arcs], float).reshape(-1, 2)
        self.radius = np.array([sg.radius for _, sg in arcs], float)
        self.start_angle = np.array([sg.start_angle for _, sg in arcs], float)
        self.sign = np.array([sg.sign for _, sg in arcs], float)
        self.span = np.array([abs(sg.sweep) for _, sg in arcs], float)
        self.start = np.array([sg.start for _, sg in arcs], float).reshape(-1, 2)
        self.end = np.array([sg.end for _, sg in arcs], float).reshape(-1, 2)

    def side(self, rows: np.ndarray, pts: np.ndarray) -> np.ndarray:
        """``Arc.side`` of each point for the arc of the same position in ``rows``: the
        side of the circle inside the arc's span, beyond it that of the nearer end's
        tangent line (:meth:`Arc.end_tangents`, made once per arc)."""
        if self._tangents is None:
            ends = [sg.end_tangents() for sg in self._pieces]
            self._tangents = [(np.array([ln.p0 for ln, _ in ends], float).reshape(-1, 2),
                               unit(np.array([ln._phi for ln, _ in ends], float)).reshape(-1, 2)),
                              (np.array([ln.p0 for _, ln in ends], float).reshape(-1, 2),
                               unit(np.array([ln._phi for _, ln in ends], float)).reshape(-1, 2))]
        sign = self.sign[rows]
        dx, dy = pts[:, 0] - self.center[rows, 0], pts[:, 1] - self.center[rows, 1]
        radial = np.where(np.hypot(dx, dy) < self.radius[rows], sign, -sign)
        start, end = self.start[rows], self.end[rows]
        near_start = np.hypot(*(pts - start).T) <= np.hypot(*(pts - end).T)
        (p0s, us), (p0e, ue) = self._tangents
        at_start = _line_side(p0s[rows], us[rows], pts)
        at_end = _line_side(p0e[rows], ue[rows], pts)
        within = np.mod(sign * (np.arctan2(dy, dx) - self.start_angle[rows]), TAU) <= self.span[rows]
        return np.where(within, radial, np.where(near_start, at_start, at_end))

    def evaluate(self, method: str, rows: np.ndarray, local: np.ndarray) -> np.ndarray:
        """``Arc.point``, ``heading`` or ``curvature`` of rows ``rows`` at local stations,
        by the same operations in the same order (bit for bit each arc's own numbers)."""
        sign, radius = self.sign[rows], self.radius[rows]
        if method == "curvature":
            return sign / radius
        polar = self.start_angle[rows] + sign * local / radius
        if method == "heading":
            return polar + sign * (np.pi / 2)
        return self.center[rows] + radius[:, None] * unit(polar)

    def distance(self, rows: np.ndarray, pts: np.ndarray) -> np.ndarray:
        """``Arc.distance`` of each point to the arc of the same position in ``rows``
        (the same operations in the same order: each arc's own numbers)."""
        dx, dy = pts[:, 0] - self.center[rows, 0], pts[:, 1] - self.center[rows, 1]
        radial = np.abs(np.hypot(dx, dy) - self.radius[rows])
        start, end = self.start[rows], self.end[rows]
        ends = np.minimum(np.hypot(pts[:, 0] - start[:, 0], pts[:, 1] - start[:, 1]),
                          np.hypot(pts[:, 0] - end[:, 0], pts[:, 1] - end[:, 1]))
        within = np.mod(self.sign[rows] * (np.arctan2(dy, dx) - self.start_angle[rows]), TAU) <= self.span[rows]
        return np.where(within, radial, ends)

    def distances(self, pts: np.ndarray, out: np.ndarray) -> np.ndarray:
        """``Arc.distance`` of every point to every arc, into the arcs' rows of ``out``
        (:meth:`distance` of every pair)."""
        if not len(self.radius):
            return out
        rows = np.arange(len(self.radius))
        pairs = self.distance(np.repeat(rows, len(pts)), np.tile(pts, (len(rows), 1)))
        out[self.row >= 0] = pairs.reshape(len(rows), len(pts))
        return out


def _arc_extremes(arc: Arc) -> np.ndarray:
    """The arc's two ends and the points of its circle furthest along +-x and +-y that it
    passes: their box is the arc's box exactly (a polygon of the arc, chords outside it,
    lies beyond its ends: its box missed points just inside them)."""
    quarter = np.arange(4) * (np.pi / 2.0)
    passed = np.mod(arc.sign * (quarter - arc.start_angle), TAU) <= abs(arc.sweep)
    ext = np.asarray(arc.center, float) + arc.radius * unit(quarter[passed])
    return np.vstack([np.asarray(arc.start, float), np.asarray(arc.end, float), ext.reshape(-1, 2)])


class _PieceIndex:
    """Nearest piece of a guideline to points (see :meth:`Guideline._nearest_piece`)."""

    #: Search radius around a point without a nearest box (metres); widened until the
    #: nearest allowed piece is certain.
    RADIUS = 20.0

    def __init__(self, pieces: Sequence[Segment]) -> None:
        self.pieces = pieces
        self.lines, self.arcs = _Lines(pieces), _Arcs(pieces)
        lo, hi = np.empty((len(pieces), 2)), np.empty((len(pieces), 2))
        straight = self.lines.row >= 0
        ends = self.lines.p0 + self.lines.u * self.lines.length[:, None]
        lo[straight] = np.minimum(self.lines.p0, ends)
        hi[straight] = np.maximum(self.lines.p0, ends)
        for k in np.flatnonzero(~straight):
            sg = pieces[k]
            xy = _arc_extremes(sg) if isinstance(sg, Arc) else sg.xy
            lo[k], hi[k] = xy.min(axis=0), xy.max(axis=0)
        self.tree = shapely.STRtree(shapely.box(lo[:, 0], lo[:, 1], hi[:, 0], hi[:, 1]))

    def _exact(self, i: np.ndarray, j: np.ndarray, pts: np.ndarray) -> np.ndarray:
        """Distances of points ``pts[i]`` to pieces ``j`` (pairwise)."""
        out = np.empty(len(i))
        rows = self.lines.row[j]
        straight = rows >= 0
        out[straight] = self.lines.distance(rows[straight], pts[i[straight]])
        arc_rows = self.arcs.row[j]
        arc = arc_rows >= 0
        if arc.any():
            out[arc] = self.arcs.distance(arc_rows[arc], pts[i[arc]])
        for k in np.unique(j[~(straight | arc)]):
            m = j == k
            out[m] = self.pieces[k].distance(pts[i[m]])
        return out

    def nearest(self, pts: np.ndarray, allowed: Callable[[np.ndarray, np.ndarray], np.ndarray],
                window: tuple[np.ndarray, np.ndarray, bool] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(index of the nearest allowed piece, its distance) for each point.

        ``allowed`` is a function of (point indices, piece indices) giving which pairs
        are allowed (each point's own window). ``window`` is the same thing as data:
        (first, last, extend), each point's allowed segments ``first[i]..last[i]`` and,
        with ``extend``, the straight extension beyond an end the window reaches.

        Every piece nearer than r has its box within r: once the nearest candidate
        within r is at most r away, no other piece can be nearer. Where the windows are
        narrow (at most :data:`WINDOW_PAIRS` pieces a point on average), every allowed
        pair is measured instead: the same exact distances of the same pairs, without
        the tree (a sweep's windows span a few datum lengths of a long guideline).
        """
        if window is not None:
            pairs = self._window_pairs(len(pts), *window)
            if pairs is not None:
                return self._best(len(pts), *pairs, pts, ordered=True)
        n = len(pts)
        points = shapely.points(pts)
        best_j, best_d = np.full(n, -1, dtype=int), np.full(n, np.inf)
        # the piece of the nearest box bounds the search (the distance to it): on a densely
        # drawn line few boxes lie within it
        i0, j0 = self.tree.query_nearest(points, all_matches=False)
        radius = np.full(n, self.RADIUS)
        radius[i0] = self._exact(i0, j0, pts) * (1 + 1e-9) + 1e-9
        todo = np.arange(n)
        while todo.size:
            i, j = self.tree.query(points[todo], predicate="dwithin", distance=radius[todo])
            i = todo[i]
            keep = allowed(i, j)
            i, j = i[keep], j[keep]
            j_, d_ = self._best(len(pts), i, j, pts)
            seen = np.isfinite(d_)
            best_j[seen], best_d[seen] = j_[seen], d_[seen]
            unsure = todo[~(best_d[todo] <= radius[todo])]
            radius[unsure] = np.where(np.isfinite(best_d[unsure]), best_d[unsure] * (1 + 1e-9) + 1e-9,
                                      radius[unsure] * 8.0)
            todo = unsure
            if todo.size and radius[todo].min() > 1e9:
                raise ValueError("no piece of the guideline is within reach of a point")
        return best_j, best_d

    def _best(self, n: int, i: np.ndarray, j: np.ndarray, pts: np.ndarray,
              ordered: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """(nearest piece, its distance) of each of ``n`` points among the pairs (i, j):
        the smallest distance, then the lowest piece index (-1 and inf for a point in
        no pair). ``ordered``: the pairs come by point, and by piece within a point."""
        best_j, best_d = np.full(n, -1, dtype=int), np.full(n, np.inf)
        if not len(i):
            return best_j, best_d
        if not ordered:
            order = np.lexsort((j, i))
            i, j = i[order], j[order]
        d = self._exact(i, j, pts)
        # by point then piece: each point's minimum, then the first pair that has it
        starts = np.flatnonzero(np.r_[True, i[1:] != i[:-1]])
        low = np.minimum.reduceat(d, starts)
        at = np.flatnonzero(d == np.repeat(low, np.diff(np.r_[starts, len(i)])))
        first = at[np.r_[True, i[at][1:] != i[at][:-1]]]
        best_j[i[first]], best_d[i[first]] = j[first], d[first]
        return best_j, best_d

    def _window_pairs(self, n: int, first: np.ndarray, last: np.ndarray,
                      extend: bool) -> tuple[np.ndarray, np.ndarray] | None:
        """Every allowed (point, piece) pair of the windows, or None when there are more
        than :data:`WINDOW_PAIRS` a point (the tree is then cheaper) or a point has none."""
        segs = len(self.pieces) - 2
        count = np.maximum(last - first + 1, 0)
        if not n or count.sum() > WINDOW_PAIRS * n:
            return None
        i = np.repeat(np.arange(n), count)
        j = first[i] + (np.arange(len(i)) - np.repeat(np.cumsum(count) - count, count))
        if extend:
            before, after = np.flatnonzero(first == 0), np.flatnonzero(last == segs - 1)
            i = np.concatenate([i, before, after])
            j = np.concatenate([j, np.full(len(before), segs), np.full(len(after), segs + 1)])
            # by point, and within a point by piece (the two extensions come last, in order)
            order = np.argsort(i, kind="stable")
            i, j = i[order], j[order]
        if not len(i) or i[0] != 0 or np.any(np.diff(i) > 1) or i[-1] != n - 1:
            return None             # a point with no pair
        return i, j
