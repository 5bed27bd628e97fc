"""Route design: every method's fillets proved together on the whole route.

:func:`design_route` proves each method's fillets of all the curves together
(:func:`prove_route`: every direction, every gear point the route check judges, the
route check's own test), adds envelope patches where the set falls short on a curve's
stretch (:func:`route_patches`; part of the exact set, a correction for a handbook
method) and marks a curve's proposal not verified while the route falls short there.
:func:`disjoint_pave` makes a method's drawn pieces disjoint.

Metres, local coordinates; core: no DXF, no click.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import shapely

from dxfturn import checks
from dxfturn.fillets import proof
from dxfturn.fillets.curve import envelope_fill, matching_curve
from dxfturn.fillets.proof import DESIGN_SAFETY, MarginResult, Run, Tracks
from dxfturn.fillets.proposal import paving, polygons
from dxfturn.rules.criteria import raise_target

if TYPE_CHECKING:
    from collections.abc import Sequence
    from shapely.geometry import Polygon
    from dxfturn.fillets.proposal import CurveFillets, FilletProposal
    from dxfturn.model import Violation
    from dxfturn.motion.sweep import Sweep
    from dxfturn.rules.aircraft import Aircraft

#: Route-level patches cover a shortfall's stretch and this much either side (metres).
PATCH_PAD = 5.0


@dataclass
class RouteProof:
    """One method's fillets proved together over the whole route, every direction.

    Attributes
    ----------
    method : str
    verified : bool
        No gear point the route check judges comes closer than M (less the tolerance)
        to the edge of the existing pavement united with every fill of the method
        (and, for the exact method, its patches), anywhere on the route, in any
        direction analysed: the route check of the paved drawing passes.
    min_margin : float or None
        Smallest margin over the route (any gear point), metres.
    at : MarginResult or None
        Where.
    shortfalls : list of (Violation, curve index or None)
        Every stretch that falls short, with the curve whose fillet serves it (None:
        on no curve's stretch, e.g. a straight narrower than T + 2M or the start pose).
    patches : list of (Polygon, curve index)
        Exact method: the envelope patches that are part of its set. Handbook methods:
        the route-level correction, proved in ``corrected``.
    corrected : RouteProof or None
        Handbook methods that fall short (or have a curve's correction): the proof of
        the corrected set, see :func:`correct_route`.
    curves : list of int
        In a ``corrected`` proof: the curves whose correction replaced the proposal.
    pave : list of Polygon
        In a ``corrected`` proof: the corrected set as drawn, every piece.
    """

    method: str
    verified: bool
    min_margin: float | None
    at: MarginResult | None
    shortfalls: list = field(default_factory=list)
    patches: list = field(default_factory=list)
    corrected: "RouteProof | None" = None
    curves: list = field(default_factory=list)
    pave: list = field(default_factory=list)

    @property
    def patch_area(self) -> float:
        return float(sum(p.area for p, _ in self.patches))


def route_runs(sweeps: Sequence[tuple[str, Sweep]], start: float = 0.0) -> list[Run]:
    """Every direction of the route from its first station (``start`` for the first
    direction: a network movement's history is checked by other movements) to its last,
    both sides."""
    return [Run(sw.motion, start if n == 0 else 0.0, sw.guideline.length, direction)
            for n, (direction, sw) in enumerate(sweeps)]


def serving_curve(sweeps: Sequence[tuple[str, Sweep]], shortfall: Violation) -> int | None:
    """Index (in the first sweep) of the curve whose fillet serves a shortfall, or None.

    The curves of the shortfall's direction whose stretch (from a datum length before
    the curve to its ``influence_end``) meets the shortfall's; among them the one that
    turns towards the shortfall's side (its inner side), else the nearest.
    """
    first = sweeps[0][1]
    sw = dict(sweeps)[shortfall.direction]
    d = sw.motion.d
    near = [c for c in sw.curves if c.radius is not None and c.station_start - d <= shortfall.station_end
            and shortfall.station_start <= c.influence_end]
    if not near:
        return None
    inner = [c for c in near if c.direction == shortfall.side] or near
    c = min(inner, key=lambda c: abs((c.station_start + c.influence_end) / 2.0 - shortfall.station))
    if sw is first:
        return c.index
    m = matching_curve(first, sw, c)
    return None if m is None else m.index


def _route_pavement(sweeps: Sequence[tuple[str, Sweep]], aircraft: Aircraft, base: shapely.Geometry,
                    fills: Sequence[Polygon]) -> shapely.Geometry:
    """The base near the route (see :func:`dxfturn.fillets.proof.window`) united with fills."""
    reach = max(abs(p[3]) for p in checks.gear_points(aircraft))
    pts = np.concatenate([sw.guideline.point(sw.stations) for _, sw in sweeps])
    local = proof.window(base, pts, proof.LOCAL_WINDOW + sweeps[0][1].motion.d + reach)
    return shapely.union_all([local, *fills]) if fills else local


def prove_route(sweeps: Sequence[tuple[str, Sweep]], aircraft: Aircraft, margin: float, base: shapely.Geometry,
                fills: Sequence[Polygon], method: str = "", start: float = 0.0) -> RouteProof:
    """Prove ``fills`` together on the whole route (see :class:`RouteProof`).

    Parameters
    ----------
    sweeps : list of (direction, Sweep)
    base : shapely geometry
        The existing pavement (or, without a drawing, the plain taxiway).
    fills : list of Polygon
        Every fill of one method (all curves, both sides).
    """
    pavement = _route_pavement(sweeps, aircraft, base, fills)
    best, short = proof.shortfalls(route_runs(sweeps, start), aircraft, pavement, margin)
    return RouteProof(method, not short, best.min_margin if best else None, best,
                      [(s, serving_curve(sweeps, s)) for s in short])


def route_patches(sweeps: Sequence[tuple[str, Sweep]], aircraft: Aircraft, margin: float, base: shapely.Geometry,
                  fills: Sequence[Polygon], rp: RouteProof, start: float = 0.0) -> list:
    """Envelope patches where ``rp`` falls short on a curve's stretch.

    Each patch is the envelope of the short tyre edge's track (its stretch and
    :data:`PATCH_PAD` either side) grown to M + a safety, less the pavement. Up to
    four rounds (:func:`dxfturn.rules.criteria.raise_target`), each patching what the
    last one left short and aiming further above M by what it missed.

    Returns
    -------
    list of (Polygon, curve index)
    """
    runs = route_runs(sweeps, start)
    pavement, patches, short = _route_pavement(sweeps, aircraft, base, fills), [], rp.shortfalls

    def patch(safety: float) -> list:
        """Patch the shortfalls served by a curve at M + ``safety``; what still falls short."""
        nonlocal pavement, short
        todo = [(s, c) for s, c in short if c is not None]
        if not todo:
            return []
        for s, c in todo:
            sw = dict(sweeps)[s.direction]
            run = Run(sw.motion, max(0.0, s.station_start - PATCH_PAD),
                      min(sw.guideline.length, s.station_end + PATCH_PAD), s.direction)
            fill = envelope_fill(Tracks([run], aircraft, points=[(s.part, s.side, s.body_x, s.body_y)]),
                                 margin + safety, pavement)
            if not fill.is_empty:
                patches.append((fill, c))
                pavement = shapely.union_all([pavement, fill])
        _, found = proof.shortfalls(runs, aircraft, pavement, margin)
        short = [(s, serving_curve(sweeps, s)) for s in found]
        return found

    def shortfall(found: list) -> float | None:
        # how far below M itself (not M less the tolerance) the worst stretch came
        return max(margin - s.worst for s in found) if found else None

    raise_target(patch, shortfall, DESIGN_SAFETY, 0.002)
    return patches


def design_route(sweeps: Sequence[tuple[str, Sweep]], curve_fillets: dict, aircraft: Aircraft, margin: float,
                 base: shapely.Geometry, start: float = 0.0, disjoint: bool = True) -> dict:
    """Prove every method's fillets together on the route, and make the exact set verify.

    Parameters
    ----------
    sweeps : list of (direction, Sweep)
    curve_fillets : dict
        Curve index -> object with ``proposals`` (list of FilletProposal) of the first
        sweep's curves. Updated in place: the exact method's patches join the proposals
        of the curves they serve, and a proposal (or its correction) is no longer
        verified while the route falls short on its curve's stretch.
    base : shapely geometry
        Existing pavement, or the plain taxiway without a drawing.
    start : float
        First station of the first sweep proved (see :func:`route_runs`).
    disjoint : bool
        Make each method's drawn pieces disjoint (:func:`disjoint_pave`) here; a
        caller proving several routes with shared proposals does it once at the end.

    Returns
    -------
    dict
        Method -> RouteProof.
    """
    methods = list(dict.fromkeys(p.method for cf in curve_fillets.values() for p in cf.proposals))
    out = {}
    for m in methods:
        fills = [g for cf in curve_fillets.values() for p in cf.proposals if p.method == m for g in p.proved]
        rp = prove_route(sweeps, aircraft, margin, base, fills, m, start)
        if m == "exact":
            patches = [] if rp.verified else route_patches(sweeps, aircraft, margin, base, fills, rp, start)
            if patches:
                rp = prove_route(sweeps, aircraft, margin, base, fills + [g for g, _ in patches], m, start)
                rp.patches = patches
                _join_patches(curve_fillets, patches, base)
        else:
            correct_route(sweeps, curve_fillets, aircraft, margin, base, rp, start)
        if disjoint:
            disjoint_pave([p for cf in curve_fillets.values() for p in cf.proposals if p.method == m])
        _not_verified_where_short(curve_fillets, rp, margin)
        out[m] = rp
    return out


def _join_patches(curve_fillets: dict, patches: Sequence[tuple[Polygon, int]], base: shapely.Geometry) -> None:
    """The exact method's patches are part of its set: they join their curve's proposal."""
    for poly, c in patches:
        p = _exact_inner(curve_fillets.get(c))
        if p is None:
            continue
        p.patches.append(poly)
        if p.existing_given:
            near = proof.window(base, np.asarray(poly.envelope.exterior.coords), 1.0)
            p.pave += paving(poly, near)
        p.notes.append(f"route-level patch of {poly.area:.1f} m2 (tyre-edge envelope + M) where "
                       "this curve's deviation meets another curve's or the route's")


def _not_verified_where_short(curve_fillets: dict, rp: RouteProof, margin: float) -> None:
    """A curve's proposal is not verified while the route falls short on its stretch;
    nor is a curve's correction while the corrected set falls short there."""
    for proved, what in ((rp, "fillets"), (rp.corrected, "fillets, corrected,")):
        for s, c in proved.shortfalls if proved is not None else ():
            for p in getattr(curve_fillets.get(c), "proposals", ()):
                if p.method != rp.method:
                    continue
                claim = p if proved is rp else p.correction
                if claim is not None and claim.verified:
                    claim.verified = False
                    p.notes.append(f"{'' if proved is rp else 'correction '}not verified at route level: margin "
                                   f"{s.worst:.3f} m < M {margin:g} m ({s.part} {s.side}, stations "
                                   f"{s.station_start:.1f}-{s.station_end:.1f}, {s.direction}) with all "
                                   f"{rp.method} {what} of the route paved")


def corrected_fills(curve_fillets: dict, method: str) -> tuple[list, list]:
    """A handbook method's fills with each verified per-curve correction in its
    proposal's place, and the indices of the curves corrected."""
    fills, corrected = [], []
    for c, cf in curve_fillets.items():
        for p in cf.proposals:
            if p.method != method:
                continue
            if p.correction is not None and p.correction.verified:
                fills += polygons(p.correction.fill)
                corrected.append(c)
            else:
                fills += p.proved
    return fills, corrected


def correct_route(sweeps: Sequence[tuple[str, Sweep]], curve_fillets: dict, aircraft: Aircraft, margin: float,
                  base: shapely.Geometry, rp: RouteProof, start: float = 0.0) -> None:
    """A handbook method's route correction, set on ``rp`` (``corrected``, ``patches``).

    The corrected set is the method's fills with every verified curve correction in
    its proposal's place (:func:`corrected_fills`), and envelope patches
    (:func:`route_patches`) where it still falls short on a curve's stretch; it is
    proved on the whole route like the fills themselves. Its ``pave`` is the set as
    drawn, one layer of its own: every piece of it, disjoint, clear of the existing
    outlines as a proposal's pieces are. None when there is nothing to correct.
    """
    fills, curves = corrected_fills(curve_fillets, rp.method)
    if not curves and rp.verified:
        return
    after = prove_route(sweeps, aircraft, margin, base, fills, rp.method, start) if curves else rp
    patches = [] if after.verified else route_patches(sweeps, aircraft, margin, base, fills, after, start)
    if not curves and not patches:
        return
    if patches:
        after = prove_route(sweeps, aircraft, margin, base, fills + [g for g, _ in patches], rp.method, start)
    after.patches, after.curves = patches, curves
    whole = shapely.union_all(fills + [g for g, _ in patches])
    given = any(p.existing_given for cf in curve_fillets.values() for p in cf.proposals if p.method == rp.method)
    if given and not whole.is_empty:
        after.pave = paving(whole, proof.window(base, np.asarray(whole.envelope.exterior.coords), 1.0))
    else:
        after.pave = polygons(whole)
    rp.patches, rp.corrected = patches, after


def disjoint_pave(props: Sequence[FilletProposal]) -> None:
    """Make the pieces drawn for one method's proposals disjoint and un-nested.

    A piece drawn over or inside another on the same layer would be nested in it, and
    nesting makes holes: the pieces become the connected parts of their union, each
    given to the proposal that brought most of it. What remains as holes in a part is
    unpaved in every proposal.
    """
    own = [(p, shapely.union_all(p.pave)) for p in props if p.pave]
    if not own:
        return
    parts = polygons(shapely.union_all([u for _, u in own]))
    for p, _ in own:
        p.pave = []
    for g in parts:
        owner = max(own, key=lambda pu: g.intersection(pu[1]).area)[0]
        owner.pave.append(g)


def _exact_inner(cf: CurveFillets | None) -> FilletProposal | None:
    for p in getattr(cf, "proposals", ()):
        if p.method == "exact" and p.side == "inner":
            return p
    return None
