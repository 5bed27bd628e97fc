"""even_stations: the one spacing idiom, bit-identical to every copy it replaced."""
import math

import numpy as np
import pytest

from dxfturn.geom.segments import Arc, Curve, Line
from dxfturn.geom.stations import even_stations
from dxfturn.motion import sampling


# --- the expressions even_stations replaced, verbatim -----------------------------

def old_segment(length, step):  # Segment/Line.drawing_stations, Curve's even part
    n = max(1, int(math.ceil(length / step)))
    return np.linspace(0.0, length, n + 1)


def old_arc(length, sweep, step):  # Arc.drawing_stations, 2-degree cap
    n = max(1, int(math.ceil(length / step)), int(math.ceil(abs(sweep) / math.radians(2))))
    return np.linspace(0.0, length, n + 1)


def old_steering(a, b):  # the drawn steering-exceeded stretch
    return np.linspace(a, b, max(2, int(math.ceil((b - a) / 0.5)) + 1))


def old_flatten(length):  # the preview's _flatten of an edge segment
    n = max(2, int(math.ceil(length / 1.0)) + 1)
    return np.linspace(0.0, length, n)


def old_even(start, end, spacing, nearest=False):  # motion.sampling before the move
    ratio = (end - start) / spacing
    n = max(1, int(round(ratio) if nearest else math.ceil(ratio)))
    return np.linspace(start, end, n + 1)


def _same(a, b):
    return a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b)


def _lengths(rng, k):
    """Random lengths: spread over decades, exact multiples of the spacing, tiny ones."""
    spread = 10.0 ** rng.uniform(-4, 4, k)
    return np.concatenate([spread, [0.0, 1e-12, 0.5, 1.0, 2.0, 3.0, 1000.0, 0.1 * 3, 7 * 0.1, 2.5e-7]])


@pytest.mark.parametrize("seed", range(4))
def test_bit_identical_to_the_replaced_expressions(seed):
    rng = np.random.default_rng(seed)
    steps = [0.5, 1.0, 2.0, 10.0, 0.1, 0.3, 1e-3] + list(rng.uniform(0.01, 20.0, 5))
    for length in _lengths(rng, 300):
        length = float(length)
        for step in steps:
            assert _same(even_stations(0.0, length, step), old_segment(length, step))
            sweep = float(rng.uniform(-2 * math.pi, 2 * math.pi)) or 1.0
            cap = int(math.ceil(abs(sweep) / math.radians(2)))
            assert _same(even_stations(0.0, length, step, min_intervals=cap), old_arc(length, sweep, step))
        assert _same(even_stations(0.0, length, 1.0), old_flatten(length))


@pytest.mark.parametrize("seed", range(4))
def test_bit_identical_on_stretches(seed):
    rng = np.random.default_rng(100 + seed)
    for _ in range(2000):
        a = float(rng.uniform(-1e4, 1e4))
        b = a + float(10.0 ** rng.uniform(-6, 3)) * rng.choice([1.0, 1.0, 1.0, 0.0, -1.0])
        h = float(rng.choice([0.5, 1.0, 2.0, float(rng.uniform(1e-3, 50.0))]))
        assert _same(even_stations(a, b, 0.5), old_steering(a, b))
        for nearest in (False, True):
            assert _same(even_stations(a, b, h, nearest), old_even(a, b, h, nearest))


def test_segments_draw_where_they_did():
    rng = np.random.default_rng(7)
    for _ in range(200):
        p0 = tuple(rng.uniform(-500, 500, 2))
        p1 = tuple(np.add(p0, rng.uniform(-80, 80, 2)))
        line = Line(p0, p1)
        arc = Arc(p0, float(rng.uniform(0.5, 300.0)), float(rng.uniform(-4, 4)), float(rng.uniform(-6, 6)) or 1.0)
        for step in (0.5, 1.0, 2.0, 10.0, float(rng.uniform(0.05, 30.0))):
            assert _same(line.drawing_stations(step), old_segment(line.length, step))
            assert _same(arc.drawing_stations(step), old_arc(arc.length, arc.sweep, step))
    s = np.linspace(0.0, 37.3, 900)
    curve = Curve(s, np.c_[s, np.zeros_like(s)], np.zeros_like(s), np.zeros_like(s))
    for step in (0.5, 1.0, 2.0, 10.0):
        old = np.union1d(old_segment(curve.length, step), curve.s[:: max(1, len(curve.s) // 400)])
        assert _same(curve.drawing_stations(step), old)


def test_edge_cases():
    # zero length: the two ends (the same station twice)
    assert even_stations(3.0, 3.0, 1.0).tolist() == [3.0, 3.0]
    assert even_stations(3.0, 3.0, 1.0, nearest=True).tolist() == [3.0, 3.0]
    # below one spacing: one interval
    assert even_stations(0.0, 0.4, 1.0).tolist() == [0.0, 0.4]
    assert even_stations(0.0, 0.4, 1.0, nearest=True).tolist() == [0.0, 0.4]
    # exact multiples: exactly length / spacing intervals, spacing met exactly
    assert even_stations(0.0, 3.0, 1.0).tolist() == [0.0, 1.0, 2.0, 3.0]
    assert even_stations(2.0, 4.0, 0.5).tolist() == [2.0, 2.5, 3.0, 3.5, 4.0]
    # just above a multiple: one interval more, so never wider than the spacing
    assert len(even_stations(0.0, 3.0 + 1e-9, 1.0)) == 5
    # nearest rounds instead: 3.4 -> 3 intervals, 3.6 -> 4
    assert len(even_stations(0.0, 3.4, 1.0, nearest=True)) == 4
    assert len(even_stations(0.0, 3.6, 1.0, nearest=True)) == 5
    # min_intervals wins over a coarse spacing, never over a fine one
    assert len(even_stations(0.0, 1.0, 10.0, min_intervals=6)) == 7
    assert len(even_stations(0.0, 10.0, 1.0, min_intervals=6)) == 11
    # a stretch given the wrong way round: its two ends
    assert even_stations(5.0, 2.0, 1.0).tolist() == [5.0, 2.0]
    # never closer than asked: every gap at most the spacing
    st = even_stations(0.0, 123.456, 0.7)
    assert st[0] == 0.0 and st[-1] == 123.456 and np.all(np.diff(st) <= 0.7 + 1e-12)


def test_motion_sampling_reexports_it():
    assert sampling.even_stations is even_stations
