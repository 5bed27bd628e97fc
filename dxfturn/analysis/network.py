"""Network movements analysed together: each swept and checked, the fillets designed
once per curve against every movement over it, then proved per movement.

Contract: :func:`analyse_network` returns the movements' :class:`RouteResult` and the
:class:`CurveGroup` of every curve (the movements sweeping one place).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from dxfturn.analysis.route import analyse_routes
from dxfturn.analysis.settings import Settings
from dxfturn.analysis.widths import taxiway_band, taxiway_width_for
from dxfturn.errors import DxfturnError
from dxfturn.fillets import fillet
from dxfturn.parallel import map_jobs

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence
    import shapely
    from dxfturn.analysis.route import RouteResult
    from dxfturn.fillets.proposal import FilletProposal
    from dxfturn.geom.pavement import PavementIndex
    from dxfturn.model import Obstacle
    from dxfturn.model import Route
    from dxfturn.motion.sweep import CurveInfo


@dataclass
class CurveGroup:
    """One curve of a network and every movement that sweeps it.

    Attributes
    ----------
    members : list of (RouteResult, CurveInfo)
        Each movement over the curve and the curve in its sweep.
    worst : (RouteResult, CurveInfo)
        The member with the largest deviation to its inner side (the fillets are
        designed on its curve and proved for all members).
    """

    members: list
    xy: np.ndarray

    @property
    def worst(self) -> tuple[RouteResult, CurveInfo]:
        return max(self.members, key=lambda m: m[1].lambda_max)


def curve_groups(results: Sequence[RouteResult]) -> list[CurveGroup]:
    """The curves of network movements, grouped by place (their middles within 2 m).

    A movement's curves in its history (before the station it is checked from) are
    left to the movements that check them.
    """
    items = []
    for res in results:
        sw = res.directions[0].sweep
        start = res.route.check_from
        for c in sw.curves:
            if c.radius is None or c.station_start < start - 1e-6:
                continue
            items.append((res, c, sw.guideline.point(np.array([(c.station_start + c.station_end) / 2.0]))[0]))
    groups = []
    # each group's middle in an array: a curve's distances to all of them at once (the
    # same hypot of the same differences), then the first near group in order it may join
    middles = np.empty((len(items), 2))
    for res, c, xy in items:
        near = np.flatnonzero(np.hypot(*(middles[:len(groups)] - xy).T) < 2.0)
        for k in near.tolist():
            g = groups[k]
            if all(m[0] is not res for m in g.members):
                g.members.append((res, c))
                break
        else:
            middles[len(groups)] = xy
            groups.append(CurveGroup([(res, c)], xy))
    return groups


def analyse_network(routes: Sequence[Route], settings: Settings,
                    pavement: PavementIndex | shapely.Geometry | None = None, obstacles: Sequence[Obstacle] = (),
                    progress: Callable[[str], None] | None = None, jobs: int | None = 1,
                    disjoint: bool = True) -> tuple:
    """Network movements: each swept and checked, then the fillets designed once per
    curve against every movement over it, and each movement's fillets proved together.

    ``jobs`` processes sweep and check the movements and design the curves' fillets
    (:func:`dxfturn.parallel.map_jobs`); the proofs, which settle the proposals shared
    between movements, run in order. ``disjoint`` False leaves the last step,
    :func:`disjoint_network_pave`, to the caller (an incremental run does it once over
    every movement, :mod:`dxfturn.pipeline.cache`).

    Returns
    -------
    (list of RouteResult, list of CurveGroup)
    """
    say = progress or (lambda text: None)
    plain = replace(settings, fillets=())
    results = analyse_routes(routes, plain, pavement, obstacles, jobs,
                             lambda n, total: say(f"movements swept and checked: {n} of {total}"))
    groups = curve_groups(results)
    if not settings.fillets:
        return results, groups
    geom = getattr(pavement, "geometry", pavement)
    ac = settings.aircraft

    def design(g: CurveGroup) -> tuple[float, str, list[FilletProposal], str]:
        res, c = g.worst
        sweeps = [("FWD", res.directions[0].sweep)] + [("FWD", r.directions[0].sweep) for r, _ in g.members
                                                       if r is not res]
        width, source = taxiway_width_for(res.directions[0].sweep, c, settings, geom)
        both = len({m[1].direction for m in g.members}) > 1 or settings.two_way
        try:
            return width, source, fillet.propose(sweeps, c, width, settings.margin, settings.fillets, settings.m1,
                                                 pavement=geom, two_way=both), ""
        except DxfturnError as exc:
            return width, source, [], f"no fillet proposed: {exc}"

    designs = map_jobs(design, groups, jobs,
                       lambda n, total: say(f"fillets for curve {n} of {total} (every movement over it)"))
    views = {id(r): {} for r in results}
    for g, (width, source, props, note) in zip(groups, designs):
        res, c = g.worst
        ids = ", ".join(r.route.id for r, _ in g.members)
        cf = fillet.CurveFillets(width, source, props, note or f"designed once for every movement over this "
                                                              f"curve ({ids}), on the worst ({res.route.id})")
        res.directions[0].fillets[c.index] = cf
        for r, cm in g.members:
            views[id(r)][cm.index] = cf
            if r is not res:
                r.directions[0].fillet_refs[cm.index] = res.route.id
    for n, r in enumerate(results):
        if views[id(r)]:
            say(f"movement {r.route.id} ({n + 1} of {len(results)}): proving its fillets together")
            base = geom if geom is not None else taxiway_band(r.directions[0].sweep, settings)
            r.proofs = fillet.design_route([("FWD", r.directions[0].sweep)], views[id(r)], ac, settings.margin,
                                           base, start=r.route.check_from, disjoint=False)
    if disjoint:
        disjoint_network_pave(groups, settings)
    return results, groups


def disjoint_network_pave(groups: Sequence[CurveGroup], settings: Settings) -> None:
    """Each method's pieces drawn over the whole network made disjoint
    (:func:`dxfturn.fillets.route.disjoint_pave`), in the groups' order."""
    for m in settings.fillets:
        fillet.disjoint_pave([p for g in groups for cf in [g.worst[0].directions[0].fillets.get(g.worst[1].index)]
                              if cf for p in cf.proposals if p.method == m])

