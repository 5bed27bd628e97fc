"""The settings of one analysis: what to sweep and check, and how, in metres.

Contract: a :class:`Settings` holds the run's choices already in metres and degrees
(the pipeline converts the options); :meth:`Settings.for_route` gives the variant with
the wingtip clearance of a route's context. Nothing here reads DXF or options.
"""
from __future__ import annotations

import copy
from dataclasses import dataclass, field

from dxfturn.rules import standards
from dxfturn.present.annotation import DEFAULT_PLOT_SCALE, PlotScale
from dxfturn.io.templates import safe_name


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
