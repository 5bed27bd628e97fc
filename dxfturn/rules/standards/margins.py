"""Margin look-ups: the wheel-to-edge clearance (ICAO M, FAA TESM) and the taxiway width.

Each returns a :class:`~dxfturn.rules.standards.provenance.StandardValue` in metres
with the edition, table row and status that supplied it.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from dxfturn.errors import DxfturnError
from dxfturn.rules.standards.lookup import adg_for, estimated_notes, icao_lookup, tdg_for
from dxfturn.rules.standards.names import ADG_GROUPS, normalise_standard
from dxfturn.rules.standards.provenance import Provenance, StandardValue
from dxfturn.rules.standards.tables import tables
from dxfturn.units import FOOT as FT

if TYPE_CHECKING:  # annotations only: the aircraft package imports the standards
    from dxfturn.rules.aircraft.model import Aircraft


def gear_margin(aircraft: Aircraft, standard: str = "icao", on_curve: bool = False) -> StandardValue:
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
        adg, how = adg_for(aircraft)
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
                tuple(estimated_notes(aircraft, ("wingspan", "tail_height"))),
            ),
            {"adg": adg, "value_ft": row["value_ft"]},
        )
    return icao_lookup(aircraft, std, "clearance_m", "clearance distance M (outer main wheel to edge)", on_curve)


def taxiway_width(aircraft: Aircraft, standard: str = "icao") -> StandardValue:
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
        tdg, how = tdg_for(aircraft)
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
    return icao_lookup(aircraft, std, "taxiway_width", "taxiway width")
