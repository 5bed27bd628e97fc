"""Movements through a taxiway network: paths of states joined exactly, with their history.

What an aircraft drives through the network of :mod:`dxfturn.motion.network`: every
centerline as drawn, both ways, and every passage from one centerline onto another, each
with the upstream history that sets its state (see that module's docstring). A path of
states becomes one guideline by :func:`joined`: corners take their arcs, snapped gaps
their bridges (:mod:`dxfturn.geom.joints`). Metres and local coordinates; core: no DXF.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import networkx as nx
import numpy as np

from dxfturn.errors import DxfturnError
from dxfturn.geom.guideline import Guideline, slice_chain
from dxfturn.geom.joints import DRIVEN_AS_DRAWN, bridge, fit_corner, replaced
from dxfturn.geom.vectors import wrap_angle
from dxfturn.motion.kinematics import Motion
from dxfturn.motion.network import HISTORY_TOL, MAX_CORNER, STATE_TOL, Network, Node
from dxfturn.remember import ForLast

if TYPE_CHECKING:
    from collections.abc import Iterable, Sequence
    from dxfturn.geom.joints import Joint


@dataclass
class Movement:
    """One drivable movement through a node, with its history.

    Attributes
    ----------
    id : str
    node : int
        The junction node.
    states : list of (edge id, forward)
        The path, upstream history first.
    into, out : int
        Indexes in ``states`` of the in-edge and the out-edge.
    guideline : Guideline
        The chained path.
    check_from : float
        Station from which the movement is checked: the in-edge's start (the history
        before it only sets the state), or 0 from a dead end.
    junction_station : float
        Station of the node on the path.
    start_dead_end, end_dead_end : bool
    notes : list of str
        The kinds of movement (``centerline``, ``junction``, ``path``) and remarks.
    corners : list of (int, Joint)
        The corners drawn without an arc it turns where it is checked: node and joint.
    draw_to : float
        Station up to which its tracks are drawn: the end of its own edges (what follows
        is the next movement's), so that every edge's tracks are drawn once a direction.
    role : str
        What the aircraft does: ``taxi``, ``taxi-in``, ``push-back``, ``taxi-out``,
        ``runway-exit``, ``runway-entry``, ``turn-pad`` or ``u-turn``
        (:mod:`dxfturn.motion.stands`, :func:`dxfturn.motion.roles`).
    stand : str or None
        The stand a stand movement belongs to.
    offset, full_length : float
        Where on the joined path of ``states`` (of length ``full_length``) its guideline
        starts: 0 and None (the whole path) except for a stand's push-back and taxi-out.
    bounds : list of float
        A push-back's: where each state begins on that joined path.
    aligned : bool
        A push-back's: it ends aligned on a straight of the centre line (its taxi-out
        starts there exactly).
    drawn : bool
        A push-back along a drawn push-back line (its states are the lead-in's only).
    """

    id: str
    node: int
    states: list
    into: int
    out: int
    guideline: Guideline
    check_from: float
    junction_station: float
    start_dead_end: bool
    end_dead_end: bool
    notes: list = field(default_factory=list)
    draw_to: float = math.inf
    corners: list = field(default_factory=list)
    role: str = "taxi"
    stand: str | None = None
    offset: float = 0.0
    full_length: float | None = None
    bounds: list = field(default_factory=list)
    aligned: bool = True
    drawn: bool = False

    def handles(self, net: Network) -> list:
        out = []
        for eid, _ in self.states:
            for h in net.edges[eid].handles:
                if not out or out[-1] != h:
                    out.append(h)
        return out


def chain(net: Network, states: Iterable[tuple[str, bool]]) -> Guideline:
    """The guideline of a path of states, joined exactly (see :func:`joined`)."""
    return joined(net, list(states))[0]


#: A gap's bridge runs over at most this many pieces either side of it (a line digitised
#: in centimetre pieces; the bridge's own length is bounded by BRIDGE_RATIO).
BRIDGE_PIECES = 40
#: How a movement's note on a start with no approach begins; the node id follows.
NO_APPROACH = "starts at node"


class Undrivable(DxfturnError):
    """A path whose joints cannot all be made (two corners closer than their arcs)."""


#: The paths last joined (:func:`joined`), for one network's edges. A fleet's aircraft
#: turn the corners at a few radii (4 in the library) and drive the same states from the
#: same junctions (some 70 % of a light fleet's joins on Krakow are asked again); a
#: push-back search's paths, at each type's own tow radius, pass through and are let go
#: first. At most 8,192 paths (some 40 MB) are kept.
_JOINED = ForLast(kept=1 << 13)


def joined(net: Network, states: Sequence[tuple[str, bool]]) -> tuple[Guideline, list[float], list]:
    """The path of ``states`` as one guideline, its pieces joined exactly (:func:`_joined`).

    A join reads the states' pieces (the network's edges), the radius and snap of the
    network and, of its joints, only which of the path's passages are corners whose arc
    fits (each arc is fitted again on this path): with those the same, the path is the
    same, and it is remembered by them (:data:`_JOINED`). The guideline is shared (it is
    never changed once made); the lists are each caller's own. A path that cannot be
    joined raises the same :class:`Undrivable` again.
    """
    states = list(states)
    key = (net.radius, net.snap, tuple(states),
           tuple((a, b) in net.joints for a, b in zip(states[:-1], states[1:])))

    def make() -> tuple | str:
        try:
            return _joined(net, states)
        except Undrivable as exc:
            return str(exc)

    made = _JOINED.get(net.edges, key, make)
    if isinstance(made, str):
        raise Undrivable(made)
    g, bounds, joints = made
    return g, list(bounds), list(joints)


def _joined(net: Network, states: Sequence[tuple[str, bool]]) -> tuple[Guideline, list[float], list]:
    """The path of ``states`` as one guideline, its pieces joined exactly.

    The states' pieces are laid end to end (the *raw* path, stations summed over the
    pieces as drawn). At each corner passage (``net.joints``, see :func:`for_radius`)
    the corner's arc is fitted on this path (its tangent points may lie on any piece
    near the corner, across short edges), and every other joint whose ends do not touch
    gets its bridge (:func:`dxfturn.geom.joints.bridge`); each replaces a stretch of the
    raw path.

    Returns
    -------
    guideline : Guideline
    bounds : list of float
        Station where each state begins (the middle of the joint before it), then the
        guideline's length.
    joints : list of (int, Joint)
        The joints made, each with the index of the state it leads into (the first, for
        one corner made of two drawn ones); ``touch`` where the ends met.

    Raises
    ------
    Undrivable
        When a corner's arc does not fit this path, or two joints overlap.
    """
    raw, marks = [], [0]
    for st in states:
        raw += list(net.guideline(st).segments)
        marks.append(len(raw))
    starts = np.concatenate([[0.0], np.cumsum([sg.length for sg in raw])])
    regions = []                     # (raw from, raw to, pieces between, kind, first boundary, joint)
    for k in range(1, len(states)):
        at = starts[marks[k]]
        before, after = raw[:marks[k]], raw[marks[k]:]
        joint = _joint_at(net, states[k - 1], states[k], before, after)
        region = _region(joint, before, after, at, k)
        # a corner's arc takes in a snapped gap's bridge it overlaps (the arc is tangent to
        # the pieces it starts and ends on; the gap lies in what it replaces); two corners
        # whose arcs overlap are one turn, fitted from before the first to after the second
        while region is not None and regions and region[0] < regions[-1][1] - 1e-9:
            last = regions[-1]
            if joint.kind != "corner" and joint.cut_before > 0:
                # a bridge reaching back into the joint before it: bridged ahead instead
                joint = bridge(before[-1].end, before[-1].end_heading, after[:BRIDGE_PIECES])
                region = _region(joint, before, after, at, k)
            elif joint.kind != "corner":     # already inside the corner or bridge before it
                region = None
            elif joint.kind == "corner" and last[3] != "corner":
                # a snapped gap's bridge running into a corner's arc: bridged short of the arc
                # (or taken in whole when the arc starts before the gap)
                regions.pop()
                k_b = last[4]
                at_b = starts[marks[k_b]]
                short = slice_chain(raw, starts, at_b, region[0]) if region[0] > at_b + 1e-9 else []
                if short:
                    end = raw[marks[k_b] - 1]
                    regions.append(_region(bridge(end.end, end.end_heading, short), raw[:marks[k_b]], short,
                                           at_b, k_b))
            elif joint.kind == "corner" and joint.turn * last[5].turn < 0:
                raise Undrivable(f"the corners at both ends of edge {states[k - 1][0]} turn opposite ways "
                                 "and their arcs overlap: no pair of arcs fits between them")
            elif joint.kind == "corner":
                k0 = last[4]
                joint, why = fit_corner(raw[:marks[k0]], after, net.radius, 0.0)
                if joint is not None and abs(joint.turn) > math.radians(MAX_CORNER):
                    joint, why = None, (f"together they turn {abs(math.degrees(joint.turn)):.0f} deg, more than "
                                        f"a corner ({MAX_CORNER:.0f} deg)")
                if joint is None:
                    raise Undrivable(f"the corners at both ends of edge {states[k - 1][0]} are one turn, and "
                                     f"it cannot be made: {why}")
                regions.pop()
                region = _region(joint, raw[:marks[k0]], after, at, k0, start=starts[marks[k0]])
        if region is not None:
            regions.append(region)
    return _assembled(raw, starts, marks, regions)


def _joint_at(net: Network, prev: tuple[str, bool], cur: tuple[str, bool], before: Sequence,
              after: Sequence) -> Joint:
    """The joint between two states of a path: the corner's arc fitted on this path (a
    small corner that does not fit is driven as drawn), or the bridge of their gap."""
    if (prev, cur) in net.joints:
        joint, why = fit_corner(before, after, net.radius, net.snap)
        drawn_turn = abs(float(wrap_angle(after[0].start_heading - before[-1].end_heading)))
        if joint is None and drawn_turn > DRIVEN_AS_DRAWN:
            raise Undrivable(f"the corner between edges {prev[0]} and {cur[0]}: {why}")
        if joint is not None:
            return joint
    return bridge(before[-1].end, before[-1].end_heading, after[:BRIDGE_PIECES], before[-BRIDGE_PIECES:])


def _assembled(raw: Sequence, starts: np.ndarray, marks: Sequence[int],
               regions: Sequence[tuple]) -> tuple[Guideline, list[float], list]:
    """The raw path with each region replaced by its pieces: (guideline, bounds, joints),
    as :func:`joined` returns them."""
    segs, mids = replaced(raw, starts, regions)
    g = Guideline(segs)
    bounds = [0.0] + [_mapped(starts[marks[k]], mids) for k in range(1, len(marks) - 1)] + [g.length]
    return g, bounds, [(r[4], r[5]) for r in regions]


def _region(joint: Joint, before: Sequence, after: Sequence, at: float, k: int,
            start: float | None = None) -> tuple:
    """The stretch of the raw path a joint replaces: (from, to, pieces between, kind, the
    boundary it starts at, the joint). ``at`` is the raw station of the end of ``after``'s first
    boundary and ``start`` that of ``before``'s end (the same, unless the joint spans
    several states)."""
    start = at if start is None else start
    between = list(joint.between)
    # a tangent point in the gap beyond a snapped end: that piece runs on to it
    if joint.cut_before < 0:
        last = before[-1]
        between.insert(0, last.sub(last.length, last.length - joint.cut_before))
    if joint.cut_after < 0:
        between.append(after[0].sub(joint.cut_after, 0.0))
    return (start - max(joint.cut_before, 0.0), at + max(joint.cut_after, 0.0), between, joint.kind, k, joint)


def _mapped(at: float, mids: Sequence[tuple]) -> float:
    """Station on the joined path of the raw station ``at``: the middle of the joint that
    replaced it, or ``at`` less what the joints before it took out."""
    shift = 0.0
    for lo, hi, new0, new1 in mids:
        if lo - 1e-9 <= at <= hi + 1e-9:
            return (new0 + new1) / 2.0
        if hi <= at:
            shift += (hi - lo) - (new1 - new0)
    return at - shift


def _walk(net: Network, state: tuple[str, bool], length: float, back: bool) -> list[tuple[str, bool]]:
    """States along the straightest drivable path from ``state``, about ``length`` long
    (fewer at a dead end), nearest first: before it (``back``) or after it."""
    out, cur, total = [], state, 0.0
    seen = {state}
    while total < length:
        nxt = [p for p in (net.states.predecessors(cur) if back else net.states.successors(cur)) if p not in seen]
        if not nxt:
            break
        here = cur
        cur = min(nxt, key=lambda p: net.states.edges[(p, here) if back else (here, p)]["turn"])
        out.append(cur)
        seen.add(cur)
        total += net.states.nodes[cur]["length"]
    return out


def _upstream(net: Network, state: tuple[str, bool], length: float) -> list[tuple[str, bool]]:
    return _walk(net, state, length, back=True)


def _downstream(net: Network, state: tuple[str, bool], length: float) -> list[tuple[str, bool]]:
    return _walk(net, state, length, back=False)


def _start_state(states_before: Sequence[tuple[str, bool]], net: Network, d: float,
                 memo: dict | None = None) -> float:
    """Steering angle at the end of an upstream path started aligned at its start
    (remembered in ``memo``, one network's and datum's, when given)."""
    if not states_before:
        return 0.0
    key = ("state", tuple(states_before))
    if memo is not None and key in memo:
        return memo[key]
    try:
        g = chain(net, states_before)
        beta = Motion(g, d).end_beta()
    except Undrivable:
        beta = 0.0
    if memo is not None:
        memo[key] = beta
    return beta


def _history(net: Network, state: tuple[str, bool], d: float,
             memo: dict | None = None) -> tuple[list[tuple[str, bool]], bool]:
    """Upstream states long enough for the state at ``state``'s start to converge
    (``memo``: see :func:`_start_state`)."""
    length = 10.0 * d
    for _ in range(8):
        up = _upstream(net, state, length)
        longer = _upstream(net, state, length + 10.0 * d)
        if len(longer) == len(up):              # a dead end: the whole history
            return up[::-1], True
        b0 = _start_state(up[::-1], net, d, memo)
        b1 = _start_state(longer[::-1], net, d, memo)
        if d * abs(math.sin(b1 - b0)) < STATE_TOL:
            return up[::-1], False
        length *= 2.0
    return up[::-1], False


def movements(net: Network, d: float, reach: float | None = None) -> list[Movement]:
    """The movements that cover the network (see the module docstring).

    Two kinds: every centerline as drawn, travelled both ways with the history of its
    straightest approach (this checks every edge with a real approach, and draws each
    edge's full-length tracks once per direction); and every drivable passage from one
    centerline onto another (the junction movements), with their histories.

    Parameters
    ----------
    d : float
        The aircraft's datum length (sets how long histories must be).
    reach : float, optional
        How far past the out-edge's start a movement is followed at least; default 30 d
        (a curve's swing-out decays well within it; the sweep's curve table says where).
    """
    reach = 30.0 * d if reach is None else reach
    out, seen = [], {}
    memo: dict = {}     # the histories and start states: a state starts many movements

    def add(kind: str, node: int | None, body: list[tuple[str, bool]], into: int, out_i: int) -> None:
        found_h = _histories(net, body[0], d, memo)
        for hist, dead in found_h:
            after = _downstream(net, body[-1], reach - sum(net.states.nodes[s]["length"] for s in body[out_i:]))
            states = hist + body + after
            try:
                g, bounds, joints = joined(net, states)
            except Undrivable as exc:
                if (node, states[0][0], states[-1][0]) not in {k[:3] for k in net.kinks}:
                    net.kinks.append((node, states[0][0], states[-1][0], 0.0, str(exc)))
                continue
            check = 0.0 if (dead and not hist) else bounds[len(hist)]
            end_dead = not [s for s in net.states.successors(states[-1]) if s not in states]
            key = (tuple(states), round(check, 6))
            if key in seen:             # the same path checked from the same station
                seen[key].notes.append(kind)
                continue
            mv = Movement(f"M{len(out) + 1}", node, states, len(hist) + into, len(hist) + out_i, g,
                          check, bounds[len(hist) + out_i], dead and not hist, end_dead, [kind],
                          draw_to=bounds[len(hist) + len(body)])
            mv.corners = turned(net, states, joints, bounds, check)
            mv.notes += _remarks(net, states[0], mv.corners, dead and not hist)
            if len(found_h) > 1:
                mv.notes.append("one of several upstream paths that change the state at the junction by more "
                                f"than {HISTORY_TOL * 100:g} cm" if hist is not found_h[0][0] else
                                "the straightest of several upstream paths")
            seen[key] = mv
            out.append(mv)

    by_route = {}
    for e in net.edges.values():
        by_route.setdefault(e.route, []).append(e)
    for rid, edges in by_route.items():
        edges.sort(key=lambda e: e.stations[0])
        for forward in (True, False):
            body = [(e.id, forward) for e in (edges if forward else edges[::-1])]
            # a centerline is driven as one movement between the corners it cannot turn
            runs = [[body[0]]]
            for prev, cur in zip(body[:-1], body[1:]):
                if net.states.has_edge(prev, cur):
                    runs[-1].append(cur)
                else:
                    runs.append([cur])
            for run in runs:
                add("centerline", None, run, 0, 0)
    for a, b, data in net.states.edges(data=True):
        if net.edges[a[0]].route != net.edges[b[0]].route:
            add("junction", data["node"], [a, b], 0, 1)
    return out


def start_node(net: Network, state: tuple[str, bool]) -> Node:
    """The node a state leaves from."""
    e = net.edges[state[0]]
    return net.nodes[e.start if state[1] else e.end]


def end_node(net: Network, state: tuple[str, bool]) -> int:
    """The id of the node a state arrives at."""
    e = net.edges[state[0]]
    return e.end if state[1] else e.start


def _remarks(net: Network, first_state: tuple[str, bool], corners: Sequence[tuple[int | None, Joint]],
             put_down: bool) -> list[str]:
    """What a designer reads about a movement's path: where it starts with no approach,
    the corners it turns (:func:`turned`; drawing defects, with the radius analysed)."""
    out = []
    first = start_node(net, first_state)
    if put_down and first.kind != "dead end":
        unfit = sorted({k[0] for k in net.kinks if k[2] == first_state[0] and k[0] is not None})
        why = (f"its approach through the corner at node {', '.join(map(str, unfit))} cannot be turned (the "
               "run says why)" if unfit else "no drawn path or corner leads into it")
        # the node's coordinates are the drawing's: the pipeline adds them (see NO_APPROACH)
        out.append(f"{NO_APPROACH} {first.id} with no approach: {why}, so the aircraft is put down aligned there")
    for n, j in corners:
        out.append(f"turns at node {n}, a corner drawn without an arc, as an R {j.radius:.1f} m arc "
                   f"({abs(math.degrees(j.turn)):.0f} deg)")
    return out


def turned(net: Network, states: Sequence[tuple[str, bool]], joints: Sequence, bounds: Sequence[float],
           check: float) -> list[tuple[int | None, Joint]]:
    """The corners a path turns from station ``check`` on: (node, joint) each."""
    corners = {(p, c): n for n, p, c, _ in net.corners}
    return [(corners.get((states[k - 1], states[k])), j) for k, j in joints
            if j.kind == "corner" and bounds[k] >= check - 1e-6]


def _histories(net: Network, state: tuple[str, bool], d: float,
               memo: dict | None = None) -> list[tuple[list[tuple[str, bool]], bool]]:
    """The upstream histories of ``state`` to analyse: the straightest one, and each other
    first predecessor whose history changes the state at ``state``'s start by > 1 cm
    (``memo``: see :func:`_start_state`; the lists it returns are not to be changed)."""
    key = ("histories", state)
    if memo is not None and key in memo:
        return memo[key]
    hist, dead = _history(net, state, d, memo)
    found = [(hist, dead)]
    preds = list(net.states.predecessors(state))
    if len(preds) > 1:
        base = _start_state(hist, net, d, memo)
        for p in preds:
            if hist and p == hist[-1]:
                continue
            h2, dead2 = _history(net, p, d, memo)
            h2 = h2 + [p]
            if d * abs(math.sin(_start_state(h2, net, d, memo) - base)) > HISTORY_TOL:
                found.append((h2, dead2))
    if memo is not None:
        memo[key] = found
    return found


def path_movement(net: Network, states: Sequence[tuple[str, bool]], d: float, name: str = "P1") -> Movement:
    """One movement along given states (a ``--path`` or ``--from``/``--to`` route), with
    the history of its first state."""
    hist, dead = _history(net, states[0], d)
    path = hist + list(states)
    try:
        g, bounds, joints = joined(net, path)
    except Undrivable as exc:
        raise DxfturnError(f"the path cannot be driven: {exc}") from None
    la = bounds[len(hist)]
    end_dead = not list(net.states.successors(states[-1]))
    check = 0.0 if (dead and not hist) else la
    mv = Movement(name, None, path, len(hist), len(path) - 1, g, check, la, dead and not hist, end_dead, ["path"])
    mv.corners = turned(net, path, joints, bounds, check)
    mv.notes += _remarks(net, path[0], mv.corners, dead and not hist)
    return mv


def path_states(net: Network, handles: Sequence[str]) -> list:
    """The shortest drivable states through the entities with these handles, in that
    order (each leg the shortest drivable path on to the next entity's edges)."""
    wanted = [str(h).upper() for h in handles]
    cand = [{(e.id, fw) for e in net.edges.values() if h in [x.upper() for x in e.handles] for fw in (True, False)}
            for h in wanted]
    missing = [h for h, c in zip(wanted, cand) if not c]
    if missing:
        raise DxfturnError(f"--path: no centerline entity with handle {', '.join(missing)}")

    def length(states: Sequence[tuple[str, bool]]) -> float:
        return sum(net.states.nodes[s]["length"] for s in states)

    best = None
    for start in cand[0]:
        states = [start]
        for nxt in cand[1:]:
            if states[-1] in nxt:
                continue
            legs = []
            for goal in nxt:
                try:
                    legs.append(nx.shortest_path(net.states, states[-1], goal,
                                                 weight=lambda u, v, a: net.states.nodes[v]["length"]))
                except nx.NetworkXNoPath:
                    pass
            if not legs:
                states = None
                break
            states += min(legs, key=length)[1:]
        if states is not None and (best is None or length(states) < length(best)):
            best = states
    if best is None:
        raise DxfturnError(f"--path {','.join(handles)}: no drivable path through those entities in that order "
                           "(check the kinks and gaps the network report lists)")
    return best


def nearest_state(net: Network, xy: Sequence[float] | np.ndarray) -> tuple:
    """The state (forward) of the edge nearest a point, and the station on it."""
    p = np.asarray(xy, float)
    best = min(net.edges.values(), key=lambda e: e.guideline.project(p)[1])
    return (best.id, True), best.guideline.project(p)[0]


def shortest_states(net: Network, a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray) -> list:
    """The shortest drivable path of states from the point ``a`` to the point ``b``."""
    (ea, _), _ = nearest_state(net, a)
    (eb, _), _ = nearest_state(net, b)
    best = None
    for fa in (True, False):
        for fb in (True, False):
            try:
                p = nx.shortest_path(net.states, (ea, fa), (eb, fb),
                                     weight=lambda u, v, attr: net.states.nodes[v]["length"])
            except nx.NetworkXNoPath:
                continue
            length = sum(net.states.nodes[s]["length"] for s in p)
            if best is None or length < best[0]:
                best = (length, p)
    if best is None:
        raise DxfturnError("--from/--to: no drivable path between those points")
    return best[1]
