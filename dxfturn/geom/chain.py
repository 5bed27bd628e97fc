"""Chaining pieces end to end: clustering end points, chains, joints and their gaps.

Pure plane geometry in local metres (numpy and :mod:`dxfturn.geom.segments`, no DXF):

* :func:`cluster_points` numbers the points that lie within a tolerance of each other;
* :func:`chain_pieces` joins pieces given by their end points into chains. At a
  branch point (three or more piece ends within the tolerance) every chain ends; a
  route is never continued through a junction by guessing which branch was meant. A
  chain runs in the direction of its earliest-drawn piece;
* :func:`join_parts` concatenates oriented segment lists, closing the small gaps at
  their joints (:func:`close_gap`), and :func:`orient_sequence` orients consecutive
  boundary edges so that each starts where the one before ended.
"""
from __future__ import annotations

import math
from collections import defaultdict
from typing import TYPE_CHECKING

import numpy as np

from dxfturn.geom.segments import Line

if TYPE_CHECKING:
    from collections.abc import Sequence
    from dxfturn.geom.segments import Segment

#: Default tolerance for joining piece ends into a chain (metres).
CHAIN_TOL = 0.01

#: Ends closer than this are one point: no gap is reported or closed (metres).
JOIN_EPS = 1e-6


def cluster_points(points: np.ndarray, tol: float) -> np.ndarray:
    """Node number of each point; points within ``tol`` of a node's first point share it."""
    tol = max(tol, 1e-9)
    keys = np.floor(points / tol).astype(np.int64)
    grid: dict = defaultdict(list)
    reps: list = []
    node = np.empty(len(points), dtype=int)
    for k, (p, key) in enumerate(zip(points, keys)):
        best, best_d = -1, math.inf
        kx, ky = int(key[0]), int(key[1])
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for nid in grid.get((kx + dx, ky + dy), ()):
                    dist = math.hypot(*(p - reps[nid]))
                    if dist <= tol and dist < best_d:
                        best, best_d = nid, dist
        if best < 0:
            best = len(reps)
            reps.append(p)
            grid[(kx, ky)].append(best)
        node[k] = best
    return node


def chain_pieces(starts: np.ndarray, ends: np.ndarray, tol: float) -> list[tuple[list, bool, list]]:
    """Join pieces end to end.

    Parameters
    ----------
    starts, ends : (n, 2) arrays
        End points of the pieces, in drawing order.
    tol : float
        Ends closer than this meet.

    Returns
    -------
    chains : list of (list of (int, bool), bool, list of int)
        For each chain: its pieces in travel order with a reversed flag, whether it is
        closed, and the node numbers of its two ends that are branch points.
    """
    n = len(starts)
    if n == 0:
        return []
    node = cluster_points(np.vstack([starts, ends]), tol)
    incident = defaultdict(list)
    for k, nid in enumerate(node):
        incident[nid].append((k % n, k // n))
    degree = {nid: len(lst) for nid, lst in incident.items()}
    used = [False] * n

    def node_of(piece: int, end: int) -> int:
        return node[piece + end * n]

    def extend(nid: int) -> tuple[list[tuple[int, bool]], int]:
        """Walk on from node ``nid`` through degree-2 nodes; (piece, reversed) list."""
        out = []
        while degree[nid] == 2:
            nxt = [(q, e) for q, e in incident[nid] if not used[q]]
            if not nxt:
                break
            q, e = nxt[0]
            used[q] = True
            out.append((q, e == 1))          # entered at its end: travelled reversed
            nid = node_of(q, 1 - e)
        return out, nid

    chains = []
    for p in range(n):
        if used[p]:
            continue
        used[p] = True
        first = node_of(p, 0)
        ahead, last = extend(node_of(p, 1))
        if last == first and degree[first] == 2:
            chains.append(([(p, False)] + ahead, True, []))
            continue
        behind, first = extend(first)
        seq = [(q, not rev) for q, rev in reversed(behind)] + [(p, False)] + ahead
        branch = [nid for nid in (first, last) if degree[nid] > 2]
        chains.append((seq, False, branch))
    return chains


def join_parts(parts: list, closed: bool) -> tuple[list, list]:
    """Concatenate oriented segment lists, closing small gaps; (segments, gaps in metres)."""
    segments = list(parts[0])
    gaps = []
    for part in parts[1:]:
        part = list(part)
        gap = close_gap(segments, part)
        if gap is not None:
            gaps.append(gap)
        segments.extend(part)
    if closed:
        head = [segments[0]]
        gap = close_gap(segments, head)
        if gap is not None:
            gaps.append(gap)
            segments[0] = head[-1]
            if len(head) == 2:      # a bridging line was needed: it ends the loop
                segments.append(head[0])
    return segments, gaps


def close_gap(segments: list, part: list) -> float | None:
    """Make ``part`` continue ``segments`` (either may be changed); the gap closed, or None."""
    a, b = np.asarray(segments[-1].end, float), np.asarray(part[0].start, float)
    gap = float(math.hypot(*(b - a)))
    if gap <= JOIN_EPS:
        return None
    # a straight piece can take the other's end exactly; arcs and curves keep theirs
    if isinstance(part[0], Line) and math.hypot(*np.subtract(part[0].p1, a)) > 0:
        part[0] = Line(tuple(a), part[0].p1)
    elif isinstance(segments[-1], Line) and math.hypot(*np.subtract(b, segments[-1].p0)) > 0:
        segments[-1] = Line(segments[-1].p0, tuple(b))
    else:
        part.insert(0, Line(tuple(a), tuple(b)))
    return gap


def orient_sequence(parts: list) -> list:
    """Orient consecutive boundary edges (hatch edge paths) so each starts where the last ended."""
    if len(parts) < 2:
        return parts

    def rev(part: Sequence[Segment]) -> list[Segment]:
        return [sg.reversed() for sg in reversed(part)]

    out = []
    first = parts[0]
    nxt = parts[1]
    ends = [np.asarray(nxt[0].start), np.asarray(nxt[-1].end)]
    if min(math.hypot(*(np.asarray(first[0].start) - e)) for e in ends) < \
            min(math.hypot(*(np.asarray(first[-1].end) - e)) for e in ends):
        first = rev(first)
    out.append(first)
    for part in parts[1:]:
        last = np.asarray(out[-1][-1].end)
        if math.hypot(*(np.asarray(part[-1].end) - last)) < math.hypot(*(np.asarray(part[0].start) - last)):
            part = rev(part)
        out.append(part)
    return out
