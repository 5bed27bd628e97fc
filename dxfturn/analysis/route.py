"""One route analysed: swept in each direction, checked, its fillets proposed and proved.

Contract: :func:`analyse_route` takes a route (local metres), the run's
:class:`~dxfturn.analysis.settings.Settings`, the pavement and the obstacles, and
returns a :class:`RouteResult`; it draws nothing.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from dxfturn.analysis.settings import Settings
from dxfturn.analysis.widths import taxiway_band, taxiway_width_for
from dxfturn.checks.route import CheckResult, check_route
from dxfturn.errors import DxfturnError
from dxfturn.fillets import fillet
from dxfturn.motion.roles import NO_FILLETS, PUSH_BACK
from dxfturn.motion.sweep import Sweep
from dxfturn.parallel import available_jobs, map_jobs
from dxfturn.rules.aircraft.tow import tow_for

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence
    import shapely
    from dxfturn.geom.guideline import Guideline
    from dxfturn.geom.pavement import PavementIndex
    from dxfturn.model import Obstacle
    from dxfturn.model import Route, Violation


@dataclass
class DirectionResult:
    """One route swept in one direction, and what the checks found."""

    direction: str
    sweep: Sweep
    checks: CheckResult
    notes: list = field(default_factory=list)
    fillets: dict = field(default_factory=dict)     # curve index -> CurveFillets
    fillet_refs: dict = field(default_factory=dict)  # curve index -> route designing its fillets
    stretches: tuple = ()   # ContextStretch: each checked stretch's context and clearance

    @property
    def max_nose_steering(self) -> tuple[float, float]:
        """(station, degrees) of the largest nose-wheel steering angle."""
        ms = self.checks.max_steering
        return ms["station"], ms["value"]

    @property
    def steering_exceeded(self) -> list[tuple[float, float]]:
        """[(start, end)] where the aircraft's steering limit is exceeded."""
        return [(v.station_start, v.station_end) for v in self.checks.violations
                if v.kind == "steering" and v.severity == "violation"]

    @property
    def violations(self) -> list[Violation]:
        return [v for v in self.checks.violations if v.severity == "violation"]


@dataclass
class RouteResult:
    """One route: its directions, and each fillet method proved over all of them.

    ``proofs`` maps a method to its :class:`dxfturn.fillets.route.RouteProof`.
    """

    route: object
    directions: list
    proofs: dict = field(default_factory=dict)
    settings: object = None    # the run's settings with this route's context and clearance
    #: the code of the aircraft whose analysis this is when it was not computed for this
    #: one: the same analysis data (dxfturn.rules.aircraft.twins); None: computed
    bounded_by: str | None = None


def guideline_for(route: Route, settings: Settings, direction: str) -> tuple[Guideline, Guideline]:
    """The centerline travelled in ``direction`` and the guideline the datum follows."""
    centerline = route.guideline if direction == "FWD" else route.guideline.reversed()
    return centerline, centerline.offset(settings.guide_offset)


def analyse_route(route: Route, settings: Settings, pavement: PavementIndex | shapely.Geometry | None = None,
                  obstacles: Sequence[Obstacle] = (),
                  progress: Callable[[str], None] | None = None) -> RouteResult:
    """Sweep ``route`` in every requested direction, check it, propose and prove fillets.

    Parameters
    ----------
    pavement : dxfturn.geom.PavementIndex or shapely geometry, optional
        Existing pavement (local metres); None skips the gear-margin check.
    obstacles : sequence of Obstacle
    progress : callable, optional
        Called with a short text as each curve's fillets are worked on.

    Notes
    -----
    Fillets are designed once per curve, on the first direction swept, and proved on
    every direction's own motion: per curve, and then every method's fillets together
    over the whole route (:func:`dxfturn.fillets.route.design_route`).
    """
    out = []
    ac = settings.aircraft
    settings = settings.for_route(route)
    towed = route.role == PUSH_BACK
    tow = tow_for(ac) if towed else None
    for direction in settings.directions:
        centerline, guideline = guideline_for(route, settings, direction)
        if towed:
            # pushed back: the main gear follows the path itself (no guide offset), the tug
            # ahead of the nose is swept and checked too, and the steering limit is the tow limit
            centerline = guideline = route.guideline
        sw = Sweep(guideline, ac, settings.guide, settings.step, settings.margin,
                   settings.clearance, centerline=centerline, tug=None if tow is None else tow.outline())
        # a network movement's history before its first own edge only sets the state
        start = route.check_from if direction == "FWD" else 0.0
        # each stretch is checked with the clearance of its own context (Settings.stretches)
        stretches = settings.stretches(route, direction)
        res = check_route(sw.motion, ac if tow is None else tow.towed(ac), pavement, obstacles, settings.margin,
                          settings.clearance, station_range=(start, sw.guideline.length) if start > 0 else None,
                          step=settings.step, clearance_stretches=[(p.start, p.end, p.clearance) for p in stretches],
                          tug=None if tow is None else tow.outline(), vertical=settings.vertical)
        notes = _direction_notes(route, sw, res, towed)
        out.append(DirectionResult(direction, sw, res, notes, stretches=stretches))
    result = RouteResult(route, out, settings=settings)
    if towed:
        out[0].notes.append(f"pushed back by a {tow.kind} tug: the main gear follows the push-back path exactly, "
                            f"nose-wheel angle atan(w kappa) against the tow steering limit "
                            f"{tow.steering_limit_deg:g} deg ({tow.steering_limit_source}); tug "
                            f"{tow.tug_length:g} x {tow.tug_width:g} m"
                            + (f" on a {tow.towbar_length:g} m towbar" if tow.towbar_length else "")
                            + f" ({tow.tug_source}); no fillets are designed for a push-back (the handbook "
                            "methods are for an aircraft steered by its nose gear)")
    if settings.fillets and route.role not in NO_FILLETS:
        geom = getattr(pavement, "geometry", pavement)
        sweeps = [(dr.direction, dr.sweep) for dr in out]
        out[0].fillets = curve_fillets(sweeps, settings, geom, progress)
        if out[0].fillets:
            if progress:
                progress("proving each method's fillets over the whole route")
            base = geom if geom is not None else taxiway_band(out[0].sweep, settings)
            result.proofs = fillet.design_route(sweeps, out[0].fillets, ac, settings.margin, base)
    return result



def analyse_routes(routes: Sequence[Route], settings: Settings,
                   pavement: PavementIndex | shapely.Geometry | None = None, obstacles: Sequence[Obstacle] = (),
                   jobs: int | None = 1, progress: Callable[[int, int], None] | None = None) -> list[RouteResult]:
    """:func:`analyse_route` of each of ``routes`` on up to ``jobs`` processes
    (:func:`dxfturn.parallel.map_jobs`; ``progress`` is its). The curves' figures are
    measured when first read (:class:`dxfturn.motion.sweep.CurveInfo`): on several
    processes they are measured in the workers, since read in this one they would be
    measured one after the other."""
    def one(route: Route) -> RouteResult:
        return analyse_route(route, settings, pavement, obstacles)

    work = (lambda route: measured(one(route))) if available_jobs(jobs) > 1 else one
    return map_jobs(work, routes, jobs, progress)


def measured(result: RouteResult) -> RouteResult:
    """``result`` with every curve's figures measured (:class:`dxfturn.motion.sweep.CurveInfo`)
    and its drawing stations made (:attr:`dxfturn.motion.sweep.Sweep.stations`): in a
    worker process, before it is sent to the one that presents it."""
    for dr in result.directions:
        dr.sweep.stations       # noqa: B018  (read to be made)
        for c in dr.sweep.curves:
            c.figures       # noqa: B018  (read to be measured)
    return result


def _direction_notes(route: Route, sw: Sweep, res: CheckResult, towed: bool) -> list[str]:
    """What a designer reads beside one direction's check of ``route``."""
    notes = merge_unreached(res.notes)
    dead = route.dead_ends
    ends = [v for v in res.violations if v.kind == "pavement"
            and ((dead[0] and v.station_start <= 0.0) or (dead[1] and v.station_end >= sw.guideline.length))]
    if ends:
        pose = ("starts with its main gear on the first station and stops with it on the last" if towed else
                f"starts with its datum on the first station and its main gear {sw.motion.d:.1f} m "
                "behind it, and stops with the datum on the last")
        notes.append(f"{len(ends)} pavement violation(s) touch the route's start or end: the aircraft "
                     f"{pose}; extend the pavement (or shorten the route) if those poses are not meant to "
                     "be checked")
    if sw.ignored_turns:
        notes.append(f"{sw.ignored_turns} arcs or sharp vertices in runs turning less than 2 degrees "
                     "in all are not listed as curves (they still steer the aircraft)")
    if sw.motion.numeric_error > 0:
        notes.append(f"numeric curves integrated by RK4, estimated steering-angle error "
                     f"{math.degrees(sw.motion.numeric_error):.1e} deg")
    return notes


def curve_fillets(sweeps: Sequence[tuple[str, Sweep]], settings: Settings,
                  pavement: shapely.Geometry | None = None, progress: Callable[[str], None] | None = None) -> dict:
    """Fillet proposals for every curve of the first sweep that has a radius."""
    sw = sweeps[0][1]
    two_way = settings.two_way or len(settings.directions) > 1
    out = {}
    todo = [c for c in sw.curves if c.radius is not None]
    for n, c in enumerate(todo):
        if progress:
            progress(f"fillets for curve {n + 1} of {len(todo)}")
        width, source = taxiway_width_for(sw, c, settings, pavement)
        try:
            props = fillet.propose(sweeps, c, width, settings.margin, settings.fillets, settings.m1,
                                   pavement=pavement, two_way=two_way)
            note = ""
        except DxfturnError as exc:   # a curve no construction fits must not stop the run
            props, note = [], f"no fillet proposed: {exc}"
        out[c.index] = fillet.CurveFillets(width, source, props, note)
    return out



def merge_unreached(notes: Sequence[str]) -> list[str]:
    """One note for all the parts no obstacle comes near, instead of one per part."""
    prefix = "no obstacle within "
    far = [n for n in notes if n.startswith(prefix)]
    if len(far) < 2:
        return list(notes)
    head, _, _ = far[0].rpartition(" of the ")
    parts = [n.rpartition(" of the ")[2] for n in far]
    return [n for n in notes if not n.startswith(prefix)] + [f"{head} of: {', '.join(parts)}"]

