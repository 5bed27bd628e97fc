"""Steps shared by the look-ups for an aircraft: the code letter, ADG and TDG a rule
uses, notes on estimated inputs, and the ICAO banded-table look-up (by OMGWS,
wheelbase and code letter) that gives M, the taxiway width and the stand wingtip
clearance.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from dxfturn.errors import DxfturnError
from dxfturn.rules.standards.classify import faa_adg, faa_tdg, icao_code_letter
from dxfturn.rules.standards.provenance import Provenance, StandardValue
from dxfturn.rules.standards.tables import matches, row_text, tables

if TYPE_CHECKING:  # annotations only: the aircraft package imports the standards
    from dxfturn.rules.aircraft.model import Aircraft


def estimated_notes(aircraft: Aircraft, fields: tuple[str, ...]) -> list[str]:
    est = set(aircraft.estimated)
    return [f"{f} is estimated, not sourced" for f in fields if f in est]


def letter_for(aircraft: Aircraft, standard: str) -> StandardValue:
    if aircraft.wingspan is None and standard == "icao":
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


def _faa_assigned(aircraft: Aircraft, group: str) -> str | None:
    """The FAA-assigned ``group`` ("adg" or "tdg") of an aircraft's classification; None
    when it has none, or only one computed from its dimensions."""
    cls = aircraft.classification
    assigned = cls.get(f"faa_{group}")
    if assigned and cls.get(f"faa_{group}_source", "faa") != "computed":
        return str(assigned)
    return None


def adg_for(aircraft: Aircraft) -> tuple[str, str]:
    """ADG of an aircraft: the FAA-assigned one when present, else computed."""
    if (assigned := _faa_assigned(aircraft, "adg")) is not None:
        return assigned, "FAA-assigned ADG"
    sv = faa_adg(aircraft.wingspan, aircraft.tail_height)
    if sv.value is None:
        raise DxfturnError(f"aircraft {aircraft.name!r}: ADG cannot be determined ({sv.provenance.row})")
    return sv.value, f"ADG computed from dimensions ({sv.provenance.row}) [unverified]"


def tdg_for(aircraft: Aircraft) -> tuple[str, str]:
    """TDG of an aircraft: the FAA-assigned one when present, else computed."""
    if (assigned := _faa_assigned(aircraft, "tdg")) is not None:
        return assigned, "FAA-assigned TDG"
    sv = faa_tdg(aircraft.main_gear_width, aircraft.cockpit_to_main_gear)
    return sv.value, f"TDG computed from MGW and CMG ({sv.provenance.row}) [unverified]"


def _pick(rows: list[dict], letter: str | None, quantities: dict[str, float | None]) -> dict | None:
    for row in rows:
        if letter is not None and row.get("letter") not in (None, letter):
            continue
        if matches(row, quantities):
            return row
    return None


_ICAO_ROW_LABELS = {
    "wheelbase": ("wheelbase", "m"),
    "omgws": ("OMGWS", "m"),
}


def icao_lookup(aircraft: Aircraft, standard: str, table: str, rule: str, on_curve: bool = False) -> StandardValue:
    key = "icao_2013" if standard == "icao-2013" else "icao_2018"
    data = tables()[key]
    omgws = aircraft.main_gear_width
    wheelbase = aircraft.nose_gear_to_main_gear
    notes = estimated_notes(aircraft, ("nose_gear_to_main_gear", "wingspan", "main_gear_width"))
    letter_sv = None
    letter = None
    if standard == "icao-2013" or table == "wingtip_clearance":
        letter_sv = letter_for(aircraft, standard)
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
    text = row_text(row, _ICAO_ROW_LABELS, head)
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
