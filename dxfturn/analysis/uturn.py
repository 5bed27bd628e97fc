"""180-degree turns: at a runway end, on a turn pad, at a taxiway dead end.

Contract: :func:`uturn` takes an end point, the direction the aircraft arrives in,
the pavement, the aircraft and the wheel-to-edge clearance M, and returns a
:class:`UTurn`: the datum path of a turn that fits (every wheel keeps M from the
pavement edge, checked by the exact sweep and gear check of any route), or, when none
fits, the tightest turn at the design nose-wheel steering angle with the width it
would need. It draws nothing; the caller makes a route of the guideline and analyses
it like any other.

The construction (every assumption in one place)
-------------------------------------------------
- **Frame.** ``x`` along the approach heading with the end point at ``x = 0``, ``y``
  to its left. The aircraft arrives aligned with the approach (steering angle 0 at
  the guideline's start).
- **The path: the steady turn at the design angle.** The nose wheel is held at the
  design angle B (Annex 14 3.3 recommends at most 45 degrees) through the whole
  turn. Then the main gear turn centre U turns about a point on its axle line at
  ``rho = w / tan(B)`` and the datum (cockpit, or nose gear with ``guide="nose"``),
  d ahead of U, about the same point at ``R = sqrt(rho^2 + d^2)``
  (``../shared/reference/kinematics.md``). The datum path is: a straight approach
  line parallel to the centre line at a lateral offset ``y0``; a kink, where the
  pilot puts the nose wheel over to B (the engine's steering angle jumps by the
  kink, here exactly to the steady value); the arc of radius R through 180 degrees
  turning ``side``; a kink back onto a straight return line ``2 rho`` across,
  the other way. The nose-wheel angle is exactly B on the arc and 0 on the lines.
  It is the tightest turn at that angle: the main gear's path cannot bend more
  tightly than ``rho`` while the nose wheel stays within B, so U crosses at least
  ``2 rho`` and the outer main wheels ``2 (rho + T/2)`` in any such 180-degree turn,
  which this one attains (the nose gear, swinging out crosswise, may add to it).
  The lateral shift from the centre line onto the offset approach line (a gentle
  S-bend on a runway) is not part of the path; the result's notes give the offset.
  The approach is one datum length d long (the aircraft starts aligned, so its
  length changes nothing in the turn); the return line is 3 d.
- **The placement.** Along the approach, as near the end as the pavement allows:
  the first trial puts the gear's forward-most point (over the whole turn) M (and
  1 cm) short of where the centre line, carried on beyond the end point, leaves the
  pavement, but never lets the datum path pass the end point itself; later trials step back 1 m at
  a time, up to :data:`SEARCH_BACK` datum-plus-radius lengths. Across, the gear
  tracks' lateral extent is centred on the pavement's chord across the approach at
  the turn's centre (where the tracks reach furthest across). Each trial is screened by testing that the sampled tyre tracks
  lie in the pavement shrunk by M; a trial that passes is then checked exactly
  (:class:`~dxfturn.motion.sweep.Sweep`,
  :func:`~dxfturn.checks.route.check_route`, with the pavement and M): the first
  turn that keeps M at every wheel is kept, at most :data:`EXACT_TRIALS` exact checks
  a side. Left and right turns are both tried; of two that fit, the one nearer the
  end (left on a tie). The pavement is clipped to a box that holds every trial's
  tracks with :data:`ROOM` to spare, so a wheel's nearest edge is a real one.
- **The widths.** ``available_width`` is the length of the pavement chord across the
  approach through the centre line at the turn's centre, of the trial reported. ``needed_width`` (only when
  no turn fits) is the lateral extent, across the approach, of the tyre tracks of
  every gear point the gear check checks (the outer edges of each main gear leg on
  both sides and the nose gear), over the whole path, plus M on each side: the width
  of a straight-edged strip the tightest turn at the design angle needs. With no
  fit, the turn reported is the nearest-the-end trial of the side whose chord there
  is the wider (left on a tie), checked exactly so its margins are the real ones.
- **What a "does not fit" means.** No steady turn at the design angle, placed as
  above, keeps M at every wheel. A pilot may still turn with more nose-wheel angle
  (up to the aircraft's limit) or a cleverer path; the verdict is the design check of
  Annex 14 3.3, not a proof that no aircraft could turn there.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import shapely

from dxfturn.checks.gear import gear_points
from dxfturn.checks.route import check_route
from dxfturn.errors import DxfturnError
from dxfturn.geom.extrema import refine_max
from dxfturn.geom.guideline import Guideline
from dxfturn.geom.pavement import PavementIndex
from dxfturn.geom.segments import Arc, Line
from dxfturn.geom.vectors import left_normal, unit
from dxfturn.motion.kinematics import Motion
from dxfturn.motion.sampling import sample_stations
from dxfturn.motion.sweep import Sweep
from dxfturn.rules.criteria import passes

if TYPE_CHECKING:
    from collections.abc import Sequence
    from dxfturn.rules.aircraft import Aircraft

#: How far back from the nearest-the-end placement the turn is searched for, in units
#: of (datum length + radius).
SEARCH_BACK = 3.0
#: Step of that search along the approach (m).
SEARCH_STEP = 1.0
#: Trials checked exactly at most, per side (the screen passes few).
EXACT_TRIALS = 3
#: Spacing of the samples of the screen and of the track extents (m).
SAMPLE = 0.25
#: Length of the return line, in datum lengths: the main gear's deviation after the
#: turn has decayed to exp(-3) (5 %) of its value at the arc's end.
LEAD_OUT = 3.0
#: Pavement kept around every trial's tracks when the pavement is clipped to the end
#: (m): an edge of the clip is never nearer a wheel than this.
ROOM = 100.0
#: Kept beyond M when the turn is placed against the pavement's end (m), so that the
#: exact check is not decided by rounding at the tolerance.
PLACE_SLACK = 0.01
#: Sides in the order they are tried.
SIDES = ("left", "right")


@dataclass(frozen=True)
class UTurn:
    """A 180-degree turn at one end, and whether it fits.

    Attributes
    ----------
    where : str
        The caller's word for the place ("runway end", "turn pad", "dead end").
    xy : tuple of float
        The end point given (local metres).
    heading : float
        The approach direction (radians, counter-clockwise from +x).
    side : str
        ``"left"`` or ``"right"``: which way the turn reported goes.
    guideline : Guideline or None
        The datum path of that turn, approach and return included.
    fits : bool
        Every wheel keeps the margin from the pavement edge over the whole path
        (exact check) and the steering stays within the design angle.
    max_steering_deg : float
        Largest nose-wheel steering angle over the path (degrees, engine, refined).
    design_steering_deg : float
    margin : float
        The required wheel-to-edge clearance M (m).
    available_width : float or None
        Pavement chord across the approach at the arc's centre (m); None when the
        centre line point there is not on pavement.
    needed_width : float or None
        When no turn fits: the lateral extent of the tyre tracks plus M each side (m).
    notes : tuple of str
        What was assumed, found and where the turn was placed.
    radius : float
        The datum path's arc radius (m).
    turn_start : float
        Distance from the arc's start back to the end point, along the approach (m).
    min_margin : float or None
        The smallest wheel-to-edge distance of the exact check of the turn reported
        (m); None without pavement edges near it.
    """

    where: str
    xy: tuple
    heading: float
    side: str
    guideline: Guideline | None
    fits: bool
    max_steering_deg: float
    design_steering_deg: float
    margin: float
    available_width: float | None
    needed_width: float | None
    notes: tuple
    radius: float = float("nan")
    turn_start: float = float("nan")
    min_margin: float | None = None


@dataclass(frozen=True)
class _Template:
    """The turn built at the origin heading +x with y0 = 0: its tyre tracks' extents."""

    rho: float                  # main gear turn radius
    radius: float               # datum arc radius
    d: float                    # datum length
    points: np.ndarray          # (n, 2) sampled tyre track points, local frame
    y_min: float
    y_max: float
    x_max: float


def turn_radii(aircraft: Aircraft, design_steering_deg: float, guide: str = "cockpit") -> tuple[float, float]:
    """(rho, R): the main gear's and the datum's turn radii at the design nose-wheel angle.

    With the nose wheel held at B, the turn centre lies on the main gear axle line at
    ``rho = w / tan(B)`` from U; the datum, d ahead of U, turns about it at
    ``R = sqrt(rho^2 + d^2)`` (``../shared/reference/kinematics.md``).
    """
    if not 0.0 < design_steering_deg < 90.0:
        raise DxfturnError(f"design steering angle {design_steering_deg:g} deg must be between 0 and 90")
    d, w = aircraft.datum_length(guide), aircraft.nose_gear_to_main_gear
    rho = w / math.tan(math.radians(design_steering_deg))
    return rho, math.hypot(rho, d)


def turn_path(xy: Sequence[float], heading: float, rho: float, d: float, side: str, x0: float, y0: float,
              lead_in: float, lead_out: float) -> Guideline:
    """The datum path: approach line, the 180-degree steady turn ``side``, return line.

    The datum kinks at ``(x0, y0)`` onto the arc of radius ``sqrt(rho^2 + d^2)`` about
    the centre ``rho`` to the ``side`` of the main gear U (then d behind it), follows it
    through 180 degrees and kinks back onto the return line, ``2 rho`` across.

    Parameters
    ----------
    xy, heading
        The end point and the approach direction.
    rho, d : float
        The main gear's turn radius and the datum length.
    side : {"left", "right"}
    x0, y0 : float
        Where the datum leaves the approach line, in the end's frame (x along the
        approach from the end point, y to its left).
    lead_in, lead_out : float
        Lengths of the approach and return lines.
    """
    s = 1.0 if side == "left" else -1.0
    u, n = unit(heading), left_normal(heading)
    p1 = np.asarray(xy, float) + x0 * u + y0 * n
    centre = p1 - d * u + s * rho * n
    arc = Arc(tuple(centre), math.hypot(rho, d), heading - s * math.atan2(rho, d), s * math.pi)
    p2 = 2.0 * centre - p1
    return Guideline([Line(tuple(p1 - lead_in * u), tuple(p1)), arc, Line(tuple(p2), tuple(p2 - lead_out * u))])


def _template(aircraft: Aircraft, rho: float, side: str, guide: str) -> _Template:
    d = aircraft.datum_length(guide)
    g = turn_path((0.0, 0.0), 0.0, rho, d, side, 0.0, 0.0, d, LEAD_OUT * d)
    motion = Motion(g, d)
    pts = gear_points(aircraft)
    bx, by = np.array([p[2] for p in pts]), np.array([p[3] for p in pts])
    st = sample_stations(motion, SAMPLE, max_step=None)
    tracks = motion.body_points(st, bx, by)              # (n, m, 2)
    ext = []
    # each extreme (right, left, forward) of every gear point's track, refined between samples
    for coord, sgn in ((1, -1.0), (1, 1.0), (0, 1.0)):
        best = -math.inf
        for j in range(len(pts)):
            f = lambda s, j=j, c=coord, k=sgn: k * motion.body_points(s, bx[j], by[j])[:, c]  # noqa: E731
            best = max(best, refine_max(f, st, sgn * tracks[:, j, coord])[1])
        ext.append(sgn * best)
    return _Template(rho, math.hypot(rho, d), d, tracks.reshape(-1, 2), ext[0], ext[1], ext[2])


def _chord(geom: shapely.Geometry, origin: np.ndarray, direction: np.ndarray, reach: float) -> tuple | None:
    """(lo, hi): the stretch of the line ``origin + t * direction`` in the pavement piece
    holding ``origin`` (t within +-reach); None when ``origin`` is not on pavement."""
    line = shapely.LineString([origin - reach * direction, origin + reach * direction])
    inside = shapely.intersection(line, geom)
    for part in shapely.get_parts(inside):
        if part.geom_type != "LineString" or part.length == 0:
            continue
        t = (np.asarray(part.coords) - origin) @ direction
        lo, hi = float(t.min()), float(t.max())
        if lo <= 1e-9 and hi >= -1e-9:
            return lo, hi
    return None


#: The screen tests every PROBE-th track point first (the same answer, found sooner).
PROBE = 16


class _Site:
    """The pavement near one end: clipped, shrunk by M, and its chords in the end's frame."""

    def __init__(self, pavement: shapely.Geometry, xy: Sequence[float], heading: float, margin: float,
                 reach: float) -> None:
        self.xy = np.asarray(xy, float)
        self.heading = float(heading)
        self.u, self.n = unit(heading), left_normal(heading)
        self.reach = reach
        box = shapely.box(*(self.xy - reach), *(self.xy + reach))
        self.geom = shapely.make_valid(shapely.intersection(pavement, box))
        self.shrunk = self.geom.buffer(-margin) if margin > 0 else self.geom
        shapely.prepare(self.shrunk)
        # the exact checks measure to the clipped pavement: its cut edges lie ROOM
        # beyond every trial's tracks (``reach``), so a wheel's nearest edge within
        # ROOM is a real one
        self.index = PavementIndex(self.geom)

    def ahead(self) -> float | None:
        """How far the centre line, carried on beyond the end, stays on pavement."""
        c = _chord(self.geom, self.xy, self.u, self.reach)
        return None if c is None else c[1]

    def across(self, x: float) -> tuple | None:
        """(y_right, y_left): the pavement chord across the approach at ``x``."""
        return _chord(self.geom, self.xy + x * self.u, self.n, self.reach)

    def inside(self, t: _Template, x0: float, y0: float) -> bool:
        """The screen: every sampled tyre track point in the pavement shrunk by M."""
        p = self.xy + (t.points[:, 0] + x0)[:, None] * self.u + (t.points[:, 1] + y0)[:, None] * self.n
        # most trials fail: a point in PROBE finds a failing one for a fraction of the tests
        few = p[::PROBE]
        if not np.all(shapely.contains_xy(self.shrunk, few[:, 0], few[:, 1])):
            return False
        return bool(np.all(shapely.contains_xy(self.shrunk, p[:, 0], p[:, 1])))


@dataclass(frozen=True)
class _Trial:
    x0: float
    y0: float
    width: float | None
    guideline: Guideline
    checked: object = None      # CheckResult of the exact check, when made


def _placements(site: _Site, t: _Template, margin: float, d: float):
    """(x0, y0, available width) of each trial placement, nearest the end first."""
    ahead = site.ahead()
    far = 0.0 if ahead is None else ahead
    # the gear M short of the pavement's end, the datum path never beyond the end point
    x_first = min(far - t.x_max - margin - PLACE_SLACK, t.d - t.radius)
    steps = int(SEARCH_BACK * (d + t.radius) / SEARCH_STEP)
    for k in range(steps + 1):
        x0 = x_first - k * SEARCH_STEP
        chord = site.across(x0 - t.d)      # across the turn's centre
        if chord is None:
            yield x0, -0.5 * (t.y_min + t.y_max), None
            continue
        y0 = 0.5 * (chord[0] + chord[1]) - 0.5 * (t.y_min + t.y_max)
        yield x0, y0, chord[1] - chord[0]


def _exact(guideline: Guideline, aircraft: Aircraft, pavement: object, margin: float, guide: str):
    sw = Sweep(guideline, aircraft, guide, 1.0, margin)
    return check_route(sw.motion, aircraft, pavement, (), margin, None, step=1.0)


def _gear_fits(res: object) -> bool:
    return not any(v.kind == "pavement" and v.severity == "violation" for v in res.violations)


def _side_trials(site: _Site, t: _Template, aircraft: Aircraft, margin: float, guide: str,
                 side: str) -> tuple[_Trial | None, _Trial]:
    """(the first trial that fits, or None; the nearest-the-end trial)."""
    d = aircraft.datum_length(guide)
    first = None
    exact = 0
    for x0, y0, width in _placements(site, t, margin, d):
        screened = width is not None and site.inside(t, x0, y0)
        if first is not None and not screened:
            continue
        g = turn_path(site.xy, site.heading, t.rho, d, side, x0, y0, d, LEAD_OUT * d)
        if first is None:
            first = _Trial(x0, y0, width, g)
        if not screened:
            continue
        res = _exact(g, aircraft, site.index, margin, guide)
        exact += 1
        if _gear_fits(res):
            return _Trial(x0, y0, width, g, res), first
        if exact >= EXACT_TRIALS:
            break
    return None, first


def uturn(xy: Sequence[float], heading: float, pavement: shapely.Geometry | PavementIndex, aircraft: Aircraft,
          margin: float, design_steering_deg: float = 45.0, guide: str = "cockpit",
          where: str = "runway end") -> UTurn:
    """A 180-degree turn at an end: one that fits, or the tightest and the width it needs.

    Parameters
    ----------
    xy : (float, float)
        The end point: a runway centre line end or a taxiway dead end (local metres).
    heading : float
        The direction the aircraft arrives in (radians, counter-clockwise from +x).
    pavement : shapely geometry or PavementIndex
        The pavement (local metres).
    aircraft : Aircraft
    margin : float
        The wheel-to-edge clearance M (m), e.g.
        :func:`dxfturn.rules.standards.turnpad.turn_pad_clearance`.
    design_steering_deg : float
        The design nose-wheel steering angle (Annex 14 3.3 recommends at most 45).
    guide : {"cockpit", "nose"}
        The aircraft point the path is for.
    where : str
        The caller's word for the place, carried into the result.

    Returns
    -------
    UTurn
        See the module docstring for how the turn is built and placed.
    """
    geom = getattr(pavement, "geometry", pavement)
    d = aircraft.datum_length(guide)
    rho, radius = turn_radii(aircraft, design_steering_deg, guide)
    templates = {side: _template(aircraft, rho, side, guide) for side in SIDES}
    # the box clipped holds every trial's tracks with ROOM to spare on every side
    t = templates["left"]
    reach = (max(t.x_max, 0.0) + margin + SEARCH_BACK * (d + radius) + (LEAD_OUT + 2.0) * d
             + (t.y_max - t.y_min) + ROOM)
    site = _Site(geom, xy, heading, float(margin), reach)
    best, nearest = None, {}
    for side in SIDES:
        fit, nearest[side] = _side_trials(site, templates[side], aircraft, margin, guide, side)
        if fit is not None and (best is None or fit.x0 > best[0].x0 + 1e-9):
            best = (fit, side)
    if best is not None:
        trial, side = best
        return _result(trial, side, True, templates[side], site, margin, design_steering_deg, where, aircraft, guide)
    # none fits: the nearest-the-end placement of the side with the wider chord, left on a tie
    side = max(SIDES, key=lambda s: (nearest[s].width or 0.0, s == "left"))
    return _result(nearest[side], side, False, templates[side], site, margin, design_steering_deg, where,
                   aircraft, guide)


def _result(trial: _Trial, side: str, fits: bool, t: _Template, site: _Site, margin: float, design: float,
            where: str, aircraft: Aircraft, guide: str) -> UTurn:
    res = trial.checked if trial.checked is not None else _exact(trial.guideline, aircraft, site.index, margin, guide)
    steer = float(res.max_steering.get("value", float("nan")))
    overall = res.min_gear_edge_margin.get("overall", {})
    needed = t.y_max - t.y_min + 2.0 * margin
    notes = [
        f"steady 180-degree turn at the design nose-wheel angle {design:g} deg: main gear radius "
        f"{t.rho:.2f} m, the {guide} on an arc of radius {t.radius:.2f} m (the tightest turn at that angle); "
        "entered aligned from a straight approach",
        f"the {guide} leaves the approach {-trial.x0:.1f} m before the end point, the approach "
        f"{trial.y0:+.2f} m left of the centre line (the shift onto it is not part of the path)",
    ]
    if fits:
        notes.append(f"every wheel keeps {overall.get('value', float('nan')):.2f} m from the pavement edge "
                     f"(required {margin:g} m), exact check")
    else:
        have = "no pavement across the approach there" if trial.width is None else \
            f"{trial.width:.1f} m available across the approach"
        notes.append(f"no such turn keeps {margin:g} m at every wheel here: it needs {needed:.1f} m "
                     f"across the approach (tyre tracks {t.y_max - t.y_min:.1f} m plus {margin:g} m each side), "
                     f"{have}; searched {SEARCH_BACK:g} x (d + R) back from the end, both sides")
        if trial.width is not None and trial.width >= needed:
            notes.append("the chord across the turn's centre is wide enough, but the pavement is narrower or "
                         "bends elsewhere along the turn (its edges are not straight and parallel there)")
    if not passes(design, steer):
        fits = False
        notes.append(f"the largest nose-wheel angle {steer:.1f} deg exceeds the design {design:g} deg")
    return UTurn(where, (float(site.xy[0]), float(site.xy[1])), site.heading, side, trial.guideline, fits, steer,
                 float(design), float(margin), trial.width, None if fits else needed, tuple(notes),
                 t.radius, -trial.x0, overall.get("value"))
