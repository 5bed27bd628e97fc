"""The swept envelope from edge ribbons (dxfturn.geom.sweeparea) against an oracle:
the union of the outline at poses 0.05 m apart, ten times as dense as the envelope's.

The oracle's own scallops are of the order of its spacing times the outline's corner
angles (a few centimetres); the envelope is stated within SWEEP_TOLERANCE (0.01 m) of
the swept area, so it must lie within that of the oracle and the oracle within that
plus its scallops of it; the two areas differ by a sliver along the boundary.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from dxfturn.geom.guideline import Guideline
from dxfturn.geom.segments import Arc, Line
from dxfturn.geom.sweeparea import SWEEP_TOLERANCE, chord_poses, edge_ribbons, swept_area
from dxfturn.motion.sweep import Sweep
from dxfturn.rules.aircraft import find_aircraft
from dxfturn.rules.aircraft.tow import tow_for

A320 = find_aircraft("A320")
#: Oracle spacing (metres) and how far its scallops reach (a 0.05 m step past a corner).
ORACLE, SCALLOP = 0.05, 0.05


def straight() -> Guideline:
    return Guideline([Line((0.0, 0.0), (200.0, 0.0))])


def curve() -> Guideline:
    """A straight, a 90 degree left turn of R 45 m, a straight."""
    a = Line((0.0, 0.0), (60.0, 0.0))
    arc = Arc(center=(60.0, 45.0), radius=45.0, start_angle=-math.pi / 2, sweep=math.pi / 2)
    return Guideline([a, arc, Line(tuple(arc.end), (arc.end[0], arc.end[1] + 60.0))])


def s_bend() -> Guideline:
    """Left R 40 m then at once right R 40 m, 60 degrees each."""
    a = Line((0.0, 0.0), (40.0, 0.0))
    left = Arc(center=(40.0, 40.0), radius=40.0, start_angle=-math.pi / 2, sweep=math.pi / 3)
    c2 = 2 * np.asarray(left.end) - np.asarray(left.center)
    start = math.atan2(left.end[1] - c2[1], left.end[0] - c2[0])
    right = Arc(center=tuple(c2), radius=40.0, start_angle=start, sweep=-math.pi / 3)
    return Guideline([a, left, right, Line(tuple(right.end), tuple(np.add(right.end, (60.0, 0.0))))])


def pushback() -> Guideline:
    """Main gear path of a push-back: 25 m back, a 90 degree turn of R 20 m, 30 m on."""
    a = Line((0.0, 0.0), (0.0, -25.0))
    arc = Arc(center=(20.0, -25.0), radius=20.0, start_angle=math.pi, sweep=math.pi / 2)
    return Guideline([a, arc, Line(tuple(arc.end), (arc.end[0] + 30.0, arc.end[1]))])


def oracle(sw: Sweep) -> shapely.Geometry:
    """The union of the aircraft's (and the tug's) outline at poses ORACLE apart."""
    st = np.unique(np.concatenate([sw.dense_stations(ORACLE), [0.0, sw.guideline.length]]))
    ol = np.asarray(A320.outline, float)
    polys = list(shapely.polygons(sw.motion.body_points(st, ol[:, 0], ol[:, 1])))
    if sw.tug is not None:
        polys += list(shapely.make_valid(shapely.polygons(sw.tug_outlines(st))))
    return shapely.union_all(polys)


def distance_both_ways(a: shapely.Geometry, b: shapely.Geometry) -> tuple[float, float]:
    """How far a's boundary gets from b (outside it), and b's from a, densified."""
    def out(p, q):
        pts = shapely.points(shapely.get_coordinates(shapely.segmentize(p.boundary, 0.25)))
        return float(np.max(shapely.distance(pts, q)))
    return out(a, b), out(b, a)


@pytest.mark.parametrize("route", [straight, curve, s_bend])
def test_the_envelope_is_the_swept_area_within_its_tolerance(route):
    sw = Sweep(route(), A320)
    env, truth = sw.envelope(), oracle(sw)
    outside, missed = distance_both_ways(env, truth)
    # the envelope holds nothing the aircraft does not sweep (its tolerance and the
    # final simplification's 0.01 m); what it misses of the oracle is within that and
    # the oracle's scallops
    assert outside <= SWEEP_TOLERANCE + 0.01 + 1e-6
    assert missed <= SWEEP_TOLERANCE + 0.01 + 1e-6
    gap = env.symmetric_difference(truth).area
    assert gap <= (SWEEP_TOLERANCE + SCALLOP) * truth.length


def test_a_push_back_sweeps_the_tug_with_the_aircraft():
    sw = Sweep(pushback(), A320, tug=tow_for(A320).outline())
    env, truth = sw.envelope(), oracle(sw)
    outside, missed = distance_both_ways(env, truth)
    assert outside <= SWEEP_TOLERANCE + 0.01 + 1e-6
    assert missed <= SWEEP_TOLERANCE + SCALLOP + 0.01     # the tug's outlines' scallops
    assert env.symmetric_difference(truth).area <= (SWEEP_TOLERANCE + SCALLOP) * truth.length
    # the tug's own area (its outlines' union) is in it
    assert env.buffer(0.02).contains(sw.tug_area())


def test_a_tug_area_ends_where_its_stretch_does():
    """The tug pivots where its nose-wheel angle jumps (a line meeting an arc): a tug area
    drawn over a stretch holds the pivots on it and no other."""
    sw = Sweep(pushback(), A320, tug=tow_for(A320).outline())
    joint = float(sw.guideline.starts[1])           # the line meets the arc 25 m back
    before, after = sw.tug_area(start=0.0, end=joint - 5.0), sw.tug_area(start=joint + 5.0)
    pivot = shapely.union_all(shapely.polygons(sw.tug_outlines(np.array([joint]))))
    assert not before.is_empty and not after.is_empty
    # the pivot's outlines reach out beyond the stretches' own: in neither
    assert not before.buffer(0.01).contains(pivot) and not after.buffer(0.01).contains(pivot)
    assert sw.tug_area().buffer(0.01).contains(pivot)
    plain = shapely.union_all(shapely.polygons(sw.motion.tug_points(
        sw.dense_stations(0.5)[sw.dense_stations(0.5) <= joint - 5.0], sw.tug)))
    assert before.symmetric_difference(plain).area < 1e-6


def test_a_straight_needs_only_its_ends_and_a_curve_keeps_its_chords():
    sw = Sweep(curve(), A320)
    st = sw.dense_stations(0.5)
    ol = np.asarray(A320.outline, float)
    rings = sw.motion.body_points(st, ol[:, 0], ol[:, 1])
    kept = chord_poses(rings)
    assert kept[0] == 0 and kept[-1] == len(rings) - 1
    assert len(kept) < len(rings) / 3
    # every vertex between two kept poses stays within the tolerance of its chord
    for i, j in zip(kept[:-1], kept[1:]):
        a, b = rings[i], rings[j]
        for p in rings[i + 1:j]:
            d = b - a
            t = np.clip(np.einsum("ij,ij->i", p - a, d) / np.maximum(np.einsum("ij,ij->i", d, d), 1e-300), 0, 1)
            assert np.max(np.hypot(*(p - a - t[:, None] * d).T)) <= SWEEP_TOLERANCE + 1e-9


def _greedy_chord_poses(rings: np.ndarray, tolerance: float, window: int) -> list[int]:
    """chord_poses by its definition, span by span: from each kept pose the furthest
    within ``window`` poses whose span's bound (length times the sine of its turning,
    halved) stays within ``tolerance`` for every vertex."""
    n = len(rings)
    d = np.diff(rings, axis=0)
    seg, ang = np.hypot(d[..., 0], d[..., 1]), np.arctan2(d[..., 1], d[..., 0])
    keep, i = [0], 0
    while i < n - 1:
        j = i + 1
        while j + 1 < min(n, i + window):
            turn = np.abs((np.diff(ang[i:j + 1], axis=0) + math.pi) % (2.0 * math.pi) - math.pi)
            turn = np.where((seg[i + 1:j + 1] == 0.0) | (seg[i:j] == 0.0), 0.0, turn)
            length, turned = seg[i:j + 1].sum(axis=0), turn.sum(axis=0)
            if np.max(length * np.sin(np.minimum(turned, math.pi / 2)) / 2) > tolerance:
                break
            j += 1
        i = j
        keep.append(i)
    return keep


@pytest.mark.parametrize("seed", range(4))
def test_the_kept_poses_are_the_greedy_ones_span_by_span(seed):
    # chord_poses bounds the spans a few at a time; the greedy by its definition, each
    # span summed afresh, keeps the same poses (random outlines on random routes,
    # straights and tight curves; the sums agree to rounding, the tolerance is not met
    # exactly by any span of these poses)
    rng = np.random.default_rng(seed)
    g = Guideline([Line((0.0, 0.0), (30.0, 0.0)),
                   Arc(center=(30.0, 25.0), radius=25.0, start_angle=-math.pi / 2, sweep=rng.uniform(0.3, 2.0))])
    sw = Sweep(g, A320)
    st = np.sort(rng.uniform(0.0, g.length, 400))
    outline = rng.uniform(-20.0, 20.0, (7, 2))
    rings = sw.motion.body_points(st, outline[:, 0], outline[:, 1])
    for tol in (0.002, 0.01, 0.05):
        assert list(chord_poses(rings, tol)) == _greedy_chord_poses(rings, tol, 256)


def test_a_rotating_bar_sweeps_two_fans_not_its_hull():
    # a bar turning about its middle by 10 degrees in 1 degree steps: its two ends'
    # fans, not the rhombus of its two positions
    ang = np.radians(np.linspace(0.0, 10.0, 11))
    bar = np.array([[-10.0, -0.01], [10.0, -0.01], [10.0, 0.01], [-10.0, 0.01]])
    rot = np.stack([np.cos(ang), -np.sin(ang), np.sin(ang), np.cos(ang)], axis=1).reshape(-1, 2, 2)
    rings = np.einsum("nij,kj->nki", rot, bar)
    area = swept_area(rings, 0.05)
    fans = 2 * 0.5 * 10.0 ** 2 * math.radians(10.0) + 20.0 * 0.02
    assert area.area == pytest.approx(fans, rel=0.01)
    assert area.area < 0.6 * shapely.MultiPoint(rings[[0, -1]].reshape(-1, 2)).convex_hull.area
    assert len(edge_ribbons(rings[[0, 5, 10]])) >= 4
