"""Guideline segments: :class:`Line`, :class:`Arc` (exact, from DXF bulges and ARC
entities) and :class:`Curve` (a densely sampled smooth curve, from SPLINE and ELLIPSE),
each parametrised by its own arc length; arc polylines and bulge arcs.

Metres and local coordinates; nothing here knows about DXF.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from dxfturn.errors import DxfturnError
from dxfturn.geom.stations import even_stations
from dxfturn.geom.vectors import TAU, left_normal, unit

if TYPE_CHECKING:
    from collections.abc import Sequence


class Segment:
    """One piece of a guideline, parametrised by its own arc length ``s`` in [0, length]."""

    kind = "segment"
    length: float

    def point(self, s: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def heading(self, s: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def curvature(self, s: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def reversed(self) -> "Segment":
        raise NotImplementedError

    def offset(self, e: float) -> "Segment":
        raise NotImplementedError

    def distance(self, pts: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def side(self, pts: np.ndarray) -> np.ndarray:
        """+1 for points left of the segment (seen along it), -1 right, from its nearest point."""
        raise NotImplementedError

    def project(self, pts: np.ndarray) -> np.ndarray:
        """Local station of the nearest point of the segment to each point."""
        raise NotImplementedError

    def sub(self, a: float, b: float) -> "Segment":
        """The piece from local station ``a`` to ``b`` (a < b)."""
        raise NotImplementedError

    @property
    def start(self) -> np.ndarray:
        return self._start.copy()

    @property
    def end(self) -> np.ndarray:
        return self._end.copy()

    # the ends as first computed, remembered (a piece is frozen; the joints and the
    # nearest-piece search read each piece's ends some six times): callers get copies
    @functools.cached_property
    def _start(self) -> np.ndarray:
        return self.point(np.array([0.0]))[0]

    @functools.cached_property
    def _end(self) -> np.ndarray:
        return self.point(np.array([self.length]))[0]

    @property
    def start_heading(self) -> float:
        return float(self.heading(np.array([0.0]))[0])

    @property
    def end_heading(self) -> float:
        return float(self.heading(np.array([self.length]))[0])

    def drawing_stations(self, step: float) -> np.ndarray:
        """Stations at which to draw this segment at about ``step`` spacing, ends included."""
        return even_stations(0.0, self.length, step)


@dataclass(frozen=True)
class Line(Segment):
    """Straight segment from ``p0`` to ``p1``."""

    p0: tuple
    p1: tuple
    kind = "line"

    def __post_init__(self) -> None:
        d = np.subtract(self.p1, self.p0)
        object.__setattr__(self, "length", float(math.hypot(*d)))
        object.__setattr__(self, "_phi", float(math.atan2(d[1], d[0])))

    def point(self, s: np.ndarray) -> np.ndarray:
        s = np.asarray(s, dtype=float)
        return np.asarray(self.p0, float) + s[:, None] * unit(self._phi)[None, :]

    def heading(self, s: np.ndarray) -> np.ndarray:
        return np.full(np.shape(s), self._phi)

    @property
    def start_heading(self) -> float:
        return self._phi        # heading()'s value, without an array: the joints read it often

    @property
    def end_heading(self) -> float:
        return self._phi

    def curvature(self, s: np.ndarray) -> np.ndarray:
        return np.zeros(np.shape(s))

    def reversed(self) -> Line:
        return Line(self.p1, self.p0)

    def offset(self, e: float) -> Line:
        n = left_normal(self._phi) * e
        return Line(tuple(np.add(self.p0, n)), tuple(np.add(self.p1, n)))

    def distance(self, pts: np.ndarray) -> np.ndarray:
        pts = np.atleast_2d(pts)
        p0 = np.asarray(self.p0, float)
        u = unit(self._phi)
        rel = pts - p0
        t = np.clip(rel @ u, 0.0, self.length)
        return np.hypot(*(rel - t[:, None] * u).T)

    def project(self, pts: np.ndarray) -> np.ndarray:
        rel = np.atleast_2d(pts) - np.asarray(self.p0, float)
        return np.clip(rel @ unit(self._phi), 0.0, self.length)

    def sub(self, a: float, b: float) -> Line:
        p = self.point(np.array([a, b]))
        return Line(tuple(p[0]), tuple(p[1]))

    def side(self, pts: np.ndarray) -> np.ndarray:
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

    def __post_init__(self) -> None:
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

    def polar(self, s: np.ndarray | float) -> np.ndarray:
        return self.start_angle + self.sign * np.asarray(s, dtype=float) / self.radius

    def point(self, s: np.ndarray) -> np.ndarray:
        return np.asarray(self.center, float) + self.radius * unit(self.polar(s))

    def heading(self, s: np.ndarray) -> np.ndarray:
        return self.polar(s) + self.sign * (math.pi / 2)

    @property
    def start_heading(self) -> float:
        # heading()'s operations on a float, in its order: the same number, without arrays
        return float(self.start_angle + self.sign * 0.0 / self.radius + self.sign * (math.pi / 2))

    @property
    def end_heading(self) -> float:
        return float(self.start_angle + self.sign * float(self.length) / self.radius + self.sign * (math.pi / 2))

    def curvature(self, s: np.ndarray) -> np.ndarray:
        return np.full(np.shape(s), self.sign / self.radius)

    def reversed(self) -> Arc:
        return Arc(self.center, self.radius, self.start_angle + self.sweep, -self.sweep)

    def offset(self, e: float) -> Arc:
        r = self.radius - self.sign * e
        if r <= 0:
            raise DxfturnError(
                f"offset {e:g} m does not fit inside an arc of radius {self.radius:g} m; "
                "use a smaller --guide-offset"
            )
        return Arc(self.center, r, self.start_angle, self.sweep)

    def within(self, pts: np.ndarray) -> np.ndarray:
        """True where a point's polar angle lies inside the arc's angular span."""
        pts = np.atleast_2d(pts)
        ang = np.arctan2(pts[:, 1] - self.center[1], pts[:, 0] - self.center[0])
        rel = np.mod(self.sign * (ang - self.start_angle), TAU)
        return rel <= abs(self.sweep)

    def distance(self, pts: np.ndarray) -> np.ndarray:
        pts = np.atleast_2d(pts)
        radial = np.abs(np.hypot(pts[:, 0] - self.center[0], pts[:, 1] - self.center[1]) - self.radius)
        ends = np.minimum(np.hypot(*(pts - self.start).T), np.hypot(*(pts - self.end).T))
        return np.where(self.within(pts), radial, ends)

    def project(self, pts: np.ndarray) -> np.ndarray:
        pts = np.atleast_2d(pts)
        ang = np.arctan2(pts[:, 1] - self.center[1], pts[:, 0] - self.center[0])
        rel = np.mod(self.sign * (ang - self.start_angle), TAU)
        # beyond the span: the nearer end (the gap is split at the far side of the circle)
        over = rel > abs(self.sweep)
        back = rel > abs(self.sweep) / 2.0 + math.pi
        rel = np.where(over, np.where(back, 0.0, abs(self.sweep)), rel)
        return rel * self.radius

    def sub(self, a: float, b: float) -> Arc:
        return Arc(self.center, self.radius, float(self.polar(a)), self.sign * (b - a) / self.radius)

    def side(self, pts: np.ndarray) -> np.ndarray:
        pts = np.atleast_2d(pts)
        inside = np.hypot(pts[:, 0] - self.center[0], pts[:, 1] - self.center[1]) < self.radius
        radial = np.where(inside, self.sign, -self.sign)
        # beyond the arc's span the nearest point is an end: the side of its tangent line
        near_start = np.hypot(*(pts - self.start).T) <= np.hypot(*(pts - self.end).T)
        before, after = self.end_tangents()
        return np.where(self.within(pts), radial, np.where(near_start, before.side(pts), after.side(pts)))

    def end_tangents(self) -> tuple[Line, Line]:
        """The unit tangent lines into its start and out of its end: beyond its span the
        side of a point is theirs."""
        return (Line(tuple(self.start - unit(self.start_heading)), tuple(self.start)),
                Line(tuple(self.end), tuple(self.end + unit(self.end_heading))))

    def drawing_stations(self, step: float) -> np.ndarray:
        # at least one point every 2 degrees so arcs look round at any step
        every_2deg = int(math.ceil(abs(self.sweep) / math.radians(2)))
        return even_stations(0.0, self.length, step, min_intervals=every_2deg)


class Curve(Segment):
    """A smooth curve that is neither line nor arc, sampled densely.

    Built from points, unit tangents and curvature at nodes spaced by arc length;
    positions between nodes come from cubic Hermite interpolation (error of order
    h^4 kappa^3), headings and curvature from linear interpolation. The steering law
    is integrated numerically on it (see :mod:`dxfturn.kinematics`).
    """

    kind = "curve"

    def __init__(self, s: np.ndarray, xy: np.ndarray, phi: np.ndarray, kappa: np.ndarray) -> None:
        self.s = np.asarray(s, dtype=float) - float(s[0])
        self.xy = np.asarray(xy, dtype=float)
        self.phi = np.unwrap(np.asarray(phi, dtype=float))
        self.kappa = np.asarray(kappa, dtype=float)
        self.length = float(self.s[-1])
        if self.length <= 0:
            raise DxfturnError("a curve of zero length cannot be a guideline")

    @classmethod
    def from_derivatives(cls, pts: np.ndarray, d1: np.ndarray, d2: np.ndarray) -> Curve:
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

    def _locate(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        i = np.clip(np.searchsorted(self.s, s, side="right") - 1, 0, len(self.s) - 2)
        h = self.s[i + 1] - self.s[i]
        u = (s - self.s[i]) / h
        return i, u, h

    def point(self, s: np.ndarray) -> np.ndarray:
        i, u, h = self._locate(s)
        m0 = unit(self.phi[i]) * h[:, None]
        m1 = unit(self.phi[i + 1]) * h[:, None]
        u = u[:, None]
        h00 = 2 * u**3 - 3 * u**2 + 1
        h10 = u**3 - 2 * u**2 + u
        h01 = -2 * u**3 + 3 * u**2
        h11 = u**3 - u**2
        return h00 * self.xy[i] + h10 * m0 + h01 * self.xy[i + 1] + h11 * m1

    def heading(self, s: np.ndarray) -> np.ndarray:
        i, u, _ = self._locate(s)
        return self.phi[i] + u * (self.phi[i + 1] - self.phi[i])

    def curvature(self, s: np.ndarray) -> np.ndarray:
        i, u, _ = self._locate(s)
        return self.kappa[i] + u * (self.kappa[i + 1] - self.kappa[i])

    def reversed(self) -> Curve:
        return Curve(self.length - self.s[::-1], self.xy[::-1], self.phi[::-1] + math.pi, -self.kappa[::-1])

    def offset(self, e: float) -> Curve:
        if np.any(self.kappa * e >= 1.0):
            raise DxfturnError(f"offset {e:g} m is larger than the curve's radius somewhere")
        xy = self.xy + e * left_normal(self.phi)
        ds = np.diff(self.s) * (1.0 - e * 0.5 * (self.kappa[1:] + self.kappa[:-1]))
        s = np.concatenate([[0.0], np.cumsum(ds)])
        return Curve(s, xy, self.phi, self.kappa / (1.0 - e * self.kappa))

    def distance(self, pts: np.ndarray) -> np.ndarray:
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

    def project(self, pts: np.ndarray) -> np.ndarray:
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

    def sub(self, a: float, b: float) -> Curve:
        inner = (self.s > a) & (self.s < b)
        s = np.concatenate([[a], self.s[inner], [b]])
        return Curve(s, self.point(s), self.heading(s), self.curvature(s))

    def side(self, pts: np.ndarray) -> np.ndarray:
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

    def drawing_stations(self, step: float) -> np.ndarray:
        # the even stations and every few nodes, so the drawing follows the curve's bends
        return np.union1d(even_stations(0.0, self.length, step), self.s[:: max(1, len(self.s) // 400)])



def arc_points(center: Sequence[float] | np.ndarray, radius: float, a0: float, a1: float, sagitta: float,
               outside: bool = False) -> np.ndarray:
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


def bulge_arc(p0: Sequence[float] | np.ndarray, p1: Sequence[float] | np.ndarray, bulge: float) -> Arc:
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



def max_curvature(seg: Segment) -> float:
    """The largest |curvature| of a segment: 0 on a line, 1/R on an arc, the node table's
    largest on a numeric curve (any other segment: 64 samples of its own curvature)."""
    if isinstance(seg, Line):
        return 0.0
    if isinstance(seg, Arc):
        return 1.0 / seg.radius
    if isinstance(seg, Curve):
        return float(np.max(np.abs(seg.kappa)))
    return float(np.max(np.abs(seg.curvature(np.linspace(0.0, seg.length, 64)))))
