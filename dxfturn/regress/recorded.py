"""The options an expected file records, and the run they stand for.

:func:`run_inputs` reads them back into :class:`dxfturn.pipeline.Options` (each of the
JSON type :data:`OPTION_KINDS` gives it, then ``Options.validate``) with the aircraft to
load; :func:`same_value` tells whether a command line's value is the file's.
"""
from __future__ import annotations

from dataclasses import fields

from dxfturn.analysis.stands import DEPARTURES
from dxfturn.errors import DxfturnError
from dxfturn.fillets.proposal import METHODS
from dxfturn.present.annotation import DETAIL
from dxfturn.regress.expected import plain
from dxfturn.regress.structure import Malformed, finite, key_path, shown, typed
from dxfturn.rules.standards import CONTEXTS, normalise_standard

#: The aircraft points that can be kept on the centerline (no constant of the core names
#: them yet: :meth:`dxfturn.rules.aircraft.Aircraft.datum_length` reads them).
GUIDES = ("cockpit", "nose")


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
    opts = Options(**{n: as_tuples(v) for n, v in recorded.items()})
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
    "obstacle_layers": "texts", "stand_layers": "texts", "pushback_layers": "texts", "routes": "texts", "path": "texts", "ignore_types": "texts",
    "step": "number?", "snapshot_every": "number?", "guide_offset": "number", "snap": "number?", "close_gaps": "number?",
    "max_kink": "number", "chain_tolerance": "number?", "margin": "number?", "wingtip_clearance": "number?",
    "vertical_clearance": "number?", "heights": "flag",
    "taxiway_width": "number?", "m1": "number?", "plot_scale": "scale",
    "envelope": "flag", "two_way": "flag", "no_obstacles": "flag", "network": "flag?",
    "from_point": "point?", "to_point": "point?", "jobs": "count", "stand_departure": "departure", "label": "text",
    "cache": "text?", "draw": "flag",
}


def _check_option(name: str, value: object) -> None:
    """One recorded option of the right JSON type; raises :class:`Malformed`."""
    kind, at = OPTION_KINDS[name], key_path("inputs.options", name)
    if kind.endswith("?"):
        if value is None:
            return
        kind = kind[:-1]
    choices = {"guide": GUIDES, "detail": tuple(DETAIL), "context": CONTEXTS, "departure": DEPARTURES,
               "fillets": ("default", "all", "none", *METHODS)}
    if kind in choices and not (kind == "fillets" and isinstance(value, list)):
        if value not in choices[kind]:
            raise Malformed(at, f"is {shown(value)}: must be one of {', '.join(choices[kind])}")
    elif kind == "fillets":
        for n, m in enumerate(value):
            if m not in METHODS:
                raise Malformed(f"{at}[{n}]", f"is {shown(m)}: must be one of {', '.join(METHODS)}")
    elif kind == "standard":
        try:
            normalise_standard(typed(value, str, at, "must name a standard"))
        except DxfturnError as exc:
            raise Malformed(at, f"is {value!r}: {exc}") from None
    elif kind == "directions":
        typed(value, list, at, 'must be a list of "FWD" and "REV"')
        if not value or any(d not in ("FWD", "REV") for d in value) or len(set(value)) != len(value):
            raise Malformed(at, f'is {shown(value)}: must be ["FWD"], ["REV"] or ["FWD", "REV"]')
    elif kind == "texts":
        for n, v in enumerate(typed(value, list, at, "must be a list of text")):
            typed(v, str, f"{at}[{n}]", "must be text")
    elif kind == "point":
        if len(typed(value, list, at, "must be [x, y]")) != 2:
            raise Malformed(at, f"is {shown(value)}: must be [x, y]")
        for n, v in enumerate(value):
            finite(typed(v, (int, float), f"{at}[{n}]", "must be a number"), f"{at}[{n}]")
    else:
        types = {"text": str, "number": (int, float), "scale": (str, int, float), "flag": bool, "count": int}[kind]
        typed(value, types, at, {"text": "must be text", "number": "must be a number", "flag": "must be true or false",
                                 "scale": "must be a plot scale like \"1:1000\"", "count": "must be a whole number"}[kind])
        finite(value, at)


def as_tuples(v: object) -> object:
    """Lists as tuples, all the way down (an option as Options holds it)."""
    return tuple(as_tuples(x) for x in v) if isinstance(v, list) else v


def same_value(a: object, b: object) -> bool:
    """Two option values alike once tuples and lists are one (the file holds lists)."""
    return plain(a) == plain(b)
