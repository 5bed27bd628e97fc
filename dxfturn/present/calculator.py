"""The fillet calculator's result as plain data and as a terminal table.

A :func:`dxfturn.fillets.fillet.calculate` result in, plain data in the units the
figures were given in out (:func:`calculator_entry`); that in, text out
(:func:`calculator_table`).
"""
from __future__ import annotations

import numpy as np

from dxfturn.present.entries import proposal_entry, route_proof_entry
from dxfturn.present.scale import Scale, quantities
from dxfturn.present.wording import fixed, proof_word
from dxfturn.rules.criteria import TOLERANCE
from dxfturn.units import parse_units


def calculator_entry(result: dict) -> dict:
    """A :func:`dxfturn.fillets.calculator.calculate` result as plain data (metres and degrees).

    One block per method, named like the methods (and the drawing report's fillet
    keys): its handbook quantities and its ``proposal`` with the proof; ``outer`` for
    the outer side, ``route`` for the proofs of the whole turn, ``definitions``.
    Lengths and areas are in the units the figures were given in (``units``; metres or
    feet), angles in degrees.
    """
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
            out[key] = {k: v for k, v in quantities({k: v for k, v in out[key].items() if k != "proposal"},
                                                      scale).items()} | (
                {"proposal": out[key]["proposal"]} if "proposal" in out[key] else {})
    out["aircraft"] = {k: (scale.length(v) if k in ("datum_length", "main_gear_width", "nose_gear_to_main_gear",
                                                    "wingspan") else v) for k, v in out["aircraft"].items()}
    out["units"] = unit.name
    for k in ("_proposals", "_context"):
        if k in result:
            out[k] = result[k]
    return _plain(out)


def _plain(obj: object) -> object:
    if isinstance(obj, dict):
        return {k: (v if k.startswith("_") else _plain(v)) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    return obj


def _fmt(v: object, nd: int = 2) -> str:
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
        v = proof_word(p["verified"])
        proofs.append(f"  {label:15s} {v:10s} min margin {mm:>7s} {u}  added {fixed(p['added_area'], 1):>8s} {u}2")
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
