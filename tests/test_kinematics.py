"""The closed-form engine against an independent numeric oracle and analytic limits.

Oracle: scipy's DOP853 integrating dbeta/ds = k(s) - sin(beta)/d at rtol 1e-10, segment
by segment (k is discontinuous at joints), with the datum point's path taken from its
own analytic parametrisation written here, not from dxfturn.geometry. Required agreement
(validation.md): 1 mm on positions, 1e-6 rad on angles.
"""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dxfturn.geom.segments import Arc, Curve, Line
from dxfturn.geom.guideline import Guideline, turn
from dxfturn.motion.kinematics import Motion, propagate_arc, propagate_line

POS_TOL = 1e-3      # m
ANG_TOL = 1e-6      # rad


def oracle_path(pieces, d, beta0=0.0, n=60):
    """Integrate the law over a chain of ('line', L) / ('arc', R, sweep) pieces.

    Returns stations, beta, U positions, starting at the origin heading +x.
    """
    s_all, b_all, u_all = [], [], []
    x, y, phi, s0, beta = 0.0, 0.0, 0.0, 0.0, beta0
    for piece in pieces:
        if piece[0] == "line":
            length, k = piece[1], 0.0
        else:
            r, sweep = piece[1], piece[2]
            length, k = r * abs(sweep), math.copysign(1.0 / r, sweep)
        ss = np.linspace(0.0, length, n)
        sol = solve_ivp(lambda s, b: [k - math.sin(b[0]) / d], (0.0, length), [beta],
                        method="DOP853", rtol=1e-10, atol=1e-12, t_eval=ss)
        b = sol.y[0]
        if k == 0:
            sx, sy, ph = x + ss * math.cos(phi), y + ss * math.sin(phi), np.full(n, phi)
        else:
            cx, cy = x - math.sin(phi) / k, y + math.cos(phi) / k
            ph = phi + k * ss
            sx, sy = cx + np.sin(ph) / k, cy - np.cos(ph) / k
        psi = ph - b
        u = np.stack([sx - d * np.cos(psi), sy - d * np.sin(psi)], axis=1)
        s_all.append(s0 + ss)
        b_all.append(b)
        u_all.append(u)
        x, y, phi, s0, beta = sx[-1], sy[-1], ph[-1], s0 + length, b[-1]
    return np.concatenate(s_all), np.concatenate(b_all), np.concatenate(u_all)


def build(pieces):
    segs, p, phi = [], np.zeros(2), 0.0
    for piece in pieces:
        if piece[0] == "line":
            q = p + piece[1] * np.array([math.cos(phi), math.sin(phi)])
            segs.append(Line(tuple(p), tuple(q)))
            p = q
        else:
            r, sweep = piece[1], piece[2]
            sign = math.copysign(1.0, sweep)
            c = p + sign * r * np.array([-math.sin(phi), math.cos(phi)])
            a = Arc(tuple(c), r, math.atan2(p[1] - c[1], p[0] - c[0]), sweep)
            segs.append(a)
            p, phi = a.end, phi + sweep
    return Guideline(segs)


@pytest.mark.parametrize("ratio", [0.6, 0.9, 1.0, 1.2, 2.0, 3.3, 5.0])
@pytest.mark.parametrize("sign", [1, -1])
def test_arc_against_oracle(ratio, sign):
    d = 20.0
    r = ratio * d
    sweep = sign * (math.radians(100) if ratio >= 1 else math.radians(40))
    pieces = [("line", 60.0), ("arc", r, sweep), ("line", 90.0)]
    s, beta, u = oracle_path(pieces, d, beta0=0.05)
    m = Motion(build(pieces), d, beta0=0.05)
    mu, _ = m.pose(s)
    assert np.max(np.abs(m.beta(s) - beta)) < ANG_TOL
    assert np.max(np.hypot(*(mu - u).T)) < POS_TOL


def test_chained_segments_against_oracle():
    d = 27.945
    pieces = [("line", 40.0), ("arc", 46.8, math.radians(90)), ("arc", 80.0, math.radians(-60)),
              ("line", 15.0), ("arc", 30.0, math.radians(-120)), ("line", 120.0)]
    s, beta, u = oracle_path(pieces, d)
    m = Motion(build(pieces), d)
    mu, _ = m.pose(s)
    assert np.max(np.abs(m.beta(s) - beta)) < ANG_TOL
    assert np.max(np.hypot(*(mu - u).T)) < POS_TOL


def test_straight_is_tractrix():
    d, b0 = 25.0, math.radians(35)
    s = np.linspace(0, 200, 41)
    beta = propagate_line(b0, s, d)
    np.testing.assert_allclose(np.tan(beta / 2), math.tan(b0 / 2) * np.exp(-s / d), rtol=1e-12)


@pytest.mark.parametrize("ratio", [1.3, 2.0, 4.0])
def test_steady_state_on_long_arc(ratio):
    """beta -> asin(d/R) and |OU| -> sqrt(R^2 - d^2) (analytic steady state)."""
    d = 30.0
    r = ratio * d
    g = Guideline([Arc((0.0, 0.0), r, -math.pi / 2, 20 * math.pi)])
    m = Motion(g, d)
    end = np.array([g.length])
    assert abs(m.beta(end)[0] - math.asin(d / r)) < 1e-9
    u, _ = m.pose(end)
    assert abs(math.hypot(*u[0]) - math.sqrt(r * r - d * d)) < 1e-6


def test_closed_forms_match_kinematics_md():
    """The Möbius form equals the three closed forms written in kinematics.md."""
    d, t0 = 10.0, math.tan(0.2 / 2)
    theta = np.linspace(0, 3, 31)
    for X in (2.5, 1.0, 0.5):
        r = X * d
        got = np.tan(propagate_arc(0.2, theta * r, r, 1, d) / 2)
        if X > 1:
            K = math.sqrt(X * X - 1)
            t1, t2 = X + K, X - K
            E = np.exp(K * theta) * (t0 - t1) / (t0 - t2)
            want = (t1 - E * t2) / (1 - E)
        elif X == 1:
            want = 1 - 2 / (theta + 2 / (1 - t0))
        else:
            q = math.sqrt(1 - X * X)
            want = X + q * np.tan(q * theta / 2 + math.atan((t0 - X) / q))
        np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-12)


def test_r_below_d_keeps_turning_without_crash():
    d = 30.0
    g = turn(15.0, 180, 50, 50)
    m = Motion(g, d)
    s = np.linspace(0, g.length, 500)
    b = m.beta(s)
    assert np.all(np.isfinite(b))
    assert np.max(np.abs(b)) > math.radians(90)


def test_step_changes_density_not_values():
    g = turn(45.6, 90, 80, 150)
    m = Motion(g, 34.85)
    fine = np.linspace(0, g.length, 5001)
    coarse = fine[::250]
    np.testing.assert_array_equal(m.beta(coarse), m.beta(fine)[::250])


def test_numeric_curve_matches_arc():
    """RK4 on a sampled circle agrees with the closed form (numeric path, stated tol)."""
    r, d = 40.0, 25.0
    t = np.linspace(0, math.pi / 2, 1201)
    pts = np.stack([r * np.cos(t - math.pi / 2), r * np.sin(t - math.pi / 2) + r], axis=1)
    d1 = np.stack([-r * np.sin(t - math.pi / 2), r * np.cos(t - math.pi / 2)], axis=1)
    d2 = np.stack([-r * np.cos(t - math.pi / 2), -r * np.sin(t - math.pi / 2)], axis=1)
    curve = Curve.from_derivatives(pts, d1, d2)
    mc = Motion(Guideline([curve]), d)
    ma = Motion(Guideline([Arc((0.0, r), r, -math.pi / 2, math.pi / 2)]), d)
    s = np.linspace(0, curve.length, 77)
    assert abs(curve.length - r * math.pi / 2) < 1e-5
    assert np.max(np.abs(mc.beta(s) - ma.beta(s))) < 1e-6
    assert mc.numeric_error < 1e-6
    assert np.max(np.hypot(*(mc.pose(s)[0] - ma.pose(s)[0]).T)) < 1e-4


def test_sharp_vertex_takes_the_whole_jump():
    g = Guideline([Line((0, 0), (50, 0)), Line((50, 0), (50, 50))])
    m = Motion(g, 20.0)
    assert abs(m.beta(np.array([50.0 + 1e-12]))[0] - math.pi / 2) < 1e-9


def test_large_coordinates_lose_nothing():
    """The same turn at UTM-sized coordinates (local frame handled by the caller) is identical
    when shifted back; the engine itself is translation invariant."""
    base = turn(35.0, 90, 60, 60)
    off = np.array([5.0e6, 1.0e6])
    shifted = Guideline([Line(tuple(np.add(s.p0, off)), tuple(np.add(s.p1, off))) if isinstance(s, Line)
                         else Arc(tuple(np.add(s.center, off)), s.radius, s.start_angle, s.sweep)
                         for s in base.segments])
    s = np.linspace(0, base.length, 101)
    a = Motion(base, 16.9).pose(s)[0]
    b = Motion(shifted, 16.9).pose(s)[0] - off
    assert np.max(np.abs(a - b)) < 1e-6
