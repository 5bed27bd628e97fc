"""Independent brute-force oracle for tests: routes, DOP853 sweeps, tyre-edge margins.

Nothing here imports ``dxfturn.geometry``, ``dxfturn.kinematics``, ``dxfturn.sweep``,
``dxfturn.checks`` or ``dxfturn.fillet`` (nor anything else from ``dxfturn``), so tests
can check those modules against it. The model is the steering law of
``../shared/reference/kinematics.md``::

    d beta/ds = k(s) - sin(beta) / d,     psi = phi - beta,
    U = S - d (cos psi, sin psi),         body point (x, y) at U + x e_psi + y n_psi.

A route is a chain of tangent-continuous pieces ``("line", L)`` and
``("arc", R, sweep_rad)`` (sweep > 0: left turn, < 0: right turn), evaluated
analytically. The steering angle is integrated numerically with scipy's DOP853, piece by
piece, so this module shares no formula with the closed forms of the package.

Tolerances
----------
- Route positions and headings: analytic, round-off only (< 1e-9 m for routes of a few
  km).
- :meth:`Route.band` edges: exact offset points, chord error (sagitta) < 0.1 mm on arcs.
- :func:`sweep`: DOP853 at rtol 1e-10, atol 1e-12 with dense output, restarted at each
  joint; steering angle good to about 1e-9 rad, positions to about 1e-8 m.
- :func:`brute_margin`: exact signed distances at sampled stations only. The sampled
  minimum is never below the true minimum and exceeds it by at most
  ``spacing/2 * (1 + r/d)`` (r: largest distance of a tyre edge from U), which is the
  largest speed of a body point per metre of station; near a smooth minimum the excess
  is second order in ``spacing``.

Usage in tests (``tests/`` is on ``sys.path`` through the root ``conftest.py``)::

    from oracle import Route, sweep, brute_margin
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from scipy.integrate import solve_ivp
from shapely.geometry import Polygon

__all__ = ["Route", "SweepResult", "sweep", "brute_margin"]

#: Allowed overshoot of a station beyond the route ends before :class:`Route` complains, m.
STATION_SLACK = 1e-9
#: Largest chord error (sagitta) of the polygonised band edges, m.
BAND_CHORD_ERROR = 1e-4
#: DOP853 tolerances of :func:`sweep`.
RTOL, ATOL = 1e-10, 1e-12


@dataclass(frozen=True)
class _Piece:
    """One route piece: start station, length, start point and heading, curvature."""

    s0: float
    length: float
    x0: float
    y0: float
    h0: float
    k: float          # 0 for lines, +1/R left, -1/R right
    sweep: float      # 0 for lines


class Route:
    """A tangent-continuous chain of straight lines and circular arcs.

    Parameters
    ----------
    pieces : sequence of tuple
        ``("line", L)`` or ``("arc", R, sweep_rad)`` with ``L > 0``, ``R > 0`` and
        ``sweep_rad != 0`` (positive: left turn, negative: right turn). Each piece starts
        where the previous one ends, with the same heading.
    start : (float, float)
        Start point, metres.
    heading : float
        Start heading, radians from +x, counter-clockwise.

    Notes
    -----
    Every evaluation is analytic, piece by piece. Stations must lie in
    ``[0, length]`` (a slack of ``STATION_SLACK`` is clipped); at a joint the piece that
    starts there is used (only :meth:`curvature` can tell the difference).
    """

    def __init__(self, pieces, start=(0.0, 0.0), heading=0.0):
        if not pieces:
            raise ValueError("a route needs at least one piece")
        self.pieces = [tuple(p) for p in pieces]
        self.start = (float(start[0]), float(start[1]))
        self.start_heading = float(heading)
        self._pieces = []
        x, y, h, s0 = self.start[0], self.start[1], self.start_heading, 0.0
        for p in self.pieces:
            if p[0] == "line":
                (length,) = p[1:]
                k, sw = 0.0, 0.0
            elif p[0] == "arc":
                radius, sw = p[1:]
                if radius <= 0 or sw == 0:
                    raise ValueError(f"bad arc piece {p}: need R > 0 and sweep != 0")
                k = math.copysign(1.0 / radius, sw)
                length = radius * abs(sw)
            else:
                raise ValueError(f"unknown piece {p!r}: use ('line', L) or ('arc', R, sweep)")
            if length <= 0:
                raise ValueError(f"piece {p} has no length")
            piece = _Piece(s0, float(length), x, y, h, k, float(sw))
            self._pieces.append(piece)
            (x, y), h = self._local(piece, np.array([length])), h + k * length
            x, y = float(x[0]), float(y[0])
            s0 += length
        self._starts = np.array([p.s0 for p in self._pieces])
        self._length = s0

    # -- evaluation ------------------------------------------------------------------

    @staticmethod
    def _local(piece, t):
        """Point at local arc length ``t`` (array) of one piece, as (x, y) arrays."""
        c0, s0 = math.cos(piece.h0), math.sin(piece.h0)
        if piece.k == 0.0:
            return piece.x0 + t * c0, piece.y0 + t * s0
        h = piece.h0 + piece.k * t
        return (piece.x0 + (np.sin(h) - s0) / piece.k,
                piece.y0 - (np.cos(h) - c0) / piece.k)

    def _locate(self, s):
        """Stations as a 1-D array, and the index of the piece holding each."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        if np.any(s < -STATION_SLACK) or np.any(s > self._length + STATION_SLACK):
            raise ValueError(f"stations outside [0, {self._length}]")
        s = np.clip(s, 0.0, self._length)
        idx = np.clip(np.searchsorted(self._starts, s, side="right") - 1, 0, len(self._pieces) - 1)
        return s, idx

    @property
    def length(self):
        """Total length of the route, metres."""
        return self._length

    @property
    def end(self):
        """End point of the route, (x, y)."""
        return tuple(self.point(self._length)[0])

    def point(self, s):
        """Centerline points at stations ``s``.

        Parameters
        ----------
        s : float or array_like
            Stations, metres, in ``[0, length]``.

        Returns
        -------
        ndarray, shape (n, 2)
        """
        s, idx = self._locate(s)
        out = np.empty((s.size, 2))
        for i, piece in enumerate(self._pieces):
            m = idx == i
            if m.any():
                x, y = self._local(piece, s[m] - piece.s0)
                out[m, 0], out[m, 1] = x, y
        return out

    def heading(self, s):
        """Path direction phi at stations ``s``, radians (continuous, not wrapped).

        Returns
        -------
        ndarray, shape (n,)
        """
        s, idx = self._locate(s)
        h0 = np.array([p.h0 for p in self._pieces])[idx]
        k = np.array([p.k for p in self._pieces])[idx]
        return h0 + k * (s - self._starts[idx])

    def curvature(self, s):
        """Signed curvature k at stations ``s`` (+ left, - right), 1/m.

        Returns
        -------
        ndarray, shape (n,)
        """
        _, idx = self._locate(s)
        return np.array([p.k for p in self._pieces])[idx]

    def normal(self, s):
        """Unit left normals at stations ``s``, shape (n, 2)."""
        h = self.heading(s)
        return np.column_stack([-np.sin(h), np.cos(h)])

    def stations(self, spacing):
        """Stations at most ``spacing`` apart that include every joint and both ends.

        Returns
        -------
        ndarray, shape (n,)
            Increasing stations from 0 to ``length``.
        """
        parts = []
        for p in self._pieces:
            n = max(1, math.ceil(p.length / spacing - 1e-9))
            parts.append(p.s0 + np.linspace(0.0, p.length, n + 1)[:-1])
        parts.append([self._length])
        return np.concatenate(parts)

    # -- drawing ---------------------------------------------------------------------

    def polyline(self, spacing):
        """The centerline as a polyline with vertices at most ``spacing`` apart.

        Joints and both ends are vertices; the vertices lie exactly on the route.

        Returns
        -------
        ndarray, shape (n, 2)
        """
        return self.point(self.stations(spacing))

    def lwpolyline_vertices(self):
        """Vertices that reproduce the route exactly as a DXF LWPOLYLINE with bulges.

        Returns
        -------
        list of (x, y, bulge)
            One vertex at the start of every piece and one at the route end; the bulge
            ``tan(sweep/4)`` sits on the vertex that starts an arc (0 for lines and for
            the last vertex). Use with ``msp.add_lwpolyline(vertices, format="xyb")``.
        """
        verts = [(p.x0, p.y0, math.tan(p.sweep / 4.0)) for p in self._pieces]
        ex, ey = self.end
        verts.append((ex, ey, 0.0))
        return verts

    def _edge(self, offset, extend):
        """One offset edge (left for offset > 0) from start to end, with extensions."""
        pts = []
        for p in self._pieces:
            if p.k == 0.0:
                n = 1
            else:
                r = abs(1.0 / p.k) + abs(offset)   # the outer edge has the larger chord error
                dtheta = math.sqrt(8.0 * BAND_CHORD_ERROR / r)   # sagitta r*dtheta^2/8
                n = max(1, math.ceil(abs(p.sweep) / dtheta))
            t = p.s0 + np.linspace(0.0, p.length, n + 1)
            pts.append((self.point(t) + offset * self.normal(t))[:-1])
        s_end = np.array([self._length])
        pts.append(self.point(s_end) + offset * self.normal(s_end))
        edge = np.vstack(pts)
        if extend > 0:
            h0, h1 = self.heading([0.0, self._length])
            edge = np.vstack([edge[0] - extend * np.array([math.cos(h0), math.sin(h0)]),
                              edge,
                              edge[-1] + extend * np.array([math.cos(h1), math.sin(h1)])])
        return edge

    def band(self, width, extend=0.0):
        """The taxiway of ``width`` centred on the route, flat ends.

        The edges are the exact offsets (parallel lines, concentric arcs), polygonised
        with a chord error below ``BAND_CHORD_ERROR`` (0.1 mm).

        Parameters
        ----------
        width : float
            Full width, metres; every arc radius must exceed ``width / 2``.
        extend : float
            Straight extension beyond both route ends, along the end tangents, metres.

        Returns
        -------
        shapely.geometry.Polygon

        Raises
        ------
        ValueError
            If an arc is tighter than the half width or the band overlaps itself.
        """
        half = width / 2.0
        for p in self._pieces:
            if p.k != 0.0 and abs(1.0 / p.k) <= half:
                raise ValueError(f"arc radius {abs(1 / p.k)} <= half width {half}")
        left = self._edge(half, extend)
        right = self._edge(-half, extend)
        poly = Polygon(np.vstack([left, right[::-1]]))
        if not poly.is_valid:
            raise ValueError("the band overlaps itself: route comes back within its width")
        return poly


@dataclass
class SweepResult:
    """Result of :func:`sweep`, sampled at stations ``s``.

    Attributes
    ----------
    d : float
        Datum length, metres.
    s : ndarray (n,)
        Stations, metres (joints included).
    beta : ndarray (n,)
        Steering angle phi - psi, radians.
    phi : ndarray (n,)
        Path direction at S, radians.
    psi : ndarray (n,)
        Aircraft heading (U -> S), radians.
    point : ndarray (n, 2)
        Datum point S.
    u : ndarray (n, 2)
        Main gear turn centre U.
    """

    d: float
    s: np.ndarray
    beta: np.ndarray
    phi: np.ndarray
    psi: np.ndarray
    point: np.ndarray
    u: np.ndarray
    _solutions: list = None   # (s0, s1, dense OdeSolution) per piece

    def body(self, x, y):
        """Drawing positions of the body point (x forward, y left, origin U).

        Returns
        -------
        ndarray, shape (n, 2)
        """
        c, s = np.cos(self.psi), np.sin(self.psi)
        return np.column_stack([self.u[:, 0] + x * c - y * s, self.u[:, 1] + x * s + y * c])

    def beta_at(self, s):
        """Steering angle at arbitrary stations from the dense output, radians."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        out = np.full(s.shape, np.nan)
        for s0, s1, sol in self._solutions:
            m = (s >= s0 - STATION_SLACK) & (s <= s1 + STATION_SLACK) & np.isnan(out)
            if m.any():
                out[m] = sol(np.clip(s[m], s0, s1))[0]
        if np.isnan(out).any():
            raise ValueError("stations outside the swept route")
        return out


def sweep(route, d, beta0=0.0, spacing=0.05):
    """Integrate the steering law along ``route`` with DOP853.

    Parameters
    ----------
    route : Route
    d : float
        Datum length |SU|, metres (> 0).
    beta0 : float
        Steering angle at station 0, radians.
    spacing : float
        Largest station step of the returned samples, metres (joints are samples).

    Returns
    -------
    SweepResult

    Notes
    -----
    ``solve_ivp(method="DOP853", rtol=1e-10, atol=1e-12, dense_output=True)`` on each
    piece, restarted at each joint with the end value of the previous piece, because the
    curvature jumps there.
    """
    if d <= 0:
        raise ValueError("datum length d must be positive")
    solutions, beta = [], float(beta0)
    for p in route._pieces:
        k = p.k
        sol = solve_ivp(lambda _s, b: [k - math.sin(b[0]) / d], (p.s0, p.s0 + p.length), [beta],
                        method="DOP853", rtol=RTOL, atol=ATOL, dense_output=True)
        if not sol.success:
            raise RuntimeError(f"DOP853 failed on piece {p}: {sol.message}")
        beta = float(sol.y[0, -1])
        solutions.append((p.s0, p.s0 + p.length, sol.sol))
    s = route.stations(spacing)
    res = SweepResult(d, s, None, None, None, None, None, solutions)
    res.beta = res.beta_at(s)
    res.phi = route.heading(s)
    res.psi = res.phi - res.beta
    res.point = route.point(s)
    res.u = res.point - d * np.column_stack([np.cos(res.psi), np.sin(res.psi)])
    return res


def brute_margin(route, d, legs, pavement, spacing=0.05, station_range=None,
                 sides=("left", "right"), beta0=0.0):
    """Smallest signed distance of any main-gear tyre edge to the pavement boundary.

    Parameters
    ----------
    route : Route
        Guideline followed by the datum point.
    d : float
        Datum length, metres.
    legs : sequence of (float, float)
        ``(x, y_outer)`` body coordinates of each main gear leg's outer tyre edge; each
        leg is taken at ``y = +y_outer`` ("left") and ``y = -y_outer`` ("right").
    pavement : shapely Polygon or MultiPolygon
    spacing : float
        Station step of the brute-force sampling, metres.
    station_range : (float, float), optional
        Only stations in ``[lo, hi]`` are considered (default: the whole route).
    sides : sequence of {"left", "right"}
    beta0 : float
        Steering angle at station 0, radians.

    Returns
    -------
    dict
        ``value`` (signed distance, m, positive inside the pavement), ``station`` (m),
        ``x``, ``y`` (drawing position of the worst tyre edge), ``side`` and ``leg``
        (the ``(x, y_outer)`` it came from).

    Notes
    -----
    Distances are exact (shapely) at the samples. The sampled minimum is at most
    ``spacing/2 * (1 + r/d)`` above the true minimum (r = largest |(x, y)| of a tyre edge),
    and much closer near a smooth minimum.
    """
    res = sweep(route, d, beta0=beta0, spacing=spacing)
    mask = np.ones(res.s.shape, bool)
    if station_range is not None:
        lo, hi = station_range
        mask = (res.s >= lo) & (res.s <= hi)
        if not mask.any():
            raise ValueError(f"no sample in station range {station_range}")
    boundary = pavement.boundary
    shapely.prepare(pavement)
    best = None
    for leg in legs:
        x, y_outer = leg
        for side in sides:
            y = {"left": y_outer, "right": -y_outer}[side]
            pts = res.body(x, y)[mask]
            dist = shapely.distance(shapely.points(pts), boundary)
            signed = np.where(shapely.contains_xy(pavement, pts[:, 0], pts[:, 1]), dist, -dist)
            i = int(np.argmin(signed))
            if best is None or signed[i] < best["value"]:
                best = {"value": float(signed[i]), "station": float(res.s[mask][i]),
                        "x": float(pts[i, 0]), "y": float(pts[i, 1]),
                        "side": side, "leg": (x, y_outer)}
    if best is None:
        raise ValueError("no legs or sides given")
    return best
