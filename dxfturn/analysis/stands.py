"""Which dead ends of a network are stands, and how aircraft leave them.

A dead end is a stand end when a stand position read from the drawing lies within the
stand's depth (the aircraft's length) of it, or a building does (:func:`stand_at`, the
rule the contexts use too). It is nose-in, and aircraft leave it by push-back
(:mod:`dxfturn.motion.stands`), unless the stand is drawn drive-through or power-out
departures are asked for (``--stand-departure power-out``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import shapely

from dxfturn.analysis.settings import stand_at
from dxfturn.geom.guideline import Guideline
from dxfturn.geom.segments import Line
from dxfturn.model import Route
from dxfturn.motion.network import end_node, start_node
from dxfturn.motion.roles import PUSH_BACK
from dxfturn.motion.stands import StandEnd, _lead_ins

if TYPE_CHECKING:
    from collections.abc import Sequence
    from dxfturn.analysis.settings import ContextSites
    from dxfturn.model import Stand
    from dxfturn.motion.network import Network

#: A centerline ending (or passing) within this of a stand position is its own lead-in
#: (metres): the stop position is the lead-in's end, drawn to a few metres at most.
AT_STAND = 3.0
#: How far back along its parked heading a stand's constructed lead-in looks for a
#: centerline to leave from (metres).
LEAD_IN_REACH = 150.0

#: The ways aircraft may leave a nose-in stand (``--stand-departure``).
DEPARTURES = ("push-back", "power-out")


def stand_ends(net: Network, sites: ContextSites | None, depth: float, departure: str = PUSH_BACK,
               pushback: Sequence[Route] = (), d: float = 0.0) -> dict:
    """Node -> :class:`dxfturn.motion.stands.StandEnd` of every dead end that is a stand.

    A drawn push-back line (``pushback``) is the main gear's path from its parked
    position, a datum length ``d`` behind the stop: it belongs to the stand whose parked
    position (or stop) is within :data:`AT_STAND` of one of its ends, and is travelled
    from that end (from ``d`` along it when it starts at the stop).
    """
    out = {}
    if sites is None:
        return out
    for node in net.nodes.values():
        if node.kind != "dead end":
            continue
        hit = stand_at(np.asarray(node.xy, float), sites.stands, sites.buildings, depth)
        if hit is None:
            continue
        _, label, stand, _ = hit
        through = stand is not None and getattr(stand, "kind", "nose-in") == "drive-through"
        line = _drawn_line(net, node.id, pushback, d)
        out[node.id] = StandEnd(node.id, label, "power-out" if through or departure == "power-out" else PUSH_BACK,
                                line)
    return out


def _drawn_line(net: Network, node: int, lines: Sequence[Route], d: float) -> Guideline | None:
    """The drawn push-back line of the stand at dead end ``node``, oriented from the
    stand, starting at the main gear's parked position; None without one."""
    stop = np.asarray(net.nodes[node].xy, float)
    leads = _lead_ins(net, node)
    parked = stop
    if leads:
        g = net.guideline(leads[0][0])
        parked = g.point(np.array([min(d, g.length)]))[0]
    for r in lines:
        g = r.guideline
        for line in (g, g.reversed()):
            start = line.point(np.array([0.0]))[0]
            if float(np.hypot(*(start - parked))) <= AT_STAND:
                return line
            if float(np.hypot(*(start - stop))) <= AT_STAND and line.length > d:
                return line.slice(d, line.length)
    return None


def constructed_lead_ins(routes: Sequence[Route], stands: Sequence[Stand]) -> tuple[list[Route], list[str]]:
    """A lead-in for each stand that has none drawn: a straight from the first
    centerline met going back along its parked heading (within :data:`LEAD_IN_REACH`)
    to the stand position.

    A stand has its own lead-in when a centerline ends within :data:`AT_STAND` of it;
    one a centerline passes within that distance is drawn drive-through (the aircraft
    goes on along it); one without a heading gets none. This reads the stands of a
    drawing that marks several positions on one lead-in (MARS stands, side by side) or
    none at all the way a designer means them: each stand is entered along its heading.

    Returns
    -------
    routes : list of Route
        The constructed lead-ins (ids ``S1``...; the stand's handle and layer), in the
        direction of the taxi-in.
    notes : list of str
        One per stand left without one, saying why.
    """
    lines = [shapely.LineString(r.guideline.point(r.guideline.drawing_stations(1.0))) for r in routes]
    ends = np.array([r.guideline.point(np.array([s]))[0] for r in routes for s in (0.0, r.guideline.length)]
                    ).reshape(-1, 2)
    out, notes = [], []
    for st in stands:
        p = np.array([st.x, st.y], float)
        if len(ends) and float(np.min(np.hypot(*(ends - p).T))) <= AT_STAND:
            continue
        if any(shapely.distance(ln, shapely.Point(p)) <= AT_STAND for ln in lines):
            continue
        heading = st.direction     # the reader's, whichever way the drawing gave it
        if heading is None:
            notes.append(f"stand {st.name}: no centerline ends at it and its parked heading is not given: "
                         "no movement is made there")
            continue
        back = p - LEAD_IN_REACH * np.array([math.cos(heading), math.sin(heading)])
        ray = shapely.LineString([p, back])
        hits = [shapely.intersection(ray, ln) for ln in lines]
        pts = [np.asarray(pt.coords[0]) for h in hits if not h.is_empty
               for pt in getattr(h, "geoms", [h]) if pt.geom_type == "Point"]
        if not pts:
            notes.append(f"stand {st.name}: no centerline ends at it, and none lies within "
                         f"{LEAD_IN_REACH:.0f} m behind it along its parked heading: no movement is made there")
            continue
        start = min(pts, key=lambda q: float(np.hypot(*(q - p))))
        r = Route(id=f"S{len(out) + 1}", handle=st.handle, handles=[st.handle], layer=st.layer,
                  guideline=Guideline([Line(tuple(map(float, start)), tuple(map(float, p)))]),
                  warnings=[f"lead-in constructed for stand {st.name}: no centerline ends at it, so a straight "
                            f"along its parked heading from the centerline {float(np.hypot(*(start - p))):.1f} m "
                            "behind it is taken"])
        out.append(r)
    return out, notes


@dataclass(frozen=True)
class StandInfo:
    """One stand and the movements made there (the report's stand listing).

    Attributes
    ----------
    stand : Stand
    node : int or None
        The dead end of its lead-in, when it has one.
    lead_in : tuple of str
        The edges of its lead-in, from the stand towards the taxilane.
    constructed : bool
        Whether that lead-in was constructed (no centerline ends at the stand).
    departure : str
        ``"push-back"``, ``"power-out"``, ``"drive-through"`` (a centerline passes it) or
        ``"none"``.
    movements : dict
        Role -> the ids of its movements (``taxi-in``, ``push-back``, ``taxi-out``; the
        forward departures of a power-out or drive-through stand under ``taxi``).
    note : str
    """

    stand: Stand
    node: int | None
    lead_in: tuple
    constructed: bool
    departure: str
    movements: dict
    note: str = ""


def stand_listing(net: Network, stands: Sequence[Stand], ends: dict, routes: Sequence[Route],
                  depth: float) -> list[StandInfo]:
    """Every stand read, with its lead-in and the movements made there.

    A stand belongs to the stand end (:func:`stand_ends`) nearest it within ``depth``
    (several stands may share one lead-in: MARS positions); else, when a centerline
    passes within :data:`AT_STAND` of it, it is drawn drive-through; else nothing is
    made there and the note says why.
    """
    pos = {n: np.asarray(net.nodes[n].xy, float) for n in ends}
    out, drawn = [], None
    for st in stands:
        p = np.array([st.x, st.y], float)
        near = sorted((float(np.hypot(*(xy - p))), n) for n, xy in pos.items())
        if near and near[0][0] <= depth:
            node = near[0][1]
            end = ends[node]
            leads = [s for path in _lead_ins(net, node) for s in path]
            made = any(net.edges[e].route.startswith("S") for e, _ in leads[:1])
            mvs = {}
            for r in routes:
                mv = r.movement
                if mv is None:
                    continue
                arrives = mv.role == "taxi-in" and end_node(net, mv.states[-1]) == node
                own = mv.stand == end.label and mv.role in ("push-back", "taxi-out")
                leaves = mv.role != "push-back" and end.departure != PUSH_BACK and start_node(net, mv.states[0]).id == node
                if arrives or own or leaves:
                    mvs.setdefault(mv.role if not leaves else "taxi", []).append(mv.id)
            note = ""
            if near[0][0] > AT_STAND and not made and end.label == f"stand {st.name}":
                note = (f"its lead-in ends {near[0][0]:.1f} m from its position: the aircraft is taken to "
                        "stop at the lead-in's end")
            elif near[0][0] > AT_STAND and not made:
                note = (f"no lead-in of its own: it takes that of {end.label}, whose lead-in ends "
                        f"{near[0][0]:.1f} m from it")
            elif made:
                note = "no centerline ends at it: its lead-in is constructed along its parked heading"
            out.append(StandInfo(st, node, tuple(e for e, _ in leads), made, end.departure, mvs, note))
            continue
        if drawn is None:       # every edge through its 1 m drawing stations, once for all stands
            drawn = [(e.id, e.guideline.point(e.guideline.drawing_stations(1.0))) for e in net.edges.values()]
        passing = [e for e, xy in drawn if float(np.min(np.hypot(*(xy - p).T))) <= AT_STAND]
        if passing:
            mvs = {}
            for r in routes:
                if r.movement is not None and passing[0] in {e for e, _ in r.movement.states}:
                    mvs.setdefault(r.movement.role, []).append(r.movement.id)
            out.append(StandInfo(st, None, tuple(passing), False, "drive-through", mvs,
                                 f"a centerline passes it ({passing[0]}): drawn drive-through, entered and left "
                                 "forward along it"))
            continue
        why = ("its parked heading is not given" if st.direction is None else
               f"no centerline lies within {LEAD_IN_REACH:.0f} m behind it along its parked heading")
        out.append(StandInfo(st, None, (), False, "none", {},
                             f"no centerline ends at it or passes it, and no lead-in could be constructed: {why}"))
    return out
