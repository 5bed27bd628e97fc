"""Angles and plane vectors: wrapping, unit vectors, normals, line intersection.

Radians, metres; vectorised with numpy.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from collections.abc import Sequence


TAU = 2.0 * math.pi


def wrap_angle(a: float | np.ndarray) -> np.ndarray:
    """Wrap angles to (-pi, pi]."""
    if isinstance(a, float):
        # one angle, as the joints and a motion's segments ask by the thousand: Python's
        # float remainder is numpy's (fmod, then the divisor's sign), the same numbers
        # without the arrays (tests/test_fast_paths.py)
        return np.float64(math.pi - (math.pi - a) % TAU)
    return np.pi - np.mod(np.pi - np.asarray(a, dtype=float), TAU)


def unit(angle: float | np.ndarray) -> np.ndarray:
    """Unit vectors (n, 2) for heading angles."""
    # filled in place rather than np.stack: the same numbers, without stack's overhead
    # on the millions of small arrays a run's refinements make
    angle = np.asarray(angle, dtype=float)
    out = np.empty(angle.shape + (2,))
    np.cos(angle, out=out[..., 0])
    np.sin(angle, out=out[..., 1])
    return out


def left_normal(angle: float | np.ndarray) -> np.ndarray:
    """Left-pointing unit normals (n, 2) for heading angles."""
    angle = np.asarray(angle, dtype=float)
    out = np.empty(angle.shape + (2,))
    np.negative(np.sin(angle), out=out[..., 0])
    np.cos(angle, out=out[..., 1])
    return out



def line_intersection(p: Sequence[float] | np.ndarray, u: Sequence[float] | np.ndarray,
                      q: Sequence[float] | np.ndarray, v: Sequence[float] | np.ndarray) -> np.ndarray | None:
    """Intersection of the lines ``p + s u`` and ``q + t v``; None when parallel."""
    p, u, q, v = (np.asarray(a, float) for a in (p, u, q, v))
    den = u[0] * v[1] - u[1] * v[0]
    if abs(den) < 1e-12:
        return None
    s = ((q[0] - p[0]) * v[1] - (q[1] - p[1]) * v[0]) / den
    return p + s * u

