"""Corner fits remembered by the pieces that decided them (:mod:`dxfturn.geom.fithorizon`).

The claim: a fit that found its joint on a pair of pieces at distance D from the corner
finds the same joint on any pieces that share, on each side, every piece beginning
within D (and their distances). The oracle is the fit made afresh, nothing remembered.
Paths are chord-digitised curves meeting at a corner, the path ahead grown piece by
piece as a push-back's is (straight pieces, some collinear with the last, and arcs),
and cut short the same way; every fit remembered or not must be the fresh one, bit for
bit (joints are frozen dataclasses of floats: ``==`` compares every number).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import digitised_curve
from dxfturn.geom import joints
from dxfturn.geom.fithorizon import FitHorizons
from dxfturn.geom.joints import fit_corner
from dxfturn.geom.segments import Arc, Line


def _grown(rng: np.random.Generator, path: list, pieces: int) -> list:
    """``path`` with ``pieces`` more at its end: straights (half of them collinear with
    the last piece, as a straight split at junctions is), kinks and arcs."""
    out = list(path)
    for _ in range(pieces):
        end, h = np.asarray(out[-1].end, float), float(out[-1].end_heading)
        kind = rng.random()
        if kind < 0.5:
            h += 0.0 if rng.random() < 0.5 else rng.uniform(-0.6, 0.6)
            length = rng.uniform(0.5, 30.0)
            out.append(Line(tuple(end), tuple(end + length * np.array([math.cos(h), math.sin(h)]))))
        else:
            radius, sign = rng.uniform(5.0, 200.0), rng.choice([-1.0, 1.0])
            centre = end + sign * radius * np.array([-math.sin(h), math.cos(h)])
            start = math.atan2(end[1] - centre[1], end[0] - centre[0])
            out.append(Arc(tuple(centre), radius, start, sign * rng.uniform(0.05, 1.2)))
    return out


def _fresh(before: list, after: list, radius: float) -> tuple:
    """The fit with nothing remembered: no fit, no horizon, no corner arc."""
    joints._first_fit.cache_clear()
    joints._remembered_corner_arc.cache_clear()
    joints.HORIZONS.clear()
    return fit_corner(before, after, radius)


@pytest.mark.parametrize("seed", range(5))
def test_a_fit_remembered_by_its_deciding_pieces_is_the_fit_made_afresh(seed, monkeypatch):
    rng = np.random.default_rng(seed)
    kept = FitHorizons()
    monkeypatch.setattr(joints, "HORIZONS", kept)
    hits = 0
    known = kept.known

    def counted(*args):
        nonlocal hits
        out = known(*args)
        hits += out is not None
        return out

    monkeypatch.setattr(kept, "known", counted)
    for _ in range(4):
        before = digitised_curve(rng, 40, rng.uniform(15.0, 80.0), False)
        turn = rng.uniform(0.3, 1.5) * rng.choice([-1, 1])
        after = _grown(rng, digitised_curve(rng, int(rng.integers(1, 6)), rng.uniform(15.0, 80.0), True, turn), 12)
        for radius in (5.0, 20.0, 45.0):
            # as a push-back's path grows: the same corner, the pieces ahead one more each time
            for m in range(1, len(after) + 1):
                remembered = fit_corner(before, after[:m], radius)
                saved = dict(kept._kept)
                assert remembered == _fresh(before, after[:m], radius), (seed, radius, m)
                kept._kept.clear()
                kept._kept.update(saved)
    # the claim was put to the test: fits were answered from what decided them
    assert hits > 50


def test_a_fit_is_answered_only_where_the_pieces_that_decided_it_are_the_same():
    kept = FitHorizons()
    a, b = (Line((-1.0, 0.0), (0.0, 0.0)),), (Line((0.0, 0.0), (0.0, 1.0)),)
    assert kept.known(a, (0.0, 1.0), b, (0.0, 1.0), (50.0, 0.0, 4000)) is None
    joint = joints.Joint("corner", 0.5, 0.5, (), math.pi / 2)
    kept.keep(a, (0.0, 1.0), b, (0.0, 1.0), (5.0, 0.0, 4000), (0, 0), joint)
    # the same pieces: kept; another radius, or a piece that differs within the distance: not
    assert kept.known(a, (0.0, 1.0), b, (0.0, 1.0), (5.0, 0.0, 4000)) is joint
    assert kept.known(a, (0.0, 1.0), b, (0.0, 1.0), (6.0, 0.0, 4000)) is None
    longer = (Line((0.0, 0.0), (0.0, 2.0)),)
    assert kept.known(a, (0.0, 1.0), longer, (0.0, 2.0), (5.0, 0.0, 4000)) is None
    # a piece more beyond the distance on either side: the same pair is still tried first
    more = b + (Line((0.0, 1.0), (1.0, 2.0)),)
    assert kept.known(a, (0.0, 1.0), more, (0.0, 1.0, 2.4), (5.0, 0.0, 4000)) is joint
    # found on the second piece ahead (D = 1) with the one piece back ending at 0.5: a piece
    # more back would begin within D, and its pairs could fit first: not answered
    short = (Line((-0.5, 0.0), (0.0, 0.0)),)
    kept.keep(short, (0.0, 0.5), more, (0.0, 1.0, 2.4), (5.0, 0.0, 4000), (0, 1), joint)
    assert kept.known(short, (0.0, 0.5), more, (0.0, 1.0, 2.4), (5.0, 0.0, 4000)) is joint
    back_more = short + (Line((-1.5, 0.0), (-0.5, 0.0)),)
    assert kept.known(back_more, (0.0, 0.5, 1.5), more, (0.0, 1.0, 2.4), (5.0, 0.0, 4000)) is None
