"""Fillet proposals for one curve of a route, designed and proved on the run's motions.

Methods (per ``../shared/reference/kinematics.md``; the formulae are in
:mod:`dxfturn.fillets.handbook`, the edge geometry in :mod:`dxfturn.fillets.turnframe`):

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
Every proposal is proved on the motions the run swept (:mod:`dxfturn.fillets.proof`):
the curve's own stretch, from its start until its deviation has decayed
(:attr:`dxfturn.motion.sweep.CurveInfo.influence_end`), on its inner side, in every
direction analysed. Then :func:`dxfturn.fillets.route.prove_route` proves each
method's fillets *together*: the whole route, every direction, every gear point the
route check judges, against the existing pavement united with all that method's
fillets, with the route check's own test. ``verified`` means: pave these fillets (the
polygons drawn on the method's layer), re-run dxfturn with the same options, and it
reports no pavement violation. A curve's proposal is not verified while the
route-level proof falls short on its stretch. Where a handbook method falls short (it
is an approximation) the smallest verifying correction is offered, per curve (longer
tangents or a smaller arc, :class:`dxfturn.fillets.design.CurveDesign`) and per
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

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
import shapely
from shapely.geometry import Polygon

from dxfturn.errors import DxfturnError
from dxfturn.fillets import handbook
from dxfturn.fillets.design import CurveDesign, bisect
from dxfturn.fillets.handbook import DEFAULT_M1
from dxfturn.fillets.proof import DESIGN_SAFETY, Run, Tracks
from dxfturn.fillets.proposal import METHODS, FilletProposal, empty_proposal, inapplicable, polygons
from dxfturn.fillets.turnframe import TurnFrame, frame_from_curve
from dxfturn.geom.vectors import wrap_angle
from dxfturn.motion.sweep import Sweep
from dxfturn.rules.criteria import passes, raise_target, short_by

if TYPE_CHECKING:
    from collections.abc import Iterable, Sequence
    from dxfturn.motion.sweep import CurveInfo

#: A handbook proposal adding more than this many times the exact fillet's area (or
#: than this many times :data:`AREA_FLOOR`, when the exact fillet adds less) is outside
#: its method's validity: its tangents or radius have run away from what the turn needs.
AREA_MULTIPLE = 3.0
#: Square metres; see :data:`AREA_MULTIPLE`.
AREA_FLOOR = 10.0


# ------------------------------------------------------------------------------------
# method constructions
# ------------------------------------------------------------------------------------


def _icao_proposal(design: CurveDesign, q: dict, method: str = "icao", comp: dict | None = None) -> FilletProposal:
    notes = list(q.get("notes", []))
    f = design.frame
    if not q["feasible"]:
        notes.append(f"no fillet possible: lambda allowed {q['lambda_allowed']:.3f} m <= 0, the taxiway "
                     f"is too narrow for the aircraft even on the straight; required width "
                     f"{q['required_width']:.2f} m")
        return empty_proposal(method, q, notes)
    r = q["r"]
    if r >= f.a:
        notes.append(f"no fillet required by the {method} formula: r {r:.2f} m is not inside the curve's "
                     f"inner edge (radius {f.a:.2f} m)")
        return design.no_fillet(method, q, notes)
    if r <= 0:
        return inapplicable(method, q, notes, f"fillet radius r {r:.2f} m <= 0 (the formula has no fillet "
                                                 "arc inside this curve)")
    l = max(q["l"], 0.0)
    beyond = design.beyond_straights(l)
    if beyond:
        return inapplicable(method, q, notes, f"tangent length l {l:.1f} m {beyond}")
    mids_e = mids_x = ()
    if comp is not None:
        if comp["l1"] is None or comp["l1"] <= 0:
            notes.append("composite: no intermediate point beyond the curve end (reduced margin M1 already "
                         "met at the curve end); the edge is the plain arc-and-tangent")
        else:
            mids_e = mids_x = ((comp["l1"], comp["offset"]),)
    return design.proposal(method, r, l, l, q, notes, mids_e, mids_x)


def _faa_proposal(design: CurveDesign, q: dict) -> FilletProposal:
    notes = list(q["warnings"])
    if q["L"] is None:
        notes.append("no FAA fillet: the lead-in length is undefined")
        return empty_proposal("faa", q, notes)
    if not q.get("steady_state", True):
        # the method's closed forms are the steady state on the arc (A_max = asin(d/R))
        return inapplicable("faa", q, notes, "d >= R: the aircraft never reaches the FAA method's steady "
                                                "state on this curve (its R/d range is R > d)")
    if q["F"] >= design.frame.a:
        notes.append(f"no fillet required by the FAA formula: F {q['F']:.2f} m is not inside the curve's "
                     f"inner edge (radius {design.frame.a:.2f} m)")
        return design.no_fillet("faa", q, notes)
    if q["F"] <= 0:
        return inapplicable("faa", q, notes, f"fillet radius F {q['F']:.2f} m <= 0 (the formula has no "
                                                "fillet arc inside this curve)")
    lead = max(q["L"], 0.0)
    beyond = design.beyond_straights(lead)
    if beyond:
        return inapplicable("faa", q, notes, f"lead-in length L {lead:.1f} m {beyond}")
    return design.proposal("faa", q["F"], lead, lead, q, notes)


def _exact_proposal(design: CurveDesign, two_way: bool) -> FilletProposal:
    """The exact fillet: concentric arc and tangents hugging the tyre-edge envelope."""
    straight = design.frame.width / 2.0 - design.legs_y
    if straight < design.margin:
        return empty_proposal("exact", {"straight_margin": straight}, [
            f"no fillet possible: on the straight the outer tyre edges are {straight:.3f} m from the "
            f"edge, less than M {design.margin:g} m; required width "
            f"{2 * (design.legs_y + design.margin):.2f} m"])
    def shortfall(prop: FilletProposal) -> float | None:
        # short: the fast check sampled past a sharper minimum; design to the shortfall more
        return None if prop.verified is not False else short_by(prop.min_margin, design.margin)

    return raise_target(lambda safety: _exact_design(design, two_way, design.margin + safety), shortfall,
                        DESIGN_SAFETY, 0.002)


def _exact_design(design: CurveDesign, two_way: bool, m: float) -> FilletProposal:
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

    def ok(r_: float, le: float, lx: float) -> bool:
        return design.fast_margin(design.build(r_, le, lx)[1]) >= m

    if not ok(0.0, cap, cap):
        # the tyres pass closer than M to the arc centre itself (tight turns, R < d):
        # no concentric arc can do; pave the envelope itself
        return _envelope_proposal(design, quantities, notes + [
            "no arc-and-tangent edge keeps the margin (the tyre edges pass within M of the "
            "arc centre): the edge is the tyre-edge envelope + M as a polyline"])
    r0 = max(r0, 0.0)
    # the largest arc that verifies with long tangents (a smaller arc paves more)
    r = r0 - bisect(lambda x: ok(r0 - x, cap, cap), 0.0, r0, tol=0.01)
    l_exit = bisect(lambda x: ok(r, cap, x), lo, cap, tol=0.01)
    l_entry = bisect(lambda x: ok(r, x, l_exit), lo, cap, tol=0.01)
    if not two_way and l_entry < 0:
        notes.append(f"one-way turn: the entry tangent starts {-l_entry:.2f} m inside the curve")
    quantities.update(r=r, l_entry=l_entry, l_exit=l_exit)
    prop = design.proposal("exact", r, l_entry, l_exit, quantities, notes, correct=False)
    # the core works in metres: say so, the report's numbers may be in feet
    prop.notes.append(f"theoretical minimum (tyre-edge envelope + M) adds {env.area:.1f} m2 (square metres); "
                      f"this constructible edge adds {prop.added_area:.1f} m2 (square metres)")
    return prop


def envelope_fill(tracks: Tracks, radius: float, base: shapely.Geometry):
    """Pavement for the tyre-edge envelope: the disc union less ``base``, its holes
    paved too (a fillet is one piece of pavement), grown 2 cm and simplified by 1 cm
    (so the polyline still contains the envelope)."""
    need = tracks.envelope(radius).difference(base)
    polys = [Polygon(g.exterior) for g in polygons(need) if g.area > 1e-6]
    if not polys:
        return Polygon()
    return shapely.union_all(polys).buffer(0.02).simplify(0.01)


def _envelope_proposal(design: CurveDesign, quantities: dict, notes: list, side: str = "inner") -> FilletProposal:
    """The tyre-edge envelope + M itself, as a polyline polygon."""
    fill = envelope_fill(design.tracks, design.margin + DESIGN_SAFETY, design.base)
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


def _phis(f: TurnFrame, pts: np.ndarray) -> np.ndarray:
    """Turn angle after the PC of each point (see :meth:`TurnFrame.phi_of`)."""
    rel = pts - f.center
    ang = np.arctan2(rel[:, 1], rel[:, 0])
    return f.sign * wrap_angle(ang - f.theta(f.delta / 2.0)) + f.delta / 2.0


def _outer_proposal(design: CurveDesign, outer_runs: Sequence[Run]) -> FilletProposal:
    """Outer side of the curve: is widening needed, and if so the envelope polygon.

    With the datum point on the guideline the main gear cuts inside the turn, so the
    outer edge normally needs nothing; when it does (an outward guideline offset, say),
    the proposal is the tyre-edge envelope + M itself as a polyline polygon, which is
    constructible but not arc-and-tangent.
    """
    straight = design.frame.width / 2.0 - design.legs_y
    if straight < design.margin:
        return empty_proposal("exact", {"straight_margin": straight}, [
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


def matching_curve(sweep: Sweep, other: Sweep, curve: CurveInfo) -> CurveInfo | None:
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


def curve_runs(sweeps: Sequence[tuple[str, Sweep]], curve: CurveInfo, side: str = "inner") -> list[Run]:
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


def propose(sweeps: Sweep | Sequence[tuple[str, Sweep]], curve: CurveInfo, width: float, margin: float,
            methods: Iterable[str] = METHODS, m1: float = DEFAULT_M1, pavement: shapely.Geometry | None = None,
            two_way: bool = False, quantities: dict | None = None) -> list[FilletProposal]:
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
        :func:`dxfturn.fillets.handbook.curve_quantities` result when already computed.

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
        return [empty_proposal(m, {}, [why]) for m in methods]
    d = sweep.motion.d
    next_start = min([c.station_start for c in sweep.curves if c.station_start >= curve.station_end]
                     or [sweep.guideline.length])
    room = (curve.station_start - prev_end, next_start - curve.station_end)
    design = CurveDesign(frame, curve_runs(sweeps, curve), sweep.aircraft, margin, pavement, extension=d + width,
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


def validity(proposals: list[FilletProposal]) -> None:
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
            proposals[i] = inapplicable(
                p.method, p.quantities, p.notes,
                f"adds {p.added_area:.0f} m2, more than {AREA_MULTIPLE:g} x the exact fillet's "
                f"{exact.added_area:.0f} m2 (at least {AREA_FLOOR:g} m2 counted)")
