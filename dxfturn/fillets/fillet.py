"""Fillet proposals for the curves of a route, designed and proved on the run's motions.

Methods (per ``../shared/reference/kinematics.md``; the formulae are in
:mod:`dxfturn.handbook`, the edge geometry in :mod:`dxfturn.turnframe`):

``icao``
    ICAO Doc 9157 Part 2 arc-and-tangent fillet: an arc of radius ``r`` concentric with
    the centerline arc and tangents to points Q1, Q2 on the inner straight edges at the
    tangent distance ``l`` beyond the curve ends.
``icao-composite``
    The same with an intermediate point found with a reduced margin ``M1``, which the
    edge passes ``M - M1`` beyond the straight edge.
``faa``
    The old FAA analytic method (AC 150/5300-13, 1989): fillet radius ``F`` concentric
    with the centerline arc and straight tapers meeting the straight edge at the
    lead-in length ``L`` beyond the PT and the PC.
``exact``
    The least constructible pavement: per curve the largest concentric arc and the
    shortest tangents that keep every inner tyre edge (every leg, every direction)
    at least M from the edge, and, where curves interact (reverse curves, S-bends, a
    swing-out that carries on into the next curve), *patches* of the tyre-edge envelope
    + M designed on the whole route, so that the set always verifies.

Proof
-----
Every proposal is proved on the motions the run swept (:mod:`dxfturn.proof`): the
curve's own stretch, from its start until its deviation has decayed
(:attr:`dxfturn.sweep.CurveInfo.influence_end`), on its inner side, in every
direction analysed. Then :func:`prove_route` proves each method's fillets *together*:
the whole route, every direction, every gear point the route check judges, against
the existing pavement united with all that method's fillets, with the route check's
own test. ``verified`` means: pave these fillets (the polygons drawn on the method's
layer), re-run dxfturn with the same options, and it reports no pavement violation.
A curve's proposal is not verified while the route-level proof falls short on its
stretch. Where a handbook method falls short (it is an approximation) the smallest
verifying correction is offered, per curve (longer tangents or a smaller arc) and per
route (envelope patches).

Definitions used in every report
--------------------------------
*Reference taxiway* (the "same turn with no fillet"): the union of the two straight
strips of width X centred on the entry and exit straights and the annular strip of width
X centred on the centerline arc (inner edge radius ``R - X/2``, outer ``R + X/2``).
*Fill*: the pavement a proposal adds, as drawn and proved. *Added area*: the part of the
fill outside the reference taxiway. *Missing area*: the part of the fill the drawing
does not pave yet (``None`` without a drawing).

Metres, local coordinates and radians; core: no DXF, no click.
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field, replace

import numpy as np
import shapely
from shapely.geometry import Polygon

from dxfturn import checks
from dxfturn.fillets import handbook
from dxfturn.fillets import proof
from dxfturn.errors import DxfturnError
from dxfturn.geom.guideline import turn
from dxfturn.geom.vectors import wrap_angle
from dxfturn.fillets.handbook import DEFAULT_M1
from dxfturn.fillets.proof import DESIGN_SAFETY, MarginResult, Run, Tracks
from dxfturn.rules.criteria import passes
from dxfturn.motion.sweep import Sweep
from dxfturn.fillets.turnframe import TurnFrame, frame_from_curve
from dxfturn.units import parse_units
from dxfturn.rules.criteria import TOLERANCE

#: Methods understood by :func:`propose` and :func:`calculate`, in report order.
METHODS = ("icao", "icao-composite", "faa", "exact")

#: Route-level patches cover a shortfall's stretch and this much either side (metres).
PATCH_PAD = 5.0


# ------------------------------------------------------------------------------------
# proposals
# ------------------------------------------------------------------------------------


@dataclass
class Correction:
    """The smallest change of a proposal that verifies.

    Attributes
    ----------
    kind : str
        ``"longer tangents"`` or ``"smaller arc radius"``.
    params : dict
        The corrected figures (``r``, ``l_entry``, ``l_exit``, ``scale``), metres.
    edge, fill, added : as in :class:`FilletProposal`
    min_margin : float
    verified : bool
    alternatives : list of dict
        Every option tried: ``kind``, ``added_area`` and its figures.
    """

    kind: str
    params: dict
    edge: list
    fill: Polygon
    added: Polygon
    min_margin: float
    verified: bool
    alternatives: list = field(default_factory=list)

    @property
    def added_area(self) -> float:
        return float(self.added.area)


@dataclass
class FilletProposal:
    """One fillet proposal for one curve, with its proof.

    Attributes
    ----------
    method : str
        ``icao``, ``icao-composite``, ``faa`` or ``exact``.
    side : str
        ``inner`` (towards the turn centre) or ``outer``.
    edge : list or None
        The new pavement edge from the entry straight to the exit straight:
        :class:`~dxfturn.geom.segments.Line` / :class:`~dxfturn.geom.segments.Arc` segments, or
        (n, 2) polylines; ``None`` when the method gives no edge.
    fill : Polygon
        The fillet's pavement: from its edge to inside the old taxiway.
    pave : list of Polygon
        What is drawn on the method's layer to be paved: the fill (and patches) less the
        existing pavement grown by :data:`PAVE_CLEARANCE`. Drawn this way a piece lies
        clearly outside every existing outline or clearly inside an unpaved island, so
        that CAD island detection (and dxfturn's reader, which nests the outlines of the
        pavement layers) never takes it for a hole; the reader closes the hair gap.
    added : Polygon
        The fill outside the reference taxiway.
    quantities : dict
        The method's numbers (metres, degrees).
    verified : bool or None
        See the module docstring; ``None`` when not proved.
    min_margin : float or None
        Smallest tyre-edge-to-pavement-edge distance the proof found (metres).
    margin_at : MarginResult or None
        Where.
    missing_area : float or None
    correction : Correction or None
    notes : list of str
    patches : list of Polygon
        Exact method: route-level envelope patches serving this curve (part of the
        proposal, drawn and proved with it).
    """

    method: str
    edge: list | None
    fill: Polygon
    added: Polygon
    quantities: dict
    verified: bool | None = None
    min_margin: float | None = None
    margin_at: MarginResult | None = None
    missing_area: float | None = None
    correction: Correction | None = None
    notes: list = field(default_factory=list)
    side: str = "inner"
    patches: list = field(default_factory=list)
    pave: list = field(default_factory=list)
    existing_given: bool = False
    not_applicable: str | None = None

    @property
    def applies(self) -> bool:
        """False when the method is outside its validity here (no geometry, see
        :func:`validity`)."""
        return self.not_applicable is None

    @property
    def added_area(self) -> float:
        return float(self.added.area) + sum(float(p.area) for p in self.patches)

    @property
    def proved(self) -> list:
        """The pavement the proofs add to the existing one: the fill and the patches."""
        return [g for g in shapely.get_parts([self.fill, *self.patches]) if not g.is_empty and g.area > 0]

    @property
    def drawn(self) -> list:
        """The polygons drawn on the method's layer, to be paved (see ``pave``)."""
        return list(self.pave) if self.existing_given else self.proved


def _empty(method, quantities, notes, side="inner", verified=None):
    return FilletProposal(method, None, Polygon(), Polygon(), quantities, verified, notes=list(notes), side=side)


def _not_applicable(method, quantities, notes, why) -> FilletProposal:
    """A handbook method outside its validity: no geometry, and why."""
    prop = _empty(method, quantities, list(notes) + [f"not applicable: {why}"])
    prop.not_applicable = why
    return prop


#: A handbook proposal adding more than this many times the exact fillet's area (or
#: than this many times :data:`AREA_FLOOR`, when the exact fillet adds less) is outside
#: its method's validity: its tangents or radius have run away from what the turn needs.
AREA_MULTIPLE = 3.0
#: Square metres; see :data:`AREA_MULTIPLE`.
AREA_FLOOR = 10.0


class _Design:
    """Everything the constructions and proofs of one curve share.

    Parameters
    ----------
    frame : TurnFrame
    runs : list of Run
        The curve's stretch in every direction analysed, inner side.
    aircraft : Aircraft
    margin : float
    existing : shapely geometry, optional
        The drawing's pavement; None proves against the reference taxiway.
    extension : float
        Length the reference taxiway's straights run on beyond the drawn ones.
    """

    def __init__(self, frame: TurnFrame, runs, aircraft, margin, existing=None, extension=0.0,
                 room=(math.inf, math.inf)):
        self.frame = frame
        self.room = room
        self.runs = runs
        self.aircraft = aircraft
        self.margin = float(margin)
        self.reference = frame.reference_taxiway(extension)
        self.tracks = Tracks(runs, aircraft)
        # the proofs only need the pavement near the tyre edges (see dxfturn.proof)
        self.base = proof.window(existing if existing is not None else self.reference, self.tracks.points)
        self.existing = None if existing is None else self.base
        self._fast = None

    def sibling(self, runs) -> "_Design":
        """The same turn, pavement and reference proved over other runs (the outer side).

        The pavement window is kept: it reaches 60 m beyond the inner tracks, which
        the outer ones, a taxiway width away, lie well within."""
        other = copy.copy(self)
        other.runs, other.tracks, other._fast = runs, Tracks(runs, self.aircraft), None
        return other

    def beyond_straights(self, length: float) -> str:
        """Why a tangent of ``length`` from the curve's ends leaves the straights either
        side (it would run past the previous or next curve, or the taxiway's end), or ''."""
        entry, exit = self.room
        for what, room in (("before", entry), ("after", exit)):
            if length > room + 1e-6:
                return (f"runs beyond the {room:.1f} m of straight {what} the curve (to the "
                        f"{'previous' if what == 'before' else 'next'} curve or the taxiway's end)")
        return ""

    @property
    def legs_y(self) -> float:
        return max(abs(p[3]) for p in checks.tyre_edges(self.aircraft))

    def build(self, r, l_entry, l_exit, mids_entry=(), mids_exit=()):
        """(edge segments, fill polygon, notes) of an arc-and-tangent edge."""
        f = self.frame
        before = [f.edge_point("entry", l_entry)] + [f.edge_point("entry", l, dep) for l, dep in mids_entry]
        after = [f.edge_point("exit", l, dep) for l, dep in mids_exit] + [f.edge_point("exit", l_exit)]
        coords, segments, notes = f.fillet_edge(r, before, after)
        return segments, f.fill_polygon(coords, l_entry, l_exit), notes

    def pavement(self, fill):
        """The base (existing or reference) united with a fill."""
        if fill is None or fill.is_empty:
            return self.base
        return shapely.union_all([self.base, fill])

    def fast_margin(self, fill) -> float:
        """:meth:`dxfturn.fillets.proof.Tracks.min_margin` of the base united with ``fill``."""
        if self._fast is None:
            self._fast = proof.FastMargin(self.tracks, self.base)
        return self._fast(fill)

    def prove(self, fill) -> MarginResult:
        return proof.measure(self.runs, self.aircraft, self.pavement(fill))

    def added(self, fill) -> Polygon:
        return TurnFrame.added_part(fill, self.reference)

    def with_fill(self, prop: "FilletProposal") -> "FilletProposal":
        """Set a proposal's ``pave`` and ``missing_area`` from its fill."""
        prop.existing_given = self.existing is not None
        if prop.existing_given:
            prop.missing_area = float(prop.fill.difference(self.existing).area) if not prop.fill.is_empty else 0.0
            prop.pave = paving(prop.fill, self.existing)
        return prop

    def no_fillet(self, method, quantities, notes) -> FilletProposal:
        """A proposal that adds nothing, proved on the pavement as it is."""
        res = self.prove(None)
        return self.with_fill(FilletProposal(method, None, Polygon(), Polygon(), quantities,
                                             passes(res.min_margin, self.margin), res.min_margin, res,
                                             notes=list(notes)))

    def proposal(self, method, r, l_entry, l_exit, quantities, notes, mids_entry=(), mids_exit=(),
                 correct=True) -> FilletProposal:
        try:
            segments, fill, edge_notes = self.build(r, l_entry, l_exit, mids_entry, mids_exit)
        except DxfturnError as exc:
            return self.no_fillet(method, quantities, list(notes) + [f"no fillet edge built: {exc}"])
        res = self.prove(fill)
        prop = self.with_fill(FilletProposal(method, segments, fill, self.added(fill), quantities,
                                             passes(res.min_margin, self.margin), res.min_margin, res,
                                             notes=list(notes) + edge_notes))
        if not prop.verified:
            prop.notes.append(
                f"falls short: smallest margin {res.min_margin:.3f} m < M {self.margin:g} m "
                f"({res.leg}, station {res.station:.2f}, {res.direction})")
            if correct:
                prop.correction = self.correction(r, l_entry, l_exit, mids_entry, mids_exit)
                if prop.correction is None:
                    prop.notes.append("no correction of r or l verifies: see the exact fillet")
        return prop

    def correction(self, r, l_entry, l_exit, mids_entry, mids_exit) -> Correction | None:
        """Smallest verifying change: longer tangents (all distances scaled) or smaller r.

        The bisections use the fast sampled check; the winner is then proved, and if the
        proof finds it short the target is raised by the shortfall and the search redone
        (sampling can only overestimate a minimum).
        """
        # aim at what the proof accepts, less 2 mm for the sampling of the fast check: a
        # handbook arc gives exactly M at its deepest point, so M itself may be out of reach
        target = self.margin - TOLERANCE + 0.002
        out = None
        for _ in range(4):
            out = self._correction(r, l_entry, l_exit, mids_entry, mids_exit, target)
            if out is None or out.verified:
                return out
            target += (self.margin - TOLERANCE - out.min_margin) + 0.001
        return out

    def _correction(self, r, l_entry, l_exit, mids_entry, mids_exit, target):
        f = self.frame
        options = []
        cap = max(0.0, min(f.exit_len, f.entry_len) - f.width)

        def scaled(k):
            le, lx = min(l_entry * k, cap), min(l_exit * k, cap)
            return self.build(r, le, lx, [(l * k, dep) for l, dep in mids_entry],
                              [(l * k, dep) for l, dep in mids_exit]), (le, lx)

        def ok_scaled(k):
            return self.fast_margin(scaled(k)[0][1]) >= target

        lmax = max(l_entry, l_exit)
        kmax = cap / lmax if lmax > 0 else 1.0
        if kmax > 1.0 and ok_scaled(kmax):
            k = _bisect(ok_scaled, 1.0, kmax, tol=0.01 / lmax)
            (segments, fill, _), (le, lx) = scaled(k)
            options.append(("longer tangents", {"l_entry": le, "l_exit": lx, "r": r, "scale": k}, segments, fill))

        def ok_r(rr):
            return self.fast_margin(self.build(rr, l_entry, l_exit, mids_entry, mids_exit)[1]) >= target

        if r > 0 and ok_r(0.0):
            rr = r - _bisect(lambda x: ok_r(r - x), 0.0, r, tol=0.01)
            segments, fill, _ = self.build(rr, l_entry, l_exit, mids_entry, mids_exit)
            options.append(("smaller arc radius", {"r": rr, "l_entry": l_entry, "l_exit": l_exit, "was_r": r},
                            segments, fill))
        if not options:
            return None
        added = [self.added(o[3]) for o in options]
        best = int(np.argmin([a.area for a in added]))
        kind, params, segments, fill = options[best]
        res = self.prove(fill)
        return Correction(kind, params, segments, fill, added[best], res.min_margin,
                          passes(res.min_margin, self.margin),
                          [{"kind": o[0], "added_area": float(a.area), **o[1]} for o, a in zip(options, added)])


#: Drawn pavement keeps this far from the existing outlines (metres); see ``pave``.
PAVE_CLEARANCE = 0.005


def paving(fill, existing) -> list:
    """The pieces of ``fill`` to draw for paving: outside ``existing`` grown by
    :data:`PAVE_CLEARANCE`, pieces under 1 cm2 left out."""
    if fill is None or fill.is_empty:
        return []
    rest = fill.difference(existing.buffer(PAVE_CLEARANCE, quad_segs=4))
    return [g for g in shapely.get_parts(rest) if g.geom_type == "Polygon" and g.area >= 1e-4]


def _bisect(ok, lo, hi, tol):
    """Smallest x in [lo, hi] with ok(x), for ok monotone (False then True); ok(hi) holds."""
    if ok(lo):
        return lo
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if ok(mid):
            hi = mid
        else:
            lo = mid
    return hi


# ------------------------------------------------------------------------------------
# method constructions
# ------------------------------------------------------------------------------------


def _icao_proposal(design: _Design, q: dict, method="icao", comp: dict | None = None):
    notes = list(q.get("notes", []))
    f = design.frame
    if not q["feasible"]:
        notes.append(f"no fillet possible: lambda allowed {q['lambda_allowed']:.3f} m <= 0, the taxiway "
                     f"is too narrow for the aircraft even on the straight; required width "
                     f"{q['required_width']:.2f} m")
        return _empty(method, q, notes)
    r = q["r"]
    if r >= f.a:
        notes.append(f"no fillet required by the {method} formula: r {r:.2f} m is not inside the curve's "
                     f"inner edge (radius {f.a:.2f} m)")
        return design.no_fillet(method, q, notes)
    if r <= 0:
        return _not_applicable(method, q, notes, f"fillet radius r {r:.2f} m <= 0 (the formula has no fillet "
                                                 "arc inside this curve)")
    l = max(q["l"], 0.0)
    beyond = design.beyond_straights(l)
    if beyond:
        return _not_applicable(method, q, notes, f"tangent length l {l:.1f} m {beyond}")
    mids_e = mids_x = ()
    if comp is not None:
        if comp["l1"] is None or comp["l1"] <= 0:
            notes.append("composite: no intermediate point beyond the curve end (reduced margin M1 already "
                         "met at the curve end); the edge is the plain arc-and-tangent")
        else:
            mids_e = mids_x = ((comp["l1"], comp["offset"]),)
    return design.proposal(method, r, l, l, q, notes, mids_e, mids_x)


def _faa_proposal(design: _Design, q: dict):
    notes = list(q["warnings"])
    if q["L"] is None:
        notes.append("no FAA fillet: the lead-in length is undefined")
        return _empty("faa", q, notes)
    if not q.get("steady_state", True):
        # the method's closed forms are the steady state on the arc (A_max = asin(d/R))
        return _not_applicable("faa", q, notes, "d >= R: the aircraft never reaches the FAA method's steady "
                                                "state on this curve (its R/d range is R > d)")
    if q["F"] >= design.frame.a:
        notes.append(f"no fillet required by the FAA formula: F {q['F']:.2f} m is not inside the curve's "
                     f"inner edge (radius {design.frame.a:.2f} m)")
        return design.no_fillet("faa", q, notes)
    if q["F"] <= 0:
        return _not_applicable("faa", q, notes, f"fillet radius F {q['F']:.2f} m <= 0 (the formula has no "
                                                "fillet arc inside this curve)")
    lead = max(q["L"], 0.0)
    beyond = design.beyond_straights(lead)
    if beyond:
        return _not_applicable("faa", q, notes, f"lead-in length L {lead:.1f} m {beyond}")
    return design.proposal("faa", q["F"], lead, lead, q, notes)


def _exact_proposal(design: _Design, two_way: bool):
    """The exact fillet: concentric arc and tangents hugging the tyre-edge envelope."""
    straight = design.frame.width / 2.0 - design.legs_y
    if straight < design.margin:
        return _empty("exact", {"straight_margin": straight}, [
            f"no fillet possible: on the straight the outer tyre edges are {straight:.3f} m from the "
            f"edge, less than M {design.margin:g} m; required width "
            f"{2 * (design.legs_y + design.margin):.2f} m"])
    prop = None
    safety = DESIGN_SAFETY
    for _ in range(4):
        prop = _exact_design(design, two_way, design.margin + safety)
        if prop.verified is not False:
            return prop
        # the fast check sampled past a sharper minimum: design to the shortfall more
        safety += (design.margin - TOLERANCE - prop.min_margin) + 0.002
    return prop


def _exact_design(design: _Design, two_way: bool, m: float):
    """One exact design keeping every sampled inner tyre edge ``m`` from the edge."""
    f = design.frame
    pts = design.tracks.points
    rel = pts - f.center
    rho = np.hypot(rel[:, 0], rel[:, 1])
    phi = _phis(f, pts)
    # depth of each tyre edge towards O: radial inside the curve's sector, perpendicular
    # to the straight beyond its ends (where a tangent line parallel to the straight
    # is the limit of the construction)
    depth = np.where(phi < 0, rel @ f.e_in, np.where(phi > f.delta, rel @ f.e_out, rho))
    r0 = float(np.min(depth)) - m
    env = design.tracks.envelope(design.margin).difference(design.reference)
    quantities = {"envelope_min_radius": r0 + m, "envelope_added_area": float(env.area)}
    notes = []
    if r0 >= f.a:
        notes.append("no fillet required: every inner tyre edge stays M inside the curve's inner edge")
        return design.proposal("exact", f.a, 0.0, 0.0,
                               {**quantities, "r": f.a, "l_entry": 0.0, "l_exit": 0.0}, notes, correct=False)
    cap = max(0.0, min(f.entry_len, f.exit_len) - f.width)
    lo = -0.49 * f.a * f.delta   # the tangent may start inside the curve, on the old edge arc

    def ok(r_, le, lx):
        return design.fast_margin(design.build(r_, le, lx)[1]) >= m

    if not ok(0.0, cap, cap):
        # the tyres pass closer than M to the arc centre itself (tight turns, R < d):
        # no concentric arc can do; pave the envelope itself
        return _envelope_proposal(design, quantities, notes + [
            "no arc-and-tangent edge keeps the margin (the tyre edges pass within M of the "
            "arc centre): the edge is the tyre-edge envelope + M as a polyline"])
    r0 = max(r0, 0.0)
    # the largest arc that verifies with long tangents (a smaller arc paves more)
    r = r0 - _bisect(lambda x: ok(r0 - x, cap, cap), 0.0, r0, tol=0.01)
    l_exit = _bisect(lambda x: ok(r, cap, x), lo, cap, tol=0.01)
    l_entry = _bisect(lambda x: ok(r, x, l_exit), lo, cap, tol=0.01)
    if not two_way and l_entry < 0:
        notes.append(f"one-way turn: the entry tangent starts {-l_entry:.2f} m inside the curve")
    quantities.update(r=r, l_entry=l_entry, l_exit=l_exit)
    prop = design.proposal("exact", r, l_entry, l_exit, quantities, notes, correct=False)
    # the core works in metres: say so, the report's numbers may be in feet
    prop.notes.append(f"theoretical minimum (tyre-edge envelope + M) adds {env.area:.1f} m2 (square metres); "
                      f"this constructible edge adds {prop.added_area:.1f} m2 (square metres)")
    return prop


def _envelope_fill(tracks: Tracks, radius: float, base):
    """Pavement for the tyre-edge envelope: the disc union less ``base``, its holes
    paved too (a fillet is one piece of pavement), grown 2 cm and simplified by 1 cm
    (so the polyline still contains the envelope)."""
    need = tracks.envelope(radius).difference(base)
    polys = [Polygon(g.exterior) for g in shapely.get_parts(need) if g.geom_type == "Polygon" and g.area > 1e-6]
    if not polys:
        return Polygon()
    return shapely.union_all(polys).buffer(0.02).simplify(0.01)


def _envelope_proposal(design: _Design, quantities: dict, notes: list, side: str = "inner") -> FilletProposal:
    """The tyre-edge envelope + M itself, as a polyline polygon."""
    fill = _envelope_fill(design.tracks, design.margin + DESIGN_SAFETY, design.base)
    res = design.prove(fill)
    prop = design.with_fill(FilletProposal(
        "exact", None, fill, design.added(fill),
        {**quantities, "r": None, "l_entry": None, "l_exit": None, "polyline": True},
        passes(res.min_margin, design.margin), res.min_margin, res, notes=list(notes), side=side))
    # the new edge: the fill's boundary where it leaves the old pavement (open lines, never
    # a closed ring, which a reader would take for another outline)
    if not fill.is_empty:
        new = shapely.line_merge(fill.boundary.difference(design.base.buffer(0.005)))
        prop.edge = [np.asarray(g.coords) for g in shapely.get_parts(new) if g.length > 0.01] or None
    return prop


def _phis(f: TurnFrame, pts) -> np.ndarray:
    """Turn angle after the PC of each point (see :meth:`TurnFrame.phi_of`)."""
    rel = pts - f.center
    ang = np.arctan2(rel[:, 1], rel[:, 0])
    return f.sign * wrap_angle(ang - f.theta(f.delta / 2.0)) + f.delta / 2.0


def _outer_proposal(design: _Design, outer_runs) -> FilletProposal:
    """Outer side of the curve: is widening needed, and if so the envelope polygon.

    With the datum point on the guideline the main gear cuts inside the turn, so the
    outer edge normally needs nothing; when it does (an outward guideline offset, say),
    the proposal is the tyre-edge envelope + M itself as a polyline polygon, which is
    constructible but not arc-and-tangent.
    """
    straight = design.frame.width / 2.0 - design.legs_y
    if straight < design.margin:
        return _empty("exact", {"straight_margin": straight}, [
            "outer side: no widening proposed, the taxiway is too narrow on the straight"], side="outer")
    outer = design.sibling(outer_runs)
    low = outer.tracks.min_margin(outer.base)
    q = {"outer_min_margin_without_widening": low}
    if passes(low, design.margin):
        res = outer.prove(None)
        return FilletProposal("exact", None, Polygon(), Polygon(), q, passes(res.min_margin, design.margin),
                              res.min_margin, res, side="outer", notes=[
                                  f"outer side: no widening needed (smallest outer-side tyre edge margin "
                                  f"{res.min_margin:.3f} m)"])
    prop = _envelope_proposal(outer, q, ["outer side widening: tyre-edge envelope + M as a polyline polygon"],
                              side="outer")
    return prop


# ------------------------------------------------------------------------------------
# one curve
# ------------------------------------------------------------------------------------


def matching_curve(sweep: Sweep, other: Sweep, curve):
    """The curve of ``sweep`` that is ``curve`` of ``other`` (the same route travelled
    the other way, or offset): the one whose middle lies nearest, or None."""
    if not sweep.curves:
        return None
    mid = other.guideline.point(np.array([(curve.station_start + curve.station_end) / 2.0]))[0]
    mids = sweep.guideline.point(np.array([(c.station_start + c.station_end) / 2.0 for c in sweep.curves]))
    j = int(np.argmin(np.hypot(*(mids - mid).T)))
    # the two guidelines may be apart by twice a guide offset
    reach = 0.5 * (curve.station_end - curve.station_start) + 20.0
    return sweep.curves[j] if np.hypot(*(mids[j] - mid)) <= reach else None


def curve_runs(sweeps, curve, side: str = "inner") -> list[Run]:
    """The runs over which ``curve`` of the first sweep is proved, in every direction.

    Parameters
    ----------
    sweeps : list of (direction, Sweep)
        The run's sweeps; ``curve`` belongs to the first.
    side : {"inner", "outer"}
        Which side's tyre edges.

    Notes
    -----
    The stretch runs from the curve's start to its ``influence_end``, but never from
    before the first datum length of the route: there the aircraft is still entering
    the route (its main gear behind the first station), which is not a fillet's doing.
    """
    runs = []
    first = sweeps[0][1]
    for direction, sw in sweeps:
        c = curve if sw is first else matching_curve(sw, first, curve)
        if c is None:
            continue
        inner = c.direction
        s = inner if side == "inner" else ("right" if inner == "left" else "left")
        d = sw.motion.d
        runs.append(Run(sw.motion, max(c.station_start, min(d, c.influence_end)), c.influence_end, direction, s))
    return runs


def propose(sweeps, curve, width: float, margin: float, methods=METHODS, m1: float = DEFAULT_M1,
            pavement=None, two_way: bool = False, quantities: dict | None = None) -> list[FilletProposal]:
    """Fillet proposals for one curve of a swept route, each proved on the run's motions.

    Parameters
    ----------
    sweeps : Sweep or list of (direction, Sweep)
        The run's sweeps of the route (one per direction); ``curve`` is one of the
        first one's curves, on which the fillets are designed.
    curve : CurveInfo
    width, margin : float
        Taxiway width X and gear edge margin M, metres.
    methods : iterable of str
        Any of :data:`METHODS`.
    m1 : float
        Reduced margin of the composite fillet.
    pavement : shapely geometry, optional
        The drawing's existing pavement (local metres). Without it the proof uses the
        reference taxiway (see the module docstring).
    two_way : bool
        The taxiway is used both ways: the outer side gets a check (and if needed a
        widening) too. Fillets are proved in every direction of ``sweeps`` anyway.
    quantities : dict, optional
        :func:`dxfturn.handbook.curve_quantities` result when already computed.

    Returns
    -------
    list of FilletProposal
        In the order of ``methods`` (then the outer side, with ``two_way``).
    """
    if isinstance(sweeps, Sweep):
        sweeps = [("FWD", sweeps)]
    sweep = sweeps[0][1]
    methods = [m.lower() for m in methods]
    bad = [m for m in methods if m not in METHODS]
    if bad:
        raise DxfturnError(f"unknown fillet method {bad[0]!r}; use one of {', '.join(METHODS)}")
    prev_end = max([c.station_end for c in sweep.curves if c.station_end <= curve.station_start] or [0.0])
    frame = frame_from_curve(sweep.guideline, curve, width, sweep.centerline, curve.station_start - prev_end)
    fitted = frame is not None and (curve.compound or abs(frame.radius - curve.radius) > 1e-9)
    if fitted:
        # the handbook formulae take the idealised arc's radius; the proof still uses
        # the motion on the curve as drawn
        quantities = handbook.curve_quantities(sweep, replace(curve, radius=frame.radius), width, margin, m1)
        quantities["notes"].append(
            f"curve not drawn as one arc: fillets built on an idealised arc R {frame.radius:.2f} m tangent "
            "to the straights either side and passing the drawn curve's apex; proofs use the drawn curve")
    q = quantities or handbook.curve_quantities(sweep, curve, width, margin, m1)
    if frame is None or "icao" not in q:
        why = ("fillet constructions need a curve drawn as one circular arc between straights"
               + (f" ({curve.note})" if curve.note else ""))
        return [_empty(m, {}, [why]) for m in methods]
    d = sweep.motion.d
    next_start = min([c.station_start for c in sweep.curves if c.station_start >= curve.station_end]
                     or [sweep.guideline.length])
    room = (curve.station_start - prev_end, next_start - curve.station_end)
    design = _Design(frame, curve_runs(sweeps, curve), sweep.aircraft, margin, pavement, extension=d + width,
                     room=room)
    out = []
    for m in methods:
        if m == "icao":
            out.append(_icao_proposal(design, q["icao"]))
        elif m == "icao-composite":
            out.append(_icao_proposal(design, {**q["icao"], **q["composite"]}, "icao-composite", q["composite"]))
        elif m == "faa":
            out.append(_faa_proposal(design, {**q["faa"], "tdg_table": q.get("tdg_table")}))
        else:
            out.append(_exact_proposal(design, two_way))
    for p in out:
        p.notes.extend(q["notes"])
        p.quantities = {**p.quantities, "design_radius": frame.radius}
    validity(out)
    if two_way:
        out.append(_outer_proposal(design, curve_runs(sweeps, curve, "outer")))
    return out


def validity(proposals):
    """Take the geometry from handbook proposals that add far more than the exact fillet.

    Negative radii and tangents beyond the straights are caught where each method is
    built; this is the last test, which needs the exact fillet: a handbook proposal
    whose added area exceeds :data:`AREA_MULTIPLE` times the exact one's (at least
    :data:`AREA_FLOOR`) is outside its method's validity. Without a verified exact
    fillet in ``proposals`` the test is not made (and each proposal says so).
    """
    exact = next((p for p in proposals if p.method == "exact" and p.side == "inner"), None)
    for i, p in enumerate(proposals):
        if p.method == "exact" or not p.applies or p.side != "inner":
            continue
        if exact is None or not exact.verified:
            p.notes.append("added area not compared with the exact fillet's (no verified exact fillet)")
            continue
        limit = AREA_MULTIPLE * max(exact.added_area, AREA_FLOOR)
        if p.added_area > limit:
            proposals[i] = _not_applicable(
                p.method, p.quantities, p.notes,
                f"adds {p.added_area:.0f} m2, more than {AREA_MULTIPLE:g} x the exact fillet's "
                f"{exact.added_area:.0f} m2 (at least {AREA_FLOOR:g} m2 counted)")


# ------------------------------------------------------------------------------------
# the route: every method's fillets together
# ------------------------------------------------------------------------------------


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
        Handbook methods that fall short: the proof with the patches added.
    """

    method: str
    verified: bool
    min_margin: float | None
    at: MarginResult | None
    shortfalls: list = field(default_factory=list)
    patches: list = field(default_factory=list)
    corrected: "RouteProof | None" = None

    @property
    def patch_area(self) -> float:
        return float(sum(p.area for p, _ in self.patches))


def route_runs(sweeps, start: float = 0.0) -> list[Run]:
    """Every direction of the route from its first station (``start`` for the first
    direction: a network movement's history is checked by other movements) to its last,
    both sides."""
    return [Run(sw.motion, start if n == 0 else 0.0, sw.guideline.length, direction)
            for n, (direction, sw) in enumerate(sweeps)]


def serving_curve(sweeps, shortfall):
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


def _route_pavement(sweeps, aircraft, base, fills):
    """The base near the route (see :func:`dxfturn.fillets.proof.window`) united with fills."""
    reach = max(abs(p[3]) for p in checks.gear_points(aircraft))
    pts = np.concatenate([sw.guideline.point(sw.stations) for _, sw in sweeps])
    local = proof.window(base, pts, proof.LOCAL_WINDOW + sweeps[0][1].motion.d + reach)
    return shapely.union_all([local, *fills]) if fills else local


def prove_route(sweeps, aircraft, margin: float, base, fills, method: str = "", start: float = 0.0) -> RouteProof:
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


def route_patches(sweeps, aircraft, margin: float, base, fills, rp: RouteProof, start: float = 0.0) -> list:
    """Envelope patches where ``rp`` falls short on a curve's stretch.

    Each patch is the envelope of the short tyre edge's track (its stretch and
    :data:`PATCH_PAD` either side) grown to M + a safety, less the pavement. Up to
    four rounds, each aiming further above M by what the last one missed.

    Returns
    -------
    list of (Polygon, curve index)
    """
    pavement = _route_pavement(sweeps, aircraft, base, fills)
    runs = route_runs(sweeps, start)
    safety, patches, short = DESIGN_SAFETY, [], rp.shortfalls
    for _ in range(4):
        todo = [(s, c) for s, c in short if c is not None]
        if not todo:
            break
        for s, c in todo:
            sw = dict(sweeps)[s.direction]
            run = Run(sw.motion, max(0.0, s.station_start - PATCH_PAD),
                      min(sw.guideline.length, s.station_end + PATCH_PAD), s.direction)
            fill = _envelope_fill(Tracks([run], aircraft, points=[(s.part, s.side, s.body_x, s.body_y)]),
                                  margin + safety, pavement)
            if not fill.is_empty:
                patches.append((fill, c))
                pavement = shapely.union_all([pavement, fill])
        _, found = proof.shortfalls(runs, aircraft, pavement, margin)
        if not found:
            break
        safety += max(margin - s.worst for s in found) + 0.002
        short = [(s, serving_curve(sweeps, s)) for s in found]
    return patches


def design_route(sweeps, curve_fillets: dict, aircraft, margin: float, base, start: float = 0.0,
                 disjoint: bool = True) -> dict:
    """Prove every method's fillets together on the route, and make the exact set verify.

    Parameters
    ----------
    sweeps : list of (direction, Sweep)
    curve_fillets : dict
        Curve index -> object with ``proposals`` (list of FilletProposal) of the first
        sweep's curves. Updated in place: the exact method's patches join the proposals
        of the curves they serve, and a proposal is no longer verified while the route
        falls short on its curve's stretch.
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
        patches = [] if rp.verified else route_patches(sweeps, aircraft, margin, base, fills, rp, start)
        if patches:
            after = prove_route(sweeps, aircraft, margin, base, fills + [g for g, _ in patches], m, start)
            after.patches = patches
            if m == "exact":
                # the patches are part of the exact set: they join their curve's proposal
                for poly, c in patches:
                    p = _exact_inner(curve_fillets.get(c))
                    if p is not None:
                        p.patches.append(poly)
                        if p.existing_given:
                            near = proof.window(base, np.asarray(poly.envelope.exterior.coords), 1.0)
                            p.pave += paving(poly, near)
                        p.notes.append(f"route-level patch of {poly.area:.1f} m2 (tyre-edge envelope + M) where "
                                       "this curve's deviation meets another curve's or the route's")
                rp = after
            else:
                rp.patches, rp.corrected = patches, after
        if disjoint:
            disjoint_pave([p for cf in curve_fillets.values() for p in cf.proposals if p.method == m])
        for s, c in rp.shortfalls:
            for p in getattr(curve_fillets.get(c), "proposals", ()):
                if p.method == m and p.verified:
                    p.verified = False
                    p.notes.append(f"not verified at route level: margin {s.worst:.3f} m < M {margin:g} m "
                                   f"({s.part} {s.side}, stations {s.station_start:.1f}-{s.station_end:.1f}, "
                                   f"{s.direction}) with all {m} fillets of the route paved")
        out[m] = rp
    return out


def disjoint_pave(props):
    """Make the pieces drawn for one method's proposals disjoint and un-nested.

    A piece drawn over or inside another on the same layer would be nested in it, and
    nesting makes holes: the pieces become the connected parts of their union, each
    given to the proposal that brought most of it. What remains as holes in a part is
    unpaved in every proposal.
    """
    own = [(p, shapely.union_all(p.pave)) for p in props if p.pave]
    if not own:
        return
    parts = [g for g in shapely.get_parts(shapely.union_all([u for _, u in own])) if g.geom_type == "Polygon"]
    for p, _ in own:
        p.pave = []
    for g in parts:
        owner = max(own, key=lambda pu: g.intersection(pu[1]).area)[0]
        owner.pave.append(g)


def _exact_inner(cf):
    for p in getattr(cf, "proposals", ()):
        if p.method == "exact" and p.side == "inner":
            return p
    return None




# ------------------------------------------------------------------------------------
# the calculator
# ------------------------------------------------------------------------------------


#: The calculator's bounds (metres): beyond them the figures cannot be meant, and the
#: straights it builds would need unbounded memory.
MAX_RADIUS = 10000.0
MAX_WIDTH = 500.0


def calculate(aircraft, angle_deg: float, radius: float, width: float, margin: float | None = None,
              method: str = "all", guide: str = "cockpit", standard: str = "icao",
              m1: float = DEFAULT_M1, left: bool = True, units: str = "m",
              both_directions: bool = False, geometry: bool = True,
              keep_geometry: bool = False) -> dict:
    """Fillet calculator for a textbook turn, without a drawing.

    The turn is straight - arc of radius R and change of direction ``angle_deg`` -
    straight, with straights long enough for the aircraft to settle; the aircraft starts
    aligned on the entry centerline.

    Parameters
    ----------
    aircraft : Aircraft
    angle_deg : float
        Change of direction Delta, degrees.
    radius, width : float
        Centerline radius R and taxiway width X, in ``units``.
    margin : float, optional
        Gear edge margin M in ``units``; default ``standards.gear_margin(aircraft,
        standard, on_curve=True)``, whose provenance goes in ``margin_source``.
    method : str
        ``"all"`` or one of :data:`METHODS`.
    guide : {"cockpit", "nose"}
    standard : str
        For the default margin.
    m1 : float
        Composite reduced margin, in ``units``.
    left : bool
        Turn direction (a right turn is the mirror image: same numbers).
    units : str
        Units of the lengths given (m, ft, ...). Results are metres and degrees; the
        report layer converts them back (:func:`dxfturn.report.fillet_result`).
    both_directions : bool
        Two-way taxiway: proved both ways, outer side checked too.
    geometry : bool
        False: numbers only, no construction and no proof (fast).
    keep_geometry : bool
        Also return the :class:`FilletProposal` objects under ``"_proposals"`` and the
        sweep and frame under ``"_context"``.

    Returns
    -------
    dict
        ``inputs``, ``aircraft``, ``margin_source``, ``motion``, ``quantities`` (the
        :func:`dxfturn.handbook.curve_quantities` blocks), ``proposals`` (list of
        FilletProposal, when ``geometry``), ``route`` (method -> RouteProof), ``notes``.
        Metres and degrees.
    """
    k = parse_units(units).metres
    radius, width, m1 = radius * k, width * k, m1 * k
    if not (radius > 0 and width > 0 and 0 < angle_deg <= 360):
        raise DxfturnError("radius and width must be positive and the angle in (0, 360] degrees")
    if radius > MAX_RADIUS or width > MAX_WIDTH:
        raise DxfturnError(f"radius {radius:.6g} m and width {width:.6g} m: no taxiway curve is this large "
                           f"(at most {MAX_RADIUS:g} m and {MAX_WIDTH:g} m); check the figures and --units")
    if margin is None:
        from dxfturn.rules import standards

        sv = standards.gear_margin(aircraft, standard, on_curve=True)
        margin = float(sv.value)
        margin_source = sv.as_dict()
    else:
        margin = float(margin) * k
        margin_source = {"value": margin, "unit": "m", "provenance": {"rule": "given by the user"}}
    methods = list(METHODS) if method in (None, "all") else [method.lower()]
    d = aircraft.datum_length(guide)
    # settle the straights' length: long enough for the tangent points and the decay of
    # the deviation below what the straight allows
    probe = Sweep(turn(radius, angle_deg, 2.0 * d, 6.0 * d, left), aircraft, guide)
    q0 = handbook.curve_quantities(probe, probe.curves[0], width, margin, m1)
    need = [6.0 * d, 60.0]
    if "icao" in q0 and q0["icao"]["F"] is not None:
        need.append(q0["icao"]["F"] + 2.0 * d + width)
    if "faa" in q0 and q0["faa"]["L"] is not None:
        need.append(q0["faa"]["L"] + 3.0 * d + width)
    lead = min(max(need), 40.0 * d)
    g = turn(radius, angle_deg, lead, lead, left)
    sweep = Sweep(g, aircraft, guide)
    sweeps = [("FWD", sweep)] + ([("REV", Sweep(g.reversed(), aircraft, guide))] if both_directions else [])
    curve = sweep.curves[0]
    q = handbook.curve_quantities(sweep, curve, width, margin, m1)
    result = {
        "inputs": {"angle_deg": angle_deg, "radius": radius, "width": width, "margin": margin, "m1": m1,
                   "guide": guide, "standard": standard, "direction": "left" if left else "right",
                   "both_directions": both_directions, "units": units},
        "aircraft": {"name": aircraft.name, "datum_length": d,
                     "main_gear_width": aircraft.main_gear_width,
                     "nose_gear_to_main_gear": aircraft.nose_gear_to_main_gear,
                     "max_steering_angle": aircraft.max_steering_angle,
                     "gear_legs": [{"name": p, "x": x, "y_outer": y}
                                   for p, side, x, y in checks.tyre_edges(aircraft, "left")]},
        "margin_source": margin_source,
        "methods": methods,
        "quantities": q,
        "notes": list(q["notes"]),
        "proposals": [],
        "route": {},
    }
    if geometry and "icao" in q:
        props = propose(sweeps, curve, width, margin, methods, m1, None, both_directions, q)
        result["proposals"] = props
        frame = frame_from_curve(sweep.guideline, curve, width)
        reference = frame.reference_taxiway(d + width)
        result["route"] = design_route(sweeps, {curve.index: CurveFillets(width, "--width", props)}, aircraft,
                                       margin, reference)
        if keep_geometry:
            result["_proposals"] = props
            result["_context"] = {"sweep": sweep, "curve": curve, "frame": frame, "reference": reference}
    return result



@dataclass
class CurveFillets:
    """The fillet proposals of one curve and the taxiway width they were built for."""

    width: float
    width_source: str
    proposals: list
    note: str = ""
