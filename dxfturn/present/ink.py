"""Each layer's ink drawn once: what several movements share is drawn by the first.

A network's movements overlap. Both directions of a centerline put their wheels on the
same lines, and every taxi-out from an apron runs down the same taxi line. Drawing each
movement's tracks in full writes the same line many times over: on Krakow the tracks
of later movements lie on earlier ones' for 57 % of their length (87 % for the
taxi-outs). What the drawing must show is where each part goes, so :func:`drawn_once`
leaves out what a layer already shows, and then thins and fits the rest:

- **Tracks** (``share`` polylines, exact samples in): a stretch of a track that lies
  within :data:`SAME_LINE` chord tolerances of an earlier track of its layer, over at
  least :data:`SHARED_MIN` of paper, is left out; the rest is thinned and fitted with
  arcs like every track. Every exact track then lies within the chord tolerance of its
  layer's ink: within a tenth of it of an earlier exact track, whose fitted arcs are
  within :data:`ARC_SHARE` of it.
- **Swept envelopes** (``share`` polygons, closed, not yet thinned): a layer's
  envelopes are drawn as their union. The union holds every point of each.
- **Snapshots** (``share`` inserts): an aircraft is not drawn again where its layer
  already shows it heading the same way or the opposite way (within
  :data:`SAME_HEADING`: the same footprint, as both directions of a centerline
  give), on the same line (within the chord tolerance across it) and less than half a
  snapshot spacing ahead or behind. Snapshots illustrate; the tracks and envelopes
  are the geometry. A push-back's tug outline at a snapshot (``share`` closed
  polylines that carry the snapshot's position as ``anchor`` and its heading) follows
  the same rule on its layer, so it is drawn exactly where its snapshot is.
- **Markers** (``share`` circles): a violation marker is drawn once where several
  movements' violations of one severity have their worst point within the chord
  tolerance of each other.

The first of a layer's features, in the order given (the run's), keeps its stretch;
the order is the movements' and does not change a check, only which movement's ink a
shared stretch is. Nothing here changes a result: the report, the checks and the
places are the movements' own, each in full.
"""
from __future__ import annotations

import math
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
import shapely

from dxfturn.geom.arcfit import fit_arcs, ring_arcs

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence
    from dxfturn.analysis.paper import PlotScale
    from dxfturn.present.features import Feature

#: A track's samples within this share of the chord tolerance of an earlier track of
#: its layer lie on that track's line (a network's shared straights agree to
#: micrometres once the gear has converged on the centerline).
SAME_LINE = 0.1
#: A shared stretch shorter than this on paper (metres) is drawn anyway: cutting a track
#: at a crossing would cost an entity for nothing.
SHARED_MIN = 10.0e-3
#: Headings (radians) of two snapshots that show the aircraft the same way.
SAME_HEADING = math.radians(1.0)
#: Share of the chord tolerance a track's arcs may take (the rest is the shared line's
#: and the rounding's).
ARC_SHARE = 0.8
#: Spacing of the samples, in chord tolerances, an area's rings are fitted with arcs
#: through (:func:`dxfturn.geom.arcfit.ring_arcs`): dense enough that an arc between two
#: samples cannot leave the ring.
RING_SAMPLES = 10.0


def drawn_once(features: Sequence[Feature], paper: PlotScale, snapshot_every: float) -> list[Feature]:
    """``features`` with each layer's shared ink drawn once, thinned and fitted.

    Parameters
    ----------
    features : sequence of Feature
        A run's features in order; those with ``share`` are the movements' tracks
        (exact samples), swept envelopes (closed areas) and snapshots.
    paper : PlotScale
        The run's plot scale and detail: the chord tolerance.
    snapshot_every : float
        The snapshot spacing (metres).

    Returns
    -------
    list of Feature
        The features in their order, tracks cut to what their layer does not yet show
        (a track may become several pieces), a layer's envelopes as one union (where
        its first was), repeated snapshots left out.
    """
    groups: dict = {}
    for i, f in enumerate(features):
        if f.share:
            groups.setdefault((f.kind, f.closed, f.layer_id, f.severity), []).append(i)
    new: dict[int, list[Feature]] = {}
    for (kind, closed, _, _), ids in groups.items():
        group = [features[i] for i in ids]
        if kind == "polyline" and not closed:
            drawn = _tracks_once(group, paper)
        elif kind == "polygon":
            drawn = _union(group, paper)
        elif kind == "circle":
            drawn = _markers_once(group, paper.chord_tolerance)
        else:       # snapshots, and the tug's outline at each (closed, at its anchor)
            drawn = _snapshots_once(group, paper.chord_tolerance, snapshot_every)
        for i, pieces in zip(ids, drawn):
            new[i] = pieces
    out = []
    for i, f in enumerate(features):
        out += new.get(i, [f]) if f.share else [f]
    return out


def fitted_track(f: Feature, points: np.ndarray, paper: PlotScale) -> Feature:
    """A track (or a piece of one) from its exact samples: thinned for what plots it,
    fitted with arcs for the drawing."""
    tol = paper.chord_tolerance
    thin = np.asarray(shapely.simplify(shapely.LineString(points), paper.thinning).coords) \
        if len(points) >= 3 else points
    return replace(f, points=thin, arcs=fit_arcs(points, ARC_SHARE * tol), share=False)


def fitted_area(f: Feature, area: shapely.Geometry, paper: PlotScale) -> Feature:
    """An area (a swept envelope) thinned like the tracks (topology kept) for what
    plots it, its rings fitted with lines and arcs for the drawing."""
    tol = paper.chord_tolerance
    return replace(f, geometry=shapely.simplify(area, paper.thinning, preserve_topology=True),
                   arcs=ring_arcs(area, ARC_SHARE * tol, RING_SAMPLES * tol), share=False)


def _tracks_once(group: list[Feature], paper: PlotScale) -> list[list[Feature]]:
    """Per track of one layer, the pieces to draw (:func:`drawn_once`): what no earlier
    track shows, each piece chained to the one that starts where it ends."""
    eps = SAME_LINE * paper.chord_tolerance
    tracks = [np.asarray(f.points, float) for f in group]
    covered = shared_samples(tracks, eps, SHARED_MIN * paper.denominator)
    pieces = [(k, tracks[k][a:b]) for k, cov in enumerate(covered) for a, b in _runs(~cov)]
    out: list[list[Feature]] = [[] for _ in group]
    for chain in chained([pts for _, pts in pieces], eps):
        k = pieces[chain[0]][0]
        pts = np.concatenate([pieces[chain[0]][1]] + [pieces[c][1][1:] for c in chain[1:]])
        out[k].append(fitted_track(group[k], pts, paper))
    return out


def chained(pieces: Sequence[np.ndarray], eps: float) -> list[list[int]]:
    """The pieces as chains: each piece followed by one that starts within ``eps`` of
    its end (the next movement through a node), so that one polyline draws them.

    A chain's pieces are listed in order; every piece is in one chain, and a chain
    starts at a piece that no other continues (or at the first of a loop).
    """
    n = len(pieces)
    if n == 0:
        return []
    starts = np.array([p[0] for p in pieces])
    tree = shapely.STRtree(shapely.points(starts))
    after = [-1] * n
    taken = np.zeros(n, bool)
    for i, p in enumerate(pieces):
        for j in sorted(tree.query(shapely.Point(p[-1]), predicate="dwithin", distance=eps)):
            if j != i and not taken[j]:
                after[i], taken[j] = int(j), True
                break
    out, seen = [], np.zeros(n, bool)
    for head in [i for i in range(n) if not taken[i]] + list(range(n)):
        if seen[head]:
            continue
        chain, i = [], head
        while i != -1 and not seen[i]:
            seen[i] = True
            chain.append(i)
            i = after[i]
        out.append(chain)
    return out


def shared_samples(tracks: Sequence[np.ndarray], eps: float, min_length: float) -> list[np.ndarray]:
    """Per track, which samples an earlier track's drawn stretches already show.

    A sample is shown if it lies within ``eps`` of a segment of an earlier track that
    is drawn (both of its samples kept); runs of shown samples shorter than
    ``min_length`` (metres along the track) are drawn anyway. Greedy in the tracks'
    order, so the first track of a stretch is the one drawn there.

    Parameters
    ----------
    tracks : sequence of array (n, 2)
        Exact samples of each track, in order along it.
    eps : float
        Distance (metres) within which two tracks are one line.
    min_length : float
        Shortest shared stretch (metres) left out.

    Returns
    -------
    list of array of bool
        Per track, True where a sample is left out.
    """
    starts = np.cumsum([0] + [len(t) for t in tracks])
    if len(tracks) < 2 or starts[-1] == 0:
        return [np.zeros(len(t), bool) for t in tracks]
    segs, owner, first = [], [], []
    for k, t in enumerate(tracks):
        if len(t) >= 2:
            segs.append(np.stack([t[:-1], t[1:]], axis=1))
            owner.append(np.full(len(t) - 1, k))
            first.append(starts[k] + np.arange(len(t) - 1))
    segs, owner, first = np.concatenate(segs), np.concatenate(owner), np.concatenate(first)
    pts = np.concatenate(tracks)
    point_owner = np.repeat(np.arange(len(tracks)), np.diff(starts))
    pi, si = near_pairs(pts, segs, eps, lambda p, s: owner[s] < point_owner[p])
    order = np.argsort(pi, kind="stable")
    pi, si = pi[order], si[order]
    kept = np.ones(len(pts), bool)      # every sample's, final once its track is done
    bounds = np.searchsorted(pi, starts)
    out = []
    for k, t in enumerate(tracks):
        a, b = bounds[k], bounds[k + 1]
        s = si[a:b]
        # a segment of an earlier track is drawn where both its samples are kept
        shown = kept[first[s]] & kept[first[s] + 1]
        cov = np.zeros(len(t), bool)
        cov[pi[a:b][shown] - starts[k]] = True
        cov = _long_runs(cov, t, min_length)
        kept[starts[k]:starts[k + 1]] = ~cov
        out.append(cov)
    return out


def near_pairs(pts: np.ndarray, segs: np.ndarray, eps: float,
               wanted: Callable[[np.ndarray, np.ndarray], np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The (point, segment) index pairs with the point within ``eps`` of the segment
    (GEOS ``dwithin``), among those ``wanted`` keeps.

    The same pairs as an STRtree query with the ``dwithin`` predicate, for a fraction
    of its cost: the tree gives the segments whose boxes meet each point's box grown by
    ``eps`` (every pair within ``eps``, and more), ``wanted`` drops the pairs of no use
    (a track's own segments), and the distance of the rest is taken in numpy (GEOS's
    point-to-segment distance, up to rounding). A pair within a nanometre of ``eps``,
    where rounding could decide, is settled by GEOS itself.

    Parameters
    ----------
    pts : array (n, 2)
    segs : array (m, 2, 2)
    eps : float
    wanted : callable
        ``wanted(point_index, segment_index)`` -> bool array, vectorised.
    """
    tree = shapely.STRtree(shapely.linestrings(segs))
    # grown a little more than eps, so that rounding of the box cannot lose a pair
    r = eps * (1.0 + 1e-6)
    pi, si = tree.query(shapely.box(pts[:, 0] - r, pts[:, 1] - r, pts[:, 0] + r, pts[:, 1] + r))
    keep = wanted(pi, si)
    pi, si = pi[keep], si[keep]
    p, a, b = pts[pi], segs[si, 0], segs[si, 1]
    ab, ap = b - a, p - a
    len2 = ab[:, 0] * ab[:, 0] + ab[:, 1] * ab[:, 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (ap[:, 0] * ab[:, 0] + ap[:, 1] * ab[:, 1]) / len2
        across = np.abs(ap[:, 1] * ab[:, 0] - ap[:, 0] * ab[:, 1]) / np.sqrt(len2)
    bp = p - b
    dist = np.where((len2 == 0.0) | (t <= 0.0), np.sqrt(ap[:, 0] ** 2 + ap[:, 1] ** 2),
                    np.where(t >= 1.0, np.sqrt(bp[:, 0] ** 2 + bp[:, 1] ** 2), across))
    near = dist <= eps
    close = np.flatnonzero(np.abs(dist - eps) <= 1e-9)
    if len(close):
        near[close] = shapely.dwithin(shapely.points(p[close]), shapely.linestrings(segs[si[close]]), eps)
    return pi[near], si[near]


def _long_runs(cov: np.ndarray, pts: np.ndarray, min_length: float) -> np.ndarray:
    """``cov`` with its runs of True shorter than ``min_length`` along ``pts`` cleared,
    and each kept run's end samples cleared so that the drawn pieces meet the ink."""
    out = np.zeros_like(cov)
    along = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))]) if len(pts) else pts
    for a, b in _runs(cov):
        if along[b - 1] - along[a] >= min_length:
            out[a + 1:b - 1] = True
    # a piece between two shown stretches keeps its ends, so it joins both
    return out


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """The [start, stop) index ranges of ``mask``'s runs of True with two or more samples."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(np.int8), [0]])))
    return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2]) if b - a >= 2]


def _union(group: list[Feature], paper: PlotScale) -> list[list[Feature]]:
    """One layer's areas drawn as their union, where the first of them was."""
    area = shapely.union_all([f.geometry for f in group])
    name = group[0].name if len(group) == 1 else f"{group[0].name} ({len(group)} movements)"
    return [[fitted_area(replace(group[0], name=name), area, paper)]] + [[] for _ in group[1:]]


def _snapshots_once(group: list[Feature], tol: float, spacing: float) -> list[list[Feature]]:
    """One layer's snapshots without those it already shows (:func:`drawn_once`)."""
    kept_xy, kept_psi, out = [], [], []
    for f in group:
        u, psi = np.asarray(f.points[0] if f.anchor is None else f.anchor, float), f.rotation
        if kept_xy:
            d = u - np.asarray(kept_xy)
            h = np.asarray(kept_psi)
            along = d[:, 0] * np.cos(h) + d[:, 1] * np.sin(h)
            across = -d[:, 0] * np.sin(h) + d[:, 1] * np.cos(h)
            # the same way or the opposite way: the same footprint on the same line
            turn = np.abs((psi - h + math.pi / 2) % math.pi - math.pi / 2)
            if np.any((turn <= SAME_HEADING) & (np.abs(across) <= tol) & (np.abs(along) < spacing / 2)):
                out.append([])
                continue
        kept_xy.append(u)
        kept_psi.append(psi)
        out.append([replace(f, share=False)])
    return out


def _markers_once(group: list[Feature], tol: float) -> list[list[Feature]]:
    """One layer's markers of one severity without repeats (:func:`drawn_once`)."""
    kept: list[np.ndarray] = []
    out = []
    for f in group:
        c = np.asarray(f.points[0], float)
        if kept and np.min(np.hypot(*(np.asarray(kept) - c).T)) <= tol:
            out.append([])
            continue
        kept.append(c)
        out.append([replace(f, share=False)])
    return out
