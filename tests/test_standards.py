"""ICAO / FAA tables and look-ups with provenance."""
from __future__ import annotations

import pytest

from dxfturn.rules import standards as st
from dxfturn.rules.aircraft import aircraft_from_dict, find_aircraft
from dxfturn.errors import DxfturnError

FT = 0.3048


def _plane(**kw):
    data = {"name": "T", "cockpit_to_main_gear": 20.0, "main_gear_width": 8.0}
    data.update(kw)
    return aircraft_from_dict(data)


def test_every_table_has_status_and_citation():
    t = st.tables()
    tabs = [t["icao_2013"], t["icao_2018"], t["horonjeff_6_23"]] + [
        v for v in t["faa"].values() if isinstance(v, dict)
    ]
    for tab in tabs:
        assert tab["status"] in ("seed", "book", "unverified")
        assert tab["citation"]
    assert t["icao_2018"]["status"] == "unverified"
    assert t["faa"]["tdg"]["status"] == "unverified"
    assert t["faa"]["tesm_adg"]["status"] == "book"
    assert t["faa"]["fillet_13a"]["status"] == "seed"


def test_gear_margin_icao_2018_by_omgws():
    a = find_aircraft("B744")  # OMGWS 12.6 m
    m = st.gear_margin(a)
    assert m.value == 4.0 and m.unit == "m"
    assert m.provenance.status == "unverified"
    assert "2018" in m.provenance.edition and "OMGWS 9 to < 15 m" in m.provenance.row


def test_gear_margin_curve_rule_for_long_wheelbase():
    a = find_aircraft("B752")  # OMGWS 8.55 m, wheelbase 18.29 m
    assert st.gear_margin(a).value == 3.0
    assert st.gear_margin(a, on_curve=True).value == 4.0
    short = find_aircraft("A320")  # wheelbase 12.64 m
    assert st.gear_margin(short, on_curve=True).value == 3.0


def test_gear_margin_icao_older_by_letter_and_wheelbase():
    m = st.gear_margin(find_aircraft("A320"), "icao-2013")
    assert m.value == 3.0 and m.provenance.status == "seed"
    assert "code letter C" in m.provenance.row and "wheelbase < 18 m" in m.provenance.row
    # A code-C aircraft with a long wheelbase gets 4.5 m (the NTUA B757 case)
    long_c = _plane(wingspan=35.0, nose_gear_to_main_gear=18.5, cockpit_to_main_gear=21.0)
    assert st.gear_margin(long_c, "icao-2013").value == 4.5
    assert st.gear_margin(find_aircraft("A388"), "icao-2013").value == 4.5


def test_gear_margin_faa_tesm_by_adg():
    m = st.gear_margin(find_aircraft("B744"), "faa")
    assert m.value == pytest.approx(15 * FT)
    assert m.provenance.status == "book" and "ADG V" in m.provenance.row
    assert "FAA-assigned" in m.provenance.row


def test_taxiway_width():
    assert st.taxiway_width(find_aircraft("A388")).value == 23.0  # 2018: by OMGWS 14.336
    assert st.taxiway_width(find_aircraft("A388"), "icao-2013").value == 25.0
    assert st.taxiway_width(find_aircraft("B744"), "icao-2013").value == 23.0
    # older letter D depends on OMGWS: B767-300 (10.9 m) 23 m; a narrow-gear D 18 m
    assert st.taxiway_width(find_aircraft("B763"), "icao-2013").value == 23.0
    assert st.taxiway_width(find_aircraft("B752"), "icao-2013").value == 18.0
    w = st.taxiway_width(find_aircraft("B744"), "faa")
    assert w.value == pytest.approx(75 * FT) and w.provenance.status == "unverified"
    assert "TDG 5" in w.provenance.row


def test_wingtip_clearance_by_context():
    """Table 3-1 separation less the semi-span on taxiways and taxilanes (standards.md's
    worked figure: the largest code E aircraft, 65 m, needs 15 / 10 / 7.5 m)."""
    a = find_aircraft("A320")
    icao = st.wingtip_clearance(a)                       # taxiway by default
    assert icao.value == pytest.approx(26.0 - a.wingspan / 2)
    assert "Table 3-1" in icao.provenance.source and icao.inputs["context"] == "taxiway"
    assert st.wingtip_clearance(a, context="apron-taxiway").value == icao.value
    assert st.wingtip_clearance(a, context="stand-taxilane").value == pytest.approx(24.5 - a.wingspan / 2)
    stand = st.wingtip_clearance(a, context="stand")
    assert stand.value == 4.5 and "3.13.6" in stand.provenance.row
    # code E runs up to but not including 65 m
    big = _plane(wingspan=64.99, main_gear_width=12.0)
    for ctx, want in (("taxiway", 15.0), ("stand-taxilane", 10.0), ("stand", 7.5)):
        assert st.wingtip_clearance(big, "icao-2013", context=ctx).value == pytest.approx(want, abs=0.01)
    faa = st.wingtip_clearance(a, "faa")
    assert faa.value == pytest.approx(0.2 * a.wingspan + 10 * FT)
    lane = st.wingtip_clearance(a, "faa", context="stand-taxilane")
    assert lane.value == pytest.approx(0.1 * a.wingspan + 10 * FT)
    assert st.wingtip_clearance(a, "faa", taxilane=True).value == lane.value
    with pytest.raises(DxfturnError, match="not one of"):
        st.wingtip_clearance(a, context="hangar")


def test_estimated_inputs_are_noted():
    m = st.gear_margin(_plane(), "icao-2013")  # wingspan and wheelbase estimated
    assert any("estimated" in n for n in m.provenance.notes)


def test_provenance_serialises():
    d = st.gear_margin(find_aircraft("B744")).as_dict()
    assert set(d) == {"value", "unit", "inputs", "provenance"}
    assert set(d["provenance"]) >= {"rule", "edition", "row", "status", "citation"}


def test_unknown_standard_and_out_of_table():
    with pytest.raises(DxfturnError, match="unknown standard"):
        st.gear_margin(find_aircraft("B744"), "easa")
    huge = _plane(main_gear_width=16.0, wingspan=85.0)
    with pytest.raises(DxfturnError):
        st.gear_margin(huge)
    with pytest.raises(DxfturnError):
        st.taxiway_width(huge, "icao-2013")


def test_tdg_fillet_row():
    r = st.tdg_fillet_row("5", 90)
    assert r.table_group == "5" and r.table_deflection_deg == 90
    assert r.values_ft["R-Fillet"] == 50 and r.values_ft["R-CL"] == 95 and r.values_ft["W-3"] is None
    assert r.provenance.status == "seed"
    assert any("not geometry" in n for n in r.provenance.notes)
    # 13B names map to the 13A groups; 3 and 4 share rows and differ in R-Outer
    assert st.tdg_fillet_row("2B", 45).values_ft["L-1"] == 35
    assert st.tdg_fillet_row("3", 30).values_ft["R-Outer"] == 200
    assert st.tdg_fillet_row("4", 30).values_ft["R-Outer"] == 130
    assert st.tdg_fillet_row("4", 30).values_ft["W-2"] == 35
    near = st.tdg_fillet_row("6", 100)
    assert near.table_deflection_deg == 90 and any("nearest" in n for n in near.provenance.notes)
    assert st.tdg_fillet_row("1A", 180).values_ft["R-Outer"] is None
    with pytest.raises(DxfturnError):
        st.tdg_fillet_row("9", 90)


def test_horonjeff():
    h = st.horonjeff_fillet("IV")
    assert h["values_ft"]["centerline_radius"] == 150 and h["values_ft"]["lead_in_length"] == 250
    assert h["provenance"].status == "book"


def test_tdg_boxes_boundaries():
    assert st.faa_tdg(14.9 * FT, 19.9 * FT).value == "1A"
    assert st.faa_tdg(15.0 * FT, 19.9 * FT).value == "2A"  # exact 15.0 ft after ft -> m -> ft
    assert st.faa_tdg(47.1 * FT, 112.5 * FT).value == "6"
    assert st.faa_tdg(40.7 * FT, 94.4 * FT).provenance.status == "unverified"
