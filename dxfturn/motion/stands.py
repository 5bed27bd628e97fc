"""The movements aircraft make at a stand: taxi-in, push-back and taxi-out.

An aircraft parks nose-in at a stand with its datum (the cockpit) on the dead end of
the stand's lead-in: that is where a taxi-in movement ends. It does not leave forward
from there. It is pushed back by a tug, its main gear guided along a push-back path
(:class:`dxfturn.motion.towing.TowedMotion`), and then taxis out forward from where the
push-back left it. This module makes those movements from a network (metres, local
coordinates; core: no DXF):

- **push-back**: the main gear turn centre U starts at the parked pose (a datum length
  ``d`` from the dead end along the lead-in), goes back along the lead-in to its
  junction, turns onto the taxilane through each drivable passage there (a drawn curve,
  or a corner arc of the aircraft's corner radius where the lead-in ends at an angle),
  and stops aligned on the taxilane centre line once U is ``d`` past the end of that
  turn: then U, the nose gear, the tug and the datum all stand on the straight, and the
  taxi-out starts exactly aligned (its steering angle 0). This end distance is
  dxfturn's assumption (:data:`END_PAST_TURN`), stated in each movement's notes. Where
  the taxilane has no straight that long within :data:`SEARCH` metres (or the path
  cannot be driven that far) the push-back ends where it can, and no taxi-out is made
  from it: the datum would not stand on the centre line, so the taxi-out's start could
  only be guessed; the run lists it as not analysed. A drawn push-back line replaces
  all of this (it must end with a datum length of straight for its taxi-out).
- **taxi-out**: forward from the push-back's end pose, with the datum ``d`` ahead of U
  on the taxilane, the other way along it, past the stand's junction and on downstream.
- **taxi-in**: every network movement ending at the stand's dead end (it already has
  its history from the network).

Forward departures from a nose-in stand's dead end (the network's movements that start
there) are removed; a stand drawn drive-through, or ``power-out`` departures asked for,
keep them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from dxfturn.geom.guideline import Guideline
from dxfturn.geom.joints import biarc, fit_corner, replaced
from dxfturn.geom.vectors import wrap_angle
from dxfturn.geom.segments import Line, max_curvature
# the network first: it loads the movements module at its end (their names are its too)
from dxfturn.motion.network import Movement, Undrivable, joined, start_node  # noqa: I001
from dxfturn.motion.movements import _downstream, end_node, turned
from dxfturn.motion.roles import PUSH_BACK, TAXI_IN, TAXI_OUT

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence
    from dxfturn.motion.network import Network

#: How far past the end of its turn onto the taxilane U goes, in datum lengths.
END_PAST_TURN = 1.0
#: How far along the taxilane a straight to end on is looked for (metres past the junction).
SEARCH = 300.0

#: The nose-wheel angle of a push-back's turn at a corner drawn without an arc (degrees).
PUSHBACK_ANGLE = 45.0



def pushback_radius(wheelbase: float) -> float:
    """The radius a push-back turns where the lead-in meets the taxilane at a corner
    drawn without an arc: the main gear's path at a nose-wheel angle of
    :data:`PUSHBACK_ANGLE`, ``w / tan(angle)`` (the wheelbase at 45 degrees).

    No standard gives it: it is dxfturn's assumption, a tight but ordinary tow, well
    inside every type's tow steering limit (checked on each push-back all the same).
    A drawn curve is followed as drawn, whatever its radius.
    """
    return float(wheelbase) / math.tan(math.radians(PUSHBACK_ANGLE))


@dataclass(frozen=True)
class StandEnd:
    """A dead end of the network where aircraft park.

    Attributes
    ----------
    node : int
        The dead-end node.
    label : str
        What a designer reads: ``"stand 12"``, ``"a stand at a building"``.
    departure : str
        ``"push-back"`` (a nose-in stand) or ``"power-out"`` (drawn drive-through, or asked).
    pushback : Guideline or None
        A drawn push-back line for the main gear (from the parked position), if any.
    """

    node: int
    label: str
    departure: str = PUSH_BACK
    pushback: Guideline | None = None


def at_stands(net: Network, movements: Sequence[Movement], ends: Mapping[int, StandEnd],
              d: float, reach: float | None = None, towed: Network | None = None,
              skipped: list | None = None) -> list[Movement]:
    """The network's movements with the stands' own: forward departures from each nose-in
    stand removed, its push-backs and taxi-outs added, each movement given its role.

    Parameters
    ----------
    net : Network
        The network as the aircraft drives it (:func:`dxfturn.motion.driven.for_radius`).
    movements : sequence of Movement
        :func:`dxfturn.motion.movements.movements` of ``net``.
    ends : mapping of node -> StandEnd
    d : float
        The aircraft's datum length.
    reach : float, optional
        How far a taxi-out is followed downstream (default 30 d, as any movement).
    towed : Network, optional
        The network as a tug pushes the aircraft back: its corners drawn without an arc
        turned at the push-back radius (:func:`pushback_radius`); default ``net``.
    skipped : list, optional
        Gets a reason for each taxi-out that cannot be made (the run is then incomplete).
    """
    reach = 30.0 * d if reach is None else reach
    out = []
    numbers = [int(mv.id[1:]) for mv in movements if mv.id[1:].isdigit()]
    free = iter(range(max(numbers, default=0) + 1, 10 ** 9))   # new ids after every network one
    for mv in movements:
        first = start_node(net, mv.states[0]).id
        end = ends.get(first)
        if end is not None and end.departure == PUSH_BACK:
            continue                        # no forward start from a nose-in stand's dead end
        into = ends.get(end_node(net, mv.states[-1]))
        if into is not None and mv.end_dead_end:
            mv.role, mv.stand = TAXI_IN, into.label
        out.append(mv)
    for end in ends.values():
        if end.departure != PUSH_BACK:
            continue
        found, why = pushbacks(net if towed is None else towed, end, d)
        if why and skipped is not None:
            skipped.append(f"push-back from {end.label} not analysed: {why}")
        for mv in found:
            mv.id = f"M{next(free)}"
            out.append(mv)
            taxi = taxi_out(net, mv, d, reach) if mv.aligned else None
            if taxi is not None:
                taxi.id = f"M{next(free)}"
                out.append(taxi)
            elif skipped is not None:
                skipped.append(f"taxi-out after push-back {mv.id} ({end.label}) not analysed: "
                               + ("the push-back does not end aligned on a straight of the centre line (see its "
                                  "notes)" if not mv.aligned else "no drivable centre line leads on from its end"))
    return out


def _lead_ins(net: Network, node: int) -> list[list[tuple[str, bool]]]:
    """The lead-in paths away from a dead end: states up to the first junction."""
    starts = [st for st in net.states.nodes if start_node(net, st).id == node]
    paths = []
    for st in starts:
        path = [st]
        while True:
            nxt = list(net.states.successors(path[-1]))
            if len(nxt) != 1 or net.edges[nxt[0][0]].route != net.edges[path[-1][0]].route or nxt[0] in path:
                break
            path.append(nxt[0])
        paths.append(path)
    return paths


def pushbacks(net: Network, end: StandEnd, d: float) -> tuple[list[Movement], str]:
    """The push-back movements from a stand: its drawn push-back line, or else back along
    its lead-in, then onto the taxilane through each drivable passage at the lead-in's
    junction; and why none could be made ("" when some could).

    The parked pose is the lead-in's: its main gear a datum length back from the stop
    along the lead-in, heading along it. That is the pose the datum on the stop gives
    only where the lead-in is straight for that datum length; on a lead-in curving
    sooner the parked pose is not known, and no push-back is made.
    """
    if end.pushback is not None:
        mv, why = _drawn(net, end, d)
        return ([] if mv is None else [mv]), why
    out, why = [], ""
    for lead in _lead_ins(net, end.node):
        if not _straight_for(net.guideline(lead[0]), d):
            why = (f"its lead-in is not straight for a datum length ({d:.1f} m) back from the stop, so the "
                   "parked pose (the main gear that far back, aligned) is not known")
            continue
        for nxt in net.states.successors(lead[-1]):
            found = _first_end(net, lead, nxt, d)
            if found is None:
                continue
            states, g, bounds, joints, stop, straight = found
            junction = bounds[len(lead)]
            path = g.slice(d, stop)
            e_out = net.edges[nxt[0]]
            node = e_out.start if nxt[1] else e_out.end
            notes = [PUSH_BACK,
                     f"push-back from {end.label}: the main gear goes back along the lead-in from the parked "
                     f"position ({d:.1f} m, a datum length, from where the lead-in ends), turns onto the "
                     f"taxilane at node {node} and stops "
                     + (f"aligned on its centre line {END_PAST_TURN * d:.1f} m past the end of the turn "
                        "(dxfturn's assumption: aircraft, tug and datum on the straight)" if straight else
                        "where the path that can be driven ends, not on a straight: its end pose is off the "
                        "centre line, so no taxi-out is analysed from it")]
            shifted = [b - d for b in bounds]
            mv = Movement("", node, states, len(lead) - 1, len(lead), path, 0.0, junction - d, False, False,
                          notes, draw_to=path.length, role=PUSH_BACK)
            mv.corners = turned(net, states, joints, shifted, 0.0)
            mv.notes += [f"turns at node {n}, a corner drawn without an arc, as an R {j.radius:.1f} m arc"
                         for n, j in mv.corners]
            mv.stand, mv.offset, mv.full_length, mv.bounds = end.label, d, g.length, list(bounds)
            mv.aligned = straight
            out.append(mv)
    if not out and not why:
        why = "no drivable way from its lead-in onto a taxilane can be towed (see the corners the run lists)"
    return out, ("" if out else why)


def _straight_for(g: Guideline, length: float) -> bool:
    """Whether ``g`` runs straight (collinear lines, no vertex) for ``length`` from its start."""
    for i, seg in enumerate(g.segments):
        if not isinstance(seg, Line) or any(k.index == i and abs(k.angle) > 1e-9 for k in g.kinks):
            return False
        if g.starts[i] + seg.length >= length - 1e-9:
            return True
    return False


def _drawn(net: Network, end: StandEnd, d: float) -> tuple[Movement | None, str]:
    """The push-back along a drawn push-back line (the main gear's path from its parked
    position), its vertices and too tight curves made towable (:func:`eased`); where it
    ends, the taxi-out takes over on the centerline it ends on. None and why when it
    cannot be towed."""
    g, _, why = eased(end.pushback, [], net.radius)
    if why:
        return None, f"its drawn push-back line has {why}"
    leads = _lead_ins(net, end.node)
    states = leads[0] if leads else []
    tail = g.point(np.array([g.length]))[0]
    mv = Movement("", end.node, list(states), 0, max(len(states) - 1, 0), g, 0.0, 0.0, False, False,
                  [PUSH_BACK, f"push-back from {end.label} along its drawn push-back line (the main gear's path "
                   f"from its parked position), {g.length:.1f} m, to {tail[0]:.1f}, {tail[1]:.1f} (local)"],
                  draw_to=g.length, role=PUSH_BACK)
    # the centre line it leaves along, for its contexts with the lead-in's
    along = _facing(net, tail, float(g.heading(np.array([g.length]))[0]))
    if along is not None and along not in mv.states:
        mv.states.append(along)
    mv.stand, mv.full_length, mv.drawn = end.label, g.length, True
    mv.aligned = _straight_for(g.reversed(), d)
    return mv, ""


def _first_end(net: Network, lead: list, nxt: tuple[str, bool], d: float) -> tuple | None:
    """The shortest push-back path from ``lead`` through ``nxt`` that reaches its end:
    the states, joined (guideline, bounds, joints), the stop station and whether it
    stops on a straight; None when the turn onto ``nxt`` cannot be made. The taxilane
    is followed only as far as needed, so a defect further along does not matter."""
    after = _downstream(net, nxt, SEARCH)
    best = None
    for k in range(len(after) + 1):
        states = lead + [nxt] + after[:k]
        try:
            g, bounds, joints = joined(net, states)
        except Undrivable:
            if best is None:        # the turn's leg may need the next piece too
                continue
            break
        g, bounds, _ = eased(g, bounds, net.radius)
        stop, straight = _end_station(g, bounds[len(lead)], END_PAST_TURN * d)
        if untowable(g, net.radius, stop):
            # a vertex near the path's end may be eased once the next piece is joined on
            continue
        if stop > d + 1e-6:
            best = (states, g, bounds, joints, stop, straight)
        if straight and stop < g.length - 1e-6:
            return best
    return best


#: A straight shorter than this between two vertices is a facet of a curve digitised as
#: a polyline (metres): it is eased with its vertices, as one curve.
FACET = 2.0


def eased(g: Guideline, bounds: Sequence[float], radius: float | None) -> tuple[Guideline, list, str]:
    """The push-back path made towable: each curve drawn tighter than ``radius``, and
    each vertex drawn without an arc (with the facets of a curve digitised as a
    polyline), replaced by an arc tangent to the pieces on either side of it
    (:func:`dxfturn.geom.joints.fit_corner`); ``bounds`` mapped onto it; and why it is
    still not towable ("" when it is).

    A drawn lead-in curve is the cockpit's path into the stand, and a taxi-in's main gear
    cuts well inside it; the main gear of a push-back, which follows its path exactly,
    would need a far larger nose-wheel angle on it. So the tug turns no tighter than the
    push-back radius (:func:`pushback_radius`): a curve as tight or wider is followed as
    drawn, a tighter one eased into an arc of that radius. A run of vertices and facets
    is the curve it digitises: it becomes the arc of its own equivalent radius (its
    length over its turn; the push-back radius if that is tighter), or the biarc between
    its ends when it turns (almost) nothing. A vertex cannot be towed at all (the
    aircraft would turn on the spot about its main gear, a nose-wheel angle of 90
    degrees): one left leaves the path untowable.
    """
    if radius is None:
        return g, list(bounds), ""
    bounds = list(bounds)
    for _ in range(3):      # an arc fitted on part of a drawn arc may leave a vertex of its own
        g, bounds, changed = _ease_once(g, bounds, radius)
        if not changed or not untowable(g, radius):
            break
    return g, bounds, untowable(g, radius)


def _ease_once(g: Guideline, bounds: list, radius: float) -> tuple[Guideline, list, bool]:
    """One pass of :func:`eased`: the guideline, its bounds and whether it changed."""
    segs = list(g.segments)
    kinks = {k.index for k in g.kinks if abs(k.angle) > 1e-9}
    # slots: 2k the vertex before segment k, 2k + 1 segment k; a run of tight slots is
    # replaced by one arc (a facet: a short line between two vertices)
    tight = []
    for k, sg in enumerate(segs):
        facet = isinstance(sg, Line) and sg.length < FACET and k in kinks and k + 1 in kinks
        tight += [k in kinks, facet or max_curvature(sg) > 1.0 / radius + 1e-12]
    starts = np.concatenate([[0.0], np.cumsum([sg.length for sg in segs])])
    regions, a = [], 0
    while a < len(tight):
        if not tight[a]:
            a += 1
            continue
        b = a
        while b + 1 < len(tight) and tight[b + 1]:
            b += 1
        first, last = a // 2, (b + 1) // 2
        region = _eased_run(segs, starts, first, last, radius) if 0 < first and last < len(segs) else None
        if region is not None and (not regions or region[0] >= regions[-1][1] - 1e-9):
            regions.append(region)
        a = b + 1
    if not regions:
        return g, bounds, False
    new, where = replaced(segs, starts, regions)
    return Guideline(new), [_moved(b, where) for b in bounds], True


def untowable(g: Guideline, radius: float, upto: float = math.inf) -> str:
    """Why ``g`` cannot be towed up to station ``upto``: the vertices left on it ("" if none)."""
    left = [k for k in g.kinks if abs(k.angle) > 1e-9 and k.station < upto]
    if not left:
        return ""
    return (f"{len(left)} vertex(es) drawn without an arc (the largest {max(abs(math.degrees(k.angle)) for k in left):.2f}"
            f" deg) where no R {radius:.1f} m arc fits: a towed aircraft cannot turn on the spot")


def _eased_run(segs: Sequence, starts: np.ndarray, first: int, last: int, radius: float) -> tuple | None:
    """The replacement (from, to, pieces) of segments ``first`` to ``last - 1`` (and the
    vertices at their ends) by one arc, or None when none fits."""
    inner = segs[first:last]
    turn = float(wrap_angle(segs[last].start_heading - segs[first - 1].end_heading))
    span = float(sum(sg.length for sg in inner))
    if abs(turn) < 1e-3 and span > 0:   # jitter that turns (almost) nothing: the biarc across it
        p0, p1 = np.asarray(segs[first - 1].end, float), np.asarray(segs[last].start, float)
        return (starts[first], starts[last],
                biarc(p0, segs[first - 1].end_heading, p1, segs[last].start_heading))
    tries = [max(radius, span / abs(turn))] + ([radius] if span / abs(turn) > radius else [])
    for r in tries:
        joint, _ = fit_corner(segs[:first], segs[last:], r)
        if joint is not None:
            return starts[first] - joint.cut_before, starts[last] + joint.cut_after, list(joint.between)
    return None


def _moved(s: float, where: Sequence[tuple]) -> float:
    """Station ``s`` of a chain on the chain with regions replaced (``where`` of
    :func:`dxfturn.geom.joints.replaced`)."""
    shift = 0.0
    for lo, hi, nlo, nhi in where:
        if s <= lo:
            return s + shift
        if s < hi:
            return nlo + (s - lo) * (nhi - nlo) / max(hi - lo, 1e-12)
        shift = nhi - hi
    return s + shift


def _end_station(g: Guideline, junction: float, past: float) -> tuple[float, bool]:
    """Where a push-back along ``g`` stops: ``past`` beyond the end of the turn after
    ``junction`` on the first straight long enough (collinear pieces end to end, as a
    straight split at junctions is, count as one); else the path's end (False)."""
    run_start = None
    for i, seg in enumerate(g.segments):
        a = float(g.starts[i])
        b = a + seg.length
        straight = isinstance(seg, Line)
        if straight and run_start is not None:
            prev = g.segments[i - 1]
            if not (isinstance(prev, Line) and abs(math.remainder(seg.start_heading - prev.end_heading,
                                                                     2 * math.pi)) < 1e-9
                    and float(np.hypot(*np.subtract(seg.start, prev.end))) < 1e-6):
                run_start = None
        if not straight:
            run_start = None
            continue
        if run_start is None:
            run_start = a
        if b <= junction + 1e-9:
            continue
        # a straight through the junction (no turn) counts from the junction
        begin = max(run_start, junction)
        if b - begin >= past - 1e-9:
            return begin + past, True
    return g.length, False


def taxi_out(net: Network, pushback: Movement, d: float, reach: float) -> Movement | None:
    """The taxi-out from a push-back's end pose: forward, the datum ``d`` ahead of U."""
    g = pushback.guideline
    u_end = g.point(np.array([g.length]))[0]
    # the state the push-back ends on (its path runs from its offset), reversed, and on
    # downstream from there; a drawn line's: the centerline it ends on, the aircraft's way
    if pushback.bounds:
        k = int(np.clip(np.searchsorted(pushback.bounds, pushback.offset + g.length, side="right") - 1,
                        pushback.out, len(pushback.states) - 1))
        back = (pushback.states[k][0], not pushback.states[k][1])
    else:
        # the drawn line's last datum length must lie on a centre line, along it
        heading = float(g.heading(np.array([g.length]))[0]) + math.pi
        back = _facing(net, u_end, heading, reach=0.01, within=1e-4)
        if back is None or net.guideline(back).project(g.point(np.array([g.length - d]))[0])[1] > 0.01:
            return None
    after = _downstream(net, back, reach + d)
    for k in range(len(after), -1, -1):     # as far as it can be driven (the run lists why not further)
        states = [back] + after[:k]
        try:
            g2, bounds2, joints = joined(net, states)
            break
        except Undrivable:
            continue
    else:
        return None
    s_u, off = g2.project(u_end)
    if off > 0.01 or s_u + d >= g2.length:
        return None
    path = g2.slice(s_u + d, g2.length)
    shifted = [b - s_u - d for b in bounds2]
    e0 = net.edges[back[0]]
    mv = Movement("", e0.end if back[1] else e0.start, states, 0, 0, path, 0.0, 0.0, False,
                  not list(net.states.successors(states[-1])),
                  [TAXI_OUT, f"taxi-out from the end of push-back {pushback.id or '?'} ({pushback.stand}): "
                   "forward from its end pose, aligned (steering angle 0)"],
                  role=TAXI_OUT)
    mv.corners = turned(net, states, joints, shifted, 0.0)
    mv.stand, mv.offset, mv.full_length, mv.bounds = pushback.stand, s_u + d, g2.length, list(bounds2)
    return mv


def _facing(net: Network, xy: np.ndarray, heading: float, reach: float = 1.0,
            within: float = math.radians(10.0)) -> tuple[str, bool] | None:
    """The state of the edge passing within ``reach`` of ``xy`` whose direction there is
    within ``within`` of ``heading``; None when there is none."""
    best = None
    for e in net.edges.values():
        s, off = e.guideline.project(xy)
        if off > reach:
            continue
        h = float(e.guideline.heading(np.array([s]))[0])
        for forward, way in ((True, h), (False, h + math.pi)):
            turn = abs(math.remainder(way - heading, 2.0 * math.pi))
            if turn <= within and (best is None or off < best[0]):
                best = (off, (e.id, forward))
    return None if best is None else best[1]
