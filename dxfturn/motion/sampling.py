"""The one sampler of every measurement: the stations a motion is measured at.

Checks, proofs, per-curve maxima, the swept envelope and the drawn violation
stretches all sample a :class:`~dxfturn.motion.kinematics.Motion` here
(:func:`sample_stations`); what comes out is refined between samples where it
matters, so no spacing changes a result. Its two parts serve on their own too:
:func:`even_stations` (a stretch at a spacing, both ends included; it lives in
:mod:`dxfturn.geom.stations` and is re-exported here) and :func:`split_turns` (more
stations where the heading turns fast).
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from dxfturn.errors import DxfturnError
from dxfturn.geom.stations import even_stations

if TYPE_CHECKING:
    from collections.abc import Callable
    from dxfturn.motion.kinematics import Motion

#: Cap on the aircraft heading change between measuring samples.
MAX_TURN = math.radians(2.0)
#: Station offset used to sample the approach side of a sharp vertex.
_KINK_EPS = 1e-7


def sample_stations(motion: Motion, step: float = 1.0, station_range: tuple[float, float] | None = None,
                    max_step: float | None = 1.0,
                    heading: Callable[[np.ndarray], np.ndarray] | None = None) -> np.ndarray:
    """Stations to measure a motion at: spacing <= step (and <= max_step), <= 2 deg turn.

    The one sampler behind every measurement (checks, proofs, per-curve maxima, the
    swept envelope); what comes out is then refined between samples where it matters.

    Parameters
    ----------
    motion : Motion
    step : float
        Requested sampling step (m).
    station_range : (float, float), optional
        Stations to check; default the whole route.
    max_step : float or None
        Cap on the step; None uses ``step`` as given (results do not change, only the
        amount of refinement does).
    heading : callable, optional
        The aircraft heading at stations, the same numbers as ``motion.heading`` (the
        checks pass their remembered poses); default ``motion.heading``.

    Returns
    -------
    numpy.ndarray
        Sorted unique stations, both ends, every segment end and the approach side of
        every sharp vertex included.
    """
    g = motion.guideline
    s0, s1 = clip_range(motion, station_range)
    h = float(step) if max_step is None else min(float(step), float(max_step))
    if not h > 0:
        raise DxfturnError(f"the sampling step must be positive (got {step})")
    parts = [even_stations(s0, s1, h), g.starts, [g.length]]
    # the approach side of a sharp vertex: beta (and the steering angle) jumps there
    parts.append([k.station - _KINK_EPS for k in g.kinks])
    s = np.unique(np.concatenate([np.asarray(p, float) for p in parts]))
    s = s[(s >= s0) & (s <= s1)]
    # heading changes by at most ~1/d per metre; split where it turned more than 2 deg
    return split_turns(s, np.unwrap((motion.heading if heading is None else heading)(s)), MAX_TURN)


def split_turns(stations: np.ndarray, heading: np.ndarray, max_turn: float) -> np.ndarray:
    """``stations`` with more between any two whose ``heading`` differs by more than
    ``max_turn`` (radians), evenly, so that no interval turns more than ``max_turn``.

    ``heading`` is taken as given (unwrap it first if it may jump by a turn).
    """
    k = np.ceil(np.abs(np.diff(heading)) / max_turn).astype(int)
    if not np.any(k > 1):
        return stations
    extra = [np.linspace(a, b, m + 1)[1:-1] for a, b, m in zip(stations[:-1], stations[1:], k) if m > 1]
    return np.unique(np.concatenate([stations] + extra))


def clip_range(motion: Motion, station_range: tuple[float, float] | None) -> tuple[float, float]:
    """The (start, end) of ``station_range`` clipped to the route (default: all of it)."""
    length = motion.guideline.length
    if station_range is None:
        return 0.0, length
    a, b = sorted(float(v) for v in station_range)
    if b < -1e-6 or a > length + 1e-6:
        raise DxfturnError(f"station range {station_range} lies outside the route (0 to {length:.3f} m)")
    return min(length, max(0.0, a)), max(0.0, min(length, b))
