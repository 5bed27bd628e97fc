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
    another centerline.
Drivable
    An aircraft goes from edge to edge through a node when the heading changes by less
    than ``max_kink`` there. A larger change, up to :data:`MAX_CORNER`, where one of the
    two lines ends (the in-edge has no other way on, or the out-edge no other way in), is
    a *corner* drawn without an arc (a vertex of one centerline, where the network also
    splits it, or a line ending on another at an angle): a pilot turns there, and the turn analysed
    is the arc tangent to both legs of the radius the aircraft needs
    (:func:`dxfturn.motion.driven.for_radius`, :mod:`dxfturn.rules.corners`). A corner is not made where the
    drawing has its own curve for the same movement (a drivable path from within
    :data:`ALTERNATIVE_REACH` before the corner to within it after). A corner whose arc
    does not fit its legs cannot be driven: it is a *kink*, and what it leaves unchecked
    is said.
Joints
    Consecutive pieces of a path are joined exactly (:mod:`dxfturn.geom.joints`): a
    corner by its arc, a snapped gap by a straight piece where the ends are collinear and
    by a biarc tangent to both otherwise, so that the guided point never steps.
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

if TYPE_CHECKING:
    from collections.abc import Sequence
    from dxfturn.model import Route

#: Ends closer than this to another centerline meet it (metres).
SNAP = 0.5
#: Heading changes below this can be driven straight through a node (degrees).
MAX_KINK = 3.0
#: Heading changes up to this at a node are corners a pilot turns (degrees); a sharper
#: one (two lines meeting at less than 45 degrees) is no movement a drawing means.
MAX_CORNER = 135.0
#: A line's direction at an end is that of its chord over this length (metres): for an arc
#: of 15 m ending tangentially it differs from the tangent by 0.5 deg, and it ignores the
#: centimetre curls that digitised lines often end with.
END_CHORD = 0.25
#: Vertices closer than this are one corner, measured by the change of direction across
#: it (metres).
CORNER_WINDOW = 1.0
#: Vertices of one centerline turning at most FACET_TURN degrees each, the same way, within
#: FACET_SPAN metres of one another are a curve drawn as chords, not corners.
FACET_TURN = 25.0
FACET_SPAN = 12.0
#: At a line's end, ways on that turn this much more than the least turning one are not
#: corners (degrees).
CORNER_CHOICE = 30.0
#: A drawn path between points this far before and after a corner makes the same
#: movement: no corner is analysed there (metres).
ALTERNATIVE_REACH = 150.0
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
    name, name_source : str
        Its centerline's name in the drawing and where it comes from
        (:attr:`dxfturn.model.Route.name`); "" for a centerline dxfturn constructed.
    """

    id: str
    guideline: Guideline
    route: str
    handles: list
    layer: str
    start: int
    end: int
    stations: tuple
    name: str = ""
    name_source: str = ""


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
    kinks: list = field(default_factory=list)       # (node id, in edge, out edge, degrees, why)
    near_misses: list = field(default_factory=list)  # (xy, gap m, route, other route)
    crossings: int = 0
    snap: float = SNAP
    #: corner passages: (node id, in state, out state, degrees)
    corners: list = field(default_factory=list)
    #: for one radius (:func:`for_radius`): the joint of each corner passage that fits
    joints: dict = field(default_factory=dict)
    radius: float | None = None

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
                "junctions": sum(1 for n in self.nodes.values() if n.degree >= 2 and n.kind not in ("dead end", "corner")),
                "crossings": self.crossings, "dead_ends": dead,
                "snaps": len([s for s in self.snaps if s[1] > REPORT_SNAP]), "kinks": len(self.kinks)}

    # -- travelling -----------------------------------------------------------------
    def guideline(self, state: tuple[str, bool]) -> Guideline:
        e = self.edges[state[0]]
        if state[1]:
            return e.guideline
        # travelled backwards: reversed once per edge (an attribute, not a field: the
        # edge's data and its canonical form stay what was drawn)
        back = getattr(e, "_backwards", None)
        if back is None:
            back = e._backwards = e.guideline.reversed()
        return back

    def heads(self, state: tuple[str, bool]) -> tuple[float, float]:
        """Headings (radians) at the start and the end of a state's travel, as drawn over
        its first and last :data:`END_CHORD` (the chord's direction: a curl of a few
        centimetres at an end does not turn the line)."""
        g = self.guideline(state)
        span = min(END_CHORD, g.length)
        p = g.point(np.array([0.0, span, g.length - span, g.length]))
        return math.atan2(*(p[1] - p[0])[::-1]), math.atan2(*(p[3] - p[2])[::-1])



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


def corner_stations(g: Guideline, min_turn: float, window: float = CORNER_WINDOW) -> list[float]:
    """Stations of a centerline's vertices drawn without an arc, read as a designer means
    them: the vertices turning ``min_turn`` or more within ``window`` of one another are
    one corner (at the sharpest
    of them), and it counts only where the direction a ``window`` before it and after it
    differs by ``min_turn`` or more (a curl of centimetres turning back on itself is no
    corner), and not where it is one of the chords of a curve (:data:`FACET_TURN`)."""
    out, group = [], []
    for k in (k for k in g.kinks if abs(k.angle) >= min_turn):
        if group and k.station - group[-1].station > window:
            out.append(group)
            group = []
        group.append(k)
    if group:
        out.append(group)
    turns = []
    for grp in out:
        a = max(grp[0].station - window, 0.0)
        b = min(grp[-1].station + window, g.length)
        turn = float(wrap_angle(g.heading(np.array([b]))[0] - g.heading(np.array([a]))[0]))
        turns.append((max(grp, key=lambda k: abs(k.angle)).station, turn))
    found = []
    for i, (st, turn) in enumerate(turns):
        if abs(turn) < min_turn:
            continue
        # a curve drawn as chords: small turns the same way, vertices a few metres apart;
        # the aircraft follows it as drawn (each vertex is a small kink), not as corners
        facet = abs(turn) <= math.radians(FACET_TURN) and any(
            abs(st2 - st) <= FACET_SPAN and turn * t2 > 0 and abs(t2) <= math.radians(FACET_TURN)
            for j, (st2, t2) in enumerate(turns) if j != i)
        if not facet:
            found.append(st)
    return found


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
    # a vertex drawn without an arc is a corner: split there, so that it is turned as one
    for i, r in enumerate(routes):
        for st in corner_stations(r.guideline, math.radians(max_kink)):
            points.append((i, st, r.guideline.point(np.array([st]))[0], "corner", 0.0))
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
        # a vertex drawn without an arc at a crossing or junction is one of its passages
        kind = "corner" if kinds == {"corner"} else "crossing" if kinds - {"corner"} == {"cross"} else "junction"
        nodes[n] = Node(n, pos, kind)
        crossings += kind == "crossing"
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
            # a piece between two points of one node (ends snapped together) is no edge:
            # a loop of a few centimetres only the snap made
            if b - a < 1e-6 or (na == nb and b - a <= max(snap, 1e-6)):
                continue
            eid = f"E{len(edges) + 1}"
            edges[eid] = Edge(eid, g.slice(a, b), r.id, list(r.handles), r.layer, na, nb, (a, b), *_named(r))
    for e in edges.values():
        nodes[e.start].degree += 1
        nodes[e.end].degree += 1
    for nd in nodes.values():
        if nd.degree == 1 and nd.kind != "crossing":
            nd.kind = "dead end"
    net = Network(nodes, edges, nx.DiGraph(), snaps, [], misses, crossings, snap)
    _link(net, math.radians(max_kink))
    return net


def _named(route: Route) -> tuple[str, str]:
    """A centerline's name and its source, carried onto its edges ("" for one without)."""
    return getattr(route, "name", ""), getattr(route, "name_source", "")


def _link(net: Network, max_kink: float) -> None:
    """The drivable passages between states, and the corners."""
    by_node = {}
    for e in net.edges.values():
        net.states.add_node((e.id, True), length=e.guideline.length)
        net.states.add_node((e.id, False), length=e.guideline.length)
        by_node.setdefault(e.end, []).append((e.id, True))      # arrives at its end going forward
        by_node.setdefault(e.start, []).append((e.id, False))   # arrives at its start going back
    candidates = []
    heads: dict = {}        # each state's headings once: a node's states are paired k by k

    def head(state: tuple, at: int) -> float:
        if state not in heads:
            heads[state] = net.heads(state)
        return heads[state][at]

    for n, arriving in by_node.items():
        for a in arriving:
            h_in = head(a, 1)
            for b in arriving:
                if b == a:                       # leaving back along the same edge
                    continue
                out = (b[0], not b[1])          # leave along b's edge the other way
                turn = abs(float(wrap_angle(head(out, 0) - h_in)))
                if turn < max_kink:
                    net.states.add_edge(a, out, node=n, turn=turn)
                elif turn <= math.radians(MAX_CORNER):
                    candidates.append((n, a, out, turn))
    # a corner only where a line ends at it (the in-edge can go nowhere else, or the
    # out-edge has no other way in) and the drawing has no curve of its own for the turn
    drawn = net.states.copy()
    # of the ways on from a line that ends, only the least turning (and those within
    # CORNER_CHOICE of it: left and right at a T) are turns; a sharper one is the way back
    # along a fork
    least_out, least_in = {}, {}
    for n, a, out, turn in candidates:
        least_out[a] = min(least_out.get(a, math.inf), turn)
        least_in[out] = min(least_in.get(out, math.inf), turn)
    choice = math.radians(CORNER_CHOICE)
    for n, a, out, turn in candidates:
        ends = (drawn.out_degree(a) == 0 and turn <= least_out[a] + choice) or \
            (drawn.in_degree(out) == 0 and turn <= least_in[out] + choice)
        if ends and not _drawn_alternative(drawn, net, a, out):
            net.states.add_edge(a, out, node=n, turn=turn, corner=True)
            net.corners.append((n, a, out, math.degrees(turn)))


def _drawn_alternative(drawn: nx.DiGraph, net: Network, a: tuple, out: tuple) -> bool:
    """A drawn curve for the movement the corner would make: a drivable path (without
    corners) from ``a`` or a state within ALTERNATIVE_REACH upstream of it onto ``out``'s
    centerline within ALTERNATIVE_REACH downstream of the corner."""
    def near(state: tuple, back: bool) -> set:
        found, frontier = {state}, [(state, 0.0)]
        while frontier:
            cur, dist = frontier.pop()
            if dist >= ALTERNATIVE_REACH:
                continue
            for nxt in (drawn.predecessors(cur) if back else drawn.successors(cur)):
                if nxt not in found:
                    found.add(nxt)
                    frontier.append((nxt, dist + drawn.nodes[nxt]["length"]))
        return found

    route = net.edges[out[0]].route
    after = {s for s in near(out, False) if net.edges[s[0]].route == route}
    length = lambda u, v, attr: drawn.nodes[v]["length"]  # noqa: E731
    for start in near(a, True):
        reach = nx.single_source_dijkstra_path_length(drawn, start, cutoff=2.5 * ALTERNATIVE_REACH, weight=length)
        if any(s in after for s in reach if s != start):
            return True
    return False


# the movements live in their own module; their names stay reachable from here
from dxfturn.motion.movements import (Movement, Undrivable, chain, joined, movements,  # noqa: E402,F401
                                      end_node, nearest_state, path_movement, path_states, shortest_states,
                                      start_node)
from dxfturn.motion.driven import corner_fits, for_radius  # noqa: E402,F401
