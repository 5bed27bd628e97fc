"""The corner-arc screen (:mod:`dxfturn.geom.cornerscreen`) against corner_arc itself.

The screen may only leave out pairs that :func:`dxfturn.geom.joints.corner_arc` refuses:
a pair it screens out and corner_arc fits would change the joint a corner is given.
Random pairs of lines and arcs (lengths 1 cm to 200 m, radii 1 m to 2 km, corners up to
3 km from the origin, ends touching or a few centimetres apart, the nearest pair with a
reach) are screened and fitted one by one: no screened pair fits (exact: a boolean), and
the screen leaves out nearly every refused pair (>= 95 %; it measures 99.6 %), or it
would not save the fitting it is for. Then fit_corner, with and without the screen,
gives the same joint on chord-digitised curves meeting at a corner, bit for bit (fits
found after the screen, and refusals with their words).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import digitised_curve
from dxfturn.geom import joints
from dxfturn.geom.cornerscreen import unfit_pairs
from dxfturn.geom.joints import COLLINEAR_TURN, corner_arc, fit_corner
from dxfturn.geom.segments import Arc, Line


def _piece(rng: np.random.Generator, at: np.ndarray, ends_there: bool) -> Line | Arc:
    """A random line or arc ending (or starting) at ``at``."""
    h = rng.uniform(-math.pi, math.pi)
    length = rng.uniform(0.01, 2.0) if rng.random() < 0.5 else rng.uniform(2.0, 200.0)
    if rng.random() < 0.5:
        step = length * np.array([math.cos(h), math.sin(h)])
        return Line(tuple(at - step), tuple(at)) if ends_there else Line(tuple(at), tuple(at + step))
    radius = rng.uniform(1.0, 20.0) if rng.random() < 0.5 else rng.uniform(20.0, 2000.0)
    arc = Arc((0.0, 0.0), radius, h, rng.choice([-1.0, 1.0]) * min(length / radius, 1.9 * math.pi))
    shift = at - np.asarray(arc.end if ends_there else arc.start)
    return Arc(tuple(shift), radius, h, arc.sweep)


def test_no_pair_screened_out_takes_an_arc():
    rng = np.random.default_rng(7)
    pairs = refused = screened = 0
    for _ in range(1500):
        corner = rng.uniform(-3000.0, 3000.0, 2)
        before = [_piece(rng, corner, True) for _ in range(3)]
        start = corner + (rng.normal(0.0, 0.01, 2) if rng.random() < 0.3 else 0.0)
        after = [_piece(rng, start, False) for _ in range(3)]
        radius = rng.uniform(0.5, 10.0) if rng.random() < 0.5 else rng.uniform(10.0, 200.0)
        reach = 0.05 if rng.random() < 0.5 else 0.0
        i, j = (a.ravel() for a in np.meshgrid(range(3), range(3), indexing="ij"))
        out = unfit_pairs(before, after, i, j, radius, reach, COLLINEAR_TURN)
        for k in range(len(i)):
            joint, _ = corner_arc(before[i[k]], after[j[k]], radius, reach if (i[k], j[k]) == (0, 0) else 0.0)
            pairs += 1
            refused += joint is None
            screened += bool(out[k])
            assert not (out[k] and joint is not None), (before[i[k]], after[j[k]], radius)
    assert pairs == 13500
    assert screened >= 0.95 * refused


@pytest.mark.parametrize("seed", range(6))
def test_fit_corner_finds_the_same_joint_with_the_screen(seed, monkeypatch):
    rng = np.random.default_rng(seed)
    before = digitised_curve(rng, 60, rng.uniform(15.0, 80.0), False)
    after = digitised_curve(rng, 60, rng.uniform(15.0, 80.0), True, rng.uniform(0.5, 1.5) * rng.choice([-1, 1]))
    for radius in (5.0, 20.0, 45.0, 120.0):
        joints._first_fit.cache_clear()
        joints.HORIZONS.clear()
        screened = fit_corner(before, after, radius)
        joints._first_fit.cache_clear()
        joints.HORIZONS.clear()
        monkeypatch.setattr(joints, "unfit_pairs", lambda a, b, i, j, *rest: np.zeros(len(i), bool))
        plain = fit_corner(before, after, radius)
        monkeypatch.undo()
        assert screened == plain
