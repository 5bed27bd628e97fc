"""Aircraft with the same analysis data are analysed once in a fleet (rules.aircraft.twins).

The claim: an analysis reads only the aircraft's analysis data, so a type whose data
equals an earlier one's gets that one's results, number for number. The oracle is the
full run of the twin on its own: its report must equal the fleet's entry for it key by
key, but for the mark that says whose analysis it is.
"""
import math
from pathlib import Path

import pytest

import dxfturn
from dxfturn.rules.aircraft.library import library
from dxfturn.rules.aircraft.twins import IDENTITY, analysis_key, twins

SAMPLES = Path(__file__).resolve().parents[1] / "samples"


def test_the_library_twins_differ_only_in_what_names_them():
    lib = library()
    same = twins(lib)
    pairs = [(lib[j], lib[i]) for i, j in enumerate(same) if j is not None]
    assert pairs, "the library has types filed twice with the same data"
    for a, b in pairs:
        assert analysis_key(a) == analysis_key(b) and a.code != b.code
        for f in a.__dataclass_fields__:
            if f not in IDENTITY:
                va, vb = getattr(a, f), getattr(b, f)
                assert repr(va) == repr(vb), f
    # and the key sees a change of any number an analysis reads
    a = pairs[0][0]
    from dataclasses import replace
    assert analysis_key(replace(a, wingspan=a.wingspan + 1e-9)) != analysis_key(a)


def _without(entry, keys=("bounded_by", "created")):
    if isinstance(entry, dict):
        return {k: _without(v, keys) for k, v in entry.items() if k not in keys}
    if isinstance(entry, list):
        return [_without(v, keys) for v in entry]
    if isinstance(entry, float) and math.isnan(entry):
        return "nan"
    return entry


@pytest.mark.parametrize("drawing", ["network.dxf", "junction.dxf"])
def test_a_twin_in_a_fleet_gets_the_result_of_its_own_full_run(drawing):
    src = SAMPLES / drawing
    fleet = dxfturn.run(src, ["MD81", "MD88"], fillets="none")
    alone = dxfturn.run(src, "MD88", fillets="none").report()
    first, twin = (r.report() for r in fleet.results)
    assert all("bounded_by" not in e for e in first["routes"])
    assert twin["routes"] and all(e["bounded_by"] == "MD81" for e in twin["routes"])
    assert _without(twin) == _without(alone)
    # the drawing is the twin's own: its layers carry its code
    assert {f.aircraft for f in fleet.results[1].features} == {"MD88"}


def test_a_twin_with_jobs_is_the_same_and_the_fleet_keeps_its_order():
    src = SAMPLES / "junction.dxf"
    serial = dxfturn.run(src, ["MD88", "B738", "MD81"], fillets="none")
    forked = dxfturn.run(src, ["MD88", "B738", "MD81"], fillets="none", jobs=2)
    assert [r.settings.aircraft.code for r in forked.results] == ["MD88", "B738", "MD81"]
    assert [_without(r.report()) for r in forked.results] == [_without(r.report()) for r in serial.results]
    assert all(e["bounded_by"] == "MD88" for e in forked.results[2].report()["routes"])


def test_a_type_smaller_in_every_dimension_can_come_nearer_an_edge(tmp_path):
    """Why no wider bound is used (rules.aircraft.twins): the A320 is smaller than the
    B744 in every dimension that enters a margin (span, gear width, datum length,
    wheelbase), yet on the same straight it comes nearer the pavement edge, because the
    edge checked is that of a hole between the B744's legs (an unpaved strip 3.5 to 4.2 m
    left of the centerline, on PAVEMENT_HOLES). The A320's outer tyre edge (4.475 m) is
    0.275 m from it; the B744's body gear (2.70 m) 0.8 m and its wing gear (6.3 m) 2.1 m."""
    from conftest import new_drawing, save
    doc, msp = new_drawing()
    msp.add_lwpolyline([(0, 0), (400, 0)], dxfattribs={"layer": "TWY_CL"})
    msp.add_lwpolyline([(-100, -30), (500, -30), (500, 30), (-100, 30)], close=True,
                       dxfattribs={"layer": "PAVEMENT"})
    msp.add_lwpolyline([(150, 3.5), (250, 3.5), (250, 4.2), (150, 4.2)], close=True,
                       dxfattribs={"layer": "PAVEMENT_HOLES"})
    drawing = save(tmp_path, doc, "strip.dxf")
    small, big = (dxfturn.run(drawing, code, fillets="none", draw=False) for code in ("A320", "B744"))
    a, b = small.settings.aircraft, big.settings.aircraft
    for f in ("wingspan", "main_gear_width", "nose_gear_to_main_gear", "cockpit_to_main_gear", "length"):
        assert getattr(a, f) < getattr(b, f), f

    def worst(run):
        return min(e["min_gear_edge_margin"]["value"] for e in run.report()["routes"])
    assert worst(small) == pytest.approx(0.275, abs=1e-3)
    assert worst(big) == pytest.approx(0.8, abs=1e-3)
