"""All checks of one route, and the tracks that show where each violation is."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from dxfturn.motion.sampling import sample_stations

from dxfturn.checks.engine import MAX_STEP, _Kinematic
from dxfturn.checks.gear import gear_margins
from dxfturn.checks.obstacles import SEARCH_EXTRA, none_near_note, obstacle_clearances, stretches_clear
from dxfturn.checks.parts import aircraft_parts
from dxfturn.checks.steering import steering_checks
from dxfturn.checks.tug import tug_clearance

if TYPE_CHECKING:
    from collections.abc import Iterable, Mapping, Sequence
    import shapely
    from dxfturn.geom.pavement import PavementIndex
    from dxfturn.model import Obstacle
    from dxfturn.model import Violation
    from dxfturn.motion.kinematics import Motion
    from dxfturn.rules.aircraft import Aircraft



@dataclass
class CheckResult:
    """Everything :func:`check_route` measured.

    Attributes
    ----------
    min_gear_edge_margin : dict
        ``label -> {part, side, value, station, x, y, required}`` for every gear point
        (label e.g. ``"main gear wing leg left"``, ``"nose gear"``), plus
        ``"overall"`` (the smallest, with its ``label``). Empty without pavement.
    min_obstacle_clearance : dict
        ``label -> {part, side, value, station, x, y, obstacle, required}`` per part
        (``value`` None when no obstacle is within reach), plus ``"overall"``.
    max_steering : dict
        ``{value, station, x, y, limit}``: largest nose-wheel steering angle (degrees).
    violations : list of Violation
        Sorted by start station.
    notes : list of str
        What was assumed or not checked.
    overflights : list of Overflight
        Where a part passes over or under an object within its horizontal clearance,
        its heights apart by the vertical clearance or more: no violation.
    """

    min_gear_edge_margin: dict = field(default_factory=dict)
    min_obstacle_clearance: dict = field(default_factory=dict)
    max_steering: dict = field(default_factory=dict)
    violations: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    overflights: list = field(default_factory=list)



# --------------------------------------------------------------------------- the route


def check_route(motion: Motion, aircraft: Aircraft,
                pavement: shapely.Geometry | Sequence[shapely.Geometry] | PavementIndex | None = None,
                obstacles: Iterable[Obstacle | shapely.Geometry] = (),
                margin: float | Mapping[str, float] | None = None,
                clearance: float | Mapping[str, float] | None = None,
                station_range: tuple[float, float] | None = None, step: float = 1.0,
                max_step: float | None = MAX_STEP, search_extra: float = SEARCH_EXTRA,
                clearance_stretches: Sequence[tuple[float, float, float]] | None = None,
                tug: np.ndarray | None = None, vertical: float | None = None) -> CheckResult:
    """All checks of one route: gear margins, obstacle clearance, steering.

    Parameters
    ----------
    motion : Motion
        The aircraft's motion on the route's guideline.
    aircraft : Aircraft
    pavement : shapely Polygon / MultiPolygon, sequence of polygons, or PavementIndex, optional
        Local metres. None: gear margins are not checked.
    obstacles : iterable of Obstacle or shapely geometries
    margin : float or mapping, optional
        Required gear-to-edge margin M (m). None: margins measured, not judged.
    clearance : float or mapping, optional
        Required obstacle clearance C (m). None: measured, not judged.
    station_range : (float, float), optional
        Stations to check, default the whole route (start and end poses included).
    step : float
        Sampling step (m); results do not depend on it (see the module docstring).
    max_step : float or None
        Cap on the sampling step.
    search_extra : float
        See :func:`obstacle_clearances`.
    clearance_stretches : sequence of (start, end, clearance), optional
        The obstacle clearance C required on each stretch of stations (a route over
        several contexts): each stretch is checked with its own C (it replaces
        ``clearance``), and a violation carries the C of the stretch where it is.
    tug : (k, 2) array, optional
        A push-back's tug outline in its own frame (``motion`` is then a
        :class:`dxfturn.motion.towing.TowedMotion`): its clearance to the obstacles is
        checked too (:func:`dxfturn.checks.tug.tug_clearance`), under the label "tug".
    vertical : float, optional
        The required vertical clearance (m, :func:`obstacle_clearances`); None: no heights.

    Returns
    -------
    CheckResult
    """
    kin = _Kinematic(motion)        # the poses, shared by the checks (and the sampler's headings)
    stations = sample_stations(motion, step, station_range, max_step, kin.heading)
    res = CheckResult()
    if pavement is not None:
        res.min_gear_edge_margin = _taken(res, gear_margins(motion, aircraft, pavement, margin, stations=stations,
                                                            kinematic=kin))
    else:
        res.notes.append("no pavement given: gear margins not checked")
    obstacles = list(obstacles or ())
    if obstacles and clearance_stretches and len(clearance_stretches) > 1:
        res.min_obstacle_clearance = _taken(res, _stretched_clearances(
            motion, aircraft, obstacles, clearance_stretches, stations, search_extra, vertical, res.overflights, kin))
    elif obstacles:
        if clearance_stretches:
            clearance = clearance_stretches[0][2]
        res.min_obstacle_clearance = _taken(res, obstacle_clearances(
            motion, aircraft, obstacles, clearance, stations=stations, search_extra=search_extra, vertical=vertical,
            overflights=res.overflights, kinematic=kin))
    else:
        res.notes.append("no obstacles given: obstacle clearance not checked")
    if tug is not None and obstacles:
        res.min_obstacle_clearance["tug"] = _taken(res, tug_clearance(motion, tug, obstacles, station_range))
    res.max_steering = _taken(res, steering_checks(motion, aircraft, stations=stations, kinematic=kin))
    res.violations.sort(key=lambda v: (v.station_start, v.kind, v.part, v.side))
    res.overflights.sort(key=lambda o: (o.station_start, o.part, o.side))
    return res


def _taken(res: CheckResult, found: tuple[dict, list, list]) -> dict:
    """A check's (summary, violations, notes): the violations and notes added to
    ``res``, the summary returned."""
    summary, violations, notes = found
    res.violations += violations
    res.notes += notes
    return summary


def _stretched_clearances(motion: Motion, aircraft: Aircraft, obstacles: list,
                          stretches: Sequence[tuple[float, float, float]], stations: np.ndarray,
                          search_extra: float, vertical: float | None = None,
                          overflights: list | None = None, kinematic: _Kinematic | None = None) -> tuple[dict, list, list]:
    """Obstacle clearances checked stretch by stretch, each with its own required C.

    Each stretch is refined on its own samples (the run's stations inside it, and its
    two ends), so a violation's stretch and worst point are those of the stretch where
    it is. Per part the minimum kept is the one closest to (or furthest below) its own
    requirement: the value less the required C, then the value.
    """
    out, violations, notes = {}, [], []
    parts = aircraft_parts(aircraft, heights=vertical is not None)      # cut once for every stretch
    todo = []
    for a, b, c in stretches:
        inside = stations[(stations >= a) & (stations <= b)]
        st = np.concatenate([[a] if not len(inside) or inside[0] > a else [], inside,
                             [b] if not len(inside) or inside[-1] < b else []])
        if b - a > 1e-9:
            todo.append((st, c))
    # most movements pass no object at all: shown once for all their stretches
    clear = kinematic is not None and stretches_clear(kinematic, parts, obstacles, [st for st, _ in todo],
                                                      [c for _, c in todo], search_extra)
    for st, c in todo:
        minima, v, n = obstacle_clearances(motion, aircraft, obstacles, c, stations=st, search_extra=search_extra,
                                           parts=parts, vertical=vertical, overflights=overflights,
                                           kinematic=kinematic, clear=clear)
        violations += v
        notes += [x for x in n if x not in notes and not x.startswith("no obstacle within ")]
        for label, m in minima.items():
            if label == "overall":
                continue
            old = out.get(label)
            if old is None or _tighter(m, old):
                out[label] = m
    for label, m in out.items():
        if m.get("value") is None:
            notes.append(none_near_note(label, search_extra))
    found = [(k, m) for k, m in out.items() if m.get("value") is not None]
    if found:
        k, m = min(found, key=lambda km: (*_slack(km[1]), km[0]))
        out["overall"] = dict(m, label=k)
    return out, violations, notes


def _slack(m: dict) -> tuple[float, float]:
    """How far a minimum is above its requirement, then its value (for the ordering)."""
    req = m.get("required")
    return (m["value"] - (req if req is not None else 0.0), m["value"])


def _tighter(m: dict, old: dict) -> bool:
    """``m`` is a part's more critical minimum than ``old``."""
    if m.get("value") is None:
        return False
    return old.get("value") is None or _slack(m) < _slack(old)


def violation_tracks(motion: Motion, violations: Iterable[Violation], step: float = 0.5) -> list[np.ndarray]:
    """The track of each violation's offending point over its stretch, for highlighting.

    Parameters
    ----------
    motion : Motion
    violations : iterable of Violation
    step : float
        Spacing of the polyline vertices (m of station); arcs get at least one vertex
        per 2 degrees of heading change.

    Returns
    -------
    list of (n, 2) arrays
        Local metres, one per violation, in order: the track of the body point
        (``body_x``, ``body_y``): the tyre edge, the nose gear, or the point of the part
        that came closest to the obstacle.
    """
    out = []
    for v in violations:
        a, b = v.station_start, v.station_end
        if b > a:
            s = sample_stations(motion, step, (a, b), None)
        else:
            s = np.array([a, a])
        out.append(motion.body_points(s, v.body_x, v.body_y))
    return out
