"""Near misses: the centerlines that come near the ends of centerlines.

One search serves the reader's near misses of the pieces as drawn
(:func:`dxfturn.io.read.routes.near_misses`) and the network's touches and near misses
(:func:`dxfturn.motion.network.build`): :func:`end_neighbours` gives, for each end of an
open centerline, every centerline whose sampled polyline comes within a reach of it,
with the station on it nearest the end and the distance. The two users read it with
different rules, kept as they were (see :func:`nearest_misses` and the network):

* the reader lists, per end, only the nearest centerline closer than the limit, counts
  the line's own other end (a loop drawn almost closed) and, with ``joined`` 0, lists
  ends that touch another piece as gap 0 (pieces meet at junctions);
* the network keeps every centerline within reach: a touch within its snap, a near miss
  up to NEAR_MISS inclusive; a line's own other end is no junction.

Local metres; guidelines only (no DXF).
"""
from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import numpy as np
import shapely

from dxfturn.geom.guideline import Guideline

#: Ends of two centerlines closer than this that are not joined are listed (metres).
NEAR_MISS = 1.0


class Neighbour(NamedTuple):
    """A centerline near an end: its index, the station on it nearest the end, the distance."""

    other: int
    station: float
    gap: float


class End(NamedTuple):
    """An end of an open centerline and the centerlines near it, in the spatial index's order."""

    line: int
    station: float
    point: np.ndarray
    neighbours: list


def sampled_lines(guidelines: Sequence[Guideline]) -> list:
    """The guidelines as polylines through their drawing stations (1 m), for the spatial index."""
    return [shapely.LineString(g.point(g.drawing_stations(1.0))) for g in guidelines]


def end_neighbours(guidelines: Sequence[Guideline], closed: Sequence[bool], reach: float,
                   own_ends: bool = False, tree: shapely.STRtree | None = None) -> list[End]:
    """The centerlines near each end of every open centerline.

    Parameters
    ----------
    guidelines : sequence of Guideline
        Local metres.
    closed : sequence of bool
        Per guideline: a closed one has no ends to search from (it is still searched).
    reach : float
        Candidates are the centerlines whose sampled polyline comes within ``reach`` of
        the end (metres); their distance is measured on the guideline itself, so it may
        be a little over ``reach``: callers compare it with their own limits.
    own_ends : bool
        Count a centerline's own other end as a neighbour (station there, gap the
        straight distance between its ends) when the line is within reach; otherwise a
        centerline is never its own neighbour.
    tree : shapely.STRtree, optional
        The index of :func:`sampled_lines` of ``guidelines``, when the caller has it.

    Returns
    -------
    list of End
        Per open centerline in order, its start then its end.
    """
    if tree is None:
        tree = shapely.STRtree(sampled_lines(guidelines))
    out, asked = [], []       # asked: (neighbour, end point) to project, by their place in found
    for i, g in enumerate(guidelines):
        if closed[i]:
            continue
        ends = g.point(np.array([0.0, g.length]))
        for k, (station, p) in enumerate(zip((0.0, g.length), ends)):
            found: list = []
            for j in tree.query(shapely.Point(p).buffer(reach)):
                j = int(j)
                if j != i:
                    found.append(len(asked))
                    asked.append((j, p))
                elif own_ends:
                    found.append(Neighbour(j, (g.length, 0.0)[k], float(math.hypot(*(p - ends[1 - k])))))
            out.append(End(i, station, p, found))
    # every end near a centerline projected onto it at once (the same numbers one by one)
    got: list = [None] * len(asked)
    by_line: dict = {}
    for n, (j, _) in enumerate(asked):
        by_line.setdefault(j, []).append(n)
    for j, ns in by_line.items():
        st, dist = guidelines[j].project_many(np.array([asked[n][1] for n in ns]))
        for n, a, b in zip(ns, st.tolist(), dist.tolist()):
            got[n] = Neighbour(j, a, b)
    for end in out:
        end.neighbours[:] = [got[x] if isinstance(x, int) else x for x in end.neighbours]
    return out


def nearest_misses(guidelines: Sequence[Guideline], closed: Sequence[bool], joined: float = 0.0,
                   limit: float = NEAR_MISS) -> list[tuple[int, np.ndarray, int, float]]:
    """Per end, the nearest centerline closer than ``limit`` that is not joined to it.

    An end is joined to what lies within ``joined`` of it. A centerline's own other end
    counts (a loop drawn almost closed) but only when further than ``joined``; with
    ``joined`` 0, an end touching another centerline is listed with its gap (0 or
    nearly), since the pieces as drawn meet at junctions. Ties go to the first found.

    Returns
    -------
    list of (int, numpy.ndarray, int, float)
        ``(line, end point, nearest other line, gap)``, per open line its start then
        its end, local metres.
    """
    out = []
    for end in end_neighbours(guidelines, closed, limit, own_ends=True):
        best = None
        for nb in end.neighbours:
            dist = nb.gap
            if joined < dist < limit or (joined == 0.0 and dist < limit and nb.other != end.line):
                if best is None or dist < best[0]:
                    best = (dist, nb.other)
        if best is not None:
            out.append((end.line, end.point, best[1], best[0]))
    return out
