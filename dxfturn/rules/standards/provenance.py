"""What a standard look-up returns: the value with its provenance (plain data).

:class:`Provenance` says which rule of which edition and which table row supplied a
value and how sure it is (``status``); :class:`StandardValue` carries a value with it,
:class:`FilletRow` a column of the 13A TDG fillet table. Each has ``as_dict`` for the
JSON report.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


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
