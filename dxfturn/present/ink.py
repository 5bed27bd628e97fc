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
    from collections.abc import Sequence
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
    return [g for i, f in enumerate(features) for g in new.get(i, [f])]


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

    The tracks are taken :data:`BATCH` at a time. A batch's samples are searched
    against the segments already drawn by the tracks before it (the ink: each place
    on it once, however many earlier tracks ran there) and against all segments of
    its own earlier tracks, whose drawing is settled track by track, in order. A segment
    that is not drawn can show no sample, so leaving the others out changes no
    answer; it only spares the search the pairs of a line that thirty movements
    share. The ink is searched first: a sample it shows is shown whatever the batch's
    own tracks draw, so only the others are searched against those.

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
    seg_start = np.searchsorted(owner, np.arange(len(tracks) + 1))     # track k's: seg_start[k]:seg_start[k+1]
    kept = np.ones(len(pts), bool)      # every sample's, final once its track is done
    drawn = np.zeros(len(segs), bool)   # both samples kept: on the ink
    out = []
    for k0 in range(0, len(tracks), BATCH):
        k1 = min(k0 + BATCH, len(tracks))
        a, b = starts[k0], starts[k1]
        bp, bo = pts[a:b], point_owner[a:b]
        # the ink (every segment of it drawn, by a track of an earlier batch) first
        on_ink = np.zeros(b - a, bool)
        ink = np.flatnonzero(drawn[:seg_start[k0]])
        if b > a and len(ink):
            on_ink[_near_pairs(bp, bo, segs[ink], owner[ink], eps)[0]] = True
        rest = np.flatnonzero(~on_ink)
        own = np.arange(seg_start[k0], seg_start[k1])
        pi, si = _near_pairs(bp[rest], bo[rest], segs[own], owner[own], eps) \
            if len(rest) and len(own) else (np.zeros(0, int), np.zeros(0, int))
        pi, si = rest[pi] + a, own[si]
        order = np.argsort(pi, kind="stable")
        pi, si = pi[order], si[order]
        bounds = np.searchsorted(pi, starts[k0:k1 + 1])
        for k in range(k0, k1):
            lo, hi = bounds[k - k0], bounds[k - k0 + 1]
            s = si[lo:hi]
            # a segment of an earlier track is drawn where both its samples are kept
            shown = kept[first[s]] & kept[first[s] + 1]
            cov = on_ink[starts[k] - a:starts[k + 1] - a].copy()
            cov[pi[lo:hi][shown] - starts[k]] = True
            cov = _long_runs(cov, tracks[k], min_length)
            kept[starts[k]:starts[k + 1]] = ~cov
            own = slice(seg_start[k], seg_start[k + 1])
            drawn[own] = kept[first[own]] & kept[first[own] + 1]
            out.append(cov)
    return out


#: Tracks searched together in :func:`shared_samples`: against each other in full, and
#: against the ink of the tracks before them (of 4, 8, 16 and 32, 32 was the fastest on
#: Krakow's layers: a smaller batch rebuilds the ink's tree more often).
BATCH = 32


#: Consecutive samples (or segments) of a track searched as one box: the boxes' tree
#: finds which stretches of two tracks come near, numpy the distances within them.
CHUNK = 4
#: Chunk pairs measured in one numpy call by :func:`_near_pairs` (of 1,024, 4,096 and
#: 16,384 on Krakow's layers, 4,096 the fastest: fewer calls, and the arrays of one
#: still in the processor's cache).
PAIRS = 4096


def _near_pairs(pts: np.ndarray, pt_track: np.ndarray, segs: np.ndarray, seg_track: np.ndarray,
                eps: float) -> tuple[np.ndarray, np.ndarray]:
    """Every (point, segment) index pair of a point and a segment of an earlier track
    (``seg_track`` < ``pt_track``) within ``eps`` of each other.

    Points and segments are each cut into chunks of :data:`CHUNK` consecutive ones of a
    track; an STRtree of the segment chunks' boxes grown by ``eps`` finds the point
    chunks that may come near, and the exact distances of their points and segments
    are numpy's (:func:`_segment_distance`), :data:`PAIRS` chunk pairs at a time.
    """
    p_start, p_len = _chunks(pt_track)
    s_start, s_len = _chunks(seg_track)
    p_lo, p_hi = np.minimum.reduceat(pts, p_start), np.maximum.reduceat(pts, p_start)
    ends = segs.reshape(len(segs), 4)
    s_lo = np.minimum.reduceat(np.minimum(ends[:, :2], ends[:, 2:]), s_start) - eps
    s_hi = np.maximum.reduceat(np.maximum(ends[:, :2], ends[:, 2:]), s_start) + eps
    tree = shapely.STRtree(shapely.box(s_lo[:, 0], s_lo[:, 1], s_hi[:, 0], s_hi[:, 1]))
    pc, sc = tree.query(shapely.box(p_lo[:, 0], p_lo[:, 1], p_hi[:, 0], p_hi[:, 1]))
    keep = seg_track[s_start[sc]] < pt_track[p_start[pc]]
    pc, sc = pc[keep], sc[keep]
    ar = np.arange(CHUNK)
    out_p, out_s = [], []
    for a in range(0, len(pc), PAIRS):
        b_pc, b_sc = pc[a:a + PAIRS], sc[a:a + PAIRS]
        P = p_start[b_pc][:, None] + ar                     # (B, C) point indices
        S = s_start[b_sc][:, None] + ar                     # (B, C) segment indices
        valid = (ar < p_len[b_pc][:, None])[:, :, None] & (ar < s_len[b_sc][:, None])[:, None, :]
        P, S = np.minimum(P, len(pts) - 1), np.minimum(S, len(segs) - 1)
        Pi = np.broadcast_to(P[:, :, None], valid.shape)[valid]
        Si = np.broadcast_to(S[:, None, :], valid.shape)[valid]
        close = _segment_distance(pts[Pi], segs[Si]) <= eps
        out_p.append(Pi[close])
        out_s.append(Si[close])
    if not out_p:
        return np.zeros(0, int), np.zeros(0, int)
    return np.concatenate(out_p), np.concatenate(out_s)


def _chunks(track_of: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start index and length of each chunk of at most :data:`CHUNK` consecutive items
    of one track (``track_of``: each item's track, in order)."""
    new_track = np.flatnonzero(np.diff(track_of, prepend=-1))
    first = np.repeat(new_track, np.diff(np.append(new_track, len(track_of))))
    local = np.arange(len(track_of)) - first
    start = np.flatnonzero(local % CHUNK == 0)
    return start, np.diff(np.append(start, len(track_of)))


def _segment_distance(p: np.ndarray, seg: np.ndarray) -> np.ndarray:
    """Distance of each point ``p`` (n, 2) from its segment ``seg`` (n, 2, 2)."""
    a, d = seg[:, 0], seg[:, 1] - seg[:, 0]
    length2 = np.einsum("ij,ij->i", d, d)
    t = np.clip(np.einsum("ij,ij->i", p - a, d) / np.where(length2 > 0, length2, 1.0), 0.0, 1.0)
    gap = p - (a + t[:, None] * d)
    return np.hypot(gap[:, 0], gap[:, 1])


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
