"""The report and the terminal summary of a fleet run (several aircraft, one drawing).

Per-aircraft reports in, one report out (:func:`fleet_report`); that report in, text
out (:func:`fleet_summary`).
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from dxfturn.present.lines import (PASSING_ROWS, aircraft_warning_lines, closing_lines, fillet_overview,
                                   layers_read_lines, reading_lines, route_detail, verdict_table)
from collections.abc import Sequence

from dxfturn.present.verdicts import RunVerdict
from dxfturn.present.wording import counted, fixed, verdict, verdict_word

if TYPE_CHECKING:
    from collections.abc import Iterable


def fleet_report(reports: list[dict], verdicts: Sequence[RunVerdict]) -> dict:
    """One report for several aircraft on one drawing.

    Shared keys (input, checksum, units, layers) once; ``fleet`` the aircraft codes;
    ``aircraft_runs`` each aircraft's data, settings, verdict and warnings; ``routes``
    every aircraft's routes with ids ``CODE/ROUTE`` and their ``aircraft``; ``critical``
    per route the aircraft with the smallest gear margin and obstacle clearance, and per
    curve the one with the largest deviation, nose-wheel steering and exact fillet;
    ``verdict`` the worst of the aircraft's.

    ``reports`` are the aircraft's reports, ``verdicts`` their verdicts (from their
    typed results, :func:`dxfturn.present.verdicts.run_verdict`), in the same order.
    """
    base = reports[0]
    out = {k: base.get(k) for k in ("dxfturn_version", "created", "input", "input_sha256", "output", "units",
                                    "metres_per_unit", "layer_template", "layers_read", "entities", "near_misses")}
    codes = [r["aircraft"]["code"] for r in reports]
    out["fleet"] = codes
    # fail when any aircraft fails, else incomplete when any is: the rule over the fleet
    reasons = list(dict.fromkeys(w for rv in verdicts for w in rv.incomplete))
    out["verdict"] = verdict(sum(len(rv.failing) for rv in verdicts), reasons)
    out["incomplete_reasons"] = reasons
    out["failing_routes"] = [f"{c}/{rid}" for c, rv in zip(codes, verdicts) for rid in rv.failing]
    out["aircraft_runs"] = [{"aircraft": r.get("aircraft"), "settings": r.get("settings"), "verdict": rv.verdict,
                             "failing_routes": list(rv.failing), "warnings": r.get("warnings"),
                             "network": r.get("network")} for r, rv in zip(reports, verdicts)]
    out["routes"] = [{**e, "id": f"{c}/{e['id']}", "route": e["id"], "aircraft": c}
                     for c, r in zip(codes, reports) for e in r["routes"]]
    out["critical"] = _critical(out["routes"])
    out["warnings"] = list(dict.fromkeys(w for r in reports for w in r["warnings"]))
    return out


def _critical(routes: Sequence[dict]) -> dict:
    """Per route and check, per curve and quantity: the aircraft that governs."""
    def worst(items: Iterable[tuple[str, dict | None]], key: str, low: bool = True) -> dict | None:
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
        lines.append(f"  {ac['code']:<6} {ac['name'][:30]:<30} M {fixed(s['margin'])} {u}, wingtip clearance "
                     f"{fixed(s['wingtip_clearance'])} {u} ({s['standard']}, {s.get('context')}): {verdict_word(run['verdict'])}")
    lines += aircraft_warning_lines(report)
    lines += layers_read_lines(report)
    lines += reading_lines(report)
    if verbose:
        lines += route_detail(report, u)
    lines += fillet_overview(report, u)
    lines += verdict_table(report, verbose)
    crit = report["critical"]
    lines += ["", f"{'route':<14} {'critical for gear margin':<34} {'critical for obstacle clearance':<34}"]
    for rid, c in list(crit["routes"].items())[:PASSING_ROWS if not verbose else None]:
        def cell(x: dict | None) -> str:
            return "-" if not x else f"{x['aircraft']} {fixed(x['value'])} {u}"
        lines.append(f"{rid[:14]:<14} {cell(c['gear_edge_margin']):<34} {cell(c['obstacle_clearance']):<34}")
    if crit["curves"]:
        gov = {}
        for c in crit["curves"].values():
            if c["exact_fillet_area"]:
                gov[c["exact_fillet_area"]["aircraft"]] = gov.get(c["exact_fillet_area"]["aircraft"], 0) + 1
        if gov:
            lines.append("largest exact fillet by aircraft: " + ", ".join(f"{a} on {counted(n, 'curve')}"
                                                                        for a, n in gov.items())
                         + " (per curve in the report, `critical.curves`)")
    lines += closing_lines(report)
    return "\n".join(lines)
