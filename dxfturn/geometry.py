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

import numpy as np

from .errors import DxfturnError

TAU = 2.0 * math.pi

#: Joints whose tangent directions differ by less than this are smooth (radians).
TANGENT_TOL = 1e-6


def wrap_angle(a):
    """Wrap angles to (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(a, dtype=float), TAU)


def unit(angle):
    """Unit vectors (n, 2) for heading angles."""
    # filled in place rather than np.stack: the same numbers, without stack's overhead
    # on the millions of small arrays a run's refinements make
    angle = np.asarray(angle, dtype=float)
    out = np.empty(angle.shape + (2,))
    np.cos(angle, out=out[..., 0])
    np.sin(angle, out=out[..., 1])
    return out


def left_normal(angle):
    """Left-pointing unit normals (n, 2) for heading angles."""
    angle = np.asarray(angle, dtype=float)
    out = np.empty(angle.shape + (2,))
    np.negative(np.sin(angle), out=out[..., 0])
    np.cos(angle, out=out[..., 1])
    return out


class Segment:
    """One piece of a guideline, parametrised by its own arc length ``s`` in [0, length]."""

    kind = "segment"
    length: float

    def point(self, s):
        raise NotImplementedError

    def heading(self, s):
        raise NotImplementedError

    def curvature(self, s):
        raise NotImplementedError

    def reversed(self) -> "Segment":
        raise NotImplementedError

    def offset(self, e: float) -> "Segment":
        raise NotImplementedError

    def distance(self, pts):
        raise NotImplementedError

    def side(self, pts):
        """+1 for points left of the segment (seen along it), -1 right, from its nearest point."""
        raise NotImplementedError

    def project(self, pts):
        """Local station of the nearest point of the segment to each point."""
        raise NotImplementedError

    def sub(self, a: float, b: float) -> "Segment":
        """The piece from local station ``a`` to ``b`` (a < b)."""
        raise NotImplementedError

    @property
    def start(self):
        return self.point(np.array([0.0]))[0]

    @property
    def end(self):
        return self.point(np.array([self.length]))[0]

    @property
    def start_heading(self) -> float:
        return float(self.heading(np.array([0.0]))[0])

    @property
    def end_heading(self) -> float:
        return float(self.heading(np.array([self.length]))[0])

    def drawing_stations(self, step: float) -> np.ndarray:
        """Stations at which to draw this segment at about ``step`` spacing, ends included."""
        n = max(1, int(math.ceil(self.length / step)))
        return np.linspace(0.0, self.length, n + 1)


@dataclass(frozen=True)
class Line(Segment):
    """Straight segment from ``p0`` to ``p1``."""

    p0: tuple
    p1: tuple
    kind = "line"

    def __post_init__(self):
        d = np.subtract(self.p1, self.p0)
        object.__setattr__(self, "length", float(math.hypot(*d)))
        object.__setattr__(self, "_phi", float(math.atan2(d[1], d[0])))

    def point(self, s):
        s = np.asarray(s, dtype=float)
        return np.asarray(self.p0, float) + s[:, None] * unit(self._phi)[None, :]

    def heading(self, s):
        return np.full(np.shape(s), self._phi)

    def curvature(self, s):
        return np.zeros(np.shape(s))

    def reversed(self):
        return Line(self.p1, self.p0)

    def offset(self, e):
        n = left_normal(self._phi) * e
        return Line(tuple(np.add(self.p0, n)), tuple(np.add(self.p1, n)))

    def distance(self, pts):
        pts = np.atleast_2d(pts)
        p0 = np.asarray(self.p0, float)
        u = unit(self._phi)
        rel = pts - p0
        t = np.clip(rel @ u, 0.0, self.length)
        return np.hypot(*(rel - t[:, None] * u).T)

    def project(self, pts):
        rel = np.atleast_2d(pts) - np.asarray(self.p0, float)
        return np.clip(rel @ unit(self._phi), 0.0, self.length)

    def sub(self, a, b):
        p = self.point(np.array([a, b]))
        return Line(tuple(p[0]), tuple(p[1]))

    def side(self, pts):
        rel = np.atleast_2d(pts) - np.asarray(self.p0, float)
        u = unit(self._phi)
        return np.where(u[0] * rel[:, 1] - u[1] * rel[:, 0] >= 0.0, 1.0, -1.0)


@dataclass(frozen=True)
class Arc(Segment):
    """Circular arc about ``center``.

    Parameters
    ----------
    center : (x, y)
    radius : float
    start_angle : float
        Polar angle (radians) of the start point seen from the centre.
    sweep : float
        Signed angle travelled: positive counter-clockwise (a left turn for the
        aircraft), negative clockwise (a right turn).
    """

    center: tuple
    radius: float
    start_angle: float
    sweep: float
    kind = "arc"

    def __post_init__(self):
        if self.radius <= 0 or self.sweep == 0:
            raise DxfturnError(f"degenerate arc (radius {self.radius}, sweep {self.sweep})")
        object.__setattr__(self, "length", float(self.radius * abs(self.sweep)))

    @property
    def sign(self) -> float:
        """+1 for a left (counter-clockwise) turn, -1 for a right turn."""
        return 1.0 if self.sweep > 0 else -1.0

    @property
    def deflection(self) -> float:
        """Change of direction, radians, unsigned."""
        return abs(self.sweep)

    def polar(self, s):
        return self.start_angle + self.sign * np.asarray(s, dtype=float) / self.radius

    def point(self, s):
        return np.asarray(self.center, float) + self.radius * unit(self.polar(s))

    def heading(self, s):
        return self.polar(s) + self.sign * (math.pi / 2)

    def curvature(self, s):
        return np.full(np.shape(s), self.sign / self.radius)

    def reversed(self):
        return Arc(self.center, self.radius, self.start_angle + self.sweep, -self.sweep)

    def offset(self, e):
        r = self.radius - self.sign * e
        if r <= 0:
            raise DxfturnError(
                f"offset {e:g} m does not fit inside an arc of radius {self.radius:g} m; "
                "use a smaller --guide-offset"
            )
        return Arc(self.center, r, self.start_angle, self.sweep)

    def within(self, pts):
        """True where a point's polar angle lies inside the arc's angular span."""
        pts = np.atleast_2d(pts)
        ang = np.arctan2(pts[:, 1] - self.center[1], pts[:, 0] - self.center[0])
        rel = np.mod(self.sign * (ang - self.start_angle), TAU)
        return rel <= abs(self.sweep)

    def distance(self, pts):
        pts = np.atleast_2d(pts)
        radial = np.abs(np.hypot(pts[:, 0] - self.center[0], pts[:, 1] - self.center[1]) - self.radius)
        ends = np.minimum(np.hypot(*(pts - self.start).T), np.hypot(*(pts - self.end).T))
        return np.where(self.within(pts), radial, ends)

    def project(self, pts):
        pts = np.atleast_2d(pts)
        ang = np.arctan2(pts[:, 1] - self.center[1], pts[:, 0] - self.center[0])
        rel = np.mod(self.sign * (ang - self.start_angle), TAU)
        # beyond the span: the nearer end (the gap is split at the far side of the circle)
        over = rel > abs(self.sweep)
        back = rel > abs(self.sweep) / 2.0 + math.pi
        rel = np.where(over, np.where(back, 0.0, abs(self.sweep)), rel)
        return rel * self.radius

    def sub(self, a, b):
        return Arc(self.center, self.radius, float(self.polar(a)), self.sign * (b - a) / self.radius)

    def side(self, pts):
        pts = np.atleast_2d(pts)
        inside = np.hypot(pts[:, 0] - self.center[0], pts[:, 1] - self.center[1]) < self.radius
        radial = np.where(inside, self.sign, -self.sign)
        # beyond the arc's span the nearest point is an end: the side of its tangent line
        near_start = np.hypot(*(pts - self.start).T) <= np.hypot(*(pts - self.end).T)
        at_start = Line(tuple(self.start - unit(self.start_heading)), tuple(self.start)).side(pts)
        at_end = Line(tuple(self.end), tuple(self.end + unit(self.end_heading))).side(pts)
        return np.where(self.within(pts), radial, np.where(near_start, at_start, at_end))

    def drawing_stations(self, step):
        # at least one point every 2 degrees so arcs look round at any step
        n = max(1, int(math.ceil(self.length / step)), int(math.ceil(abs(self.sweep) / math.radians(2))))
        return np.linspace(0.0, self.length, n + 1)


class Curve(Segment):
    """A smooth curve that is neither line nor arc, sampled densely.

    Built from points, unit tangents and curvature at nodes spaced by arc length;
    positions between nodes come from cubic Hermite interpolation (error of order
    h^4 kappa^3), headings and curvature from linear interpolation. The steering law
    is integrated numerically on it (see :mod:`dxfturn.kinematics`).
    """

    kind = "curve"

    def __init__(self, s, xy, phi, kappa):
        self.s = np.asarray(s, dtype=float) - float(s[0])
        self.xy = np.asarray(xy, dtype=float)
        self.phi = np.unwrap(np.asarray(phi, dtype=float))
        self.kappa = np.asarray(kappa, dtype=float)
        self.length = float(self.s[-1])
        if self.length <= 0:
            raise DxfturnError("a curve of zero length cannot be a guideline")

    @classmethod
    def from_derivatives(cls, pts, d1, d2):
        """Curve from samples of a parametric curve r(t) at a dense, increasing t grid.

        Parameters
        ----------
        pts, d1, d2 : (n, 2) arrays
            r(t), r'(t) and r''(t) at the same parameter values, equally spaced in t.
        """
        pts, d1, d2 = (np.asarray(a, dtype=float) for a in (pts, d1, d2))
        speed = np.hypot(d1[:, 0], d1[:, 1])
        if np.any(speed == 0):
            raise DxfturnError("curve has a cusp (zero tangent); redraw it without one")
        phi = np.arctan2(d1[:, 1], d1[:, 0])
        kappa = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / speed**3
        # arc length from the chords, each lengthened by the arc/chord ratio of a circle
        # of the local curvature (arc = c (1 + c^2 k^2 / 24 + ...)): independent of how
        # the parameter is spaced, and exact to O(c^5 k^4) per chord
        chords = np.hypot(*np.diff(pts, axis=0).T)
        k_mid = 0.5 * (kappa[1:] + kappa[:-1])
        s = np.concatenate([[0.0], np.cumsum(chords * (1.0 + (chords * k_mid) ** 2 / 24.0))])
        return cls(s, pts, phi, kappa)

    def _locate(self, s):
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        i = np.clip(np.searchsorted(self.s, s, side="right") - 1, 0, len(self.s) - 2)
        h = self.s[i + 1] - self.s[i]
        u = (s - self.s[i]) / h
        return i, u, h

    def point(self, s):
        i, u, h = self._locate(s)
        m0 = unit(self.phi[i]) * h[:, None]
        m1 = unit(self.phi[i + 1]) * h[:, None]
        u = u[:, None]
        h00 = 2 * u**3 - 3 * u**2 + 1
        h10 = u**3 - 2 * u**2 + u
        h01 = -2 * u**3 + 3 * u**2
        h11 = u**3 - u**2
        return h00 * self.xy[i] + h10 * m0 + h01 * self.xy[i + 1] + h11 * m1

    def heading(self, s):
        i, u, _ = self._locate(s)
        return self.phi[i] + u * (self.phi[i + 1] - self.phi[i])

    def curvature(self, s):
        i, u, _ = self._locate(s)
        return self.kappa[i] + u * (self.kappa[i + 1] - self.kappa[i])

    def reversed(self):
        return Curve(self.length - self.s[::-1], self.xy[::-1], self.phi[::-1] + math.pi, -self.kappa[::-1])

    def offset(self, e):
        if np.any(self.kappa * e >= 1.0):
            raise DxfturnError(f"offset {e:g} m is larger than the curve's radius somewhere")
        xy = self.xy + e * left_normal(self.phi)
        ds = np.diff(self.s) * (1.0 - e * 0.5 * (self.kappa[1:] + self.kappa[:-1]))
        s = np.concatenate([[0.0], np.cumsum(ds)])
        return Curve(s, xy, self.phi, self.kappa / (1.0 - e * self.kappa))

    def distance(self, pts):
        pts = np.atleast_2d(pts)
        a, b = self.xy[:-1], self.xy[1:]
        ab = b - a
        best = np.full(len(pts), np.inf)
        for k in range(0, len(pts), 256):  # bounded memory on long curves
            p = pts[k : k + 256, None, :]
            t = np.clip(np.sum((p - a) * ab, axis=2) / np.sum(ab * ab, axis=1), 0.0, 1.0)
            dist = np.hypot(*(p - (a + t[..., None] * ab)).transpose(2, 0, 1))
            best[k : k + 256] = dist.min(axis=1)
        return best

    def project(self, pts):
        pts = np.atleast_2d(pts)
        a, b = self.xy[:-1], self.xy[1:]
        ab = b - a
        out = np.empty(len(pts))
        for k in range(0, len(pts), 256):
            p = pts[k : k + 256, None, :]
            t = np.clip(np.sum((p - a) * ab, axis=2) / np.sum(ab * ab, axis=1), 0.0, 1.0)
            j = np.argmin(np.hypot(*(p - (a + t[..., None] * ab)).transpose(2, 0, 1)), axis=1)
            tj = t[np.arange(len(j)), j]
            out[k : k + 256] = self.s[j] + tj * (self.s[j + 1] - self.s[j])
        return out

    def sub(self, a, b):
        inner = (self.s > a) & (self.s < b)
        s = np.concatenate([[a], self.s[inner], [b]])
        return Curve(s, self.point(s), self.heading(s), self.curvature(s))

    def side(self, pts):
        pts = np.atleast_2d(pts)
        a, b = self.xy[:-1], self.xy[1:]
        out = np.empty(len(pts))
        for k in range(0, len(pts), 256):
            p = pts[k : k + 256, None, :]
            ab = b - a
            t = np.clip(np.sum((p - a) * ab, axis=2) / np.sum(ab * ab, axis=1), 0.0, 1.0)
            j = np.argmin(np.hypot(*(p - (a + t[..., None] * ab)).transpose(2, 0, 1)), axis=1)
            rel = pts[k : k + 256] - a[j]
            out[k : k + 256] = np.where(ab[j, 0] * rel[:, 1] - ab[j, 1] * rel[:, 0] >= 0.0, 1.0, -1.0)
        return out

    def drawing_stations(self, step):
        n = max(1, int(math.ceil(self.length / step)))
        return np.union1d(np.linspace(0.0, self.length, n + 1), self.s[:: max(1, len(self.s) // 400)])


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

    def __post_init__(self):
        self.segments = [sg for sg in self.segments if sg.length > 0]
        if not self.segments:
            raise DxfturnError("the route has no length")
        lengths = np.array([sg.length for sg in self.segments])
        self.starts = np.concatenate([[0.0], np.cumsum(lengths)[:-1]])
        self.length = float(lengths.sum())
        self._lines = _Lines(self.segments)
        self._nearest = None
        self._brute = None
        self.kinks = []
        for i in range(1, len(self.segments)):
            jump = float(wrap_angle(self.segments[i].start_heading - self.segments[i - 1].end_heading))
            if abs(jump) > TANGENT_TOL:
                self.kinks.append(Kink(float(self.starts[i]), i, jump))

    def locate(self, s):
        """Segment index and local station for each station ``s``."""
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        i = np.clip(np.searchsorted(self.starts, s, side="right") - 1, 0, len(self.segments) - 1)
        return i, s - self.starts[i]

    def _per_segment(self, method, s, width):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        idx, local = self.locate(s)
        out = np.empty((len(s), width) if width else len(s))
        # straight segments at once: a densely drawn polyline has tens of thousands
        straight = self._lines.row[idx] >= 0
        if straight.any():
            out[straight] = self._lines.evaluate(method, self._lines.row[idx[straight]], local[straight])
        rest = np.flatnonzero(~straight)
        for i, m in by_segment(idx[rest]):
            out[rest[m]] = getattr(self.segments[i], method)(local[rest[m]])
        return out

    def point(self, s):
        """Positions (n, 2) at stations ``s``."""
        return self._per_segment("point", s, 2)

    def heading(self, s):
        """Path direction phi (radians) at stations ``s``, continuous along the route."""
        return self._per_segment("heading", s, 0)

    def curvature(self, s):
        return self._per_segment("curvature", s, 0)

    def drawing_stations(self, step: float) -> np.ndarray:
        """Stations for drawing at about ``step`` spacing, every segment end included."""
        parts = [st + sg.drawing_stations(step) for st, sg in zip(self.starts, self.segments)]
        return np.unique(np.concatenate(parts))

    def project(self, pt) -> tuple[float, float]:
        """(station, distance) of the guideline's nearest point to ``pt``."""
        pt = np.atleast_2d(np.asarray(pt, float))
        dist = np.array([sg.distance(pt)[0] for sg in self.segments])
        i = int(np.argmin(dist))
        return float(self.starts[i] + self.segments[i].project(pt)[0]), float(dist[i])

    def slice(self, a: float, b: float) -> "Guideline":
        """The part from station ``a`` to ``b``."""
        out = []
        for st, sg in zip(self.starts, self.segments):
            lo, hi = max(a, st), min(b, st + sg.length)
            if hi - lo > 1e-9:
                out.append(sg if (lo - st < 1e-12 and st + sg.length - hi < 1e-12) else sg.sub(lo - st, hi - st))
        return Guideline(out)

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

    def distance(self, pts, first=0, last=None, extend: bool = False):
        """Distance from points to the guideline (segments ``first`` to ``last`` only).

        ``first`` and ``last`` are segment indices, or arrays of one per point (each
        point's own window: one call where there would be one per window, the same
        pieces in the same order). With ``extend``, the route continues straight
        beyond its two ends (the aircraft comes from and goes on to a straight
        taxiway), so that a main gear still behind the first station measures its
        deviation from the line it is on, not from the route's end point.
        """
        return self._nearest_piece(np.atleast_2d(pts), first, last, extend)[2]

    def signed_distance(self, pts, first=0, last=None, extend: bool = False):
        """:meth:`distance`, positive left of the guideline and negative right of it
        (the side of the nearest segment)."""
        pts = np.atleast_2d(np.asarray(pts, float))
        return _signed(pts, *self._nearest_piece(pts, first, last, extend))

    def _nearest_piece(self, pts, first, last, extend):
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
        return self._nearest.pieces, *self._nearest.nearest(pts, allowed)


def _signed(pts, pieces, j, dist):
    """``dist`` signed by the side of each point's nearest piece ``pieces[j]``."""
    sides = np.empty(len(pts))
    for k in np.unique(j):
        m = j == k
        sides[m] = pieces[k].side(pts[m])
    return sides * dist


#: Up to this many pieces, a distance query measures every piece.
NEAREST_BRUTE = 48


def _rows_of(pieces, kind):
    """(row of each piece among those of ``kind``, or -1; the [(index, piece)] of that kind)."""
    row = np.full(len(pieces), -1, dtype=int)
    chosen = [(k, sg) for k, sg in enumerate(pieces) if isinstance(sg, kind)]
    for r, (k, _) in enumerate(chosen):
        row[k] = r
    return row, chosen


class _Lines:
    """The straight segments of a list of pieces as arrays (``row[k]`` is piece k's row, or -1)."""

    def __init__(self, pieces):
        self.row, lines = _rows_of(pieces, Line)
        self.p0 = np.array([sg.p0 for _, sg in lines], float).reshape(-1, 2)
        self.phi = np.array([sg._phi for _, sg in lines], float)
        self.u = unit(self.phi).reshape(-1, 2)
        self.length = np.array([sg.length for _, sg in lines], float)

    def evaluate(self, method, rows, local):
        """``Line.point``, ``heading`` or ``curvature`` of rows ``rows`` at local stations."""
        if method == "point":
            return self.p0[rows] + local[:, None] * self.u[rows]
        if method == "heading":
            return self.phi[rows]
        return np.zeros(len(rows))

    def distances(self, pts):
        """(pieces, points) array: ``Line.distance`` of every point to every straight
        piece (rows of other pieces are left undefined)."""
        out = np.empty((len(self.row), len(pts)))
        straight = self.row >= 0
        rows = self.row[straight]
        pairs = self.distance(np.repeat(rows, len(pts)), np.tile(pts, (len(rows), 1)))
        out[straight] = pairs.reshape(len(rows), len(pts))
        return out

    def distance(self, rows, pts):
        """``Line.distance`` of each point to the line of the same position in ``rows``."""
        rel = pts - self.p0[rows]
        u = self.u[rows]
        t = np.clip(rel[:, 0] * u[:, 0] + rel[:, 1] * u[:, 1], 0.0, self.length[rows])
        return np.hypot(rel[:, 0] - t * u[:, 0], rel[:, 1] - t * u[:, 1])


class _Arcs:
    """The arcs of a list of pieces as arrays (``row[k]`` is piece k's row, or -1)."""

    def __init__(self, pieces):
        self.row, arcs = _rows_of(pieces, Arc)
        self.center = np.array([sg.center for _, sg in arcs], float).reshape(-1, 2)
        self.radius = np.array([sg.radius for _, sg in arcs], float)
        self.start_angle = np.array([sg.start_angle for _, sg in arcs], float)
        self.sign = np.array([sg.sign for _, sg in arcs], float)
        self.span = np.array([abs(sg.sweep) for _, sg in arcs], float)
        self.start = np.array([sg.start for _, sg in arcs], float).reshape(-1, 2)
        self.end = np.array([sg.end for _, sg in arcs], float).reshape(-1, 2)

    def distances(self, pts, out):
        """``Arc.distance`` of every point to every arc, into the arcs' rows of ``out``."""
        if not len(self.radius):
            return out
        col = lambda a: a[:, None]            # noqa: E731  (arcs down, points across)
        dx = pts[None, :, 0] - col(self.center[:, 0])
        dy = pts[None, :, 1] - col(self.center[:, 1])
        radial = np.abs(np.hypot(dx, dy) - col(self.radius))
        ends = np.minimum(np.hypot(pts[None, :, 0] - col(self.start[:, 0]), pts[None, :, 1] - col(self.start[:, 1])),
                          np.hypot(pts[None, :, 0] - col(self.end[:, 0]), pts[None, :, 1] - col(self.end[:, 1])))
        rel = np.mod(col(self.sign) * (np.arctan2(dy, dx) - col(self.start_angle)), TAU)
        out[self.row >= 0] = np.where(rel <= col(self.span), radial, ends)
        return out


class _PieceIndex:
    """Nearest piece of a guideline to points (see :meth:`Guideline._nearest_piece`)."""

    #: Search radius around a point without a nearest box (metres); widened until the
    #: nearest allowed piece is certain.
    RADIUS = 20.0

    def __init__(self, pieces):
        import shapely

        self.pieces = pieces
        self.lines = _Lines(pieces)
        lo, hi = np.empty((len(pieces), 2)), np.empty((len(pieces), 2))
        straight = self.lines.row >= 0
        ends = self.lines.p0 + self.lines.u * self.lines.length[:, None]
        lo[straight] = np.minimum(self.lines.p0, ends)
        hi[straight] = np.maximum(self.lines.p0, ends)
        for k in np.flatnonzero(~straight):
            sg = pieces[k]
            if isinstance(sg, Arc):
                xy = arc_points(sg.center, sg.radius, sg.start_angle, sg.start_angle + sg.sweep, 1e-3, outside=True)
            else:
                xy = sg.xy
            lo[k], hi[k] = xy.min(axis=0), xy.max(axis=0)
        self.tree = shapely.STRtree(shapely.box(lo[:, 0], lo[:, 1], hi[:, 0], hi[:, 1]))

    def _exact(self, i, j, pts):
        """Distances of points ``pts[i]`` to pieces ``j`` (pairwise)."""
        out = np.empty(len(i))
        rows = self.lines.row[j]
        straight = rows >= 0
        out[straight] = self.lines.distance(rows[straight], pts[i[straight]])
        for k in np.unique(j[~straight]):
            m = j == k
            out[m] = self.pieces[k].distance(pts[i[m]])
        return out

    def nearest(self, pts, allowed):
        """(index of the nearest allowed piece, its distance) for each point.

        ``allowed`` is a function of (point indices, piece indices) giving which pairs
        are allowed (each point's own window).

        Every piece nearer than r has its box within r: once the nearest candidate
        within r is at most r away, no other piece can be nearer.
        """
        import shapely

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
            d = self._exact(i, j, pts)
            order = np.lexsort((j, d, i))     # per point: smallest distance, then lowest piece index
            i, j, d = i[order], j[order], d[order]
            first = np.unique(i, return_index=True)[1]
            best_j[i[first]], best_d[i[first]] = j[first], d[first]
            unsure = todo[~(best_d[todo] <= radius[todo])]
            radius[unsure] = np.where(np.isfinite(best_d[unsure]), best_d[unsure] * (1 + 1e-9) + 1e-9,
                                      radius[unsure] * 8.0)
            todo = unsure
            if todo.size and radius[todo].min() > 1e9:
                raise ValueError("no piece of the guideline is within reach of a point")
        return best_j, best_d


def by_segment(idx):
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


def line_intersection(p, u, q, v):
    """Intersection of the lines ``p + s u`` and ``q + t v``; None when parallel."""
    p, u, q, v = (np.asarray(a, float) for a in (p, u, q, v))
    den = u[0] * v[1] - u[1] * v[0]
    if abs(den) < 1e-12:
        return None
    s = ((q[0] - p[0]) * v[1] - (q[1] - p[1]) * v[0]) / den
    return p + s * u


def arc_points(center, radius: float, a0: float, a1: float, sagitta: float, outside: bool = False) -> np.ndarray:
    """Polyline of the arc from polar angle ``a0`` to ``a1`` (signed), chord error <= ``sagitta``.

    The chords are inscribed (they cut inside the circle) unless ``outside``, which
    puts every vertex, the two ends included, on the circle of radius
    ``radius / cos(half chord angle)`` so that every chord touches the arc from
    outside: a region outside the circle bounded by the arc then loses area, never
    gains it (used for fillet edges, whose pavement lies outside their arc).
    """
    span = abs(a1 - a0)
    # a chord of at most a quarter turn, however coarse the sagitta
    step = min(math.pi / 2.0, 2.0 * math.acos(max(0.0, 1.0 - sagitta / radius)))
    n = max(1, int(math.ceil(span / step)))
    ang = np.linspace(a0, a1, n + 1)
    rho = radius / math.cos(min(span / n / 2.0, 1.0)) if outside else radius
    return np.asarray(center, float) + rho * unit(ang)


def bulge_arc(p0, p1, bulge: float) -> Arc:
    """The exact arc of a polyline bulge from ``p0`` to ``p1``.

    The bulge is tan(sweep/4), positive counter-clockwise (DXF).
    """
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    chord = p1 - p0
    c = math.hypot(*chord)
    sweep = 4.0 * math.atan(bulge)
    radius = c / (2.0 * abs(math.sin(sweep / 2.0)))
    # centre lies on the chord's perpendicular bisector, on the left for a ccw bulge
    mid = (p0 + p1) / 2.0
    h = radius * math.cos(sweep / 2.0)
    normal = np.array([-chord[1], chord[0]]) / c
    center = mid + math.copysign(1.0, bulge) * h * normal
    start = math.atan2(p0[1] - center[1], p0[0] - center[0])
    return Arc(tuple(center), radius, start, sweep)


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
