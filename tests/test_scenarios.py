"""The seed study's scenarios (NTUA "Aircraft Turn"), rebuilt as drawing-level fixtures.

One small-aircraft layout: a 45 m runway, a 90-degree turn-off (R 50 m) onto a link
taxiway, a 90-degree turn onto a parallel taxiway. Taxiways are 15 m wide (code C)
with curve widening of 6 m on each side of every curve (from 30 m before it to 90 m
after it), so an A319 fits with ICAO's
3 m margin. Each scenario runs the real command line on a real DXF and reads its JSON
report, as a designer's regression test would. The layout is drawn by
``conftest.draw_scenario``.
"""
import json

import pytest

from conftest import invoke
from conftest import SCENARIO_TAXIWAY as TAXIWAY, draw_scenario


def analyse(path, aircraft, *extra):
    res = invoke(path, "-a", aircraft, "--no-envelope", "--fillet", "none", "--fail-on-violation", *extra)
    rep = json.loads(path.with_name(path.stem + "_dxfturn.json").read_text())
    return res, rep["routes"][0]


def test_a319_passes_everywhere(tmp_path):
    # nothing on the obstacle layers: stated, or the run would be incomplete
    res, route = analyse(draw_scenario(tmp_path / "ok.dxf"), "A319", "--no-obstacles")
    assert res.exit_code == 0, res.output
    assert [v for v in route["violations"] if v["severity"] == "violation"] == []
    m = route["min_gear_edge_margin"]["value"]
    assert 3.0 <= m < 3.2   # the straights set it: (15 - 8.95) / 2 = 3.025 m
    assert m == pytest.approx((TAXIWAY - 8.95) / 2, abs=0.01)
    assert "no violations" in res.output


def test_runway_only_fails_at_every_turn_off(tmp_path):
    res, route = analyse(draw_scenario(tmp_path / "rwy.dxf", runway_only=True), "A319")
    assert res.exit_code == 1
    pave = [v for v in route["violations"] if v["kind"] == "pavement"]
    assert pave
    # the first violation starts where the gear leaves the runway edge area at the turn-off
    first = min(v["station_start"] for v in pave)
    assert 380 < first < 460
    assert min(v["worst"] for v in pave) < -100  # far off any pavement on the parallel taxiway


def test_obstacle_on_the_wingtip_path(tmp_path):
    from dxfturn.rules.aircraft import find_aircraft

    tip_y = find_aircraft("A319").wingtip[1]
    res, route = analyse(draw_scenario(tmp_path / "obs.dxf", obstacle_on_wingtip=True, wingtip_y=tip_y), "A319")
    assert res.exit_code == 1
    (v,) = [v for v in route["violations"] if v["kind"] == "obstacle" and v["part"] == "wingtip"]
    assert v["side"] == "left"
    assert v["worst"] == pytest.approx(0.0, abs=1e-6)
    assert route["min_obstacle_clearance"]["value"] == pytest.approx(0.0, abs=1e-6)


def test_a380_on_small_aircraft_taxiways(tmp_path):
    res, route = analyse(draw_scenario(tmp_path / "a380.dxf"), "A388")
    assert res.exit_code == 1
    pave = [v for v in route["violations"] if v["kind"] == "pavement"]
    # too narrow on the straights: (15 - 14.336)/2 = 0.33 m < 4 m on both sides ...
    lengths = [v["station_end"] - v["station_start"] for v in pave]
    assert max(lengths) > 250   # the 400 m parallel taxiway, less the widened curve exit
    assert {v["side"] for v in pave} == {"left", "right"}
    # ... and worse in the curves, where the inner gear runs off the pavement
    assert min(v["worst"] for v in pave) < 0.33 - 0.01
    assert "violation" in res.output
