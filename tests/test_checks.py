"""Clearance checks against cases with exact answers.

The aircraft here is a small stand-in with the attributes ``dxfturn.checks`` reads
(the same names as :class:`dxfturn.rules.aircraft.Aircraft`), so that these tests pin the
checks and not the aircraft library. One smoke test uses the library when present.
"""
import math
import os
from dataclasses import dataclass, field

import hypothesis
import hypothesis.strategies as st
import numpy as np
import pytest
import shapely
from scipy.optimize import brentq

from dxfturn import checks
from dxfturn.geom.segments import Arc, Line
from dxfturn.geom.guideline import Guideline
from dxfturn.motion.kinematics import Motion
from dxfturn.checks.engine import MAX_STEP, TOL_ANGLE, TOL_VALUE
from dxfturn.motion.sampling import sample_stations


@dataclass(frozen=True)
class Leg:
    name: str
    x: float
    y_outer: float


def _outline():
    # nose, left side front to back, tail, right side back to front: counter-clockwise
    left = [(10.0, 0.0), (8.0, 2.0), (2.0, 2.0), (-6.0, 20.0), (-9.0, 20.0), (-4.0, 2.0),
            (-14.0, 2.0), (-17.0, 7.0), (-19.0, 7.0), (-19.0, 0.0)]
    right = [(x, -y) for x, y in reversed(left[1:-1])]
    return np.array(left + right)


@dataclass
class StandIn:
    """Minimal aircraft: d = 20, w = 18, T = 8, wingspan 40, one main leg at U."""

    name: str = "stand-in"
    cockpit_to_main_gear: float = 20.0
    main_gear_width: float = 8.0
    nose_gear_to_main_gear: float = 18.0
    gear_legs: tuple = (Leg("main", 0.0, 4.0),)
    outline: np.ndarray = field(default_factory=_outline)
    wingtip: tuple = (-6.0, 20.0)
    stabiliser_tip: tuple = (-17.0, 7.0)
    nose_x: float = 10.0
    tail_x: float = -19.0
    wingspan: float = 40.0
    length: float = 29.0
    max_steering_angle: float | None = 70.0
    nose_gear_width: float | None = None

    def datum_length(self, guide="cockpit"):
        return self.cockpit_to_main_gear if guide == "cockpit" else self.nose_gear_to_main_gear


def straight(length=500.0):
    return Motion(Guideline([Line((0.0, 0.0), (length, 0.0))]), 20.0)


# ------------------------------------------------------------------ gear margins


@pytest.mark.parametrize("step", [7.3, 0.5])
def test_straight_taxiway_margin_is_half_width_minus_half_gear(step):
    ac, w = StandIn(), 23.0
    pave = shapely.box(-100.0, -w / 2, 600.0, w / 2)
    mins, viol, notes = checks.gear_margins(straight(), ac, pave, margin=4.5, step=step, max_step=None)
    for side in ("left", "right"):
        assert mins[f"main gear main leg {side}"]["value"] == pytest.approx(w / 2 - 4.0, abs=1e-3)
    assert mins["nose gear"]["value"] == pytest.approx(w / 2, abs=1e-3)
    assert mins["overall"]["value"] == pytest.approx(w / 2 - 4.0, abs=1e-3)
    assert viol == []
    assert any("nose gear" in n for n in notes)


def test_taxiway_exactly_as_wide_as_the_rule_is_not_a_violation():
    ac = StandIn()
    pave = shapely.box(-100.0, -8.5, 600.0, 8.5)       # margin exactly 4.5
    mins, viol, _ = checks.gear_margins(straight(), ac, pave, margin=4.5)
    assert mins["overall"]["value"] == pytest.approx(4.5, abs=1e-9)
    assert viol == []


def test_steady_arc_inner_margin_matches_sqrt_r2_minus_d2():
    # legs at different x: the oracle is the distance of each tyre edge point from the
    # arc centre once U runs on the circle of radius sqrt(R^2 - d^2)
    r, d, ri = 50.0, 20.0, 38.0
    legs = (Leg("wing", 1.5, 4.0), Leg("body", -1.5, 2.0))
    ac = StandIn(gear_legs=legs)
    g = Guideline([Arc((0.0, 0.0), r, -math.pi / 2, math.radians(300.0))])
    motion = Motion(g, d)
    annulus = shapely.Point(0, 0).buffer(90.0, quad_segs=512).difference(shapely.Point(0, 0).buffer(ri, quad_segs=512))
    mins, _, _ = checks.gear_margins(motion, ac, annulus, margin=3.0)
    rho = math.sqrt(r * r - d * d)
    for leg in legs:
        expect = math.hypot(leg.x, rho - leg.y_outer) - ri
        got = mins[f"main gear {leg.name} leg left"]
        assert got["value"] == pytest.approx(expect, abs=0.01)
        # the worst point is on the inner circle it claims to be on
        assert math.hypot(got["x"], got["y"]) == pytest.approx(ri + got["value"], abs=1e-3)


def _notched(w, depth, a, width=2.0):
    return shapely.box(-100.0, -w / 2, 600.0, w / 2).difference(shapely.box(a, -w / 2 - 1, a + width, -w / 2 + depth))


def _dense_truth(motion, pave, x, y, s0, s1):
    """Brute force with plain shapely at 1 mm: the reference for the refined minimum."""
    s = np.arange(s0, s1, 1e-3)
    p = motion.body_points(s, x, y)
    dist = shapely.distance(shapely.points(p), pave.boundary)
    inside = shapely.contains_xy(pave, p[:, 0], p[:, 1])
    return float(np.min(np.where(inside, dist, -dist)))


@pytest.mark.parametrize("depth, expect", [(7.0, 0.5), (8.0, -0.5)])
def test_notch_between_coarse_samples_is_found(depth, expect):
    # samples at 7.3 m put the tyre edge 2.5 m before and 2.8 m after the 2 m notch
    ac, w, motion = StandIn(), 23.0, straight()
    a = 7.3 * 20 - 20.0 + 2.5
    pave = _notched(w, depth, a)
    st = sample_stations(motion, 7.3, max_step=None)
    tyre = motion.body_points(st, 0.0, -4.0)[:, 0]
    assert not np.any((tyre >= a) & (tyre <= a + 2.0))
    truth = _dense_truth(motion, pave, 0.0, -4.0, a + 20.0 - 1.0, a + 23.0)
    assert truth == pytest.approx(expect, abs=2e-3)
    for step, cap in ((7.3, None), (1.0, MAX_STEP)):
        mins, viol, _ = checks.gear_margins(motion, ac, pave, margin=4.5, step=step, max_step=cap)
        got = mins["main gear main leg right"]
        assert got["value"] == pytest.approx(truth, abs=0.01)
        assert a - 1e-6 <= got["x"] <= a + 2.0 + 1e-6
        assert [v.side for v in viol if v.part == "main gear main leg"] == ["right"]


def test_narrowing_taxiway_violation_ends_are_the_analytic_crossings():
    # the tyre edge meets the margin circle M about the step corner of the narrow part
    ac = StandIn(gear_legs=(Leg("wing", 1.5, 4.0), Leg("body", -1.5, 2.0)))
    x0, x1, wide, narrow, m = 200.0, 260.0, 23.0, 16.0, 4.5
    parts = [shapely.box(-100, -wide / 2, x0, wide / 2), shapely.box(x0 - 5, -narrow / 2, x1 + 5, narrow / 2),
             shapely.box(x1, -wide / 2, 600, wide / 2)]
    m2 = narrow / 2 - 4.0
    reach = math.sqrt(m * m - m2 * m2)
    for pave in (parts, shapely.union_all(parts)):   # overlapping pieces are merged
        mins, viol, _ = checks.gear_margins(straight(), ac, pave, margin=m, step=3.7)
        wing = sorted((v for v in viol if v.part == "main gear wing leg"), key=lambda v: v.side)
        assert [v.side for v in wing] == ["left", "right"]
        assert len(viol) == 2
        for v in wing:
            assert v.kind == "pavement" and v.required == m
            assert v.station_start == pytest.approx(x0 - reach + 20.0 - 1.5, abs=0.01)
            assert v.station_end == pytest.approx(x1 + reach + 20.0 - 1.5, abs=0.01)
            assert v.worst == pytest.approx(m2, abs=1e-3)
            assert x0 <= v.x <= x1
            assert v.y == pytest.approx(4.0 if v.side == "left" else -4.0, abs=1e-6)


# ------------------------------------------------------------------ obstacles


@pytest.mark.parametrize("sign, side", [(-1.0, "right"), (1.0, "left")])
def test_obstacle_beside_the_wingtip(sign, side):
    ac, motion = StandIn(), straight()
    ob = shapely.Point(250.0, sign * (20.0 + 3.0))
    res = checks.check_route(motion, ac, obstacles=[ob], clearance=4.5)
    got = res.min_obstacle_clearance[f"wingtip {side}"]
    assert got["value"] == pytest.approx(3.0, abs=1e-3)
    assert res.min_obstacle_clearance["overall"]["label"] == f"wingtip {side}"
    assert got["y"] == pytest.approx(sign * 20.0, abs=1e-6)
    (v,) = [v for v in res.violations if v.kind == "obstacle"]
    assert (v.part, v.side, v.obstacle) == ("wingtip", side, "#0")
    assert v.worst == pytest.approx(3.0, abs=1e-3)
    # the clearance circle of 4.5 m about the point meets the tip edge y = 20 at
    # +-sqrt(4.5^2 - 3^2) about x = 250; the tip edge spans body x -9..-6, U at s - 20
    half = math.sqrt(4.5**2 - 3.0**2)
    assert v.station_start == pytest.approx(250 - half + 20 + 6, abs=0.01)
    assert v.station_end == pytest.approx(250 + half + 20 + 9, abs=0.01)


def test_obstacle_minimum_refined_between_coarse_samples():
    # a pole passing the tailplane of an aircraft on a curve: no plateau, a true minimum
    ac = StandIn()
    g = Guideline([Line((-100.0, 0.0), (0.0, 0.0)), Arc((0.0, 40.0), 40.0, -math.pi / 2, math.pi / 2),
                   Line((40.0, 40.0), (40.0, 140.0))])
    motion = Motion(g, 20.0)
    obs = [shapely.Point(-5.0, 31.0), shapely.LineString([(60.0, 0.0), (70.0, 20.0)]), shapely.box(18, 5, 22, 9)]
    fine, _, _ = checks.obstacle_clearances(motion, ac, obs, clearance=4.5, step=0.05)
    coarse, _, _ = checks.obstacle_clearances(motion, ac, obs, clearance=4.5, step=9.1, max_step=None)
    for label, v in fine.items():
        if v["value"] is not None:
            assert coarse[label]["value"] == pytest.approx(v["value"], abs=0.01), label
            assert coarse[label]["obstacle"] == v["obstacle"]
    # brute force: distance of each part at 1 cm station spacing
    parts = {p.label: p for p in checks.aircraft_parts(ac)}
    s = np.arange(0.0, g.length, 0.01)
    for label, v in fine.items():
        if label == "overall" or v["value"] is None:
            continue
        piece = parts[label].pieces[0]
        pts = motion.body_points(s, piece[:, 0], piece[:, 1])
        polys = shapely.polygons(pts)
        best = min(float(np.min(shapely.distance(polys, o))) for o in obs)
        assert v["value"] == pytest.approx(best, abs=0.01), label
        assert v["value"] <= best + TOL_VALUE


# ------------------------------------------------------------------ steering


def _crossings(motion, w, level, s0, s1):
    f = lambda s: abs(math.degrees(motion.nose_steering(np.array([s]), w)[0])) - level
    s = np.linspace(s0, s1, 4001)
    v = np.array([f(x) for x in s])
    idx = np.flatnonzero(np.sign(v[:-1]) != np.sign(v[1:]))
    return [brentq(f, s[i], s[i + 1], xtol=1e-9) for i in idx]


def test_steering_limit_and_warning_on_tight_arc():
    # R < d: beta keeps growing on the arc, the nose wheel runs past 50 and 70 degrees
    ac = StandIn(max_steering_angle=70.0)
    arc = Arc((0.0, 10.0), 10.0, -math.pi / 2, math.radians(120.0))
    h = arc.end_heading
    g = Guideline([Line((-100.0, 0.0), (0.0, 0.0)), arc,
                   Line(tuple(arc.end), tuple(arc.end + 100.0 * np.array([math.cos(h), math.sin(h)])))])
    motion = Motion(g, 20.0)
    summary, viol, notes = checks.steering_checks(motion, ac, step=4.9, max_step=None)
    assert notes == []
    hard = [v for v in viol if v.severity == "violation"]
    warn = [v for v in viol if v.severity == "warning"]
    assert hard and warn
    for vs, level in ((hard, 70.0), (warn, 50.0)):
        cross = _crossings(motion, 18.0, level, 0.0, g.length)
        assert len(cross) == 2 * len(vs)
        for v, (a, b) in zip(vs, zip(cross[::2], cross[1::2])):
            assert (v.kind, v.part, v.required) == ("steering", "nose gear", level)
            assert v.station_start == pytest.approx(a, abs=0.01)
            assert v.station_end == pytest.approx(b, abs=0.01)
    s = np.linspace(0, g.length, 200001)
    peak = float(np.max(np.abs(np.degrees(motion.nose_steering(s, 18.0)))))
    assert summary["value"] == pytest.approx(peak, abs=0.02)
    assert hard[0].worst == pytest.approx(peak, abs=0.02)
    nose = motion.body_points(np.array([summary["station"]]), 18.0, 0.0)[0]
    assert (summary["x"], summary["y"]) == pytest.approx(tuple(nose), abs=1e-9)


def _light_route():
    """Lines, left and right arcs (one tighter than d) and a sharp vertex, for d = 1.5 m."""
    a1 = Arc((0.0, 12.0), 12.0, -math.pi / 2, math.radians(75.0))
    h = a1.end_heading
    p = a1.end + 20.0 * np.array([math.cos(h), math.sin(h)])
    l2 = Line(tuple(a1.end), tuple(p))
    # a right turn of radius 1.2 m (< d: beta grows all along it)
    n = np.array([math.sin(h), -math.cos(h)])
    a2 = Arc(tuple(p + 1.2 * n), 1.2, h + math.pi / 2, -math.radians(150.0))
    q = a2.end + 15.0 * np.array([math.cos(a2.end_heading), math.sin(a2.end_heading)])
    # then a 30 degree sharp vertex
    k = a2.end_heading + math.radians(30.0)
    return Guideline([Line((-30.0, 0.0), (0.0, 0.0)), a1, l2, a2, Line(tuple(a2.end), tuple(q)),
                      Line(tuple(q), tuple(q + 25.0 * np.array([math.cos(k), math.sin(k)])))])


def test_light_aircraft_steering_is_exact_without_bisecting_the_route(monkeypatch):
    # d = w = 1.5 m: the Lipschitz bound of |B| is weak enough that every metre used to
    # be bisected to centimetres. On a line or an arc beta is monotone (one autonomous
    # equation), so the largest |B| is at a sample: checked here against scipy's own
    # integration of d beta/ds = k - sin(beta)/d and against dense sampling
    from scipy.integrate import solve_ivp
    from dxfturn.checks import steering

    g = _light_route()
    assert len(g.kinks) == 1
    motion, w = Motion(g, 1.5), 1.5
    for i, seg in enumerate(g.segments):
        b0 = motion.segment_beta[i]
        k = 0.0 if isinstance(seg, Line) else seg.sign / seg.radius
        sol = solve_ivp(lambda s, b: k - np.sin(b) / 1.5, (0.0, seg.length), [b0], rtol=1e-11, atol=1e-12,
                        dense_output=True)
        local = np.linspace(0.0, seg.length, 2001)
        beta = sol.sol(local)[0]
        assert np.all(np.diff(beta) >= -1e-10) or np.all(np.diff(beta) <= 1e-10), i      # monotone
        assert motion.beta(g.starts[i] + local[1:-1]) == pytest.approx(beta[1:-1], abs=1e-8)
    sizes = []
    real = steering._refine

    def counted(*a, **k):
        out = real(*a, **k)
        sizes.append((len(a[2]), len(out[1])))
        return out

    monkeypatch.setattr(steering, "_refine", counted)
    ac = StandIn(cockpit_to_main_gear=1.5, nose_gear_to_main_gear=1.5, max_steering_angle=60.0)
    summary, viol, _ = checks.steering_checks(motion, ac)
    # dense samples and every segment's ends (both sides of the vertex)
    s = np.concatenate([np.linspace(0.0, g.length, 400001), g.starts, [g.kinks[0].station - 1e-7]])
    b = np.abs(np.degrees(motion.nose_steering(s, w)))
    assert summary["value"] == pytest.approx(float(b.max()), abs=1e-9)
    for v in viol:                       # the crossings are still bracketed to 2 mm
        level = v.required
        cross = _crossings(motion, w, level, max(0.0, v.station_start - 1.0), min(g.length, v.station_end + 1.0))
        assert v.station_start == pytest.approx(cross[0], abs=2e-3)
    assert {v.severity for v in viol} == {"violation", "warning"}
    # and only the crossings were refined, each from its sample interval (<= 1 m) to
    # 2 mm in at most 10 halvings: nothing else was bisected
    (before, after), = sizes
    assert after - before <= 10 * 2 * len(viol)


def _chain(pieces) -> Guideline:
    """Lines and arcs end to end from the origin heading east; a piece ``("kink", a)``
    turns the direction by ``a`` on the spot (a sharp vertex)."""
    p, h, segs = np.zeros(2), 0.0, []
    for kind, a, b in pieces:
        if kind == "kink":
            h += a
            continue
        if kind == "line":
            q = p + a * np.array([math.cos(h), math.sin(h)])
            segs.append(Line(tuple(p), tuple(q)))
        else:       # an arc of radius a turning b (left +)
            side = 1.0 if b > 0 else -1.0
            centre = p + side * a * np.array([-math.sin(h), math.cos(h)])
            arc = Arc(tuple(centre), a, h - side * math.pi / 2, b)
            segs.append(arc)
            q, h = np.asarray(arc.end, float), h + b
        p = q
    return Guideline(segs)


piece = st.one_of(st.tuples(st.just("line"), st.floats(0.5, 40.0), st.just(0.0)),
                  st.tuples(st.just("arc"), st.floats(0.6, 60.0), st.floats(-2.5, 2.5).filter(lambda b: abs(b) > 0.02)),
                  st.tuples(st.just("kink"), st.floats(-0.6, 0.6), st.just(0.0)))


@hypothesis.settings(max_examples=int(os.environ.get("DXFTURN_HYPOTHESIS_EXAMPLES", "15")), deadline=None,
                     derandomize=True)
@hypothesis.given(st.lists(piece, min_size=2, max_size=7), st.floats(0.8, 30.0), st.floats(0.5, 1.5))
def test_the_largest_steering_angle_is_exact_on_any_chain_of_lines_and_arcs(pieces, d, ratio):
    """Any chain of lines, arcs (down to R 0.6 m) and sharp vertices, any datum length:
    the largest |B| reported is the largest of a dense sampling and of every segment's
    ends (both sides of a vertex), to 1e-9 degrees while it stays below 90 degrees (the
    exact bound, beta monotone on a line or an arc, loses nothing), and to the engine's
    TOL_ANGLE beyond, where beta may wrap through 180 degrees and intervals are bisected."""
    g = _chain([("line", 5.0, 0.0)] + pieces)
    hypothesis.assume(g.length > 1.0)
    w = ratio * d
    motion = Motion(g, d)
    summary, _, _ = checks.steering_checks(motion, StandIn(cockpit_to_main_gear=d, nose_gear_to_main_gear=w,
                                                           max_steering_angle=60.0))
    s = np.concatenate([np.linspace(0.0, g.length, 20001), g.starts, [g.length],
                        [k.station - 1e-7 for k in g.kinks]])
    b = np.abs(np.degrees(motion.nose_steering(s, w)))
    exact = 1e-9 if b.max() < 89.0 else TOL_ANGLE
    assert float(b.max()) - exact <= summary["value"] <= float(b.max()) + TOL_ANGLE


def test_unknown_steering_limit_is_a_note_not_a_violation():
    ac = StandIn(max_steering_angle=None)
    g = Guideline([Line((-100.0, 0.0), (0.0, 0.0)), Arc((0.0, 15.0), 15.0, -math.pi / 2, math.pi / 2)])
    _, viol, notes = checks.steering_checks(Motion(g, 20.0), ac)
    assert all(v.severity == "warning" for v in viol) and viol
    assert len(notes) == 1 and "unknown" in notes[0]


def test_wide_arc_has_no_steering_findings():
    g = Guideline([Arc((0.0, 0.0), 60.0, -math.pi / 2, math.pi)])
    summary, viol, _ = checks.steering_checks(Motion(g, 20.0), StandIn())
    assert viol == []
    # steady state approaches B = atan(w/d tan(asin(d/R)))
    b_inf = math.degrees(math.atan(18.0 / 20.0 * math.tan(math.asin(20.0 / 60.0))))
    assert summary["value"] == pytest.approx(b_inf, abs=0.05)


# ------------------------------------------------------------------ route and tracks


def test_check_route_and_highlight_tracks():
    ac = StandIn()
    motion = straight()
    pave = _notched(23.0, 8.0, 150.0)
    res = checks.check_route(motion, ac, pavement=pave, obstacles=[shapely.Point(300.0, -22.0)],
                             margin=4.5, clearance=4.5)
    kinds = sorted((v.kind, v.part, v.side) for v in res.violations)
    assert kinds == [("obstacle", "wingtip", "right"), ("pavement", "main gear main leg", "right"),
                     ("pavement", "nose gear", "")]
    assert [v.station_start for v in res.violations] == sorted(v.station_start for v in res.violations)
    tracks = checks.violation_tracks(motion, res.violations)
    for v, t in zip(res.violations, tracks):
        ends = motion.body_points(np.array([v.station_start, v.station_end]), v.body_x, v.body_y)
        assert t[0] == pytest.approx(ends[0]) and t[-1] == pytest.approx(ends[1])
        worst = motion.body_points(np.array([v.station]), v.body_x, v.body_y)[0]
        assert (v.x, v.y) == pytest.approx(tuple(worst), abs=1e-6)
    # a range that skips both findings
    part = checks.check_route(motion, ac, pavement=pave, obstacles=[shapely.Point(300.0, -22.0)],
                              margin=4.5, clearance=4.5, station_range=(0.0, 100.0))
    assert part.violations == []


def test_parts_partition_the_outline():
    ac = StandIn()
    parts = checks.aircraft_parts(ac)
    labels = [p.label for p in parts]
    assert labels == ["wingtip left", "wingtip right", "horizontal stabiliser left",
                      "horizontal stabiliser right", "wing left", "wing right", "fuselage"]
    total = sum(shapely.Polygon(pc).area for p in parts for pc in p.pieces)
    assert total == pytest.approx(shapely.Polygon(ac.outline).area, rel=1e-9)
    tri = sum(shapely.Polygon(t).area for p in parts for t in p.triangles)
    assert tri == pytest.approx(total, rel=1e-9)


def test_library_aircraft_smoke():
    aircraft = pytest.importorskip("dxfturn.rules.aircraft")
    try:
        ac = aircraft.find_aircraft("A388")
    except Exception as exc:  # library not generated in this checkout
        pytest.skip(f"aircraft library unavailable: {exc}")
    g = Guideline([Line((-200.0, 0.0), (0.0, 0.0)), Arc((0.0, 45.0), 45.0, -math.pi / 2, math.pi / 2),
                   Line((45.0, 45.0), (45.0, 245.0))])
    motion = Motion(g, ac.datum_length("cockpit"))
    pave = shapely.LineString([(-200, 0)] + [tuple(p) for p in g.segments[1].point(np.linspace(0, g.segments[1].length, 181))]
                              + [(45, 245)]).buffer(12.5, cap_style="flat", join_style="mitre")
    res = checks.check_route(motion, ac, pavement=pave, margin=4.5, obstacles=[shapely.Point(100, -30)], clearance=7.5)
    labels = set(res.min_gear_edge_margin)
    assert {"main gear wing leg left", "main gear body leg right", "nose gear", "overall"} <= labels
    # the inner (left) wing gear cuts the corner of a plain 25 m taxiway
    assert any(v.kind == "pavement" and v.side == "left" for v in res.violations)
