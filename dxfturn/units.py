"""Drawing units: the DXF ``$INSUNITS`` codes, their metre factors and ``--units`` names.

The core of dxfturn works in metres; a drawing says in which unit its coordinates
are through the header variable ``$INSUNITS`` (an integer code, table below), or
the user says it with ``--units``. This module maps both to one :class:`Unit`.
It knows nothing about ezdxf so that the command line and the report can use it
without opening a drawing.

The factors are exact definitions where one exists: the international inch is
25.4 mm (1959), the US survey foot 1200/3937 m, the astronomical unit
149 597 870 700 m (IAU 2012), the light year 9 460 730 472 580 800 m (Julian year
at c) and the parsec 648000/pi AU (IAU 2015).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from dxfturn.errors import DxfturnError


@dataclass(frozen=True)
class Unit:
    """One length unit of a drawing.

    Parameters
    ----------
    code : int
        ``$INSUNITS`` value (see the DXF reference, HEADER section).
    name : str
        Short name used in reports and accepted by ``--units`` (``"m"``, ``"ft"``, ...).
    label : str
        Name spelt out for messages (``"US survey feet"``).
    metres : float
        Length of one unit in metres; ``nan`` for code 0 (unitless).
    aliases : tuple of str
        Further spellings accepted by :func:`parse_units` (lower case).
    """

    code: int
    name: str
    label: str
    metres: float
    aliases: tuple = ()

    @property
    def known(self) -> bool:
        """True when the unit has a metre factor (every code except 0, unitless)."""
        return not math.isnan(self.metres)


# decimal literals rather than products, so that 1 ft is exactly the double 0.3048
_INCH = 0.0254
#: Metres per international foot (exact).
FOOT = 0.3048
_US_FOOT = 1200.0 / 3937.0
_AU = 149_597_870_700.0

#: Every ``$INSUNITS`` code of the DXF reference (AutoCAD 2018), keyed by code.
UNITS: dict[int, Unit] = {
    u.code: u
    for u in (
        Unit(0, "unitless", "unitless", math.nan, ("none", "unitless", "0")),
        Unit(1, "in", "inches", _INCH, ("inch", "inches", '"')),
        Unit(2, "ft", "feet", FOOT, ("foot", "feet", "'", "intft", "international feet")),
        Unit(3, "mi", "miles", 1609.344, ("mile", "miles")),
        Unit(4, "mm", "millimetres", 1e-3, ("millimetre", "millimetres", "millimeter", "millimeters")),
        Unit(5, "cm", "centimetres", 1e-2, ("centimetre", "centimetres", "centimeter", "centimeters")),
        Unit(6, "m", "metres", 1.0, ("metre", "metres", "meter", "meters")),
        Unit(7, "km", "kilometres", 1e3, ("kilometre", "kilometres", "kilometer", "kilometers")),
        Unit(8, "uin", "microinches", 2.54e-8, ("microinch", "microinches", "µin")),
        Unit(9, "mil", "mils", 2.54e-5, ("mils", "thou")),
        Unit(10, "yd", "yards", 0.9144, ("yard", "yards")),
        Unit(11, "angstrom", "angstroms", 1e-10, ("angstroms", "å")),
        Unit(12, "nm", "nanometres", 1e-9, ("nanometre", "nanometres", "nanometer", "nanometers")),
        Unit(13, "um", "microns", 1e-6, ("micron", "microns", "micrometre", "micrometer", "µm")),
        Unit(14, "dm", "decimetres", 1e-1, ("decimetre", "decimetres", "decimeter", "decimeters")),
        Unit(15, "dam", "decametres", 1e1, ("decametre", "decametres", "decameter", "decameters")),
        Unit(16, "hm", "hectometres", 1e2, ("hectometre", "hectometres", "hectometer", "hectometers")),
        Unit(17, "Gm", "gigametres", 1e9, ("gigametre", "gigametres", "gigameter", "gigameters")),
        Unit(18, "au", "astronomical units", _AU, ("astronomical unit", "astronomical units")),
        Unit(19, "ly", "light years", 9_460_730_472_580_800.0, ("light year", "light years", "lightyear")),
        Unit(20, "pc", "parsecs", 648_000 / math.pi * _AU, ("parsec", "parsecs")),
        Unit(21, "usft", "US survey feet", _US_FOOT,
             ("us survey foot", "us survey feet", "survey foot", "survey feet", "us-ft", "us_ft", "sft", "ftus")),
        Unit(22, "usin", "US survey inches", _US_FOOT / 12, ("us survey inch", "us survey inches")),
        Unit(23, "usyd", "US survey yards", 3 * _US_FOOT, ("us survey yard", "us survey yards")),
        Unit(24, "usmi", "US survey miles", 5280 * _US_FOOT, ("us survey mile", "us survey miles")),
    )
}

_BY_NAME: dict[str, Unit] = {}
for _u in UNITS.values():
    for _alias in (_u.name, *_u.aliases):
        _BY_NAME[_alias.lower()] = _u


def unit_for_code(code: int | None) -> Unit:
    """The :class:`Unit` of an ``$INSUNITS`` code.

    Parameters
    ----------
    code : int or None
        Header value; ``None`` (variable absent) and codes outside the table are
        treated as 0, unitless, because that is what CAD programs do with them.

    Returns
    -------
    Unit
    """
    try:
        return UNITS[int(code)]
    except (TypeError, ValueError, KeyError):
        return UNITS[0]


def metres_per_unit(code: int | None) -> float:
    """Metres in one drawing unit for an ``$INSUNITS`` code (``nan`` when unitless)."""
    return unit_for_code(code).metres


def parse_units(text: str) -> Unit:
    """The unit a ``--units`` option names.

    Accepts the short names of :data:`UNITS` and the usual spellings, case
    insensitive and ignoring surrounding blanks and dots (``m``, ``metre``,
    ``meters``, ``ft``, ``feet``, ``usft``, ``US survey feet``, ``mm``, ``in``, ...),
    and the bare ``$INSUNITS`` code (``"6"``).

    Parameters
    ----------
    text : str

    Returns
    -------
    Unit

    Raises
    ------
    DxfturnError
        When the name is unknown or names "unitless" (which cannot scale anything).
    """
    key = " ".join(str(text).strip().strip(".").lower().replace("_", " ").split())
    unit = _BY_NAME.get(key) or _BY_NAME.get(key.replace(" ", ""))
    if unit is None and key.isdigit():
        unit = UNITS.get(int(key))
    if unit is None and key.endswith("s"):
        unit = _BY_NAME.get(key[:-1])
    if unit is None or not unit.known:
        common = "m, ft, usft, mm, cm, in, yd, km, mi"
        raise DxfturnError(
            f"unknown unit {text!r} for --units; use one of {common} "
            f"(or any of: {', '.join(u.name for u in UNITS.values() if u.known)})"
        )
    return unit


def to_metres(value: float | None, k: float) -> float | None:
    """A length in drawing units as metres; ``k`` is metres per drawing unit (None stays None).

    With :func:`to_units` the one conversion pair of dxfturn: wherever a factor is named
    ``k`` it is metres per drawing unit.
    """
    return None if value is None else value * k


def to_units(metres: float, k: float) -> float:
    """A length in metres as drawing units; ``k`` is metres per drawing unit."""
    return metres / k


class DrawingLengths:
    """Metres of the core expressed in a drawing's units, as numbers or as text.

    Parameters
    ----------
    metres_per_unit : float
    unit : str
        Short name of the drawing unit, for text ("m", "ft", ...).

    Attributes
    ----------
    per_metre : float
        Drawing units per metre, the reciprocal of ``metres_per_unit`` (kept as the
        reports have always multiplied by it, so that every number stays the same).
    """

    def __init__(self, metres_per_unit: float = 1.0, unit: str = "m") -> None:
        self.per_metre = 1.0 / metres_per_unit
        self.unit = unit

    def length(self, metres: float | None) -> float | None:
        """A length in drawing units (None and non-finite values give None)."""
        if metres is None or not math.isfinite(metres):
            return None
        return round(float(metres) * self.per_metre, 6)

    def area(self, m2: float | None) -> float | None:
        """An area in square drawing units."""
        return None if m2 is None else round(float(m2) * self.per_metre * self.per_metre, 2)

    def text(self, metres: float | None, digits: int = 2) -> str:
        """A length as text with its unit, e.g. ``"4.50 m"``."""
        return "-" if metres is None else f"{metres * self.per_metre:.{digits}f} {self.unit}"

    def area_text(self, m2: float | None, digits: int = 0) -> str:
        return "-" if m2 is None else f"{m2 * self.per_metre ** 2:.{digits}f} {self.unit}2"
