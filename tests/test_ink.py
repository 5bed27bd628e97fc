"""Each layer's shared ink drawn once (dxfturn.present.ink).

The sceptic's claim to test: after leaving out what a layer already shows, every exact
sample of every track still lies within the chord tolerance of the layer's drawn
lines and arcs. The oracle is plain shapely: the distance from each exact sample to
the union of the drawn pieces, densified to 0.1 mm sagitta.
"""
import math

import numpy as np
import shapely
from hypothesis import given, settings, strategies as st

from dxfturn.analysis.paper import PlotScale
from dxfturn.present.features import Feature
from dxfturn.present.ink import chained, drawn_once, shared_samples

PAPER = PlotScale()                   # 1:1000 normal: chord tolerance 0.05 m
TOL = PAPER.chord_tolerance


def track(points, key="wingtip", direction="FWD"):
    return Feature(key, "polyline", "A320", direction, points=np.asarray(points, float), share=True)


def line(x0, x1, y=0.0, step=0.5):
    x = np.arange(x0, x1 + 1e-9, step)
    return np.column_stack([x, np.full_like(x, y)])


def arc(cx, cy, r, a0, a1, step=0.5):
    n = max(2, math.ceil(abs(a1 - a0) * r / step) + 1)
    a = np.linspace(a0, a1, n)
    return np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)])


def drawn(features):
    """The drawn ink of the polylines: their arcs, densified."""
    lines = [shapely.LineString(f.arcs.points(1e-4)) for f in features if f.kind == "polyline"]
    return shapely.union_all(lines) if lines else shapely.GeometryCollection()


def worst_gap(tracks, features):
    ink = drawn(features)
    return max(float(np.max(shapely.distance(ink, shapely.points(t)))) for t in tracks)


def test_a_track_drawn_twice_is_drawn_once():
    t = np.vstack([line(0, 100), arc(100, 50, 50, -math.pi / 2, 0)[1:]])
    out = drawn_once([track(t), track(t + 1e-4)], PAPER, 50.0)
    assert len([f for f in out if f.kind == "polyline"]) == 1
    assert worst_gap([t, t + 1e-4], out) <= TOL


def test_a_shared_stretch_is_left_out_and_the_rest_joins_the_ink():
    # two movements share 200 m of straight, then part: one turns left, one goes on
    shared = line(0, 200)
    a = np.vstack([shared, arc(200, 60, 60, -math.pi / 2, 0)[1:]])
    b = np.vstack([line(-150, -0.5), shared, line(200.5, 300)])
    out = drawn_once([track(a), track(b)], PAPER, 50.0)
    pieces = [f for f in out if f.kind == "polyline"]
    # b's lead-in ends where a starts, so one polyline draws both; then b's exit
    assert len(pieces) == 2
    assert pieces[0].points[0][0] == -150.0 and pieces[1].points[0][0] >= 200.0
    assert worst_gap([a, b], out) <= TOL
    # the drawn length is what the two tracks cover together, not their sum
    length = sum(shapely.LineString(f.arcs.points(1e-3)).length for f in pieces)
    assert length < shapely.LineString(a).length + 250.0 + 2.0


def test_tracks_on_other_layers_are_not_shared():
    t = line(0, 100)
    out = drawn_once([track(t), track(t, key="stabiliser"), track(t, direction="TAXI"),
                      track(t, key="wingtip")], PAPER, 50.0)
    assert [f.key for f in out if f.kind == "polyline"] == ["wingtip", "stabiliser", "wingtip"]


def test_a_crossing_cuts_nothing():
    a, b = line(-100, 100), line(-100, 100)[:, ::-1]      # b crosses a at the origin
    covered = shared_samples([a, b], 0.1 * TOL, 10.0)
    assert not covered[1].any()


def test_pieces_that_meet_are_chained_into_one_polyline():
    pieces = [line(0, 50), line(50, 100), line(200, 250), line(100, 150)]
    assert chained(pieces, 1e-3) == [[0, 1, 3], [2]]
    out = drawn_once([track(p) for p in (line(0, 50), line(50, 100))], PAPER, 50.0)
    assert len([f for f in out if f.kind == "polyline"]) == 1


def test_snapshots_repeated_on_a_shared_straight_are_left_out():
    def snap(x, y, psi):
        return Feature("snapshots", "insert", "A320", points=np.array([[x, y]]), rotation=psi, share=True)

    out = drawn_once([snap(0, 0, 0.0), snap(50, 0, 0.0), snap(20, 0, 0.0), snap(20, 0, math.pi),
                      snap(20, 3, 0.0), snap(20, 0, 0.3), snap(80, 0, 0.0)], PAPER, 50.0)
    # kept: the first two; another 20 m along in either heading is left out; off the
    # line or turned it is kept; 30 m beyond the last drawn one is kept
    assert [(f.points[0][0], f.points[0][1], f.rotation) for f in out] == \
        [(0, 0, 0.0), (50, 0, 0.0), (20, 3, 0.0), (20, 0, 0.3), (80, 0, 0.0)]


def test_envelopes_of_a_layer_are_drawn_as_their_union():
    a, b = shapely.box(0, 0, 100, 20), shapely.box(50, 0, 150, 20)
    env = [Feature("envelope", "polygon", "A320", geometry=g, hatch=True, outline=False, share=True,
                   name="swept envelope") for g in (a, b)]
    out = drawn_once(env, PAPER, 50.0)
    assert len(out) == 1 and out[0].name == "swept envelope (2 movements)"
    assert out[0].geometry.symmetric_difference(shapely.union(a, b)).area < 1e-6


@st.composite
def network_tracks(draw):
    """Tracks that share random stretches of one guideline, offset by less than the
    shared-line distance, with their own lead-ins and exits."""
    base = np.vstack([line(0, 120), arc(120, 80, 80, -math.pi / 2, 0)[1:], arc(280, 80, 80, math.pi, math.pi / 2)[1:]])
    out = []
    for _ in range(draw(st.integers(2, 5))):
        i = draw(st.integers(0, len(base) - 40))
        j = draw(st.integers(i + 10, len(base)))
        off = draw(st.floats(-0.004, 0.004))
        own = base[i:j] + [0.0, off]
        lead = draw(st.floats(0, 40))
        if lead > 1:
            start = own[0] + np.array([[-lead, 10.0]]) * np.linspace(1, 0, 20)[:-1, None]
            own = np.vstack([start, own])
        out.append(own)
    return out


@settings(max_examples=30, deadline=None)
@given(network_tracks())
def test_every_exact_track_stays_within_the_chord_tolerance_of_its_layer_ink(tracks):
    out = drawn_once([track(t) for t in tracks], PAPER, 50.0)
    assert worst_gap(tracks, out) <= TOL


def _shown_by_definition(tracks, eps, min_length):
    """:func:`shared_samples` by its definition, one track after another: a sample is
    shown where it lies within ``eps`` of a segment that an earlier track draws (shapely's
    distance to every such segment), and short runs are drawn anyway."""
    from dxfturn.present.ink import _long_runs
    drawn, out = [], []
    for t in tracks:
        near = np.zeros(len(t), bool)
        if drawn:
            tree = shapely.STRtree(drawn)
            hit, _ = tree.query(shapely.points(t), predicate="dwithin", distance=eps)
            near[hit] = True
        cov = _long_runs(near, t, min_length)
        out.append(cov)
        drawn += [shapely.LineString(t[i:i + 2]) for i in range(len(t) - 1) if not cov[i] and not cov[i + 1]]
    return out


def test_the_tracks_searched_in_batches_show_what_the_definition_shows():
    """More tracks than one batch (dxfturn.present.ink.BATCH), on three shared lines:
    each a stretch of its line sampled at its own phase, on it (within a fiftieth of
    ``eps``) or clearly beside it (ten times ``eps`` off), so that rounding decides no
    sample. The batched search against the ink gives the definition's answer, track by
    track."""
    from dxfturn.present.ink import BATCH
    rng = np.random.default_rng(7)
    eps = 0.1 * TOL

    def on_line(k, a, b, phase, off):
        s = np.arange(a + phase, b, 0.5)
        if k == 0:
            xy = np.column_stack([s, np.zeros_like(s)])
        elif k == 1:
            xy = np.column_stack([np.zeros_like(s), s])
        else:                              # a circle of radius 80 m
            xy = 80.0 * np.column_stack([np.cos(s / 80.0), np.sin(s / 80.0)])
        return xy + off * np.array([1.0, 1.0]) / math.sqrt(2.0)

    tracks = []
    for _ in range(3 * BATCH):
        a = rng.uniform(0.0, 150.0)
        off = rng.choice([rng.uniform(-0.02, 0.02) * eps, 10.0 * eps])
        tracks.append(on_line(int(rng.integers(3)), a, a + rng.uniform(20.0, 150.0), rng.uniform(0.0, 0.5), off))
    got = shared_samples(tracks, eps, 10.0)
    want = _shown_by_definition(tracks, eps, 10.0)
    assert sum(int(c.sum()) for c in want) > 1000          # most of the line is shared
    for g, w in zip(got, want, strict=True):
        assert np.array_equal(g, w)
