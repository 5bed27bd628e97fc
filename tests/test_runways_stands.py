"""Runways and stands as drawn (issue 18, deliverable 5): a runway exit, the 180-degree
turn at a runway end (with a turn pad, without one, and with one too small), and the
ways a stand is left forward (drawn drive-through, or ``stand_departure="power-out"``).

Every drawing is synthetic: a runway centre line on RWY_CL in a 45 m (or 30 m) runway,
exit taxiways on TWY_CL, one PAVEMENT outline, stands as STANDS POINTs with XDATA (as
tests/test_pushback.py). The numbers asserted are derived here from the drawing and
the aircraft data (datum length, gear legs, the Annex 14 3.3 clearance), never read
back from the engine's own intermediate values.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from conftest import new_drawing, save
from conftest import nose_in_stand as stand

from dxfturn import pipeline
from dxfturn.rules.aircraft import find_aircraft
from dxfturn.rules.standards.turnpad import design_steering_angle, turn_pad_clearance

A320, B744 = find_aircraft("A320"), find_aircraft("B744")
#: Runway half-length (m): the centre line runs from -L to L, its pavement exactly as long
#: (a runway centre line is drawn end to end).
L = 1000.0
#: The exit: a 90-degree left turn of this radius (m) leaving the runway centre line at
#: the origin, then straight north to a dead end 400 m from the runway.
EXIT_R = 30.0
EXIT_END = 400.0


def lined_up(aircraft) -> float:
    """Where a runway movement from a runway end starts checking (m from the end): the
    datum a datum length ahead of the main gear, the rear-most gear leg behind it, and
    every wheel the Annex 14 3.3 clearance M in from the runway's end edge."""
    rear = max(0.0, -min(leg.x for leg in aircraft.gear_legs))
    return aircraft.datum_length("cockpit") + rear + turn_pad_clearance(aircraft, "icao").value


def by_role(rep: dict) -> dict:
    out = {}
    for r in rep["routes"]:
        out.setdefault(r["role"], []).append(r)
    return out


def edges(route: dict) -> list:
    """The edges of a route's movement, in travel order, with their direction."""
    return [(e["edge"], e["direction"]) for e in route["movement"]["edges"]]


def run(path, aircraft="A320", **kw) -> dict:
    return pipeline.run(path, aircraft, fillets="none", no_obstacles=True, envelope=False, **kw).report()


# -- a runway exit -------------------------------------------------------------------------

def exit_pavement(width: float) -> shapely.Geometry:
    """The 45 m runway and the exit taxiway ``width`` wide along its centre line: no
    fillet at the junction, so a narrow exit's inner edge meets the runway edge at a
    sharp inside corner."""
    rwy = shapely.box(-L, -22.5, L, 22.5)
    arc = [(EXIT_R * math.sin(t), EXIT_R - EXIT_R * math.cos(t)) for t in np.linspace(0.0, math.pi / 2, 181)]
    twy = shapely.LineString(arc + [(EXIT_R, EXIT_END + 60.0)]).buffer(width / 2, cap_style="flat")
    return shapely.union(rwy, twy)


def exit_drawing(folder, width: float, name: str = "exit.dxf", backwards: bool = False):
    """The runway centre line (one LWPOLYLINE on RWY_CL) and the exit (one LWPOLYLINE on
    TWY_CL whose first vertex, on the runway line, carries the arc's bulge); both drawn
    the other way if ``backwards`` (the exit then ends on the runway line)."""
    doc, msp = new_drawing(layers=["RWY_CL", "TWY_CL", "PAVEMENT"])
    bulge = math.tan(math.radians(90.0) / 4)
    rwy = [(-L, 0, 0, 0, 0), (L, 0, 0, 0, 0)]
    twy = [(0, 0, 0, 0, bulge), (EXIT_R, EXIT_R, 0, 0, 0), (EXIT_R, EXIT_END, 0, 0, 0)]
    if backwards:
        rwy = rwy[::-1]
        # reversed, each arc's bulge moves to the vertex it now starts from, negated
        twy = [(EXIT_R, EXIT_END, 0, 0, 0), (EXIT_R, EXIT_R, 0, 0, -bulge), (0, 0, 0, 0, 0)]
    msp.add_lwpolyline(rwy, format="xyseb", dxfattribs={"layer": "RWY_CL"})
    msp.add_lwpolyline(twy, format="xyseb", dxfattribs={"layer": "TWY_CL"})
    msp.add_lwpolyline(list(exit_pavement(width).exterior.coords)[:-1], close=True,
                       dxfattribs={"layer": "PAVEMENT"})
    return save(folder, doc, name)


def exit_and_entry(rep: dict) -> tuple[dict, dict]:
    """The movement from the runway's west end onto the exit, and the one from the
    exit's dead end onto the runway (westward)."""
    roles = by_role(rep)
    rwy = {e["edge"] for r in rep["routes"] for e in r["movement"]["edges"] if e["layer"] == "RWY_CL"}
    exits = [r for r in roles.get("runway-exit", []) if r["movement"]["starts_at_dead_end"]]
    entries = roles.get("runway-entry", [])
    assert len(exits) == 1 and len(entries) == 1, {k: [r["id"] for r in v] for k, v in roles.items()}
    (ex,), (en,) = exits, entries
    # the exit comes off the runway centre line onto the taxiway, the entry the other way
    assert ex["layer"] == "RWY_CL" and edges(ex)[0][0] in rwy and edges(ex)[-1][0] not in rwy
    assert en["layer"] == "TWY_CL" and edges(en)[0][0] not in rwy and edges(en)[-1][0] in rwy
    assert [e for e, _ in edges(en)] == [e for e, _ in edges(ex)][::-1]
    # the exit from the runway's (west) end, the entry from the exit's dead end: both
    # put down there, the exit lined up (see below), the entry at its datum
    assert ex["movement"]["starts_at_dead_end"] and en["movement"]["starts_at_dead_end"]
    assert en["movement"]["checked_from_station"] == 0.0
    return ex, en


def test_a_wide_runway_exit_passes_and_each_movement_has_its_role(tmp_path):
    rep = run(exit_drawing(tmp_path, 60.0))
    ex, en = exit_and_entry(rep)
    for r in (ex, en):
        assert r["verdict"] == "pass" and not r["violations"], r["id"]
    # nothing fails anywhere: the runway's ends included
    assert rep["verdict"] == "pass" and not rep["network"]["violation_places"]


@pytest.mark.parametrize("backwards", [False, True], ids=["drawn-off-the-runway", "drawn-onto-the-runway"])
def test_a_narrow_runway_exit_fails_at_the_inside_corner_of_its_junction(tmp_path, backwards):
    width = 15.0
    rep = run(exit_drawing(tmp_path, width, backwards=backwards))
    ex, en = exit_and_entry(rep)
    # the inside corner: where the exit's inner edge (R - width/2 about the arc's centre)
    # meets the runway edge y = 22.5, with no fillet between them
    inner = EXIT_R - width / 2
    corner = np.array([math.sqrt(inner ** 2 - (EXIT_R - 22.5) ** 2), 22.5])
    # the exit turns left, the entry (tail towards the corner) right: the inner main gear
    for r, side in ((ex, "left"), (en, "right")):
        assert r["verdict"] == "fail", r["id"]
        for v in r["violations"]:
            assert v["kind"] == "pavement" and v["part"].startswith("main gear") and v["side"] == side, v
            assert np.hypot(v["x"] - corner[0], v["y"] - corner[1]) < 5.0, v
    # every place numbered is at that corner: none at the runway's ends
    places = rep["network"]["violation_places"]
    assert places
    for p in places:
        assert np.hypot(p["x"] - corner[0], p["y"] - corner[1]) < 5.0, p


def test_a_runway_movement_starts_lined_up_and_stops_short_of_the_end(tmp_path):
    rep = run(exit_drawing(tmp_path, 60.0))
    d = A320.datum_length("cockpit")
    along = [r for r in rep["routes"] if r["role"] == "taxi" and r["layer"] == "RWY_CL"
             and r["movement"]["starts_at_dead_end"] and r["movement"]["ends_at_dead_end"]]
    assert len(along) == 2          # the runway end to end, each way
    for r in along:
        m = r["movement"]
        assert m["checked_from_station"] == pytest.approx(lined_up(A320), abs=1e-6)
        # the datum stops a datum length short of the far end, where the turn there begins
        assert r["length"] == pytest.approx(2 * L - d, abs=1e-6)
        assert any("lined up" in n for n in m["also"]) and any("short of the runway's end" in n for n in m["also"])
        # lined up, every wheel keeps M from the runway's end edge: and no more is asked
        assert not r["violations"]
        assert r["min_gear_edge_margin"]["value"] >= turn_pad_clearance(A320, "icao").value - 1e-6
    # the exit from the runway's end starts lined up too
    ex, _ = exit_and_entry(rep)
    assert ex["movement"]["checked_from_station"] == pytest.approx(lined_up(A320), abs=1e-6)


def test_a_light_aircraft_stops_with_its_nose_wheel_the_clearance_from_the_end(tmp_path):
    """The AA1's nose wheel is at its cockpit, 1.25 m ahead of its main gear, less than the
    1.5 m clearance: stopped a datum length short of the runway's end, its nose wheel failed
    a margin to the end edge that no aircraft keeps there (it turns before). It stops with
    that wheel the clearance from the end edge instead, as it starts lined up with its
    rear-most wheel the clearance from the other end."""
    aa1 = find_aircraft("AA1")
    d, m = aa1.datum_length("cockpit"), turn_pad_clearance(aa1, "icao").value
    assert aa1.nose_gear_to_main_gear == pytest.approx(d) and d < m
    rep = run(exit_drawing(tmp_path, 60.0), "AA1")
    along = [r for r in rep["routes"] if r["role"] == "taxi" and r["layer"] == "RWY_CL"
             and r["movement"]["starts_at_dead_end"] and r["movement"]["ends_at_dead_end"]]
    assert len(along) == 2
    for r in along:
        # the nose wheel (d ahead of the main gear, at the datum) m short of the end
        assert r["length"] == pytest.approx(2 * L - m, abs=1e-6)
        assert not r["violations"], r["violations"]
        assert r["min_gear_edge_margin"]["value"] == pytest.approx(m, abs=1e-3)
        assert any("its front wheel the wheel-to-edge clearance" in n for n in r["movement"]["also"])
    # an aircraft whose datum length is longer still stops a datum length short (as above)
    assert "front wheel" not in str(run(exit_drawing(tmp_path, 60.0, "b.dxf"))["routes"])


# -- 180-degree turns at a runway end ------------------------------------------------------

#: The turn pad: the runway widened on its north side over its last PAD_LENGTH metres,
#: reached over a TAPER before that.
PAD_LENGTH, TAPER = 150.0, 50.0


def runway_drawing(folder, width: float, pad: float = 0.0, name: str = "rwy.dxf"):
    """A runway from x = -1200 to 0 (centre line and pavement), ``width`` wide, with a
    turn pad ``pad`` m wide at its east end (none if 0). A lone centre line has no
    junction: the run is asked for the network (see the xfail below)."""
    doc, msp = new_drawing(layers=["RWY_CL", "PAVEMENT"])
    msp.add_lwpolyline([(-1200, 0), (0, 0)], dxfattribs={"layer": "RWY_CL"})
    pave = shapely.box(-1200, -width / 2, 0, width / 2)
    if pad:
        pave = shapely.union(pave, shapely.Polygon([(-PAD_LENGTH - TAPER, width / 2), (-PAD_LENGTH, width / 2 + pad),
                                                    (0, width / 2 + pad), (0, width / 2)]))
    msp.add_lwpolyline(list(pave.exterior.coords)[:-1], close=True, dxfattribs={"layer": "PAVEMENT"})
    return save(folder, doc, name)


def east_end(rep: dict) -> dict:
    (t,) = [t for t in rep["network"]["end_turns"] if t["where"] == "runway end"
            and t["node"] == next(n["node"] for n in rep["network"]["dead_ends"] if n["x"] == pytest.approx(0.0))]
    return t


def least_width(aircraft) -> float:
    """A closed-form lower bound of the width any 180-degree turn needs with the nose
    wheel within the design angle B: the main gear turns about a point no nearer than
    rho = w / tan(B), so its outer wheels span at least 2 (rho + T/2), plus M each side."""
    rho = aircraft.nose_gear_to_main_gear / math.tan(math.radians(design_steering_angle().value))
    return 2.0 * (rho + aircraft.main_gear_width / 2) + 2.0 * turn_pad_clearance(aircraft, "icao").value


def test_a_turn_pad_gives_the_a320_its_180_degree_turn(tmp_path):
    rep = run(runway_drawing(tmp_path, 30.0, pad=15.0), network=True)
    t = east_end(rep)
    assert t["fits"] is True and t["needed_width"] is None and t["movement"]
    assert t["available_width"] == pytest.approx(45.0, abs=1e-6)
    (pad,) = [r for r in rep["routes"] if r["id"] == t["movement"]]
    assert pad["role"] == "turn-pad" and pad["verdict"] == "pass" and not pad["violations"]
    assert pad["min_gear_edge_margin"]["value"] >= turn_pad_clearance(A320, "icao").value - 1e-6
    assert pad["max_nose_steering_deg"] <= design_steering_angle().value + 1e-6
    # the west end has no pad: a 30 m runway is too narrow for the A320 to turn on
    (west,) = [e for e in rep["network"]["end_turns"] if e is not t]
    assert west["fits"] is False and west["movement"] is None
    assert rep["verdict"] == "pass" and not rep["network"]["violation_places"]


def test_without_a_pad_the_b744_cannot_turn_and_that_is_a_finding_not_a_violation(tmp_path):
    rep = run(runway_drawing(tmp_path, 45.0), "B744", network=True)
    turns = rep["network"]["end_turns"]
    assert len(turns) == 2 and all(t["where"] == "runway end" for t in turns)
    for t in turns:
        assert t["fits"] is False and t["movement"] is None
        assert t["available_width"] == pytest.approx(45.0, abs=1e-6)
        assert t["needed_width"] > 45.0 and t["needed_width"] >= least_width(B744) - 1e-3
        assert "no 180-degree turn fits" in t["note"] and f"it needs {t['needed_width']:.2f} m" in t["note"]
    assert "turn-pad" not in by_role(rep)
    # no place numbered for it, and the runway movements start lined up (the B744's
    # body gear is 1.535 m behind its main gear turn centre)
    assert not rep["network"]["violation_places"]
    along = [r for r in rep["routes"] if r["movement"]["starts_at_dead_end"]]
    assert len(along) == 2
    for r in along:
        assert r["movement"]["checked_from_station"] == pytest.approx(lined_up(B744), abs=1e-6)
        assert not r["violations"]


def test_a_pad_too_small_reports_the_width_it_needs_and_that_width_fits(tmp_path):
    """The sceptic's test: the width reported as needed is the width that fits."""
    rep = run(runway_drawing(tmp_path, 30.0, pad=8.0, name="small.dxf"), network=True)
    t = east_end(rep)
    assert t["fits"] is False and t["movement"] is None
    assert t["available_width"] == pytest.approx(38.0, abs=1e-6)
    need = t["needed_width"]
    assert need > t["available_width"] and need >= least_width(A320) - 1e-3
    assert f"it needs {need:.2f} m of width, 38.00 m there ({need - 38.0:.2f} m short)" in t["note"]
    # widened by the difference and 5 cm, the pad fits, and its turn passes
    wider = run(runway_drawing(tmp_path, 30.0, pad=8.0 + (need - 38.0) + 0.05, name="wider.dxf"), network=True)
    t2 = east_end(wider)
    assert t2["fits"] is True and t2["movement"]
    (pad,) = [r for r in wider["routes"] if r["id"] == t2["movement"]]
    assert pad["role"] == "turn-pad" and pad["verdict"] == "pass"
    # and 5 cm short of it, it still does not
    short = run(runway_drawing(tmp_path, 30.0, pad=8.0 + (need - 38.0) - 0.05, name="short.dxf"), network=True)
    t3 = east_end(short)
    assert t3["fits"] is False and t3["needed_width"] == pytest.approx(need, abs=1e-6)
    # its note tells the designer so, to the centimetre (to 0.1 m both read 41.0)
    assert "(0.05 m short)" in t3["note"]


def test_a_lone_runway_centre_line_is_analysed_as_a_runway(tmp_path):
    rep = run(runway_drawing(tmp_path, 45.0, name="lone.dxf"))
    assert "network" in rep and len(rep["network"]["end_turns"]) == 2
    assert rep["verdict"] == "pass"


# -- stands left forward -------------------------------------------------------------------

def left_forward(rep: dict) -> None:
    """The stand is left forward: no push-back or taxi-out; the forward departures from
    its dead end are kept, listed under ``taxi``, and it is still entered (taxi-in)."""
    (st,) = rep["network"]["stands"]
    assert st["departure"] == "power-out" and not st["lead_in_constructed"]
    roles = by_role(rep)
    assert "push-back" not in roles and "taxi-out" not in roles
    assert "push-back" not in st["movements"] and "taxi-out" not in st["movements"]
    assert st["movements"]["taxi-in"] and st["movements"]["taxi"]
    ids = {r["id"]: r for r in rep["routes"]}
    lead = st["lead_in_edges"][0]
    for mid in st["movements"]["taxi"]:
        r = ids[mid]
        # forward from the dead end, out along the lead-in
        assert r["movement"]["starts_at_dead_end"] and r["movement"]["edges"][0]["edge"] == lead
        assert r["role"] == "taxi"
    for mid in st["movements"]["taxi-in"]:
        assert ids[mid]["role"] == "taxi-in" and ids[mid]["movement"]["ends_at_dead_end"]


def test_a_drive_through_stand_is_left_forward(tmp_path):
    rep = run(stand(tmp_path, "drive-through", "dt.dxf"))
    assert rep["network"]["stands"][0]["kind"] == "drive-through"
    left_forward(rep)


def test_power_out_from_a_nose_in_stand_when_asked(tmp_path):
    path = stand(tmp_path, name="po.dxf")
    pushed = run(path)
    (st,) = pushed["network"]["stands"]
    assert st["departure"] == "push-back" and st["movements"]["push-back"] and st["movements"]["taxi-out"]
    assert "taxi" not in st["movements"]
    left_forward(run(path, stand_departure="power-out"))


# -- taxiways drawn to the runway but not onto it --------------------------------------------

def test_a_taxiway_ending_beside_the_runway_centre_line_is_joined_to_it(tmp_path):
    """A taxiway drawn through an R 80 curve onto the runway's direction but ending 3 m
    beside its centre line (as Krakow's are): an S-curve joins it, so the exit and the
    entry there are movements; one ending 60 m short, straight at it, is carried on to it."""
    doc, msp = new_drawing(layers=["RWY_CL", "TWY_CL", "PAVEMENT"])
    msp.add_lwpolyline([(-1200, 0), (0, 0)], dxfattribs={"layer": "RWY_CL"})
    bulge = math.tan(math.radians(90) / 4)
    # from the south (x = -600), an R 80 left turn onto the runway direction, ending at y = -3
    msp.add_lwpolyline([(-680, -300, 0), (-680, -83, bulge), (-600, -3, 0)], format="xyb",
                       dxfattribs={"layer": "TWY_CL"})
    # from the north, straight at the runway, ending 60 m short of it
    msp.add_lwpolyline([(-300, 300), (-300, 60)], dxfattribs={"layer": "TWY_CL"})
    msp.add_lwpolyline([(-1250, -400), (50, -400), (50, 400), (-1250, 400)], close=True,
                       dxfattribs={"layer": "PAVEMENT"})
    rep = run(save(tmp_path, doc, "links.dxf"))
    roles = {r["role"] for r in rep["routes"]}
    assert {"runway-exit", "runway-entry"} <= roles
    net = rep["network"]
    assert not [t for t in net["end_turns"] if t["where"] == "holding position"]
    links = [c for c in net["constructed"] if c["kind"] == "runway link"]
    assert len(links) == 2
    # the joins are gentle: no steering place, no pavement place on the wide apron
    assert not net["violation_places"]
