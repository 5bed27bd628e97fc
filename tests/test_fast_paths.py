"""The fast paths give the reference numbers (on the samples for the fillet searches).

Shortcuts stand in for the plain computation, and each must give the same numbers
(they measure the same segments; the stated tolerance, 1e-9 m, only allows for the
order in which a minimum is taken):

- :class:`dxfturn.fillets.proof.FastMargin` measures, for each fill a search tries, only the
  tyre-edge samples whose distance to the base alone could still be the minimum; the
  reference is :meth:`dxfturn.fillets.proof.Tracks.min_margin` of the base united with the fill.
- :class:`dxfturn.geom.pavement.PavementIndex` measures a small window (up to
  ``DIRECT_EDGES`` edges) against its rings directly; the reference is the STRtree of
  single segments it uses for larger pavement.
- :meth:`dxfturn.geom.guideline.Guideline.point` and ``heading`` evaluate every straight and arc at
  once, and stations are grouped by segment in one pass: bit for bit each segment's
  own numbers.
- :func:`dxfturn.fillets.proof.window` clips a many-part pavement from the parts near the
  window only: the same clip as the whole pavement's.
- :func:`dxfturn.geom.extrema.grid_max` finds lambda_max and the largest steering angle in
  a few vectorised passes; the reference is golden-section search, one station per
  evaluation. Both stop at a 1e-4 m bracket, so their stations may differ by that
  (:data:`STATION_TOLERANCE`) and their values by what the function changes over it,
  far below a millimetre (:data:`VALUE_TOLERANCE`).
- :func:`dxfturn.rules.aircraft.outline_crossing` tests every pair of outline edges in one
  numpy expression; the reference is the plain double loop.
- A line's and an arc's ``start_heading`` and ``end_heading`` are worked out on floats;
  the reference is ``heading()`` at their ends, bit for bit, and a guideline's kinks
  (its jumps wrapped at once) are those of the jumps wrapped one by one.
- :func:`dxfturn.motion.kinematics.line_end` and ``arc_end`` work out one segment's end
  on numpy scalars: bit for bit :func:`~dxfturn.motion.kinematics.propagate_line`'s and
  ``propagate_arc``'s one-station arrays.
- :func:`dxfturn.checks.obstacles._boxes_near_track` screens a movement's obstacles
  by the box of its track grown by its parts' offsets and reaches; where it finds none,
  each part's own screen (:func:`dxfturn.checks.obstacles._near_boxes`) finds none.
"""
from pathlib import Path

import numpy as np
import pytest
import shapely

from conftest import random_chain
import dxfturn
from dxfturn.rules import aircraft
from dxfturn.geom import extrema
from dxfturn.fillets import fillet
from dxfturn.fillets import proof
from dxfturn.geom import pavement as pavement_module
from dxfturn.geom.guideline import TANGENT_TOL, Guideline
from dxfturn.geom.pavement import PavementIndex
from dxfturn.geom.segments import Arc, Line
from dxfturn.geom.vectors import wrap_angle

SAMPLES = Path(__file__).resolve().parents[1] / "samples"
#: Largest difference allowed between a fast path and its reference (metres).
TOLERANCE = 1e-9
#: Stations of two maximum searches that stop at a 1e-4 m bracket (metres).
STATION_TOLERANCE = 2e-4
#: Their values: lambda_max (m) and steering (degrees) change by less over 2e-4 m.
VALUE_TOLERANCE = 1e-6


@pytest.fixture(scope="module", params=[("turn90_metric", "B744"), ("turn90_feet", "B744")])
def searches(request):
    """(design, fill) of every fast check the exact and ICAO designs of a sample make."""
    name, aircraft = request.param
    seen = []
    original = fillet._Design.fast_margin

    def spy(self, fill):
        seen.append((self, fill))
        return original(self, fill)

    fillet._Design.fast_margin = spy
    try:
        dxfturn.run(SAMPLES / f"{name}.dxf", aircraft, fillets=("exact", "icao"), envelope=False,
                    snapshot_every=1000.0)
    finally:
        fillet._Design.fast_margin = original
    assert seen, f"{name}: no fast check was made"
    # every search's first, middle and last steps
    picks = sorted(set(np.linspace(0, len(seen) - 1, 24).round().astype(int)))
    return [seen[i] for i in picks]


def test_fast_margin_is_the_reference_minimum(searches):
    for design, fill in searches:
        fast = proof.FastMargin(design.tracks, design.base)(fill)
        reference = design.tracks.min_margin(design.pavement(fill))
        assert fast == pytest.approx(reference, abs=TOLERANCE)


def test_direct_distance_is_the_tree_distance(searches, monkeypatch):
    for design, fill in searches:
        pavement = design.pavement(fill)
        pts = design.tracks.points
        direct = PavementIndex(pavement)
        with monkeypatch.context() as m:
            m.setattr(pavement_module, "DIRECT_EDGES", 0)
            tree = PavementIndex(pavement)
        assert direct.tree is None and tree.tree is not None
        np.testing.assert_allclose(direct.signed_distance(pts), tree.signed_distance(pts), rtol=0, atol=TOLERANCE)
        np.testing.assert_allclose(direct.chord_distance(pts[:-1], pts[1:]), tree.chord_distance(pts[:-1], pts[1:]),
                                   rtol=0, atol=TOLERANCE)


def test_fast_margin_without_fill_and_far_fill():
    base = shapely.box(0, -10, 100, 10)

    class Tracks:
        points = np.array([[10.0, 0.0], [50.0, 9.0], [90.0, -8.0]])

    fast = proof.FastMargin(Tracks, base)
    assert fast(None) == pytest.approx(1.0)
    # a fill far away changes nothing; one over the nearest edge raises the minimum
    assert fast(shapely.box(500, 500, 510, 510)) == pytest.approx(1.0)
    assert fast(shapely.box(40, 5, 60, 30)) == pytest.approx(2.0)


def test_stations_in_any_order_give_each_segments_own_numbers():
    """Guideline and Motion evaluate all straights and all arcs at once, other segments each once:
    the numbers are those of the segment's own methods, bit for bit."""
    from dxfturn.geom.guideline import turn
    from dxfturn.geom.vectors import wrap_angle
    from dxfturn.motion.kinematics import Motion

    g = turn(35.0, 90.0, 200.0, 300.0)
    s = np.random.default_rng(3).permutation(np.linspace(0.0, g.length, 2001))
    idx, local = g.locate(s)
    motion = Motion(g, 15.3)
    point, heading, beta = g.point(s), g.heading(s), motion.beta(s)
    for i, seg in enumerate(g.segments):
        m = idx == i
        assert np.array_equal(point[m], seg.point(local[m]))
        assert np.array_equal(heading[m], seg.heading(local[m]))
        assert np.array_equal(beta[m], wrap_angle(motion._segment_beta(i, local[m])))


def test_window_of_a_many_part_pavement_is_the_plain_clip():
    rng = np.random.default_rng(5)
    boxes = [shapely.box(x, y, x + 20.0, y + 15.0) for x, y in rng.uniform(0.0, 2000.0, (400, 2))]
    pavement = shapely.union_all(boxes)
    assert shapely.get_num_geometries(pavement) >= proof.WINDOW_TREE_PARTS
    for centre in ([100.0, 100.0], [1000.0, 1200.0], [1990.0, 10.0]):
        pts = np.array([centre, np.add(centre, [80.0, 30.0])])
        lo, hi = pts.min(axis=0) - 60.0, pts.max(axis=0) + 60.0
        plain = pavement.intersection(shapely.box(*lo, *hi))
        fast = proof.window(pavement, pts)
        assert fast.equals(plain) or (fast.is_empty and plain.is_empty)
        assert fast.area == pytest.approx(plain.area, abs=1e-9)


@pytest.mark.parametrize("name, aircraft_code", [("turn90_metric", "B744"), ("santorini", "A320"),
                                                 ("network", "A388")])
def test_grid_search_finds_the_golden_section_maxima(name, aircraft_code, monkeypatch):
    def curves():
        res = dxfturn.run(SAMPLES / f"{name}.dxf", aircraft_code, fillets=(), envelope=False,
                          snapshot_every=1000.0)
        return [c for r in res.routes for d in r.directions for c in d.sweep.curves]

    fast = curves()
    monkeypatch.setattr(extrema, "grid_max", extrema.golden_max)
    reference = curves()
    assert len(fast) == len(reference) > 0
    for a, b in zip(fast, reference):
        assert a.lambda_max == pytest.approx(b.lambda_max, abs=VALUE_TOLERANCE)
        assert a.lambda_max_station == pytest.approx(b.lambda_max_station, abs=STATION_TOLERANCE)
        assert a.max_nose_steering_deg == pytest.approx(b.max_nose_steering_deg, abs=VALUE_TOLERANCE)


@pytest.mark.parametrize("name, aircraft_code", [("santorini", "A320"), ("network", "A388")])
def test_shared_poses_and_lazy_bounds_change_no_check(name, aircraft_code, monkeypatch):
    """The checks' shortcuts give every check's numbers as the plain computation does,
    route by route: the poses remembered by station (``_Kinematic``), fine bounds not
    worked out where they cannot keep an interval whole (``need``), and chords measured
    through the pavement's cells. The plain one computes each pose afresh, every fine
    bound, and every chord by the tree."""
    from dxfturn.checks import engine, gear, obstacles
    from dxfturn.geom.vectors import unit

    def checks_of():
        res = dxfturn.run(SAMPLES / f"{name}.dxf", aircraft_code, fillets=(), envelope=False,
                          snapshot_every=1000.0)
        return [(d.checks.min_gear_edge_margin, d.checks.min_obstacle_clearance, d.checks.max_steering,
                 d.checks.violations) for r in res.routes for d in r.directions]

    fast = checks_of()

    def fresh_frames(self, s):
        u, psi = self.motion.pose(np.asarray(s, float))
        return u, unit(psi), np.stack([-np.sin(psi), np.cos(psi)], axis=-1)

    def eager(fine):
        return lambda self, ch, sa, sb, fa, fb, need: fine(self, ch, sa, sb, fa, fb, np.full(len(ch), -np.inf))

    monkeypatch.setattr(engine._Kinematic, "frames", fresh_frames)
    monkeypatch.setattr(engine._Kinematic, "beta", lambda self, s: self.motion.beta(s))
    monkeypatch.setattr(engine._Kinematic, "heading", lambda self, s: self.motion.heading(s))
    monkeypatch.setattr(gear._GearProblem, "fine_bound", eager(gear._GearProblem.fine_bound))
    monkeypatch.setattr(obstacles._ObstacleProblem, "fine_bound", eager(obstacles._ObstacleProblem.fine_bound))
    chord = PavementIndex.chord_distance
    monkeypatch.setattr(PavementIndex, "chord_distance", lambda self, a, b, near=None: chord(self, a, b))
    plain = checks_of()
    assert len(fast) == len(plain) > 0
    assert fast == plain


def test_grid_max_on_known_functions():
    for peak in (0.0, 0.123456, 0.5, 0.999, 1.0):
        x, v = extrema.grid_max(lambda s: -(s - peak) ** 2, 0.0, 1.0, tol=1e-4)
        assert x == pytest.approx(peak, abs=1e-4) and v <= 0.0
    x, v = extrema.grid_max(lambda s: np.full(len(s), 3.0), 2.0, 2.0)
    assert (x, v) == (2.0, 3.0)


def _crossing_loop(p):
    """The reference: every pair of non-neighbouring edges, one at a time."""
    n = len(p)
    eps = 1e-12 * max(float(np.max(np.abs(p))) if n else 1.0, 1.0) ** 2

    def orient(a, b, c):
        v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        return 0 if abs(v) <= eps else (1 if v > 0 else -1)

    def on(a, b, c):
        return (min(a[0], b[0]) - 1e-12 <= c[0] <= max(a[0], b[0]) + 1e-12
                and min(a[1], b[1]) - 1e-12 <= c[1] <= max(a[1], b[1]) + 1e-12)

    for i in range(n):
        a, b = p[i], p[(i + 1) % n]
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue
            c, d = p[j], p[(j + 1) % n]
            o = orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)
            if o[0] != o[1] and o[2] != o[3] and 0 not in o:
                return i, j
            if ((o[0] == 0 and on(a, b, c)) or (o[1] == 0 and on(a, b, d))
                    or (o[2] == 0 and on(c, d, a)) or (o[3] == 0 and on(c, d, b))):
                return i, j
    return None


def test_outline_crossing_is_the_loop():
    rng = np.random.default_rng(7)
    for k in range(3000):
        n = int(rng.integers(3, 12))
        # integer grids make touching and collinear edges common
        p = rng.integers(-3, 4, (n, 2)).astype(float) if k % 2 else rng.normal(size=(n, 2))
        assert aircraft.outline_crossing(p) == _crossing_loop(p)
    for ac in aircraft.library():
        assert aircraft.outline_crossing(np.asarray(ac.outline)) is None


def _serpentine(bends):
    """Left and right quarter circles of R 30 m joined by 10 m straights."""
    from dxfturn.geom.segments import Arc, Line

    out, x, y = [], 0.0, 0.0
    for k in range(bends):
        out.append(Arc((x, y + 30.0), 30.0, -np.pi / 2, np.pi / 2))          # east to north
        out.append(Line((x + 30.0, y + 30.0), (x + 30.0, y + 40.0)))
        out.append(Arc((x + 60.0, y + 40.0), 30.0, np.pi, -np.pi / 2))       # north to east
        out.append(Line((x + 60.0, y + 70.0), (x + 70.0, y + 70.0)))
        x, y = x + 70.0, y + 70.0
    return out


@pytest.mark.parametrize("shape", ["chords 6", "chords 200", "arcs 4", "arcs 30"])
def test_windowed_distance_is_one_call_per_window(shape):
    """``signed_distance`` with a window per point (brute force up to NEAREST_BRUTE
    pieces, the tree beyond) against each window's pieces measured one at a time (numpy
    may round the last bit of a one-point array differently, hence TOLERANCE)."""
    from dxfturn.geom.guideline import Guideline
    from dxfturn.geom.segments import Line

    kind, count = shape.split()
    if kind == "chords":
        t = np.linspace(0.0, np.pi, int(count) + 1)
        xy = np.stack([60.0 * np.cos(t), 60.0 * np.sin(t)], axis=1)      # a U-turn drawn as chords
        g = Guideline([Line(tuple(a), tuple(b)) for a, b in zip(xy[:-1], xy[1:])])
    else:
        g = Guideline(_serpentine(int(count)))
    rng = np.random.default_rng(3)
    lo, hi = np.array(g.point(np.linspace(0.0, g.length, 50))).min(axis=0) - 20.0, \
        np.array(g.point(np.linspace(0.0, g.length, 50))).max(axis=0) + 20.0
    pts = rng.uniform(lo, hi, (300, 2))
    n = len(g.segments)
    first = rng.integers(0, n, 300)
    last = np.minimum(n - 1, first + rng.integers(0, n, 300))
    for extend in (False, True):
        fast = g.signed_distance(pts, first, last, extend=extend)
        assert np.allclose(fast, [_nearest_in_window(g, p, a, b, extend) for p, a, b in zip(pts, first, last)],
                           rtol=0.0, atol=TOLERANCE)
        # a single window for all points is the same as that window given per point
        one = g.signed_distance(pts, 2, n - 1, extend=extend)
        assert np.array_equal(one, g.signed_distance(pts, np.full(300, 2), np.full(300, n - 1), extend=extend))


def _nearest_in_window(g, p, first, last, extend):
    """The reference: every piece of the window measured on its own, the nearest's side."""
    pieces = g._pieces(int(first), int(last), extend)
    dist = [sg.distance(p[None, :])[0] for sg in pieces]
    k = int(np.argmin(dist))
    return pieces[k].side(p[None, :])[0] * dist[k]


def _flat_arcs(count):
    """Straights joined by short arcs of a large radius (a slight bend): an arc's ends lie
    just inside any polygon of it drawn with its chords outside."""
    from dxfturn.geom.segments import Arc, Line

    out, p, h = [], np.zeros(2), 0.0
    for k in range(count):
        q = p + 7.0 * np.array([np.cos(h), np.sin(h)])
        out.append(Line(tuple(p), tuple(q)))
        sweep = (0.004 if k % 2 else -0.003) * (1 + k % 3)
        r = 900.0
        sign = 1.0 if sweep > 0 else -1.0
        centre = q + sign * r * np.array([-np.sin(h), np.cos(h)])
        a0 = h - sign * np.pi / 2
        arc = Arc(tuple(centre), r, a0, sweep)
        out.append(arc)
        p, h = np.asarray(arc.end, float), h + sweep
    return out


@pytest.mark.parametrize("shape", ["chords 200", "arcs 30", "flat 60"])
def test_narrow_windows_pair_by_pair_are_the_tree(shape, monkeypatch):
    """Narrow windows (a sweep's: a few datum lengths of a long guideline) are measured
    pair by pair (``WINDOW_PAIRS``); the tree of the pieces' boxes must give the same
    pieces and distances bit for bit, and both the reference's within TOLERANCE."""
    from dxfturn.geom import nearest
    from dxfturn.geom.guideline import Guideline
    from dxfturn.geom.segments import Line

    kind, count = shape.split()
    if kind == "chords":
        t = np.linspace(0.0, np.pi, int(count) + 1)
        xy = np.stack([60.0 * np.cos(t), 60.0 * np.sin(t)], axis=1)
        segs = [Line(tuple(a), tuple(b)) for a, b in zip(xy[:-1], xy[1:])]
    else:
        segs = _serpentine(int(count)) if kind == "arcs" else _flat_arcs(int(count))
    rng = np.random.default_rng(5)
    probe = Guideline(segs)
    # near the line, as U is, and for the slight bends within a few centimetres of a piece's
    # end, where a box not holding the whole arc lost it
    ends = probe.starts[1:-1] if kind == "flat" else rng.uniform(0.0, probe.length, 400)
    s = np.clip(rng.choice(ends, 400) + rng.normal(0.0, 0.05 if kind == "flat" else 0.0, 400), 0.0, probe.length)
    pts = np.asarray(probe.point(s)) + rng.normal(0.0, 0.5, (400, 2))
    first, _ = probe.locate(np.maximum(s - 30.0, 0.0))
    last, _ = probe.locate(s)
    wide = nearest.WINDOW_PAIRS
    for extend in (False, True):
        got = {}
        for pairs in (wide, 0):
            monkeypatch.setattr(nearest, "WINDOW_PAIRS", pairs)
            g = Guideline(segs)
            got[pairs] = g._nearest_piece(pts, first, last, extend)[1:]
        (j1, d1), (j0, d0) = got.values()
        assert np.array_equal(j1, j0) and np.array_equal(d1, d0)
        ref = [_nearest_in_window(g, p, a, b, extend) for p, a, b in zip(pts, first, last)]
        assert np.allclose(g.signed_distance(pts, first, last, extend=extend), ref, rtol=0.0, atol=TOLERANCE)


def test_arc_box_is_exact():
    """The box the tree keeps of an arc holds every point of it and no more (dense
    sampling within 1e-6 of the radius)."""
    from dxfturn.geom.nearest import _arc_extremes
    from dxfturn.geom.segments import Arc

    rng = np.random.default_rng(2)
    for _ in range(300):
        arc = Arc(tuple(rng.normal(0.0, 10.0, 2)), rng.uniform(0.1, 500.0), rng.uniform(-7.0, 7.0),
                  rng.uniform(-6.2, 6.2))
        box = _arc_extremes(arc)
        t = arc.start_angle + np.linspace(0.0, arc.sweep, 20001)
        xy = np.asarray(arc.center) + arc.radius * np.stack([np.cos(t), np.sin(t)], axis=1)
        tol = arc.radius * 1e-6
        assert np.all(xy.min(axis=0) >= box.min(axis=0) - tol) and np.all(xy.max(axis=0) <= box.max(axis=0) + tol)
        assert np.allclose(xy.min(axis=0), box.min(axis=0), atol=tol)
        assert np.allclose(xy.max(axis=0), box.max(axis=0), atol=tol)


@pytest.mark.parametrize("order", ["along", "shuffled"])
def test_cell_point_distance_is_the_tree_distance(order):
    """The cells' distance (:mod:`dxfturn.geom.edgecells`: a tree search per cell,
    numpy for the points in it) gives the tree's nearest-segment distance bit for bit:
    on a pavement of more than DIRECT_EDGES edges, with holes and a repeated vertex (a
    segment of length 0), for points along tracks and the same points in random order;
    and the sides kept by the cells no edge crosses are the point-in-polygon test's."""
    rng = np.random.default_rng(8)
    t = np.linspace(0.0, 2.0 * np.pi, 1500, endpoint=False)
    wobble = 300.0 + 4.0 * np.sin(7.0 * t) + rng.normal(0.0, 0.3, len(t))
    outer = np.stack([wobble * np.cos(t), wobble * np.sin(t)], axis=1)
    outer = np.insert(outer, 10, outer[10], axis=0)                 # a repeated vertex
    holes = [np.stack([x + 20.0 * np.cos(t[::5]), y + 20.0 * np.sin(t[::5])], axis=1)
             for x, y in ((-100.0, 0.0), (120.0, 60.0), (0.0, -150.0))]
    index = PavementIndex(shapely.Polygon(outer, holes))
    assert index.tree is not None
    s = np.linspace(0.0, 2.0 * np.pi, 4000)
    pts = np.concatenate([np.stack([r * np.cos(s), r * np.sin(s)], axis=1) for r in (290.0, 296.0, 303.0, 150.0)])
    pts += rng.normal(0.0, 0.2, pts.shape)
    if order == "shuffled":
        pts = pts[rng.permutation(len(pts))]
    fast, side = index.cells().distance(pts)
    assert np.array_equal(fast, index.edge_distance(shapely.points(pts)))
    assert np.array_equal(np.abs(index.signed_distance(pts)), fast)
    inside = shapely.intersects_xy(index.geometry, pts[:, 0], pts[:, 1])
    assert np.array_equal(side[side != 0] > 0, inside[side != 0])
    assert np.count_nonzero(side) > len(pts) // 2          # most cells are clear of the edges
    again, _ = index.cells().distance(pts[::-1])            # the cells kept, the same numbers
    assert np.array_equal(again, fast[::-1])


def test_remembered_ends_are_the_pieces_own_and_change_no_digest():
    """A piece's ends, remembered once read, are the numbers ``point`` gives at 0 and at
    its length, each read a copy (changing one changes no piece); reading them changes
    no digest (a spline's, hashed through its attributes, nor its guideline's), so the
    store's keys do not depend on what was read before."""
    from dxfturn.digest import digest
    from dxfturn.geom.segments import Curve

    t = np.linspace(0.0, 1.5, 200)
    curve = Curve.from_derivatives(np.c_[50 * np.cos(t), 30 * np.sin(t)], np.c_[-50 * np.sin(t), 30 * np.cos(t)],
                                   np.c_[-50 * np.cos(t), -30 * np.sin(t)])
    pieces = [Line((1.0, 2.0), (4.0, 6.0)), Arc((0.0, 0.0), 30.0, 0.3, 1.1), curve]
    before = [digest(p) for p in pieces] + [digest(Guideline([curve]))]
    for p in pieces:
        assert np.array_equal(p.start, p.point(np.array([0.0]))[0])
        assert np.array_equal(p.end, p.point(np.array([p.length]))[0])
        p.start[0] += 1.0                                   # a copy: the piece keeps its own
        assert np.array_equal(p.start, p.point(np.array([0.0]))[0])
    assert [digest(p) for p in pieces] + [digest(Guideline([curve]))] == before


def test_cell_distance_is_the_least_segment_distance_at_a_tie():
    """At a tie the cells give the least of GEOS's distances to the single segments (a
    brute-force reference), where the tree's box-pruned search gives a neighbour's value
    an ulp larger: a point whose foot is within 1e-15 of a vertex of axis-parallel steps
    (the case a review constructed; see :mod:`dxfturn.geom.edgecells`)."""
    xs = np.arange(41) * 4.0
    stair = [pt for k in range(40) for pt in ((xs[k], xs[k] * 0.5 // 4.0 * 4.0), (xs[k + 1], xs[k] * 0.5 // 4.0 * 4.0))]
    ring = shapely.segmentize(shapely.Polygon([(0.0, -200.0), (160.0, -200.0)] + stair[::-1]), 0.05)
    index = PavementIndex(shapely.Polygon(ring.exterior.coords, [[(40, -100), (80, -100), (80, -60), (40, -60)]]))
    assert index.tree is not None
    p = np.array([[55.99999999999999, -195.99999999999997]] * 300)
    least = shapely.distance(index.segments, shapely.Point(p[0])).min()
    assert np.all(np.abs(index.signed_distance(p)) == least)
    assert index.edge_distance(shapely.points(p[:1]))[0] >= least


def test_one_angle_wraps_as_arrays_do():
    """``wrap_angle`` of one float gives the array path's number bit for bit (sign of zero
    included), on a million random angles, tiny and huge ones, and multiples of pi and
    their neighbours."""
    from dxfturn.geom.vectors import TAU

    rng = np.random.default_rng(14)
    k = np.arange(-60.0, 61.0) * np.pi / 2.0
    angles = np.concatenate([rng.uniform(-10.0, 10.0, 1_000_000), rng.normal(0.0, 1e-9, 10_000),
                             rng.uniform(-1e6, 1e6, 10_000), k, np.nextafter(k, np.inf), np.nextafter(k, -np.inf),
                             [0.0, -0.0, TAU, -TAU, 1e300, -1e300, 5e-324, -5e-324]])
    arrays = wrap_angle(angles)
    one = np.array([wrap_angle(a) for a in angles.tolist()])
    assert np.array_equal(one, arrays) and np.array_equal(np.signbit(one), np.signbit(arrays))
    assert type(wrap_angle(1.0)) is type(wrap_angle(np.asarray(1.0)))


def test_segment_to_segment_is_geos_own():
    """``chord_segment_distance`` gives shapely's (GEOS's) segment-to-segment distance
    bit for bit, either way round: 200,000 random pairs far from the origin, a quarter
    of them touching (an end of one on the other, or a shared end), crossing or of
    length 0."""
    from dxfturn.geom.edgecells import chord_segment_distance

    rng = np.random.default_rng(12)
    n = 200_000
    a = rng.uniform(-50.0, 50.0, (n, 2)) + 3.0e4
    b = a + rng.normal(0.0, 1.0, (n, 2))
    c = rng.uniform(-50.0, 50.0, (n, 2)) + 3.0e4
    d = c + rng.normal(0.0, 5.0, (n, 2))
    q = n // 4
    c[:q] = a[:q] + rng.uniform(0.0, 1.0, (q, 1)) * (b[:q] - a[:q])      # on the chord
    d[q // 2:q] = b[q // 2:q]                                             # a shared end
    c[q:q + 100], b[q + 100:q + 200] = d[q:q + 100], a[q + 100:q + 200]   # length 0
    ref = shapely.distance(shapely.linestrings(np.stack([a, b], 1)), shapely.linestrings(np.stack([c, d], 1)))
    assert np.array_equal(chord_segment_distance(a, b, c, d), ref)
    assert np.array_equal(chord_segment_distance(c, d, a, b), ref)
    assert np.count_nonzero(ref == 0.0) > q // 2


def test_cell_chord_distance_is_the_tree_distance():
    """Chords measured through the cells (given the distance of one end) have the
    tree's nearest-segment distance bit for bit, on the pavement of the point test:
    chords along tracks 0.2-3 m long, some crossing the edge (distance 0); the chords
    the cells cannot tell are left to the tree, and most are told."""
    rng = np.random.default_rng(13)
    t = np.linspace(0.0, 2.0 * np.pi, 1500, endpoint=False)
    r = 300.0 + 4.0 * np.sin(7.0 * t) + rng.normal(0.0, 0.3, len(t))
    hole = np.stack([-100.0 + 20.0 * np.cos(t[::5]), 20.0 * np.sin(t[::5])], axis=1)
    index = PavementIndex(shapely.Polygon(np.stack([r * np.cos(t), r * np.sin(t)], axis=1), [hole]))
    s = np.sort(rng.uniform(0.0, 2.0 * np.pi, 6000))
    q = np.repeat([290.0, 298.0, 303.0, 80.0, 118.0], len(s) // 5)
    a = np.stack([q * np.cos(s), q * np.sin(s)], axis=1)
    b = a + rng.uniform(0.2, 3.0, (len(a), 1)) * np.stack([np.cos(3.0 * s), np.sin(3.0 * s)], axis=1)
    near = np.abs(index.signed_distance(a))
    tree = index.edge_distance(shapely.linestrings(np.stack([a, b], axis=1)))
    assert np.array_equal(index.chord_distance(a, b, near), tree)
    told = np.isfinite(index.cells().chord_distance(a, b, near))
    assert told.mean() > 0.5 and np.count_nonzero(tree[told] == 0.0) > 0


def test_arcs_of_both_kinds_at_once_are_each_arcs_own():
    """``propagate_arc`` over many arcs at once (radius and sign per station, as
    ``Motion.beta`` calls it) gives each arc's own numbers bit for bit, on both sides
    of R = d (the hyperbolic and the trigonometric closed form) and at R = d."""
    from dxfturn.motion.kinematics import propagate_arc

    rng = np.random.default_rng(4)
    d = 15.3
    radius = np.repeat(np.r_[rng.uniform(2.0, 90.0, 60), d, d * (1 + 1e-12), d * (1 - 1e-12)], 20)
    s = rng.uniform(0.0, 150.0, len(radius))
    s[::20] = 0.0
    sign = rng.choice([-1.0, 1.0], len(radius))
    beta0 = rng.uniform(-1.5, 1.5, len(radius))
    together = propagate_arc(beta0, s, radius, sign, d)
    alone = [propagate_arc(beta0[k], s[k:k + 1], float(radius[k]), float(sign[k]), d)[0] for k in range(len(s))]
    assert np.array_equal(together, alone)


def test_cell_point_distance_of_a_direct_window():
    """A window of at most DIRECT_EDGES edges measured for many points builds its
    segments' tree and its cells on first use, as a large pavement does: the same
    numbers, bit for bit, as GEOS's distance to all its rings."""
    rng = np.random.default_rng(9)
    t = np.linspace(0.0, 2.0 * np.pi, 900, endpoint=False)
    r = 80.0 + 3.0 * np.sin(5.0 * t) + rng.normal(0.0, 0.2, len(t))
    index = PavementIndex(shapely.Polygon(np.stack([r * np.cos(t), r * np.sin(t)], axis=1)))
    assert index.tree is None and index.n_edges >= pavement_module.BOUND_EDGES
    s = np.linspace(0.0, 2.0 * np.pi, 3000)
    pts = np.concatenate([np.stack([q * np.cos(s), q * np.sin(s)], axis=1) for q in (70.0, 78.0, 84.0)])
    signed = index.signed_distance(pts)
    assert index._bound_tree is not None and index._edge_cells is not None
    assert np.array_equal(np.abs(signed), shapely.distance(index.edges, shapely.points(pts)))


def _random_pieces(rng: np.random.Generator) -> list:
    """120 pieces, lines and arcs in turn, of random places, sizes, radii and turns."""
    pieces = []
    for k in range(120):
        if k % 2:
            pieces.append(Arc(tuple(rng.normal(0.0, 50.0, 2)), rng.uniform(1.0, 300.0), rng.uniform(-7.0, 7.0),
                              rng.uniform(-6.0, 6.0)))
        else:
            a = rng.normal(0.0, 50.0, 2)
            pieces.append(Line(tuple(a), tuple(a + rng.normal(0.0, 20.0, 2))))
    return pieces


def test_pairwise_distances_at_once_are_each_pieces_own():
    """The distance of each point to its piece, taken for all straights and all arcs of
    the pairs at once (``_PieceIndex._exact``), is each piece's own ``distance`` bit for
    bit: inside an arc's span, beyond it on either end, near its centre, and on lines."""
    from dxfturn.geom.nearest import _PieceIndex

    rng = np.random.default_rng(16)
    pieces = _random_pieces(rng)
    pts = np.concatenate([rng.normal(0.0, 80.0, (20000, 2)),
                          [sg.center for sg in pieces[1::2]] + rng.normal(0.0, 1e-9, (60, 2))])
    i = np.arange(len(pts))
    j = rng.integers(0, len(pieces), len(pts))
    got = _PieceIndex(pieces)._exact(i, j, pts)
    assert np.array_equal(got, [pieces[k].distance(p[None, :])[0] for k, p in zip(j, pts)])


def test_sides_at_once_are_each_pieces_own():
    """The side of each point's nearest piece, taken for all straights and all arcs at
    once, is each piece's own ``side`` bit for bit (inside an arc's span, beyond it on
    either end, and on lines)."""
    from dxfturn.geom.nearest import _Arcs, _Lines, _signed

    rng = np.random.default_rng(6)
    pieces = _random_pieces(rng)
    pts = rng.normal(0.0, 80.0, (20000, 2))
    j = rng.integers(0, len(pieces), len(pts))
    dist = rng.uniform(0.1, 5.0, len(pts))
    one_by_one = _signed(pts, pieces, j, dist)
    assert np.array_equal(_signed(pts, pieces, j, dist, _Lines(pieces), _Arcs(pieces)), one_by_one)
    assert np.array_equal(np.sign(one_by_one), [pieces[k].side(p[None, :])[0] for k, p in zip(j, pts)])


def test_end_headings_on_floats_are_headings_own():
    rng = np.random.default_rng(11)
    for _ in range(20000):
        arc = Arc((rng.uniform(-3e3, 3e3), rng.uniform(-3e3, 3e3)), rng.uniform(0.1, 5e3),
                  rng.uniform(-10.0, 10.0), rng.choice([-1.0, 1.0]) * rng.uniform(1e-6, 6.2))
        line = Line(tuple(rng.uniform(-3e3, 3e3, 2)), tuple(rng.uniform(-3e3, 3e3, 2)))
        for sg in (arc, line):
            assert sg.start_heading == float(sg.heading(np.array([0.0]))[0])
            assert sg.end_heading == float(sg.heading(np.array([sg.length]))[0])
    pts = np.cumsum(rng.normal(0.0, 5.0, (400, 2)), axis=0)
    segs = [Line(tuple(p), tuple(q)) for p, q in zip(pts[:-1], pts[1:])]
    g = Guideline(segs)
    one_by_one = [(i, float(wrap_angle(segs[i].start_heading - segs[i - 1].end_heading)))
                  for i in range(1, len(segs))]
    assert [(k.index, k.angle) for k in g.kinks] == [(i, a) for i, a in one_by_one if abs(a) > TANGENT_TOL]


@pytest.mark.parametrize("pieces", [12, 200])
def test_projection_is_the_first_nearest_segments_own(pieces):
    """``Guideline.project`` (and ``project_many``) measures through the pieces' arrays
    (and, beyond 48 pieces, their tree of boxes): the station and distance are those of
    the first segment at the least distance, each segment measured on its own, bit for bit,
    for points near and far, vertices included."""
    rng = np.random.default_rng(pieces)
    segs, at = [], np.zeros(2)
    for k in range(pieces):
        if k % 3 == 2:
            arc = Arc(tuple(at + rng.normal(0.0, 30.0, 2)), rng.uniform(5.0, 80.0), rng.uniform(-3.0, 3.0),
                      rng.uniform(-2.0, 2.0))
            segs.append(arc)
            at = arc.end
        else:
            nxt = at + rng.normal(0.0, 25.0, 2)
            segs.append(Line(tuple(at), tuple(nxt)))
            at = nxt
    g = Guideline(segs)
    pts = np.vstack([g.point(rng.uniform(0.0, g.length, 300)) + rng.normal(0.0, 20.0, (300, 2)),
                     rng.normal(0.0, 400.0, (50, 2)), g.point(g.starts)])

    def one_by_one(p):
        dist = np.array([sg.distance(p[None, :])[0] for sg in g.segments])
        i = int(np.argmin(dist))
        return float(g.starts[i] + g.segments[i].project(p[None, :])[0]), float(dist[i])

    expected = [one_by_one(p) for p in pts]
    assert [g.project(p) for p in pts] == expected
    stations, dist = g.project_many(pts)
    assert list(zip(stations.tolist(), dist.tolist())) == expected


def test_the_digest_of_each_kind_is_the_one_pinned():
    """The canonical form is a contract: the incremental store's keys and the aircraft
    whose analyses are one are read by it. Its fast paths (exact leaf types, dataclass
    fields remembered per type, floats in a tuple fed inline, a one-entry dict unsorted, a
    text key's ordering digest remembered) give the bytes they gave
    before; these digests were made by the form before them (02144a9)."""
    import enum
    from dataclasses import dataclass, field

    from dxfturn.digest import digest

    class Colour(enum.IntEnum):
        RED = 1

    @dataclass(frozen=True)
    class Leaf:
        x: float
        pair: tuple = (1.5, -0.0)

    @dataclass
    class Node:
        name: str
        leaves: list = field(default_factory=list)
        table: dict = field(default_factory=dict)

    class Plain:
        def __init__(self):
            self.b, self.a = np.float64(2.5), Path("a/b")

    leaf = Leaf(0.1)
    value = [None, True, 3, Colour.RED, "s", b"b", 1e300, -0.0, np.float64(1.25), np.int32(7), np.arange(3.0),
             (leaf, leaf), {"k": 1, 2: "v"}, {3, "t"}, frozenset({1.0}), shapely.Point(1, 2), Path("x"),
             Node("n", [leaf, Leaf(2.0)], {"a": leaf}), Plain()]
    assert digest(value) == "e3f82483e4cafa0f1969bfe223d132707785dcf88173173d5d491fde9885f520"
    assert digest(value, memo={}) == "1500c9062951ad92ce538c00004e262f7568634c33136e62185f16537947829b"
    assert digest(Node("m"), skip=("leaves",)) == "27257e8f431ef7f2e02b5f04251bef03086d88965cd3ef847f8c5a4c171c1fc7"


def test_a_plain_polylines_centre_is_ezdxfs(shared):
    """The origin's and the focus's centre of an LWPOLYLINE without bulges or widths is
    worked out from its vertices: ezdxf's fast bounding box's centre, bit for bit, on
    every such polyline of the shared drawings and the samples."""
    import ezdxf
    from ezdxf import bbox, recover

    from dxfturn.io.read.document import _centre, _vertex_centre

    files = sorted(shared.glob("data/*/*.dxf")) + sorted(SAMPLES.glob("*.dxf"))
    n = 0
    for path in files:
        try:
            doc, _ = recover.readfile(path)
        except (ezdxf.DXFError, OSError):
            continue        # a damaged file ezdxf cannot recover: its polylines are not read
        for e in doc.modelspace().query("LWPOLYLINE"):
            c = _vertex_centre(e)
            if c is None:
                continue
            box = bbox.extents([e], fast=True)
            assert c.tolist() == [(box.extmin.x + box.extmax.x) / 2, (box.extmin.y + box.extmax.y) / 2], path
            assert _centre(e).tolist() == c.tolist()
            n += 1
    assert n > 300, n


def test_a_track_clear_of_every_box_leaves_every_parts_screen_empty():
    """Random tracks (curving, at up to 3 km from the origin), parts (offsets up to 40 m,
    reaches up to 60 m) and obstacle boxes placed around the track's reach, many of
    them just beyond it: where the track's screen finds no box, no part's does; and it
    lets some boxes through that no part's screen keeps (it is only a screen)."""
    from dxfturn.checks.obstacles import _boxes_near_track, _near_boxes

    class _P:
        def __init__(self, c):
            self.centre = c

    rng = np.random.default_rng(11)
    cleared = kept_only_by_track = 0
    for _ in range(400):
        origin = rng.uniform(-3000.0, 3000.0, 2)
        s = np.linspace(0.0, rng.uniform(5.0, 300.0), int(rng.integers(2, 60)))
        psi = rng.uniform(-np.pi, np.pi) + rng.uniform(-0.05, 0.05) * s
        u = origin + np.cumsum(np.stack([np.cos(psi), np.sin(psi)], axis=1), axis=0)
        e = np.stack([np.cos(psi), np.sin(psi)], axis=1)
        n = np.stack([-np.sin(psi), np.cos(psi)], axis=1)
        parts = [_P(rng.uniform(-40.0, 40.0, 2)) for _ in range(int(rng.integers(1, 8)))]
        reaches = list(rng.uniform(0.5, 60.0, len(parts)))
        lo, hi = u.min(axis=0), u.max(axis=0)
        grow = max(abs(p.centre[0]) + abs(p.centre[1]) + r for p, r in zip(parts, reaches))
        corner = rng.uniform(lo - grow - 80.0, hi + grow + 60.0, (int(rng.integers(1, 6)), 2))
        boxes = np.hstack([corner, corner + rng.uniform(0.1, 15.0, corner.shape)])
        near = _boxes_near_track(u, parts, reaches, boxes)
        any_part = any(len(_near_boxes(u + p.centre[0] * e + p.centre[1] * n, r, boxes))
                       for p, r in zip(parts, reaches))
        assert near or not any_part
        cleared += not near
        kept_only_by_track += near and not any_part
    assert cleared > 60 and kept_only_by_track > 30, (cleared, kept_only_by_track)


def test_cell_rows_from_the_table_are_the_rows_by_key(monkeypatch):
    """The cells' rows looked up in the dense table (while it stays within TABLE_CELLS)
    are the rows by key: the same cells, made once each, in the same order, whether the
    points come near the table's first window, far from it (the table grows), or so far
    that it would be too large (the rows by key, the table kept for the points it covers),
    and then far from the table again (it grows, and the cells made by key beyond it stay
    found by key: the 198 km airport's run once failed there)."""
    from dxfturn.geom import edgecells

    rng = np.random.default_rng(21)
    t = np.linspace(0.0, 2.0 * np.pi, 800, endpoint=False)
    ring = np.stack([400.0 * np.cos(t), 250.0 * np.sin(t)], axis=1) + rng.normal(0.0, 0.3, (len(t), 2))
    batches = [rng.uniform(-420.0, 420.0, (n, 2)) for n in (5, 300, 2000)]
    batches += [rng.uniform(-60.0, 60.0, (50, 2)) + [3000.0, -2000.0]]        # far: the table grows
    batches += [rng.uniform(-1.0, 1.0, (20, 2)) + [2.0e5, 0.0], batches[1]]  # too far: by key
    batches += [rng.uniform(-60.0, 60.0, (30, 2)) + [-3000.0, 2500.0], batches[-2]]   # grows again
    out = {}
    for cap in (edgecells.TABLE_CELLS, 0):
        monkeypatch.setattr(edgecells, "TABLE_CELLS", cap)
        cells = PavementIndex(shapely.Polygon(ring)).cells()
        out[cap] = [cells.distance(p) for p in batches] + [(cells.n_rows, dict(cells.rows))]
        assert (cells.table is not None) == (cap > 0)
    for a, b in zip(out[edgecells.TABLE_CELLS], out[0]):
        if isinstance(a[1], dict):
            assert a == b
        else:
            assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_a_segments_end_on_scalars_is_the_arrays_own():
    """Lines and arcs of every kind (radius below, at and above the datum length: the
    three closed forms), lengths from 0 to 300 m (below 1e-5 m the series branch), any
    starting angle, both turns: the scalar end is the array's, bit for bit."""
    from dxfturn.motion.kinematics import arc_end, line_end, propagate_arc, propagate_line

    rng = np.random.default_rng(5)
    for _ in range(20000):
        b0, d = rng.uniform(-3.1, 3.1), rng.uniform(1.0, 40.0)
        s = rng.uniform(0.0, 1e-5) if rng.random() < 0.2 else rng.uniform(0.0, 300.0)
        r = d if rng.random() < 0.05 else (rng.uniform(0.5, 5.0) if rng.random() < 0.5 else rng.uniform(5.0, 2000.0))
        sign = rng.choice([-1.0, 1.0])
        assert line_end(b0, s, d) == propagate_line(b0, np.array([s]), d)[0]
        assert arc_end(b0, s, r, sign, d) == propagate_arc(b0, np.array([s]), r, sign, d)[0]


def test_the_end_of_a_motion_on_scalars_is_its_beta_there():
    """Random chains of lines and arcs (1 to 40 pieces, some a few millimetres long, arcs
    tighter and wider than the datum length), any starting angle: the steering angle at
    the end on scalars (``Motion.end_beta``, a movement's history's state) is ``beta`` at
    the guideline's length, bit for bit."""
    from dxfturn.geom.guideline import Guideline
    from dxfturn.motion.kinematics import Motion

    rng = np.random.default_rng(9)
    for _ in range(300):
        pieces = random_chain(rng, int(rng.integers(1, 40)),
                              lambda: rng.uniform(0.001, 0.01) if rng.random() < 0.1 else rng.uniform(0.5, 80.0),
                              lambda: rng.uniform(2.0, 400.0), vertex=0.2)
        g = Guideline(pieces)
        m = Motion(g, rng.uniform(2.0, 40.0), rng.uniform(-0.5, 0.5))
        assert m.end_beta() == m.beta(np.array([g.length]))[0]


def test_stretches_shown_clear_at_once_are_each_clear():
    """Where the stretches of a movement are shown clear of every obstacle at once
    (:func:`dxfturn.checks.obstacles.stretches_clear`), each stretch's own screen finds
    nothing near too: random routes of lines and arcs, an A320's parts, buildings placed
    around the route at up to 400 m, stretches with clearances of 4.5 to 10.5 m."""
    from dxfturn.checks.engine import _Kinematic
    from dxfturn.checks.obstacles import SEARCH_EXTRA, _pairs_in_reach, _required, stretches_clear
    from dxfturn.checks.parts import aircraft_parts
    from dxfturn.geom.guideline import Guideline
    from dxfturn.motion.kinematics import Motion
    from dxfturn.motion.sampling import sample_stations

    ac = aircraft.find_aircraft("A320")
    parts = aircraft_parts(ac)
    rng = np.random.default_rng(13)
    shown = kept = 0
    for _ in range(80):
        pieces = random_chain(rng, int(rng.integers(1, 5)), lambda: rng.uniform(20.0, 120.0),
                              lambda: rng.uniform(40.0, 200.0))
        g = Guideline(pieces)
        motion = Motion(g, ac.datum_length("cockpit"))
        kin = _Kinematic(motion)
        stations = sample_stations(motion, 1.0, None, 1.0, kin.heading)
        centre = g.point(np.array([rng.uniform(0.0, g.length)]))[0]
        corners = centre + rng.uniform(-400.0, 400.0, (3, 2))
        obstacles = [shapely.box(*xy, *(xy + rng.uniform(5.0, 60.0, 2))) for xy in corners]
        cuts = np.sort(rng.uniform(0.0, g.length, int(rng.integers(1, 4))))
        ends = np.concatenate([[0.0], cuts, [g.length]])
        todo = []
        for a, b in zip(ends[:-1], ends[1:]):
            inside = stations[(stations >= a) & (stations <= b)]
            st = np.concatenate([[a] if not len(inside) or inside[0] > a else [], inside,
                                 [b] if not len(inside) or inside[-1] < b else []])
            todo.append((st, float(rng.uniform(4.5, 10.5))))
        clear = stretches_clear(kin, parts, obstacles, [st for st, _ in todo], [c for _, c in todo], SEARCH_EXTRA)
        own = [_pairs_in_reach(kin, parts, np.asarray(obstacles, dtype=object), st,
                               _required(c, [q.name for q in parts]), SEARCH_EXTRA) is None for st, c in todo]
        assert not clear or all(own)
        shown += clear
        kept += not clear and all(own)
    # most shown clear at once; some near an obstacle (not clear), so the claim is tested both ways
    assert shown >= 25 and shown + kept < 80, (shown, kept)


def test_gear_values_on_the_grid_are_the_values_channel_by_channel():
    """The gear check's first samples, every tyre edge at every station with the
    stations' poses looked up once (``_GearProblem.grid_values``), are its values asked
    channel by channel, bit for bit: an A320 on a curving route over a wobbly pavement."""
    from dxfturn.checks.engine import _Kinematic
    from dxfturn.checks.gear import _GearProblem, gear_points
    from dxfturn.geom.guideline import Guideline
    from dxfturn.geom.pavement import PavementIndex
    from dxfturn.geom.segments import Arc, Line
    from dxfturn.motion.kinematics import Motion

    ac = aircraft.find_aircraft("A320")
    arc = Arc((60.0, 50.0), 50.0, -np.pi / 2, np.pi / 2)
    g = Guideline([Line((0.0, 0.0), (60.0, 0.0)), arc, Line(tuple(arc.end), (110.0, 120.0))])
    t = np.linspace(0.0, 2.0 * np.pi, 700, endpoint=False)
    wobble = 140.0 + 3.0 * np.sin(9.0 * t)
    index = PavementIndex(shapely.Polygon(np.stack([55.0 + wobble * np.cos(t), 50.0 + wobble * np.sin(t)], axis=1)))
    kin = _Kinematic(Motion(g, ac.datum_length("cockpit")))
    problem = _GearProblem(kin, [(p[2], p[3]) for p in gear_points(ac)], index)
    st = np.linspace(0.0, g.length, 337)
    ch, s = np.repeat(np.arange(len(problem.pts)), len(st)), np.tile(st, len(problem.pts))
    f, lower = problem.grid_values(st)
    # a pavement without a tree is measured everywhere (see the next test for one with)
    assert not lower.any() and np.array_equal(f, problem.values(ch, s))


def test_refinement_from_lower_bounds_is_the_refinement_from_the_values():
    """``engine._refine`` given lower bounds for any samples (``lower``) splits exactly
    where it splits given the values: the same samples, minima and violation runs, bit
    for bit, both ways a bound is measured after all taken (at the start; for an
    interval whose cheap bound is below its threshold or that ends a violation run).
    A toy problem: sums of sines with their Lipschitz cheap bound, random
    thresholds near their minima, random bounds at random samples."""
    import inspect
    from dxfturn.checks import engine
    from dxfturn.checks.engine import _refine, _summaries

    class Sines:
        def __init__(self, amp, freq, phase):
            self.amp, self.freq, self.phase = amp, freq, phase
            self.lip = np.abs(amp * freq).sum(axis=1)

        def values(self, ch, s):
            return (self.amp[ch] * np.sin(self.freq[ch] * s[:, None] + self.phase[ch])).sum(axis=1)

        def cheap_bound(self, ch, sa, sb, fa, fb):
            return 0.5 * (fa + fb - (sb - sa) * self.lip[ch])

    rng = np.random.default_rng(5)
    ways = set()
    real_measure = engine._measure

    def seen(problem, ch, s, f, lazy, at):
        ways.add(inspect.currentframe().f_back.f_lineno)
        real_measure(problem, ch, s, f, lazy, at)

    for case in range(80):
        n_ch = int(rng.integers(1, 4))
        toy = Sines(rng.uniform(0.2, 2.0, (n_ch, 3)), rng.uniform(0.05, 1.5, (n_ch, 3)),
                    rng.uniform(0.0, 6.3, (n_ch, 3)))
        st = np.sort(np.concatenate([[0.0, 60.0], rng.uniform(0.0, 60.0, 50)]))
        ch, s = np.repeat(np.arange(n_ch), len(st)), np.tile(st, n_ch)
        f = toy.values(ch, s)
        required = np.array([rng.uniform(-2.0, 1.0) for _ in range(n_ch)])
        group = np.zeros(n_ch, int) if rng.random() < 0.5 else np.arange(n_ch)
        lower = rng.random(len(s)) < 0.7
        bound = np.where(lower, f - rng.exponential(0.3, len(s)), f)
        gap = np.zeros(len(s), bool)
        engine._measure = seen
        try:
            a = _refine(toy, ch, s, bound, gap, required, group, 1e-3, lower=lower)
        finally:
            engine._measure = real_measure
        b = _refine(toy, ch, s, f, gap, required, group, 1e-3)
        for x, y in zip(a[:2] + a[3:], b[:2] + b[3:]):
            assert np.array_equal(x, y), case
        assert (a[2] <= b[2]).all()
        assert _summaries(*a, required, n_ch) == _summaries(*b, required, n_ch), case
    assert len(ways) == 2, ways


def test_gear_check_measures_only_the_samples_its_decisions_need():
    """Tyre edges whose cells show them inside and farther from the edge than their
    channel's nearest point can be are given as lower bounds
    (``PavementIndex.signed_distance_or_bound``) and measured only when a decision needs
    them (``engine._refine``'s ``lower``): the refined samples, minima and violation
    runs are those of the values measured everywhere, bit for bit. Random routes of an
    A320 on a band of pavement (over 2,000 edges, so with a tree) that widens along
    part of the route, under random required margins (violations and clear runs)."""
    from dxfturn.checks import engine
    from dxfturn.checks.engine import TOL_VALUE, _initial, _Kinematic, _refine, _required, _summaries
    from dxfturn.checks.gear import _GearProblem, gear_points
    from dxfturn.motion.kinematics import Motion
    from dxfturn.motion.sampling import sample_stations

    ac = aircraft.find_aircraft("A320")
    pts = gear_points(ac)
    rng = np.random.default_rng(11)
    measured, bounded, cases = 0, 0, 0
    real_measure = engine._measure

    def counting(problem, ch, s, f, lazy, at):
        nonlocal measured
        before = int(lazy.sum())
        real_measure(problem, ch, s, f, lazy, at)
        measured += before - int(lazy.sum())

    for case in range(12):
        g = Guideline(random_chain(rng, 5, lambda: rng.uniform(15.0, 60.0), lambda: rng.uniform(25.0, 80.0)))
        track = g.point(np.linspace(0.0, g.length, 400))
        line, first = shapely.LineString(track), shapely.LineString(track[:200])
        band = shapely.union(line.buffer(rng.uniform(7.0, 11.0)), first.buffer(rng.uniform(25.0, 40.0)))
        index = PavementIndex(shapely.segmentize(band, 0.15))
        assert index.tree is not None
        kin = _Kinematic(Motion(g, ac.datum_length("cockpit")))
        problem = _GearProblem(kin, [(p[2], p[3]) for p in pts], index)
        st = sample_stations(kin.motion, 1.0, None, 1.0)
        required = _required({"default": rng.uniform(2.0, 6.0), "nose gear": rng.uniform(4.0, 9.0)},
                             [p[0] for p in pts])
        group = np.arange(len(pts))
        ch, s, f, gap, lower = _initial(problem, len(pts), st)
        exact = problem.values(ch, s)
        assert np.array_equal(f[~lower], exact[~lower]) and (f[lower] <= exact[lower]).all()
        engine._measure = counting
        try:
            a = _refine(problem, ch, s, f, gap, required, group, TOL_VALUE, lower=lower)
        finally:
            engine._measure = real_measure
        b = _refine(problem, ch, s, exact, gap, required, group, TOL_VALUE)
        for x, y in zip(a[:2] + a[3:], b[:2] + b[3:]):
            assert np.array_equal(x, y), case
        assert (a[2] <= b[2]).all()
        assert _summaries(*a, required, len(pts)) == _summaries(*b, required, len(pts)), case
        bounded += int(lower.sum())
        cases += bool(_summaries(*b, required, len(pts))[1])
    # the claim is tested where it bites: many bounds, some measured after all, violations
    assert bounded > 3000 and measured >= 10 and cases >= 3, (bounded, measured, cases)


def test_steering_places_are_the_motions_nose_gear_positions():
    """The steering check places its worst angle and its violations at the nose gear
    from the poses it made (``steering_checks``' ``nose``): ``Motion.body_points`` of
    the nose gear at those stations, bit for bit, on random routes (tight arcs, and
    vertices, so that the limit is exceeded)."""
    from dxfturn.checks.steering import steering_checks
    from dxfturn.motion.kinematics import Motion

    ac = aircraft.find_aircraft("A320")
    w = float(ac.nose_gear_to_main_gear)
    rng = np.random.default_rng(3)
    places = 0
    for _ in range(10):
        g = Guideline(random_chain(rng, 5, lambda: rng.uniform(10.0, 40.0), lambda: rng.uniform(12.0, 60.0), 0.6))
        motion = Motion(g, ac.datum_length("cockpit"))
        summary, violations, _ = steering_checks(motion, ac)
        at = [(summary["station"], summary["x"], summary["y"])] + [(v.station, v.x, v.y) for v in violations]
        for sta, x, y in at:
            assert np.array_equal(motion.body_points(np.array([sta]), w, 0.0)[0], [x, y])
        places += len(violations)
    assert places >= 3, places
