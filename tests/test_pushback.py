"""Push-back by tug (issue 18, deliverable 2): main-gear-guided reverse motion, exact.

The oracle is independent of :mod:`dxfturn.motion.towing`: the kinematic bicycle model
of the aircraft rolling tail first, integrated by RK4 from the parked pose with the nose
wheel steered by the closed-form angle of each piece of the push-back path. It must keep
the main gear on the path (that is what the closed form claims), and its poses give the
tail-swing clearance to a building, which the engine's exact obstacle check must match
to 1 cm.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from conftest import nose_in_stand as stand

from dxfturn import pipeline
from dxfturn.checks.route import check_route
from dxfturn.geom.guideline import Guideline
from dxfturn.geom.segments import Arc, Line
from dxfturn.motion.sweep import Sweep
from dxfturn.motion.towing import TowedMotion
from dxfturn.rules.aircraft import find_aircraft
from dxfturn.rules.aircraft.tow import tow_for

A320 = find_aircraft("A320")
W = A320.nose_gear_to_main_gear
#: The push-back path of the main gear: 25 m straight back (south) from the parked
#: position, a 90 degree left turn of R 20 m (the tail swings west, then north), 30 m east.
R, BACK, ON = 20.0, 25.0, 30.0


def pushback_path() -> Guideline:
    a = Line((0.0, 0.0), (0.0, -BACK))
    arc = Arc(center=(R, -BACK), radius=R, start_angle=math.pi, sweep=math.pi / 2)
    b = Line(tuple(arc.end), (arc.end[0] + ON, arc.end[1]))
    return Guideline([a, arc, b])


def integrate(path: Guideline, h: float = 0.005) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The bicycle model rolling tail first (U's speed -1 along the axis), RK4, steered
    by the nose-wheel angle delta of each piece: 0 on a line, -atan(w / R) on a left arc
    (tail first the aircraft's left is the path's right). Returns stations, U, heading."""
    def delta(seg) -> float:
        return -math.atan(W * seg.sign / seg.radius) if isinstance(seg, Arc) else 0.0

    def rate(state: np.ndarray, dl: float) -> np.ndarray:
        x, y, psi = state
        return np.array([-math.cos(psi), -math.sin(psi), -math.tan(dl) / W])

    state = np.array([0.0, 0.0, math.pi / 2])       # parked nose north at the path's start
    ss, us, ps = [0.0], [state[:2].copy()], [state[2]]
    s = 0.0
    for seg in path.segments:
        n = max(1, int(math.ceil(seg.length / h)))
        step, dl = seg.length / n, delta(seg)
        for _ in range(n):
            k1 = rate(state, dl)
            k2 = rate(state + step / 2 * k1, dl)
            k3 = rate(state + step / 2 * k2, dl)
            k4 = rate(state + step * k3, dl)
            state = state + step / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            s += step
            ss.append(s)
            us.append(state[:2].copy())
            ps.append(state[2])
    return np.array(ss), np.array(us), np.array(ps)


def test_the_closed_form_steering_keeps_the_main_gear_on_the_path():
    path = pushback_path()
    s, u, psi = integrate(path)
    on = path.point(s)
    # RK4 at 5 mm keeps U on the prescribed path to well under a millimetre
    assert np.max(np.hypot(*(u - on).T)) < 1e-4
    m = TowedMotion(path, W)
    mu, mpsi = m.pose(s)
    assert np.max(np.hypot(*(mu - u).T)) < 1e-4
    assert np.max(np.abs(np.angle(np.exp(1j * (mpsi - psi))))) < 1e-5


def test_the_nose_wheel_angle_is_its_closed_form():
    m = TowedMotion(pushback_path(), W)
    on_arc = BACK + 0.5 * R * math.pi / 2
    got = np.degrees(m.nose_steering(np.array([5.0, on_arc, BACK + R * math.pi / 2 + 10.0]), W))
    # tail first on a left-turning path the nose wheel points right: -atan(w / R)
    assert got == pytest.approx([0.0, -math.degrees(math.atan(W / R)), 0.0], abs=1e-9)
    res = check_route(m, tow_for(A320).towed(A320))
    assert res.max_steering["value"] == pytest.approx(math.degrees(math.atan(W / R)), abs=1e-9)
    assert res.max_steering["limit"] == tow_for(A320).steering_limit_deg
    assert not [v for v in res.violations if v.kind == "steering"]


def test_tail_swing_clearance_to_a_building_matches_the_integrated_motion_to_1_cm():
    path = pushback_path()
    s, u, psi = integrate(path, h=0.01)
    outline = np.asarray(A320.outline, float)
    e = np.stack([np.cos(psi), np.sin(psi)], axis=1)
    n = np.stack([-np.sin(psi), np.cos(psi)], axis=1)
    polys = shapely.polygons(u[:, None, :] + outline[None, :, :1] * e[:, None, :] + outline[None, :, 1:] * n[:, None, :])
    # the building stands where the tail swings out in the turn: 3 m beyond its widest reach
    tail = polys[np.argmin([p.bounds[0] for p in polys])]
    x0 = tail.bounds[0] - 3.0
    building = shapely.box(x0 - 10.0, -60.0, x0, -20.0)
    truth = float(np.min(shapely.distance(polys, building)))
    m = TowedMotion(path, W)
    res = check_route(m, A320, obstacles=[building], clearance=0.0)
    got = res.min_obstacle_clearance["overall"]["value"]
    assert 2.0 < truth < 4.0
    assert got == pytest.approx(truth, abs=0.01)


def test_the_tug_is_swept_with_the_aircraft():
    tow = tow_for(A320)
    path = pushback_path()
    plain = Sweep(path, A320, tug=tow.outline())
    env = plain.envelope()
    # every tug outline along the push-back lies in the drawn envelope
    tugs = shapely.polygons(plain.tug_outlines(np.linspace(0.0, path.length, 50)))
    assert all(env.buffer(0.02).contains(t) for t in tugs)
    # and a post in the tug's path is found, by the tug
    nose = plain.motion.body_points(np.array([BACK + 10.0]), W, 0.0)[0]
    post = shapely.Point(nose).buffer(0.3)
    res = check_route(plain.motion, tow.towed(A320), obstacles=[post], clearance=0.0, tug=tow.outline())
    assert any(v.part == "tug" for v in res.violations)


# -- stand movements from a drawing ------------------------------------------------------

def by_role(rep):
    out = {}
    for r in rep["routes"]:
        out.setdefault(r["role"], []).append(r)
    return out


def test_a_nose_in_stand_is_left_by_push_back_and_taxi_out(tmp_path):
    res = pipeline.run(stand(tmp_path), "A320", fillets="none")
    rep = res.report()
    roles = by_role(rep)
    assert len(roles["push-back"]) == 2 and len(roles["taxi-out"]) == 2 and roles["taxi-in"]
    d = A320.datum_length("cockpit")
    for route in [r for r in res.found if r.role == "push-back"]:
        g = route.guideline
        start = g.point(np.array([0.0]))[0]
        # the main gear starts a datum length back from the stop (the dead end)
        assert start == pytest.approx([0.0, 60.0 - d], abs=1e-6)
        end = g.point(np.array([g.length]))[0]
        # and ends aligned on the taxilane, a datum length past the end of its turn
        assert end[1] == pytest.approx(0.0, abs=1e-6)
        assert abs(end[0]) == pytest.approx(A320.nose_gear_to_main_gear + d, abs=1e-6)
        assert math.sin(float(g.heading(np.array([g.length]))[0])) == pytest.approx(0.0, abs=1e-9)
    # no movement starts forward from the stand's dead end (its history neither)
    assert not [r.id for r in res.found if r.role != "push-back"
                and np.hypot(*(r.movement.guideline.point(np.array([0.0]))[0] - [0.0, 60.0])) < 1.0]
    # each taxi-out starts where its push-back left the aircraft, its datum d ahead
    for route in [r for r in res.found if r.role == "taxi-out"]:
        p0 = route.guideline.point(np.array([0.0]))[0]
        assert p0[1] == pytest.approx(0.0, abs=1e-6)
        assert abs(p0[0]) == pytest.approx(A320.nose_gear_to_main_gear, abs=1e-6)
    assert all("tow steering limit" in " ".join(r["notes"]) for r in roles["push-back"])


def test_a_drive_through_stand_and_power_out_are_left_forward(tmp_path):
    for rep in (pipeline.run(stand(tmp_path, "drive-through", "dt.dxf"), "A320", fillets="none").report(),
                pipeline.run(stand(tmp_path, name="po.dxf"), "A320", fillets="none",
                             stand_departure="power-out").report()):
        roles = by_role(rep)
        assert "push-back" not in roles and "taxi-out" not in roles
        assert [r for r in rep["routes"] if r["movement"]["starts_at_dead_end"] and r["handles"][0] != "33"]


def test_a_drawn_push_back_line_is_followed(tmp_path):
    """A push-back line drawn for the main gear from its parked position: back 30 m, a
    right-hand R 30 arc (seen tail first) onto the taxilane, 50 m east along it."""
    d = A320.datum_length("cockpit")
    path = stand(tmp_path, name="plain.dxf")
    import ezdxf
    doc = ezdxf.readfile(path)
    doc.layers.add("PUSHBACK")
    bulge = math.tan(math.radians(90) / 4)
    doc.modelspace().add_lwpolyline([(0, 60 - d, 0), (0, 30, bulge), (30, 0, 0), (80, 0, 0)], format="xyb",
                                    dxfattribs={"layer": "PUSHBACK"})
    drawn = tmp_path / "drawn.dxf"
    doc.saveas(drawn)
    res = pipeline.run(drawn, "A320", fillets="none")
    pushes = [r for r in res.found if r.role == "push-back"]
    assert len(pushes) == 1
    g = pushes[0].guideline
    assert g.length == pytest.approx((60 - d - 30) + 30 * math.pi / 2 + 50, abs=1e-3)
    assert g.point(np.array([g.length]))[0] == pytest.approx([80.0, 0.0], abs=1e-6)
    outs = [r for r in res.found if r.role == "taxi-out"]
    assert len(outs) == 1
    # the taxi-out leaves west along the taxilane, its datum d ahead of the main gear
    assert outs[0].guideline.point(np.array([0.0]))[0] == pytest.approx([80.0 - d, 0.0], abs=1e-6)
    rep = res.report()
    assert rep["entities"]["pushback"]


def test_the_tug_clearance_is_its_minimum_to_5_mm():
    """Posts a few millimetres from where the tug's outer corner passes in the turn,
    with a wall near the straight: the branch and bound finds each minimum against a
    brute-force sampling (1 cm of station, 0.1 deg of pivot), never a pass where it touches."""
    from dxfturn.checks.tug import TOL, tug_clearance
    tow = tow_for(A320)
    ol = np.asarray(tow.outline(), float)
    m = TowedMotion(pushback_path(), W)
    s = np.linspace(0.0, m.guideline.length, 20001)
    polys = shapely.polygons(m.tug_points(s, ol))
    centre = np.array([R, -BACK])
    pts = m.tug_points(s, ol)
    far = pts[np.unravel_index(np.argmax(np.hypot(*(pts - centre).transpose(2, 0, 1))), pts.shape[:2])]
    out = (far - centre) / np.linalg.norm(far - centre)
    for e in (0.003, 0.02, -0.004):
        post = shapely.Point(far + e * out).buffer(0.001, 8)
        truth = float(shapely.distance(polys, post).min())
        res, viol, _ = tug_clearance(m, ol, [post])
        assert res["value"] == pytest.approx(truth, abs=TOL), e
        assert bool(viol) == (res["value"] < TOL)
        assert (truth > 0.0 or viol), "a tug touching an obstacle never passes"


def test_a_drawn_push_back_line_that_cannot_be_towed_is_not_analysed(tmp_path):
    """A line from the parked main gear 0.7 m back then a right angle onto the taxilane:
    no arc of the push-back radius fits at that corner, and a towed aircraft cannot turn
    on the spot, so no push-back is made and the run says why (no false pass)."""
    d = A320.datum_length("cockpit")
    import ezdxf
    doc = ezdxf.readfile(stand(tmp_path, name="base.dxf"))
    doc.layers.add("PUSHBACK")
    doc.modelspace().add_lwpolyline([(0, 60 - d), (0, 60 - d - 0.7), (100, 60 - d - 0.7)],
                                    dxfattribs={"layer": "PUSHBACK"})
    path = tmp_path / "corner.dxf"
    doc.saveas(path)
    rep = pipeline.run(path, "A320", fillets="none").report()
    assert "push-back" not in by_role(rep)
    assert any("push-back from stand Stand 5 not analysed" in w and "turn on the spot" in w
               for w in rep["incomplete_reasons"])
    assert rep["verdict"] != "pass"
