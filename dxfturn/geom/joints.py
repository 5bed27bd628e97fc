"""Joining two pieces of centerline exactly: the corner arc and the tangent bridge.

Where two centerlines meet in a drawing they rarely meet as the aircraft drives them:

* a *corner* is a joint where the direction changes by more than a node's kink limit
  (a vertex or a junction drawn without an arc). A pilot turns there; the turn
  analysed is the circular arc of a given radius tangent to both legs
  (:func:`corner_arc`), the legs trimmed to its tangent points;
* a *gap* is a joint whose ends do not touch (a snapped end). The guided point must not
  step across it: :func:`bridge` joins the two pieces by a straight piece where they are
  collinear, and otherwise by a biarc (two arcs tangent to each other and to both
  pieces), so that the guided point and its direction move continuously.

Both return a :class:`Joint`: how much to take off the end of the first piece and the
start of the second, and the pieces that go between. Pure plane geometry in local
metres (radians, left turns positive); nothing here knows about DXF or aircraft.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from dxfturn.geom.cornerscreen import unfit_pairs
from dxfturn.geom.fithorizon import FitHorizons
from dxfturn.geom.guideline import slice_chain
from dxfturn.geom.segments import Arc, Line

if TYPE_CHECKING:
    from collections.abc import Sequence
    from dxfturn.geom.segments import Segment
from dxfturn.geom.vectors import left_normal, line_intersection, unit, wrap_angle

#: After this many pairs refused one by one, the rest of a corner's pairs are screened
#: together (:mod:`dxfturn.geom.cornerscreen`); the joint found is the same.
SCREEN_AFTER = 8
#: The fits that found a joint, by the pieces that decided them (:func:`fit_corner`).
HORIZONS = FitHorizons()
#: Ends closer than this touch: nothing is bridged (metres).
TOUCH = 1e-6
#: Pieces whose directions differ by less than this and that lie on one line within
#: COLLINEAR_OFFSET are collinear: a straight piece bridges them exactly (radians, metres).
COLLINEAR_TURN = 1e-4
COLLINEAR_OFFSET = 1e-3
#: A corner turning less than this whose arc does not fit (a chord-digitised curve with a
#: small jump of direction) is driven as drawn: the steering law's response to a small
#: kink is a small, smooth deviation, not the pivot of a large one (radians; 15 deg).
DRIVEN_AS_DRAWN = math.radians(15.0)
#: A bridge between pieces offset sideways by o runs at least this many times o along
#: the second piece: the biarc's curvature stays below about 4 / (ratio^2 o), so that a
#: 30 cm offset is taken over 90 m (radii of kilometres): the aircraft drifts across it
#: as a pilot does across a line drawn a few centimetres off, and the numbers move by
#: less than 1 cm against the drawing without the offset (tests/test_joints.py).
BRIDGE_RATIO = 300.0


@dataclass(frozen=True)
class Joint:
    """How the end of one piece and the start of the next are joined.

    Attributes
    ----------
    kind : {"corner", "bridge", "touch", "step"}
        ``step``: no exact join was found (ends overlapping on pieces too short for a
        gentle bridge); the guided point steps across, as the drawing has it.
    cut_before : float
        Length taken off the end of the first piece (negative: the piece is extended
        along its own line).
    cut_after : float
        Length taken off the start of the second piece (negative: extended backwards).
    between : tuple of Segment
        The pieces inserted between them (the corner arc, or the bridge).
    turn : float
        Signed change of direction across the joint (radians, left positive).
    vertex : (x, y) or None
        For a corner: where the two legs' lines meet (the corner as drawn).
    radius : float or None
        For a corner: the arc's radius.
    gap : float
        Distance between the two pieces' ends as drawn.
    """

    kind: str
    cut_before: float
    cut_after: float
    between: tuple
    turn: float
    vertex: tuple | None = None
    radius: float | None = None
    gap: float = 0.0


def tangent_length(radius: float, turn: float) -> float:
    """Distance from a corner's vertex to the tangent points of an arc of ``radius``."""
    return radius * math.tan(abs(turn) / 2.0)


def corner_arc(a: Segment, b: Segment, radius: float, reach: float = 0.0) -> tuple[Joint | None, str]:
    """:func:`_corner_arc`, remembered: a pure function of its legs (frozen pieces,
    compared and hashed by their values) and numbers. A push-back's path is eased again
    for each piece joined on, and its corners' fits try the same pairs of legs each time
    (a free-form curve, which does not hash, is worked out every time)."""
    try:
        return _remembered_corner_arc(a, b, radius, reach)
    except TypeError:
        return _corner_arc(a, b, radius, reach)


def _corner_arc(a: Segment, b: Segment, radius: float, reach: float = 0.0) -> tuple[Joint | None, str]:
    """The arc of ``radius`` tangent to the leg ``a`` (travelled to its end) and the leg
    ``b`` (travelled from its start), each a line or an arc.

    The arc's centre lies where the two legs, each offset by ``radius`` to the inside of
    the turn, meet (lines and circles extended); of those meeting points the one nearest
    the corner is taken. Its tangent points are the centre's feet on the legs.

    Parameters
    ----------
    a, b : Line or Arc
        The legs: the last piece before the corner and the first after it.
    radius : float
    reach : float
        How far a tangent point may lie beyond ``a``'s end or before ``b``'s start (the
        snapped gap of a junction drawn with its ends apart).

    Returns
    -------
    (Joint or None, str)
        The joint, or None with why no arc fits (a leg neither line nor arc, parallel
        legs, a leg shorter than the arc needs).
    """
    if not (isinstance(a, (Line, Arc)) and isinstance(b, (Line, Arc))):
        return None, "a leg of the corner is a free-form curve (only lines and arcs are rounded)"
    turn = float(wrap_angle(b.start_heading - a.end_heading))
    if abs(turn) < COLLINEAR_TURN:
        return None, "the legs are parallel"
    side = 1.0 if turn > 0 else -1.0
    corner = (np.asarray(a.end, float) + np.asarray(b.start, float)) / 2.0
    found = _meets(_offset_leg(a, side * radius), _offset_leg(b, side * radius))
    if not found:
        return None, f"no R {radius:.1f} m arc touches both legs"
    centre = min(found, key=lambda c: float(np.hypot(*(c - corner))))
    sa, fa = _foot(a, centre)
    sb, fb = _foot(b, centre)
    cut_a, cut_b = a.length - sa, sb
    if cut_a > a.length + 1e-9 or cut_b > b.length + 1e-9 or -cut_a > reach + 1e-9 or -cut_b > reach + 1e-9:
        return None, (f"an R {radius:.1f} m arc needs {max(cut_a, 0):.1f} m of the leg before the corner and "
                      f"{max(cut_b, 0):.1f} m of the leg after it; they have {a.length:.1f} m and {b.length:.1f} m")
    h0 = float(a.heading(np.array([sa]))[0])
    h1 = float(b.heading(np.array([sb]))[0])
    sweep = float(wrap_angle(h1 - h0))
    if sweep * side <= 0.0:           # the tangent points' directions turn the other way
        return None, f"no R {radius:.1f} m arc turns from one leg onto the other"
    start = math.atan2(fa[1] - centre[1], fa[0] - centre[0])
    arc = Arc(tuple(centre), radius, start, sweep)
    vertex = line_intersection(a.end, unit(a.end_heading), b.start, unit(b.start_heading))
    return Joint("corner", cut_a, cut_b, (arc,), sweep, tuple(corner if vertex is None else vertex), radius,
                 float(math.hypot(*np.subtract(b.start, a.end)))), ""


def _offset_leg(leg: Segment, e: float) -> tuple:
    """The leg's line or circle, extended, offset ``e`` to its left: ("line", p, u) or
    ("circle", centre, radius); None when the offset swallows the circle."""
    if isinstance(leg, Line):
        n = left_normal(leg.start_heading)
        return "line", np.asarray(leg.p0, float) + e * n, unit(leg.start_heading)
    r = leg.radius - leg.sign * e
    return ("circle", np.asarray(leg.center, float), r) if r > 1e-9 else None


def _meets(f: tuple | None, g: tuple | None) -> list:
    """Where two offset legs (lines or circles) meet."""
    if f is None or g is None:
        return []
    if f[0] == "circle" and g[0] == "line":
        f, g = g, f
    if f[0] == "line" and g[0] == "line":
        p = line_intersection(f[1], f[2], g[1], g[2])
        return [] if p is None else [p]
    if f[0] == "line":
        rel = f[1] - g[1]
        bq = float(np.dot(rel, f[2]))
        disc = bq * bq - (float(np.dot(rel, rel)) - g[2] ** 2)
        if disc < 0:
            return []
        return [f[1] + (-bq + sgn * math.sqrt(disc)) * f[2] for sgn in (1.0, -1.0)]
    (c0, r0), (c1, r1) = (f[1], f[2]), (g[1], g[2])
    dist = float(np.hypot(*(c1 - c0)))
    if dist < 1e-12 or dist > r0 + r1 or dist < abs(r0 - r1):
        return []
    x = (dist * dist + r0 * r0 - r1 * r1) / (2.0 * dist)
    h = math.sqrt(max(r0 * r0 - x * x, 0.0))
    u = (c1 - c0) / dist
    n = np.array([-u[1], u[0]])
    return [c0 + x * u + h * n, c0 + x * u - h * n]


def _foot(leg: Segment, p: np.ndarray) -> tuple[float, np.ndarray]:
    """Station along the leg (extended beyond its ends) of the foot of ``p``, and the foot."""
    if isinstance(leg, Line):
        u = unit(leg.start_heading)
        s = float(np.dot(p - np.asarray(leg.p0, float), u))
        return s, np.asarray(leg.p0, float) + s * u
    c = np.asarray(leg.center, float)
    ang = math.atan2(p[1] - c[1], p[0] - c[0])
    # angle travelled from the start, wrapped around the arc's middle so that a foot
    # just before the start or just past the end comes out negative or beyond the length
    mid = leg.sign * leg.sweep / 2.0
    rel = float(wrap_angle(leg.sign * (ang - leg.start_angle) - abs(mid))) + abs(mid)
    return rel * leg.radius, c + leg.radius * unit(ang)


def bridge(a_end: np.ndarray, a_heading: float, b: Segment | Sequence[Segment],
           before: Sequence[Segment] = ()) -> Joint:
    """Join the end of a piece (point ``a_end``, direction ``a_heading``) to the path
    ``b`` (a segment, or the pieces that follow, travelled from the start) so that
    position and direction are continuous.

    Collinear pieces get the straight piece between them (exact: what the drawing
    would hold without the gap). Otherwise the bridge is the biarc from the end to the
    point of ``b`` that lies :data:`BRIDGE_RATIO` sideways offsets ahead along it
    (across its short first pieces; ``b`` loses the part before that point), or ``b``'s
    end if it is shorter. Where ``b`` turns away within that length, the bridge runs as
    far back along ``before`` (the pieces before the gap, which lose their end) and
    arrives at ``b``'s start tangent to it.
    """
    path = list(b) if isinstance(b, (list, tuple)) else [b]
    first = path[0]
    p0 = np.asarray(a_end, float)
    q = np.asarray(first.start, float)
    gap = float(math.hypot(*(q - p0)))
    turn = float(wrap_angle(first.start_heading - a_heading))
    if gap <= TOUCH:
        return Joint("touch", 0.0, 0.0, (), turn)
    tb = unit(first.start_heading)
    rel = p0 - q
    off = abs(float(tb[0] * rel[1] - tb[1] * rel[0]))
    along = float(np.dot(q - p0, tb))
    if abs(turn) < COLLINEAR_TURN and off < COLLINEAR_OFFSET and along > 0:
        return Joint("bridge", 0.0, 0.0, (Line(tuple(p0), tuple(q)),), turn, gap=gap)
    # the bridge ends ahead of the end it leaves (b may start behind it: ends that overlap)
    want = BRIDGE_RATIO * off
    # along the pieces after the gap; where they turn away within that length (a curve
    # right after it), along the pieces before it, arriving tangent to the first one
    cut = min(sum(sg.length for sg in path), max(0.0, -along) + want)
    p1, h1 = _along(path, cut)
    pieces = biarc(p0, a_heading, p1, h1)
    if _gentle(pieces):
        return Joint("bridge", 0.0, cut, tuple(pieces), turn, gap=gap)
    if before:
        back = min(sum(sg.length for sg in before), max(0.0, -along) + want)
        p_back, h_back = _along([sg.reversed() for sg in reversed(before)], back)
        pieces = biarc(p_back, h_back + math.pi, q, first.start_heading)
        if _gentle(pieces):
            return Joint("bridge", back, 0.0, tuple(pieces), turn, gap=gap)
    for _ in range(4):              # shorter, down to a sixteenth, after the gap
        cut = max(0.0, -along) + (cut - max(0.0, -along)) / 2.0
        p1, h1 = _along(path, cut)
        pieces = biarc(p0, a_heading, p1, h1)
        if _gentle(pieces):
            return Joint("bridge", 0.0, cut, tuple(pieces), turn, gap=gap)
    # no gentle bridge within the path (too short, or turned away): the guided point
    # steps across the gap as drawn (a straight piece would point backwards here)
    return Joint("step", 0.0, 0.0, (), turn, gap=gap)


def _gentle(pieces: Sequence[Segment]) -> bool:
    """A bridge that turns at most 45 degrees in each of its arcs."""
    return not any(isinstance(sg, Arc) and abs(sg.sweep) > math.pi / 4 for sg in pieces)


def _along(path: Sequence[Segment], s: float) -> tuple[np.ndarray, float]:
    """Point and direction at distance ``s`` along consecutive pieces."""
    for sg in path:
        if s <= sg.length or sg is path[-1]:
            s = min(s, sg.length)
            return np.asarray(sg.point(np.array([s]))[0], float), float(sg.heading(np.array([s]))[0])
        s -= sg.length
    raise ValueError("empty path")


def biarc(p0: np.ndarray, h0: float, p1: np.ndarray, h1: float) -> list:
    """Two arcs (or lines) from ``p0`` with direction ``h0`` to ``p1`` with direction
    ``h1``, tangent to each other at their joint; the equal-tangent-length biarc (a
    straight line from one to the other where the end lies beside the start)."""
    t0, t1 = unit(h0), unit(h1)
    v = np.asarray(p1, float) - np.asarray(p0, float)
    t = t0 + t1
    den = 2.0 * (1.0 - float(np.dot(t0, t1)))
    vt, vv = float(np.dot(v, t)), float(np.dot(v, v))
    if abs(den) < 1e-12:
        ahead = float(np.dot(v, t1))
        if ahead <= 1e-9:           # the end point beside the start: no biarc goes forward
            return [Line(tuple(p0), tuple(p1))]
        d = vv / (4.0 * ahead)
    else:
        d = (-vt + math.sqrt(vt * vt + den * vv)) / den
    joint = (p0 + d * t0 + p1 - d * t1) / 2.0
    first = _arc_from(p0, h0, joint)
    second = _arc_from(p1, h1 + math.pi, joint).reversed()
    return [first, second]


def _arc_from(p: np.ndarray, h: float, q: np.ndarray) -> Line | Arc:
    """The arc that leaves ``p`` in direction ``h`` and reaches ``q`` (a line if straight)."""
    n = left_normal(h)
    w = np.asarray(q, float) - np.asarray(p, float)
    den = 2.0 * float(np.dot(n, w))
    if abs(den) < 1e-12 * max(1.0, float(np.dot(w, w))):
        return Line(tuple(p), tuple(q))
    r = float(np.dot(w, w)) / den
    centre = np.asarray(p, float) + r * n
    a0 = math.atan2(p[1] - centre[1], p[0] - centre[0])
    a1 = math.atan2(q[1] - centre[1], q[0] - centre[0])
    sign = 1.0 if r > 0 else -1.0
    sweep = sign * float(np.mod(sign * (a1 - a0), 2.0 * math.pi))
    return Arc(tuple(centre), abs(r), a0, sweep)


#: :func:`_corner_arc` remembered (some 40,000 legs' pairs, a few MB).
_remembered_corner_arc = functools.lru_cache(maxsize=1 << 16)(_corner_arc)


def fit_corner(before: Sequence[Segment], after: Sequence[Segment], radius: float, reach: float = 0.0,
               span: float | None = None, most: int = 400, tries: int = 4000) -> tuple[Joint | None, str]:
    """The corner arc between the path ``before`` (travelled to its end) and the path
    ``after`` (from its start), its tangent points on any piece that starts within
    ``span`` of the corner on either side (at most ``most`` pieces a side, consecutive
    collinear lines counted as one, and ``tries`` pairs: a painted line digitised as
    many short pieces, or curling into the corner more tightly than the aircraft turns).

    The pairs of pieces are tried nearest the corner first (by their distance from it
    along the paths); the first arc whose tangent points lie on its pieces is taken,
    and the joint cuts everything between them.
    """
    turn = float(wrap_angle(after[0].start_heading - before[-1].end_heading))
    span = max(3.0 * tangent_length(radius, min(abs(turn), math.radians(150.0))), 40.0) if span is None else span
    near_a, back = _near_pieces(before, span, most, back=True)
    near_b, ahead = _near_pieces(after, span, most, back=False)
    pieces, how = (tuple(near_a), tuple(back), tuple(near_b), tuple(ahead)), (radius, reach, tries)
    # a fit decided by pieces these share (the same pair fits again: dxfturn.geom.fithorizon)
    joint = HORIZONS.known(*pieces, how)
    if joint is not None:
        return joint, ""
    joint, why, pair = _first_fit(*pieces, radius, reach, span, tries)
    if pair is not None:
        HORIZONS.keep(*pieces, how, pair, joint)
    return joint, why


@functools.lru_cache(maxsize=8192)
def _first_fit(near_a: tuple, back: tuple, near_b: tuple, ahead: tuple, radius: float, reach: float,
               span: float, tries: int) -> tuple[Joint | None, str, tuple[int, int] | None]:
    """:func:`fit_corner` on the pieces it reads (nearest the corner first, with their
    distances from it), and the pair of pieces that fitted (None when none did).

    A pure function of values (the pieces are frozen dataclasses, compared and hashed by
    their defining points), remembered: the movements of a network pass each corner many
    times on the same pieces near it, and the aircraft of a fleet that turn at the same
    radius pass it again.
    """
    # the pairs nearest the corner first, at most `tries` of them (a chord-digitised curve
    # has hundreds of pieces within reach)
    bi, aj = np.meshgrid(np.arange(len(back) - 1), np.arange(len(ahead) - 1), indexing="ij")
    dist = np.asarray(back)[:-1][bi] + np.asarray(ahead)[:-1][aj]
    order = np.argsort(dist, axis=None, kind="stable")[:tries]
    why, unfit = "", None
    for k, flat in enumerate(order):
        i, j = int(bi.flat[flat]), int(aj.flat[flat])
        if k == SCREEN_AFTER:       # the fit is failing: screen the rest at once
            rest = order[k:]
            unfit = unfit_pairs(near_a, near_b, bi.flat[rest], aj.flat[rest], radius, reach, COLLINEAR_TURN)
        if unfit is not None and unfit[k - SCREEN_AFTER]:
            continue        # corner_arc would refuse it (the first refusal's words are kept)
        a, b = near_a[i], near_b[j]
        joint, reason = corner_arc(a, b, radius, reach if (i, j) == (0, 0) else 0.0)
        if joint is None:
            why = why or reason
            continue
        return Joint("corner", joint.cut_before + back[i], joint.cut_after + ahead[j], joint.between, joint.turn,
                     joint.vertex, joint.radius, joint.gap), "", (i, j)
    return None, (f"no R {radius:.1f} m arc is tangent to both legs within {span:.0f} m of the corner "
                  f"(nearest: {why})"), None


def _near_pieces(path: Sequence[Segment], span: float, most: int, back: bool) -> tuple[list, list]:
    """The pieces of ``path`` nearest its end (``back``) or its start, nearest first, and
    the distance from the corner at which each begins, then where the last one ends.

    Consecutive collinear lines are taken as one (a line digitised in pieces of a few
    centimetres would otherwise spend ``most`` pieces within a metre of the corner).
    """
    out, dist = [], [0.0]
    for sg in (reversed(path) if back else path):
        first, last = (sg, out[-1]) if back and out else (out[-1] if out else None, sg)
        if first is not None and _collinear(first, last):
            out[-1] = Line(first.p0, last.p1)
            dist[-1] += sg.length
            continue
        if dist[-1] > span or len(out) >= most:
            break
        out.append(sg)
        dist.append(dist[-1] + sg.length)
    return out, dist


def _collinear(a: Segment, b: Segment) -> bool:
    """``a`` and then ``b`` are lines that touch and lie on one line (to :data:`TOUCH`)."""
    if not (isinstance(a, Line) and isinstance(b, Line)):
        return False
    if abs(float(wrap_angle(b.start_heading - a.end_heading))) >= COLLINEAR_TURN:
        return False
    # on floats, not arrays (a walk along a digitised line makes this test thousands of
    # times); the same operations, so the same numbers
    (x0, y0), (qx, qy), (x1, y1) = a.p0, a.p1, b.p1
    cx, cy = float(x1) - float(x0), float(y1) - float(y0)
    length = float(np.hypot(cx, cy))
    side = abs(cx * (float(qy) - float(y0)) - cy * (float(qx) - float(x0))) / length if length > 0 else 0.0
    return float(np.hypot(float(b.p0[0]) - float(qx), float(b.p0[1]) - float(qy))) <= TOUCH and side <= TOUCH


def round_corners(segments: Sequence[Segment], radius: float, min_turn: float,
                  max_turn: float) -> tuple[list, list, list]:
    """The pieces of one centerline with each vertex drawn without an arc (a change of
    direction between ``min_turn`` and ``max_turn``, radians) replaced by its corner arc.

    Returns
    -------
    (pieces, joints, unfit)
        The new pieces; the corner joints made; for each vertex whose arc does not fit
        (or overlaps the previous one), its (vertex point, turn, why), except those
        turning less than :data:`DRIVEN_AS_DRAWN`, which stay as drawn.
    """
    segs = list(segments)
    starts = np.concatenate([[0.0], np.cumsum([sg.length for sg in segs])])
    regions, joints, unfit = [], [], []
    for i in range(1, len(segs)):
        turn = float(wrap_angle(segs[i].start_heading - segs[i - 1].end_heading))
        if not (min_turn <= abs(turn) <= max_turn):
            continue
        joint, why = fit_corner(segs[:i], segs[i:], radius)
        at = starts[i]
        if joint is not None and regions and at - joint.cut_before < regions[-1][1] - 1e-9:
            joint, why = None, "its arc overlaps the previous corner's"
        if joint is None:
            if abs(turn) > DRIVEN_AS_DRAWN:
                unfit.append((tuple(segs[i].start), turn, why))
            continue
        regions.append((at - joint.cut_before, at + joint.cut_after, list(joint.between)))
        joints.append(joint)
    return replaced(segs, starts, regions)[0], joints, unfit


def replaced(segs: Sequence[Segment], starts: np.ndarray, regions: Sequence[tuple]) -> tuple[list, list]:
    """A chain with stretches replaced: each region ``(from, to, pieces, ...)`` (stations
    of the chain, in order, apart) by its pieces.

    Returns
    -------
    (pieces, where)
        The new chain, and for each region (from, to, new from, new to): where its
        replacement lies on the new chain.
    """
    out, pos, where = [], 0.0, []
    for lo, hi, between, *_ in regions:
        out += slice_chain(segs, starts, pos, lo)
        done = sum(sg.length for sg in out)
        where.append((lo, hi, done, done + sum(sg.length for sg in between)))
        out += between
        pos = hi
    out += slice_chain(segs, starts, pos, starts[-1])
    return out, where
