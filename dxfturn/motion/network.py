"""Taxiway centerlines as the network they are, and the movements through its junctions.

Real drawings do not hold one polyline per taxi route: centerlines are split where
taxiways meet, a lead-in curve leaves one taxiway tangentially and ends on another's
interior, a side taxiway ends on the main one. This module builds the network and
enumerates what an aircraft can drive through it.

Network (:func:`build`)
    A *node* where a centerline's end lies within ``snap`` of another centerline (its
    end or its interior) and where two centerlines cross; *edges* are the centerlines
    split at the nodes. Ends within ``snap`` of nothing are *dead ends*; every snap
    longer than 1 cm is reported, and so is every end left dangling within 1 m of
    another centerline. Ends snapped to one node are joined as they are (the guided
    point steps over the gap, a few centimetres; the steering law sees only headings).
Drivable
    An aircraft goes from edge to edge through a node when the heading changes by less
    than ``max_kink`` there. A larger change cannot be driven (the aircraft would pivot
    on the spot): it is listed as a *kink* where a designer may have meant a curve.
Movements (:func:`movements`)
    Every drivable pair (in-edge, out-edge) at every node, in both directions of travel,
    except the reverse of the same edge. Each is swept with its real history: extended
    upstream along the straightest drivable path until a start a further 10 datum
    lengths upstream no longer changes the state at the in-edge's start by 1 mm (or to
    a dead end), and downstream until the out-edge's swing-out has decayed (or to a dead
    end). Where the upstream paths differ by more than 1 cm in their effect, each is a
    movement of its own.

The graphs are networkx's (the clusters of touching points, the drivable states, paths
and shortest paths) and the searches shapely's (which centerlines come near an end,
which cross). The splitting itself is exact: stations come from projecting onto the
guidelines' own lines and arcs, and edges are cut from them, because shapely's noding
works on polylines and would lose the arcs the closed-form engine runs on. Metres and
local coordinates; core: no DXF, no click.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import networkx as nx
import numpy as np
import shapely

from dxfturn.errors import DxfturnError
from dxfturn.geom.guideline import Guideline
from dxfturn.geom.nearmiss import NEAR_MISS, end_neighbours, sampled_lines
from dxfturn.geom.vectors import wrap_angle
from dxfturn.motion.kinematics import Motion

if TYPE_CHECKING:
    from collections.abc import Iterable, Sequence
    from dxfturn.model import Route

#: Ends closer than this to another centerline meet it (metres).
SNAP = 0.5
#: Heading changes below this can be driven straight through a node (degrees).
MAX_KINK = 3.0
#: Snaps longer than this are reported (metres).
REPORT_SNAP = 0.01
#: The upstream state has converged when a longer history moves U by less than this (m).
STATE_TOL = 1e-3
#: Upstream histories that change the junction state by more than this are each analysed.
HISTORY_TOL = 0.01


@dataclass
class Edge:
    """One piece of centerline between two nodes.

    Attributes
    ----------
    id : str
        ``E1``, ``E2``, ...
    guideline : Guideline
        As drawn (local metres).
    route : str
        Id of the centerline it comes from; ``handles`` its drawing entities.
    start, end : int
        Node ids at its two ends.
    stations : (float, float)
        Where it lies on its centerline.
    """

    id: str
    guideline: Guideline
    route: str
    handles: list
    layer: str
    start: int
    end: int
    stations: tuple


@dataclass
class Node:
    """A junction (``degree`` >= 2), a crossing or a dead end (``degree`` 1)."""

    id: int
    xy: np.ndarray
    kind: str = "junction"
    degree: int = 0


@dataclass
class Network:
    """The centerline network and its drivable states.

    ``states`` is a networkx DiGraph whose nodes are (edge id, forward) — an edge
    travelled as drawn or backwards — and whose arcs are the drivable passages through
    the nodes (attribute ``node``).
    """

    nodes: dict
    edges: dict
    states: nx.DiGraph
    snaps: list = field(default_factory=list)       # (node id, gap m, route ids)
    kinks: list = field(default_factory=list)       # (node id, in edge, out edge, degrees)
    near_misses: list = field(default_factory=list)  # (xy, gap m, route, other route)
    crossings: int = 0

    def meets(self) -> bool:
        """Some node joins two different centerlines (the drawing is a network)."""
        ends = {}
        for e in self.edges.values():
            for n in (e.start, e.end):
                ends.setdefault(n, set()).add(e.route)
        return any(len(r) > 1 for r in ends.values())

    def counts(self) -> dict:
        dead = sum(1 for n in self.nodes.values() if n.kind == "dead end")
        return {"nodes": len(self.nodes), "edges": len(self.edges),
                "junctions": sum(1 for n in self.nodes.values() if n.degree >= 2 and n.kind != "dead end"),
                "crossings": self.crossings, "dead_ends": dead,
                "snaps": len([s for s in self.snaps if s[1] > REPORT_SNAP]), "kinks": len(self.kinks)}

    # -- travelling -----------------------------------------------------------------
    def guideline(self, state: tuple[str, bool]) -> Guideline:
        e = self.edges[state[0]]
        return e.guideline if state[1] else e.guideline.reversed()

    def heads(self, state: tuple[str, bool]) -> tuple[float, float]:
        """Headings (radians) at the start and the end of a state's travel."""
        g = self.guideline(state)
        return g.segments[0].start_heading, g.segments[-1].end_heading



def _touching(routes: Sequence[Route], snap: float) -> list[tuple[int, float, np.ndarray, str, float]]:
    """Split points of every centerline: (route index, station, point, kind, gap)."""
    guidelines = [r.guideline for r in routes]
    lines = sampled_lines(guidelines)
    tree = shapely.STRtree(lines)
    out = []
    # the one search of the centerlines near an end (dxfturn.geom.nearmiss), read with the
    # network's rules: every centerline within reach counts, a touch within snap, a near
    # miss up to NEAR_MISS inclusive, and a line's own other end is no junction
    closed = [getattr(r, "closed", False) for r in routes]
    for end in end_neighbours(guidelines, closed, max(snap, NEAR_MISS), tree=tree):
        out.append((end.line, end.station, end.point, "end", 0.0))
        for j, st, dist in end.neighbours:
            if dist <= snap:
                out.append((j, st, routes[j].guideline.point(np.array([st]))[0], "touch", dist))
            elif dist <= NEAR_MISS:
                out.append((j, st, end.point, "near", dist))
    # crossings of two centerlines (not at ends)
    for i, j in zip(*tree.query(lines, predicate="crosses")):
        if i >= j:
            continue
        for pt in shapely.get_parts(lines[i].intersection(lines[j])):
            if pt.geom_type != "Point":
                continue
            p = np.array([pt.x, pt.y])
            si, _ = routes[i].guideline.project(p)
            sj, _ = routes[j].guideline.project(p)
            out += [(int(i), si, p, "cross", 0.0), (int(j), sj, p, "cross", 0.0)]
    return out


def build(routes: Sequence[Route], snap: float = SNAP, max_kink: float = MAX_KINK) -> Network:
    """The network of some centerlines (:class:`dxfturn.model.Route`, local metres).

    Parameters
    ----------
    routes : list of Route
    snap : float
        Ends this close to another centerline meet it (metres).
    max_kink : float
        Largest heading change driven straight through a node (degrees).
    """
    if not (snap >= 0 and math.isfinite(snap)) or not (0 < max_kink < 90):
        raise DxfturnError("--snap must be a length >= 0 and --max-kink an angle between 0 and 90 degrees")
    points = _touching(routes, snap)
    # cluster split points into nodes: connected components of "within snap"
    xy = np.array([p[2] for p in points]) if points else np.zeros((0, 2))
    near = nx.Graph()
    near.add_nodes_from(k for k, p in enumerate(points) if p[3] != "near")
    if len(points):
        tree = shapely.STRtree(shapely.points(xy))
        for a, b in zip(*tree.query(shapely.points(xy), predicate="dwithin", distance=max(snap, 1e-6))):
            if a in near and b in near:
                near.add_edge(int(a), int(b))
    groups = {min(c): sorted(c) for c in nx.connected_components(near)}
    nodes, where = {}, {}
    snaps, misses = [], []
    crossings = 0
    for n, members in enumerate(groups.values()):
        kinds = {points[k][3] for k in members}
        pos = np.mean([points[k][2] for k in members], axis=0)
        nodes[n] = Node(n, pos, "crossing" if kinds == {"cross"} else "junction")
        crossings += kinds == {"cross"}
        gap = max([points[k][4] for k in members] + [float(np.max(np.hypot(*(xy[members] - pos).T)))])
        snaps.append((n, gap, sorted({routes[points[k][0]].id for k in members})))
        for k in members:
            where.setdefault(points[k][0], []).append((points[k][1], n))
    for k, p in enumerate(points):
        if p[3] == "near":
            misses.append((p[2], p[4], routes[p[0]].id))
    # edges: each centerline split at its node stations
    edges = {}
    for i, r in enumerate(routes):
        g = r.guideline
        cuts = sorted(where.get(i, []))
        merged = []
        for st, n in cuts:
            if merged and abs(st - merged[-1][0]) < 1e-6:
                continue
            merged.append((st, n))
        if getattr(r, "closed", False) or not merged or merged[0][0] > 1e-6:
            n = len(nodes)
            p = g.point(np.array([0.0]))[0]
            nodes[n] = Node(n, p, "dead end" if not getattr(r, "closed", False) else "junction")
            merged.insert(0, (0.0, n))
        if merged[-1][0] < g.length - 1e-6:
            n = len(nodes)
            nodes[n] = Node(n, g.point(np.array([g.length]))[0], "dead end")
            merged.append((g.length, n))
        for (a, na), (b, nb) in zip(merged[:-1], merged[1:]):
            if b - a < 1e-6:
                continue
            eid = f"E{len(edges) + 1}"
            edges[eid] = Edge(eid, g.slice(a, b), r.id, list(r.handles), r.layer, na, nb, (a, b))
    for e in edges.values():
        nodes[e.start].degree += 1
        nodes[e.end].degree += 1
    for nd in nodes.values():
        if nd.degree == 1 and nd.kind != "crossing":
            nd.kind = "dead end"
    net = Network(nodes, edges, nx.DiGraph(), snaps, [], misses, crossings)
    _link(net, math.radians(max_kink))
    return net


def _link(net: Network, max_kink: float) -> None:
    """The drivable passages between states, and the kinks."""
    by_node = {}
    for e in net.edges.values():
        net.states.add_node((e.id, True), length=e.guideline.length)
        net.states.add_node((e.id, False), length=e.guideline.length)
        by_node.setdefault(e.end, []).append((e.id, True))      # arrives at its end going forward
        by_node.setdefault(e.start, []).append((e.id, False))   # arrives at its start going back
    for n, arriving in by_node.items():
        for a in arriving:
            h_in = net.heads(a)[1]
            turns = []
            for b in arriving:
                if b == a:                       # leaving back along the same edge
                    continue
                out = (b[0], not b[1])          # leave along b's edge the other way
                turn = abs(float(wrap_angle(net.heads(out)[0] - h_in)))
                if turn < max_kink:
                    net.states.add_edge(a, out, node=n, turn=turn)
                else:
                    turns.append((turn, out))
            # an edge that arrives and can go nowhere, though the node has other edges:
            # a corner the designer may have meant as a curve
            if turns and not net.states.out_degree(a):
                turn, out = min(turns)
                if turn < math.radians(135.0):
                    net.kinks.append((n, a[0], out[0], math.degrees(turn)))


# ------------------------------------------------------------------------------------
# movements
# ------------------------------------------------------------------------------------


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
    draw_to : float
        Station up to which its tracks are drawn: the end of its own edges (what follows
        is the next movement's), so that every edge's tracks are drawn once a direction.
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

    def handles(self, net: Network) -> list:
        out = []
        for eid, _ in self.states:
            for h in net.edges[eid].handles:
                if not out or out[-1] != h:
                    out.append(h)
        return out


def chain(net: Network, states: Iterable[tuple[str, bool]]) -> Guideline:
    """The guideline of a path of states, their segments end to end."""
    segs = []
    for s in states:
        segs += net.guideline(s).segments
    return Guideline(segs)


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


def _start_state(states_before: Sequence[tuple[str, bool]], net: Network, d: float) -> float:
    """Steering angle at the end of an upstream path started aligned at its start."""
    if not states_before:
        return 0.0
    g = chain(net, states_before)
    return float(Motion(g, d).beta(np.array([g.length]))[0])


def _history(net: Network, state: tuple[str, bool], d: float) -> tuple[list[tuple[str, bool]], bool]:
    """Upstream states long enough for the state at ``state``'s start to converge."""
    length = 10.0 * d
    for _ in range(8):
        up = _upstream(net, state, length)
        longer = _upstream(net, state, length + 10.0 * d)
        if len(longer) == len(up):              # a dead end: the whole history
            return up[::-1], True
        b0 = _start_state(up[::-1], net, d)
        b1 = _start_state(longer[::-1], net, d)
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

    def add(kind: str, node: int | None, body: list[tuple[str, bool]], into: int, out_i: int) -> None:
        found_h = _histories(net, body[0], d)
        for hist, dead in found_h:
            after = _downstream(net, body[-1], reach - sum(net.states.nodes[s]["length"] for s in body[out_i:]))
            states = hist + body + after
            lengths = [net.states.nodes[s]["length"] for s in states]
            la = sum(lengths[:len(hist)])
            end_dead = not [s for s in net.states.successors(states[-1]) if s not in states]
            check = 0.0 if (dead and not hist) else la
            key = (tuple(states), round(check, 6))
            if key in seen:             # the same path checked from the same station
                seen[key].notes.append(kind)
                continue
            mv = Movement(f"M{len(out) + 1}", node, states, len(hist) + into, len(hist) + out_i, chain(net, states),
                          check, sum(lengths[:len(hist) + out_i]), dead and not hist, end_dead, [kind],
                          draw_to=sum(lengths[:len(hist) + len(body)]))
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
            add("centerline", None, body, 0, 0)
    for a, b, data in net.states.edges(data=True):
        if net.edges[a[0]].route != net.edges[b[0]].route:
            add("junction", data["node"], [a, b], 0, 1)
    return out


def _histories(net: Network, state: tuple[str, bool], d: float) -> list[tuple[list[tuple[str, bool]], bool]]:
    """The upstream histories of ``state`` to analyse: the straightest one, and each other
    first predecessor whose history changes the state at ``state``'s start by > 1 cm."""
    hist, dead = _history(net, state, d)
    found = [(hist, dead)]
    preds = list(net.states.predecessors(state))
    if len(preds) > 1:
        base = _start_state(hist, net, d)
        for p in preds:
            if hist and p == hist[-1]:
                continue
            h2, dead2 = _history(net, p, d)
            h2 = h2 + [p]
            if d * abs(math.sin(_start_state(h2, net, d) - base)) > HISTORY_TOL:
                found.append((h2, dead2))
    return found


def path_movement(net: Network, states: Sequence[tuple[str, bool]], d: float, name: str = "P1") -> Movement:
    """One movement along given states (a ``--path`` or ``--from``/``--to`` route), with
    the history of its first state."""
    hist, dead = _history(net, states[0], d)
    lengths = [net.states.nodes[s]["length"] for s in hist + states]
    la = sum(lengths[:len(hist)])
    end_dead = not list(net.states.successors(states[-1]))
    return Movement(name, None, hist + list(states), len(hist), len(hist) + len(states) - 1,
                    chain(net, hist + list(states)), 0.0 if (dead and not hist) else la, la,
                    dead and not hist, end_dead, ["path"])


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
