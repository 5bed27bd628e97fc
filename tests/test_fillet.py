"""Fillet proposals: handbook numbers against the seed studies, the exact engine against
an independent ODE oracle, and every verified fillet against a denser independent check.

Tolerances are stated per test. The published values of validation.md were read off
charts; where one is outside its stated reading error of the exact model it is listed in
an explicit expected-deviation table with the reason, not hidden by a looser tolerance.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import shapely

from dxfturn.fillets import fillet
from dxfturn.fillets import handbook
from dxfturn.present import report
from dxfturn.rules.aircraft import GearLeg, find_aircraft
from dxfturn.geom.segments import Arc
from dxfturn.geom.guideline import turn
from dxfturn.motion.kinematics import Motion, propagate_line
from dxfturn.motion.sweep import Sweep
from dxfturn.fillets.turnframe import frame_from_curve
from dxfturn.rules.criteria import TOLERANCE, raise_target, short_by

solve_ivp = pytest.importorskip("scipy.integrate").solve_ivp

FT = 0.3048


def calc(*args, **kw):
    """The calculator as the command line prints it (plain data, metres)."""
    return report.calculator_entry(fillet.calculate(*args, **kw))


def study_aircraft(code, d, T, w=None, legs=None, **kw):
    """A library aircraft with the seed study's d and T (the study's model: one leg at U)."""
    base = find_aircraft(code)
    return dataclasses.replace(
        base, cockpit_to_main_gear=d, main_gear_width=T,
        nose_gear_to_main_gear=base.nose_gear_to_main_gear if w is None else w,
        gear_legs=tuple(legs) if legs else (GearLeg("main", 0.0, T / 2.0),), **kw)


# ------------------------------------------------------------------------------------
# ITA study tables (validation.md): Delta -> (lambda_max, beta at curve end, l)
# ------------------------------------------------------------------------------------

ITA = {
    "A380-800": ("A388", 32.294, 14.336, 25.0, 46.8, 0.832, {
        30: (5.36, 21.9, 57.3), 45: (6.62, 28.4, 67.3), 60: (7.82, 32.4, 71.3), 90: (10.01, 37.9, 77.3),
        120: (11.30, 41.9, 80.3), 135: (11.69, 42.15, 81.3), 150: (11.95, 43.9, 83.3)}),
    "B747-400": ("B744", 27.945, 12.6, 23.0, 46.8, 0.7, {
        30: (4.47, 20.8, 50.7), 45: (5.45, 25.8, 56.7), 60: (6.29, 29.55, 60.7), 90: (7.82, 33.8, 65.7),
        120: (8.72, 35.3, 66.7), 135: (8.94, 36.3, 67.2), 150: (9.03, 37.3, 68.7)}),
    "B777-300": ("B773", 34.85, 12.878, 23.0, 45.6, 0.561, {
        30: (5.92, 21.9, 78.0), 45: (7.41, 29.15, 90.0), 60: (8.82, 33.9, 95.0), 90: (12.20, 40.9, 102.0),
        120: (14.04, 44.65, 107.0), 135: (14.71, 45.15, 108.0), 150: (15.06, 47.9, 110.0)}),
    "A340-600": ("A346", 37.443, 12.61, 23.0, 45.6, 0.695, {
        30: (6.46, 22.5, 80.6), 45: (8.05, 29.75, 89.6), 60: (9.66, 34.5, 98.6), 90: (12.84, 42.5, 101.6),
        120: (14.68, 46.75, 110.6), 135: (15.54, 47.75, 111.6), 150: (15.73, 50.0, 114.6)}),
}
M_ITA = 4.5

#: Chart reading error on lambda_max stated by validation.md (m).
LAMBDA_TOL = 0.6
#: Tangent length l: charts overstate it by 5-10 %; exact l must be within 10 % of the chart.
L_REL_TOL = 0.10
#: Steering angle at the end of the curve. Measured: the exact value is below the chart
#: in 27 of 28 cases, by 0.1 to 2.44 deg (mean about 0.9 deg): the charts read high.
#: Tolerance 2.5 deg on the difference, plus a bias check (charts read high on average).
BETA_TOL_DEG = 2.5

#: Published lambda_max values outside the 0.6 m reading error of the exact model.
#: B777-300 (R/d = 1.31) from 90 deg on: the exact model gives 0.71-1.03 m LESS than the
#: study. Every other aircraft, including the A340-600 at a lower R/d (1.22), agrees
#: within 0.55 m, and the oracle confirms the exact values to 1 mm, so this is a chart
#: reading (or interpolation between R/d curves) error in the study, not a model error.
#: Expected exact values (m), to 0.01 m.
LAMBDA_EXPECTED_DEVIATIONS = {
    ("B777-300", 90): 11.49, ("B777-300", 120): 13.09, ("B777-300", 135): 13.68, ("B777-300", 150): 14.15,
}


def ita_cases():
    for name, (_, _, _, _, _, _, table) in ITA.items():
        for delta in table:
            yield name, delta


# ------------------------------------------------------------------------------------
# independent oracle: DOP853 on the ODE plus the rigid geometry to U
# ------------------------------------------------------------------------------------


def oracle(radius, delta_deg, d, lead_in, lead_out, left=True):
    """beta(s) and U(s) from scipy's DOP853 (rtol 1e-10), segment by segment.

    Independent of dxfturn: the turn geometry (S, phi, k) is written out here.
    Returns (station_pc, station_pt, f) with f(s) -> (beta, U (2,), lambda).
    """
    sg = 1.0 if left else -1.0
    dl = math.radians(delta_deg)
    arc_len = radius * dl
    s_pc, s_pt = lead_in, lead_in + arc_len
    centre = np.array([0.0, sg * radius])

    def path(s):
        s = np.atleast_1d(s)
        out = np.empty((len(s), 2))
        phi = np.empty(len(s))
        a = s < s_pc
        out[a] = np.c_[s[a] - s_pc, np.zeros(a.sum())]
        phi[a] = 0.0
        b = (s >= s_pc) & (s <= s_pt)
        th = (s[b] - s_pc) / radius
        out[b] = centre + radius * np.c_[np.sin(th), -sg * np.cos(th)]
        phi[b] = sg * th
        c = s > s_pt
        pt = centre + radius * np.array([math.sin(dl), -sg * math.cos(dl)])
        h = sg * dl
        out[c] = pt + (s[c] - s_pt)[:, None] * np.array([math.cos(h), math.sin(h)])
        phi[c] = h
        return out, phi

    pieces = []
    beta0 = 0.0
    for a, b, k in ((0.0, s_pc, 0.0), (s_pc, s_pt, sg / radius), (s_pt, s_pt + lead_out, 0.0)):
        sol = solve_ivp(lambda s, y, k=k: [k - math.sin(y[0]) / d], (a, b), [beta0], method="DOP853",
                        rtol=1e-10, atol=1e-13, dense_output=True)
        pieces.append((a, b, sol.sol))
        beta0 = float(sol.y[0, -1])

    def beta(s):
        s = np.atleast_1d(s)
        out = np.empty(len(s))
        for a, b, f in pieces:
            m = (s >= a) & (s <= b)
            if m.any():
                out[m] = f(s[m])[0]
        return out

    def u_of(s):
        p, phi = path(s)
        psi = phi - beta(s)
        return p - d * np.c_[np.cos(psi), np.sin(psi)]

    def lam(s):
        # distance of U to the guideline (entry line, arc, exit line), written out here
        u = u_of(s)
        pt = centre + radius * np.array([math.sin(dl), -sg * math.cos(dl)])
        h = np.array([math.cos(sg * dl), math.sin(sg * dl)])
        d_entry = np.where(u[:, 0] <= 0, np.abs(u[:, 1]), np.hypot(u[:, 0], u[:, 1]))
        t = (u - pt) @ h
        perp = np.abs((u - pt) @ np.array([-h[1], h[0]]))
        d_exit = np.where(t >= 0, perp, np.hypot(*(u - pt).T))
        rel = u - centre
        ang = np.arctan2(rel[:, 1], rel[:, 0])
        start = -sg * math.pi / 2
        within = np.mod(sg * (ang - start), 2 * math.pi) <= dl
        d_arc = np.where(within, np.abs(np.hypot(rel[:, 0], rel[:, 1]) - radius), np.inf)
        return np.minimum(np.minimum(d_entry, d_exit), d_arc)

    return s_pc, s_pt, beta, u_of, lam


def oracle_lambda_max(lam, a, b):
    s = np.arange(a, b, 0.05)
    v = lam(s)
    i = int(np.argmax(v))
    lo, hi = s[max(i - 1, 0)], s[min(i + 1, len(s) - 1)]
    g = (math.sqrt(5) - 1) / 2
    for _ in range(60):
        c1, c2 = hi - g * (hi - lo), lo + g * (hi - lo)
        if lam(c1)[0] >= lam(c2)[0]:
            hi = c2
        else:
            lo = c1
    return float(lam((lo + hi) / 2)[0])


@pytest.mark.parametrize("name,delta", list(ita_cases()))
def test_ita_exact_values_match_oracle_and_charts(name, delta):
    """Engine vs DOP853 oracle (1 mm lambda_max, 1e-6 rad beta_max); chart values within reading error."""
    code, d, T, X, R, lam_a_pub, table = ITA[name]
    ac = study_aircraft(code, d, T)
    res = calc(ac, delta, R, X, M_ITA, method="icao", geometry=False)
    icao = res["icao"]
    # the oracle, on the same textbook turn
    lead = 10.0 * d
    s_pc, s_pt, beta, _, lam = oracle(R, delta, d, 2.0 * d, lead)
    assert abs(math.radians(icao["beta_max_deg"]) - beta(s_pt)[0]) < 1e-6
    lam_o = oracle_lambda_max(lam, s_pc, s_pt + lead)
    assert abs(icao["lambda_max"] - lam_o) < 1e-3
    # published values
    lam_pub, beta_pub, l_pub = table[delta]
    assert icao["lambda_allowed"] == pytest.approx(lam_a_pub, abs=5e-4)
    if (name, delta) in LAMBDA_EXPECTED_DEVIATIONS:
        assert abs(icao["lambda_max"] - lam_pub) > LAMBDA_TOL       # still deviating: keep the list honest
        assert icao["lambda_max"] == pytest.approx(LAMBDA_EXPECTED_DEVIATIONS[(name, delta)], abs=0.01)
    else:
        assert abs(icao["lambda_max"] - lam_pub) <= LAMBDA_TOL
    assert abs(icao["beta_max_deg"] - beta_pub) <= BETA_TOL_DEG
    assert abs(icao["l"] - l_pub) <= L_REL_TOL * l_pub
    # r follows from lambda_max exactly
    assert icao["r"] == pytest.approx(R - (icao["lambda_max"] + M_ITA + T / 2), abs=1e-9)


def test_ita_steering_bias_charts_read_high():
    diffs = []
    for name, delta in ita_cases():
        code, d, T, X, R, _, table = ITA[name]
        res = calc(study_aircraft(code, d, T), delta, R, X, M_ITA, method="icao", geometry=False)
        diffs.append(res["icao"]["beta_max_deg"] - table[delta][1])
    assert np.mean(diffs) < 0 and max(diffs) < 0.25


@pytest.mark.parametrize("ratio,left", [(0.6, True), (1.0, False), (1.7, True), (3.3, False), (5.0, True)])
def test_engine_vs_oracle_positions(ratio, left):
    """Positions of U to 1 mm and beta to 1e-6 rad on arcs R/d 0.6..5, chained line-arc-line."""
    d = 20.0
    R = ratio * d
    g = turn(R, 100.0, 2 * d, 6 * d, left)
    mo = Motion(g, d)
    _, _, beta, u_of, _ = oracle(R, 100.0, d, 2 * d, 6 * d, left)
    s = np.linspace(0.0, g.length, 701)
    assert np.max(np.abs(mo.beta(s) - beta(s))) < 1e-6
    u, _ = mo.pose(s)
    assert np.max(np.hypot(*(u - u_of(s)).T)) < 1e-3


# ------------------------------------------------------------------------------------
# NTUA A321 worked case
# ------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def a321():
    # d = 16.9 is the worked method's datum length (the study puts the nose gear over the
    # centerline, so w = d here)
    return study_aircraft("A321", 16.9, 8.95, w=16.9)


@pytest.fixture(scope="module")
def ntua(a321):
    return calc(a321, 90.0, 35.0, 15.0, 3.0, m1=1.5, keep_geometry=True)


def test_ntua_arc_and_tangent(ntua):
    i = ntua["icao"]
    assert i["lambda_max"] / 16.9 == pytest.approx(0.24, abs=0.6 / 16.9)   # "24 % of d = 4 m"
    assert i["r"] == pytest.approx(23.525, abs=0.6)                        # lambda_max reading error
    assert i["lambda_allowed"] == pytest.approx(0.025, abs=1e-9)
    assert i["beta_max_deg"] == pytest.approx(28.0, abs=BETA_TOL_DEG)
    assert i["l"] == pytest.approx(79.1, rel=L_REL_TOL)                    # exact 81.06 (+2.5 %)


def test_ntua_composite(ntua):
    c = ntua["icao-composite"]
    assert c["lambda_allowed_m1"] == pytest.approx(1.525, abs=1e-9)
    assert c["beta_residual_m1_deg"] == pytest.approx(5.0, abs=0.5)       # exact 5.18
    assert c["l1"] == pytest.approx(12.1, rel=L_REL_TOL)                   # exact 11.55
    assert c["offset"] == pytest.approx(1.5)


def test_ntua_faa_formulas_exact():
    q = handbook.faa_quantities(16.9, 16.9, 35.0, 15.0, 8.95, 3.0, math.radians(28.0))
    assert q["A_max_deg"] == pytest.approx(28.87, abs=0.005)
    assert q["F"] == pytest.approx(23.18, abs=0.01)
    assert q["L"] == pytest.approx(81.46, abs=0.01)


def test_ntua_exit_straight_tractrix():
    """Exit straight from beta 28 deg: lambda/d at F/d (the study's graphical table, 0.01)."""
    for fd, lam_d in ((0.34, 0.35), (0.69, 0.25), (1.21, 0.15), (1.62, 0.10), (2.31, 0.05)):
        b = float(propagate_line(math.radians(28.0), np.array([fd * 16.9]), 16.9)[0])
        assert math.sin(b) == pytest.approx(lam_d, abs=0.012)


def test_ntua_proposals_verified_or_corrected(ntua):
    by = {p.method: p for p in ntua["_proposals"]}
    assert by["exact"].verified
    for p in ntua["_proposals"]:
        assert p.verified or (p.correction is not None and p.correction.verified)


# ------------------------------------------------------------------------------------
# ITA added area (Table 16)
# ------------------------------------------------------------------------------------

ITA_AREA = {
    "A380-800": [342.56, 542.06, 722.37, 1183.92, 1478.95, 1554.54, 1670.89],
    "B747-400": [255.12, 392.96, 526.14, 863.54, 1054.46, 1107.10, 1152.57],
}


@pytest.mark.parametrize("name", list(ITA_AREA))
def test_ita_added_area_magnitude_and_growth(name):
    code, d, T, X, R, _, table = ITA[name]
    ac = study_aircraft(code, d, T)
    areas = [calc(ac, delta, R, X, M_ITA, method="icao")["icao"]["proposal"]["added_area"]
             for delta in table]
    assert all(b > a for a, b in zip(areas, areas[1:]))            # grows with Delta
    for mine, pub in zip(areas, ITA_AREA[name]):
        assert 0.5 < mine / pub < 2.0                               # same order of magnitude


# ------------------------------------------------------------------------------------
# limits, mirror, deflections, proof
# ------------------------------------------------------------------------------------


def test_steady_state_long_arc():
    # R/d = 3: the transient decays as exp(-sqrt(8) theta), below 1e-7 after 340 degrees
    d, R = 20.0, 60.0
    mo = Motion(turn(R, 350.0, 10.0, 10.0), d)
    s = 10.0 + R * math.radians(340.0)
    b = float(mo.beta(np.array([s]))[0])
    assert b == pytest.approx(math.asin(d / R), abs=1e-7)
    u, _ = mo.pose(np.array([s]))
    assert math.hypot(u[0, 0] - 0.0, u[0, 1] - R) == pytest.approx(math.sqrt(R**2 - d**2), abs=1e-6)


@pytest.fixture(scope="module")
def a380_legs():
    # two legs at different x: their tracks differ, which the ICAO model ignores
    return study_aircraft("A388", 32.294, 14.336,
                          legs=[GearLeg("wing", 1.6, 6.0), GearLeg("body", -1.6, 7.168)], max_steering_angle=70.0)


@pytest.mark.parametrize("radius", [32.294, 25.0])
def test_r_over_d_at_most_one(a380_legs, radius):
    res = calc(a380_legs, 90.0, radius, 25.0, 4.5, keep_geometry=True)
    i = res["icao"]
    assert i["R_over_d"] <= 1.0 + 1e-12
    if radius < 32.294:
        # Doc 9157 rule: chart quantities at R/d = 1 with the same deflection
        at_one = calc(a380_legs, 90.0, 32.294, 25.0, 4.5, method="icao", geometry=False)["icao"]
        assert i["lambda_max"] == pytest.approx(at_one["lambda_max"], abs=1e-9)
        assert i["beta_max_deg"] == pytest.approx(at_one["beta_max_deg"], abs=1e-9)
        assert i["r"] == pytest.approx(radius - (at_one["lambda_max"] + 4.5 + 7.168), abs=1e-9)
        assert "R/d = 1" in i["rule_R_over_d"]
    assert res["faa"]["A_max_deg"] == pytest.approx(90.0) if radius < 32.294 else True
    exact = res["exact"]["proposal"]
    assert exact["verified"]


def test_steering_limit_reported(a380_legs):
    tight = dataclasses.replace(a380_legs, max_steering_angle=45.0)
    res = calc(tight, 90.0, 25.0, 25.0, 4.5, geometry=False)
    assert res["motion"]["steering_exceeded"]
    assert any("steering" in n for n in res["notes"])


def test_faa_steering_warning():
    q = handbook.faa_quantities(34.85, 31.22, 40.0, 23.0, 12.878, 4.5, math.radians(40.0))
    assert q["B_max_deg"] > 50.0
    assert any("50 deg" in w for w in q["warnings"])


def test_too_narrow_taxiway(a380_legs):
    res = calc(a380_legs, 90.0, 46.8, 20.0, 4.5)
    i = res["icao"]
    assert not i["feasible"] and i["F"] is None and i["l"] is None
    assert i["required_width"] == pytest.approx(14.336 + 9.0)
    assert any("no fillet possible" in n for n in i["proposal"]["notes"])
    assert res["exact"]["proposal"]["edge"] is None


def _numbers(res):
    out = {}
    for key in ("icao", "icao-composite", "faa"):
        for k, v in res[key].items():
            if isinstance(v, float):
                out[f"{key}.{k}"] = v
    for key in ("icao", "icao-composite", "faa", "exact"):
        p = res[key]["proposal"]
        out[f"{key}.area"] = p["added_area"]
        out[f"{key}.margin"] = p["min_margin"]
    return out


def test_right_turn_mirrors_left(a380_legs):
    left = _numbers(calc(a380_legs, 75.0, 46.8, 25.0, 4.5, left=True))
    right = _numbers(calc(a380_legs, 75.0, 46.8, 25.0, 4.5, left=False))
    for k in left:
        assert right[k] == pytest.approx(left[k], rel=1e-6, abs=2e-3), k


def dense_margin(ctx, proposal, spacing=0.05):
    """Independent check: every leg, both sides, every 5 cm, plain shapely, no refinement."""
    sw, c = ctx["sweep"], ctx["curve"]
    pav = shapely.union_all([ctx["reference"], *proposal.proved])
    shapely.prepare(pav)
    st = np.arange(c.station_start, c.influence_end, spacing)
    xs, ys = [], []
    for leg in sw.aircraft.gear_legs:
        xs += [leg.x, leg.x]
        ys += [leg.y_outer, -leg.y_outer]
    pts = sw.motion.body_points(st, np.array(xs), np.array(ys)).reshape(-1, 2)
    dist = shapely.distance(pav.boundary, shapely.points(pts))
    inside = shapely.contains_xy(pav, pts[:, 0], pts[:, 1])
    return float(np.min(np.where(inside, dist, -dist)))


@pytest.mark.parametrize("delta", [10.0, 45.0, 90.0, 135.0, 180.0])
def test_deflections_and_verified_fillets_keep_the_margin(a380_legs, delta):
    res = calc(a380_legs, delta, 46.8, 25.0, 4.5, keep_geometry=True)
    ctx = res["_context"]
    assert res["exact"]["proposal"]["verified"]
    for p in res["_proposals"]:
        if p.verified:
            dense = dense_margin(ctx, p)
            assert dense >= 4.5 - TOLERANCE - 1e-3
            assert abs(dense - p.min_margin) < 0.01      # the proof's minimum to 1 cm
        elif not p.applies:
            # outside the method's validity: no geometry and no claim
            assert p.edge is None and p.verified is None and p.not_applicable
        else:
            # handbook approximations may fall short; then a verified correction is offered
            assert p.correction is not None and p.correction.verified
            assert p.margin_at is not None


def test_both_directions_and_outer_side(a380_legs):
    res = calc(a380_legs, 90.0, 46.8, 25.0, 4.5, method="exact", both_directions=True, keep_geometry=True)
    one_way = calc(a380_legs, 90.0, 46.8, 25.0, 4.5, method="exact")
    two = res["exact"]["proposal"]
    assert two["verified"]
    # serving the reverse direction needs the long tangent on the entry side too
    assert two["l_entry"] == pytest.approx(two["l_exit"], abs=0.05)
    assert two["added_area"] > one_way["exact"]["proposal"]["added_area"]
    assert res["outer"]["proposal"]["verified"] and res["outer"]["proposal"]["added_area"] == 0.0


def test_feet_input_gives_feet_results(a380_legs):
    """The same turn given in feet: the same figures, answered in feet (angles in degrees)."""
    m = calc(a380_legs, 90.0, 45.6, 23.0, 4.5, geometry=False)
    ft = calc(a380_legs, 90.0, 45.6 / FT, 23.0 / FT, 4.5 / FT, m1=1.5 / FT, units="ft",
                          geometry=False)
    assert (m["units"], ft["units"]) == ("m", "ft")
    for key in ("icao", "icao-composite", "faa"):
        for k, v in m[key].items():
            if isinstance(v, float):
                got = ft[key][k] if k.endswith("_deg") or k == "R_over_d" else ft[key][k] * FT
                # the report rounds lengths to 1e-6 of their unit
                assert got == pytest.approx(v, rel=1e-9, abs=2e-6), (key, k)


def test_default_margin_has_provenance():
    ac = find_aircraft("B744")
    res = calc(ac, 90.0, 45.6, 23.0, method="icao", geometry=False)
    assert res["inputs"]["margin"] == pytest.approx(res["margin_source"]["value"])
    assert res["margin_source"]["provenance"]["rule"].startswith("clearance distance M")


def test_tdg_table_and_format(ntua):
    tdg = ntua["tdg_table"]
    assert tdg is not None and "table values" in tdg["label"]
    assert tdg["table_deflection_deg"] == 90
    text = report.calculator_table(ntua)
    for token in ("lambda_max", "r (m)", "A_max", "L lead-in", "proof", "TDG"):
        assert token in text


def test_json_ready(ntua):
    import json

    plain = {k: v for k, v in ntua.items() if not k.startswith("_")}
    json.dumps(plain)


def test_propose_on_a_drawn_route(a380_legs):
    """propose() on a route with an offset start and existing pavement: missing area."""
    g = turn(46.8, 90.0, 300.0, 300.0)
    sw = Sweep(g, a380_legs)
    c = sw.curves[0]
    frame = frame_from_curve(g, c, 25.0)
    existing = frame.reference_taxiway(60.0)
    props = fillet.propose(sw, c, 25.0, 4.5, methods=("icao", "exact"), pavement=existing)
    for p in props:
        assert p.verified
        assert p.missing_area == pytest.approx(p.added_area, rel=1e-3)
        assert p.edge and any(isinstance(sg, Arc) for sg in p.edge)


def test_raise_target_raises_by_the_shortfall_until_the_proof_passes():
    """The one design-prove-raise loop: each round aims higher by what the last proof
    missed plus the step, stops at the first passing design, and gives up after its
    rounds with the last design."""
    tried = []

    def design(target):
        tried.append(target)
        return target - 0.01          # the proof finds 1 cm less than designed for

    def shortfall(found):
        missed = short_by(found, 1.0)
        return missed if missed > 0 else None

    assert raise_target(design, shortfall, 1.0, 0.002) == pytest.approx(1.0 + TOLERANCE + 0.002 - 0.01)
    assert tried == [1.0, 1.0 + (short_by(0.99, 1.0) + 0.002)]
    tried.clear()
    assert raise_target(lambda t: tried.append(t) or t, lambda found: 1.0, 0.0, 0.5, rounds=3) == 3.0
    assert tried == [0.0, 1.5, 3.0]
