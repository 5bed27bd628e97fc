"""The exact steering-angle law of a rigid aircraft on a guideline.

The datum point S moves along the guideline at unit speed; the main gear turn centre
U, a datum length ``d`` behind it, moves only along the aircraft axis. With ``beta``
the angle from the aircraft axis to the path tangent at S::

    d beta / ds = k(s) - sin(beta) / d

(``../shared/reference/kinematics.md``). On lines and arcs this has closed forms,
used here for every R/d; ``beta`` is therefore exact at any station and no output step
changes a result. Curves that are neither (splines, ellipses) are integrated with RK4
on their node grid, and the error estimate is kept in :attr:`Motion.numeric_error`.

The closed forms are written for ``t = tan(beta/2)`` as a Möbius map of the starting
value, carried as the homogeneous pair ``(sin(beta/2), cos(beta/2))`` so that no
overflow or division by zero happens anywhere, including R = d and R < d.
"""
from __future__ import annotations


import numpy as np

from dxfturn.geom.guideline import Guideline, by_segment
from dxfturn.geom.segments import Arc, Curve, Line
from dxfturn.geom.vectors import unit, wrap_angle


def propagate_line(beta0: float | np.ndarray, s: np.ndarray, d: float) -> np.ndarray:
    """Steering angle after travelling ``s`` along a straight (the tractrix).

    ``tan(beta/2) = tan(beta0/2) * exp(-s/d)``.
    """
    s = np.asarray(s, dtype=float)
    half = np.asarray(beta0, dtype=float) / 2.0
    return 2.0 * np.arctan2(np.sin(half) * np.exp(-s / d), np.cos(half))


def _sinc_like(x: np.ndarray, hyperbolic: np.ndarray) -> np.ndarray:
    """tanh(x)/x (hyperbolic) or sin(x)/x, accurate near x = 0."""
    x = np.asarray(x, dtype=float)
    small = np.abs(x) < 1e-6
    safe = np.where(small, 1.0, x)
    # elementwise, so that arcs of both kinds are evaluated in one call
    f = np.where(hyperbolic, np.tanh(safe), np.sin(safe)) / safe
    series = 1.0 - x**2 / np.where(hyperbolic, 3.0, 6.0)
    return np.where(small, series, f)


def propagate_arc(beta0: float | np.ndarray, s: np.ndarray, radius: float, sign: float, d: float) -> np.ndarray:
    """Steering angle after travelling ``s`` along an arc.

    Parameters
    ----------
    beta0 : float or array
        Steering angle at the start of the arc (radians, + means the path turns left
        of the aircraft axis).
    s : array
        Distance travelled along the arc.
    radius : float
    sign : {+1, -1}
        +1 for a left turn, -1 for a right turn (the mirror image).
    d : float
        Datum length.

    Notes
    -----
    With ``theta = s/R`` and ``X = R/d``, ``t' = (t^2 - 2 X t + 1) / 2``: a Riccati
    equation whose flow is the matrix exponential of ``M = [[-X/2, 1/2], [-1/2, X/2]]``
    acting on ``(p, q)`` with ``t = p/q``. ``M^2 = (X^2 - 1)/4 I``, so
    ``exp(M theta) = c I + sigma M`` with (c, sigma) = (cosh, 2 sinh/K), (cos, 2 sin/q)
    or (1, theta) for X > 1, X < 1 and X = 1. For X > 1 both are divided by cosh,
    which leaves ``t`` unchanged and avoids overflow on long arcs. This reproduces the
    three closed forms of kinematics.md exactly.
    """
    s = np.asarray(s, dtype=float)
    radius, sign = np.asarray(radius, dtype=float), np.asarray(sign, dtype=float)
    theta = s / radius
    x = radius / d
    g = x * x - 1.0
    b0 = sign * np.asarray(beta0, dtype=float)   # mirror a right turn into a left one
    p0, q0 = np.sin(b0 / 2.0), np.cos(b0 / 2.0)
    # elementwise over arcs (radius and sign may be arrays, one per station): the same
    # operations per element as one arc's
    hyperbolic = g >= 0
    k = np.sqrt(np.abs(g))
    c = np.where(hyperbolic, 1.0, np.cos(k * theta / 2.0))
    sigma = theta * _sinc_like(k * theta / 2.0, hyperbolic)
    p = c * p0 + sigma * (-x / 2.0 * p0 + 0.5 * q0)
    q = c * q0 + sigma * (-0.5 * p0 + x / 2.0 * q0)
    return sign * 2.0 * np.arctan2(p, q)


def line_end(beta0: float, length: float, d: float) -> np.float64:
    """:func:`propagate_line` of one station, on numpy scalars: the same operations in the
    same order, so the same numbers (``tests/test_fast_paths.py``), without the arrays
    (a motion's start works out one end per segment, thousands per route)."""
    half = np.float64(beta0) / 2.0
    return 2.0 * np.arctan2(np.sin(half) * np.exp(-np.float64(length) / d), np.cos(half))


def arc_end(beta0: float, length: float, radius: float, sign: float, d: float) -> np.float64:
    """:func:`propagate_arc` of one station, on numpy scalars (see :func:`line_end`): the
    branch the arrays select elementwise is taken, the other not worked out."""
    s, radius, sign = np.float64(length), np.float64(radius), np.float64(sign)
    theta = s / radius
    x = radius / d
    g = x * x - 1.0
    b0 = sign * np.float64(beta0)
    p0, q0 = np.sin(b0 / 2.0), np.cos(b0 / 2.0)
    hyperbolic = g >= 0
    k = np.sqrt(np.abs(g))
    half = k * theta / 2.0
    c = np.float64(1.0) if hyperbolic else np.cos(half)
    if np.abs(half) < 1e-6:     # _sinc_like's series (x**2 of an array is its square)
        sinc = 1.0 - half * half / (3.0 if hyperbolic else 6.0)
    else:
        sinc = (np.tanh(half) if hyperbolic else np.sin(half)) / half
    sigma = theta * sinc
    p = c * p0 + sigma * (-x / 2.0 * p0 + 0.5 * q0)
    q = c * q0 + sigma * (-0.5 * p0 + x / 2.0 * q0)
    return sign * 2.0 * np.arctan2(p, q)


def _rate(beta: float | np.ndarray, kappa: float | np.ndarray, d: float) -> float | np.ndarray:
    return kappa - np.sin(beta) / d


def _rk4_step(curve: Curve, s0: float | np.ndarray, beta0: float | np.ndarray, h: float | np.ndarray,
              d: float) -> float | np.ndarray:
    """One classical RK4 step of length ``h`` (vectorised) from station ``s0``."""
    k_mid = curve.curvature(s0 + h / 2.0)
    k1 = _rate(beta0, curve.curvature(s0), d)
    k2 = _rate(beta0 + h / 2.0 * k1, k_mid, d)
    k3 = _rate(beta0 + h / 2.0 * k2, k_mid, d)
    k4 = _rate(beta0 + h * k3, curve.curvature(s0 + h), d)
    return beta0 + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def integrate_curve(curve: Curve, beta0: float, d: float, stride: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Steering angle at the curve's nodes (every ``stride``-th), by RK4."""
    nodes = curve.s[::stride]
    if nodes[-1] != curve.length:
        nodes = np.append(nodes, curve.length)
    beta = np.empty(len(nodes))
    beta[0] = beta0
    for i in range(len(nodes) - 1):
        beta[i + 1] = _rk4_step(curve, nodes[i], beta[i], nodes[i + 1] - nodes[i], d)
    return nodes, beta


def place(u: np.ndarray, psi: np.ndarray, x: float | np.ndarray, y: float | np.ndarray) -> np.ndarray:
    """Drawing positions of body point(s) (x, y) of a rigid body at poses (u, psi).

    Returns (n, 2) for a single point, (n, m, 2) for arrays of m points.
    """
    e, n = unit(psi), np.stack([-np.sin(psi), np.cos(psi)], axis=-1)
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.ndim == 0:
        return u + x * e + y * n
    return u[:, None, :] + x[None, :, None] * e[:, None, :] + y[None, :, None] * n[:, None, :]


class Motion:
    """The aircraft's motion along a guideline, evaluable at any station.

    Parameters
    ----------
    guideline : Guideline
        The path of the datum point S.
    datum_length : float
        |SU|: cockpit to main gear (guide "cockpit") or nose gear to main gear ("nose").
    beta0 : float, optional
        Steering angle at the start, radians. 0 means the aircraft starts aligned with
        the first segment.

    Attributes
    ----------
    numeric_error : float
        Largest difference in beta (radians) between RK4 at the curve node spacing and
        at twice that spacing, over all numeric curves (0 when there are none): an upper
        estimate of the integration error.
    """

    def __init__(self, guideline: Guideline, datum_length: float, beta0: float = 0.0) -> None:
        if datum_length <= 0:
            raise ValueError("datum length must be positive")
        self.guideline = guideline
        self.d = float(datum_length)
        self.numeric_error = 0.0
        self._curve_nodes = {}
        kinks = {k.index: k.angle for k in guideline.kinks}
        self.segment_beta = []
        beta = float(beta0)
        for i, seg in enumerate(guideline.segments):
            # at a sharp vertex the path direction jumps while the aircraft's heading
            # cannot: the steering angle takes the whole jump
            beta = float(wrap_angle(beta + kinks.get(i, 0.0)))
            self.segment_beta.append(beta)
            beta = self._segment_end(i, seg.length)

    def _segment_end(self, i: int, local: float) -> float:
        """``_segment_beta`` of segment ``i`` at one local station: lines and arcs on
        scalars (:func:`line_end`, :func:`arc_end`: the arrays' numbers), curves
        integrated."""
        seg, b0 = self.guideline.segments[i], self.segment_beta[i]
        if isinstance(seg, Line):
            return float(line_end(b0, local, self.d))
        if isinstance(seg, Arc):
            return float(arc_end(b0, local, seg.radius, seg.sign, self.d))
        return float(self._segment_beta(i, np.array([local]))[0])

    def _segment_beta(self, i: int, local: np.ndarray) -> np.ndarray:
        seg, b0 = self.guideline.segments[i], self.segment_beta[i]
        if isinstance(seg, Line):
            return propagate_line(b0, local, self.d)
        if isinstance(seg, Arc):
            return propagate_arc(b0, local, seg.radius, seg.sign, self.d)
        if isinstance(seg, Curve):
            if i not in self._curve_nodes:
                nodes, beta = integrate_curve(seg, b0, self.d)
                coarse_nodes, coarse = integrate_curve(seg, b0, self.d, stride=2)
                fine_at_coarse = np.interp(coarse_nodes, nodes, beta)
                self.numeric_error = max(self.numeric_error, float(np.max(np.abs(fine_at_coarse - coarse))))
                self._curve_nodes[i] = (nodes, beta)
            nodes, beta = self._curve_nodes[i]
            j = np.clip(np.searchsorted(nodes, local, side="right") - 1, 0, len(nodes) - 1)
            return _rk4_step(seg, nodes[j], beta[j], local - nodes[j], self.d)
        raise TypeError(f"unknown segment {seg!r}")

    def beta(self, s: np.ndarray) -> np.ndarray:
        """Steering angle (radians, in (-pi, pi]) at stations ``s``."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        return self._beta_at(*self.guideline.locate(s))

    def _beta_at(self, idx: np.ndarray, local: np.ndarray) -> np.ndarray:
        """:meth:`beta` at stations located on the guideline (segment, local station)."""
        out = np.empty(len(idx))
        # straights and arcs at once: a densely drawn centerline has tens of thousands of them
        b0 = self.__dict__.get("_b0")
        if b0 is None or len(b0) != len(self.segment_beta):
            # the starting angles as an array once (a motion pickled without it makes it here)
            b0 = self._b0 = np.asarray(self.segment_beta)
        straight = self.guideline._lines.row[idx] >= 0
        if straight.any():
            out[straight] = propagate_line(b0[idx[straight]], local[straight], self.d)
        arcs = self.guideline._arcs
        round_ = arcs.row[idx] >= 0
        if round_.any():
            rows = arcs.row[idx[round_]]
            out[round_] = propagate_arc(b0[idx[round_]], local[round_], arcs.radius[rows], arcs.sign[rows], self.d)
        rest = np.flatnonzero(~(straight | round_))
        for i, m in by_segment(idx[rest]):
            out[rest[m]] = self._segment_beta(i, local[rest[m]])
        return wrap_angle(out)

    def end_beta(self) -> float:
        """The steering angle at the guideline's end: ``beta`` there, the same number
        (the segment :meth:`~dxfturn.geom.guideline.Guideline.locate` finds, its closed form
        on scalars, wrapped as the arrays are) without the guideline's arrays, which a
        movement's history, asked for its end only, would make for nothing."""
        i, local = self.guideline.locate(self.guideline.length)
        return float(wrap_angle(self._segment_end(int(i), float(local))))

    def heading(self, s: np.ndarray) -> np.ndarray:
        """Aircraft heading psi (direction U -> S), radians."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        return self._heading_at(*self.guideline.locate(s))[0]

    def _heading_at(self, idx: np.ndarray, local: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`heading` and :meth:`beta` at stations located on the guideline (segment,
        local station)."""
        beta = self._beta_at(idx, local)
        return self.guideline.evaluate_at("heading", idx, local, 0) - beta, beta

    def pose(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Main gear turn centre U (n, 2) and heading psi (n,) at stations ``s``."""
        u, psi, _ = self.pose_and_beta(s)
        return u, psi

    def pose_and_beta(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`pose` and :meth:`beta` at stations ``s``, from one location of them."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        # the stations located once for the guideline's heading and point and for beta
        at = self.guideline.locate(s)
        psi, beta = self._heading_at(*at)
        u = self.guideline.evaluate_at("point", *at, 2) - self.d * unit(psi)
        return u, psi, beta

    def body_points(self, s: np.ndarray, x: float | np.ndarray, y: float | np.ndarray) -> np.ndarray:
        """Drawing positions of body point(s) (x, y) at stations ``s``.

        Parameters
        ----------
        s : array (n,)
        x, y : float or array (m,)
            Body frame: origin at U, x forward, y left.

        Returns
        -------
        array (n, 2) for a single point, (n, m, 2) for several.
        """
        u, psi = self.pose(s)
        return place(u, psi, x, y)

    def nose_steering(self, s: np.ndarray, wheelbase: float, beta: np.ndarray | None = None) -> np.ndarray:
        """Nose-wheel steering angle B (radians, signed) at stations ``s``.

        ``B = atan((w/d) tan beta)``, taken continuously through 90 degrees so that a
        guideline the aircraft cannot hold shows angles beyond 90 rather than wrapping.
        ``beta``: :meth:`beta` at ``s`` when the caller has it already.
        """
        beta = self.beta(s) if beta is None else beta
        return np.arctan2(wheelbase * np.sin(beta), self.d * np.cos(beta))
