"""Centerlines as a network (``--network``): nodes, edges, kinks, movements with history.

Drawings are made here the CAD way: centerlines split where taxiways meet, a lead-in
curve as its own polyline that leaves one taxiway tangentially and ends on another's
interior, gaps of a few centimetres. The lead-in's lambda_max is checked against the
independent oracle of ``tests/oracle.py`` on the chained path (bend, lead-in, main).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

import dxfturn
from dxfturn.motion import network
from dxfturn.rules.aircraft import find_aircraft
from dxfturn.io.read.dxfread import Route
from dxfturn.geom.guideline import Guideline
from dxfturn.geom.segments import Line, bulge_arc

from conftest import invoke
from conftest import draw_junction
from oracle import sweep

AC = find_aircraft("A320")
D = AC.datum_length("cockpit")


def line(p, q):
    return Line(tuple(map(float, p)), tuple(map(float, q)))


def route(rid, segs, handle=None):
    return Route(id=rid, handle=handle or rid, handles=[handle or rid], layer="TWY_CL", guideline=Guideline(segs))


def test_t_junction_with_lead_in_and_gap():
    """Main taxiway along x; a side taxiway ending 2 cm short of it (perpendicular, a corner)."""
    main = route("A", [line((0, 0), (400, 0))])
    side = route("B", [line((200, 150), (200, 0.02))])
    net = network.build([main, side])
    c = net.counts()
    assert c["edges"] == 3 and c["dead_ends"] == 3 and c["junctions"] == 1
    assert any(abs(g - 0.02) < 1e-9 for _, g, _ in net.snaps)
    # a 90 degree corner drawn without an arc: turned both ways from B onto A and from A onto B
    assert len(net.corners) == 4 and all(abs(k[3] - 90.0) < 1e-6 for k in net.corners)
    passes = [(a, b) for a, b, data in net.states.edges(data=True) if not data.get("corner")]
    assert len(passes) == 2         # straight through along the main taxiway, both ways
    # an aircraft turning at R 30 m: every corner's arc fits its legs, tangent to both
    driven = network.for_radius(net, 30.0)
    assert not driven.kinks and len(driven.joints) == 4
    for (a, b), j in driven.joints.items():
        g = network.chain(driven, [a, b])
        assert not g.kinks                     # direction continuous, no step anywhere
        assert abs(j.radius - 30.0) < 1e-12 and abs(abs(j.turn) - math.pi / 2) < 1e-9
    # too large a radius for the 150 m side leg: not driven, listed with why
    wide = network.for_radius(net, 200.0)
    assert len(wide.kinks) == 4 and all("needs" in k[4] for k in wide.kinks)


def test_crossing_and_y():
    a = route("A", [line((0, 0), (300, 0))])
    b = route("B", [line((150, -100), (150, 100))])
    net = network.build([a, b])
    assert net.counts()["crossings"] == 1 and net.counts()["edges"] == 4
    # a Y: two branches leave the stem tangentially (one straight, one through an arc)
    stem = route("S", [line((0, 0), (100, 0))])
    arc = bulge_arc((100, 0), (100 + 50 * math.sin(math.radians(30)), 50 * (1 - math.cos(math.radians(30)))),
                    math.tan(math.radians(30) / 4))
    left = route("L", [arc, line(arc.end, arc.end + 100 * np.array([math.cos(math.radians(30)),
                                                                      math.sin(math.radians(30))]))])
    right = route("R", [line((100.4, 0), (300, 0))])          # 40 cm gap at the end-to-end joint
    net = network.build([stem, left, right])
    succ = list(net.states.successors((net_edge(net, "S"), True)))
    assert {net.edges[s[0]].route for s in succ} == {"L", "R"}


def net_edge(net, rid):
    return next(e.id for e in net.edges.values() if e.route == rid)


def test_gap_beyond_snap_is_a_dead_end_near_miss():
    a = route("A", [line((0, 0), (100, 0))])
    b = route("B", [line((100.8, 0), (200, 0))])
    net = network.build([a, b])
    assert net.counts()["dead_ends"] == 4
    assert net.near_misses and abs(net.near_misses[0][1] - 0.8) < 1e-9
    joined = network.build([a, b], snap=1.0)
    assert joined.counts()["dead_ends"] == 2


def test_lead_in_movement_has_its_real_history(tmp_path):
    chained = draw_junction(tmp_path / "j.dxf")
    res = dxfturn.run(tmp_path / "j.dxf", AC, network=True, fillets="none", envelope=False,
                      snapshot_every=1000.0)
    rep = res.report()
    assert rep["network"]["junctions"] >= 2 and rep["network"]["movements"] > 0
    # the movements through the side taxiway's bend and the lead-in onto the main taxiway,
    # in the direction of travel (the main taxiway travelled against its drawn direction)
    found = [r for r in res.routes
             if [(e.centerline, e.direction) for e in r.route.movement_info.edges]
             == [("R1", "as drawn"), ("R2", "as drawn"), ("R3", "reversed")]]
    assert found and {k for r in found for k in r.route.movement.notes} >= {"junction"}
    sw = found[0].directions[0].sweep
    lead_in = max(sw.curves, key=lambda c: c.deflection_deg)
    # oracle on the chained path: deviation of U to the lead-in's inner side (left)
    sr = sweep(chained, D)
    pts = shapely.LineString(chained.polyline(0.05))
    offset = sw.guideline.length - chained.length      # the movement may start earlier or later
    s = sr.s + offset
    m = (s >= lead_in.station_start) & (s <= lead_in.influence_end)
    near = chained.point(np.clip(sr.s - D, 0.0, chained.length))
    side = np.sign(np.einsum("ij,ij->i", sr.u - near, chained.normal(np.clip(sr.s - D, 0.0, chained.length))))
    lam = side * shapely.distance(pts, shapely.points(sr.u))
    assert np.max(lam[m]) == pytest.approx(lead_in.lambda_max, abs=5e-3)


def test_network_run_on_the_command_line(tmp_path):
    draw_junction(tmp_path / "j.dxf")
    res = invoke(tmp_path / "j.dxf", "-a", "A320", "--network", "--fillet", "none", "--no-envelope")
    assert res.exit_code == 0, res.output


def test_path_and_from_to_on_the_network_sample():
    from pathlib import Path

    src = Path(__file__).parents[1] / "samples" / "network.dxf"
    import ezdxf

    doc = ezdxf.readfile(src)
    cl = [e for e in doc.modelspace().query('LWPOLYLINE[layer=="TWY_CL"]')]
    side, east = cl[0].dxf.handle, cl[1].dxf.handle
    res = dxfturn.run(src, AC, path=(side, east), fillets="none", envelope=False, snapshot_every=1000.0)
    (r,) = res.routes
    names = [e.centerline for e in r.route.movement_info.edges]
    assert names[0] == "R1" and "R2" in names
    # from the side taxiway's far end to the main taxiway's west end: through the west lead-in
    res = dxfturn.run(src, AC, from_point=(-90.0, 420.0), to_point=(-390.0, 0.0), fillets="none",
                      envelope=False, snapshot_every=1000.0)
    (r,) = res.routes
    assert [e.centerline for e in r.route.movement_info.edges][:2] == ["R1", "R3"]


def test_pieces_keeps_one_route_per_polyline(tmp_path):
    from pathlib import Path

    src = Path(__file__).parents[1] / "samples" / "network.dxf"
    res = dxfturn.run(src, AC, network=False, fillets="none", envelope=False, snapshot_every=1000.0)
    assert [r.route.id for r in res.routes] == ["R1", "R2", "R3", "R4"]
    assert res.network is None and "network" not in res.report()
    from dxfturn.errors import DxfturnError

    with pytest.raises(DxfturnError):
        dxfturn.run(src, AC, network=False, path=("36",))


@pytest.mark.parametrize("drawing", ["samples", "krakow"])
def test_remembered_histories_give_the_same_movements(drawing, request, monkeypatch):
    """Each state's histories and start states are worked out once per call of
    :func:`dxfturn.motion.movements.movements` (a state starts many movements); the
    movements are those made with nothing remembered, state for state and bit for bit
    (their guidelines' pieces compared as values)."""
    from pathlib import Path

    from dxfturn.io.templates import load_template
    from dxfturn.motion import movements as mv_module
    from dxfturn.pipeline.options import Options
    from dxfturn.pipeline.reading import read
    from dxfturn.rules.corners import corner_radius

    path = (Path(dxfturn.__file__).parents[1] / "samples" / "network.dxf" if drawing == "samples"
            else request.getfixturevalue("shared") / "data" / "real-airports" / "EPKK_Krakow.dxf")
    opt = Options(exclusion_layers=("PAVEMENT_HOLES",) if drawing == "krakow" else ())
    opt.validate()
    reading = read(path, opt, load_template(opt.layers), lambda text: None)
    ac = find_aircraft("A320")
    net = network.for_radius(reading.network, corner_radius(ac, reading.standard)[0])
    d = ac.datum_length("cockpit")

    def made() -> list:
        return [(m.id, m.states, m.check_from, m.junction_station, m.notes, m.guideline.segments, m.corners)
                for m in mv_module.movements(net, d)]

    remembered = made()
    plain = mv_module._histories
    monkeypatch.setattr(mv_module, "_histories", lambda net, state, d, memo=None: plain(net, state, d))
    assert made() == remembered
    assert len(remembered) >= 12


@pytest.mark.parametrize("drawing", ["samples", "krakow"])
def test_paths_joined_again_are_the_paths_joined_afresh(drawing, request, monkeypatch):
    """A fleet's joins are remembered across its aircraft (:data:`movements._JOINED`,
    keyed by what a join reads): every aircraft's movements, push-backs and taxi-outs
    included, are the ones made with nothing remembered, fact for fact; and later
    aircraft do find earlier joins."""
    from pathlib import Path

    from dxfturn.motion import movements as mv_module
    from dxfturn.pipeline.running import run_each
    from dxfturn.present.compat import aircraft_facts

    path = (Path(dxfturn.__file__).parents[1] / "samples" / "network.dxf" if drawing == "samples"
            else request.getfixturevalue("shared") / "data" / "real-airports" / "EPKK_Krakow.dxf")
    layers = ("PAVEMENT_HOLES",) if drawing == "krakow" else ()
    fleet = "C150,PA22,C172" if drawing == "krakow" else "A320,B738,A20N"
    asked, found = [], []
    plain = mv_module._joined

    def counted(net, states):
        found.append(1)
        return plain(net, states)

    def facts() -> list:
        return list(run_each(path, fleet, lambda n, r: aircraft_facts(r), figures=False, exclusion_layers=layers,
                             fillets="none", draw=False))

    monkeypatch.setattr(mv_module, "_joined", counted)
    real = mv_module.joined
    monkeypatch.setattr(mv_module, "joined", lambda net, states: asked.append(1) or real(net, states))
    mv_module._JOINED.clear()
    remembered = facts()
    assert len(found) < 0.8 * len(asked), (len(found), len(asked))
    monkeypatch.setattr(mv_module._JOINED, "kept", 0)       # nothing kept: every join made afresh
    mv_module._JOINED.clear()
    assert facts() == remembered


def test_drivable_states_remembered_by_the_corners_that_fit():
    """A network driven at a radius (``for_radius``) shares the drivable states of any
    radius at which the same corner passages fit (``movements._driven``): the same
    states and passages, attributes and all, as the network's own states less the
    passages that do not fit; frozen, so that no aircraft can change another's."""
    from pathlib import Path

    import networkx as nx

    from dxfturn.io.templates import load_template
    from dxfturn.motion import movements as mv_module
    from dxfturn.pipeline.options import Options
    from dxfturn.pipeline.reading import read

    opt = Options()
    opt.validate()
    reading = read(Path(dxfturn.__file__).parents[1] / "samples" / "network.dxf", opt, load_template(opt.layers),
                   lambda text: None)
    base = reading.network
    kept = {}
    for radius in (3.0, 3.5, 20.0, 30.0, 45.0, 60.0, 3.0, 200.0):
        net = network.for_radius(base, radius)
        fresh = base.states.copy()
        fresh.remove_edges_from([(a, out) for _, a, out, turn in base.corners if (a, out) not in net.joints
                                 and math.radians(turn) > mv_module.DRIVEN_AS_DRAWN])
        assert dict(net.states.nodes(data=True)) == dict(fresh.nodes(data=True))
        assert sorted(net.states.edges(data=True), key=repr) == sorted(fresh.edges(data=True), key=repr)
        assert nx.is_frozen(net.states)
        kept.setdefault(frozenset(net.joints), set()).add(id(net.states))
    # one graph for each set of fitting corners, and some radii share one
    assert all(len(ids) == 1 for ids in kept.values()) and len(kept) < 7
    with pytest.raises(nx.NetworkXError):
        net.states.add_edge(*list(net.states.nodes)[:2])
