"""Extremes and threshold crossings of functions of station, refined between samples.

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


def refine_min(f, stations, values=None, tol: float = 1e-4):
    """Global minimum of ``f``, see :func:`refine_max`."""
    s, v = refine_max(lambda x: -f(x), stations, None if values is None else -np.asarray(values), tol)
    return s, -v


def crossing(f, a: float, b: float, threshold: float, tol: float = 1e-3):
    """Station in [a, b] where ``f`` crosses ``threshold``, by bisection.

    ``f(a) - threshold`` and ``f(b) - threshold`` must have opposite signs.
    """
    fa = float(f(np.array([a]))[0]) - threshold
    while b - a > tol:
        m = (a + b) / 2.0
        fm = float(f(np.array([m]))[0]) - threshold
        if (fm > 0) == (fa > 0):
            a, fa = m, fm
        else:
            b = m
    return (a + b) / 2.0


def intervals_above(f, stations, values, threshold: float, tol: float = 1e-3):
    """Station intervals where ``f > threshold``, ends refined by bisection.

    Returns
    -------
    list of (start, end)
    """
    stations = np.asarray(stations, dtype=float)
    above = np.asarray(values) > threshold
    out = []
    i, n = 0, len(stations)
    while i < n:
        if not above[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and above[j + 1]:
            j += 1
        start = stations[0] if i == 0 else crossing(f, stations[i - 1], stations[i], threshold, tol)
        end = stations[-1] if j == n - 1 else crossing(f, stations[j], stations[j + 1], threshold, tol)
        out.append((float(start), float(end)))
        i = j + 1
    return out
