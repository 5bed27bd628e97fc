"""Which pairs of legs certainly take no corner arc: a vectorised screen for
:func:`dxfturn.geom.joints.corner_arc`.

A corner whose arc does not fit is tried on thousands of pairs of pieces near it (a
curve digitised as short lines and arcs), each refused by ``corner_arc`` one by one:
most of a network's corner fitting was spent proving that nothing fits. This module
makes the same construction for all pairs at once in numpy (the legs offset by the
radius to the inside of the turn, where they meet, the feet of each meeting point on
the legs) and screens out a pair only when ``corner_arc`` is certain to refuse it:
no meeting point at all, or every meeting point's tangent points off the pieces, each
by more than :data:`SCREEN` relative to the lengths it is computed from (rounding is
some 1e-13 of them). Near any of ``corner_arc``'s limits (parallel legs, legs just
touching, a tangent point at a piece's end, a foot opposite an arc's middle) a pair
is left to ``corner_arc``, which decides. So the screen changes which pairs are tried,
never the joint found: the first pair in order that fits is still the one taken.

Plane geometry on numpy arrays; nothing here knows about DXF or aircraft.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from dxfturn.geom.segments import Arc, Line
from dxfturn.geom.vectors import left_normal, unit, wrap_angle

if TYPE_CHECKING:
    from collections.abc import Sequence
    from dxfturn.geom.segments import Segment

#: A pair is screened out only when it misses by more than this, relative to the
#: lengths it is computed from (metres per metre; far above rounding).
SCREEN = 1e-6
#: Turns within this factor of corner_arc's parallel limit are left to it.
PARALLEL_MARGIN = 2.0


class _Legs:
    """The pieces of one side as arrays: line (p0, heading) or arc (centre, radius,
    sign, start angle, sweep), and the length, of each."""

    def __init__(self, pieces: Sequence[Segment]) -> None:
        n = len(pieces)
        self.line = np.array([isinstance(sg, Line) for sg in pieces], bool)
        self.arc = np.array([isinstance(sg, Arc) for sg in pieces], bool)
        self.length = np.array([sg.length for sg in pieces], float)
        self.p = np.zeros((n, 2))           # a line's start, an arc's centre
        self.h0 = np.zeros(n)               # heading at the start
        self.h1 = np.zeros(n)               # heading at the end
        self.radius, self.sign = np.ones(n), np.ones(n)
        self.start, self.sweep = np.zeros(n), np.ones(n)
        for k, sg in enumerate(pieces):
            if not (self.line[k] or self.arc[k]):
                continue
            self.h0[k], self.h1[k] = sg.start_heading, sg.end_heading
            if self.line[k]:
                self.p[k] = sg.p0
            else:
                self.p[k], self.radius[k], self.sign[k] = sg.center, sg.radius, sg.sign
                self.start[k], self.sweep[k] = sg.start_angle, sg.sweep


def _foot(legs: _Legs, idx: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Station of the foot of each point ``c`` on its leg ``idx``, as
    ``dxfturn.geom.joints._foot`` computes it, and where it is too near the jump of an
    arc's wrapped angle to be trusted."""
    line = legs.line[idx]
    rel = c - legs.p[idx]
    s_line = np.sum(rel * unit(legs.h0[idx]), axis=-1)
    ang = np.arctan2(rel[..., 1], rel[..., 0])
    mid = np.abs(legs.sign[idx] * legs.sweep[idx] / 2.0)
    wrapped = wrap_angle(legs.sign[idx] * (ang - legs.start[idx]) - mid)
    s_arc = (wrapped + mid) * legs.radius[idx]
    unsure = ~line & (np.abs(wrapped) > np.pi - 1e-6)
    return np.where(line, s_line, s_arc), unsure


def _offset(legs: _Legs, idx: np.ndarray, e: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each leg offset ``e`` to its left: a line's point (q) and direction, or an arc's
    centre (q) and offset radius (r; <= 0 where swallowed)."""
    line = legs.line[idx]
    q = np.where(line[..., None], legs.p[idx] + e[..., None] * left_normal(legs.h0[idx]), legs.p[idx])
    r = np.where(line, np.nan, legs.radius[idx] - legs.sign[idx] * e)
    return q, unit(legs.h0[idx]), r


def _line_circle(q: np.ndarray, u: np.ndarray, c: np.ndarray, r: np.ndarray, scale: np.ndarray):
    """The two meets of line (q, u) and circle (c, r); none (certain), unsure."""
    rel = q - c
    bq = np.sum(rel * u, axis=-1)
    disc = bq * bq - (np.sum(rel * rel, axis=-1) - r * r)
    tol = SCREEN * scale * scale
    root = np.sqrt(np.maximum(disc, 0.0))
    m1 = q + (-bq + root)[..., None] * u
    m2 = q + (-bq - root)[..., None] * u
    return m1, m2, disc < -tol, np.abs(disc) <= tol


def _circles(c0: np.ndarray, r0: np.ndarray, c1: np.ndarray, r1: np.ndarray, scale: np.ndarray):
    """The two meets of two circles; none (certain), unsure."""
    d = c1 - c0
    dist = np.hypot(d[..., 0], d[..., 1])
    tol = SCREEN * scale
    none = (dist > r0 + r1 + tol) | (dist < np.abs(r0 - r1) - tol)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = (dist * dist + r0 * r0 - r1 * r1) / (2.0 * dist)
        u = d / dist[..., None]
    hh = r0 * r0 - x * x
    h = np.sqrt(np.maximum(hh, 0.0))
    n = np.stack([-u[..., 1], u[..., 0]], axis=-1)
    base = c0 + x[..., None] * u
    unsure = ~none & ((dist < tol) | (np.abs(hh) <= SCREEN * scale * scale) | (np.abs(dist - r0 - r1) <= tol)
                      | (np.abs(dist - np.abs(r0 - r1)) <= tol))
    return base + h[..., None] * n, base - h[..., None] * n, none, unsure


def unfit_pairs(near_a: Sequence[Segment], near_b: Sequence[Segment], i: np.ndarray, j: np.ndarray,
                radius: float, reach: float, parallel: float) -> np.ndarray:
    """For each pair (``near_a[i[k]]``, ``near_b[j[k]]``): True where ``corner_arc(a, b,
    radius, reach if (i, j) == (0, 0) else 0)`` is certain to refuse (the module
    docstring); False where it may fit or is not certain to refuse. ``parallel`` is
    corner_arc's turn below which legs are parallel (radians): a pair turning less
    than :data:`PARALLEL_MARGIN` times it is left to corner_arc."""
    i, j = np.asarray(i, int), np.asarray(j, int)
    if not len(i):
        return np.zeros(0, bool)
    A, B = _Legs(near_a), _Legs(near_b)
    ok = (A.line | A.arc)[i] & (B.line | B.arc)[j]
    turn = wrap_angle(B.h0[j] - A.h1[i])
    e = np.where(turn > 0, 1.0, -1.0) * radius
    qa, ua, ra = _offset(A, i, e)
    qb, ub, rb = _offset(B, j, e)
    rel = qb - qa
    # the size of the numbers in play, for the relative tolerances
    scale = (1.0 + radius + np.hypot(rel[..., 0], rel[..., 1]) + A.length[i] + B.length[j]
             + np.where(A.arc[i], A.radius[i], 0.0) + np.where(B.arc[j], B.radius[j], 0.0))
    la, lb = A.line[i], B.line[j]
    # line and line
    den = ua[..., 0] * ub[..., 1] - ua[..., 1] * ub[..., 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (rel[..., 0] * ub[..., 1] - rel[..., 1] * ub[..., 0]) / den
    m_ll = qa + t[..., None] * ua
    # a line and a circle (either way round), two circles
    lq, lu = np.where(la[..., None], qa, qb), np.where(la[..., None], ua, ub)
    cq, cr = np.where(la[..., None], qb, qa), np.where(la, rb, ra)
    m1_lc, m2_lc, none_lc, unsure_lc = _line_circle(lq, lu, cq, cr, scale)
    m1_cc, m2_cc, none_cc, unsure_cc = _circles(qa, ra, qb, rb, scale)
    both_lines, both_arcs = la & lb, ~la & ~lb
    m1 = np.where(both_lines[..., None], m_ll, np.where(both_arcs[..., None], m1_cc, m1_lc))
    m2 = np.where(both_lines[..., None], m_ll, np.where(both_arcs[..., None], m2_cc, m2_lc))
    none = np.where(both_lines, False, np.where(both_arcs, none_cc, none_lc))
    unsure = np.where(both_lines, (np.abs(den) < 1e-9) | ~np.isfinite(t),
                      np.where(both_arcs, unsure_cc, unsure_lc))
    # an arc swallowed by its offset: corner_arc finds no meet; near zero: unsure
    for is_arc, r in ((~la, ra), (~lb, rb)):
        near = is_arc & (np.abs(r) <= SCREEN * scale)
        unsure |= near
        none |= is_arc & ~near & (r <= 0)
    gap = np.where((i == 0) & (j == 0), reach, 0.0)
    tol = SCREEN * scale
    missed = np.ones(len(i), bool)
    for m in (m1, m2):
        sa, unsure_a = _foot(A, i, m)
        sb, unsure_b = _foot(B, j, m)
        cut_a, cut_b = A.length[i] - sa, sb
        miss = ((cut_a > A.length[i] + tol) | (cut_b > B.length[j] + tol)
                | (-cut_a > gap + tol) | (-cut_b > gap + tol))
        missed &= miss & ~unsure_a & ~unsure_b & np.isfinite(sa) & np.isfinite(sb)
    certain = (none & ~unsure) | (missed & ~none & ~unsure)
    return ok & (np.abs(turn) > PARALLEL_MARGIN * parallel) & certain
