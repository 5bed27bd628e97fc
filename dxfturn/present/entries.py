"""The JSON report's entries for one route: curves, fillets, proofs, minima, violations.

Typed results in (RouteResult, DirectionResult, Curve, CurveFillets, Proposal,
RouteProof, Violation), plain data out, in the drawing's units and coordinates
(:class:`dxfturn.present.scale.Scale`).
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from dxfturn.analysis.names import movement_name, name_sources
from dxfturn.geom.segments import Arc, Line
from dxfturn.model import HeightBand, Overflight, Violation
from dxfturn.present.scale import Scale, deg, quantities
from dxfturn.fillets.proposal import polygons
from dxfturn.present.heights import overflight_sentence
from dxfturn.present.wording import counted, verdict

if TYPE_CHECKING:
    from collections.abc import Collection
    from dxfturn.analysis.route import DirectionResult, RouteResult
    from dxfturn.analysis.settings import Settings
    from dxfturn.fillets.proof import MarginResult
    from dxfturn.fillets.proposal import Correction, CurveFillets, FilletProposal
    from dxfturn.fillets.route import RouteProof
    from dxfturn.geom.segments import Segment
    from shapely.geometry import Polygon
    from dxfturn.model import ContextStretch, Route
    from dxfturn.motion.sweep import CurveInfo


def edge_entry(edge: Sequence[Segment | np.ndarray] | None, scale: Scale) -> list[dict] | None:
    """An edge as plain data: lines, counter-clockwise arcs (degrees) and polylines."""
    if not edge:
        return None
    out = []
    for sg in edge:
        if isinstance(sg, Line):
            out.append({"type": "line", "start": list(scale.xy(*sg.p0)), "end": list(scale.xy(*sg.p1))})
        elif isinstance(sg, Arc):
            a0, a1 = sorted((sg.start_angle, sg.start_angle + sg.sweep))
            out.append({"type": "arc", "center": list(scale.xy(*sg.center)), "radius": scale.length(sg.radius),
                        "start_angle_deg": deg(math.degrees(a0) % 360.0),
                        "end_angle_deg": deg(math.degrees(a1) % 360.0)})
        else:
            out.append({"type": "polyline", "points": scale.coords(sg)})
    return out


def piece_entries(polys: Sequence[Polygon], scale: Scale) -> list[dict]:
    """Pieces of pavement as plain data: each polygon's area, outline and holes.

    Every polygon is listed: a claim's pieces reach the report whole (the core hands
    over MultiPolygons exploded, :func:`dxfturn.fillets.proposal.polygons`)."""
    return [{"area": scale.area(g.area), "exterior": scale.coords(np.asarray(g.exterior.coords)),
             "holes": [scale.coords(np.asarray(r.coords)) for r in g.interiors]}
            for g in polygons(*polys)]


def correction_text(corr: Correction, scale: Scale) -> str:
    """What a designer reads of a correction."""
    p = corr.params
    if corr.kind == "longer tangents":
        text = (f"tangent lengths x{p['scale']:.3f} (l_entry {scale.text(p['l_entry'])}, "
                f"l_exit {scale.text(p['l_exit'])}), r kept {scale.text(p['r'])}")
    else:
        text = f"fillet arc radius {scale.text(p['r'])} (was {scale.text(p['was_r'])}), tangents kept"
    return text + f"; added area {scale.area_text(corr.added_area, 1)}"


def correction_entry(corr: Correction, scale: Scale) -> dict:
    """The smallest change that verifies, in drawing units, with its description."""
    out = {"kind": corr.kind, **quantities(corr.params, scale),
           "min_margin": scale.length(corr.min_margin), "verified": corr.verified,
           "added_area": scale.area(corr.added_area), "edge": edge_entry(corr.edge, scale),
           "alternatives": [quantities(a, scale) for a in corr.alternatives],
           "pieces": piece_entries(corr.drawn, scale)}
    out["description"] = correction_text(corr, scale)
    return out


def margin_at_entry(m: MarginResult | None, scale: Scale) -> dict | None:
    if m is None:
        return None
    x, y = scale.xy(*m.point)
    return {"station": scale.length(m.station), "x": x, "y": y, "leg": m.leg, "direction": m.direction}


def proposal_entry(p: FilletProposal, scale: Scale) -> dict:
    """One fillet proposal: its quantities (flat) and its proof, in drawing units."""
    d = quantities({k: v for k, v in p.quantities.items() if k != "tdg_table"}, scale)
    d.update({
        "method": p.method,
        "side": p.side,
        "applies": p.applies,
        "not_applicable": p.not_applicable,
        "verified": p.verified,
        "min_margin": scale.length(p.min_margin),
        "min_margin_at": margin_at_entry(p.margin_at, scale),
        "where_short": None if p.verified is not False else margin_at_entry(p.margin_at, scale),
        "added_area": scale.area(p.added_area) if p.applies else None,
        "missing_area": scale.area(p.missing_area),
        "route_patches": len(polygons(*p.patches)),
        "correction": None if not p.correction else correction_entry(p.correction, scale),
        "notes": list(p.notes),
        "edge": edge_entry(p.edge, scale),
        # what is drawn on the method's layer to be paved, every piece
        "pieces": piece_entries(p.drawn, scale) if p.applies else [],
    })
    return d


def fillet_entry(cf: CurveFillets, scale: Scale) -> dict:
    """A curve's ``fillet`` object: width used, then per method its quantities and proof."""
    out = {"taxiway_width": scale.length(cf.width), "taxiway_width_source": cf.width_source,
           "design_radius": next((scale.length(p.quantities["design_radius"]) for p in cf.proposals
                                  if "design_radius" in p.quantities), None)}
    if cf.note:
        out["note"] = cf.note
    for p in cf.proposals:
        out[p.method if p.side == "inner" else f"{p.method}_{p.side}"] = proposal_entry(p, scale)
    faa = next((p for p in cf.proposals if p.method == "faa"), None)
    if faa is not None and faa.quantities.get("tdg_table"):
        out["faa_tdg_table"] = faa.quantities["tdg_table"]
    return out


def route_proof_entry(rp: RouteProof, scale: Scale, curve_ids=None, drawn: Collection[int] | None = None) -> dict:
    """One method's route-level proof (see :class:`dxfturn.fillets.route.RouteProof`).

    ``drawn``: the curves where the method drew a fillet; a shortfall on another
    curve's stretch (the method not applicable there, or nothing needed) is not
    ``served_by_a_fillet``. None: every curve named counts.
    """
    def short(s: Violation, c: int | None) -> dict:
        x, y = scale.xy(s.x, s.y)
        return {"direction": s.direction, "part": s.part, "side": s.side,
                "station_start": scale.length(s.station_start), "station_end": scale.length(s.station_end),
                "worst": scale.length(s.worst), "station": scale.length(s.station), "x": x, "y": y,
                "curve": c, "served_by_a_fillet": c is not None and (drawn is None or c in drawn)}

    out = {"verified": rp.verified, "min_margin": scale.length(rp.min_margin),
           "min_margin_at": margin_at_entry(rp.at, scale),
           "shortfalls": [short(s, c) for s, c in rp.shortfalls],
           "route_patches_area": scale.area(rp.patch_area) if rp.patches else 0.0}
    if rp.corrected is not None:
        out["correction"] = route_correction_entry(rp, scale)
    return out


def route_correction_text(rp: RouteProof, scale: Scale) -> str:
    """What a designer reads of a route correction: the corrected set and its pieces
    (the count is of the pieces the report lists and the drawing draws)."""
    cor = rp.corrected
    pieces = polygons(*cor.pave)
    patches = polygons(*(g for g, _ in rp.patches))
    made = f"the {rp.method} fillets"
    if cor.curves:
        which = ", ".join(str(c + 1) for c in cor.curves)
        made += f" with curve{'s' * (len(cor.curves) > 1)} {which} corrected"
    if patches:
        made += (f"{' and' if cor.curves else ''} with {len(patches)} envelope patch{'es' * (len(patches) != 1)} "
                 f"of {scale.area_text(rp.patch_area, 1)}")
    return (f"pave the corrected set: {counted(len(pieces), 'piece')} of "
            f"{scale.area_text(sum(g.area for g in pieces), 1)} in all ({made})")


def route_correction_entry(rp: RouteProof, scale: Scale) -> dict:
    """A handbook method's route correction: the corrected set as drawn (``pieces``, one
    layer of its own), the curves whose correction it takes and its envelope ``patches``."""
    cor = rp.corrected
    return {"description": route_correction_text(rp, scale), "verified": cor.verified,
            "min_margin": scale.length(cor.min_margin),
            "shortfalls": [{"station_start": scale.length(s.station_start), "station_end": scale.length(s.station_end),
                            "worst": scale.length(s.worst), "direction": s.direction, "part": s.part, "side": s.side,
                            "curve": c} for s, c in cor.shortfalls],
            "curves_corrected": list(cor.curves),
            "pieces": piece_entries(cor.pave, scale),
            "patches": piece_entries([g for g, _ in rp.patches], scale)}


def curve_entry(c: CurveInfo, scale: Scale, fillets: CurveFillets | None = None) -> dict:
    """One curve of a route: the figures of issue 2 (lambda_max as ICAO defines it)."""
    return {
        "fillet": None if fillets is None else fillet_entry(fillets, scale),
        "index": c.index,
        "station_start": scale.length(c.station_start),
        "station_end": scale.length(c.station_end),
        "radius": scale.length(c.radius) if c.radius is not None else None,
        "deflection_deg": deg(c.deflection_deg),
        "direction": c.direction,
        "compound": c.compound,
        "lambda_max": scale.length(c.lambda_max),
        "lambda_max_station": scale.length(c.lambda_max_station),
        "lambda_max_side": c.direction,
        "influence_end": scale.length(c.influence_end),
        "beta_end_deg": deg(c.beta_end_deg),
        "max_nose_steering_deg": deg(c.max_nose_steering_deg),
        "note": c.note,
    }


def minima_entry(minima: dict, scale: Scale) -> dict | None:
    """Smallest margin or clearance overall and per part, in drawing units and coordinates.

    ``value`` is the overall minimum (None when nothing was measured); ``parts`` maps
    each part (e.g. "main gear wing leg left") to its own minimum.
    """
    if not minima:
        return None

    def one(m: dict) -> dict:
        x, y = scale.xy(m["x"], m["y"]) if m.get("x") is not None else (None, None)
        out = {"value": scale.length(m.get("value")), "station": scale.length(m.get("station")),
               "x": x, "y": y, "required": scale.length(m.get("required"))}
        for key in ("part", "side", "label", "obstacle"):
            if key in m:
                out[key] = m[key]
        return out

    overall = one(minima["overall"]) if "overall" in minima else {"value": None}
    overall["parts"] = {k: one(v) for k, v in minima.items() if k != "overall"}
    return overall


def worst_value(v: Violation, scale: Scale) -> float | None:
    """A violation's worst as the report gives it: degrees for steering, else drawing units."""
    return deg(v.worst) if v.kind == "steering" else scale.length(v.worst)


def violation_entry(v: Violation, scale: Scale) -> dict:
    """One violation: the keys other tools read (kind, part, side, stations, worst, x, y)."""
    x, y = scale.xy(v.x, v.y)
    steering = v.kind == "steering"
    return {
        "kind": v.kind,
        "severity": v.severity,
        "part": v.part,
        "side": v.side,
        "station_start": scale.length(v.station_start),
        "station_end": scale.length(v.station_end),
        "worst": worst_value(v, scale),
        "worst_unit": "deg" if steering else scale.drawing.units,
        "station": scale.length(v.station),
        "required": deg(v.required) if steering else scale.length(v.required),
        "x": x,
        "y": y,
        "obstacle": v.obstacle,
        **({"clearance": v.clearance, "vertical": scale.length(v.vertical),
            "required_vertical": scale.length(v.required_vertical), "part_heights": band_entry(v.part_band, scale),
            "object_heights": band_entry(v.object_band, scale)} if v.clearance else {}),
    }


def band_entry(b: HeightBand | None, scale: Scale) -> dict | None:
    """A height band: bottom and top in drawing units (top None when unbounded), its source."""
    if b is None:
        return None
    return {"bottom": scale.length(b.bottom), "top": scale.length(b.top), "source": b.source, "known": b.known}


def overflight_entry(o: Overflight, scale: Scale) -> dict:
    """One part passing over or under an object within its horizontal clearance, as said
    in the summary: the plan distance, both height bands, the vertical clearance."""
    x, y = scale.xy(o.x, o.y)
    return {"part": o.part, "side": o.side, "obstacle": o.obstacle, "how": o.how,
            "station_start": scale.length(o.station_start), "station_end": scale.length(o.station_end),
            "station": scale.length(o.station), "x": x, "y": y,
            "plan_distance": scale.length(o.plan_distance), "required": scale.length(o.required),
            "part_heights": band_entry(o.part_band, scale), "object_heights": band_entry(o.object_band, scale),
            "vertical": scale.length(o.vertical), "required_vertical": scale.length(o.required_vertical),
            "text": overflight_sentence(o, f"object {o.obstacle}", scale)}


def context_stretch_entry(p: ContextStretch, scale: Scale) -> dict:
    """One stretch of a route: from-to station, its context, its wingtip clearance and why."""
    return {"from_station": scale.length(p.start), "to_station": scale.length(p.end), "context": p.context,
            "wingtip_clearance": scale.length(p.clearance), "why": p.why}


def entry_id(route: Route, direction: str) -> str:
    """A route entry's id: the route's, with ``-REV`` for the reversed direction."""
    return route.id if direction == "FWD" else f"{route.id}-REV"


def route_entry(result: RouteResult, settings: Settings, scale: Scale,
                incomplete: Sequence[str] = ()) -> list[dict]:
    """Report entries for one route, one per direction swept.

    A direction's ``verdict`` is :func:`dxfturn.present.wording.verdict` of its
    violations and the run's ``incomplete`` reasons.
    """
    out = []
    route = result.route
    here = result.settings or settings     # with the route's context and clearance
    for dr in result.directions:
        sw = dr.sweep
        st, ang = dr.max_nose_steering
        entry = {
            "id": entry_id(route, dr.direction),
            # in the drawing's words: role, stand, named taxiways, aircraft (analysis.names)
            "name": movement_name(route, settings.aircraft.code, dr.direction),
            "name_sources": name_sources(route),
            "handle": route.handle,
            "handles": list(route.handles),
            "layer": route.layer,
            "direction": "as drawn" if dr.direction == "FWD" else "reversed",
            "role": route.role,
            "length": scale.length(sw.guideline.length),
            "chain_gaps": [round(g, 6) for g in route.gaps],
            "max_nose_steering_deg": deg(ang),
            "max_nose_steering_station": scale.length(st),
            "context": here.context,
            "context_from": here.context_reason,
            "wingtip_clearance": scale.length(here.clearance),
            "context_stretches": [context_stretch_entry(p, scale) for p in dr.stretches],
            # a push-back's limit is the tow steering limit its check used
            "steering_limit_deg": (dr.checks.max_steering.get("limit") if dr.checks.max_steering.get("towed")
                                   else settings.aircraft.max_steering_angle),
            "steering_limit_exceeded": [
                {"station_start": scale.length(a), "station_end": scale.length(b)} for a, b in dr.steering_exceeded
            ],
            "curves": [curve_entry(c, scale, dr.fillets.get(c.index)) for c in sw.curves],
            **({"fillets_designed_in": {str(k): v for k, v in dr.fillet_refs.items()}} if dr.fillet_refs else {}),
            # not computed for this aircraft: the analysis of one with the same data
            **({"bounded_by": result.bounded_by} if result.bounded_by else {}),
            "min_gear_edge_margin": minima_entry(dr.checks.min_gear_edge_margin, scale),
            "min_obstacle_clearance": minima_entry(dr.checks.min_obstacle_clearance, scale),
            "violations": [violation_entry(v, scale) for v in dr.checks.violations],
            "overflights": [overflight_entry(o, scale) for o in dr.checks.overflights],
            "verdict": verdict(len(dr.violations), incomplete),
            "notes": list(dr.notes) + list(route.warnings),
        }
        info = route.movement_info
        if info is not None:
            entry["movement"] = info.entry(scale.length)
        if dr is result.directions[0] and result.proofs:
            # every method's fillets proved together over the route, all directions
            entry["fillet_proofs"] = {m: route_proof_entry(rp, scale, drawn=_drawn_curves(dr, m))
                                      for m, rp in result.proofs.items()}
        if dr is not result.directions[0] and result.directions[0].fillets:
            # fillets are designed once, for both directions, with the first direction's curves
            for c in entry["curves"]:
                if c["fillet"] is None and c["radius"] is not None:
                    c["fillet"] = {"note": f"see route {out[0]['id']}: fillets are proposed once per curve "
                                           "and proved for both directions"}
        out.append(entry)
    return out


def _drawn_curves(dr: DirectionResult, method: str) -> set:
    """The curves of a direction where ``method`` drew a fillet (it applies and adds pavement)."""
    return {i for i, cf in dr.fillets.items()
            for p in cf.proposals if p.method == method and p.applies and p.drawn}
