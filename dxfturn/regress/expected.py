"""What a designer signs off on: the expected results of a run, made from its report.

The modules of :mod:`dxfturn.regress`: this one (the file's content, and the helpers
its readers share), :mod:`~dxfturn.regress.structure` (what a file must hold),
:mod:`~dxfturn.regress.recorded` (the options it records), :mod:`~dxfturn.regress.store`
(saving and loading), :mod:`~dxfturn.regress.moved` (comparing: what moved) and
:mod:`~dxfturn.regress.cases` (the cases file of the regression suite).

Regression checks of a drawing: what a designer signed off on, and what moved since.

``dxfturn run IN.dxf ... --save-expected expected.json`` keeps the numbers of a run
(:func:`expected_from_report`); ``dxfturn check IN.dxf --expect expected.json`` runs
the analysis again with the options the file records and lists every number that
moved beyond the file's tolerances (:func:`compare`).

The expected file (schema ``"dxfturn_expected": 1``) is JSON with sorted keys, values
rounded to a tenth of their tolerance and no time stamp, so that saving it twice from
the same drawing and code gives the same bytes:

``inputs`` (information, never compared)
    ``drawing`` (file name), ``drawing_sha256``, ``aircraft`` (codes; one per run
    today), ``aircraft_file`` (only for an aircraft file outside the library),
    ``dxfturn_version``, and ``options``: every :class:`dxfturn.pipeline.Options`
    field that can change a result (all of them but the drawing-only
    ``snapshot_every`` and ``envelope``), as given, in the drawing's units; and
    ``entities``: one fingerprint per entity of the role layers read, so that a check
    says which input entities moved, changed, were added or removed
    (:mod:`dxfturn.regress.entities`; a file without it still loads).
``tolerances``
    In the drawing's units (``units``): ``length`` 1 mm, ``station`` 0.05 m, ``area``
    0.05 m2, ``angle_deg`` 0.01 degree. The results are closed forms evaluated to
    1e-6 and repeat to far below these on the same inputs, so anything beyond them is a
    real change: 1 mm is a fifth of the 5 mm tolerance that decides every check
    (:data:`dxfturn.rules.criteria.TOLERANCE`), so no move that could flip a check on its own
    passes unseen. A station only locates a worst point or the end of a stretch, and
    the worst point of a nearly flat margin slides along the route for sub-millimetre
    changes of its value, hence 5 cm. Fillet areas are printed to 0.01 and 0.05 m2 is
    a 1 mm strip along a 50 m edge. 0.01 degree of nose steering is 3.5 mm sideways
    over a 20 m wheelbase. A designer may edit these numbers, from 0 to
    :data:`TOLERANCE_CAP` times the default; :func:`compare` uses the file's own.
``results`` (compared)
    ``units``, the run's ``verdict`` when the report has one, and ``routes`` keyed by
    a stable id: for a route its entity handles (``33``, ``33+34``, ``reversed``
    appended for the other direction), for a network movement its edges in travel
    order (handles, ``>`` as drawn or ``<`` reversed, approach edges in brackets, the
    edge it turns onto after ``=>``), never the position in the report. Per route:
    ``id`` (the report's name, information only), ``verdict`` when present,
    ``violation_count`` and ``violations`` (kind, part, side, obstacle, station
    range, worst value; ``place``, its place's name, information only), ``worst_gear_margin`` and ``worst_clearance`` (value,
    station, part; the clearance is the smallest of every part to every obstacle,
    the wingtips' usually), the largest nose steering angle and its station,
    ``fillet_proofs`` per method (verified, min margin, shortfalls, patch area), and
    ``curves`` keyed by their index along the route: station, radius, lambda_max and,
    per fillet method, what the designer builds (verified or valid, r, l, F, L,
    l_entry, l_exit, min margin, added and missing area, a correction's kind and area).

Numbers are compared by their key: ``*station*`` with the station tolerance,
``*area*`` with the area one, ``*_deg`` with the angle one, counts exactly, every
other number as a length; text, flags and None must be equal. A value that the
expected file does not hold is not compared, so a file saved by an older dxfturn keeps
working while reports grow; but a route, curve, fillet method or violation that is
new or gone is a move. Violations are matched within their kind, part and side by
overlapping station ranges.
"""
from __future__ import annotations

import json
import math
from dataclasses import fields
from pathlib import Path
from typing import TYPE_CHECKING

from dxfturn.regress.entities import fingerprints
from dxfturn.resources import aircraft_dir

if TYPE_CHECKING:
    from collections.abc import Iterable, Sequence
    from dxfturn.pipeline.options import Options
    from dxfturn.rules.aircraft import Aircraft

SCHEMA = 1
#: Tolerances in metres (areas in m2, angles in degrees); see the module docstring.
TOLERANCES_M = {"length": 0.001, "station": 0.05, "area": 0.05, "angle_deg": 0.01}
#: Options that only change what is drawn, never a number of the report.
DRAWING_ONLY = ("snapshot_every", "envelope", "label", "jobs", "cache", "draw")   # jobs, cache: nothing at all
#: Keyed collections: an entry new or gone is a move.
COLLECTIONS = ("routes", "curves", "methods", "fillet_proofs")
COUNTS = ("violation_count", "shortfalls")
INFORMATION = ("id", "name", "place")
FILLET_FIELDS = ("verified", "feasible", "r", "l", "F", "L", "l_entry", "l_exit", "min_margin",
                 "added_area", "missing_area")


def as_text(v: object) -> str:
    """A value as a move prints it: objects and lists as sorted JSON."""
    return json.dumps(v, sort_keys=True) if isinstance(v, (dict, list)) else str(v)


def is_number(v: object) -> bool:
    """A number of the results (a flag is not one)."""
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def tolerances(metres_per_unit: float, units: str) -> dict:
    """The default tolerances in a drawing's units (see the module docstring)."""
    per_metre = 1.0 / metres_per_unit     # units per metre (k is metres per unit everywhere)
    return {"units": units, "length": TOLERANCES_M["length"] * per_metre,
            "station": TOLERANCES_M["station"] * per_metre, "area": TOLERANCES_M["area"] * per_metre * per_metre,
            "angle_deg": TOLERANCES_M["angle_deg"]}


def kind_of(key: str) -> str:
    """Which tolerance compares the number under ``key`` (``count``: exactly)."""
    if key in COUNTS:
        return "count"
    if "station" in key:
        return "station"
    if "area" in key:
        return "area"
    return "angle_deg" if key.endswith("_deg") else "length"


class _Rounder:
    """Rounds each number to a tenth of its tolerance, so that saved files are stable."""

    def __init__(self, tol: dict):
        self.digits = {kind: max(0, math.ceil(-math.log10(tol[kind] / 10.0)))
                       for kind in ("length", "station", "area", "angle_deg")}

    def __call__(self, key: str, value: object) -> object:
        if not is_number(value) or kind_of(key) == "count":
            return value
        if not math.isfinite(value):
            return None
        return round(float(value), self.digits[kind_of(key)])

    def pick(self, entry: dict | None, keys: Iterable[str]) -> dict:
        entry = entry or {}
        return {k: self(k, entry[k]) for k in keys if k in entry}


# -- what a designer signs off on -----------------------------------------------------

def expected_from_report(report: dict, options: Options | dict | None,
                         aircraft: str | Path | Aircraft | Sequence[str | Path | Aircraft],
                         entities: bool = True) -> dict:
    """The expected file's content for a run.

    Parameters
    ----------
    report : dict
        The run's JSON report (:meth:`dxfturn.pipeline.Result.report`), with or
        without ``verdict`` keys.
    options : dxfturn.pipeline.Options or dict
        The options of the run (a dict as the expected file holds them is fine).
    aircraft : str, Path, Aircraft or list
        The aircraft as given to the run (a code, a file or the loaded aircraft).
    entities : bool
        Record the fingerprints of the input entities (read from the report's drawing).

    Returns
    -------
    dict
        The versioned, JSON-ready expected content (see the module docstring).
    """
    units, k = report.get("units", "m"), float(report.get("metres_per_unit", 1.0))
    tol = tolerances(k, units)
    rnd = _Rounder(tol)
    code = (report.get("aircraft") or {}).get("code")
    inputs = {"drawing": Path(str(report.get("input", ""))).name or None,
              "drawing_sha256": report.get("input_sha256"),
              "aircraft": [code] if code else [],
              "aircraft_file": _aircraft_file(aircraft),
              "dxfturn_version": report.get("dxfturn_version"),
              "options": _recorded_options(options)}
    if entities and (prints := fingerprints(report)) is not None:
        inputs["entities"] = prints
    return {"dxfturn_expected": SCHEMA, "inputs": inputs, "tolerances": tol, "results": results_of(report, rnd)}


def results_of(report: dict, rnd: _Rounder | None = None) -> dict:
    """The ``results`` of an expected file made from a report (see the module)."""
    if rnd is None:
        rnd = _Rounder(tolerances(float(report.get("metres_per_unit", 1.0)), report.get("units", "m")))
    places = (report.get("network") or {}).get("violation_places") or []
    routes = {}
    for entry in report.get("routes", []):
        key = route_key(entry)
        n = 2
        while key in routes:         # two routes alike in every handle: keep both, in report order
            key, n = f"{route_key(entry)} #{n}", n + 1
        routes[key] = _route(entry, rnd, places)
    results = {"units": report.get("units", "m"), "routes": routes}
    if "verdict" in report:
        results["verdict"] = report["verdict"]
    return results


def route_key(entry: dict) -> str:
    """A route's id that numbering does not change: its handles, or a movement's edges."""
    mv = entry.get("movement")
    if mv and mv.get("edges"):
        parts = []
        for e in mv["edges"]:
            text = "+".join(e.get("handles") or [str(e.get("edge"))]) + (">" if e.get("direction") == "as drawn"
                                                                           else "<")
            role = e.get("role")
            parts.append(f"({text})" if role == "history" else f"=> {text}" if role == "out" else text)
        return " ".join(parts)
    handles = "+".join(entry.get("handles") or [str(entry.get("handle") or entry.get("id"))])
    return handles + (" reversed" if entry.get("direction") == "reversed" else "")


def _route(entry: dict, rnd: _Rounder, places: Sequence[dict] = ()) -> dict:
    out = {"id": entry.get("id"), "violation_count": len(entry.get("violations") or []),
           **({"name": entry["name"]} if entry.get("name") else {}),
           "violations": sorted((_violation(v, rnd, place_of(v, entry, places))
                                 for v in entry.get("violations") or []),
                                key=lambda v: (v["kind"], v["part"], v["side"], v.get("station_start") or 0.0)),
           "curves": {str(c.get("index", n)): _curve(c, rnd) for n, c in enumerate(entry.get("curves") or [])},
           **rnd.pick(entry, ("max_nose_steering_deg", "max_nose_steering_station"))}
    if "verdict" in entry:
        out["verdict"] = entry["verdict"]
    for name, key in (("worst_gear_margin", "min_gear_edge_margin"), ("worst_clearance", "min_obstacle_clearance")):
        m = entry.get(key)
        out[name] = None
        if m and m.get("value") is not None:
            out[name] = {**rnd.pick(m, ("value", "station")), "part": m.get("label") or m.get("part"),
                         **({"obstacle": m["obstacle"]} if m.get("obstacle") is not None else {})}
    proofs = entry.get("fillet_proofs")
    if proofs:
        out["fillet_proofs"] = {m: {**rnd.pick(p, ("verified", "min_margin", "route_patches_area")),
                                    "shortfalls": len(p.get("shortfalls") or [])} for m, p in proofs.items()}
    return out


def place_of(v: dict, entry: dict, places: Sequence[dict]) -> str | None:
    """The name of a violation's place: the report's place of its kind, part and side
    that its route causes, nearest its worst point; when the report names no place (a
    run of pieces), the piece's own name and the coordinates."""
    x, y = v.get("x"), v.get("y")
    if not (is_number(x) and is_number(y)):
        return None
    same = [p for p in places if (p.get("kind"), p.get("part"), p.get("side")) == (v.get("kind"), v.get("part"),
                                                                                  v.get("side"))
            and p.get("name") and is_number(p.get("x")) and is_number(p.get("y"))]
    mine = [p for p in same if entry.get("id") in (p.get("movements") or [])]
    best = min(mine, key=lambda p: math.hypot(p["x"] - x, p["y"] - y), default=None)
    if best is not None:
        return best["name"]
    # a piece is one named centerline: its violations are on it
    on = next(iter(entry.get("name_sources") or {}), None) if not entry.get("movement") else None
    return (f"on {on}, " if on else "") + f"x {x:.1f} y {y:.1f}"


def _violation(v: dict, rnd: _Rounder, place: str | None = None) -> dict:
    out = {"kind": v.get("kind"), "part": v.get("part") or "", "side": v.get("side") or "",
           **rnd.pick(v, ("station_start", "station_end", "severity")),
           **({"place": place} if place else {})}
    # a steering violation's worst value is an angle
    worst = "worst_deg" if v.get("worst_unit") == "deg" else "worst"
    out[worst] = rnd(worst, v.get("worst"))
    if v.get("obstacle") is not None:
        out["obstacle"] = v["obstacle"]
    return out


def _curve(c: dict, rnd: _Rounder) -> dict:
    out = rnd.pick(c, ("station_start", "radius", "lambda_max", "lambda_max_station"))
    f = c.get("fillet") or {}
    methods = {key: _proposal(p, rnd) for key, p in f.items() if isinstance(p, dict) and "method" in p}
    if methods or "taxiway_width" in f:
        out["fillet"] = {**rnd.pick(f, ("taxiway_width", "design_radius")), "methods": methods}
    return out


def _proposal(p: dict, rnd: _Rounder) -> dict:
    keys = FILLET_FIELDS + tuple(sorted(k for k in p if k.startswith("valid")))
    out = rnd.pick(p, keys)
    corr = p.get("correction")
    if corr:
        out["correction"] = {"kind": corr.get("kind"), **rnd.pick(corr, ("verified", "min_margin", "added_area"))}
    return out


def _aircraft_file(aircraft: str | Path | Aircraft | Sequence[str | Path | Aircraft]) -> str | None:
    """The aircraft file when it is not one of the library's (which its code finds)."""
    if isinstance(aircraft, (list, tuple)):
        aircraft = aircraft[0] if len(aircraft) == 1 else None
    path = getattr(aircraft, "path", None)
    if path is None and isinstance(aircraft, (str, Path)):
        p = Path(str(aircraft))
        path = p if (str(aircraft).lower().endswith(".toml") or p.is_file()) else None
    if not path:
        return None
    path = Path(path).resolve()
    return None if path.parent == aircraft_dir().resolve() else str(path)


def _recorded_options(options: Options | dict | None) -> dict:
    from dxfturn.pipeline import Options

    given = dict(options) if isinstance(options, dict) else vars(options or Options())
    names = [f.name for f in fields(Options) if f.name not in DRAWING_ONLY]
    defaults = vars(Options())
    return {n: plain(given.get(n, defaults[n])) for n in names}


def plain(v: object) -> object:
    """Tuples as lists, all the way down (the JSON form of an option)."""
    return [plain(x) for x in v] if isinstance(v, (list, tuple)) else v
