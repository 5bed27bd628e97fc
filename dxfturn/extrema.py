"""Maxima of functions of station, refined between samples.

The engine evaluates every quantity exactly at any station, so a minimum margin or a
maximum deviation is found by sampling and then refining the best bracket, never by
trusting the sampling grid: the result does not depend on the output step.
"""
from __future__ import annotations

import math

import numpy as np

_GOLD = (math.sqrt(5.0) - 1.0) / 2.0


def golden_max(f, a: float, b: float, tol: float = 1e-4):
    """Maximise a scalar function on [a, b] by golden-section search.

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
    def g(x):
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


def refine_max(f, stations, values=None, tol: float = 1e-4):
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
    s, v = golden_max(f, lo, hi, tol)
    if v < values[i]:  # bracket held no interior maximum (edge of range)
        return float(stations[i]), float(values[i])
    return s, v
