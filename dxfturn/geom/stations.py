"""Evenly spaced stations along a stretch: the one place the spacing idiom lives.

Every caller that wants "stations from ``a`` to ``b`` at about ``h``, both ends
included" (drawing a segment, sampling a motion, drawing a stretch of the drawn
route) asks :func:`even_stations`. Contract: the fewest equal intervals that are at
most the spacing apart (or, with ``nearest``, the whole number of intervals nearest
the spacing), never fewer than one interval, so a stretch of zero length or one
shorter than the spacing gives its two ends. The stations are exactly those of
``np.linspace(start, end, n + 1)``, so callers that used that expression before
get the very same floats.

Pure numpy; no other part of dxfturn is needed.
"""
from __future__ import annotations

import math

import numpy as np


def even_stations(start: float, end: float, spacing: float, nearest: bool = False,
                  min_intervals: int = 1) -> np.ndarray:
    """Evenly spaced stations from ``start`` to ``end``, both ends included.

    Parameters
    ----------
    start, end : float
        The stretch's first and last station (``end >= start``; a stretch given the
        wrong way round gets one interval).
    spacing : float
        The spacing asked for (positive).
    nearest : bool
        False: at most ``spacing`` apart (the fewest intervals that are); True: as near
        ``spacing`` as a whole number of intervals comes.
    min_intervals : int
        At least this many intervals (and always at least one), e.g. so that an arc
        gets a station every few degrees whatever the spacing.

    Returns
    -------
    numpy.ndarray
        ``n + 1`` stations, ``start`` first and ``end`` last, ``n`` the number of
        intervals.
    """
    ratio = (end - start) / spacing
    n = max(1, min_intervals, int(round(ratio) if nearest else math.ceil(ratio)))
    return np.linspace(start, end, n + 1)
