"""The JSON report and the terminal summary.

Plain data in, plain data or text out. Lengths in the report are in the drawing's
units (``units``, ``metres_per_unit``), areas in square drawing units, angles in
degrees; coordinates are drawing coordinates. The aircraft block keeps metres
(``aircraft.units`` says so) because aircraft data is published in metres.
"""
from __future__ import annotations

import datetime
import hashlib
import json
import math
from pathlib import Path

import numpy as np

from dxfturn.checks.steering import STEERING_WARNING_DEG
from dxfturn.rules.criteria import TOLERANCE
from dxfturn.errors import DxfturnError
from dxfturn.units import DrawingLengths


class Scale(DrawingLengths):
    """Conversion from the core's local metres to the drawing's units and coordinates.

    Without a drawing (the fillet calculator) coordinates stay as they are.
    """

    def __init__(self, drawing=None, metres_per_unit: float = 1.0, units: str = "m"):
        if drawing is not None:
            metres_per_unit, units = drawing.metres_per_unit, drawing.units
        super().__init__(metres_per_unit, units)
        self.drawing = drawing

    def xy(self, x, y):
        if self.drawing is None:
            return round(float(x) * self.per_metre, 6), round(float(y) * self.per_metre, 6)
        p = self.drawing.to_drawing(np.array([[x, y]]))[0]
        return round(float(p[0]), 6), round(float(p[1]), 6)

    def coords(self, pts):
        return [list(self.xy(x, y)) for x, y in np.asarray(pts, float).reshape(-1, 2)]


def _deg(x):
    return None if x is None or not math.isfinite(x) else round(float(x), 6)


def _quantities(q: dict, scale: Scale) -> dict:
    """Fillet quantities in drawing units: *_deg stay degrees, *area* become areas."""
    out = {}
    for k, v in q.items():
        if isinstance(v, dict):
            out[k] = _quantities(v, scale)
        elif isinstance(v, (list, tuple)):
            out[k] = [_quantities(x, scale) if isinstance(x, dict) else x for x in v]
        elif isinstance(v, bool) or not isinstance(v, (int, float, np.floating)) or k.endswith("_deg") \
                or k in ("R_over_d", "factor", "scale"):
            out[k] = v if not isinstance(v, (float, np.floating)) else _deg(v)
        elif "area" in k:
            out[k] = scale.area(v)
        else:
            out[k] = scale.length(v)
    return out


def edge_entry(edge, scale: Scale):
    """An edge as plain data: lines, counter-clockwise arcs (degrees) and polylines."""
    from dxfturn.geom.segments import Arc, Line

    if not edge:
        return None
    out = []
    for sg in edge:
        if isinstance(sg, Line):
            out.append({"type": "line", "start": list(scale.xy(*sg.p0)), "end": list(scale.xy(*sg.p1))})
        elif isinstance(sg, Arc):
            a0, a1 = sorted((sg.start_angle, sg.start_angle + sg.sweep))
            out.append({"type": "arc", "center": list(scale.xy(*sg.center)), "radius": scale.length(sg.radius),
                        "start_angle_deg": _deg(math.degrees(a0) % 360.0),
                        "end_angle_deg": _deg(math.degrees(a1) % 360.0)})
        else:
            out.append({"type": "polyline", "points": scale.coords(sg)})
    return out


def correction_text(corr, scale: Scale) -> str:
    """What a designer reads of a correction."""
    p = corr.params
    if corr.kind == "longer tangents":
        text = (f"tangent lengths x{p['scale']:.3f} (l_entry {scale.text(p['l_entry'])}, "
                f"l_exit {scale.text(p['l_exit'])}), r kept {scale.text(p['r'])}")
    else:
        text = f"fillet arc radius {scale.text(p['r'])} (was {scale.text(p['was_r'])}), tangents kept"
    return text + f"; added area {scale.area_text(corr.added_area, 1)}"


def correction_entry(corr, scale: Scale) -> dict:
    """The smallest change that verifies, in drawing units, with its description."""
    out = {"kind": corr.kind, **_quantities(corr.params, scale),
           "min_margin": scale.length(corr.min_margin), "verified": corr.verified,
           "added_area": scale.area(corr.added_area), "edge": edge_entry(corr.edge, scale),
           "alternatives": [_quantities(a, scale) for a in corr.alternatives]}
    out["description"] = correction_text(corr, scale)
    return out


def margin_at_entry(m, scale: Scale):
    if m is None:
        return None
    x, y = scale.xy(*m.point)
    return {"station": scale.length(m.station), "x": x, "y": y, "leg": m.leg, "direction": m.direction}


def proposal_entry(p, scale: Scale) -> dict:
    """One fillet proposal: its quantities (flat) and its proof, in drawing units."""
    d = _quantities({k: v for k, v in p.quantities.items() if k != "tdg_table"}, scale)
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
        "route_patches": len(p.patches),
        "correction": None if not p.correction else correction_entry(p.correction, scale),
        "notes": list(p.notes),
        "edge": edge_entry(p.edge, scale),
    })
    return d


def fillet_entry(cf, scale: Scale) -> dict:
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


def route_proof_entry(rp, scale: Scale, curve_ids=None, drawn=None) -> dict:
    """One method's route-level proof (see :class:`dxfturn.fillet.RouteProof`).

    ``drawn``: the curves where the method drew a fillet; a shortfall on another
    curve's stretch (the method not applicable there, or nothing needed) is not
    ``served_by_a_fillet``. None: every curve named counts.
    """
    def short(s, c):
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
        out["correction"] = {"description": f"add {len(rp.patches)} envelope patch(es) of "
                                            f"{scale.area_text(rp.patch_area, 1)} in all",
                             "verified": rp.corrected.verified, "min_margin": scale.length(rp.corrected.min_margin),
                             "patches": [scale.coords(np.asarray(g.exterior.coords)) for g, _ in rp.patches
                                         if g.geom_type == "Polygon"]}
    return out


def curve_entry(c, scale: Scale, fillets=None) -> dict:
    """One curve of a route: the figures of issue 2 (lambda_max as ICAO defines it)."""
    return {
        "fillet": None if fillets is None else fillet_entry(fillets, scale),
        "index": c.index,
        "station_start": scale.length(c.station_start),
        "station_end": scale.length(c.station_end),
        "radius": scale.length(c.radius) if c.radius is not None else None,
        "deflection_deg": _deg(c.deflection_deg),
        "direction": c.direction,
        "compound": c.compound,
        "lambda_max": scale.length(c.lambda_max),
        "lambda_max_station": scale.length(c.lambda_max_station),
        "lambda_max_side": c.direction,
        "influence_end": scale.length(c.influence_end),
        "beta_end_deg": _deg(c.beta_end_deg),
        "max_nose_steering_deg": _deg(c.max_nose_steering_deg),
        "note": c.note,
    }


def minima_entry(minima: dict, scale: Scale) -> dict | None:
    """Smallest margin or clearance overall and per part, in drawing units and coordinates.

    ``value`` is the overall minimum (None when nothing was measured); ``parts`` maps
    each part (e.g. "main gear wing leg left") to its own minimum.
    """
    if not minima:
        return None

    def one(m):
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


def violation_entry(v, scale: Scale) -> dict:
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
        "worst": _deg(v.worst) if steering else scale.length(v.worst),
        "worst_unit": "deg" if steering else scale.drawing.units,
        "station": scale.length(v.station),
        "required": _deg(v.required) if steering else scale.length(v.required),
        "x": x,
        "y": y,
        "obstacle": v.obstacle,
    }


def route_entry(result, settings, scale: Scale) -> list[dict]:
    """Report entries for one route, one per direction swept."""
    out = []
    route = result.route
    here = result.settings or settings     # with the route's context and clearance
    for dr in result.directions:
        sw = dr.sweep
        st, ang = dr.max_nose_steering
        entry = {
            "id": route.id if dr.direction == "FWD" else f"{route.id}-REV",
            "handle": route.handle,
            "handles": list(route.handles),
            "layer": route.layer,
            "direction": "as drawn" if dr.direction == "FWD" else "reversed",
            "length": scale.length(sw.guideline.length),
            "chain_gaps": [round(g, 6) for g in route.gaps],
            "max_nose_steering_deg": _deg(ang),
            "max_nose_steering_station": scale.length(st),
            "context": here.context,
            "context_from": here.context_reason,
            "wingtip_clearance": scale.length(here.clearance),
            "steering_limit_deg": settings.aircraft.max_steering_angle,
            "steering_limit_exceeded": [
                {"station_start": scale.length(a), "station_end": scale.length(b)} for a, b in dr.steering_exceeded
            ],
            "curves": [curve_entry(c, scale, dr.fillets.get(c.index)) for c in sw.curves],
            **({"fillets_designed_in": {str(k): v for k, v in dr.fillet_refs.items()}} if dr.fillet_refs else {}),
            "min_gear_edge_margin": minima_entry(dr.checks.min_gear_edge_margin, scale),
            "min_obstacle_clearance": minima_entry(dr.checks.min_obstacle_clearance, scale),
            "violations": [violation_entry(v, scale) for v in dr.checks.violations],
            "verdict": "fail" if dr.violations else "pass",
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


def verdict(violations: int, incomplete) -> str:
    """``fail`` when anything violates, else ``incomplete`` when something could not be
    checked (a refused entity, a check without its input), else ``pass``."""
    return "fail" if violations else ("incomplete" if incomplete else "pass")


def _drawn_curves(dr, method) -> set:
    """The curves of a direction where ``method`` drew a fillet (it applies and adds pavement)."""
    return {i for i, cf in dr.fillets.items()
            for p in cf.proposals if p.method == method and p.applies and p.drawn}


def build_report(*, version, drawing, output, settings, results, warnings, layer_template,
                 incomplete=()) -> dict:
    """The whole JSON report of a run.

    ``incomplete`` gives the reasons why the run could not check everything; with any,
    no route and not the run can ``pass`` (see :func:`verdict`).
    """
    scale = Scale(drawing)
    ac = settings.aircraft
    routes = [e for r in results for e in route_entry(r, settings, scale)]
    for e in routes:
        e["verdict"] = verdict(e["verdict"] == "fail", incomplete)
    failing = [e["id"] for e in routes if e["verdict"] == "fail"]
    return {
        "dxfturn_version": version,
        "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "verdict": verdict(len(failing), incomplete),
        "incomplete_reasons": list(incomplete),
        "failing_routes": failing,
        "input": str(drawing.path),
        "input_sha256": _sha256(drawing.path),
        "output": str(output) if output else None,
        "units": drawing.units,
        "metres_per_unit": drawing.metres_per_unit,
        "layer_template": layer_template,
        "aircraft": {
            "code": ac.code,
            "name": ac.name,
            "units": "m",
            "cockpit_to_main_gear": ac.cockpit_to_main_gear,
            "main_gear_width": ac.main_gear_width,
            "nose_gear_to_main_gear": ac.nose_gear_to_main_gear,
            "wingspan": ac.wingspan,
            "length": ac.length,
            "max_steering_angle": ac.max_steering_angle,
            "classification": dict(ac.classification),
            "estimated": list(ac.estimated),
            "provenance": dict(getattr(ac, "provenance", {})),
            "warnings": list(ac.warnings),
            "source_file": ac.path,
        },
        "settings": {
            "guide": settings.guide,
            "datum_length": scale.length(ac.datum_length(settings.guide)),
            "guide_offset": scale.length(settings.guide_offset),
            "step": scale.length(settings.step),
            "directions": list(settings.directions),
            "standard": settings.standard,
            "standard_from": settings.standard_reason,
            "margin": scale.length(settings.margin),
            "margin_source": settings.margin_source,
            "context": settings.context,
            "context_from": settings.context_reason,
            "layer_contexts": dict(settings.layer_contexts),
            "wingtip_clearance": scale.length(settings.clearance),
            "wingtip_clearance_source": settings.clearance_source,
            "wingtip_clearances_by_context": {c: {"value": scale.length(v), "source": src}
                                              for c, (v, src) in sorted(settings.clearances_used().items())},
            "tolerance": scale.length(TOLERANCE),
            "tolerance_rule": "a margin or clearance meets its requirement when at least the required value "
                              "less this tolerance; the same for the checks and the fillet proofs",
        },
        "routes": routes,
        "warnings": list(warnings),
    }


def _sha256(path) -> str | None:
    """The input drawing's checksum, so that a report names the exact file it judged."""
    try:
        h = hashlib.sha256()
        with open(path, "rb") as fh:
            for block in iter(lambda: fh.read(1 << 20), b""):
                h.update(block)
        return h.hexdigest()
    except OSError:
        return None


def write_report(report: dict, path: Path):
    """Write the report as indented JSON (:func:`dxfturn.files.replace_atomically`)."""
    from dxfturn.io.files import replace_atomically

    text = json.dumps(report, indent=2, allow_nan=False) + "\n"
    try:
        replace_atomically(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))
    except DxfturnError as exc:
        raise DxfturnError(f"cannot write the report: {exc}") from None


def _f(x, nd=2):
    return "-" if x is None else f"{x:.{nd}f}"


def _fillet_lines(c, u) -> list[str]:
    f = c.get("fillet")
    if not f:
        return []
    if "taxiway_width" not in f:
        return [f"        fillets: {f.get('note', '')}"]
    fitted = f.get("design_radius") is not None and abs(f["design_radius"] - (c["radius"] or 0)) > 1e-6
    on = f" on an idealised arc R {_f(f['design_radius'])} {u}" if fitted else ""
    out = [f"        fillets{on} for taxiway width {_f(f['taxiway_width'])} {u} ({f['taxiway_width_source']}):"]
    if f.get("note"):
        out.append(f"          {f['note']}")
    for key in ("icao", "icao-composite", "faa", "exact", "exact_outer"):
        p = f.get(key)
        if not p:
            continue
        size = (f"r {_f(p.get('r'))} l {_f(p.get('l'))}" if key.startswith("icao") and p.get("r") is not None
                else f"F {_f(p.get('F'))} L {_f(p.get('L'))}" if key == "faa" and p.get("F") is not None
                else f"r {_f(p.get('r'))}" if p.get("r") is not None else "")
        proof = {True: "verified", False: "SHORT", None: "not proved"}[p["verified"]]
        line = (f"          {key:<15} {size:<20} {proof:<10} min margin {_f(p['min_margin'])} "
                f"added {_f(p['added_area'], 0)} {u}2")
        if p.get("missing_area") is not None:
            line += f", missing {_f(p['missing_area'], 0)} {u}2"
        out.append(line)
        if p.get("correction"):
            out.append(f"          {'':<15} correction: {p['correction'].get('description', '')}")
        elif p["verified"] is None and p.get("notes"):
            out.append(f"          {'':<15} {p['notes'][0]}")
    return out


def _route_proof_lines(proofs, u) -> list[str]:
    """Each method's fillets proved together over the route (see fillet.RouteProof)."""
    if not proofs:
        return []
    out = ["  fillets proved together over the whole route (every direction, all of a method's fillets paved):"]
    for m, rp in proofs.items():
        verdict = "verified" if rp["verified"] else "SHORT"
        line = f"    {m:<15} {verdict:<9} min margin {_f(rp['min_margin'])} {u}"
        if rp["route_patches_area"] and rp["verified"]:
            line += f" (with route patches of {_f(rp['route_patches_area'], 0)} {u}2 where curves interact)"
        out.append(line)
        for sh in rp["shortfalls"][:3]:
            whose = f"curve {sh['curve'] + 1}" if sh["curve"] is not None else "no curve's fillet"
            out.append(f"      short: {_f(sh['worst'])} {u} ({sh['part']} {sh['side']}, stations "
                       f"{_f(sh['station_start'], 1)}-{_f(sh['station_end'], 1)}, {sh['direction']}; {whose})")
        if len(rp["shortfalls"]) > 3:
            out.append(f"      ... {len(rp['shortfalls']) - 3} more in the report")
        corr = rp.get("correction")
        if corr:
            out.append(f"      route correction: {corr['description']}: "
                       f"{'verifies' if corr['verified'] else 'still short'} (min margin {_f(corr['min_margin'])} {u})")
    return out


def near_miss_line(m: dict, units: str) -> str:
    """One summary line for a near miss of the report's ``near_misses``."""
    other = f" {m['other']}" if m.get("other") else " another centerline"
    return (f"  near miss: an end of {m['route']} at ({m['x']:.2f}, {m['y']:.2f}) is {m['gap_m']:.3f} m from"
            f"{other} and not joined")


def reading_lines(report: dict, limit: int = 10) -> list[str]:
    """Summary lines of what the reader refused, the near misses, and why the run is incomplete."""
    lines = []
    entities = report.get("entities") or {}
    refused = [r for e in entities.values() for r in e.get("refused", [])]
    if refused:
        lines.append(f"entities not read: {len(refused)}")
        for r in refused[:limit]:
            tag = " (--ignore-type)" if r.get("ignored") else ""
            lines.append(f"  {r['role']} {r['type']} {r['handle']} on layer {r['layer']}{tag}: {r['why']}")
        if len(refused) > limit:
            lines.append(f"  ... {len(refused) - limit} more in the report")
    if not report.get("network"):
        lines += [near_miss_line(m, report["units"]) for m in report.get("near_misses", [])[:limit]]
    return lines


#: A summary lists every failing or incomplete route, and the passing ones up to this
#: many (all of them with -v).
PASSING_ROWS = 30


def aircraft_warning_lines(report: dict) -> list[str]:
    """Every data warning of the run's aircraft (each aircraft's of a fleet run), a line each.

    They come from the aircraft file (its ``warnings``) and from the loader's checks;
    the terminal shows them all, not only the report's ``aircraft.warnings``.
    """
    fleet = [run["aircraft"] for run in report["aircraft_runs"]] if "fleet" in report else [report["aircraft"]]
    return [f"aircraft {ac['code']} data warning: {w}" for ac in fleet for w in ac.get("warnings") or []]


def summary(report: dict, verbose: bool = False) -> str:
    """A terminal summary a designer reads at a glance, ending with the verdict.

    What was checked and with what comes first (aircraft, standard and context, margins,
    the layers read for each role), then with ``verbose`` the per-route detail (curves,
    fillets, violations), then the fillets in a few lines, one verdict row per route or
    movement, the totals, every warning, and the verdict.
    """
    if "fleet" in report:
        return fleet_summary(report, verbose)
    u = report["units"]
    ac = report["aircraft"]
    s = report["settings"]
    std = s["standard"] + ("" if s.get("standard_from") in (None, "default", "given", "--standard")
                           else f" ({s['standard_from']})")
    lines = [
        f"dxfturn {report['dxfturn_version']}  {report['input']} -> {report['output']}",
        f"aircraft {ac['code']} ({ac['name']}): d {ac['cockpit_to_main_gear']:.3f} m, "
        f"T {ac['main_gear_width']:.3f} m, steering limit "
        f"{'unknown' if ac['max_steering_angle'] is None else format(ac['max_steering_angle'], 'g') + ' deg'}"
        f"{' (default)' if ac.get('provenance', {}).get('max_steering_angle') == 'default' else ''}",
        f"standard {std}; {_contexts(report)}: margin M {_f(s['margin'])} {u}; "
        f"tolerance {_f(s['tolerance'], 3)} {u}; guide {s['guide']}; units {u}",
    ]
    lines += _layers_read_lines(report)
    if ac["estimated"]:
        lines.append(f"aircraft data estimated, not sourced: {', '.join(ac['estimated'])} "
                     f"(see `dxfturn aircraft show {ac['code']}`)")
    lines += aircraft_warning_lines(report)
    net = report.get("network")
    if net:
        lines.append(f"network: {net['nodes']} nodes ({net['junctions']} junctions, {net['crossings']} crossings, "
                     f"{len(net['dead_ends'])} dead ends), {net['edges']} edges, {net['movements']} movements "
                     f"analysed; {len(net['snaps_over_1cm'])} snaps over 1 cm, {len(net['kinks'])} kinks, "
                     f"{len(net['near_misses'])} near misses; {len(net['violation_places'])} places with violations")
        for k in net["kinks"][:10]:
            lines.append(f"  kink at node {k['node']}: {k['from_edge']} -> {k['to_edge']} turns {k['turn_deg']:.1f} deg "
                         "and cannot be driven; draw a curve if one is meant")
        for m in net["near_misses"][:10]:
            lines.append(f"  near miss: an end of {m['route']} is {m['gap_m']:.2f} m from another centerline and "
                         "not joined (--snap)")
    lines += reading_lines(report)
    if verbose:
        lines += _route_detail(report, u)
    lines += _fillet_overview(report, u)
    lines += verdict_table(report, verbose)
    lines += _closing_lines(report)
    return "\n".join(lines)


def _layers_read_lines(report: dict) -> list[str]:
    """The layers read for each role, in a line."""
    read = report.get("layers_read") or {}
    if not read:
        return []
    return ["layers read: " + "; ".join(f"{role} {', '.join(names) if names else '(none)'}"
                                        for role, names in read.items())]


def _closing_lines(report: dict) -> list[str]:
    """Every warning, then the verdict: the last lines of every summary."""
    return [f"warning: {w}" for w in report["warnings"]] + [verdict_line(report)]


def fleet_report(reports: list) -> dict:
    """One report for several aircraft on one drawing.

    Shared keys (input, checksum, units, layers) once; ``fleet`` the aircraft codes;
    ``aircraft_runs`` each aircraft's data, settings, verdict and warnings; ``routes``
    every aircraft's routes with ids ``CODE/ROUTE`` and their ``aircraft``; ``critical``
    per route the aircraft with the smallest gear margin and obstacle clearance, and per
    curve the one with the largest deviation, nose-wheel steering and exact fillet;
    ``verdict`` the worst of the aircraft's.
    """
    base = reports[0]
    out = {k: base.get(k) for k in ("dxfturn_version", "created", "input", "input_sha256", "output", "units",
                                    "metres_per_unit", "layer_template", "layers_read", "entities", "near_misses")}
    codes = [r["aircraft"]["code"] for r in reports]
    out["fleet"] = codes
    verdicts = [r["verdict"] for r in reports]
    out["verdict"] = "fail" if "fail" in verdicts else ("incomplete" if "incomplete" in verdicts else "pass")
    out["incomplete_reasons"] = list(dict.fromkeys(w for r in reports for w in r.get("incomplete_reasons", [])))
    out["failing_routes"] = [f"{c}/{rid}" for c, r in zip(codes, reports) for rid in r["failing_routes"]]
    out["aircraft_runs"] = [{k: r.get(k) for k in ("aircraft", "settings", "verdict", "failing_routes", "warnings",
                                                   "network")} for r in reports]
    out["routes"] = [{**e, "id": f"{c}/{e['id']}", "route": e["id"], "aircraft": c}
                     for c, r in zip(codes, reports) for e in r["routes"]]
    out["critical"] = _critical(out["routes"])
    out["warnings"] = list(dict.fromkeys(w for r in reports for w in r["warnings"]))
    return out


def _critical(routes) -> dict:
    """Per route and check, per curve and quantity: the aircraft that governs."""
    def worst(items, key, low=True):
        items = [(a, v) for a, v in items if v is not None and v.get(key) is not None]
        if not items:
            return None
        a, v = (min if low else max)(items, key=lambda av: av[1][key])
        return {"aircraft": a, "value": v[key], **({"station": v["station"]} if "station" in v else {})}

    # the same place for every aircraft: a route's id, a movement's own edges (movement
    # ids may differ between aircraft, whose histories have other lengths)
    groups = {}
    for e in routes:
        mv = e.get("movement")
        key = (tuple((x["edge"], x["direction"]) for x in mv["edges"] if x["role"] != "history") if mv
               else e["route"])
        groups.setdefault(key, []).append(e)
    out = {"routes": {}, "curves": {}}
    for entries in groups.values():
        rid = entries[0]["route"]
        out["routes"][rid] = {
            "gear_edge_margin": worst([(e["aircraft"], e.get("min_gear_edge_margin")) for e in entries], "value"),
            "obstacle_clearance": worst([(e["aircraft"], e.get("min_obstacle_clearance")) for e in entries], "value"),
            "violations": {e["aircraft"]: sum(1 for v in e.get("violations") or [] if v["severity"] == "violation")
                           for e in entries},
        }
        curves = {}
        for e in entries:
            for c in e.get("curves") or []:
                exact = ((c.get("fillet") or {}).get("exact") or {})
                curves.setdefault(c["index"], []).append((e["aircraft"], {
                    "lambda_max": c.get("lambda_max"), "max_nose_steering_deg": c.get("max_nose_steering_deg"),
                    "exact_fillet_area": exact.get("added_area") if exact.get("verified") else None}))
        for i, items in sorted(curves.items()):
            out["curves"][f"{rid} curve {i + 1}"] = {
                q: worst([(a, {q: v[q]}) for a, v in items], q, low=False)
                for q in ("lambda_max", "max_nose_steering_deg", "exact_fillet_area")}
    return out


def fleet_summary(report: dict, verbose: bool = False) -> str:
    """The terminal summary of a fleet run: each aircraft in a line, the fillets, one
    verdict row per aircraft and route, the critical aircraft, warnings, the verdict."""
    u = report["units"]
    lines = [f"dxfturn {report['dxfturn_version']}  {report['input']} -> {report['output']}",
             f"fleet of {len(report['fleet'])}: {', '.join(report['fleet'])}"]
    for run in report["aircraft_runs"]:
        ac, s = run["aircraft"], run["settings"]
        lines.append(f"  {ac['code']:<6} {ac['name'][:30]:<30} M {_f(s['margin'])} {u}, wingtip clearance "
                     f"{_f(s['wingtip_clearance'])} {u} ({s['standard']}, {s.get('context')}): {run['verdict'].upper()}")
    lines += aircraft_warning_lines(report)
    lines += _layers_read_lines(report)
    lines += reading_lines(report)
    if verbose:
        lines += _route_detail(report, u)
    lines += _fillet_overview(report, u)
    lines += verdict_table(report, verbose)
    crit = report["critical"]
    lines += ["", f"{'route':<14} {'critical for gear margin':<34} {'critical for obstacle clearance':<34}"]
    for rid, c in list(crit["routes"].items())[:PASSING_ROWS if not verbose else None]:
        def cell(x):
            return "-" if not x else f"{x['aircraft']} {_f(x['value'])} {u}"
        lines.append(f"{rid[:14]:<14} {cell(c['gear_edge_margin']):<34} {cell(c['obstacle_clearance']):<34}")
    if crit["curves"]:
        gov = {}
        for c in crit["curves"].values():
            if c["exact_fillet_area"]:
                gov[c["exact_fillet_area"]["aircraft"]] = gov.get(c["exact_fillet_area"]["aircraft"], 0) + 1
        if gov:
            lines.append("largest exact fillet by aircraft: " + ", ".join(f"{a} on {n} curve{'s' * (n != 1)}"
                                                                        for a, n in gov.items())
                         + " (per curve in the report, `critical.curves`)")
    lines += _closing_lines(report)
    return "\n".join(lines)


def _route_detail(report, u) -> list[str]:
    """Per route: its curves and fillets, route proofs, minima, violations and notes."""
    lines = []
    for r in report["routes"]:
        lines.append("")
        lines.append(f"route {r['id']} (handle {r['handle']}, layer {r['layer']}): length {_f(r['length'], 1)} {u}, "
                     f"max nose steering {_f(r['max_nose_steering_deg'], 1)} deg")
        if r["curves"]:
            lines.append(f"  {'curve':>5} {'station':>16} {'radius':>8} {'defl':>6} {'lambda_max':>10} "
                         f"{'beta_end':>8} {'steer':>6}")
            for c in r["curves"]:
                stn = f"{_f(c['station_start'], 1)}-{_f(c['station_end'], 1)}"
                lines.append(f"  {c['index'] + 1:>5} {stn:>16} {_f(c['radius'], 1):>8} {_f(c['deflection_deg'], 1):>6} "
                             f"{_f(c['lambda_max']):>10} {_f(c['beta_end_deg'], 1):>8} "
                             f"{_f(c['max_nose_steering_deg'], 1):>6}")
                if c["note"]:
                    lines.append(f"        {c['note']}")
                lines += _fillet_lines(c, u)
        lines += _route_proof_lines(r.get("fillet_proofs"), u)
        for key, what in (("min_gear_edge_margin", "gear edge margin"), ("min_obstacle_clearance", "obstacle clearance")):
            m = r.get(key)
            if m and m.get("value") is not None:
                where = m.get("label") or ""
                lines.append(f"  min {what} {_f(m['value'])} {u} ({where}, station {_f(m['station'], 1)}"
                             + (f", obstacle {m['obstacle']}" if m.get("obstacle") else "") + ")")
        viol = r.get("violations") or []
        if viol:
            lines.append(f"  {'kind':<9} {'part':<28} {'side':<5} {'stations':>19} {'worst':>9} {'required':>9}")
            for v in viol:
                stn = f"{_f(v['station_start'], 1)}-{_f(v['station_end'], 1)}"
                kind = v["kind"] + ("*" if v["severity"] == "warning" else "")
                lines.append(f"  {kind:<9} {v['part'][:28]:<28} {v['side']:<5} {stn:>19} "
                             f"{_f(v['worst']):>9} {_f(v['required']):>9}")
            if any(v["severity"] == "warning" for v in viol):
                lines.append(f"  * design warning (FAA: nose-wheel steering beyond {STEERING_WARNING_DEG:g} deg), "
                             "not a violation")
        n = sum(1 for v in viol if v["severity"] == "violation")
        lines.append(f"  result: {'no violations' if not n else str(n) + ' violation' + 's' * (n != 1)}")
        for n in r["notes"]:
            lines.append(f"  note: {n}")
    return lines


def _contexts(report) -> str:
    """Which context (and wingtip clearance) the routes were checked in."""
    u = report["units"]
    used = {}
    for r in report["routes"]:
        used.setdefault((r.get("context"), r.get("wingtip_clearance")), []).append(r["id"])
    if len(used) <= 1:
        s = report["settings"]
        ctx, c = next(iter(used)) if used else (s.get("context"), s["wingtip_clearance"])
        how = " (--context)" if s.get("context_from") == "--context" else ""
        return f"context {ctx}{how}, wingtip clearance {_f(c)} {u}"
    return "contexts by centerline layer: " + ", ".join(
        f"{ctx} (wingtip clearance {_f(c)} {u}) on {len(ids)} route{'s' * (len(ids) != 1)}"
        for (ctx, c), ids in used.items())


def _worst(entry, u) -> str:
    """A minimum as 'value unit at station (part)', or '-'."""
    if not entry or entry.get("value") is None:
        return "-"
    part = entry.get("label") or entry.get("part") or ""
    return f"{_f(entry['value'])} {u} at {_f(entry['station'], 1)}" + (f" ({part[:18]})" if part else "")


def verdict_table(report: dict, verbose: bool = False) -> list[str]:
    """One row per route or movement: verdict, worst gear margin and worst obstacle
    clearance (wingtips, stabiliser, fuselage: the part is named) with where,
    violations; then the totals."""
    u = report["units"]
    routes = report["routes"]
    if not routes:
        return ["", "no routes analysed"]
    rows = sorted(routes, key=lambda r: ({"fail": 0, "incomplete": 1}.get(r["verdict"], 2),
                                         (r.get("min_gear_edge_margin") or {}).get("value") or 0.0))
    shown = [r for r in rows if verbose or r["verdict"] != "pass"]
    passing = [r for r in rows if r["verdict"] == "pass"]
    if not verbose:
        shown += passing[:PASSING_ROWS]
    width = max(12, min(28, max(len(str(r["id"])) for r in shown) if shown else 12))
    lines = ["", f"{'route':<{width}} {'verdict':<10} {'worst gear margin':<40} {'worst obstacle clearance':<40} "
                 f"{'viol':>4}"]
    for r in shown:
        n = sum(1 for v in r.get("violations") or [] if v["severity"] == "violation")
        lines.append(f"{str(r['id'])[:width]:<{width}} {r['verdict'].upper():<10} "
                     f"{_worst(r.get('min_gear_edge_margin'), u):<40} "
                     f"{_worst(r.get('min_obstacle_clearance'), u):<40} {n:>4}")
    if len(shown) < len(rows):
        lines.append(f"... {len(rows) - len(shown)} more routes pass (all with -v, every one in the report)")
    fails = [r for r in routes if r["verdict"] == "fail"]
    nviol = sum(1 for r in routes for v in r.get("violations") or [] if v["severity"] == "violation")
    total = f"{len(routes)} route{'s' * (len(routes) != 1)}: {len(fails)} fail, {nviol} violations"
    worst = min((r for r in routes if (r.get("min_gear_edge_margin") or {}).get("value") is not None),
                key=lambda r: r["min_gear_edge_margin"]["value"], default=None)
    if worst is not None:
        m = worst["min_gear_edge_margin"]
        total += f"; worst gear margin {_f(m['value'])} {u} on {worst['id']} at station {_f(m['station'], 1)}"
    clear = [(r, r.get("min_obstacle_clearance")) for r in routes]
    clear = [(r, c) for r, c in clear if c and c.get("value") is not None]
    if clear:
        r, c = min(clear, key=lambda rc: rc[1]["value"])
        total += f"; worst obstacle clearance {_f(c['value'])} {u} on {r['id']} at station {_f(c['station'], 1)}"
    lines.append(total)
    return lines


def verdict_line(report: dict) -> str:
    """The run's last line: PASS, FAIL (how many) or INCOMPLETE (why)."""
    v = report["verdict"]
    if v == "fail":
        n = len(report.get("failing_routes") or [])
        return f"VERDICT: FAIL - {n} route{'s' * (n != 1)} with violations"
    if v == "incomplete":
        reasons = report.get("incomplete_reasons") or []
        return (f"VERDICT: INCOMPLETE - not everything could be checked ({len(reasons)} reason"
                f"{'s' * (len(reasons) != 1)}): " + "; ".join(reasons[:3]) + (" ..." if len(reasons) > 3 else ""))
    return "VERDICT: PASS - no violations"


def _fillet_overview(report: dict, u) -> list[str]:
    """Per fillet method: curves proposed, verified, short, not applicable (with why),
    and the pavement added; route proofs in one line."""
    per = {}
    for r in report["routes"]:
        for c in r.get("curves") or []:
            f = c.get("fillet") or {}
            for key, p in f.items():
                if not isinstance(p, dict) or "verified" not in p:
                    continue
                d = per.setdefault(key, {"n": 0, "ok": 0, "short": 0, "na": [], "area": 0.0})
                d["n"] += 1
                if p.get("applies") is False:
                    d["na"].append((r["id"], c["index"], p.get("not_applicable")))
                elif p["verified"]:
                    d["ok"] += 1
                    d["area"] += p.get("added_area") or 0.0
                elif p["verified"] is False:
                    d["short"] += 1
    if not per:
        return []
    lines = ["", "fillet proposals (per curve; -v for the figures, the report for everything):"]
    for key, d in per.items():
        proofs = [r["fillet_proofs"][key] for r in report["routes"] if key in (r.get("fillet_proofs") or {})]
        route = (f"; route proofs {sum(1 for p in proofs if p['verified'])} of {len(proofs)} verified"
                 if proofs else "")
        lines.append(f"  {key:<15} {d['n']} curves: {d['ok']} verified (+{_f(d['area'], 0)} {u}2), {d['short']} short, "
                     f"{len(d['na'])} not applicable{route}")
        for rid, idx, why in d["na"][:5]:
            lines.append(f"    not applicable on {rid} curve {idx + 1}: {why}")
        if len(d["na"]) > 5:
            lines.append(f"    ... {len(d['na']) - 5} more not applicable (see the report)")
    return lines


# -- the fillet calculator ---------------------------------------------------------------

def calculator_entry(result: dict) -> dict:
    """A :func:`dxfturn.fillet.calculate` result as plain data (metres and degrees).

    One block per method, named like the methods (and the drawing report's fillet
    keys): its handbook quantities and its ``proposal`` with the proof; ``outer`` for
    the outer side, ``route`` for the proofs of the whole turn, ``definitions``.
    Lengths and areas are in the units the figures were given in (``units``; metres or
    feet), angles in degrees.
    """
    from dxfturn.units import parse_units

    unit = parse_units(result["inputs"].get("units") or "m")
    scale = Scale(metres_per_unit=unit.metres, units=unit.name)
    q = result["quantities"]
    out = {k: result[k] for k in ("inputs", "aircraft", "margin_source", "notes")}
    out["motion"] = q["motion"]
    out["definitions"] = {
        "added_area": "fillet area outside the reference taxiway: straight strips of width X on the entry "
                      "and exit straights and the arc strip of width X (inner edge radius R - X/2)",
        "margin": "smallest distance from any outer main wheel edge (every leg, both sides) to the pavement "
                  "edge over the curve and its exit, by re-sweeping",
        "verified": f"min_margin >= M - {TOLERANCE * 1000:g} mm, per curve and over the whole turn",
    }
    for key in result["methods"]:
        if key == "exact":
            out["exact"] = {"lambda_max": q["motion"]["lambda_max"], "beta_max_deg": q["motion"]["beta_max_deg"]}
        elif key == "icao-composite" and "composite" in q:
            out[key] = {**q["composite"], "lambda_max": q["icao"]["lambda_max"], "r": q["icao"]["r"],
                        "l": q["icao"]["l"]}
        elif key in q:
            out[key] = dict(q[key])
    if "faa" in result["methods"]:
        out["tdg_table"] = q.get("tdg_table")
    for p in result["proposals"]:
        out.setdefault("outer" if p.side == "outer" else p.method, {})["proposal"] = proposal_entry(p, scale)
    if result["route"]:
        out["route"] = {m: route_proof_entry(rp, scale) for m, rp in result["route"].items()}
    # everything in the units the figures were given in (the proposals already are)
    for key in ["inputs", "margin_source", "motion", *result["methods"]]:
        if isinstance(out.get(key), dict):
            out[key] = {k: v for k, v in _quantities({k: v for k, v in out[key].items() if k != "proposal"},
                                                      scale).items()} | (
                {"proposal": out[key]["proposal"]} if "proposal" in out[key] else {})
    out["aircraft"] = {k: (scale.length(v) if k in ("datum_length", "main_gear_width", "nose_gear_to_main_gear",
                                                    "wingspan") else v) for k, v in out["aircraft"].items()}
    out["units"] = unit.name
    for k in ("_proposals", "_context"):
        if k in result:
            out[k] = result[k]
    return _plain(out)


def _plain(obj):
    if isinstance(obj, dict):
        return {k: (v if k.startswith("_") else _plain(v)) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    return obj


def _fmt(v, nd=2):
    """A table cell."""
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)):
        return f"{v:.{nd}f}"
    return str(v)


def calculator_table(result: dict) -> str:
    """A plain-text table of a :func:`calculator_entry` for the terminal."""
    inp, ac = result["inputs"], result["aircraft"]
    u = result.get("units", "m")
    lines = [f"{ac['name']}: {inp['direction']} turn {inp['angle_deg']:g} deg, R {inp['radius']:.2f} {u}, "
             f"taxiway {inp['width']:.2f} {u}, M {inp['margin']:.2f} {u}, guide {inp['guide']} "
             f"(d {ac['datum_length']:.3f} {u}, T {ac['main_gear_width']:.3f} {u})"]
    src = result["margin_source"].get("provenance", {})
    lines.append(f"  margin M from: {src.get('source', src.get('rule', '?'))} {src.get('row', '')}".rstrip())
    mo = result["motion"]
    lines.append(f"  exact motion: lambda_max {mo['lambda_max']:.3f} {u} ({mo['lambda_max_after_curve_end']:.1f} {u} "
                 f"after the curve end), beta at curve end {mo['beta_max_deg']:.2f} deg, max nose steering "
                 f"{mo['max_nose_steering_deg']:.1f} deg")
    rows = []
    if "icao" in result and "r" in result["icao"]:
        i = result["icao"]
        rows += [("ICAO arc-and-tangent", ""), (f"  lambda_max ({u})", _fmt(i["lambda_max"], 3)),
                 (f"  r ({u})", _fmt(i["r"])), (f"  lambda allowed ({u})", _fmt(i["lambda_allowed"], 3)),
                 ("  beta_max (deg)", _fmt(i["beta_max_deg"])),
                 ("  beta residual (deg)", _fmt(i["beta_residual_deg"], 3)),
                 (f"  F ({u})", _fmt(i["F"])), (f"  l ({u})", _fmt(i["l"]))]
        if not i["feasible"]:
            rows.append((f"  required width ({u})", _fmt(i["required_width"])))
    if "icao-composite" in result and "l1" in result["icao-composite"]:
        c = result["icao-composite"]
        rows += [("ICAO composite", ""), (f"  M1 ({u})", _fmt(c["m1"])),
                 (f"  lambda allowed M1 ({u})", _fmt(c["lambda_allowed_m1"], 3)),
                 ("  beta residual M1 (deg)", _fmt(c["beta_residual_m1_deg"])),
                 (f"  intermediate point l1 ({u})", _fmt(c["l1"])), (f"  offset M - M1 ({u})", _fmt(c["offset"]))]
    if "faa" in result and "A_max_deg" in result["faa"]:
        f = result["faa"]
        rows += [("FAA analytic (1989)", ""), ("  A_max (deg)", _fmt(f["A_max_deg"])),
                 ("  B_max (deg)", _fmt(f["B_max_deg"])), ("  A_t (deg)", _fmt(f["A_t_deg"])),
                 (f"  F fillet radius ({u})", _fmt(f["F"])), (f"  L lead-in ({u})", _fmt(f["L"]))]
    if "exact" in result and "proposal" in result["exact"]:
        e = result["exact"]["proposal"]
        rows += [("Exact fillet", ""), (f"  arc radius ({u})", _fmt(e.get("r"))),
                 (f"  tangent start, entry ({u})", _fmt(e.get("l_entry"))),
                 (f"  tangent start, exit ({u})", _fmt(e.get("l_exit"))),
                 (f"  envelope area ({u}2)", _fmt(e.get("envelope_added_area"), 1))]
    width = max(len(a) for a, _ in rows) if rows else 0
    lines += [f"  {a.ljust(width)}  {b}" for a, b in rows]
    proofs = []
    for key, label in (("icao", "icao"), ("icao-composite", "icao-composite"), ("faa", "faa"),
                       ("exact", "exact"), ("outer", "outer side")):
        p = result.get(key, {}).get("proposal")
        if p is None:
            continue
        mm = "-" if p["min_margin"] is None else f"{p['min_margin']:.3f}"
        if p.get("applies") is False:
            proofs.append(f"  {label:15s} not applicable: {p['not_applicable']}")
            continue
        v = {True: "verified", False: "SHORT", None: "not proved"}[p["verified"]]
        proofs.append(f"  {label:15s} {v:10s} min margin {mm:>7s} {u}  added {_f(p['added_area'], 1):>8s} {u}2")
        if p["correction"]:
            proofs.append(f"  {'':15s} correction: {p['correction']['description']}")
    if proofs:
        lines.append("  proof (re-sweep):")
        lines += proofs
    tdg = result.get("tdg_table")
    if tdg and "values_ft" in tdg:
        vals = ", ".join(f"{k} {v:g}" for k, v in tdg["values_ft"].items() if v is not None)
        lines.append(f"  FAA 13A TDG {tdg['table_group']} table, Delta {tdg['table_deflection_deg']} deg "
                     f"(table values, ft): {vals}")
    notes = list(result.get("notes", []))
    for key in ("icao", "faa"):
        notes += result.get(key, {}).get("notes", []) if key == "icao" else result.get(key, {}).get("warnings", [])
    for n in dict.fromkeys(notes):
        lines.append(f"  note: {n}")
    return "\n".join(lines)


# -- the network ---------------------------------------------------------------------------

def network_entry(net, routes, report, groups=(), drawing=None) -> dict:
    """The ``network`` object: counts, snaps, kinks, dead ends, and violations by place.

    Each violation place (kind, part, side, worst point to the metre) is listed once,
    with every movement that causes it.
    """
    places = {}
    for r in report["routes"]:
        for v in r["violations"]:
            if v["severity"] != "violation":
                continue
            key = (v["kind"], v["part"], v["side"], round(v["x"]), round(v["y"]))
            p = places.setdefault(key, {"kind": v["kind"], "part": v["part"], "side": v["side"], "x": v["x"],
                                        "y": v["y"], "worst": v["worst"], "movements": []})
            if v["worst"] < p["worst"]:
                p.update(worst=v["worst"], x=v["x"], y=v["y"])
            p["movements"].append(r["id"])
    mv = {r.id: r.movement for r in routes if r.movement is not None}
    return {
        **net.counts(),
        "movements": len(mv),
        "snaps_over_1cm": [{"node": n, "gap_m": round(g, 4), "routes": rs} for n, g, rs in net.snaps if g > 0.01],
        "near_misses": [{"gap_m": round(g, 4), "route": r,
                         **dict(zip(("x", "y"), Scale(drawing).xy(*p) if drawing is not None else p))}
                        for p, g, r in net.near_misses],
        "kinks": [{"node": n, "from_edge": a, "to_edge": b, "turn_deg": round(t, 2)} for n, a, b, t in net.kinks],
        "dead_ends": [dict(zip(("node", "x", "y"), (n.id, *Scale(drawing).xy(*n.xy)))) if drawing is not None
                      else {"node": n.id} for n in net.nodes.values() if n.kind == "dead end"],
        "violation_places": list(places.values()),
        "curves": [curve_group_entry(g, Scale(drawing)) for g in groups],
    }


def curve_group_entry(g, scale: Scale) -> dict:
    """A curve of the network: the movements over it and the worst one per side."""
    x, y = scale.xy(*g.xy)
    sides = {}
    for r, c in g.members:
        best = sides.get(c.direction)
        if best is None or c.lambda_max > best[1].lambda_max:
            sides[c.direction] = (r, c)
    return {"x": x, "y": y, "radius": scale.length(g.worst[1].radius),
            "deflection_deg": _deg(g.worst[1].deflection_deg),
            "movements": [r.route.id for r, _ in g.members],
            "worst": {side: {"movement": r.route.id, "lambda_max": scale.length(c.lambda_max),
                             "lambda_max_station": scale.length(c.lambda_max_station)}
                      for side, (r, c) in sides.items()},
            "fillets_in": g.worst[0].route.id}
