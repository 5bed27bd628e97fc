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
