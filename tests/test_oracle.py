"""Self-checks of the independent oracle (tests/oracle.py) against analytic facts."""
import math
import subprocess
import sys
from pathlib import Path

import ezdxf
import numpy as np
import pytest
import shapely
from ezdxf.path import make_path

from oracle import Route, brute_margin, sweep

REVERSE = [("line", 40.0), ("arc", 50.0, math.radians(70)), ("line", 10.0),
           ("arc", 35.0, -math.radians(110)), ("line", 30.0)]


def test_oracle_imports_no_dxfturn():
    """The oracle must stay independent of the code it checks."""
    code = ("import sys; sys.path.insert(0, sys.argv[1]); import oracle; "
            "print([m for m in sys.modules if m.startswith('dxfturn')])")
    out = subprocess.run([sys.executable, "-c", code, str(Path(__file__).parent)],
                         capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_route_continuous_at_joints():
    route = Route(REVERSE, start=(5.0, -3.0), heading=0.3)
    joints = np.cumsum([route._pieces[i].length for i in range(len(REVERSE) - 1)])
    eps = 1e-7
    for s in joints:
        before, at, after = route.point([s - eps, s, s + eps])
        assert np.linalg.norm(at - before) < 1.01 * eps
        assert np.linalg.norm(after - at) < 1.01 * eps
        h = route.heading([s - eps, s, s + eps])
        assert np.ptp(h) < 1e-8
    # total heading change, and a quarter circle ending where geometry says
    assert route.heading(route.length)[0] == pytest.approx(0.3 + math.radians(70 - 110), abs=1e-12)
    quarter = Route([("arc", 10.0, math.pi / 2)])
    assert np.allclose(quarter.point(quarter.length), [10.0, 10.0], atol=1e-12)
    assert route.curvature(40.0)[0] == pytest.approx(1 / 50.0)


def test_band_area_reverse_curve():
    route = Route(REVERSE, start=(100.0, 200.0), heading=-1.0)
    width = 23.0
    band = route.band(width)
    assert band.is_valid
    assert band.area == pytest.approx(width * route.length, rel=1e-3)
    assert route.band(width, extend=15.0).area == pytest.approx(width * (route.length + 30.0), rel=1e-3)
    # the band edge is width/2 from the centerline everywhere (chord error < 0.1 mm)
    s = route.stations(0.5)
    inner = route.point(s[(s > width / 2) & (s < route.length - width / 2)])   # away from the caps
    dist = shapely.distance(shapely.points(inner), band.exterior)
    assert np.all(np.abs(dist - width / 2) < 1e-4)


def test_sweep_steady_state_on_long_left_arc():
    radius, d, sweep_rad = 60.0, 20.0, 6.0
    route = Route([("line", 50.0), ("arc", radius, sweep_rad)])
    res = sweep(route, d, spacing=0.5)
    assert res.beta[-1] == pytest.approx(math.asin(d / radius), abs=1e-6)
    centre = np.array([50.0, radius])
    ou = np.linalg.norm(res.u[-1] - centre)
    assert ou == pytest.approx(math.sqrt(radius**2 - d**2), abs=1e-6)
    # mid-arc against the closed form of kinematics.md (X > 1, t0 = 0 at the PC)
    theta = 1.3
    x = radius / d
    k = math.sqrt(x * x - 1)
    t1, t2 = x + k, x - k
    e = math.exp(k * theta) * (0 - t1) / (0 - t2)
    beta_cf = 2 * math.atan((t1 - e * t2) / (1 - e))
    assert res.beta_at(50.0 + radius * theta)[0] == pytest.approx(beta_cf, abs=1e-9)
    # U stays on the aircraft axis, d behind S
    assert np.allclose(np.linalg.norm(res.point - res.u, axis=1), d)
    assert np.allclose(res.body(d, 0.0), res.point)


def test_lwpolyline_roundtrip_through_ezdxf(tmp_path):
    route = Route(REVERSE, start=(1234.5, -678.9), heading=2.0)
    doc = ezdxf.new("R2013")
    doc.modelspace().add_lwpolyline(route.lwpolyline_vertices(), format="xyb")
    doc.saveas(tmp_path / "route.dxf")
    (lwp,) = ezdxf.readfile(tmp_path / "route.dxf").modelspace().query("LWPOLYLINE")
    assert np.allclose(make_path(lwp).end.vec2, route.end, atol=1e-6)
    length = 0.0
    for e in lwp.virtual_entities():
        if e.dxftype() == "LINE":
            length += (e.dxf.end - e.dxf.start).magnitude
        else:
            span = (e.dxf.end_angle - e.dxf.start_angle) % 360.0
            length += e.dxf.radius * math.radians(span)
    assert length == pytest.approx(route.length, abs=1e-6)


def test_brute_margin_analytic_cases():
    width, half_t = 23.0, 4.5
    legs = [(0.0, half_t), (-1.5, half_t - 2.0)]
    straight = Route([("line", 100.0)])
    m = brute_margin(straight, 15.0, legs, straight.band(width, extend=40.0))   # U starts 15 m back
    assert m["value"] == pytest.approx(width / 2 - half_t, abs=1e-9)
    assert m["leg"] == (0.0, half_t)
    # steady state on a long left arc: inner tyre edge at |OU| - T/2 from the centre
    radius, d = 60.0, 20.0
    route = Route([("line", 50.0), ("arc", radius, 4.5), ("line", 10.0)])   # arc ends at s = 320
    band = route.band(width, extend=20.0)
    m = brute_margin(route, d, legs[:1], band, spacing=0.2, station_range=(250.0, 320.0))
    expected = math.sqrt(radius**2 - d**2) - half_t - (radius - width / 2)
    assert m["side"] == "left"
    assert m["value"] == pytest.approx(expected, abs=2e-4)
    right_only = brute_margin(route, d, legs[:1], band, spacing=0.2,
                              station_range=(250.0, 320.0), sides=("right",))
    assert right_only["side"] == "right" and right_only["value"] > m["value"]
