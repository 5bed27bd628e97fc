"""Maxima of functions of station, refined between samples.

The engine evaluates every quantity exactly at any station, so a minimum margin or a
maximum deviation is found by sampling and then refining the best bracket, never by
trusting the sampling grid: the result does not depend on the output step.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from collections.abc import Callable

_GOLD = (math.sqrt(5.0) - 1.0) / 2.0


def golden_max(f: Callable[[np.ndarray], np.ndarray], a: float, b: float,
               tol: float = 1e-4) -> tuple[float, float]:
    """Maximise a scalar function on [a, b] by golden-section search.

    The reference search, one station per evaluation; :func:`grid_max` finds the same
    maximum with a few vectorised evaluations (``tests/test_fast_paths.py`` compares
    them).

    Parameters
    ----------
    f : callable
        Takes an array of stations, returns an array of values.
    a, b : float
        Bracket, assumed to hold one local maximum.
    tol : float
        Width of the final bracket, in station units.

    Returns
    -------
    (station, value)
    """
    def g(x: float) -> float:
        return float(f(np.array([x]))[0])

    c, d = b - _GOLD * (b - a), a + _GOLD * (b - a)
    fc, fd = g(c), g(d)
    while b - a > tol:
        if fc >= fd:
            b, d, fd = d, c, fc
            c = b - _GOLD * (b - a)
            fc = g(c)
        else:
            a, c, fc = c, d, fd
            d = a + _GOLD * (b - a)
            fd = g(d)
    x = (a + b) / 2.0
    return x, g(x)


#: Intervals of each :func:`grid_max` pass: the bracket shrinks GRID / 2 times a pass.
GRID = 48


def grid_max(f: Callable[[np.ndarray], np.ndarray], a: float, b: float, tol: float = 1e-4) -> tuple[float, float]:
    """Maximise a function on [a, b] by passes of a vectorised grid.

    Each pass evaluates ``f`` at :data:`GRID` + 1 stations across the bracket in one
    call and keeps the two intervals either side of the best: the bracket shrinks 24
    times a pass, so a 1 m bracket reaches 1e-4 m in three calls where golden-section
    search makes about twenty (the cost of a call is mostly its overhead).

    Parameters and returns as :func:`golden_max`; the station is within ``tol`` of
    the bracket's maximum and the value is ``f`` there, never more than the maximum.
    """
    best_x, best_v = a, -np.inf
    while True:
        xs = np.linspace(a, b, GRID + 1)
        v = np.asarray(f(xs), dtype=float)
        i = int(np.argmax(v))
        if v[i] >= best_v:
            best_x, best_v = float(xs[i]), float(v[i])
        if b - a <= tol:
            return best_x, best_v
        a, b = xs[max(i - 1, 0)], xs[min(i + 1, GRID)]


def refine_max(f: Callable[[np.ndarray], np.ndarray], stations: np.ndarray, values: np.ndarray | None = None,
               tol: float = 1e-4) -> tuple[float, float]:
    """Global maximum of ``f`` over a sampled range, refined around the best sample.

    Parameters
    ----------
    f : callable
        Vectorised function of station.
    stations : array
        Increasing sample stations covering the range.
    values : array, optional
        ``f(stations)`` when already computed.

    Returns
    -------
    (station, value)
    """
    stations = np.asarray(stations, dtype=float)
    values = f(stations) if values is None else np.asarray(values)
    i = int(np.argmax(values))
    lo, hi = stations[max(i - 1, 0)], stations[min(i + 1, len(stations) - 1)]
    if hi <= lo:
        return float(stations[i]), float(values[i])
    s, v = grid_max(f, lo, hi, tol)
    if v < values[i]:  # bracket held no interior maximum (edge of range)
        return float(stations[i]), float(values[i])
    return s, v
