"""FAA fillet tables: the 13A TDG fillet dimensions and Horonjeff Table 6-23 by ADG.

Table values to report (feet), labelled with their provenance; their plan layout is
not known, so no geometry is built from them.
"""
from __future__ import annotations

from typing import Any

from dxfturn.errors import DxfturnError
from dxfturn.rules.standards.provenance import FilletRow, Provenance
from dxfturn.rules.standards.tables import tables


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

