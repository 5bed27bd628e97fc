"""ICAO and FAA design tables and the rule look-ups built on them.

The numbers live in ``standards.toml`` beside this module, each table with a ``status``
(``seed``, ``book`` or ``unverified``) and a ``citation``. Every look-up returns a
:class:`StandardValue`: the value *and* where it came from (rule, edition, table row,
status), so that a report can say which row of which edition supplied each number and
how sure it is.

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

All inputs and outputs are metres unless a name ends in ``_ft``. The aircraft argument
of the look-ups is duck-typed (anything with the attributes of
:class:`dxfturn.rules.aircraft.Aircraft` that a rule needs), which keeps this module free of
an import cycle with :mod:`dxfturn.aircraft`.
"""
from __future__ import annotations

import functools
import tomllib
from dataclasses import dataclass, replace, field
from pathlib import Path
from typing import Any

from dxfturn.errors import DxfturnError
from dxfturn.units import FOOT as FT

_DATA_FILE = Path(__file__).with_name("standards.toml")

_STANDARD_ALIASES = {
    "icao": "icao",
    "icao-2018": "icao",
    "icao2018": "icao",
    "icao-2013": "icao-2013",
    "icao2013": "icao-2013",
    "icao-older": "icao-2013",
    "faa": "faa",
}

#: Order of the ICAO code letters and FAA groups, least to most demanding.
CODE_LETTERS = ("A", "B", "C", "D", "E", "F")
ADG_GROUPS = ("I", "II", "III", "IV", "V", "VI")
TDG_GROUPS = ("1A", "1B", "2A", "2B", "3", "4", "5", "6")


@dataclass(frozen=True)
class Provenance:
    """Where a standard value comes from.

    Attributes
    ----------
    rule : str
        What the value is, e.g. ``"clearance distance M"``.
    source : str
        Document and edition, e.g. ``"ICAO Annex 14 Vol I, 8th edition (2018) onward"``.
    edition : str
        Short edition label used in reports.
    row : str
        The table row that matched, in words (``"OMGWS 9 to < 15 m"``).
    status : str
        ``"seed"``, ``"book"`` or ``"unverified"`` as in ``standards.toml``.
    citation : str
        Citation text of the table.
    notes : tuple of str
        Caveats, e.g. that an input was estimated.
    """

    rule: str
    source: str
    edition: str
    row: str
    status: str
    citation: str
    notes: tuple[str, ...] = ()

    def as_dict(self) -> dict[str, Any]:
        """Plain-data form for the JSON report."""
        return {
            "rule": self.rule,
            "source": self.source,
            "edition": self.edition,
            "row": self.row,
            "status": self.status,
            "citation": self.citation,
            "notes": list(self.notes),
        }


@dataclass(frozen=True)
class StandardValue:
    """A value looked up in a standard, with its provenance.

    Attributes
    ----------
    value : float or str
        The value (metres for lengths, a letter or group name for classifications).
    unit : str
        ``"m"``, ``"ft"`` or ``""`` for classifications.
    provenance : Provenance
        Where the value came from.
    inputs : dict
        The aircraft quantities the rule used (metres), for the report.
    """

    value: Any
    unit: str
    provenance: Provenance
    inputs: dict = field(default_factory=dict)

    def __float__(self) -> float:
        return float(self.value)

    def as_dict(self) -> dict[str, Any]:
        """Plain-data form for the JSON report."""
        return {
            "value": self.value,
            "unit": self.unit,
            "inputs": dict(self.inputs),
            "provenance": self.provenance.as_dict(),
        }


@dataclass(frozen=True)
class FilletRow:
    """The 13A TDG fillet table column nearest a turn's change of direction.

    Attributes
    ----------
    tdg : str
        TDG asked for (13B name such as ``"2A"`` or a 13A group ``"1"``..``"7"``).
    table_group : str
        13A group whose table was read (``"1"``, ``"2"``, ``"3"``..``"7"``).
    deflection_deg : float
        Change of direction asked for.
    table_deflection_deg : int
        Nearest tabulated change of direction whose column is returned.
    values_ft : dict
        Item name (``"W-0"``, ``"R-CL"``...) to value in feet, ``None`` where the table
        has no entry.
    provenance : Provenance
        Labels these as table values to report, not geometry.
    """

    tdg: str
    table_group: str
    deflection_deg: float
    table_deflection_deg: int
    values_ft: dict
    provenance: Provenance

    def as_dict(self) -> dict[str, Any]:
        """Plain-data form for the JSON report."""
        return {
            "tdg": self.tdg,
            "table_group": self.table_group,
            "deflection_deg": self.deflection_deg,
            "table_deflection_deg": self.table_deflection_deg,
            "values_ft": dict(self.values_ft),
            "provenance": self.provenance.as_dict(),
        }


# ------------------------------------------------------------------------------------
# data
# ------------------------------------------------------------------------------------


@functools.lru_cache(maxsize=None)
def tables() -> dict[str, Any]:
    """The parsed ``standards.toml`` (cached; treat as read-only)."""
    with open(_DATA_FILE, "rb") as fh:
        return tomllib.load(fh)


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


def _in_band(value: float | None, lo: float | None, hi: float | None) -> bool:
    # Bands are half-open [lo, hi) as the tables are written ("15 to < 24").
    if lo is None and hi is None:
        return True
    if value is None:
        return False
    if lo is not None and value < lo:
        return False
    if hi is not None and value >= hi:
        return False
    return True


def _matches(row: dict, quantities: dict[str, float | None]) -> bool:
    for name, value in quantities.items():
        if not _in_band(value, row.get(f"{name}_min"), row.get(f"{name}_max")):
            return False
    return True


def _band_text(row: dict, name: str, label: str, unit: str) -> str | None:
    lo, hi = row.get(f"{name}_min"), row.get(f"{name}_max")
    if lo is None and hi is None:
        return None
    if lo is None:
        return f"{label} < {hi:g} {unit}"
    if hi is None:
        return f"{label} >= {lo:g} {unit}"
    return f"{label} {lo:g} to < {hi:g} {unit}"


def _row_text(row: dict, names: dict[str, tuple[str, str]], head: str = "") -> str:
    parts = [head] if head else []
    for name, (label, unit) in names.items():
        text = _band_text(row, name, label, unit)
        if text:
            parts.append(text)
    return ", ".join(parts)


def _to_ft(metres: float | None) -> float | None:
    # Round away the last bits of the ft -> m -> ft round trip so that a database value
    # of exactly 15.0 ft lands in the band that starts at 15 ft.
    return None if metres is None else round(metres / FT, 6)


# ------------------------------------------------------------------------------------
# classification (pure functions of dimensions)
# ------------------------------------------------------------------------------------


def _rank(letter: str) -> int:
    return CODE_LETTERS.index(letter)


def icao_code_letter(
    wingspan: float | None, omgws: float | None = None, edition: str = "2018"
) -> StandardValue:
    """ICAO aerodrome reference code letter.

    Parameters
    ----------
    wingspan : float or None
        Wingspan in metres.
    omgws : float, optional
        Outer main gear wheel span (outer tyre edge to outer tyre edge), metres. Used by
        the older rule only.
    edition : {"2018", "2013"}
        ``"2018"``: 8th edition rule, wingspan only. ``"2013"``: editions up to 2016,
        the more demanding of wingspan and OMGWS.

    Returns
    -------
    StandardValue
        ``value`` is the letter, or ``None`` when the dimensions are unknown or beyond
        code F (the provenance row then says why).
    """
    old = str(edition) in ("2013", "older", "icao-2013")
    data = tables()["icao_2013" if old else "icao_2018"]
    rows = data["code_letter"]
    notes: list[str] = []
    span_letter = None
    for row in rows:
        if wingspan is not None and _in_band(wingspan, row.get("wingspan_min"), row.get("wingspan_max")):
            span_letter = row["letter"]
    letter = span_letter
    row_text = f"wingspan {wingspan:g} m -> {span_letter}" if wingspan is not None else "wingspan unknown"
    if old:
        gear_letter = None
        if omgws is not None:
            for row in rows:
                if _in_band(omgws, row.get("omgws_min"), row.get("omgws_max")):
                    # D and E share the OMGWS band 9 to < 14 m: the first (D) is the
                    # letter the gear alone demands.
                    gear_letter = row["letter"]
                    break
        row_text += f"; OMGWS {omgws:g} m -> {gear_letter}" if omgws is not None else "; OMGWS unknown"
        candidates = [x for x in (span_letter, gear_letter) if x is not None]
        letter = max(candidates, key=_rank) if candidates else None
        if wingspan is None or omgws is None:
            notes.append("one of wingspan and OMGWS unknown: letter from the other alone")
    if wingspan is not None and span_letter is None and wingspan >= 80.0:
        notes.append("wingspan beyond code F (80 m)")
        letter = None
    return StandardValue(
        letter,
        "",
        Provenance(
            rule="aerodrome reference code letter",
            source=data["title"],
            edition=data["edition"],
            row=row_text,
            status=data["status"],
            citation=data["citation"],
            notes=tuple(notes),
        ),
        {"wingspan": wingspan, "omgws": omgws},
    )


def faa_adg(wingspan: float | None, tail_height: float | None = None) -> StandardValue:
    """FAA Airplane Design Group by the more demanding of wingspan and tail height.

    Parameters
    ----------
    wingspan, tail_height : float or None
        Metres. An unknown tail height leaves the group to the wingspan (noted).

    Returns
    -------
    StandardValue
        ``value`` is ``"I"``..``"VI"`` or ``None`` when out of the table.
    """
    data = tables()["faa"]["adg"]
    span_ft, tail_ft = _to_ft(wingspan), _to_ft(tail_height)
    by_span = by_tail = None
    for row in data["rows"]:
        if span_ft is not None and _in_band(span_ft, row.get("wingspan_ft_min"), row.get("wingspan_ft_max")):
            by_span = row["group"]
        if tail_ft is not None and _in_band(tail_ft, row.get("tail_height_ft_min"), row.get("tail_height_ft_max")):
            by_tail = row["group"]
    candidates = [g for g in (by_span, by_tail) if g is not None]
    group = max(candidates, key=ADG_GROUPS.index) if candidates else None
    notes = []
    if tail_height is None:
        notes.append("tail height unknown: group by wingspan only")
    if span_ft is not None and by_span is None:
        notes.append("wingspan outside the ADG table")
    return StandardValue(
        group,
        "",
        Provenance(
            rule="Airplane Design Group (ADG)",
            source="FAA AC 150/5300-13B",
            edition="13B",
            row=f"wingspan {span_ft} ft -> {by_span}; tail height {tail_ft} ft -> {by_tail}",
            status=data["status"],
            citation=data["citation"],
            notes=tuple(notes),
        ),
        {"wingspan": wingspan, "tail_height": tail_height},
    )


def faa_tdg(main_gear_width: float, cockpit_to_main_gear: float) -> StandardValue:
    """FAA Taxiway Design Group (13B groups) from MGW and CMG.

    Parameters
    ----------
    main_gear_width : float
        MGW, outer tyre edge to outer tyre edge, metres.
    cockpit_to_main_gear : float
        CMG, pilot's eye to main gear turn centre, metres.

    Returns
    -------
    StandardValue
        ``value`` is one of ``1A 1B 2A 2B 3 4 5 6``. The chart boxes are inferred
        from the FAA database ([unverified]); use the FAA-assigned TDG when there is one.
    """
    data = tables()["faa"]["tdg"]
    mgw_ft, cmg_ft = _to_ft(main_gear_width), _to_ft(cockpit_to_main_gear)
    for row in data["rows"]:
        if _matches(row, {"mgw_ft": mgw_ft, "cmg_ft": cmg_ft}):
            text = _row_text(row, {"mgw_ft": ("MGW", "ft"), "cmg_ft": ("CMG", "ft")}, f"TDG {row['group']}")
            return StandardValue(
                row["group"],
                "",
                Provenance(
                    rule="Taxiway Design Group (TDG)",
                    source="FAA AC 150/5300-13B",
                    edition="13B",
                    row=text,
                    status=data["status"],
                    citation=data["citation"],
                ),
                {"main_gear_width": main_gear_width, "cockpit_to_main_gear": cockpit_to_main_gear},
            )
    raise DxfturnError(  # pragma: no cover - the boxes cover the quadrant
        f"MGW {mgw_ft} ft / CMG {cmg_ft} ft is outside the TDG table"
    )


# ------------------------------------------------------------------------------------
# rule look-ups for an aircraft
# ------------------------------------------------------------------------------------


def _estimated_notes(aircraft: Any, fields: tuple[str, ...]) -> list[str]:
    est = set(getattr(aircraft, "estimated", ()) or ())
    return [f"{f} is estimated, not sourced" for f in fields if f in est]


def _letter_for(aircraft: Any, standard: str) -> StandardValue:
    if getattr(aircraft, "wingspan", None) is None and standard == "icao":
        raise DxfturnError(
            f"aircraft {aircraft.name!r} has no wingspan: the ICAO code letter cannot be found; "
            "add `wingspan` to its file"
        )
    sv = icao_code_letter(
        aircraft.wingspan, aircraft.main_gear_width, "2013" if standard == "icao-2013" else "2018"
    )
    if sv.value is None:
        raise DxfturnError(
            f"aircraft {aircraft.name!r} is outside the ICAO code letter table ({sv.provenance.row}); "
            "give the margin on the command line"
        )
    return sv


def _adg_for(aircraft: Any) -> tuple[str, str]:
    """ADG of an aircraft: the FAA-assigned one when present, else computed."""
    cls = getattr(aircraft, "classification", None) or {}
    assigned = cls.get("faa_adg")
    if assigned and cls.get("faa_adg_source", "faa") != "computed":
        return str(assigned), "FAA-assigned ADG"
    sv = faa_adg(aircraft.wingspan, getattr(aircraft, "tail_height", None))
    if sv.value is None:
        raise DxfturnError(f"aircraft {aircraft.name!r}: ADG cannot be determined ({sv.provenance.row})")
    return sv.value, f"ADG computed from dimensions ({sv.provenance.row}) [unverified]"


def _tdg_for(aircraft: Any) -> tuple[str, str]:
    """TDG of an aircraft: the FAA-assigned one when present, else computed."""
    cls = getattr(aircraft, "classification", None) or {}
    assigned = cls.get("faa_tdg")
    if assigned and cls.get("faa_tdg_source", "faa") != "computed":
        return str(assigned), "FAA-assigned TDG"
    sv = faa_tdg(aircraft.main_gear_width, aircraft.cockpit_to_main_gear)
    return sv.value, f"TDG computed from MGW and CMG ({sv.provenance.row}) [unverified]"


def _pick(rows: list[dict], letter: str | None, quantities: dict[str, float | None]) -> dict | None:
    for row in rows:
        if letter is not None and row.get("letter") not in (None, letter):
            continue
        if _matches(row, quantities):
            return row
    return None


_ICAO_ROW_LABELS = {
    "wheelbase": ("wheelbase", "m"),
    "omgws": ("OMGWS", "m"),
}


def _icao_lookup(aircraft: Any, standard: str, table: str, rule: str, on_curve: bool = False) -> StandardValue:
    key = "icao_2013" if standard == "icao-2013" else "icao_2018"
    data = tables()[key]
    omgws = aircraft.main_gear_width
    wheelbase = getattr(aircraft, "nose_gear_to_main_gear", None)
    notes = _estimated_notes(aircraft, ("nose_gear_to_main_gear", "wingspan", "main_gear_width"))
    letter_sv = None
    letter = None
    if standard == "icao-2013" or table == "wingtip_clearance":
        letter_sv = _letter_for(aircraft, standard)
        letter = letter_sv.value
    if table == "wingtip_clearance" and key == "icao_2018":
        # No 8th-edition wingtip table in the reference: older table by the 2018 letter.
        data_tab = tables()[data["wingtip_clearance_from"]]
        rows = data_tab["wingtip_clearance"]
        notes.append("8th-edition wingtip clearance table not available: older table by code letter")
        src = data_tab
    else:
        rows = data[table]
        src = data
    row = _pick(rows, letter, {"wheelbase": wheelbase, "omgws": omgws})
    if row is None:
        raise DxfturnError(
            f"aircraft {aircraft.name!r} (OMGWS {omgws:g} m, letter {letter}) is outside the "
            f"{src['title']} {rule} table; give the value on the command line"
        )
    value = float(row["value"])
    head = f"code letter {letter}" if row.get("letter") else ""
    text = _row_text(row, _ICAO_ROW_LABELS, head)
    if on_curve and "value_curve" in row:
        wmin = row.get("curve_wheelbase_min", 0.0)
        if wheelbase is not None and wheelbase >= wmin:
            value = float(row["value_curve"])
            text += f", on a curve with wheelbase >= {wmin:g} m"
    if letter_sv is not None:
        text += f" (letter from {letter_sv.provenance.row})"
    status = src["status"]
    if letter_sv is not None and letter_sv.provenance.status == "unverified":
        status = "unverified"
    return StandardValue(
        value,
        "m",
        Provenance(rule, src["title"], src["edition"], text, status, src["citation"], tuple(notes)),
        {"omgws": omgws, "wheelbase": wheelbase, "wingspan": aircraft.wingspan, "code_letter": letter},
    )


def gear_margin(aircraft: Any, standard: str = "icao", on_curve: bool = False) -> StandardValue:
    """Minimum clearance from the outer main wheel edge to the pavement edge.

    ICAO calls it the clearance distance M; the FAA the taxiway edge safety margin
    (TESM). For ``"faa"`` the ADG-based margins of the older editions [book] are used,
    by the FAA-assigned ADG when the aircraft carries one.

    Parameters
    ----------
    aircraft : Aircraft
        Needs ``main_gear_width``, ``nose_gear_to_main_gear``, ``wingspan``,
        ``tail_height`` and ``classification``.
    standard : {"icao", "icao-2013", "faa"}
    on_curve : bool
        Apply the 8th-edition curve value (4 m instead of 3 m for OMGWS 6 to < 9 m with
        wheelbase >= 18 m). The older editions use the same M on curves.

    Returns
    -------
    StandardValue
        Metres, with provenance.
    """
    std = normalise_standard(standard)
    if std == "faa":
        data = tables()["faa"]["tesm_adg"]
        adg, how = _adg_for(aircraft)
        row = next((r for r in data["rows"] if r["adg"] == adg), None)
        if row is None:
            raise DxfturnError(f"aircraft {aircraft.name!r} has ADG {adg!r}, not an FAA group "
                               f"({', '.join(ADG_GROUPS)}); correct classification.faa_adg in its file")
        return StandardValue(
            row["value_ft"] * FT,
            "m",
            Provenance(
                "taxiway edge safety margin (TESM)",
                "FAA AC 150/5300-13 (1989) via Horonjeff",
                "ADG-based (13B TDG-based values not shipped)",
                f"ADG {adg}: {row['value_ft']:g} ft ({how})",
                data["status"],
                data["citation"],
                tuple(_estimated_notes(aircraft, ("wingspan", "tail_height"))),
            ),
            {"adg": adg, "value_ft": row["value_ft"]},
        )
    return _icao_lookup(aircraft, std, "clearance_m", "clearance distance M (outer main wheel to edge)", on_curve)


def taxiway_width(aircraft: Any, standard: str = "icao") -> StandardValue:
    """Minimum straight taxiway width for the aircraft.

    Parameters
    ----------
    aircraft : Aircraft
    standard : {"icao", "icao-2013", "faa"}
        ``"faa"`` uses 13B Table 4-2 by TDG (FAA-assigned TDG when present).

    Returns
    -------
    StandardValue
        Metres, with provenance.
    """
    std = normalise_standard(standard)
    if std == "faa":
        data = tables()["faa"]["taxiway_width_13b"]
        tdg, how = _tdg_for(aircraft)
        row = next((r for r in data["rows"] if r["tdg"] == tdg), None)
        if row is None:
            raise DxfturnError(
                f"aircraft {aircraft.name!r} has TDG {tdg!r}, not a 13B group (1A..6); "
                "give the taxiway width on the command line"
            )
        return StandardValue(
            row["value_ft"] * FT,
            "m",
            Provenance(
                "taxiway width",
                "FAA AC 150/5300-13B",
                "13B",
                f"Table 4-2, TDG {tdg}: {row['value_ft']:g} ft ({how})",
                data["status"],
                data["citation"],
            ),
            {"tdg": tdg, "value_ft": row["value_ft"]},
        )
    return _icao_lookup(aircraft, std, "taxiway_width", "taxiway width")


#: Where an aircraft moves, which sets the wingtip-to-object requirement (``--context``).
CONTEXTS = ("taxiway", "apron-taxiway", "stand-taxilane", "stand")


def normalise_context(context: str) -> str:
    """A context name as :data:`CONTEXTS` spells it; raises DxfturnError for others."""
    text = str(context).strip().lower().replace("_", "-").replace(" ", "-")
    text = {"apron": "apron-taxiway", "taxilane": "stand-taxilane", "aircraft-stand": "stand"}.get(text, text)
    if text not in CONTEXTS:
        raise DxfturnError(f"context {context!r} is not one of {', '.join(CONTEXTS)}")
    return text


def wingtip_clearance(aircraft: Any, standard: str = "icao", context: str = "taxiway",
                      taxilane: bool = False) -> StandardValue:
    """Clearance the aircraft's swept wingtip must keep from an object.

    Parameters
    ----------
    aircraft : Aircraft
    standard : {"icao", "icao-2013", "faa"}
    context : {"taxiway", "apron-taxiway", "stand-taxilane", "stand"}
        Where the aircraft moves.
    taxilane : bool
        Old spelling of ``context="stand-taxilane"``.

    Returns
    -------
    StandardValue
        Metres, with provenance.

    Notes
    -----
    ICAO, on a taxiway or an apron taxiway and on a stand taxilane: Annex 14 Table 3-1's
    centre line to object separation S for the aircraft's code letter, less the
    aircraft's own semi-span. Table 3-1 is S = semi-span + lateral deviation + clearance
    increment, so with the nominal path modelled exactly the wingtip track must keep
    S - semi-span from an object: on a straight that is exactly Table 3-1's test, on a
    curve it applies to the swept wingtip. On a stand: the 3.13.6 clearances (3 / 4.5 /
    7.5 m). The 8th edition's reduced separations are not used (not verified here).

    FAA: 0.2 x wingspan + 10 ft on taxiways (apron taxiways included), 0.1 x wingspan
    + 10 ft on taxilanes [unverified]. The reference gives no FAA value for a stand:
    the taxilane rule is applied there, and the provenance says so.
    """
    ctx = normalise_context("stand-taxilane" if taxilane else context)
    std = normalise_standard(standard)
    if std == "faa":
        if aircraft.wingspan is None:
            raise DxfturnError(f"aircraft {aircraft.name!r} has no wingspan: the FAA wingtip clearance needs it")
        data = tables()["faa"]["wingtip_clearance"]
        kind = "taxiway" if ctx in ("taxiway", "apron-taxiway") else "taxilane"
        rule = data[kind]
        value = rule["factor"] * aircraft.wingspan + rule["constant_ft"] * FT
        notes = _estimated_notes(aircraft, ("wingspan",))
        if ctx == "stand":
            notes.append("no FAA stand clearance in the reference: the taxilane rule is applied on the stand")
        return StandardValue(
            value,
            "m",
            Provenance(
                f"wingtip clearance ({ctx})",
                "FAA AC 150/5300-13A/13B",
                "13A/13B",
                f"{kind}: {rule['factor']:g} x wingspan {aircraft.wingspan:g} m + {rule['constant_ft']:g} ft",
                data["status"],
                data["citation"],
                tuple(notes),
            ),
            {"wingspan": aircraft.wingspan, "context": ctx},
        )
    if ctx == "stand":
        sv = _icao_lookup(aircraft, std, "wingtip_clearance", "wingtip clearance to an object (stand)")
        return StandardValue(sv.value, sv.unit, replace(sv.provenance, row=sv.provenance.row + ", Annex 14 3.13.6"),
                             {**sv.inputs, "context": ctx})
    if aircraft.wingspan is None:
        raise DxfturnError(f"aircraft {aircraft.name!r} has no wingspan: the {ctx} wingtip clearance "
                           "(Annex 14 Table 3-1 separation less the semi-span) needs it; give --wingtip-clearance")
    letter_sv = _letter_for(aircraft, std)
    letter = letter_sv.value
    old = tables()["icao_2013"]
    column = "taxiway_to_object" if ctx in ("taxiway", "apron-taxiway") else "taxilane_to_object"
    row = next((r for r in old[column] if r["letter"] == letter), None)
    if row is None:
        raise DxfturnError(f"aircraft {aircraft.name!r}: no Table 3-1 separation for code letter {letter}; "
                           "give --wingtip-clearance")
    sep = float(row["value"])
    value = sep - aircraft.wingspan / 2.0
    what = ("taxiway (other than stand taxilane) centre line to object" if column == "taxiway_to_object"
            else "aircraft stand taxilane centre line to object")
    notes = _estimated_notes(aircraft, ("wingspan",))
    notes.append("Table 3-1 of the 7th edition and earlier: the 8th edition's separations are not used")
    status = "unverified" if letter_sv.provenance.status == "unverified" else old["status"]
    return StandardValue(
        value,
        "m",
        Provenance(
            f"wingtip clearance to an object ({ctx})",
            old["separation_source"],
            "Table 3-1 (7th edition)",
            f"code letter {letter}: {what} {sep:g} m less semi-span {aircraft.wingspan / 2.0:g} m "
            f"(letter from {letter_sv.provenance.row})",
            status,
            old["separation_source"],
            tuple(notes),
        ),
        {"wingspan": aircraft.wingspan, "code_letter": letter, "separation": sep, "context": ctx},
    )


def _table_group(tdg: str) -> str:
    text = str(tdg).strip().upper()
    if text in ("1", "1A", "1B"):
        return "1"
    if text in ("2", "2A", "2B"):
        return "2"
    if text in ("3", "4", "5", "6", "7"):
        return text
    raise DxfturnError(f"unknown TDG {tdg!r}; use 1A, 1B, 2A, 2B, 3, 4, 5, 6 (or the 13A groups 1..7)")


def tdg_fillet_row(tdg: str, deflection_deg: float) -> FilletRow:
    """13A TDG fillet table values for the tabulated deflection nearest a turn's.

    Parameters
    ----------
    tdg : str
        13B TDG (``"1A"``... ``"6"``, mapped to the 13A groups 1-6) or a 13A group
        ``"1"``..``"7"``.
    deflection_deg : float
        The turn's change of direction Delta, degrees (absolute value is used).

    Returns
    -------
    FilletRow
        Values in feet, labelled as table values (their plan layout is not known; do not
        build geometry from them).
    """
    data = tables()["faa"]["fillet_13a"]
    group = _table_group(tdg)
    deflections = data["deflections"]
    delta = abs(float(deflection_deg))
    # Ties go to the larger tabulated deflection, the more demanding column.
    idx = min(range(len(deflections)), key=lambda i: (abs(deflections[i] - delta), -deflections[i]))
    items: dict[str, Any] = {}
    groups = data["groups"]
    sources = ["3/4", group] if group in ("3", "4") else [group]
    for g in sources:
        for item, values in groups[g].items():
            v = values[idx]
            items[item] = None if v == "-" else float(v)
    notes = ["table values to report, not geometry: the plan meaning of W-1..W-3, L-1..L-3 is not known"]
    if abs(deflections[idx] - delta) > 1e-9:
        notes.append(f"Delta {delta:g} deg not tabulated: nearest column {deflections[idx]} deg")
    return FilletRow(
        str(tdg),
        group,
        float(deflection_deg),
        int(deflections[idx]),
        items,
        Provenance(
            "TDG fillet dimensions",
            "FAA AC 150/5300-13A",
            "13A",
            f"TDG {group} table, Delta {deflections[idx]} deg column",
            data["status"],
            data["citation"],
            tuple(notes),
        ),
    )


def horonjeff_fillet(adg: str) -> dict[str, Any]:
    """Horonjeff Table 6-23 (AC 150/5300-13, 1989) values for an ADG, in feet.

    Parameters
    ----------
    adg : str
        ``"I"``..``"VI"``.

    Returns
    -------
    dict
        ``values_ft`` (item -> feet) and ``provenance``.
    """
    data = tables()["horonjeff_6_23"]
    key = str(adg).strip().upper()
    if key not in data["groups"]:
        raise DxfturnError(f"unknown ADG {adg!r}; use one of {', '.join(data['groups'])}")
    i = data["groups"].index(key)
    items = {k: float(v[i]) for k, v in data.items() if isinstance(v, list) and k != "groups"}
    return {
        "adg": key,
        "values_ft": items,
        "provenance": Provenance(
            "fillet design by ADG",
            "Horonjeff (AC 150/5300-13, 1989)",
            "1989",
            f"Table 6-23, ADG {key}",
            data["status"],
            data["citation"],
        ),
    }

