"""One analysis run: routes in, sweeps, checks and fillets out, as features and data.

This is the glue between the core modules and the adapters: it knows which margin
comes from which rule, which directions to sweep and what to draw, but nothing of DXF
or of the command line. Everything here is in metres and local coordinates.
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

import numpy as np
import shapely

from dxfturn.fillets import fillet
from dxfturn.fillets import proof
from dxfturn.rules import standards
from dxfturn.analysis.paper import DEFAULT_PLOT_SCALE, PlotScale, safe_name
from dxfturn.errors import DxfturnError
from dxfturn.checks.route import CheckResult, check_route
from dxfturn.motion.sweep import Sweep


@dataclass
class Settings:
    """What to analyse and how (metres and degrees).

    Attributes
    ----------
    directions : tuple of {"FWD", "REV"}
        FWD travels each route as drawn, REV the other way.
    margin, clearance : float or None
        Overrides of the gear edge margin M and the wingtip clearance C; None takes
        them from ``standard`` for the aircraft. The standard's value on curves is
        used along the whole route (ICAO 2018 asks 1 m more on curves for some
        aircraft): one M per run keeps the check and the drawn offsets consistent.
    fillets : tuple of str
        Fillet methods to propose for every curve (:data:`dxfturn.fillet.METHODS`).
    taxiway_width : float or None
        X for the fillets; None measures it from the pavement beside each curve, or
        takes the standard's width when there is no pavement.
    two_way : bool
        The taxiways are used both ways: both directions are swept and checked, the
        fillets serve and are proved for both, and the outer side of each curve is
        checked too (also implied by two directions).
    context : str
        Where the aircraft moves (:data:`dxfturn.standards.CONTEXTS`); it sets the
        wingtip clearance C unless ``clearance`` is given.
    layer_contexts : dict
        Centerline layer (upper case) -> context, from the layer template; used for the
        routes on those layers unless ``context_given``.
    context_given : bool
        ``context`` was chosen by the designer (``--context``): it applies to every
        route, whatever its layer.
    """

    aircraft: object
    guide: str = "cockpit"
    guide_offset: float = 0.0
    step: float = 1.0
    directions: tuple = ("FWD",)
    standard: str = "icao"
    margin: float | None = None
    clearance: float | None = None
    snapshot_every: float = 50.0
    fillets: tuple = ()
    taxiway_width: float | None = None
    two_way: bool = False
    m1: float = 1.5
    envelope: bool = True
    context: str = "taxiway"
    layer_contexts: dict = field(default_factory=dict)
    context_given: bool = False
    plot_scale: float = DEFAULT_PLOT_SCALE
    detail: str = "normal"

    def __post_init__(self):
        ac = self.aircraft
        self.warnings = []
        self.context = standards.normalise_context(self.context)
        self.layer_contexts = {str(k).upper(): standards.normalise_context(v)
                               for k, v in self.layer_contexts.items()}
        self._clearances = {}
        self.context_reason = "--context" if self.context_given else "default"
        self.standard_reason = "given"
        if self.two_way and len(self.directions) == 1:
            # fillets that serve both directions are proved on both directions' motions
            self.directions = (self.directions[0], "REV" if self.directions[0] == "FWD" else "FWD")
        if self.margin is None:
            sv = standards.gear_margin(ac, self.standard, on_curve=True)
            self.margin, self.margin_source = float(sv.value), sv.as_dict()
            straight = float(standards.gear_margin(ac, self.standard, on_curve=False).value)
            if straight != self.margin:
                self.warnings.append(
                    f"{sv.provenance.source} asks M {straight:g} m on straights and {self.margin:g} m on curves "
                    f"for this aircraft; dxfturn applies {self.margin:g} m along the whole route (conservative): "
                    f"give --margin to check the straights at their own value")
        else:
            self.margin_source = {"value": self.margin, "unit": "m", "provenance": {"rule": "--margin"}}
        self.clearance_given = self.clearance is not None
        if self.clearance_given:
            self.clearance_source = {"value": self.clearance, "unit": "m", "provenance": {"rule": "--wingtip-clearance"}}
        else:
            self.clearance, self.clearance_source = self.clearance_in(self.context)

    def clearance_in(self, context: str) -> tuple[float, dict]:
        """The wingtip clearance C (metres) and its source in a context."""
        if self.clearance_given:
            return self.clearance, self.clearance_source
        if context not in self._clearances:
            sv = standards.wingtip_clearance(self.aircraft, self.standard, context)
            self._clearances[context] = (float(sv.value), sv.as_dict())
        return self._clearances[context]

    def clearances_used(self) -> dict:
        """Context -> (clearance, source) for every context looked up so far."""
        return dict(self._clearances)

    def context_for(self, route) -> tuple[str, str]:
        """The context a route is checked in, and why.

        ``--context`` applies everywhere; otherwise each centerline layer the route is
        checked on takes its template context (default: ``context``), and a route over
        several takes the most demanding one (the largest clearance): a network movement
        from a stand taxilane onto a taxiway is checked at the taxiway's clearance.
        """
        if self.context_given or not self.layer_contexts:
            return self.context, "--context" if self.context_given else "default"
        info = getattr(route, "movement_info", None) or {}
        layers = [e.get("layer") for e in info.get("edges", []) if e.get("role") != "history"] or [route.layer]
        found = {self.layer_contexts.get(str(layer).upper(), self.context) for layer in layers if layer}
        found = found or {self.context}
        ctx = max(sorted(found), key=lambda c: self.clearance_in(c)[0])
        why = f"layer {layers[0]}" if len(found) == 1 else f"most demanding of {', '.join(sorted(found))}"
        return ctx, why

    def for_route(self, route) -> "Settings":
        """These settings with the wingtip clearance of the route's context."""
        ctx, why = self.context_for(route)
        if ctx == self.context and why in ("default", "--context"):
            return self
        other = copy.copy(self)
        other.context = ctx
        other.clearance, other.clearance_source = self.clearance_in(ctx)
        other.context_reason = why
        return other

    @property
    def aircraft_code(self) -> str:
        return safe_name(self.aircraft.code)

    @property
    def paper(self) -> PlotScale:
        """Text height, dash length and chord tolerance for the plot scale and detail."""
        return PlotScale(self.plot_scale, self.detail)


@dataclass
class DirectionResult:
    """One route swept in one direction, and what the checks found."""

    direction: str
    sweep: Sweep
    checks: CheckResult
    notes: list = field(default_factory=list)
    fillets: dict = field(default_factory=dict)     # curve index -> CurveFillets
    fillet_refs: dict = field(default_factory=dict)  # curve index -> route designing its fillets

    @property
    def max_nose_steering(self):
        """(station, degrees) of the largest nose-wheel steering angle."""
        ms = self.checks.max_steering
        return ms["station"], ms["value"]

    @property
    def steering_exceeded(self):
        """[(start, end)] where the aircraft's steering limit is exceeded."""
        return [(v.station_start, v.station_end) for v in self.checks.violations
                if v.kind == "steering" and v.severity == "violation"]

    @property
    def violations(self):
        return [v for v in self.checks.violations if v.severity == "violation"]


@dataclass
class RouteResult:
    """One route: its directions, and each fillet method proved over all of them.

    ``proofs`` maps a method to its :class:`dxfturn.fillet.RouteProof`.
    """

    route: object
    directions: list
    proofs: dict = field(default_factory=dict)
    settings: object = None    # the run's settings with this route's context and clearance


def guideline_for(route, settings: Settings, direction: str):
    """The centerline travelled in ``direction`` and the guideline the datum follows."""
    centerline = route.guideline if direction == "FWD" else route.guideline.reversed()
    return centerline, centerline.offset(settings.guide_offset)


def analyse_route(route, settings: Settings, pavement=None, obstacles=(), progress=None) -> RouteResult:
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
    over the whole route (:func:`dxfturn.fillet.design_route`).
    """
    out = []
    ac = settings.aircraft
    settings = settings.for_route(route)
    for direction in settings.directions:
        centerline, guideline = guideline_for(route, settings, direction)
        sw = Sweep(guideline, ac, settings.guide, settings.step, settings.margin,
                   settings.clearance, centerline=centerline)
        # a network movement's history before its first own edge only sets the state
        start = route.check_from if direction == "FWD" else 0.0
        res = check_route(sw.motion, ac, pavement, obstacles, settings.margin, settings.clearance,
                          station_range=(start, sw.guideline.length) if start > 0 else None, step=settings.step)
        notes = merge_unreached(res.notes)
        dead = route.dead_ends
        ends = [v for v in res.violations if v.kind == "pavement"
                and ((dead[0] and v.station_start <= 0.0) or (dead[1] and v.station_end >= sw.guideline.length))]
        if ends:
            notes.append(f"{len(ends)} pavement violation(s) touch the route's start or end: the aircraft "
                         f"starts with its datum on the first station and its main gear {sw.motion.d:.1f} m "
                         "behind it, and stops with the datum on the last; extend the pavement (or shorten "
                         "the route) if those poses are not meant to be checked")
        if sw.ignored_turns:
            notes.append(f"{sw.ignored_turns} arcs or sharp vertices in runs turning less than 2 degrees "
                         "in all are not listed as curves (they still steer the aircraft)")
        if sw.motion.numeric_error > 0:
            notes.append(f"numeric curves integrated by RK4, estimated steering-angle error "
                         f"{math.degrees(sw.motion.numeric_error):.1e} deg")
        out.append(DirectionResult(direction, sw, res, notes))
    result = RouteResult(route, out, settings=settings)
    if settings.fillets:
        geom = getattr(pavement, "geometry", pavement)
        sweeps = [(dr.direction, dr.sweep) for dr in out]
        out[0].fillets = curve_fillets(sweeps, settings, geom, progress)
        if out[0].fillets:
            if progress:
                progress("proving each method's fillets over the whole route")
            base = geom if geom is not None else taxiway_band(out[0].sweep, settings)
            result.proofs = fillet.design_route(sweeps, out[0].fillets, ac, settings.margin, base)
    return result


@dataclass
class CurveGroup:
    """One curve of a network and every movement that sweeps it.

    Attributes
    ----------
    members : list of (RouteResult, CurveInfo)
        Each movement over the curve and the curve in its sweep.
    worst : (RouteResult, CurveInfo)
        The member with the largest deviation to its inner side (the fillets are
        designed on its curve and proved for all members).
    """

    members: list
    xy: np.ndarray

    @property
    def worst(self):
        return max(self.members, key=lambda m: m[1].lambda_max)


def curve_groups(results) -> list[CurveGroup]:
    """The curves of network movements, grouped by place (their middles within 2 m).

    A movement's curves in its history (before the station it is checked from) are
    left to the movements that check them.
    """
    items = []
    for res in results:
        sw = res.directions[0].sweep
        start = res.route.check_from
        for c in sw.curves:
            if c.radius is None or c.station_start < start - 1e-6:
                continue
            items.append((res, c, sw.guideline.point(np.array([(c.station_start + c.station_end) / 2.0]))[0]))
    groups = []
    for res, c, xy in items:
        for g in groups:
            if np.hypot(*(g.xy - xy)) < 2.0 and all(m[0] is not res for m in g.members):
                g.members.append((res, c))
                break
        else:
            groups.append(CurveGroup([(res, c)], xy))
    return groups


def analyse_network(routes, settings: Settings, pavement=None, obstacles=(), progress=None, jobs=1) -> tuple:
    """Network movements: each swept and checked, then the fillets designed once per
    curve against every movement over it, and each movement's fillets proved together.

    ``jobs`` processes sweep and check the movements and design the curves' fillets
    (:func:`dxfturn.parallel.map_jobs`); the proofs, which settle the proposals shared
    between movements, run in order.

    Returns
    -------
    (list of RouteResult, list of CurveGroup)
    """
    from dxfturn.parallel import map_jobs

    say = progress or (lambda text: None)
    plain = copy.copy(settings)
    plain.fillets = ()
    results = map_jobs(lambda route: analyse_route(route, plain, pavement, obstacles), routes, jobs,
                       lambda n, total: say(f"movements swept and checked: {n} of {total}"))
    groups = curve_groups(results)
    if not settings.fillets:
        return results, groups
    geom = getattr(pavement, "geometry", pavement)
    ac = settings.aircraft

    def design(g):
        res, c = g.worst
        sweeps = [("FWD", res.directions[0].sweep)] + [("FWD", r.directions[0].sweep) for r, _ in g.members
                                                       if r is not res]
        width, source = taxiway_width_for(res.directions[0].sweep, c, settings, geom)
        both = len({m[1].direction for m in g.members}) > 1 or settings.two_way
        try:
            return width, source, fillet.propose(sweeps, c, width, settings.margin, settings.fillets, settings.m1,
                                                 pavement=geom, two_way=both), ""
        except DxfturnError as exc:
            return width, source, [], f"no fillet proposed: {exc}"

    designs = map_jobs(design, groups, jobs,
                       lambda n, total: say(f"fillets for curve {n} of {total} (every movement over it)"))
    views = {id(r): {} for r in results}
    for g, (width, source, props, note) in zip(groups, designs):
        res, c = g.worst
        ids = ", ".join(r.route.id for r, _ in g.members)
        cf = fillet.CurveFillets(width, source, props, note or f"designed once for every movement over this "
                                                              f"curve ({ids}), on the worst ({res.route.id})")
        res.directions[0].fillets[c.index] = cf
        for r, cm in g.members:
            views[id(r)][cm.index] = cf
            if r is not res:
                r.directions[0].fillet_refs[cm.index] = res.route.id
    for n, r in enumerate(results):
        if views[id(r)]:
            say(f"movement {r.route.id} ({n + 1} of {len(results)}): proving its fillets together")
            base = geom if geom is not None else taxiway_band(r.directions[0].sweep, settings)
            r.proofs = fillet.design_route([("FWD", r.directions[0].sweep)], views[id(r)], ac, settings.margin,
                                           base, start=r.route.check_from, disjoint=False)
    for m in settings.fillets:
        fillet.disjoint_pave([p for g in groups for cf in [g.worst[0].directions[0].fillets.get(g.worst[1].index)]
                              if cf for p in cf.proposals if p.method == m])
    return results, groups


def taxiway_band(sw: Sweep, settings: Settings):
    """The plain taxiway along a route when the drawing has no pavement: width X (the
    standard's, or ``--taxiway-width``), its straight ends run on by d + X."""
    width = settings.taxiway_width or float(standards.taxiway_width(settings.aircraft, settings.standard).value)
    g = sw.centerline
    run_on = sw.motion.d + width
    pts = g.point(g.drawing_stations(0.5))
    h0, h1 = g.heading(np.array([0.0, g.length]))
    pts = np.vstack([pts[0] - run_on * np.array([math.cos(h0), math.sin(h0)]), pts,
                     pts[-1] + run_on * np.array([math.cos(h1), math.sin(h1)])])
    return shapely.LineString(pts).buffer(width / 2.0, cap_style="flat", quad_segs=32)


def curve_fillets(sweeps, settings: Settings, pavement=None, progress=None) -> dict:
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


#: Widths measured wider than this are an apron or a runway beside the curve, not the
#: taxiway: the standard's width is used instead.
MAX_MEASURED_WIDTH = 60.0


def taxiway_width_for(sw: Sweep, curve, settings: Settings, pavement) -> tuple[float, str]:
    """Taxiway width X for a curve's fillets, and where it came from.

    ``--taxiway-width`` first; else the narrowest paved width across the centerline at
    10, 20 and 30 m before the curve and after it (on its straights); else the
    standard's width for the aircraft.
    """
    if settings.taxiway_width is not None:
        return settings.taxiway_width, "--taxiway-width"
    if pavement is not None:
        g = sw.centerline
        st = [curve.station_start - k for k in (10.0, 20.0, 30.0)] + [curve.station_end + k for k in (10.0, 20.0, 30.0)]
        st = np.array([x for x in st if 0.0 <= x <= g.length])
        widths = []
        if len(st):
            pts, phi = g.point(st), g.heading(st)
            near = proof.window(pavement, pts, 201.0)
            for p, h in zip(pts, phi):
                n = np.array([-math.sin(h), math.cos(h)])
                cut = shapely.LineString([p - 200.0 * n, p + 200.0 * n]).intersection(near)
                here = shapely.Point(p)
                for piece in getattr(cut, "geoms", [cut]):
                    if piece.length > 0 and piece.distance(here) < 1e-6:
                        widths.append(piece.length)
        if widths and min(widths) <= MAX_MEASURED_WIDTH:
            return round(min(widths), 3), "measured from the drawing's pavement beside the curve"
    sv = standards.taxiway_width(settings.aircraft, settings.standard)
    return float(sv.value), f"{sv.provenance.source}: {sv.provenance.row}"


def merge_unreached(notes):
    """One note for all the parts no obstacle comes near, instead of one per part."""
    prefix = "no obstacle within "
    far = [n for n in notes if n.startswith(prefix)]
    if len(far) < 2:
        return list(notes)
    head, _, _ = far[0].rpartition(" of the ")
    parts = [n.rpartition(" of the ")[2] for n in far]
    return [n for n in notes if not n.startswith(prefix)] + [f"{head} of: {', '.join(parts)}"]
