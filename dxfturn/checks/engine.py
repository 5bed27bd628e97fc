"""Every check is a function of station ``s`` that is evaluated exactly from the motion
(:meth:`dxfturn.motion.kinematics.Motion.body_points`), never from a drawn track, and every
minimum and every interval end is *refined between samples*:

- the route is first sampled at ``min(step, max_step)`` (1 m by default) and at no more
  than 2 degrees of aircraft heading change, every segment end and both sides of every
  sharp vertex included;
- each sample interval then gets a rigorous **lower bound** of the checked quantity
  over the interval (below). Intervals whose bound could still beat the current
  minimum by more than ``TOL_VALUE`` (1 mm), or hide a dip below the required value,
  are bisected, as are the intervals where the quantity crosses the required value
  (until the crossing is bracketed to ``TOL_STATION``, 2 mm, and reported at the
  bracket middle, i.e. to 1 mm of station). This is branch and bound: the minimum that
  comes out is an attained value, and no point of the route can be lower by more than
  the tolerance, whatever the sampling step.

Lower bounds. A body point at distance ``r`` from U moves at most
``sqrt(1 + r^2/d^2)`` metres per metre of station (from ``dP/ds = cos(beta) e +
sin(beta)/d (x n - y e)``), so any 1-Lipschitz distance changes at most that fast.
Tighter, for parabolic minima and long plateaux: between two samples the track stays
within ``h^2/8 * (|k| + 2 sin(beta)max/d) * sqrt(1 + r^2/d^2)`` of its chord (the bound
on ``|d2P/ds2|`` from the steering law, ``k`` the guideline curvature), so

- a tyre edge point is at least ``dist(chord, pavement edge) - e`` from the edge when
  the chord lies inside the pavement;
- a plan-outline part is at least ``dist(hull, obstacle) - e`` from an obstacle, where
  ``hull`` is the convex hull of each triangle of the part at the two samples (the
  part is cut into triangles so that the hull of a concave part does not spill into
  its concavities).

A fine bound is only worked out where it can keep an interval whole: where even its
largest possible value (a chord is no farther from the edge than its nearer end, a hull
no farther from an object than the part at either end) stays below ``need``, the
threshold the interval is split under, the problem may return any value below ``need``.
The interval is split all the same, and that bound is never read again.

First samples given as lower bounds. A problem may give, for some first samples, only
a lower bound ``b`` of the value ``v`` (a tyre edge whose pavement cell shows it far
from the edge: :meth:`dxfturn.geom.pavement.PavementIndex.signed_distance_or_bound`).
The refinement is then that of the values measured everywhere, sample for sample. A
bound is kept only while ``b >= required`` and ``b`` is above the least measured value
of its channel (so of its group): then ``v`` is neither below the threshold nor a
minimum, so the violation runs, the minima and every interval's threshold are the same
with ``b`` as with ``v`` (the minima only fall as samples are added). What remains is
the intervals' bounds, and the cheap bound grows with the end values. An interval
bounded from a ``b`` whose cheap bound is below its threshold, or that ends a violation
run (whose threshold, the run's least value, rises when the run is split), has its ends
measured first and is bounded as with ``v`` (the fine bound too). The others'
thresholds only fall, and their cheap bound from ``b`` reaches the threshold: so did
the one from ``v``, at least as high, and no fine bound was worked out there either.
Such an interval is kept whole with ``b`` as with ``v``, now and at every later step.

The bounds are rigorous on lines and arcs (closed-form motion). On numeric curves
(splines, ellipses: RK4 and Hermite interpolation) the second-derivative bound is
doubled to cover the numerical motion; there it is a safe estimate rather than a proof.

This module is core: plain numpy and shapely, no DXF, no command line.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Mapping

import numpy as np

from dxfturn.geom.growing import put
from dxfturn.geom.segments import Curve, max_curvature
from dxfturn.geom.vectors import unit
from dxfturn.rules.criteria import passes

if TYPE_CHECKING:
    from collections.abc import Sequence
    from dxfturn.checks.gear import _GearProblem
    from dxfturn.checks.obstacles import _ObstacleProblem
    from dxfturn.checks.steering import _SteeringProblem
    from dxfturn.geom.guideline import Guideline
    from dxfturn.motion.kinematics import Motion

    #: A sampled check (see :func:`_refine`).
    Problem = _GearProblem | _ObstacleProblem | _SteeringProblem
    #: Samples of channels: channel, station, value and clear-interval flag of each.
    Samples = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]

#: Minima are found to this tolerance (metres for distances).
TOL_VALUE = 1e-3
#: Same for steering angles (degrees).
TOL_ANGLE = 1e-2
#: Crossings of the required value are bracketed to this width of station (metres).
TOL_STATION = 2e-3
#: Relative round-off allowed for when a fine bound is judged sure to stay below the
#: threshold its interval is split under (and so is not worked out: :func:`_refine`).
ROUND_OFF = 1e-9
#: Intervals narrower than this are never split further (metres of station).
H_MIN = 2e-4
#: Default cap on the sampling step (metres of station).
MAX_STEP = 1.0
_MAX_ITER = 80



# --------------------------------------------------------------------------- sampling


def _segment_kmax(guideline: Guideline) -> np.ndarray:
    """Largest |curvature| on each segment (for the chord-deviation bound)."""
    return np.array([max_curvature(sg) for sg in guideline.segments])


class _Kinematic:
    """Pose and the bounds shared by all body-point checks.

    The frames and steering angles it computes are remembered by station: a route's
    checks and their refinements ask again and again for the poses at the samples
    (every channel, both ends of every interval bounded, each check in turn). A pose
    depends on its own station only, so the numbers are the same as computed afresh.
    One ``_Kinematic`` serves one motion's checks (:func:`dxfturn.checks.route.check_route`).
    """

    def __init__(self, motion: Motion) -> None:
        self.motion = motion
        self.d = motion.d
        self.towed = bool(getattr(motion, "towed", False))
        self.kmax = _segment_kmax(motion.guideline)
        # curves are RK4 + Hermite: allow their second derivative some numeric slack
        self.slack = np.array([2.0 if isinstance(sg, Curve) else 1.0 for sg in motion.guideline.segments])
        # the stations remembered, sorted, with the row of each in ``_pose``: U, the heading
        # and normal units, the heading and beta (rows in the order they were made)
        self._s, self._row = np.zeros(0), np.zeros(0, int)
        self._pose, self._made = np.zeros((0, 8)), 0

    def _rows(self, s: np.ndarray) -> np.ndarray:
        """The rows of ``_pose`` at stations ``s``, the missing ones made."""
        s = np.asarray(s, float).ravel()
        pos = np.searchsorted(self._s, s)
        known = pos < len(self._s)
        known[known] = self._s[pos[known]] == s[known]
        if not known.all():
            # each missing station once (every channel asks for the same ones)
            new = np.unique(s[~known])
            if self.towed:      # main-gear guided: no steering angle to remember
                (u, psi), beta = self.motion.pose(new), np.full(len(new), np.nan)
            else:
                u, psi, beta = self.motion.pose_and_beta(new)
            end = self._made + len(new)
            self._pose = put(self._pose, self._made,
                             np.column_stack([u, unit(psi), -np.sin(psi), np.cos(psi), psi, beta]))
            at = np.searchsorted(self._s, new)
            self._s = np.insert(self._s, at, new)
            self._row = np.insert(self._row, at, np.arange(self._made, end))
            self._made = end
            pos = np.searchsorted(self._s, s)
        return self._row[pos]

    def nearest_known(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """For each station of ``s``: U at the nearest station whose pose is remembered,
        and how far in station that is (0 where it is ``s`` itself); None when none is.
        Nothing is made: a screen reads the poses the checks before it made."""
        s = np.asarray(s, float).ravel()
        if not len(self._s) or not len(s):
            return None
        pos = np.searchsorted(self._s, s)
        lo, hi = np.clip(pos - 1, 0, len(self._s) - 1), np.clip(pos, 0, len(self._s) - 1)
        pick = np.where(np.abs(self._s[hi] - s) <= np.abs(s - self._s[lo]), hi, lo)
        return self._pose[self._row[pick], 0:2], np.abs(self._s[pick] - s)

    def frames(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """U, the heading unit and the left normal unit at stations ``s``."""
        rows = self._rows(s)        # first: it may grow ``_pose``
        pose = self._pose[rows]
        return pose[:, 0:2], pose[:, 2:4], pose[:, 4:6]

    def heading(self, s: np.ndarray) -> np.ndarray:
        """The aircraft heading at stations ``s`` (``motion.heading``'s numbers)."""
        rows = self._rows(s)
        return self._pose[rows, 6]

    def beta(self, s: np.ndarray) -> np.ndarray:
        """The steering angle at stations ``s`` (of a motion that is not towed)."""
        rows = self._rows(s)
        return self._pose[rows, 7]

    def speed(self, r: float | np.ndarray) -> np.ndarray:
        """Largest speed (m per m of station) of a body point at distance r from U."""
        if self.towed:
            return self.motion.speed_bound(r, float(self.kmax.max(initial=0.0)))
        return np.sqrt(1.0 + (np.asarray(r, float) / self.d) ** 2)

    def deviation(self, sa: np.ndarray, sb: np.ndarray, r: float | np.ndarray) -> np.ndarray:
        """Upper bound of the distance of a body point's track from its chord on [sa, sb]."""
        h = sb - sa
        if self.towed:      # main-gear guided: the motion's own bound (dxfturn.motion.towing)
            return self.motion.chord_bound(h, r, self.motion.kmax_between(sa, sb), self.motion.jump_between(sa, sb))
        seg, _ = self.motion.guideline.locate(0.5 * (sa + sb))
        k = self.kmax[seg]
        growth = k + 1.0 / self.d                      # |d beta/ds| <= |k| + 1/d
        ba = np.abs(self.beta(sa))
        bb = np.abs(self.beta(sb))
        smax = np.minimum(1.0, 0.5 * (ba + bb + growth * h))
        return self.slack[seg] * h * h / 8.0 * (k + 2.0 * smax / self.d) * self.speed(r)


def _place(u: np.ndarray, e: np.ndarray, n: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """World coordinates (n, k, 2) of body points pts (k, 2) at poses (u, e, n) (n, 2)."""
    return u[:, None, :] + pts[None, :, :1] * e[:, None, :] + pts[None, :, 1:] * n[:, None, :]


# --------------------------------------------------------------------------- engine


def _may_keep(most: np.ndarray, near: np.ndarray, need: np.ndarray) -> np.ndarray:
    """Where a fine bound whose largest possible value is ``most`` (``near``: the end
    distance it comes from) may keep its interval whole: ``most`` is not surely below
    ``need``, to :data:`ROUND_OFF` of ``near`` (see the module docstring)."""
    return most + ROUND_OFF * (1.0 + np.abs(near)) >= need


def _refine(problem: Problem, ch: np.ndarray, s: np.ndarray, f: np.ndarray, gap: np.ndarray, required: np.ndarray,
            group: np.ndarray, tol_value: float, refine_min: bool = True, lower: np.ndarray | None = None) -> Samples:
    """Branch and bound on sampled channels (see the module docstring).

    Parameters
    ----------
    problem : object
        ``values(ch, s)``, ``cheap_bound(ch, sa, sb, fa, fb)`` and optionally
        ``fine_bound(ch, sa, sb, fa, fb, need)``, vectorised over pairs (``need``: above).
    ch, s, f : arrays
        Samples sorted by channel then station.
    gap : bool array
        True where the interval to the next sample is known to be clear (not refined).
    required : array (n_channels,)
        Threshold per channel (-inf when none).
    group : int array (n_channels,)
        Channels whose minimum is refined together (their common minimum only).
    tol_value : float
    refine_min : bool
        Refine the group minima (always refines violations).
    lower : bool array, optional
        Where ``f`` is a lower bound, measured when needed (see the module docstring).

    Returns
    -------
    ch, s, f, gap : arrays, refined and sorted (``f`` a bound where one was never needed).
    """
    ch, s, f, gap = np.asarray(ch), np.asarray(s, float), np.array(f, float), np.asarray(gap, bool)
    lb = np.full(len(s), np.nan)
    n_groups = int(group.max()) + 1 if len(group) else 0
    fine = getattr(problem, "fine_bound", None)
    lazy = _kept_bounds(problem, ch, s, f, required, lower)
    for _ in range(_MAX_ITER):
        n = len(s)
        if n < 2:
            break
        req = required[ch]
        below = f < req
        valid = (ch[:-1] == ch[1:]) & ~gap[:-1]
        width = s[1:] - s[:-1]
        # group minima and violation runs (maximal runs of samples below the threshold)
        gbest = np.full(n_groups, np.inf)
        np.minimum.at(gbest, group[ch], f)
        link = np.concatenate([[False], valid & below[:-1] & below[1:]])
        run = np.cumsum(below & ~link) - 1
        n_runs = int(run[-1]) + 1 if n else 0
        rbest = np.full(max(n_runs, 1), np.inf)
        if n_runs:
            np.minimum.at(rbest, run[below], f[below])
        in_run = below[:-1] | below[1:]
        rid = np.where(below[:-1], run[:-1], run[1:])
        out_thr = req[:-1] - tol_value
        if refine_min:
            out_thr = np.maximum(out_thr, gbest[group[ch[:-1]]] - tol_value)
        thr = np.where(in_run, rbest[np.clip(rid, 0, len(rbest) - 1)] - tol_value, out_thr)
        # lower bounds of new intervals: cheap first, the expensive one only if needed
        new = valid & np.isnan(lb[:-1]) & (width > H_MIN)
        idx = np.flatnonzero(new)
        if len(idx):
            cb = _cheap_bounds(problem, ch, s, f, lazy, idx, thr[idx], in_run[idx])
            lb[idx] = cb
            if fine is not None:
                weak = cb < thr[idx]
                j = idx[weak]
                if len(j):
                    lb[j] = np.maximum(cb[weak], fine(ch[j], s[j], s[j + 1], f[j], f[j + 1], thr[j]))
        crossing = below[:-1] != below[1:]
        flag = valid & (
            (crossing & (width > TOL_STATION)) | ((lb[:-1] < thr) & (width > H_MIN))
        )
        idx = np.flatnonzero(flag)
        if not len(idx):
            break
        mid = 0.5 * (s[idx] + s[idx + 1])
        fm = problem.values(ch[idx], mid)
        lb[idx] = np.nan
        ch, s, f = np.insert(ch, idx + 1, ch[idx]), np.insert(s, idx + 1, mid), np.insert(f, idx + 1, fm)
        gap, lb = np.insert(gap, idx + 1, False), np.insert(lb, idx + 1, np.nan)
        lazy = None if lazy is None else np.insert(lazy, idx + 1, False)
    return ch, s, f, gap


def _kept_bounds(problem: Problem, ch: np.ndarray, s: np.ndarray, f: np.ndarray, required: np.ndarray,
                 lower: np.ndarray | None) -> np.ndarray | None:
    """Where the samples' ``f`` stays a lower bound (``lower``, those that may stand for
    their value: see the module docstring; the others measured, in place); None where
    none is."""
    if lower is None or not np.any(lower):
        return None
    lazy = np.array(lower, bool)
    # (the least of its channel, at least its group's: so the channels' minima hold too)
    least = np.full(len(required), np.inf)
    np.minimum.at(least, ch[~lazy], f[~lazy])
    _measure(problem, ch, s, f, lazy, np.flatnonzero(lazy & ((f < required[ch]) | (f <= least[ch]))))
    return lazy


def _cheap_bounds(problem: Problem, ch: np.ndarray, s: np.ndarray, f: np.ndarray, lazy: np.ndarray | None,
                  idx: np.ndarray, thr: np.ndarray, in_run: np.ndarray) -> np.ndarray:
    """The cheap bounds of the intervals ``idx`` (thresholds ``thr``); the ends given as
    lower bounds (``lazy``) of those below their threshold or in a violation run are
    measured first (see the module docstring)."""
    cb = problem.cheap_bound(ch[idx], s[idx], s[idx + 1], f[idx], f[idx + 1])
    if lazy is not None:
        ask = (lazy[idx] | lazy[idx + 1]) & ((cb < thr) | in_run)
        if ask.any():
            j = idx[ask]
            _measure(problem, ch, s, f, lazy, np.concatenate([j, j + 1]))
            cb[ask] = problem.cheap_bound(ch[j], s[j], s[j + 1], f[j], f[j + 1])
    return cb


def _measure(problem: Problem, ch: np.ndarray, s: np.ndarray, f: np.ndarray, lazy: np.ndarray,
             at: np.ndarray) -> None:
    """Measure the samples ``at`` whose value ``f`` is only a lower bound (``lazy``), in place."""
    at = np.unique(at)
    at = at[lazy[at]]
    if len(at):
        f[at] = problem.values(ch[at], s[at])
        lazy[at] = False


def _summaries(ch: np.ndarray, s: np.ndarray, f: np.ndarray, gap: np.ndarray, required: np.ndarray,
               n_channels: int) -> tuple[list[tuple[float, float] | None], list[tuple[int, float, float, float, float]]]:
    """Per channel minimum and violation runs of refined samples.

    Returns
    -------
    minima : list of (value, station) or None, per channel
    runs : list of (channel, start, end, worst, station)
    """
    minima = [None] * n_channels
    runs = []
    if not len(s):
        return minima, runs
    bounds = np.flatnonzero(np.diff(ch)) + 1
    starts = np.concatenate([[0], bounds])
    ends = np.concatenate([bounds, [len(ch)]])
    for a, b in zip(starts, ends):
        c = int(ch[a])
        fc, sc, gc = f[a:b], s[a:b], gap[a:b]
        i = int(np.argmin(fc))
        minima[c] = (float(fc[i]), float(sc[i]))
        below = fc < required[c]
        if not below.any():
            continue
        edges = np.diff(np.concatenate([[0], below.astype(int), [0]]))
        for r0, r1 in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1):
            # a run that never goes deeper than the tolerance meets the requirement
            if passes(fc[r0 : r1 + 1].min(), required[c]):
                continue
            # each end is the middle of its crossing bracket (or the range end)
            st = sc[r0] if r0 == 0 or gc[r0 - 1] else 0.5 * (sc[r0 - 1] + sc[r0])
            en = sc[r1] if r1 == len(sc) - 1 or gc[r1] else 0.5 * (sc[r1] + sc[r1 + 1])
            w = r0 + int(np.argmin(fc[r0 : r1 + 1]))
            runs.append((c, float(st), float(en), float(fc[w]), float(sc[w])))
    return minima, runs


def _initial(problem: Problem, n_channels: int, stations: np.ndarray) -> tuple[np.ndarray, ...]:
    """The first samples (every channel at every station, channel after channel) and
    where their value is only a lower bound (:func:`_refine`'s ``lower``)."""
    ch = np.repeat(np.arange(n_channels), len(stations))
    s = np.tile(stations, n_channels)
    # a problem that can takes the stations' poses once, and may bound what it need not measure
    grid = getattr(problem, "grid_values", None)
    if grid is not None:
        f, lower = grid(stations)
    else:
        f, lower = problem.values(ch, s), np.zeros(len(s), bool)
    return ch, s, f, np.zeros(len(s), bool), lower


def _required(value: float | Mapping[str, float] | None, parts: Sequence[str],
              default: float = -np.inf) -> np.ndarray:
    """Threshold per channel from a number, a {part: value} mapping, or None."""
    out = []
    for part in parts:
        if value is None:
            v = None
        elif isinstance(value, Mapping):
            v = value.get(part, value.get("default"))
        else:
            v = value
        out.append(default if v is None else float(v))
    return np.asarray(out, float)


def _add_overall(d: dict[str, dict]) -> None:
    vals = [(v["value"], k) for k, v in d.items() if v.get("value") is not None]
    if vals:
        _, k = min(vals)
        d["overall"] = dict(d[k], label=k)

