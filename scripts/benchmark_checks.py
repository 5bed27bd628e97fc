"""Speed of dxfturn.checks on a large synthetic case (not a test).

A 10 km guideline of alternating straights and arcs, 1,000 pavement polygons along it
(overlapping strips, merged by the check), 500 obstacles (points, lines, small
buildings) scattered beside it, the A380 from the library (or a stand-in). Prints the
time of each check, the whole ``check_route``, the number of samples the refinement
added, and the ratio to the time it takes just to evaluate the raw tracks (every gear
point and outline vertex at the same sample stations).

Run: ``python scripts/benchmark_checks.py [--length 10000] [--seed 1]``
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np
import shapely

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from dxfturn import checks  # noqa: E402
from dxfturn.geom.segments import Arc, Line  # noqa: E402
from dxfturn.geom.guideline import Guideline  # noqa: E402
from dxfturn.motion.kinematics import Motion  # noqa: E402
from dxfturn.geom.pavement import PavementIndex  # noqa: E402
from dxfturn.motion.sampling import sample_stations  # noqa: E402


def build_route(length, rng):
    """Straights of 100-400 m and arcs of radius 50-200 m, turning 20-100 degrees either way."""
    segs, p, h, total = [], np.zeros(2), 0.0, 0.0
    while total < length:
        ln = rng.uniform(100, 400)
        q = p + ln * np.array([math.cos(h), math.sin(h)])
        segs.append(Line(tuple(p), tuple(q)))
        p, total = q, total + ln
        r = rng.uniform(50, 200)
        sweep = math.radians(rng.uniform(20, 100)) * rng.choice([-1.0, 1.0])
        sign = 1.0 if sweep > 0 else -1.0
        centre = p + sign * r * np.array([-math.sin(h), math.cos(h)])
        start = math.atan2(p[1] - centre[1], p[0] - centre[0])
        arc = Arc(tuple(centre), r, start, sweep)
        segs.append(arc)
        p, h, total = arc.end, arc.end_heading, total + arc.length
    return Guideline(segs)


def build_pavement(g, n, width):
    """n overlapping strips of pavement along the guideline.

    The first and last strips reach 100 m beyond the route ends, where the aircraft
    stands at the start and end poses (its main gear a datum length behind S).
    """
    edges = np.linspace(0, g.length, n + 1)
    polys = []
    for i, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        pts = g.point(np.linspace(max(0.0, a - 2.0), min(g.length, b + 2.0), 12))
        if i == 0:
            h = g.heading(np.array([0.0]))[0]
            pts = np.vstack([pts[0] - 100.0 * np.array([math.cos(h), math.sin(h)]), pts])
        if i == n - 1:
            h = g.heading(np.array([g.length]))[0]
            pts = np.vstack([pts, pts[-1] + 100.0 * np.array([math.cos(h), math.sin(h)])])
        polys.append(shapely.LineString(pts).buffer(width / 2, cap_style="flat", join_style="mitre"))
    return polys


def build_obstacles(g, n, rng):
    s = rng.uniform(0, g.length, n)
    side = rng.choice([-1.0, 1.0], n)
    off = rng.uniform(40.0, 90.0, n)
    base = g.point(s)
    h = g.heading(s)
    nrm = np.stack([-np.sin(h), np.cos(h)], axis=1)
    c = base + (side * off)[:, None] * nrm
    out = []
    for i, (x, y) in enumerate(c):
        k = i % 3
        if k == 0:
            out.append(shapely.Point(x, y))
        elif k == 1:
            out.append(shapely.LineString([(x, y), (x + rng.uniform(-8, 8), y + rng.uniform(-8, 8))]))
        else:
            out.append(shapely.box(x - 3, y - 3, x + 3, y + 3))
    return out


def stand_in():
    from types import SimpleNamespace

    left = [(36.0, 0.0), (33.0, 3.5), (18.0, 3.6), (-14.0, 39.9), (-19.0, 39.9), (-2.0, 3.9),
            (-25.0, 3.9), (-33.0, 15.2), (-37.4, 15.2), (-32.0, 0.0)]
    right = [(x, -y) for x, y in reversed(left[1:-1])]
    leg = SimpleNamespace
    return SimpleNamespace(name="A380 stand-in", cockpit_to_main_gear=32.3, main_gear_width=14.3,
                           nose_gear_to_main_gear=30.2,
                           gear_legs=(leg(name="wing", x=1.6, y_outer=7.2), leg(name="body", x=-1.6, y_outer=3.1)),
                           outline=np.array(left + right), wingtip=(-14.0, 39.9), stabiliser_tip=(-33.0, 15.2),
                           max_steering_angle=70.0)


def timed(fn, *a, **k):
    t = time.perf_counter()
    out = fn(*a, **k)
    return out, time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--length", type=float, default=10_000.0)
    ap.add_argument("--pavement", type=int, default=1000)
    ap.add_argument("--obstacles", type=int, default=500)
    ap.add_argument("--step", type=float, default=1.0)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    try:
        from dxfturn.rules.aircraft import find_aircraft

        ac = find_aircraft("A388")
    except Exception:  # library not available: same proportions by hand
        ac = stand_in()
    g = build_route(args.length, rng)
    motion = Motion(g, ac.cockpit_to_main_gear)
    pave = build_pavement(g, args.pavement, 30.0)
    obstacles = build_obstacles(g, args.obstacles, rng)
    print(f"aircraft {ac.name}; route {g.length:.0f} m in {len(g.segments)} segments; "
          f"{len(pave)} pavement polygons; {len(obstacles)} obstacles; step {args.step} m")

    stations, t_st = timed(sample_stations, motion, args.step)
    gear = checks.gear_points(ac)
    outline = np.asarray(ac.outline, float)
    bx = np.concatenate([[p[2] for p in gear], outline[:, 0]])
    by = np.concatenate([[p[3] for p in gear], outline[:, 1]])
    _, t_raw = timed(motion.body_points, stations, bx, by)
    print(f"samples {len(stations)}; raw tracks of {len(bx)} body points at them: {t_raw:.3f} s "
          f"(+ {t_st:.3f} s to choose the stations)")

    index, t_idx = timed(PavementIndex, pave)
    print(f"pavement index (merge {len(pave)} polygons, {len(index.segments)} edge segments): {t_idx:.3f} s")
    (gm, gv, _), t_gear = timed(checks.gear_margins, motion, ac, index, 4.5, stations=stations)
    print(f"gear margins ({len(gear)} tyre edge points): {t_gear:.3f} s, {len(gv)} violations, "
          f"min {gm['overall']['value']:.3f} m ({gm['overall']['label']})")
    (om, ov, _), t_obs = timed(checks.obstacle_clearances, motion, ac, obstacles, 7.5, stations=stations)
    ov_min = om.get("overall", {})
    print(f"obstacle clearance (5 parts): {t_obs:.3f} s, {len(ov)} violations, "
          f"min {ov_min.get('value', float('nan')):.3f} m ({ov_min.get('label')})")
    (sm, sv, _), t_steer = timed(checks.steering_checks, motion, ac, stations=stations)
    print(f"steering: {t_steer:.3f} s, {len(sv)} findings, max {sm['value']:.2f} deg")

    res, t_all = timed(checks.check_route, motion, ac, pavement=pave, obstacles=obstacles, margin=4.5,
                       clearance=7.5, step=args.step)
    print(f"check_route total (pavement merge included): {t_all:.3f} s; {len(res.violations)} findings")
    print(f"ratio check_route / raw track evaluation: {t_all / t_raw:.1f}")
    print(f"ratio check_route / (raw tracks + pavement merge): {t_all / (t_raw + t_idx):.1f}")


if __name__ == "__main__":
    main()
