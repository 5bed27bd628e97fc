"""Nose-wheel steering against the aircraft's limit and the FAA 50 degree warning."""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from dxfturn.motion.sampling import sample_stations

from dxfturn.checks.engine import MAX_STEP, TOL_ANGLE, _initial, _Kinematic, _place, _refine, _summaries
from dxfturn.geom.segments import Curve
from dxfturn.model import Violation

if TYPE_CHECKING:
    from dxfturn.motion.kinematics import Motion
    from dxfturn.rules.aircraft import Aircraft

#: FAA design practice flags nose-wheel steering angles above this (degrees).
STEERING_WARNING_DEG = 50.0


# --------------------------------------------------------------------------- steering


class _SteeringProblem:
    """f = -|B| in degrees, so that 'too much steering' is 'f below -limit'.

    The bound between two samples is exact on a line or an arc. There the curvature
    ``k`` is constant, so ``d beta/ds = k - sin(beta)/d`` is an autonomous equation in
    one unknown, and its solutions are monotone in ``s``: a solution cannot turn back
    without reaching a rest point, and it cannot reach one at finite ``s``. ``B =
    atan2(w sin beta, d cos beta)`` increases with ``beta`` (``dB/dbeta = w d / (d^2
    cos^2 beta + w^2 sin^2 beta) > 0``). So ``B`` is monotone too, and the largest
    ``|B|`` between two samples of one segment is at one of them. Splines and
    ellipses, and intervals where ``beta`` could reach 90 degrees, keep the Lipschitz
    bound. Without this, a small datum length made the Lipschitz bound so weak that
    every metre of a light aircraft's route was bisected down to a few centimetres.
    """

    def __init__(self, kin: _Kinematic, wheelbase: float) -> None:
        self.kin, self.w = kin, float(wheelbase)
        d = kin.d
        # |dB/dbeta| <= max(w/d, d/w) and |dbeta/ds| <= |k| + 1/d
        self.gain = max(self.w / d, d / self.w) * 180.0 / math.pi
        g = kin.motion.guideline
        self.closed_form = np.array([not isinstance(sg, Curve) for sg in g.segments])
        self.ends = g.starts + np.array([sg.length for sg in g.segments])
        # at a sharp vertex beta jumps: a sample at the vertex is on the next segment's side
        self.kink_after = np.zeros(len(g.segments), bool)
        for k in g.kinks:
            if k.index > 0:
                self.kink_after[k.index - 1] = True

    def _monotone(self, seg: np.ndarray, sa: np.ndarray, sb: np.ndarray, fa: np.ndarray,
                  fb: np.ndarray) -> np.ndarray:
        """Intervals inside one line or arc on which B is monotone (class docstring)."""
        starts = self.kin.motion.guideline.starts
        inside = (sa >= starts[seg]) & ((sb < self.ends[seg]) | ((sb == self.ends[seg]) & ~self.kink_after[seg]))
        # |B| < 90 deg at both ends means |beta| < 90 deg there, and beta moves by less
        # than 90 deg in between: it cannot wrap through 180 deg unseen
        turn = (sb - sa) * (self.kin.kmax[seg] + 1.0 / self.kin.d)
        return self.closed_form[seg] & inside & (fa > -90.0) & (fb > -90.0) & (turn < 0.5 * math.pi)

    def values(self, ch: np.ndarray, s: np.ndarray) -> np.ndarray:
        return -np.degrees(np.abs(self.kin.motion.nose_steering(s, self.w, self.kin.beta(s))))

    def cheap_bound(self, ch: np.ndarray, sa: np.ndarray, sb: np.ndarray, fa: np.ndarray,
                    fb: np.ndarray) -> np.ndarray:
        seg, _ = self.kin.motion.guideline.locate(0.5 * (sa + sb))
        rate = self.gain * (self.kin.kmax[seg] + 1.0 / self.kin.d) * self.kin.slack[seg]
        lipschitz = 0.5 * (fa + fb - (sb - sa) * rate)
        return np.where(self._monotone(seg, sa, sb, fa, fb), np.minimum(fa, fb), lipschitz)


def steering_checks(motion: Motion, aircraft: Aircraft, station_range: tuple[float, float] | None = None,
                    step: float = 1.0, max_step: float | None = MAX_STEP, stations: np.ndarray | None = None,
                    warning_deg: float = STEERING_WARNING_DEG,
                    kinematic: _Kinematic | None = None) -> tuple[dict, list[Violation], list[str]]:
    """Nose-wheel steering angle against the aircraft limit and the 50 degree warning.

    Parameters
    ----------
    motion : Motion
    aircraft : Aircraft
        ``nose_gear_to_main_gear`` (wheelbase) and ``max_steering_angle`` (degrees or
        None).
    station_range, step, max_step, stations :
        See :func:`gear_margins`.
    warning_deg : float
        FAA design warning level.
    kinematic : _Kinematic, optional
        See :func:`~dxfturn.checks.gear.gear_margins`.

    Returns
    -------
    summary : dict
        ``{value, station, x, y, limit}``, largest steering angle magnitude (degrees).
    violations : list of Violation
        ``kind="steering"``, ``part="nose gear"``; ``severity`` "violation" above the
        limit, "warning" above ``warning_deg``.
    notes : list of str
    """
    if getattr(motion, "towed", False):
        return _towed(motion, aircraft, station_range or (0.0, motion.guideline.length))
    kin = _Kinematic(motion) if kinematic is None else kinematic
    w = float(aircraft.nose_gear_to_main_gear)
    problem = _SteeringProblem(kin, w)
    st = sample_stations(motion, step, station_range, max_step) if stations is None else stations
    limit = aircraft.max_steering_angle
    notes = []
    levels = [(float(warning_deg), "warning")]
    if limit is None:
        notes.append("maximum nose-wheel steering angle unknown: steering limit not checked")
    else:
        levels.insert(0, (float(limit), "violation"))
    required = -np.array([lv for lv, _ in levels])
    ch, s, f, gap, _ = _initial(problem, len(levels), st)
    ch, s, f, gap = _refine(problem, ch, s, f, gap, required, np.zeros(len(levels), int), TOL_ANGLE)
    minima, runs = _summaries(ch, s, f, gap, required, len(levels))

    def nose(sta: float) -> np.ndarray:
        # motion.body_points(sta, w, 0)'s sum, from the poses the check made (a sample's)
        return _place(*kin.frames(np.array([sta])), np.array([[w, 0.0]]))[0, 0]

    summary = {}
    if minima[0] is not None:
        v, sta = minima[0]
        x, y = nose(sta)
        summary = dict(value=-v, station=sta, x=float(x), y=float(y),
                       limit=None if limit is None else float(limit), warning=float(warning_deg))
    violations = []
    for c, st0, st1, worst, sta in runs:
        x, y = nose(sta)
        violations.append(Violation("steering", "nose gear", "", st0, st1, -worst, sta, float(x), float(y),
                                    levels[c][0], None, levels[c][1], w, 0.0))
    return summary, violations, notes



def _towed(motion: Motion, aircraft: Aircraft, station_range: tuple[float, float]) -> tuple[dict, list, list]:
    """The nose-wheel angle of a towed (main-gear-guided) motion against the tow limit.

    The angle is ``atan(w kappa)`` of the path's curvature (:mod:`dxfturn.motion.towing`):
    constant on each line and arc, so its largest value is exact per segment (on a
    spline, at every node of its table as well). ``aircraft.max_steering_angle`` is the tow
    steering limit here; the FAA's 50 degree warning is about powered steering and does
    not apply.
    """
    g, w = motion.guideline, float(aircraft.nose_gear_to_main_gear)
    a, b = station_range
    limit = aircraft.max_steering_angle
    rows = []                     # (start, end, angle deg, station of the largest)
    for i, seg in enumerate(g.segments):
        s0, s1 = float(g.starts[i]), float(g.starts[i]) + seg.length
        if s1 < a - 1e-9 or s0 > b + 1e-9:
            continue
        lo, hi = max(s0, a), min(s1, b)
        probe = np.linspace(lo, hi, 65)
        if isinstance(seg, Curve):      # on a spline the largest curvature is at a node
            nodes = s0 + np.asarray(seg.s, float)
            probe = np.union1d(probe, nodes[(nodes >= lo) & (nodes <= hi)])
        ang = np.degrees(np.abs(motion.nose_steering(probe, w)))
        rows.append((lo, hi, float(ang.max()), float(probe[int(np.argmax(ang))])))
    notes = [] if limit is not None else ["tow steering limit unknown: not checked"]
    if not rows:
        return {}, [], notes
    top = max(rows, key=lambda r: r[2])
    x, y = motion.body_points(np.array([top[3]]), w, 0.0)[0]
    summary = dict(value=top[2], station=top[3], x=float(x), y=float(y),
                   limit=None if limit is None else float(limit), warning=None, towed=True)
    violations = []
    if limit is not None:
        over = [r for r in rows if r[2] > float(limit)]     # exact: no tolerance to give
        for r in over:
            x, y = motion.body_points(np.array([r[3]]), w, 0.0)[0]
            violations.append(Violation("steering", "nose gear", "", r[0], r[1], r[2], r[3], float(x), float(y),
                                        float(limit), None, "violation", w, 0.0))
    return summary, violations, notes
