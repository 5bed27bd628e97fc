"""The wingtip clearance look-up: what the swept wingtip must keep from an object.

ICAO on a taxiway, an apron taxiway and a stand taxilane: Annex 14 Table 3-1's centre
line to object separation less the semi-span; on a stand: the 3.13.6 clearances. FAA:
a fraction of the wingspan plus a constant. Change this rule here.
"""
from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

from dxfturn.errors import DxfturnError
from dxfturn.rules.standards.lookup import estimated_notes, icao_lookup, letter_for
from dxfturn.rules.standards.names import normalise_context, normalise_standard
from dxfturn.rules.standards.provenance import Provenance, StandardValue
from dxfturn.rules.standards.tables import tables
from dxfturn.units import FOOT as FT

if TYPE_CHECKING:  # annotations only: the aircraft package imports the standards
    from dxfturn.rules.aircraft.model import Aircraft


def wingtip_clearance(aircraft: Aircraft, standard: str = "icao", context: str = "taxiway",
                      taxilane: bool = False) -> StandardValue:
    """Clearance the aircraft's swept wingtip must keep from an object.

    Parameters
    ----------
    aircraft : Aircraft
    standard : {"icao", "icao-2013", "faa"}
    context : {"taxiway", "apron-taxiway", "stand-taxilane", "stand", "runway"}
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

    Runway: the reference gives no wingtip rule for an aircraft taxiing on a runway;
    the taxiway rule (ICAO: Table 3-1's taxiway column, ``runway_to_object_from`` in
    the tables; FAA: the taxiway factor), the most demanding one documented, is
    applied, and the provenance says so.
    """
    ctx = normalise_context("stand-taxilane" if taxilane else context)
    std = normalise_standard(standard)
    if std == "faa":
        return _faa_wingtip(aircraft, ctx)
    if ctx == "stand":
        sv = icao_lookup(aircraft, std, "wingtip_clearance", "wingtip clearance to an object (stand)")
        return StandardValue(sv.value, sv.unit, replace(sv.provenance, row=sv.provenance.row + ", Annex 14 3.13.6"),
                             {**sv.inputs, "context": ctx})
    return _icao_separation_wingtip(aircraft, std, ctx)


def _faa_wingtip(aircraft: Aircraft, ctx: str) -> StandardValue:
    """FAA: a fraction of the wingspan plus a constant, by taxiway or taxilane (a stand
    takes the taxilane rule, noted)."""
    if aircraft.wingspan is None:
        raise DxfturnError(f"aircraft {aircraft.name!r} has no wingspan: the FAA wingtip clearance needs it")
    data = tables()["faa"]["wingtip_clearance"]
    runway = data.get("runway_from", "taxiway") if ctx == "runway" else None
    kind = runway or ("taxiway" if ctx in ("taxiway", "apron-taxiway") else "taxilane")
    rule = data[kind]
    value = rule["factor"] * aircraft.wingspan + rule["constant_ft"] * FT
    notes = estimated_notes(aircraft, ("wingspan",))
    if ctx == "stand":
        notes.append("no FAA stand clearance in the reference: the taxilane rule is applied on the stand")
    if runway:
        notes.append(f"no FAA wingtip rule for runways in the reference: the {kind} rule is applied on the runway")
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


def _icao_separation_wingtip(aircraft: Aircraft, std: str, ctx: str) -> StandardValue:
    """ICAO off the stand: Table 3-1's centre line to object separation for the code
    letter, less the semi-span."""
    if aircraft.wingspan is None:
        raise DxfturnError(f"aircraft {aircraft.name!r} has no wingspan: the {ctx} wingtip clearance "
                           "(Annex 14 Table 3-1 separation less the semi-span) needs it; give --wingtip-clearance")
    letter_sv = letter_for(aircraft, std)
    letter = letter_sv.value
    old = tables()["icao_2013"]
    if ctx == "runway":
        column = old.get("runway_to_object_from", "taxiway_to_object")
    else:
        column = "taxiway_to_object" if ctx in ("taxiway", "apron-taxiway") else "taxilane_to_object"
    row = next((r for r in old[column] if r["letter"] == letter), None)
    if row is None:
        raise DxfturnError(f"aircraft {aircraft.name!r}: no Table 3-1 separation for code letter {letter}; "
                           "give --wingtip-clearance")
    sep = float(row["value"])
    value = sep - aircraft.wingspan / 2.0
    what = ("taxiway (other than stand taxilane) centre line to object" if column == "taxiway_to_object"
            else "aircraft stand taxilane centre line to object")
    notes = estimated_notes(aircraft, ("wingspan",))
    notes.append("Table 3-1 of the 7th edition and earlier: the 8th edition's separations are not used")
    if ctx == "runway":
        notes.append(old.get("runway_note", "no wingtip rule for runways in the reference: the taxiway rule is applied"))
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
