"""The one sampler of every measurement: the stations a motion is measured at.

Checks, proofs, per-curve maxima, the swept envelope and the drawn violation
stretches all sample a :class:`~dxfturn.motion.kinematics.Motion` here; what comes out
is refined between samples where it matters, so no spacing changes a result.
"""
from __future__ import annotations

import math

import numpy as np

from dxfturn.errors import DxfturnError

#: Cap on the aircraft heading change between measuring samples.
MAX_TURN = math.radians(2.0)
#: Station offset used to sample the approach side of a sharp vertex.
_KINK_EPS = 1e-7


def sample_stations(motion, step: float = 1.0, station_range=None, max_step: float | None = 1.0):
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
    n = max(1, int(math.ceil((s1 - s0) / h)))
    parts = [np.linspace(s0, s1, n + 1), g.starts, [g.length]]
    # the approach side of a sharp vertex: beta (and the steering angle) jumps there
    parts.append([k.station - _KINK_EPS for k in g.kinks])
    s = np.unique(np.concatenate([np.asarray(p, float) for p in parts]))
    s = s[(s >= s0) & (s <= s1)]
    # heading changes by at most ~1/d per metre; split where it turned more than 2 deg
    psi = np.unwrap(motion.heading(s))
    k = np.ceil(np.abs(np.diff(psi)) / MAX_TURN).astype(int)
    if np.any(k > 1):
        extra = [np.linspace(a, b, m + 1)[1:-1] for a, b, m in zip(s[:-1], s[1:], k) if m > 1]
        s = np.unique(np.concatenate([s] + extra))
    return s


def clip_range(motion, station_range):
    """The (start, end) of ``station_range`` clipped to the route (default: all of it)."""
    length = motion.guideline.length
    if station_range is None:
        return 0.0, length
    a, b = sorted(float(v) for v in station_range)
    if b < -1e-6 or a > length + 1e-6:
        raise DxfturnError(f"station range {station_range} lies outside the route (0 to {length:.3f} m)")
    return min(length, max(0.0, a)), max(0.0, min(length, b))
