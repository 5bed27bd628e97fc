"""The settings of one analysis: what to sweep and check, and how, in metres.

Contract: :meth:`Settings.resolve` builds a run's settings once, from values already in
metres and degrees (the pipeline converts the options, :meth:`dxfturn.pipeline.options.
Options.settings`), choosing every rule value there; the settings are frozen, and
:meth:`Settings.for_route` gives the variant with the wingtip clearance of a route's
context. Nothing here reads DXF or options.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any, Sequence

from dxfturn.fillets.handbook import DEFAULT_M1
from dxfturn.rules import standards
from dxfturn.model import Route
from dxfturn.rules.aircraft import Aircraft
from dxfturn.analysis.paper import DEFAULT_PLOT_SCALE, PlotScale, safe_name


#: Defaults of the step and the snapshot spacing, in metres whatever the drawing's
#: units (a default in drawing units would be 1 km in a kilometre drawing and 1 mm in a
#: millimetre one); the options take them from here.
DEFAULT_STEP, DEFAULT_SNAPSHOT_EVERY = 1.0, 50.0


@dataclass(frozen=True)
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
        Fillet methods to propose for every curve (:data:`dxfturn.fillets.proposal.METHODS`).
    taxiway_width : float or None
        X for the fillets; None measures it from the pavement beside each curve, or
        takes the standard's width when there is no pavement.
    two_way : bool
        The taxiways are used both ways: both directions are swept and checked, the
        fillets serve and are proved for both, and the outer side of each curve is
        checked too (also implied by two directions).
    context : str
        Where the aircraft moves (:data:`dxfturn.rules.standards.CONTEXTS`); it sets the
        wingtip clearance C unless ``clearance`` is given.
    layer_contexts : dict
        Centerline layer (upper case) -> context, from the layer template; used for the
        routes on those layers unless ``context_given``.
    context_given : bool
        ``context`` was chosen by the designer (``--context``): it applies to every
        route, whatever its layer.
    standard_reason, context_reason : str
        Why this standard and this context (for the report).
    margin_source, clearance_source : dict
        The value of M and C with its provenance (a rule of the standard, or the option).
    clearance_given : bool
        ``clearance`` was given (``--wingtip-clearance``): every context uses it.
    clearances : dict
        Context -> (clearance, source) for every context the run's routes are checked in.
    warnings : tuple of str
        What the choice of these values asks the designer to know.

    Build the settings of a run with :meth:`resolve`; they are frozen, and the variant
    of one route is :meth:`for_route` (``dataclasses.replace``).
    """

    aircraft: Aircraft
    guide: str = "cockpit"
    guide_offset: float = 0.0
    step: float = DEFAULT_STEP
    directions: tuple = ("FWD",)
    standard: str = "icao"
    margin: float | None = None
    clearance: float | None = None
    snapshot_every: float = DEFAULT_SNAPSHOT_EVERY
    fillets: tuple = ()
    taxiway_width: float | None = None
    two_way: bool = False
    m1: float = DEFAULT_M1
    envelope: bool = True
    context: str = "taxiway"
    layer_contexts: dict = field(default_factory=dict)
    context_given: bool = False
    plot_scale: float = DEFAULT_PLOT_SCALE
    detail: str = "normal"
    standard_reason: str = "given"
    context_reason: str = "default"
    margin_source: dict = field(default_factory=dict)
    clearance_source: dict = field(default_factory=dict)
    clearance_given: bool = False
    clearances: dict = field(default_factory=dict)
    warnings: tuple = ()

    @classmethod
    def resolve(cls, aircraft: Aircraft, *, routes: Sequence = (), margin: float | None = None,
                clearance: float | None = None, context: str = "taxiway", layer_contexts: dict | None = None,
                context_given: bool = False, directions: tuple = ("FWD",), two_way: bool = False,
                standard: str = "icao", **choices: Any) -> "Settings":
        """The settings of a run, every value chosen once (lengths already in metres).

        Parameters
        ----------
        aircraft : Aircraft
        routes : sequence of Route
            The routes the run checks: the wingtip clearance of each one's context is
            looked up here (:attr:`clearances`).
        margin, clearance : float, optional
            ``--margin`` and ``--wingtip-clearance`` (metres); None takes the standard's.
        directions : tuple of {"FWD", "REV"}
            The directions swept (:meth:`travelled`).
        **choices
            The other fields (guide, step, fillets, ...) as they are.
        """
        warnings = []
        if margin is None:
            sv = standards.gear_margin(aircraft, standard, on_curve=True)
            margin, margin_source = float(sv.value), sv.as_dict()
            straight = float(standards.gear_margin(aircraft, standard, on_curve=False).value)
            if straight != margin:
                warnings.append(
                    f"{sv.provenance.source} asks M {straight:g} m on straights and {margin:g} m on curves "
                    f"for this aircraft; dxfturn applies {margin:g} m along the whole route (conservative): "
                    f"give --margin to check the straights at their own value")
        else:
            margin_source = {"value": margin, "unit": "m", "provenance": {"rule": "--margin"}}
        context = standards.normalise_context(context)
        layer_contexts = {str(k).upper(): standards.normalise_context(v) for k, v in (layer_contexts or {}).items()}
        base = cls(aircraft, directions=directions, two_way=two_way, standard=standard, margin=margin,
                   margin_source=margin_source, context=context, layer_contexts=layer_contexts,
                   context_given=context_given, context_reason="--context" if context_given else "default",
                   warnings=tuple(warnings), **choices)
        if clearance is not None:
            source = {"value": clearance, "unit": "m", "provenance": {"rule": "--wingtip-clearance"}}
            return replace(base, clearance=clearance, clearance_source=source, clearance_given=True)
        # the contexts the routes are checked in: the default one, and each route's
        needed = {context}.union(*(base.route_contexts(r) for r in routes))
        table = {}
        for c in sorted(needed):
            sv = standards.wingtip_clearance(aircraft, standard, c)
            table[c] = (float(sv.value), sv.as_dict())
        return replace(base, clearance=table[context][0], clearance_source=table[context][1], clearances=table)

    @staticmethod
    def travelled(directions: tuple, two_way: bool) -> tuple:
        """The directions to sweep: those asked, and with ``two_way`` the other one too
        (fillets that serve both directions are proved on both directions' motions)."""
        if two_way and len(directions) == 1:
            return (directions[0], "REV" if directions[0] == "FWD" else "FWD")
        return tuple(directions)

    def clearance_in(self, context: str) -> tuple[float, dict]:
        """The wingtip clearance C (metres) and its source in a context."""
        if self.clearance_given:
            return self.clearance, self.clearance_source
        return self.clearances[context]

    def clearances_used(self) -> dict:
        """Context -> (clearance, source) for every context the routes are checked in."""
        return dict(self.clearances)

    def route_layers(self, route: Route) -> list:
        """The centerline layers a route is checked on: a movement's own edges (not its
        history), else the route's layer."""
        info = route.movement_info
        return (info.checked_layers() if info is not None else []) or [route.layer]

    def route_contexts(self, route: Route) -> set:
        """The contexts of the layers a route is checked on (``context`` for a layer the
        template does not name); only ``context`` with ``--context`` or no template contexts."""
        if self.context_given or not self.layer_contexts:
            return {self.context}
        found = {self.layer_contexts.get(str(layer).upper(), self.context) for layer in self.route_layers(route)
                 if layer}
        return found or {self.context}

    def context_for(self, route: Route) -> tuple[str, str]:
        """The context a route is checked in, and why.

        ``--context`` applies everywhere; otherwise each centerline layer the route is
        checked on takes its template context (default: ``context``), and a route over
        several takes the most demanding one (the largest clearance): a network movement
        from a stand taxilane onto a taxiway is checked at the taxiway's clearance.
        """
        if self.context_given or not self.layer_contexts:
            return self.context, "--context" if self.context_given else "default"
        layers = self.route_layers(route)
        found = self.route_contexts(route)
        ctx = max(sorted(found), key=lambda c: self.clearance_in(c)[0])
        why = f"layer {layers[0]}" if len(found) == 1 else f"most demanding of {', '.join(sorted(found))}"
        return ctx, why

    def for_route(self, route: Route) -> "Settings":
        """These settings with the wingtip clearance of the route's context."""
        ctx, why = self.context_for(route)
        if ctx == self.context and why in ("default", "--context"):
            return self
        clearance, source = self.clearance_in(ctx)
        return replace(self, context=ctx, clearance=clearance, clearance_source=source, context_reason=why)

    @property
    def aircraft_code(self) -> str:
        return safe_name(self.aircraft.code)

    @property
    def paper(self) -> PlotScale:
        """Text height, dash length and chord tolerance for the plot scale and detail."""
        return PlotScale(self.plot_scale, self.detail)
