"""The seed study's scenarios (NTUA "Aircraft Turn"), rebuilt as drawing-level fixtures.

One small-aircraft layout: a 45 m runway, a 90-degree turn-off (R 50 m) onto a link
taxiway, a 90-degree turn onto a parallel taxiway. Taxiways are 15 m wide (code C)
with curve widening of 6 m on each side of every curve (from 30 m before it to 90 m
after it), so an A319 fits with ICAO's
3 m margin. Each scenario runs the real command line on a real DXF and reads its JSON
report, as a designer's regression test would.
"""
import json
import math

import ezdxf
import numpy as np
import pytest
import shapely
import shapely.ops
from shapely.geometry import LineString

from conftest import invoke

R = 50.0
TAXIWAY = 15.0
WIDENING = 6.0


def centerline():
    """Runway centerline start -> turn-off -> link -> turn -> parallel taxiway."""
    pts = [(-400.0, 0.0), (0.0, 0.0)]                      # on the runway, heading +x
    arc1 = [(R * math.sin(t), R - R * math.cos(t)) for t in np.linspace(0, math.pi / 2, 46)]
    link_end = (R, R + 150.0)
    c2 = (R + R, link_end[1])                               # right turn back to +x
    arc2 = [(c2[0] - R * math.cos(t), c2[1] + R * math.sin(t)) for t in np.linspace(0, math.pi / 2, 46)]
    end = (c2[0] + 400.0, c2[1] + R)
    return pts, arc1, link_end, arc2, end


def build(path, *, runway_only=False, obstacle_on_wingtip=False, wingtip_y=None):
    doc = ezdxf.new("R2013", setup=True)
    doc.header["$INSUNITS"] = 6
    msp = doc.modelspace()
    pts, arc1, link_end, arc2, end = centerline()
    # the route: exact bulge arcs (left 90, then right 90)
    b = math.tan(math.radians(90) / 4)
    msp.add_lwpolyline([(*pts[0], 0, 0, 0), (0.0, 0.0, 0, 0, b), (R, R, 0, 0, 0),
                        (*link_end, 0, 0, -b), (link_end[0] + R, link_end[1] + R, 0, 0, 0), (*end, 0, 0, 0)],
                       format="xyseb", dxfattribs={"layer": "TWY_CL"})
    runway = shapely.box(-600, -22.5, 600, 22.5)
    cl = LineString([pts[0]] + arc1 + [link_end] + arc2 + [end])
    taxi = cl.buffer(TAXIWAY / 2, cap_style="flat", join_style="round")
    # curve widening from 30 m before each curve to 90 m after it (lambda_max comes after the PT)
    s1 = 400.0 + R * math.pi / 2
    curves = shapely.union_all([shapely.ops.substring(cl, a, b).buffer(TAXIWAY / 2 + WIDENING, cap_style="flat")
                                for a, b in ((370.0, s1 + 90.0), (s1 + 120.0, s1 + 150.0 + R * math.pi / 2 + 90.0))])
    taxi = taxi.union(curves).union(shapely.box(end[0] - 1, end[1] - 40, end[0] + 60, end[1] + 40))
    pieces = [runway] if runway_only else [runway, taxi]
    for poly in pieces:
        msp.add_lwpolyline(list(poly.exterior.coords)[:-1], close=True, dxfattribs={"layer": "PAVEMENT"})
    if obstacle_on_wingtip:
        # a light mast right on the left wingtip's path along the parallel taxiway
        msp.add_circle((end[0] - 200.0, end[1] + wingtip_y), 0.3, dxfattribs={"layer": "OBSTACLES"})
    doc.saveas(path)
    return path


def analyse(path, aircraft, *extra):
    res = invoke(path, "-a", aircraft, "--no-envelope", "--fillet", "none", "--fail-on-violation", *extra)
    rep = json.loads(path.with_name(path.stem + "_dxfturn.json").read_text())
    return res, rep["routes"][0]


def test_a319_passes_everywhere(tmp_path):
    # nothing on the obstacle layers: stated, or the run would be incomplete
    res, route = analyse(build(tmp_path / "ok.dxf"), "A319", "--no-obstacles")
    assert res.exit_code == 0, res.output
    assert [v for v in route["violations"] if v["severity"] == "violation"] == []
    m = route["min_gear_edge_margin"]["value"]
    assert 3.0 <= m < 3.2   # the straights set it: (15 - 8.95) / 2 = 3.025 m
    assert m == pytest.approx((TAXIWAY - 8.95) / 2, abs=0.01)
    assert "no violations" in res.output


def test_runway_only_fails_at_every_turn_off(tmp_path):
    res, route = analyse(build(tmp_path / "rwy.dxf", runway_only=True), "A319")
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
    res, route = analyse(build(tmp_path / "obs.dxf", obstacle_on_wingtip=True, wingtip_y=tip_y), "A319")
    assert res.exit_code == 1
    (v,) = [v for v in route["violations"] if v["kind"] == "obstacle" and v["part"] == "wingtip"]
    assert v["side"] == "left"
    assert v["worst"] == pytest.approx(0.0, abs=1e-6)
    assert route["min_obstacle_clearance"]["value"] == pytest.approx(0.0, abs=1e-6)


def test_a380_on_small_aircraft_taxiways(tmp_path):
    res, route = analyse(build(tmp_path / "a380.dxf"), "A388")
    assert res.exit_code == 1
    pave = [v for v in route["violations"] if v["kind"] == "pavement"]
    # too narrow on the straights: (15 - 14.336)/2 = 0.33 m < 4 m on both sides ...
    lengths = [v["station_end"] - v["station_start"] for v in pave]
    assert max(lengths) > 250   # the 400 m parallel taxiway, less the widened curve exit
    assert {v["side"] for v in pave} == {"left", "right"}
    # ... and worse in the curves, where the inner gear runs off the pavement
    assert min(v["worst"] for v in pave) < 0.33 - 0.01
    assert "violation" in res.output
