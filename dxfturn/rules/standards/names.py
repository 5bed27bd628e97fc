"""The standards, code letters, groups and movement contexts by name.

Standards understood by the look-ups:

``"icao"`` (alias ``"icao-2018"``)
    ICAO Annex 14, 8th edition (2018) onward: code letter by wingspan only, width and
    wheel-to-edge clearance by outer main gear wheel span (OMGWS). The default.
``"icao-2013"`` (alias ``"icao-older"``)
    Annex 14 editions up to 2016: code letter by the more demanding of wingspan and
    OMGWS, width and clearance by letter with wheelbase and OMGWS conditions.
``"faa"``
    FAA AC 150/5300-13A/13B: ADG by wingspan and tail height, TDG by main gear width
    and cockpit-to-main-gear distance.

:data:`CONTEXTS` names where an aircraft moves, which sets the wingtip requirement.
"""
from __future__ import annotations

from dxfturn.errors import DxfturnError

_STANDARD_ALIASES = {
    "icao": "icao",
    "icao-2018": "icao",
    "icao2018": "icao",
    "icao-2013": "icao-2013",
    "icao2013": "icao-2013",
    "icao-older": "icao-2013",
    "faa": "faa",
}

#: The standards dxfturn knows, by their canonical names (the command line's choices).
STANDARDS = tuple(dict.fromkeys(_STANDARD_ALIASES.values()))

#: Order of the ICAO code letters and FAA groups, least to most demanding.
CODE_LETTERS = ("A", "B", "C", "D", "E", "F")
ADG_GROUPS = ("I", "II", "III", "IV", "V", "VI")
TDG_GROUPS = ("1A", "1B", "2A", "2B", "3", "4", "5", "6")

#: Units of US practice: a drawing or a calculation in them defaults to the FAA standard.
IMPERIAL_UNITS = ("ft", "usft", "in", "mi", "yd")


def default_standard(given: str | None, units: str) -> tuple[str, str]:
    """The standard to apply and why: ``given`` when there is one, else FAA for lengths
    in imperial units (US practice), ICAO otherwise."""
    if given:
        return given, "--standard"
    if units in IMPERIAL_UNITS:
        return "faa", (f"the drawing is in {units}: FAA (US practice); give --standard icao "
                       "for ICAO margins and fillets")
    return "icao", "default"


def normalise_standard(standard: str) -> str:
    """Canonical standard name (``"icao"``, ``"icao-2013"`` or ``"faa"``).

    Raises
    ------
    DxfturnError
        For an unknown name.
    """
    key = str(standard).strip().lower()
    try:
        return _STANDARD_ALIASES[key]
    except KeyError:
        raise DxfturnError(
            f"unknown standard {standard!r}; use one of 'icao' (Annex 14, 8th edition 2018), "
            "'icao-2013' (Annex 14 up to 2016) or 'faa' (AC 150/5300-13B)"
        ) from None


#: Where an aircraft moves, which sets the wingtip-to-object requirement (``--context``);
#: ``runway`` is an aircraft taxiing on a runway centre line (see the wingtip rule).
CONTEXTS = ("taxiway", "apron-taxiway", "stand-taxilane", "stand", "runway")


def normalise_context(context: str) -> str:
    """A context name as :data:`CONTEXTS` spells it; raises DxfturnError for others."""
    text = str(context).strip().lower().replace("_", "-").replace(" ", "-")
    text = {"apron": "apron-taxiway", "taxilane": "stand-taxilane", "aircraft-stand": "stand"}.get(text, text)
    if text not in CONTEXTS:
        raise DxfturnError(f"context {context!r} is not one of {', '.join(CONTEXTS)}")
    return text
