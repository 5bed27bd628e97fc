"""The settings of one analysis: what to sweep and check, and how, in metres.

Contract: :meth:`Settings.resolve` builds a run's settings once, from values already in
metres and degrees (the pipeline converts the options, :meth:`dxfturn.pipeline.options.
Options.settings`), choosing every rule value there; the settings are frozen, and
:meth:`Settings.for_route` gives the variant with the wingtip clearance of a route's
context. Which context each stretch of a route is checked in is decided here too
(:meth:`Settings.stretches`, from the layer and from the geometry: stand lead-ins, the
taxilanes serving stands, runway centre lines). Nothing here reads DXF or options.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any, Sequence

import numpy as np
import shapely

from dxfturn.fillets.handbook import DEFAULT_M1
from dxfturn.rules import standards
from dxfturn.model import ContextStretch, Route, Stand
from dxfturn.rules.aircraft import Aircraft
from dxfturn.analysis.paper import DEFAULT_PLOT_SCALE, PlotScale, safe_name


#: Defaults of the step and the snapshot spacing, in metres whatever the drawing's
#: units (a default in drawing units would be 1 km in a kilometre drawing and 1 mm in a
#: millimetre one); the options take them from here.
DEFAULT_STEP, DEFAULT_SNAPSHOT_EVERY = 1.0, 50.0

#: Spacing (metres) at which a centerline is tested against the stand area: the ends of
#: a taxilane stretch serving stands are placed to within half of it.
AREA_STEP = 0.5


@dataclass(frozen=True)
class ContextSites:
    """What the contexts are read from besides the layers (see :func:`edge_contexts`).

    Attributes
    ----------
    stands : tuple of Stand
        The stand positions read (local metres).
    buildings : shapely geometry or None
        The obstacles with area (buildings), local metres.
    network : dxfturn.motion.network.Network or None
        The centerline network the movements run on; None: the routes are pieces.
    layers : tuple of str
        The stands layers read; ``counts`` the entity types found on them.
    """

    stands: tuple = ()
    buildings: Any = None
    network: Any = None
    layers: tuple = ()
    counts: dict = field(default_factory=dict)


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
    vertical, vertical_source : float or None, dict
        The vertical clearance a part keeps over or under an object (metres; None: heights
        not used, ``--no-heights``) and where it comes from.
    edge_contexts : dict
        Network edge id (or ``"route R1"`` for a route read as a piece) -> (its length,
        its stretches as ``(start, end, context, why)`` in its drawn stations), from
        :func:`edge_contexts`; empty when only the layers decide.
    stands : tuple of (Stand, str or None, float or None)
        The stands read, each with the lead-in found to it (edge or route) and how far
        that lead-in ends from its position (for the report).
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
    vertical: float | None = None
    vertical_source: dict = field(default_factory=dict)
    edge_contexts: dict = field(default_factory=dict)
    stands: tuple = ()
    warnings: tuple = ()

    @classmethod
    def resolve(cls, aircraft: Aircraft, *, routes: Sequence = (), margin: float | None = None,
                clearance: float | None = None, vertical: float | None = None, heights: bool = True,
                context: str = "taxiway", layer_contexts: dict | None = None, context_given: bool = False, directions: tuple = ("FWD",), two_way: bool = False,
                standard: str = "icao", sites: ContextSites | None = None, **choices: Any) -> "Settings":
        """The settings of a run, every value chosen once (lengths already in metres).

        Parameters
        ----------
        aircraft : Aircraft
        routes : sequence of Route
            The routes the run checks: the wingtip clearance of each one's context is
            looked up here (:attr:`clearances`).
        margin, clearance : float, optional
            ``--margin`` and ``--wingtip-clearance`` (metres); None takes the standard's.
        vertical : float, optional
            ``--vertical-clearance`` (metres); None takes dxfturn's rule
            (:func:`dxfturn.rules.standards.vertical_clearance`).
        heights : bool
            False (``--no-heights``): no vertical clearance, every object is a wall.
        directions : tuple of {"FWD", "REV"}
            The directions swept (:meth:`travelled`).
        sites : ContextSites, optional
            Stands, buildings and the network, for the contexts from the geometry
            (:func:`edge_contexts`); None: the layers alone decide.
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
        choices.update(_vertical(vertical, heights))
        context = standards.normalise_context(context)
        layer_contexts = {str(k).upper(): standards.normalise_context(v) for k, v in (layer_contexts or {}).items()}
        base = cls(aircraft, directions=directions, two_way=two_way, standard=standard, margin=margin,
                   margin_source=margin_source, context=context, layer_contexts=layer_contexts,
                   context_given=context_given, context_reason="--context" if context_given else "default",
                   warnings=tuple(warnings), **choices)
        if sites is not None and not context_given:
            table, found = edge_contexts(sites, routes, stand_depth(aircraft), layer_contexts, context)
            base = replace(base, edge_contexts=table, stands=found)
        if clearance is not None:
            source = {"value": clearance, "unit": "m", "provenance": {"rule": "--wingtip-clearance"}}
            return replace(base, clearance=clearance, clearance_source=source, clearance_given=True)
        # the contexts the routes are checked in: the default one, and each route's
        needed = {context}.union(*(base.route_contexts(r) for r in routes),
                                 *({it[2] for it in items} for _, items in base.edge_contexts.values()))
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
        """The most demanding context a route is checked in (the largest clearance), and why.

        ``--context`` applies everywhere. Otherwise each stretch of the route has its own
        context (:meth:`stretches`), and its checks use each stretch's own clearance; this
        is the route's summary for the report: the one context when all stretches agree,
        else the most demanding one ("most demanding of stand, taxiway").
        """
        if self.context_given:
            return self.context, "--context"
        parts = self.stretches(route)
        found = {p.context for p in parts}
        ctx = max(sorted(found), key=lambda c: self.clearance_in(c)[0])
        whys = list(dict.fromkeys(p.why for p in parts))
        if len(found) == 1:
            why = whys[0] if len(whys) == 1 else "; ".join(whys)
            return ctx, ("default" if why == "default" else why)
        return ctx, f"most demanding of {', '.join(sorted(found))} (see its stretches)"

    def stretches(self, route: Route, direction: str = "FWD") -> tuple[ContextStretch, ...]:
        """The route's stretches (stations as travelled in ``direction``) over the part it
        is checked on, each with its context, its wingtip clearance and why.

        ``--context`` gives one stretch. Otherwise a network movement's stretches are
        those of its edges (:attr:`edge_contexts`) in travel order, a piece's its own;
        a route the geometry does not know takes its layer's context. The history
        before a movement's first own edge is left out: it only sets the state.
        """
        g = route.guideline
        lo = route.check_from if direction == "FWD" else 0.0
        hi = g.length
        if self.context_given:
            return (ContextStretch(lo, hi, self.context, self.clearance_in(self.context)[0], "--context"),)
        raw = self._route_items(route)
        if raw is None:
            ctx, why = self._layer_context(route)
            raw = [(0.0, hi, ctx, why)]
        if direction != "FWD":
            raw = [(hi - b, hi - a, c, w) for a, b, c, w in reversed(raw)]
        # every station checked lies in one stretch: a gap (none is expected) takes the
        # route's layer context, so that no part of the route goes unchecked
        ctx, why = self._layer_context(route)
        out, at = [], lo
        for a, b, c, w in sorted(raw, key=lambda t: t[0]) + [(hi, hi, ctx, why)]:
            a, b = max(a, lo, at), min(b, hi)
            if a > at + 1e-6:
                out = _joined(out, ContextStretch(at, a, ctx, self.clearance_in(ctx)[0], why))
            if b - a > 1e-9:
                out = _joined(out, ContextStretch(a, b, c, self.clearance_in(c)[0], w))
                at = b
            at = max(at, a)
        if not out:
            out = [ContextStretch(lo, max(lo, hi), ctx, self.clearance_in(ctx)[0], why)]
        return tuple(out)

    def _route_items(self, route: Route) -> list | None:
        """The route's ``(start, end, context, why)`` as drawn, from :attr:`edge_contexts`."""
        if not self.edge_contexts:
            return None
        mv = route.movement
        if mv is None:
            entry = self.edge_contexts.get(f"route {route.id}")
            return None if entry is None else list(entry[1])
        out, at = [], 0.0
        exact = len(mv.bounds) == len(mv.states) + 1      # where each state lies on the path is known
        for k, (eid, forward) in enumerate(mv.states):
            entry = self.edge_contexts.get(eid)
            if entry is None:
                return None
            length, items = entry
            b0, scale = (mv.bounds[k], (mv.bounds[k + 1] - mv.bounds[k]) / length) if exact else (at, 1.0)
            for a, b, c, w in items:
                a, b = (a, b) if forward else (length - b, length - a)
                out.append((b0 + a * scale, b0 + b * scale, c, w))
            at += length
        out.sort(key=lambda t: t[0])
        if mv.drawn and out:
            # a drawn push-back line: the most demanding context of the edges it leaves by
            c, w = max(((c, w) for _, _, c, w in out), key=lambda cw: self.clearance_in(cw[0])[0])
            return [(0.0, route.guideline.length, c, f"drawn push-back line, {w}")]
        # a stand movement's guideline is a part of its states' path (mv.offset on)
        total = route.guideline.length if mv.full_length is None else mv.full_length
        if not exact and at > 0 and abs(at - total) > 1e-6:
            # the movement's guideline is not its edges end to end (a corner replaced by an
            # arc, a gap joined): the stretches keep their share of it
            out = [(a * total / at, b * total / at, c, w) for a, b, c, w in out]
        if mv.full_length is not None:
            length = route.guideline.length
            out = [(max(a - mv.offset, 0.0), min(b - mv.offset, length), c, w) for a, b, c, w in out
                   if b > mv.offset and a - mv.offset < length]
        return out

    def _layer_context(self, route: Route) -> tuple[str, str]:
        """The context of a route's layers alone (the most demanding of them)."""
        if not self.layer_contexts:
            return self.context, "default"
        layers = self.route_layers(route)
        found = self.route_contexts(route)
        ctx = max(sorted(found), key=lambda c: self.clearance_in(c)[0])
        why = f"layer {layers[0]}" if len(found) == 1 else f"most demanding of {', '.join(sorted(found))}"
        return ctx, why

    def for_route(self, route: Route) -> "Settings":
        """These settings with the wingtip clearance of the route's most demanding context
        (what the report's route entry states; the checks use each stretch's own)."""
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


# --------------------------------------------------------------------------- contexts from the geometry
#
# The rules (docs/guide.md, "Contexts from the geometry"), with D the stand's depth, taken
# as the aircraft's overall length (a stand holds the aircraft parked on it):
# - a runway centre line (a layer the template gives the runway context) is runway
#   along its whole length, whatever else is near it;
# - a stand lead-in is a network edge that ends at a dead end which is within D of a
#   stand position (the nearest one names it) or, without a stand there, within D of a
#   building (a nose-in stand at the terminal); an edge on a layer of the stand context
#   that ends at a dead end is one too. Its whole length, from the node where it
#   branches off to its dead end, is checked in the stand context (Annex 14 3.13.6);
#   "the stand itself" is its last D before the dead end, where the aircraft stands on
#   its position (stand context too, named as such). A route read as a piece has no
#   branch node: only the stand itself is known there;
# - a taxilane serving stands is the part of a centerline from which lead-ins branch
#   (an edge of the same centerline meets a lead-in at its branch node) lying in the
#   stand area, the points within D of a lead-in: it takes the stand-taxilane context
#   unless its layer's context is named in the template (a designer's apron taxiway
#   stays one);
# - everything else takes its layer's context (the template's, else the default).


def _joined(out: list, p: ContextStretch) -> list:
    """``out`` with the stretch ``p`` appended, merged into the last one when they continue
    each other in the same context for the same reason."""
    if out and out[-1].context == p.context and out[-1].why == p.why and abs(out[-1].end - p.start) < 1e-6:
        return out[:-1] + [replace(out[-1], end=p.end)]
    return out + [p]


def stand_depth(aircraft: Aircraft) -> float:
    """The stand's depth D: the aircraft's overall length (its wingspan when the
    aircraft file gives no length)."""
    return float(aircraft.length or aircraft.wingspan or 0.0)


@dataclass(frozen=True)
class _Edge:
    key: str
    centerline: str
    layer: str
    guideline: Any
    ends: tuple       # ((xy, dead end?, node), (xy, dead end?, node)) at its start and its end
    whole: bool       # a network edge (its branch node known), not a piece


def _site_edges(sites: ContextSites, routes: Sequence[Route]) -> list[_Edge]:
    """The network's edges, or the routes as pieces (each end free unless closed)."""
    net = sites.network
    if net is not None:
        def end(n: int) -> tuple:
            node = net.nodes[n]
            return np.asarray(node.xy, float), node.kind == "dead end", n
        return [_Edge(e.id, e.route, e.layer, e.guideline, (end(e.start), end(e.end)), True)
                for e in net.edges.values()]
    out = []
    for r in routes:
        if r.movement is not None:
            continue
        g = r.guideline
        ends = tuple((g.point(np.array([s]))[0], not r.closed, f"{r.id}:{k}") for k, s in ((0, 0.0), (1, g.length)))
        out.append(_Edge(f"route {r.id}", r.id, r.layer, g, ends, False))
    return out


def stand_at(xy: np.ndarray, stands: Sequence[Stand], buildings: Any, depth: float) -> tuple | None:
    """(rank, why, stand or None, distance) of the stand a dead end at ``xy`` belongs to:
    the nearest stand position within ``depth``, else a building within ``depth``."""
    if stands:
        pos = np.array([[st.x, st.y] for st in stands])
        d = np.hypot(*(pos - xy).T)
        i = int(np.argmin(d))
        if d[i] <= depth:
            st = stands[i]
            return d[i], f"stand {st.name}", st, float(d[i])
    if buildings is not None and not buildings.is_empty:
        d = float(shapely.distance(buildings, shapely.Point(xy)))
        if d <= depth:
            return depth + d, "a stand at a building", None, d
    return None


def _lead_in(e: _Edge, stands: Sequence[Stand], buildings: Any, depth: float, layer_ctx: str | None) -> tuple | None:
    """(end index of the dead end, stand label, Stand or None, distance) when ``e`` is a lead-in."""
    found = []
    for k, (xy, dead, _) in enumerate(e.ends):
        if not dead:
            continue
        hit = stand_at(xy, stands, buildings, depth)
        if hit is not None:
            found.append((hit[0], k, hit[1], hit[2], hit[3]))
        elif layer_ctx == "stand":
            found.append((2.0 * depth, k, f"a stand (layer {e.layer})", None, None))
    if not found:
        return None
    _, k, label, st, dist = min(found, key=lambda t: t[0])
    return k, label, st, dist


def _lead_in_items(e: _Edge, k: int, label: str, dist: float | None, depth: float, layer: tuple) -> list:
    """The stand stretches of a lead-in whose dead end is its end ``k`` (0 start, 1 end);
    on a piece (no branch node known) the rest keeps ``layer``, its (context, why)."""
    length = e.guideline.length
    where = "" if dist is None else f" (ends {dist:.1f} m from its position)"
    if label.startswith("a stand at a building"):
        where = f" (its dead end {dist:.1f} m from the building)"
    itself = (f"{label} itself: the aircraft's length ({depth:.1f} m) before where its lead-in ends")
    cut = max(0.0, length - depth) if k == 1 else min(length, depth)
    stand_part = (cut, length) if k == 1 else (0.0, cut)
    lead_part = (0.0, cut) if k == 1 else (cut, length)
    items = [(*stand_part, "stand", itself)]
    if lead_part[1] - lead_part[0] > 1e-9:
        items.append((*lead_part, "stand", f"lead-in to {label}{where}") if e.whole else (*lead_part, *layer))
    return sorted(items)


def _inside(g: Any, area: Any) -> list[tuple[float, float]]:
    """The station intervals of a guideline inside ``area`` (to :data:`AREA_STEP`)."""
    n = max(2, int(np.ceil(g.length / AREA_STEP)) + 1)
    s = np.linspace(0.0, g.length, n)
    xy = g.point(s)
    ins = shapely.contains_xy(area, xy[:, 0], xy[:, 1]) | shapely.intersects_xy(area, xy[:, 0], xy[:, 1])
    out, start = [], None
    for i, flag in enumerate(ins):
        if flag and start is None:
            start = 0.0 if i == 0 else 0.5 * (s[i - 1] + s[i])
        if not flag and start is not None:
            out.append((start, 0.5 * (s[i - 1] + s[i])))
            start = None
    if start is not None:
        out.append((start, g.length))
    return out


def edge_contexts(sites: ContextSites, routes: Sequence[Route], depth: float, layer_contexts: dict,
                  default: str) -> tuple[dict, tuple]:
    """Each network edge's (or piece's) stretches and their contexts, from its layer and
    from the geometry (the rules above).

    Parameters
    ----------
    sites : ContextSites
    routes : sequence of Route
        The routes of the run (read as pieces when ``sites.network`` is None).
    depth : float
        The stand's depth D (metres): the aircraft's length.
    layer_contexts : dict
        Upper-case layer -> context (the template's).
    default : str
        The context of a layer the template does not name.

    Returns
    -------
    table : dict
        Edge id (``"route R1"`` for a piece) -> (length, tuple of (start, end, context,
        why)) in its drawn stations.
    stands : tuple of (Stand, str or None, float or None)
        Each stand with the edge of its lead-in and the distance of its end.
    """
    edges = _site_edges(sites, routes)
    stands = tuple(sites.stands)
    table, leads, found = {}, {}, {}
    for e in edges:
        named = layer_contexts.get(str(e.layer).upper())
        if named == "runway":
            table[e.key] = [(0.0, e.guideline.length, "runway", f"runway centre line (layer {e.layer})")]
            continue
        lead = _lead_in(e, stands, sites.buildings, depth, named)
        if lead is not None:
            k, label, st, dist = lead
            table[e.key] = _lead_in_items(e, k, label, dist, depth, (named or default, f"layer {e.layer}"))
            leads[e.key] = (e, k, label)
            if st is not None and (st.handle not in found or dist < found[st.handle][2]):
                found[st.handle] = (st, e.key, dist)
            continue
        table[e.key] = [(0.0, e.guideline.length, named or default, f"layer {e.layer}")]
    _taxilanes(edges, table, leads, layer_contexts, depth)
    listed = tuple(found.get(st.handle, (st, None, None)) for st in stands)
    return {e.key: (e.guideline.length, tuple(table[e.key])) for e in edges}, listed


def _line(g: Any) -> shapely.LineString:
    """A guideline as a shapely line (its drawing stations, 1 m apart)."""
    return shapely.LineString(g.point(g.drawing_stations(1.0)))


def _taxilanes(edges: Sequence[_Edge], table: dict, leads: dict, layer_contexts: dict, depth: float) -> None:
    """Give the stand-taxilane context to the parts of the centerlines lead-ins branch
    from that lie within ``depth`` of a lead-in (``table`` is changed in place)."""
    branch = {}   # node -> the lead-ins branching there
    for e, k, label in leads.values():
        if e.whole:
            branch.setdefault(e.ends[1 - k][2], []).append((e, label))
    if not branch:
        return
    serving = {}  # centerline -> {lead-in key: (lead-in, label)} of the lead-ins branching off it
    for e in edges:
        if e.key in leads:
            continue
        for _, _, node in e.ends:
            for lead, label in branch.get(node, ()):
                serving.setdefault(e.centerline, {})[lead.key] = (lead, label)
    areas = {}    # centerline -> (the points within depth of its own lead-ins, [(one's, label)])
    for e in edges:
        if e.centerline not in serving or e.key in leads or str(e.layer).upper() in layer_contexts:
            continue
        if e.centerline not in areas:
            near = [(_line(lead.guideline).buffer(depth), label) for lead, label in serving[e.centerline].values()]
            areas[e.centerline] = (shapely.union_all([b for b, _ in near]), near)
        area, near = areas[e.centerline]
        inside = _inside(e.guideline, area)
        if not inside:
            continue
        line = _line(e.guideline)
        names = sorted({label for b, label in near if b.intersects(line)})
        why = (f"taxilane serving {', '.join(names[:4])}{' and more' if len(names) > 4 else ''} "
               f"(lead-ins branch off it; within {depth:.1f} m of one)")
        base = table[e.key][0]
        items, at = [], 0.0
        for a, b in inside:
            if a > at + 1e-9:
                items.append((at, a, base[2], base[3]))
            items.append((a, b, "stand-taxilane", why))
            at = b
        if at < e.guideline.length - 1e-9:
            items.append((at, e.guideline.length, base[2], base[3]))
        table[e.key] = items


def _vertical(vertical: float | None, heights: bool) -> dict:
    """The ``vertical`` and ``vertical_source`` settings: the option's, the rule's, or none."""
    if not heights:
        return {"vertical": None, "vertical_source": {"value": None, "provenance": {"rule": "--no-heights"}}}
    if vertical is not None:
        return {"vertical": vertical, "vertical_source": {"value": vertical, "unit": "m",
                                                          "provenance": {"rule": "--vertical-clearance"}}}
    sv = standards.vertical_clearance()
    return {"vertical": float(sv.value), "vertical_source": sv.as_dict()}
