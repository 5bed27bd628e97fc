"""Incremental re-checks: each movement's result kept under a hash of exactly what it reads.

Contract: :func:`analyse_cached` returns what :func:`dxfturn.analysis.network.analyse_network`
(or :func:`dxfturn.analysis.route.analyse_route` per piece) returns for the same arguments, with
the same results, plus :class:`CacheStats`: how many movements were re-analysed and how many
came from the store. Results are kept in a directory (``E.cache/`` beside an expected file
``E.json``, :func:`dxfturn.regress.store.cache_dir`), one file per *cluster*
(:mod:`dxfturn.pipeline.store`: a file damaged, of another version or not the one asked for is
ignored with a warning, never trusted). A stored result holds neither its route nor the
settings' :data:`GLOBAL_FIELDS`: a re-check gives it this run's (:func:`_refreshed`), as a fresh
analysis would have them.

What a movement's result reads, and its key
-------------------------------------------
A movement's analysis (:func:`~dxfturn.analysis.route.analyse_route`) reads its route (guideline
with its history, check stretch, roles, dead ends, handles, name), the aircraft, the settings
(the wingtip clearance of each stretch, margins, step, fillet methods...), the pavement and the
obstacles. The *geometry key* hashes the first three in a canonical form (floats by their bits,
arrays by their bytes, shapely geometry by its WKB, dataclasses field by field), with
:data:`GLOBAL_FIELDS` of the settings left out: the whole network's context table, the stands
and the warnings (what the route reads of them is hashed as its own context stretches,
:meth:`Settings.stretches`, and its route settings, :meth:`Settings.for_route`), and what only
draws. The *movement key* adds the pavement and the obstacles in the movement's window:

- **Obstacles.** :func:`dxfturn.checks.obstacles.obstacle_clearances` measures a part only
  against objects within ``radius + C + SEARCH_EXTRA + h/2 * speed`` of the part's centre
  (``_pairs_in_reach``), and a part's centre and radius lie within
  ``|centre - datum| + radius`` of the datum, which is on the guideline. The window
  radius :func:`reach` is the largest such sum over the parts (the tug's too, for a
  push-back) plus the largest clearance, ``SEARCH_EXTRA``, half the largest sample
  spacing times the largest point speed, and :data:`PAD`. Every object within that
  distance of the guideline (a polyline through its points every :data:`SPACING` m,
  within :data:`PAD` of the exact path) is hashed whole, in the run's order; an object
  farther away is out of reach at every station, so it cannot change the result. Whether
  the drawing has any object is hashed too (with none, no "no obstacle within" note).
- **Pavement.** The gear margins are signed distances to the pavement edge, the nearest
  segment's distance with the sign of a point-in-polygon test
  (:class:`dxfturn.geom.pavement.PavementIndex`). The edge segments within the pavement
  window (:func:`reach` plus :data:`PAVEMENT_EXTRA`, at least the fillet design's
  :data:`~dxfturn.analysis.widths.MAX_MEASURED_WIDTH`) are hashed exactly, with the
  inside-or-out of three points of the guideline. The window is connected, so these fix
  the pavement within it (crossing an edge flips the side). A distance d of a gear point
  (within ``L`` of the guideline) with ``|d| < window - L`` is then the same whatever
  lies outside; a larger one stays larger. A result is therefore stored only when every
  gear minimum it reports is within ``window - L`` (:func:`_local`); otherwise it is
  re-analysed each time. The fillet design and proofs clip the pavement to boxes around
  the curve's tracks (``proof.window``) and measure widths up to 60 m across the
  centerline: all inside the window.

Clusters
--------
In a network the fillets are designed once per *curve group* (the movements whose curves'
middles lie within 2 m, :func:`dxfturn.analysis.network.curve_groups`), on its worst member,
against every member's sweep, and each movement's fillets are proved against all the groups it
is in. A movement's final result therefore depends on the other members of its groups, and
further: each member's proof updates the group's shared proposals in place
(:func:`dxfturn.fillets.route.design_route` adds the exact method's patches and clears
``verified`` where the route falls short), in the run's order, so what one proof finds reaches
every movement of every group it shares, transitively. Reuse is therefore by connected cluster,
not by group. The greedy grouping puts a curve only in a group whose first curve is within 2 m:
the groups of a set of curves linked by "within 2 m" depend only on that set, in order. So the
movements are joined into clusters (union-find) through their curves within 2 m of each other; a
cluster is stored and reused as a whole, under the hash of its members' movement keys in order,
and :func:`analyse_network` on any union of clusters (in the run's order) gives their members
exactly the results of a full run. A movement's curves come from its sweep, which only its
geometry key decides: the store keeps them per geometry key; a movement with a new geometry key
is joined to every curve within 2 m of its guideline, grown by the guide offset (a superset of
its true links); once analysed, the clusters are made again from its curves and each is stored
on its own. After the analysis the run's groups are made again over all results (as a full run
makes them) and a group spanning two clusters, which cannot happen, would re-run the whole
network. The pieces the last step draws for each method are made disjoint over the whole run
(:func:`dxfturn.analysis.network.disjoint_network_pave`), after reuse, as a full run does.

Obstacles only
--------------
The fillets of a cluster are designed and proved from its members' sweeps and the pavement
(:func:`~dxfturn.analysis.network.analyse_network` passes no obstacle to the design or the
proofs). So when a stored cluster has the same members with the same *paved keys* (the movement
keys without the obstacles) and only some members' obstacle windows changed, those members alone
are swept and checked again and given the stored fillets, references and proofs
(:func:`_recheck_obstacles`); each stored cluster is found by its paved keys through a small
index file. Moving a building then costs the movements that pass it, not their clusters.

Movements
---------
The movements themselves (:func:`dxfturn.pipeline.running._network_movements`: the guidelines
through the corners, the histories, the push-backs, the end turns) are kept whole by
:func:`~dxfturn.pipeline.store.remembered`, under the digest of everything they read, which the
caller lists: the network, the corner radius, the stand ends (the stands, and the buildings that
make a dead end a stand, as they were read), the stands, the pavement, the aircraft, the
standard, the runway layers, the drawing's frame and every option but those that only run or
draw. Obstacles enter only through the stand ends, so moving a building elsewhere keeps them. So
are the corners' arcs at the aircraft's radius, and the pavement windows
(:meth:`Windows._paved`).
"""
from __future__ import annotations

import hashlib
import math
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable

import numpy as np
import shapely
from shapely import STRtree

from dxfturn.analysis.network import analyse_network, curve_groups, disjoint_network_pave
from dxfturn.analysis.route import analyse_routes
from dxfturn.analysis.widths import MAX_MEASURED_WIDTH
from dxfturn.checks.engine import MAX_STEP
from dxfturn.checks.obstacles import SEARCH_EXTRA
from dxfturn.checks.parts import aircraft_parts
from dxfturn.digest import feed
from dxfturn.geom.pavement import edge_segments
from dxfturn.motion.roles import PUSH_BACK
from dxfturn.pipeline.options import DRAWING_SETTINGS
from dxfturn.pipeline.store import MAGIC, CacheStats, Store, store_digest
from dxfturn.rules.aircraft.tow import tow_for

if TYPE_CHECKING:
    from collections.abc import Sequence
    from dxfturn.analysis.settings import Settings
    from dxfturn.model import Obstacle, Route

#: Settings fields no movement's result reads as such (the network's, or the drawing's).
GLOBAL_FIELDS = ("edge_contexts", "stands", "warnings") + DRAWING_SETTINGS
#: Spacing (m) of the points through which a guideline is taken for its windows: the
#: path is within s^2 / 8R of the polyline, 0.2 m on a 10 m radius.
SPACING = 4.0
#: Safety pad (m) on every window: the polyline's chord error, the buffer's rounding.
PAD = 5.0
#: How much wider (m) the pavement window is than the obstacle window: a gear margin up
#: to about this much plus the clearance and SEARCH_EXTRA (a stand on a wide apron: Krakow's
#: reach 71 m) leaves the result local (:func:`_local`).
PAVEMENT_EXTRA = 70.0
#: Curves whose middles are closer than this (m) may share a group (as curve_groups).
GROUP_REACH = 2.0


# -- windows -----------------------------------------------------------------------------------

def reach(settings: Settings, route: Route, parts: list | None = None) -> tuple[float, float]:
    """(``L``, the obstacle window's radius) for a route, metres from its guideline.

    ``L`` bounds how far any point of the aircraft (and of its tug) is from the datum,
    which is on the guideline; the window covers every part's reach of
    :func:`~dxfturn.checks.obstacles._pairs_in_reach` (see the module docstring).
    ``parts``: the aircraft's :func:`~dxfturn.checks.parts.aircraft_parts` for these
    settings, when already cut.
    """
    ac = settings.aircraft
    d = max(float(ac.datum_length(settings.guide)), 1e-6)
    datum = np.array([d, 0.0])
    parts = aircraft_parts(ac, heights=settings.vertical is not None) if parts is None else parts
    far = [float(np.hypot(*(np.asarray(p.centre, float) - datum))) + float(p.radius) for p in parts]
    r_max = max(float(p.r_max) for p in parts)
    pts = np.asarray(ac.outline, float).reshape(-1, 2)
    big = max(max(far), float(np.max(np.hypot(pts[:, 0] - d, pts[:, 1]))))
    if route.role == PUSH_BACK:
        tow = tow_for(ac)
        big += tow.tug_length + (tow.towbar_length or 0.0) + tow.tug_width
        r_max += tow.tug_length + (tow.towbar_length or 0.0) + tow.tug_width + d
    clear = [settings.clearance or 0.0] + [float(v[0] if isinstance(v, tuple) else v)
                                            for v in settings.clearances.values() if _number(v)]
    clear += [p.clearance for p in settings.stretches(route, "FWD")]
    h = max(settings.step, MAX_STEP)
    speed = math.sqrt(1.0 + (r_max / d) ** 2) * (4.0 if route.role == PUSH_BACK else 1.0)
    big += abs(settings.guide_offset)
    return big, big + max(clear) + SEARCH_EXTRA + 0.5 * h * speed + PAD


def _number(v: Any) -> bool:
    v = v[0] if isinstance(v, tuple) and v else v
    return isinstance(v, (int, float)) and math.isfinite(v)


def _line(route: Route) -> shapely.LineString:
    """The route's guideline as a polyline through points every :data:`SPACING` m."""
    g = route.guideline
    n = max(2, int(math.ceil(g.length / SPACING)) + 1)
    return shapely.LineString(g.point(np.linspace(0.0, g.length, n)))


class Windows:
    """The pavement edges and the obstacles, indexed once for every movement's window."""

    def __init__(self, pavement: Any, obstacles: Sequence[Obstacle]) -> None:
        self.pavement = pavement
        geom = getattr(pavement, "geometry", pavement)
        self.geometry = geom
        self.segments = None
        if geom is not None:
            tree = getattr(pavement, "tree", None)
            if tree is not None:
                self.segments, self.seg_tree = pavement.segments, tree
            else:
                self.segments = edge_segments(shapely.get_rings(shapely.get_parts(geom)))
                self.seg_tree = STRtree(self.segments)
        self.obstacles = list(obstacles)
        geoms = [getattr(o, "geometry", o) for o in self.obstacles]
        self.obs_tree = STRtree(geoms) if geoms else None

    def keys(self, routes: Sequence[Route], settings: Settings, parts: list | None = None,
             store: Store | None = None) -> list[tuple[str, str, float, float]]:
        """For each route: (hash of the pavement and obstacles in its windows, of the
        pavement alone, L, pavement window); ``parts`` as :func:`reach` takes them. The
        windows of all the routes are found in one query of each tree; the pavement's
        are kept in ``store`` (see :meth:`_paved`)."""
        reaches = [reach(settings, r, parts) for r in routes]
        lines = [_line(r) for r in routes]
        r_pav = [max(r_obs + PAVEMENT_EXTRA, MAX_MEASURED_WIDTH + PAD) for _, r_obs in reaches]
        paved = self._paved(lines, r_pav, store)
        near = self._near(self.obs_tree, lines, [r_obs for _, r_obs in reaches])
        out = []
        for n, route in enumerate(routes):
            h = hashlib.sha256(MAGIC)
            if self.geometry is None:
                h.update(b"no pavement")
            else:
                h.update(shapely.get_coordinates(self.segments[paved[n]]).tobytes())
                g = route.guideline
                pts = g.point(np.array([0.0, 0.5 * g.length, g.length]))
                h.update(np.asarray(shapely.intersects_xy(self.geometry, pts[:, 0], pts[:, 1])).tobytes())
            pkey = h.hexdigest()
            h.update(f"obstacles {len(self.obstacles) > 0}".encode())
            for i in near[n]:
                feed(h, self.obstacles[int(i)])
            out.append((h.hexdigest(), pkey, reaches[n][0], r_pav[n]))
        return out

    def _paved(self, lines: list, r_pav: list, store: Store | None) -> list[np.ndarray]:
        """:meth:`_near` of the pavement's edge segments, kept in ``store`` under the digest
        of all it reads: every segment's coordinates in order (the tree's), every window's
        polyline and radius. The query is the dearest part of a re-check of a few movements."""
        if self.geometry is None or store is None:
            return self._near(self.seg_tree if self.geometry is not None else None, lines, r_pav)
        name = "windows-" + store_digest("pavement windows", shapely.get_coordinates(self.segments),
                                         [shapely.get_coordinates(line) for line in lines], [float(r) for r in r_pav])
        got = store.load(name)
        if got is None:
            got = self._near(self.seg_tree, lines, r_pav)
            store.save(name, got)
        return got

    @staticmethod
    def _near(tree: STRtree | None, lines: list, distance: list) -> list[np.ndarray]:
        """For each line, the sorted indices of the tree's geometries within its distance."""
        if tree is None or not lines:
            return [np.zeros(0, int) for _ in lines]
        which, idx = tree.query(lines, predicate="dwithin", distance=np.asarray(distance, float))
        order = np.lexsort((idx, which))
        which, idx = which[order], idx[order]
        cut = np.searchsorted(which, np.arange(len(lines) + 1))
        return [idx[cut[n]:cut[n + 1]] for n in range(len(lines))]


def _local(res: Any, big: float, r_pav: float) -> bool:
    """Every gear minimum of a result within its pavement window (module docstring)."""
    for dr in res.directions:
        for m in (dr.checks.min_gear_edge_margin or {}).values():
            v = m.get("value") if isinstance(m, dict) else None
            if v is not None and not abs(v) < r_pav - big - PAD:
                return False
    return True


# -- the analysis --------------------------------------------------------------------------------

def _curve_points(res: Any) -> np.ndarray:
    """The middles of a result's curves that curve_groups groups (its own rule)."""
    return np.array([g.xy for g in curve_groups([res])], float).reshape(-1, 2)


def _clusters(routes: Sequence[Route], curves: list, network: bool, offset: float = 0.0) -> list[list[int]]:
    """Route indices joined through curves within :data:`GROUP_REACH` (module docstring);
    ``curves[i]`` is route i's curve middles, or None when unknown: its whole guideline,
    grown by the guide ``offset``, stands for them."""
    n = len(routes)
    parent = list(range(n))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    if network:
        geoms, owner = [], []
        for i, (r, c) in enumerate(zip(routes, curves)):
            if c is None:
                geoms.append(_line(r).buffer(abs(offset)) if offset else _line(r))
                owner.append(i)
            else:
                geoms += list(shapely.points(c))
                owner += [i] * len(c)
        if geoms:
            tree = STRtree(geoms)
            # the polyline is within a chord's sagitta of the path: pad the reach by it
            a, b = tree.query(geoms, predicate="dwithin", distance=GROUP_REACH + 0.5)
            for x, y in zip(a, b):
                ra, rb = find(owner[x]), find(owner[y])
                if ra != rb:
                    parent[ra] = rb
    out: dict = {}
    for i in range(n):
        out.setdefault(find(i), []).append(i)
    return sorted(out.values())


def _keys(routes: Sequence[Route], settings: Settings, windows: Windows,
          store: Store | None = None) -> tuple[list, list, list, list]:
    """Each route's geometry key, movement key, (L, pavement window) and paved key (the
    movement key without the obstacles)."""
    gkeys, mkeys, reaches, pkeys = [], [], [], []
    hashed: dict = {}        # the route settings' changed fields -> their digest
    memo: dict = {}          # objects several routes share (edges' guidelines), hashed once
    # the aircraft's parts, cut once for every route (a route's own settings change its
    # context and clearances, not the aircraft or the vertical clearance)
    parts = aircraft_parts(settings.aircraft, heights=settings.vertical is not None)
    for r, (w, paved, big, r_pav) in zip(routes, windows.keys(routes, settings, parts, store)):
        stretches = [settings.stretches(r, d) for d in settings.directions]
        own = settings.for_route(r)
        # for_route gives the run's settings or a copy whose context and reason are the
        # route's, with that context's clearance: copies alike in those share one digest
        alike = None if own is settings else (own.context, own.context_reason)
        if alike not in hashed:
            hashed[alike] = store_digest(own, skip=GLOBAL_FIELDS)
        g = store_digest(r, stretches, hashed[alike], memo=memo)
        gkeys.append(g)
        mkeys.append(store_digest(g, w))
        pkeys.append(store_digest(g, paved))
        reaches.append((big, r_pav))
    return gkeys, mkeys, reaches, pkeys


def analyse_cached(routes: Sequence[Route], settings: Settings, pavement: Any, obstacles: Sequence[Obstacle],
                   path: str | Path, network: bool, progress: Callable[[str], None] | None = None,
                   jobs: int | None = 1) -> tuple[list, list, CacheStats]:
    """:func:`analyse_network` (``network``) or :func:`analyse_route` per route, through
    the store at ``path``: clusters whose members' keys are all unchanged are loaded,
    the others analysed together and stored.

    Returns
    -------
    (list of RouteResult, list of CurveGroup, CacheStats)
    """
    say = progress or (lambda text: None)
    stats = CacheStats(total=len(routes))
    store = Store(path, stats)
    try:
        gkeys, mkeys, reaches, pkeys = _keys(routes, settings, Windows(pavement, obstacles), store)
    except ValueError as exc:     # something of the inputs has no canonical form: no cache
        stats.warnings.append(f"the cache is not used: {exc}")
        stats.analysed = len(routes)
        return (*_analyse(routes, settings, pavement, obstacles, network, say, jobs, True), stats)
    curves = [store.load(f"curves-{g}") if network else np.zeros((0, 2)) for g in gkeys]
    results: list = [None] * len(routes)
    order, obstacles_only, redone = [], [], set()
    offset = settings.guide_offset
    for members in _clusters(routes, curves, network, offset):
        got, changed = _load_cluster(store, members, mkeys, pkeys if network else None) \
            if all(curves[i] is not None for i in members) else (None, [])
        if got is None:
            order += members
            continue
        for i, res in zip(members, got):
            results[i] = _refreshed(res, routes[i], settings)
        if changed:
            obstacles_only += changed
            redone.update(members)
    order.sort()
    stats.analysed, stats.obstacles_only = len(order) + len(obstacles_only), len(obstacles_only)
    stats.reused = len(routes) - stats.analysed
    say(stats.line("movements" if network else "routes"))
    if order:
        fresh, _ = _analyse([routes[i] for i in order], settings, pavement, obstacles, network, say, jobs, False)
        for i, res in zip(order, fresh):
            results[i] = res
            curves[i] = _curve_points(res)
    _recheck_obstacles(sorted(obstacles_only), routes, results, settings, pavement, obstacles, jobs)
    # the clusters again, every curve known: each analysed one is stored on its own
    clusters = _clusters(routes, curves, network, offset)
    redone.update(order)
    mixed = any(len({i in redone for i in members}) > 1 for members in clusters)
    for members in clusters:
        if mixed or members[0] not in redone:
            continue
        for i in members:
            store.save(f"curves-{gkeys[i]}", curves[i])
        if all(_local(results[i], *reaches[i]) for i in members):
            _save_cluster(store, members, mkeys, pkeys, [results[i] for i in members])
        else:
            stats.unstored += len(members)
    if not network:
        return results, [], stats
    groups = curve_groups(results)
    where = {id(results[i]): n for n, members in enumerate(clusters) for i in members}
    if mixed or any(len({where[id(r)] for r, _ in g.members}) > 1 for g in groups):
        # cannot happen (module docstring); if it did, the full analysis is the answer
        stats.warnings.append("the cache's clusters do not match the curve groups: the whole network analysed "
                              "again")
        stats.analysed, stats.reused = len(routes), 0
        return (*_analyse(routes, settings, pavement, obstacles, network, say, jobs, True), stats)
    disjoint_network_pave(groups, settings)
    return results, groups, stats


def _load_cluster(store: Store, members: Sequence[int], mkeys: Sequence[str],
                  pkeys: Sequence[str] | None) -> tuple[list | None, list[int]]:
    """A cluster's stored results and the members whose obstacles changed: none when its
    movement keys are all unchanged; else, in a network (``pkeys`` given), when a cluster
    of the same members with the same paved keys (geometry and pavement,
    :meth:`Windows.keys`) is stored, that one's results and the members whose movement
    keys differ (only their obstacles did)."""
    got = store.load(_cluster_name([mkeys[i] for i in members]))
    if isinstance(got, list) and len(got) == len(members):
        return got, []
    if pkeys is None:
        return None, []
    index = store.load(_paved_name([pkeys[i] for i in members]))
    if not (isinstance(index, dict) and len(index.get("mkeys", ())) == len(members)):
        return None, []
    got = store.load(_cluster_name(list(index["mkeys"])))
    if not (isinstance(got, list) and len(got) == len(members)):
        return None, []
    return got, [i for i, old in zip(members, index["mkeys"]) if old != mkeys[i]]


def _cluster_name(mkeys: list[str]) -> str:
    """The store's name of a cluster whose members have movement keys ``mkeys``, in order."""
    return f"cluster-{store_digest('cluster', mkeys)}"


def _paved_name(pkeys: list[str]) -> str:
    """The store's name of the index that finds a cluster by its members' paved keys, in order."""
    return f"paved-{store_digest('paved', pkeys)}"


def _save_cluster(store: Store, members: Sequence[int], mkeys: Sequence[str], pkeys: Sequence[str],
                  results: list) -> None:
    """A cluster's results under its movement keys, and where to find them by its paved keys."""
    keys = [mkeys[i] for i in members]
    store.save(_cluster_name(keys), [_stored(res) for res in results])
    store.save(_paved_name([pkeys[i] for i in members]), {"mkeys": keys})


def _recheck_obstacles(changed: Sequence[int], routes: Sequence[Route], results: list, settings: Settings,
                       pavement: Any, obstacles: Sequence[Obstacle], jobs: int | None) -> None:
    """Each changed movement of a stored cluster whose geometry and pavement are unchanged
    analysed again, its curves' fillets, their references and its proofs kept from the
    store: those are made from the sweeps and the pavement only (the fillet design and
    proofs of :func:`~dxfturn.analysis.network.analyse_network` read no obstacle), so the
    result is a full run's."""
    if not changed:
        return
    plain = replace(settings, fillets=())       # as analyse_network sweeps and checks
    fresh = analyse_routes([routes[i] for i in changed], plain, pavement, obstacles, jobs)
    for i, res in zip(changed, fresh):
        kept = results[i]
        for new, old in zip(res.directions, kept.directions):
            new.fillets, new.fillet_refs = old.fillets, old.fillet_refs
        res.proofs = kept.proofs
        results[i] = res


def _analyse(routes: Sequence[Route], settings: Settings, pavement: Any, obstacles: Sequence[Obstacle],
             network: bool, say: Callable[[str], None], jobs: int | None, disjoint: bool) -> tuple[list, list]:
    """The analysis itself, as the run calls it."""
    if network:
        return analyse_network(routes, settings, pavement, obstacles, progress=say, jobs=jobs, disjoint=disjoint)
    return analyse_routes(list(routes), settings, pavement, obstacles, jobs,
                          lambda n, total: say(f"routes analysed: {n} of {total}")), []


def _stored(res: Any) -> Any:
    """A result as stored: without what :func:`_refreshed` puts back, loaded only to be replaced."""
    settings = None if res.settings is None else replace(res.settings, **{f: None for f in GLOBAL_FIELDS})
    return replace(res, route=None, settings=settings)


def _refreshed(res: Any, route: Route, settings: Settings) -> Any:
    """A stored result with this run's route object and the settings fields its key
    leaves out (:data:`GLOBAL_FIELDS`), as a fresh analysis would have them."""
    res.route = route
    if res.settings is not None:
        own = settings.for_route(route)
        res.settings = replace(res.settings, **{f: getattr(own, f) for f in GLOBAL_FIELDS})
    return res
