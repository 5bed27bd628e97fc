"""Guideline geometry: the path the aircraft's datum point follows.

A :class:`Guideline` is a chain of segments joined end to end, each a :class:`Line`,
an :class:`Arc` (exact, from DXF bulges and ARC entities) or a :class:`Curve` (a densely
sampled smooth curve, from SPLINE and ELLIPSE). Station ``s`` is arc length from the
start of the guideline. Everything here is in metres and local coordinates (see
DEVELOPERS.md); nothing here knows about DXF.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from dxfturn.errors import DxfturnError

from dxfturn.geom.nearest import NEAREST_BRUTE, _Arcs, _Lines, _PieceIndex, _signed
from dxfturn.geom.segments import Arc, Line
from dxfturn.geom.vectors import line_intersection, unit, wrap_angle

if TYPE_CHECKING:
    from collections.abc import Iterator, Sequence
    from dxfturn.geom.segments import Segment

#: Joints whose tangent directions differ by less than this are smooth (radians).
TANGENT_TOL = 1e-6



@dataclass
class Kink:
    """A joint where the guideline's direction jumps (a vertex drawn without an arc)."""

    station: float
    index: int          # segment index after the joint
    angle: float        # signed change of direction, radians (+ left)


@dataclass
class Guideline:
    """A chain of segments joined end to end.

    Parameters
    ----------
    segments : list of Segment
    gaps : list of float
        Size of each joint gap that was closed when the chain was built (drawing units
        converted to metres), for the report.
    """

    segments: list
    gaps: list = field(default_factory=list)

    def __post_init__(self) -> None:
        self.segments = [sg for sg in self.segments if sg.length > 0]
        if not self.segments:
            raise DxfturnError("the route has no length")
        lengths = np.array([sg.length for sg in self.segments])
        self.starts = np.concatenate([[0.0], np.cumsum(lengths)[:-1]])
        self.length = float(lengths.sum())
        self._arrays = None
        self._nearest = None
        self._brute = None
        self.kinks = []
        if len(self.segments) > 1:
            # the jumps wrapped at once (elementwise, the same numbers as one by one)
            heads = np.array([sg.start_heading for sg in self.segments[1:]])
            tails = np.array([sg.end_heading for sg in self.segments[:-1]])
            jumps = wrap_angle(heads - tails)
            for i in np.flatnonzero(np.abs(jumps) > TANGENT_TOL) + 1:
                self.kinks.append(Kink(float(self.starts[i]), int(i), float(jumps[i - 1])))

    @property
    def _lines(self) -> _Lines:
        """The straights as arrays (made on first use: many guidelines a run builds,
        joining paths, are never evaluated)."""
        return self._evaluators()[0]

    @property
    def _arcs(self) -> _Arcs:
        """The arcs as arrays (made on first use)."""
        return self._evaluators()[1]

    def _evaluators(self) -> tuple[_Lines, _Arcs]:
        # (a guideline pickled before these were lazy has none: made here all the same)
        if self.__dict__.get("_arrays") is None:
            self._arrays = _Lines(self.segments), _Arcs(self.segments)
        return self._arrays

    def locate(self, s: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Segment index and local station for each station ``s``."""
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        i = np.clip(np.searchsorted(self.starts, s, side="right") - 1, 0, len(self.segments) - 1)
        return i, s - self.starts[i]

    def _per_segment(self, method: str, s: float | np.ndarray, width: int) -> np.ndarray:
        s = np.atleast_1d(np.asarray(s, dtype=float))
        return self.evaluate_at(method, *self.locate(s), width)

    def evaluate_at(self, method: str, idx: np.ndarray, local: np.ndarray, width: int) -> np.ndarray:
        """``method`` ("point", "heading", "curvature") of each segment ``idx`` at its
        local station, as :meth:`locate` gives them: a caller that needs several of them
        at the same stations locates the stations once."""
        out = np.empty((len(idx), width) if width else len(idx))
        # straight segments and arcs at once: a densely drawn polyline has tens of thousands
        straight, round_ = self._lines.row[idx] >= 0, self._arcs.row[idx] >= 0
        if straight.any():
            out[straight] = self._lines.evaluate(method, self._lines.row[idx[straight]], local[straight])
        if round_.any():
            out[round_] = self._arcs.evaluate(method, self._arcs.row[idx[round_]], local[round_])
        rest = np.flatnonzero(~(straight | round_))
        for i, m in by_segment(idx[rest]):
            out[rest[m]] = getattr(self.segments[i], method)(local[rest[m]])
        return out

    def point(self, s: float | np.ndarray) -> np.ndarray:
        """Positions (n, 2) at stations ``s``."""
        return self._per_segment("point", s, 2)

    def heading(self, s: float | np.ndarray) -> np.ndarray:
        """Path direction phi (radians) at stations ``s``, continuous along the route."""
        return self._per_segment("heading", s, 0)

    def curvature(self, s: float | np.ndarray) -> np.ndarray:
        return self._per_segment("curvature", s, 0)

    def drawing_stations(self, step: float) -> np.ndarray:
        """Stations for drawing at about ``step`` spacing, every segment end included."""
        parts = [st + sg.drawing_stations(step) for st, sg in zip(self.starts, self.segments)]
        return np.unique(np.concatenate(parts))

    def project(self, pt: Sequence[float] | np.ndarray) -> tuple[float, float]:
        """(station, distance) of the guideline's nearest point to ``pt``."""
        s, d = self.project_many(np.atleast_2d(np.asarray(pt, float))[:1])
        return float(s[0]), float(d[0])

    def project_many(self, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Stations and distances of the guideline's nearest points to points (n, 2).

        The nearest segment is the first at the least distance, as :meth:`distance`
        measures it (each segment's own distance, exactly), and the station that of its
        nearest point, measured point by point.
        """
        pts = np.atleast_2d(np.asarray(pts, float))
        _, j, dist = self._nearest_piece(pts, 0, None, False)
        out = np.empty(len(pts))
        for k, i in enumerate(j.tolist()):
            out[k] = self.starts[i] + self.segments[i].project(pts[k:k + 1])[0]
        return out, dist

    def slice(self, a: float, b: float) -> "Guideline":
        """The part from station ``a`` to ``b``."""
        return Guideline(slice_chain(self.segments, np.append(self.starts, self.length), a, b))

    def reversed(self) -> "Guideline":
        """The same route travelled the other way."""
        return Guideline([sg.reversed() for sg in reversed(self.segments)], list(self.gaps))

    def offset(self, e: float) -> "Guideline":
        """The guideline offset sideways by ``e`` (left positive).

        At a kink the outer side is joined by an arc of radius ``|e|`` about the vertex
        and the inner side by trimming two lines to their intersection.
        """
        if e == 0:
            return self
        out = [self.segments[0].offset(e)]
        for i in range(1, len(self.segments)):
            nxt = self.segments[i].offset(e)
            kink = next((k for k in self.kinks if k.index == i), None)
            if kink is not None:
                vertex = self.segments[i].start
                prev = out[-1]
                outer = (kink.angle > 0) == (e < 0)
                if outer:
                    a0 = prev.end_heading + math.copysign(math.pi / 2, e)
                    out.append(Arc(tuple(vertex), abs(e), a0, kink.angle))
                elif isinstance(prev, Line) and isinstance(nxt, Line):
                    p = tuple(line_intersection(prev.p0, np.subtract(prev.p1, prev.p0),
                                                nxt.p0, np.subtract(nxt.p1, nxt.p0)))
                    out[-1] = Line(prev.p0, p)
                    nxt = Line(p, nxt.p1)
                else:
                    raise DxfturnError(
                        f"--guide-offset across the sharp vertex at station {kink.station:.1f} "
                        "next to a curve is not supported; draw the vertex with an arc"
                    )
            out.append(nxt)
        return Guideline(out, list(self.gaps))

    def _pieces(self, first: int, last: int | None, extend: bool) -> list:
        last = len(self.segments) - 1 if last is None else last
        pieces = [self.segments[i] for i in range(first, last + 1)]
        if extend:
            far = 1.0e4
            if first == 0:
                h0 = self.segments[0].start_heading
                p0 = self.segments[0].start
                pieces.append(Line(tuple(p0 - far * unit(h0)), tuple(p0)))
            if last == len(self.segments) - 1:
                h1 = self.segments[-1].end_heading
                p1 = self.segments[-1].end
                pieces.append(Line(tuple(p1), tuple(p1 + far * unit(h1))))
        return pieces

    def distance(self, pts: np.ndarray, first: int | np.ndarray = 0, last: int | np.ndarray | None = None,
                 extend: bool = False) -> np.ndarray:
        """Distance from points to the guideline (segments ``first`` to ``last`` only).

        ``first`` and ``last`` are segment indices, or arrays of one per point (each
        point's own window: one call where there would be one per window, the same
        pieces in the same order). With ``extend``, the route continues straight
        beyond its two ends (the aircraft comes from and goes on to a straight
        taxiway), so that a main gear still behind the first station measures its
        deviation from the line it is on, not from the route's end point.
        """
        return self._nearest_piece(np.atleast_2d(pts), first, last, extend)[2]

    def signed_distance(self, pts: np.ndarray, first: int | np.ndarray = 0, last: int | np.ndarray | None = None,
                        extend: bool = False) -> np.ndarray:
        """:meth:`distance`, positive left of the guideline and negative right of it
        (the side of the nearest segment)."""
        pts = np.atleast_2d(np.asarray(pts, float))
        pieces, j, dist = self._nearest_piece(pts, first, last, extend)
        arrays = self._brute[1:] if len(self.segments) <= NEAREST_BRUTE else (self._nearest.lines, self._nearest.arcs)
        return _signed(pts, pieces, j, dist, *arrays)

    def _nearest_piece(self, pts: np.ndarray, first: int | np.ndarray, last: int | np.ndarray | None,
                       extend: bool) -> tuple[list[Segment], np.ndarray, np.ndarray]:
        """(pieces, index of the nearest piece, its distance) for each point.

        The pieces are the segments (0 to n - 1) and the two straight extensions (n and
        n + 1). Up to NEAREST_BRUTE pieces every piece is measured; beyond, a tree of the
        pieces' boxes leaves only those that can be nearest (near-linear in the vertex
        count of a densely drawn centerline); both give the same exact distances.
        """
        n = len(self.segments)
        first = np.broadcast_to(np.asarray(first, int), (len(pts),))
        last = np.broadcast_to(np.asarray(n - 1 if last is None else last, int), (len(pts),))
        allowed = lambda i, j: ((j >= first[i]) & (j <= last[i])          # noqa: E731
                                | ((j == n) & extend & (first[i] == 0))
                                | ((j == n + 1) & extend & (last[i] == n - 1)))
        if n <= NEAREST_BRUTE:
            if self._brute is None:
                pieces = self._pieces(0, n - 1, True)
                self._brute = pieces, _Lines(pieces), _Arcs(pieces)
            pieces, lines, arcs = self._brute
            dist = lines.distances(pts)
            arcs.distances(pts, dist)
            for k in np.flatnonzero((lines.row < 0) & (arcs.row < 0)):
                dist[k] = pieces[k].distance(pts)
            dist = np.where(allowed(np.arange(len(pts))[None, :], np.arange(len(pieces))[:, None]), dist, np.inf)
            j = np.argmin(dist, axis=0)
            return pieces, j, dist[j, np.arange(len(pts))]
        if self._nearest is None:
            self._nearest = _PieceIndex(self._pieces(0, n - 1, True))
        return self._nearest.pieces, *self._nearest.nearest(pts, allowed, (first, last, extend))



def slice_chain(segs: Sequence[Segment], starts: np.ndarray, a: float, b: float) -> list:
    """The pieces of a chain between stations ``a`` and ``b``; ``starts`` holds each
    piece's start station and then the chain's length (the one slicing of a chain:
    :meth:`Guideline.slice`, the joints of :func:`dxfturn.motion.movements.joined`)."""
    out = []
    starts = np.asarray(starts, float)
    # only the pieces that can reach into [a, b]: the others give nothing below (a piece
    # starting at or past b; one ending, to round-off, before a)
    i0 = int(np.searchsorted(starts[1:], a - 1e-6, side="left"))
    i1 = int(np.searchsorted(starts[:-1], b, side="left"))
    for sg, s0 in zip(segs[i0:i1], starts[i0:i1]):
        lo, hi = max(a, s0), min(b, s0 + sg.length)
        if hi - lo > 1e-9:
            out.append(sg if (lo - s0 < 1e-12 and s0 + sg.length - hi < 1e-12) else sg.sub(lo - s0, hi - s0))
    return out


def by_segment(idx: np.ndarray) -> Iterator[tuple[int, slice | np.ndarray]]:
    """(segment index, its stations) for each segment present in ``idx``, in order.

    The stations are a slice when ``idx`` is sorted (stations in order, the usual
    case), else an index array; either way each segment's stations come in their
    original order, and all of them in one pass, so that evaluating a long
    guideline costs no more per station than a short one.
    """
    idx = np.asarray(idx)
    if len(idx) < 2 or np.all(idx[1:] >= idx[:-1]):
        cuts = np.flatnonzero(idx[1:] != idx[:-1]) + 1
        bounds = np.concatenate([[0], cuts, [len(idx)]])
        return [(int(idx[a]), slice(int(a), int(b))) for a, b in zip(bounds[:-1], bounds[1:]) if b > a]
    order = np.argsort(idx, kind="stable")
    ordered = idx[order]
    cuts = np.flatnonzero(ordered[1:] != ordered[:-1]) + 1
    return [(int(part[0]), rows) for part, rows in zip(np.split(ordered, cuts), np.split(order, cuts))]



def turn(radius: float, deflection_deg: float, lead_in: float, lead_out: float,
         left: bool = True) -> Guideline:
    """A textbook turn: straight, circular arc, straight.

    The entry straight runs along +x and ends at the curve's start (PC) at the origin.

    Parameters
    ----------
    radius : float
        Centerline radius R.
    deflection_deg : float
        Change of direction of the turn, degrees (0 < Delta <= 360).
    lead_in, lead_out : float
        Lengths of the straights before the PC and after the PT.
    left : bool
        Turn direction.
    """
    sign = 1.0 if left else -1.0
    sweep = sign * math.radians(deflection_deg)
    entry = Line((-lead_in, 0.0), (0.0, 0.0))
    arc = Arc((0.0, sign * radius), radius, -sign * math.pi / 2, sweep)
    end, h = arc.end, arc.end_heading
    exit_ = Line(tuple(end), tuple(end + lead_out * np.array([math.cos(h), math.sin(h)])))
    return Guideline([entry, arc, exit_])
