"""Regression checks of a drawing: what a designer signed off on, and what moved since.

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
    ``snapshot_every`` and ``envelope``), as given, in the drawing's units.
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
    range, worst value), ``worst_gear_margin`` and ``worst_clearance`` (value,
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
from dataclasses import dataclass, fields, replace
from pathlib import Path

from dxfturn.errors import DxfturnError
from dxfturn.rules.aircraft import Aircraft

SCHEMA = 1
#: Tolerances in metres (areas in m2, angles in degrees); see the module docstring.
TOLERANCES_M = {"length": 0.001, "station": 0.05, "area": 0.05, "angle_deg": 0.01}
#: Options that only change what is drawn, never a number of the report.
DRAWING_ONLY = ("snapshot_every", "envelope", "jobs")   # jobs changes nothing at all
#: Keyed collections: an entry new or gone is a move.
COLLECTIONS = ("routes", "curves", "methods", "fillet_proofs")
COUNTS = ("violation_count", "shortfalls")
INFORMATION = ("id",)
FILLET_FIELDS = ("verified", "feasible", "r", "l", "F", "L", "l_entry", "l_exit", "min_margin",
                 "added_area", "missing_area")


@dataclass(frozen=True)
class Moved:
    """One number (or entry) that moved.

    Attributes
    ----------
    route : str or None
        The route's stable id (None for the run as a whole).
    what : str
        What moved, e.g. ``"curve 0: fillet exact: added_area"``.
    was, now :
        The expected and the new value; None for an entry that is new or gone.
    change : str
        ``moved``, ``new`` or ``gone``.
    station : float, optional
        Where along the route, drawing units.
    tolerance : float, optional
        The tolerance the move exceeded.
    unit : str
        Unit of the values (drawing units, their square, ``deg``).
    name : str
        The report's name of the route (``R1``, ``M7``), for orientation.
    """

    route: str | None
    what: str
    was: object
    now: object
    change: str = "moved"
    station: float | None = None
    tolerance: float | None = None
    unit: str = ""
    name: str = ""

    def __str__(self) -> str:
        where = "run" if self.route is None else f"route {self.route}" + (f" [{self.name}]" if self.name else "")
        if self.station is not None:
            where += f" at station {self.station:.2f}"
        if self.change == "new":
            return f"{where}: new {self.what}: {_text(self.now)}"
        if self.change == "gone":
            return f"{where}: {self.what} gone (was {_text(self.was)})"
        text = f"{where}: {self.what} moved {_text(self.was)} -> {_text(self.now)}"
        if _number(self.was) and _number(self.now):
            text += f" {self.unit} (by {self.now - self.was:+.6g}, tolerance {self.tolerance:g})"
        return text


def _text(v) -> str:
    return json.dumps(v, sort_keys=True) if isinstance(v, (dict, list)) else str(v)


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def tolerances(metres_per_unit: float, units: str) -> dict:
    """The default tolerances in a drawing's units (see the module docstring)."""
    k = 1.0 / metres_per_unit
    return {"units": units, "length": TOLERANCES_M["length"] * k, "station": TOLERANCES_M["station"] * k,
            "area": TOLERANCES_M["area"] * k * k, "angle_deg": TOLERANCES_M["angle_deg"]}


def _kind(key: str) -> str:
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

    def __call__(self, key, value):
        if not _number(value) or _kind(key) == "count":
            return value
        if not math.isfinite(value):
            return None
        return round(float(value), self.digits[_kind(key)])

    def pick(self, entry: dict | None, keys) -> dict:
        entry = entry or {}
        return {k: self(k, entry[k]) for k in keys if k in entry}


# -- what a designer signs off on -----------------------------------------------------

def expected_from_report(report: dict, options, aircraft) -> dict:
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
    routes = {}
    for entry in report.get("routes", []):
        key = route_key(entry)
        n = 2
        while key in routes:         # two routes alike in every handle: keep both, in report order
            key, n = f"{route_key(entry)} #{n}", n + 1
        routes[key] = _route(entry, rnd)
    results = {"units": units, "routes": routes}
    if "verdict" in report:
        results["verdict"] = report["verdict"]
    return {"dxfturn_expected": SCHEMA, "inputs": inputs, "tolerances": tol, "results": results}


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


def _route(entry: dict, rnd: _Rounder) -> dict:
    out = {"id": entry.get("id"), "violation_count": len(entry.get("violations") or []),
           "violations": sorted((_violation(v, rnd) for v in entry.get("violations") or []),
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


def _violation(v: dict, rnd: _Rounder) -> dict:
    out = {"kind": v.get("kind"), "part": v.get("part") or "", "side": v.get("side") or "",
           **rnd.pick(v, ("station_start", "station_end", "severity"))}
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


def _aircraft_file(aircraft) -> str | None:
    """The aircraft file when it is not one of the library's (which its code finds)."""
    from dxfturn.resources import aircraft_dir

    if isinstance(aircraft, (list, tuple)):
        aircraft = aircraft[0] if len(aircraft) == 1 else None
    path = aircraft.path if isinstance(aircraft, Aircraft) else None
    if path is None and isinstance(aircraft, (str, Path)):
        p = Path(str(aircraft))
        path = p if (str(aircraft).lower().endswith(".toml") or p.is_file()) else None
    if not path:
        return None
    path = Path(path).resolve()
    return None if path.parent == aircraft_dir().resolve() else str(path)


def _recorded_options(options) -> dict:
    from dxfturn.pipeline import Options

    given = dict(options) if isinstance(options, dict) else vars(options or Options())
    names = [f.name for f in fields(Options) if f.name not in DRAWING_ONLY]
    defaults = vars(Options())
    return {n: _plain(given.get(n, defaults[n])) for n in names}


def _plain(v):
    return [_plain(x) for x in v] if isinstance(v, (list, tuple)) else v


# -- the file ----------------------------------------------------------------------------

def save_expected(expected: dict, path) -> None:
    """Write an expected file atomically (:func:`dxfturn.files.replace_atomically`)."""
    from dxfturn.io.files import replace_atomically

    text = json.dumps(expected, indent=1, sort_keys=True, allow_nan=False) + "\n"
    try:
        replace_atomically(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))
    except DxfturnError as exc:
        raise DxfturnError(f"cannot write the expected file: {exc}") from None


def load_expected(path) -> dict:
    """Read an expected file, checking its schema and its whole structure.

    ``results`` must hold ``units``, ``verdict`` and ``routes`` (each route its
    ``verdict``, ``violation_count``, ``violations`` and ``curves``); every section and
    known value must have its type and every number be finite; the tolerances must be
    finite, at least 0 and at most :data:`TOLERANCE_CAP` times the defaults; the
    recorded options must be ones ``run`` accepts (:data:`OPTION_KINDS`, then
    ``Options.validate``). A check cannot pass on a file that says nothing.

    Raises
    ------
    DxfturnError
        When the file is missing, not JSON, not an expected file this dxfturn reads, or
        damaged: the message names the key and says to save the file again.
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise DxfturnError(f"expected file {path} not found; write one with "
                           f"`dxfturn run IN.dxf ... --save-expected {path}`") from None
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise DxfturnError(f"cannot read the expected file {path} ({exc}); save it again with "
                           "`dxfturn run ... --save-expected`") from None
    if not isinstance(data, dict) or "dxfturn_expected" not in data:
        raise DxfturnError(f"{path} is not an expected file of dxfturn (no \"dxfturn_expected\" key); "
                           "write one with `dxfturn run ... --save-expected`")
    if data["dxfturn_expected"] != SCHEMA:
        raise DxfturnError(f"{path} has expected-file schema {data['dxfturn_expected']!r}; this dxfturn reads "
                           f"schema {SCHEMA}: save it again with this version's `dxfturn run ... --save-expected`")
    again = f"the file is damaged or was edited by hand: save it again with `dxfturn run IN.dxf ... --save-expected {path}`"
    try:
        _check_file(data)
        run_inputs(data)
    except _Malformed as exc:
        raise DxfturnError(f"{path}: {exc}; {again}") from None
    except DxfturnError as exc:       # Options.validate names the option by its flag
        raise DxfturnError(f"{path}: inputs.options: {exc}; {again}") from None
    return data


# -- the file's structure ------------------------------------------------------------------

#: A file may loosen a tolerance to at most this many times its default (a designer's
#: edit); beyond, a check could pass a move that flips a check (``1e9`` passes anything).
TOLERANCE_CAP = 10.0
VERDICTS = ("pass", "fail", "incomplete")
#: Keys of the results whose values are numbers (or None: not computed).
NUMBER_KEYS = frozenset(("station_start", "station_end", "worst", "worst_deg", "value", "station",
                         "max_nose_steering_deg", "max_nose_steering_station", "radius", "lambda_max",
                         "lambda_max_station", "taxiway_width", "design_radius", "r", "l", "F", "L", "l_entry",
                         "l_exit", "min_margin", "added_area", "missing_area", "route_patches_area"))
TEXT_KEYS = frozenset(("id", "kind", "part", "side", "obstacle", "units", "severity"))
#: What a route must hold for its check to say anything.
ROUTE_KEYS = ("verdict", "violation_count", "violations", "curves")


class _Malformed(DxfturnError):
    """One structural problem of an expected file: where (a path of keys) and what."""

    def __init__(self, where: str, what: str):
        super().__init__(f"{where} {what}")
        self.where, self.what = where, what


def _where(parent: str, key) -> str:
    return f"{parent}.{key}" if str(key).isidentifier() else f"{parent}[{json.dumps(str(key))}]"


def _need(value, types, where: str, what: str):
    if not isinstance(value, types) or (isinstance(value, bool) and bool not in _as_tuple(types)):
        raise _Malformed(where, f"is {_shown(value)}: {what}")
    return value


def _shown(value) -> str:
    text = json.dumps(value, sort_keys=True)
    return text if len(text) <= 40 else text[:37] + "..."


def _as_tuple(types):
    return types if isinstance(types, tuple) else (types,)


def _check_file(data: dict) -> None:
    """Every section of an expected file of the right type; raises :class:`_Malformed`."""
    for key in ("inputs", "tolerances", "results"):
        _need(data.get(key), dict, key, "must be an object")
    inputs = data["inputs"]
    for key in ("drawing", "drawing_sha256", "aircraft_file", "dxfturn_version"):
        _need(inputs.get(key), (str, type(None)), _where("inputs", key), "must be text or null")
    codes = _need(inputs.get("aircraft"), list, "inputs.aircraft", "must be a list of aircraft codes")
    for n, code in enumerate(codes):
        _need(code, str, f"inputs.aircraft[{n}]", "must be an aircraft code")
    _need(inputs.get("options", {}), dict, "inputs.options", "must be an object")
    _check_tolerances(data["tolerances"])
    results = data["results"]
    for key in ("units", "verdict", "routes"):
        if key not in results:
            raise _Malformed(_where("results", key), "is missing")
    if results["units"] != data["tolerances"]["units"]:
        raise _Malformed("results.units", f"is {results['units']!r} but the tolerances are in "
                                          f"{data['tolerances']['units']!r}")
    _check_entry(results, "results")
    for key, route in results["routes"].items():
        for need in ROUTE_KEYS:
            if need not in route:
                raise _Malformed(_where(_where("results.routes", key), need), "is missing")


def _check_tolerances(tol: dict) -> None:
    from dxfturn.units import parse_units

    units = _need(tol.get("units"), str, "tolerances.units", "must name the drawing's units")
    try:
        k = parse_units(units).metres
    except DxfturnError:
        raise _Malformed("tolerances.units", f"{units!r} is not a unit dxfturn knows") from None
    if not math.isfinite(k):
        raise _Malformed("tolerances.units", f"{units!r} has no length in metres")
    defaults = tolerances(k, units)
    for kind in TOLERANCES_M:
        where = _where("tolerances", kind)
        if kind not in tol:
            raise _Malformed(where, "is missing")
        v = _need(tol[kind], (int, float), where, "must be a number")
        cap = TOLERANCE_CAP * defaults[kind]
        unit = {"area": f"{units}2", "angle_deg": "deg"}.get(kind, units)
        if not (math.isfinite(v) and 0.0 <= v <= cap):
            raise _Malformed(where, f"is {_shown(v)}: a tolerance must be a finite number from 0 to {cap:g} {unit} "
                                    f"({TOLERANCE_CAP:g} times the default {defaults[kind]:g} {unit})")


def _check_entry(entry: dict, where: str) -> None:
    """One object of the results: each known key of its type, every number finite."""
    for key, value in entry.items():
        at = _where(where, key)
        if key in COLLECTIONS:
            for name, sub in _need(value, dict, at, "must be an object").items():
                _check_entry(_need(sub, dict, _where(at, name), "must be an object"), _where(at, name))
        elif key == "violations":
            for n, v in enumerate(_need(value, list, at, "must be a list")):
                _need(v, dict, f"{at}[{n}]", "must be an object")
                for need in ("kind", "part", "side"):
                    _need(v.get(need), str, _where(f"{at}[{n}]", need), "must be text")
                _check_entry(v, f"{at}[{n}]")
        elif key == "verdict":
            if value not in VERDICTS:
                raise _Malformed(at, f"is {_shown(value)}: must be one of {', '.join(VERDICTS)}")
        elif key in COUNTS:
            if _need(value, int, at, "must be a whole number") < 0:
                raise _Malformed(at, f"is {value}: a count cannot be negative")
        elif key in NUMBER_KEYS:
            _finite(_need(value, (int, float, type(None)), at, "must be a number or null"), at)
        elif key in TEXT_KEYS:
            _need(value, (str, type(None)), at, "must be text or null")
        elif key in ("verified", "feasible") or key.startswith("valid"):
            _need(value, (bool, type(None)), at, "must be true, false or null")
        elif isinstance(value, dict):
            _check_entry(value, at)
        else:
            _finite(value, at)


def _finite(value, where: str) -> None:
    if isinstance(value, float) and not math.isfinite(value):
        raise _Malformed(where, f"is {value}: must be a finite number")
    if isinstance(value, list):
        for n, v in enumerate(value):
            _finite(v, f"{where}[{n}]")
    if isinstance(value, dict):
        _check_entry(value, where)


def run_inputs(expected: dict):
    """The options and the aircraft the expected file was saved with.

    Returns
    -------
    (Options, str)
        The options (drawing-only ones at their defaults) and the aircraft to load:
        its file when the file names one, else its code.

    Raises
    ------
    DxfturnError
        When the file names an option this dxfturn does not know, or not one aircraft.
    """
    from dxfturn.pipeline import Options

    inputs = expected["inputs"]
    recorded = inputs.get("options") or {}
    known = {f.name: f for f in fields(Options)}
    unknown = sorted(set(recorded) - set(known))
    if unknown:
        raise DxfturnError(f"the expected file records option(s) {', '.join(unknown)} that this dxfturn does not "
                           "know: check with the dxfturn that saved it, or save the file again")
    for name, value in recorded.items():
        _check_option(name, value)
    opts = Options(**{n: _tuple(v) for n, v in recorded.items()})
    opts.validate()
    codes = inputs.get("aircraft") or []
    if len(codes) != 1:
        raise DxfturnError(f"the expected file names {len(codes)} aircraft ({', '.join(codes) or 'none'}); "
                           "a check runs one: save one expected file per aircraft")
    return opts, inputs.get("aircraft_file") or codes[0]


#: What each option of :class:`dxfturn.pipeline.Options` may hold in the file (its JSON
#: form); the values themselves are then checked by ``Options.validate``.
OPTION_KINDS = {
    "layers": "text", "units": "text?", "guide": "guide", "detail": "detail", "standard": "standard?",
    "context": "context?", "fillets": "fillets", "directions": "directions",
    "centerline_layers": "texts", "pavement_layers": "texts", "exclusion_layers": "texts",
    "obstacle_layers": "texts", "routes": "texts", "path": "texts", "ignore_types": "texts",
    "step": "number?", "snapshot_every": "number?", "guide_offset": "number", "snap": "number?",
    "max_kink": "number", "chain_tolerance": "number?", "margin": "number?", "wingtip_clearance": "number?",
    "taxiway_width": "number?", "m1": "number?", "plot_scale": "scale",
    "envelope": "flag", "two_way": "flag", "no_obstacles": "flag", "network": "flag?",
    "from_point": "point?", "to_point": "point?", "jobs": "count",
}


def _check_option(name: str, value) -> None:
    """One recorded option of the right JSON type; raises :class:`_Malformed`."""
    from dxfturn.present.annotation import DETAIL
    from dxfturn.fillets.fillet import METHODS
    from dxfturn.rules.standards import CONTEXTS, normalise_standard

    kind, at = OPTION_KINDS[name], _where("inputs.options", name)
    if kind.endswith("?"):
        if value is None:
            return
        kind = kind[:-1]
    choices = {"guide": ("cockpit", "nose"), "detail": tuple(DETAIL), "context": CONTEXTS,
               "fillets": ("default", "all", "none", *METHODS)}
    if kind in choices and not (kind == "fillets" and isinstance(value, list)):
        if value not in choices[kind]:
            raise _Malformed(at, f"is {_shown(value)}: must be one of {', '.join(choices[kind])}")
    elif kind == "fillets":
        for n, m in enumerate(value):
            if m not in METHODS:
                raise _Malformed(f"{at}[{n}]", f"is {_shown(m)}: must be one of {', '.join(METHODS)}")
    elif kind == "standard":
        try:
            normalise_standard(_need(value, str, at, "must name a standard"))
        except DxfturnError as exc:
            raise _Malformed(at, f"is {value!r}: {exc}") from None
    elif kind == "directions":
        _need(value, list, at, 'must be a list of "FWD" and "REV"')
        if not value or any(d not in ("FWD", "REV") for d in value) or len(set(value)) != len(value):
            raise _Malformed(at, f'is {_shown(value)}: must be ["FWD"], ["REV"] or ["FWD", "REV"]')
    elif kind == "texts":
        for n, v in enumerate(_need(value, list, at, "must be a list of text")):
            _need(v, str, f"{at}[{n}]", "must be text")
    elif kind == "point":
        if len(_need(value, list, at, "must be [x, y]")) != 2:
            raise _Malformed(at, f"is {_shown(value)}: must be [x, y]")
        for n, v in enumerate(value):
            _finite(_need(v, (int, float), f"{at}[{n}]", "must be a number"), f"{at}[{n}]")
    else:
        types = {"text": str, "number": (int, float), "scale": (str, int, float), "flag": bool, "count": int}[kind]
        _need(value, types, at, {"text": "must be text", "number": "must be a number", "flag": "must be true or false",
                                 "scale": "must be a plot scale like \"1:1000\"", "count": "must be a whole number"}[kind])
        _finite(value, at)


def _tuple(v):
    return tuple(_tuple(x) for x in v) if isinstance(v, list) else v


# -- what moved ----------------------------------------------------------------------------

def compare(expected: dict, report: dict) -> list[Moved]:
    """Every number of ``expected`` that moved in ``report`` beyond the file's tolerances.

    Parameters
    ----------
    expected : dict
        An expected file's content (:func:`expected_from_report` or :func:`load_expected`).
    report : dict
        The new run's JSON report.

    Returns
    -------
    list of Moved
        Empty when nothing moved; routes in the expected file's order of keys.
    """
    tol = expected["tolerances"]
    now = expected_from_report(report, expected["inputs"].get("options") or {}, None)["results"]
    moves: list[Moved] = []
    _diff(expected["results"], now, Place(None, "", tol), moves)
    return moves


@dataclass(frozen=True)
class Place:
    """Where in the results a comparison is: route, path of keys, station."""

    route: str | None
    path: str
    tol: dict
    station: float | None = None
    name: str = ""

    def at(self, key, station=None) -> "Place":
        """One key deeper (and at its own station, when it has one)."""
        return Place(self.route, f"{self.path}: {key}" if self.path else str(key), self.tol,
                     self.station if station is None else station, self.name)

    def moved(self, was, now, change="moved", tolerance=None, unit="") -> Moved:
        return Moved(self.route, self.path, was, now, change, self.station, tolerance, unit, self.name)


def _label(collection: str, key: str) -> str:
    prefix = {"curves": "curve ", "methods": "", "fillet_proofs": "route proof "}.get(collection, "")
    return f"{prefix}{key}"


def _diff(was: dict, now: dict, place: Place, moves: list):
    for key in was:
        if key in INFORMATION:
            continue
        if key not in now:
            moves.append(place.at(key).moved(was[key], None, "gone"))
        elif key in COLLECTIONS:
            _diff_collection(key, was[key], now[key], place, moves)
        elif key == "violations":
            _diff_violations(was[key], now[key], place, moves)
        elif isinstance(was[key], dict) and isinstance(now[key], dict):
            _diff(was[key], now[key], place.at(key, station=was[key].get("station")), moves)
        else:
            _diff_value(key, was[key], now[key], place, moves)


def _diff_value(key, a, b, place: Place, moves: list):
    if _number(a) and _number(b):
        kind = _kind(key)
        limit = 0.0 if kind == "count" else float(place.tol.get(kind, 0.0))
        # a hair over the tolerance: a move of exactly the tolerance (in rounded decimals) passes
        if abs(b - a) > limit * (1.0 + 1e-9):
            u = place.tol.get("units", "")
            unit = {"length": u, "station": u, "area": f"{u}2", "angle_deg": "deg"}.get(kind, "")
            moves.append(place.at(key).moved(a, b, tolerance=limit, unit=unit))
    elif a != b:
        moves.append(place.at(key).moved(a, b))


def _diff_collection(collection: str, was: dict, now: dict, place: Place, moves: list):
    for key in list(was) + [k for k in now if k not in was]:
        a, b = was.get(key), now.get(key)
        entry = a if a is not None else b
        if collection == "routes":
            sub, show = Place(key, "", place.tol, None, entry.get("id") or ""), _summary
            what = Moved(key, "route", None, None, name=sub.name)
        else:
            sub, show = place.at(_label(collection, key), station=entry.get("station_start")), _brief
            what = sub.moved(None, None)
        if a is None:
            moves.append(replace(what, now=show(b), change="new"))
        elif b is None:
            moves.append(replace(what, was=show(a), change="gone"))
        else:
            _diff(a, b, sub, moves)


def _brief(entry) -> str:
    text = _text(entry)
    return text if len(text) <= 160 else text[:157] + "..."


def _summary(route: dict) -> str:
    """A route that is new or gone, in a few words."""
    text = f"{route.get('violation_count', 0)} violation(s), {len(route.get('curves') or {})} curve(s)"
    return (f"verdict {route['verdict']}, " if "verdict" in route else "") + text


def _diff_violations(was: list, now: list, place: Place, moves: list):
    """Violations matched within kind, part and side by overlapping station ranges."""
    slack = float(place.tol.get("station", 0.0))
    left = list(now)
    for a in was:
        same = [b for b in left if (b["kind"], b["part"], b["side"]) == (a["kind"], a["part"], a["side"])]
        best = max(same, key=lambda b: _overlap(a, b, slack), default=None)
        name = f"violation {_violation_name(a)}"
        at = place.at(name, station=a.get("station_start"))
        if best is None or _overlap(a, best, slack) <= 0.0:
            moves.append(at.moved(a, None, "gone"))
            continue
        left.remove(best)
        _diff(a, best, at, moves)
    for b in left:
        moves.append(place.at(f"violation {_violation_name(b)}", station=b.get("station_start")).moved(None, b, "new"))


def _overlap(a: dict, b: dict, slack: float) -> float:
    a0, a1 = a.get("station_start") or 0.0, a.get("station_end") or 0.0
    b0, b1 = b.get("station_start") or 0.0, b.get("station_end") or 0.0
    # a violation at one station has no length: the slack gives it some
    return min(a1, b1) - max(a0, b0) + 2.0 * slack


def _violation_name(v: dict) -> str:
    return " ".join(x for x in (v["kind"], v["part"], v["side"]) if x) + \
        f" ({v.get('station_start')} to {v.get('station_end')})"


def input_notes(expected: dict, report: dict) -> list[str]:
    """What differs in the inputs (not a move): another drawing file, another dxfturn."""
    inputs, notes = expected["inputs"], []
    sha = inputs.get("drawing_sha256")
    if sha and report.get("input_sha256") and sha != report["input_sha256"]:
        notes.append(f"the drawing is not the file the expected results were saved from ({inputs.get('drawing')}, "
                     f"sha256 {sha[:12]}...): what moved may come from the drawing")
    if inputs.get("dxfturn_version") and inputs["dxfturn_version"] != report.get("dxfturn_version"):
        notes.append(f"the expected results were saved by dxfturn {inputs['dxfturn_version']}, this is "
                     f"{report.get('dxfturn_version')}")
    return notes


def same_value(a, b) -> bool:
    """Two option values alike once tuples and lists are one (the file holds lists)."""
    return _plain(a) == _plain(b)


# -- a set of drawings under regression test ----------------------------------------------

def load_cases(path, root) -> dict:
    """A TOML file of cases, one table each: ``drawing`` (path from ``root``),
    ``aircraft`` and ``options`` (:class:`dxfturn.pipeline.Options` fields).

    Returns
    -------
    dict
        Name to ``{"drawing": Path, "aircraft": str, "options": dict}``, in file order.
    """
    import tomllib

    try:
        data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise DxfturnError(f"cannot read the cases {path}: {exc}") from None
    cases = {}
    for name, case in data.items():
        if not isinstance(case, dict) or not {"drawing", "aircraft"} <= set(case):
            raise DxfturnError(f"{path}: case {name!r} needs a drawing and an aircraft")
        cases[name] = {"drawing": Path(root) / case["drawing"], "aircraft": case["aircraft"],
                       "options": dict(case.get("options") or {})}
    return cases


def expected_from_case(case: dict) -> dict:
    """Run one case of :func:`load_cases` and return its expected results."""
    from dxfturn.pipeline import Options, run

    options = Options(**{k: _tuple(v) for k, v in case["options"].items()})
    result = run(case["drawing"], case["aircraft"], options)
    return expected_from_report(result.report(), options, case["aircraft"])
