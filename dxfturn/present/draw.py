"""What is drawn for an analysis, as :class:`~dxfturn.present.features.Feature` data.

Turns a :class:`~dxfturn.analysis.analysis.RouteResult` into features in local metres:
the tracks (exact: :func:`dxfturn.present.ink.drawn_once` draws what movements share
once and fits the rest to the run's chord tolerance), the swept envelope, the aircraft
snapshots, the stretches where the steering limit is exceeded, the violations with
their markers and labels, the fillet proposals and the label of the run; and for a
run (:func:`height_features`) the heights used: a label at each place where a part
passes over or under an object, and the height of each object with a known height
that a movement came within reach of. Labels carry
the spot they name (``anchor``) and are placed later by
:func:`dxfturn.present.annotation.place_labels`.

Contract: nothing here knows of DXF, of the layer template or of the symbol's file:
a feature names its layer template key, and the aircraft symbol's definition and block
name come in as arguments (the caller loads them with :mod:`dxfturn.io.templates`).
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import shapely
from shapely.ops import nearest_points

from dxfturn.analysis.names import movement_name
from dxfturn.analysis.route import DirectionResult, RouteResult
from dxfturn.analysis.settings import Settings
from dxfturn.analysis.paper import PlotScale
from dxfturn.checks.route import violation_tracks
from dxfturn.fillets.proposal import polygons
from dxfturn.geom.stations import even_stations
from dxfturn.model import Obstacle, Violation
from dxfturn.present.heights import height_text, overflight_text, run_overflights
from dxfturn.motion.sweep import Sweep
from dxfturn.present.features import BlockDef, Feature
from dxfturn.present.ink import fitted_area
from dxfturn.present.wording import counted, violations_text
from dxfturn.units import DrawingLengths

if TYPE_CHECKING:
    from collections.abc import Sequence
    from dxfturn.analysis.places import RankedPlace
    from dxfturn.fillets.proposal import FilletProposal
    from dxfturn.model import Route


def symbol_block(settings: Settings, symbol: dict, name: str) -> BlockDef:
    """The aircraft plan-view symbol, base point at the main gear turn centre.

    Parameters
    ----------
    settings : Settings
        The run's; its aircraft is drawn.
    symbol : dict
        The symbol definition (``templates/symbol.toml``,
        :func:`dxfturn.io.templates.load_symbol`): colours and tyre sizes.
    name : str
        The block's name (:func:`dxfturn.io.templates.symbol_block_name`).
    """
    ac = settings.aircraft
    sym = symbol
    blk = BlockDef(name)
    blk.polylines.append((np.asarray(ac.outline), True, sym["outline"]["color"]))
    blk.polylines.append((np.array([[ac.nose_x, 0.0], [ac.tail_x, 0.0]]), False, sym["axis"]["color"]))
    g = sym["gear"]
    boxes = [(leg.x, leg.y_outer) for leg in ac.gear_legs]
    for x, y in boxes:
        for sgn in (1.0, -1.0):
            y0, y1 = sgn * y, sgn * max(y - g["tyre_width"], 0.0)
            blk.polylines.append((np.array([[x - g["tyre_length"] / 2, y0], [x + g["tyre_length"] / 2, y0],
                                            [x + g["tyre_length"] / 2, y1], [x - g["tyre_length"] / 2, y1]]),
                                  True, g["color"]))
    w = ac.nose_gear_to_main_gear
    blk.polylines.append((np.array([[w - g["tyre_length"] / 2, g["tyre_width"] / 2],
                                    [w + g["tyre_length"] / 2, g["tyre_width"] / 2],
                                    [w + g["tyre_length"] / 2, -g["tyre_width"] / 2],
                                    [w - g["tyre_length"] / 2, -g["tyre_width"] / 2]]), True, g["color"]))
    datum_x = ac.datum_length(settings.guide)
    blk.circles.append(((datum_x, 0.0), sym["datum"]["radius"], sym["datum"]["color"]))
    return blk


def text_height(settings: Settings) -> float:
    """Annotation height in metres: 2.5 mm on paper at the plot scale."""
    return settings.paper.text_height


def label_text(route: Route, settings: Settings, direction: str, version: str, fmt: DrawingLengths) -> str:
    """What the label at the start of a route says: version, aircraft, route, guidance, margins."""
    ac = settings.aircraft
    guide = "cockpit over centerline" if settings.guide == "cockpit" else "nose gear over centerline"
    if settings.guide_offset:
        guide += f", offset {fmt.text(settings.guide_offset)} (left +)"
    what = (f"route {route.id} (handle {route.handle}), {'as drawn' if direction == 'FWD' else 'reversed'}"
            if route.role == "taxi" else f"{movement_title(route, direction)} (handle {route.handle})")
    return "\n".join([
        f"dxfturn {version}: {ac.code} {ac.name}",
        f"{what}; {guide}",
        f"d {ac.datum_length(settings.guide):.3f} m, T {ac.main_gear_width:.3f} m, "
        f"edge margin M {fmt.text(settings.margin)}, wingtip clearance {fmt.text(settings.clearance)} "
        f"({settings.standard}, {settings.context})",
    ])


def movement_title(route: Route, direction: str = "FWD") -> str:
    """What a route's verdict line and label call it: its name in the drawing's words
    (:func:`dxfturn.analysis.names.movement_name`: role, stand, the named taxiways it
    runs along) and its id, ``"stand 4 push-back, then A [M12]"``, ``"A, then B,
    then taxi-in to stand 4 [M3]"``, ``"Taxi Line 1L, reversed [R1]"``.
    """
    return f"{movement_name(route, direction=direction)} [{route.id}]"


def violation_text(v: Violation, fmt: DrawingLengths) -> str:
    """What a violation marker says: kind, part, value, station."""
    what = f"{v.part} {v.side}".strip()
    if v.kind == "steering":
        value = f"{v.worst:.1f} deg > {v.required:g} deg"
    else:
        value = f"{fmt.text(v.worst)} < {fmt.text(v.required)}"
    tag = "WARNING " if v.severity == "warning" else ""
    return f"{tag}{v.kind}: {what} {value} at station {fmt.text(v.station, 1)}"


def features_for(result: RouteResult, settings: Settings, version: str, fmt: DrawingLengths | None = None,
                 block: str = "", labels: str = "violations") -> list[Feature]:
    """Everything drawn for one route: tracks, envelope, snapshots, violations, labels.

    ``block`` names the aircraft symbol the snapshots insert (:func:`symbol_block`).
    ``labels`` (:data:`dxfturn.present.annotation.LABELS`): ``violations`` gives a
    direction its label and verdict line only when it has violations or warnings,
    ``all`` always.
    """
    fmt = fmt or DrawingLengths()
    settings = result.settings or settings
    code = settings.aircraft_code
    # every layer of a route's own is its role's (the template's {role}); fillets and
    # their corrections are pavement, whatever moves over them
    role = result.route.role
    feats = []
    h = text_height(settings)
    for dr in result.directions:
        sw = dr.sweep
        # a network movement draws from where it is checked: its history is another's
        start, end = drawn_stretch(result.route, sw) if dr.direction == "FWD" else (0.0, math.inf)
        keep = (sw.stations >= start) & (sw.stations <= end)
        # a push-back's tug area: on the tug layer, and in the envelope (unioned once)
        tug = sw.tug_area(start=start, end=end) if sw.tug is not None else None
        if keep.sum() >= 2:
            # exact samples and the closed area: the run draws each layer's shared ink once
            # and fits it (dxfturn.present.ink.drawn_once)
            for tr in sw.tracks():
                feats.append(Feature(tr.key, "polyline", code, dr.direction, points=tr.points[keep],
                                     name=tr.name, role=role, share=True))
            if settings.envelope:
                envelope = closed_envelope(sw.envelope(start=start, end=end, tug_area=tug), settings.paper)
                feats.append(Feature("envelope", "polygon", code, dr.direction, role=role, geometry=envelope,
                                     hatch=True, outline=False, name="swept envelope", share=True))
        snaps = [(st, u, psi) for st, u, psi in sw.snapshots(settings.snapshot_every) if start <= st <= end]
        for st, u, psi in snaps:
            feats.append(Feature("snapshots", "insert", code, dr.direction, points=np.array([u]), role=role,
                                 rotation=psi, block=block, name=f"aircraft at station {st:.0f} m", share=True))
        feats += tug_features(sw, snaps, start, end, code, dr.direction, role, settings.paper, tug)
        for a, b in dr.steering_exceeded:
            st = even_stations(a, b, 0.5)
            feats.append(Feature("steering", "polyline", code, dr.direction, role=role,
                                 points=sw.guideline.point(st), share=True,
                                 name="nose-wheel steering limit exceeded"))
        feats += violation_features(dr, code, h, fmt, role)
        feats += fillet_features(dr, code, h, fmt)
        n_fail, n_warn = len(dr.violations), len(dr.checks.violations) - len(dr.violations)
        if labels != "all" and not (n_fail or n_warn):
            continue      # a clean movement draws its tracks, not a "no violations" label
        # labels at the start of the route, placed beside it by annotation.place_labels
        p0 = sw.guideline.point(np.array([min(max(start, 0.0), sw.guideline.length)]))[0]
        text = label_text(result.route, settings, dr.direction, version, fmt)
        feats.append(Feature("label", "text", code, dr.direction, anchor=p0, height=h, text=text, role=role))
        verdict = violations_text(n_fail)
        if n_warn:
            verdict += ", " + counted(n_warn, "warning")
        feats.append(Feature("violations", "text", code, dr.direction, anchor=p0, role=role,
                             height=1.5 * h, severity="violation" if n_fail else ("warning" if n_warn else "pass"),
                             text=f"{movement_title(result.route, dr.direction)}: {verdict}"))
    if result.directions:
        feats += correction_features(result, code, h, fmt)
    return feats


def tug_features(sw: Sweep, snaps: list[tuple[float, np.ndarray, float]], start: float, end: float, code: str,
                 direction: str, role: str, paper: PlotScale, swept: shapely.Geometry | None = None) -> list[Feature]:
    """A towed movement's tug (nothing for a movement under the aircraft's own power).

    Its outline at each aircraft snapshot (``snaps``: station, position, heading; the
    outline carries the snapshot's position and heading, so that
    :func:`dxfturn.present.ink.drawn_once` leaves it out with its snapshot), where the tug stands
    at the nose gear at the nose-wheel angle (:meth:`dxfturn.motion.towing.TowedMotion.tug_points`),
    and the outline of the area it sweeps over the drawn stretch ``start``-``end``
    (:meth:`~dxfturn.motion.sweep.Sweep.tug_outlines`, which the swept envelope holds
    too), closed and thinned like the envelope. ``swept`` is that area when the caller
    has it already (:meth:`~dxfturn.motion.sweep.Sweep.tug_area`, which the envelope
    takes in too), so that it is unioned once.
    """
    if sw.tug is None:
        return []
    feats = []
    if snaps:
        rings = sw.motion.tug_points(np.asarray([st for st, _, _ in snaps], float), sw.tug)
        for (st, u, psi), ring in zip(snaps, rings):
            feats.append(Feature("tug", "polyline", code, direction, points=np.asarray(ring), closed=True,
                                 role=role, name=f"tug at station {st:.0f} m", anchor=np.asarray(u),
                                 rotation=psi, share=True))
    dense = sw.dense_stations()
    dense = dense[(dense >= start) & (dense <= end)]
    if len(dense) >= 2:
        area = closed_envelope(sw.tug_area(start=start, end=end) if swept is None else swept, paper)
        feats.append(fitted_area(Feature("tug", "polygon", code, direction, role=role,
                                         name="area swept by the tug"), area, paper))
    return feats


def closed_envelope(envelope: shapely.Geometry, paper: PlotScale) -> shapely.Geometry:
    """A swept area closed by :attr:`PlotScale.envelope_closing`: it fills the scallops
    between the outlines a tug's area is the union of, 0.5 m apart, which the true
    swept area does not have (the aircraft's envelope has none:
    :func:`dxfturn.geom.sweeparea.swept_area`), and the notches between movements."""
    r = paper.envelope_closing
    return envelope.buffer(r, quad_segs=8).buffer(-r, quad_segs=8)


def drawn_stretch(route: Route, sw: Sweep) -> tuple[float, float]:
    """Stations over which a route's tracks are drawn.

    A whole route as drawn; a network movement from where it is checked to the end of
    its own edges (what comes before and after is another movement's). A junction
    movement, onto another centerline, only over the stretch its curves influence:
    a datum length before the first curve to where the last one's deviation has
    decayed (nothing when it has no curve: the centerline movements draw it).
    """
    start, end = route.check_from, route.draw_to
    mv = route.movement
    if mv is not None and mv.notes[0] == "junction":
        curves = [c for c in sw.curves if c.station_start >= start - 1e-6 and c.station_start <= end]
        if not curves:
            return 0.0, -1.0
        start = max(start, min(c.station_start for c in curves) - sw.motion.d)
        end = min(end, max(c.influence_end for c in curves))
    return start, end


def violation_features(dr: DirectionResult, code: str, h: float, fmt: DrawingLengths,
                       role: str = "taxi") -> list[Feature]:
    """The offending stretch of each track (exact, for :func:`dxfturn.present.ink.drawn_once`
    to draw once and fit), a marker and a label at each worst point (labels at one place
    are merged and placed by :func:`dxfturn.present.annotation.place_labels`), on the
    violations layer of the route's ``role``."""
    feats = []
    tracks = violation_tracks(dr.sweep.motion, dr.checks.violations)
    for v, track in zip(dr.checks.violations, tracks):
        severity = "violation" if v.severity == "violation" else "warning"
        # exact: movements through one place share its stretch (dxfturn.present.ink)
        feats.append(Feature("violations", "polyline", code, dr.direction, points=track, severity=severity,
                             name=f"{v.kind} {v.part} {v.side}", role=role, share=True))
        at = np.array([[v.x, v.y]])
        feats.append(Feature("violations", "circle", code, dr.direction, points=at, radius=0.8 * h,
                             severity=severity, role=role, share=True))
        feats.append(Feature("violations", "text", code, dr.direction, anchor=at[0],
                             height=h, severity=severity, text=violation_text(v, fmt), role=role))
    return feats


def fillet_key(method: str) -> str:
    """Layer template key of a fillet method."""
    return "fillet_" + method.replace("-", "_")


def correction_key(method: str) -> str:
    """Layer template key of a handbook method's corrections (the corrected set)."""
    return fillet_key(method) + "_correction"


def proof_text(verified: bool | None, margin: float | None, fmt: DrawingLengths) -> str:
    """A claim's proof as a label says it: verified or not, and its smallest margin."""
    out = {True: "verified", False: "NOT verified", None: "not proved"}[verified]
    return out if margin is None else out + f", min margin {fmt.text(margin)}"


def correction_features(result: RouteResult, code: str, h: float, fmt: DrawingLengths) -> list[Feature]:
    """Each handbook method's route correction, whole, on its correction layer.

    The corrected set (the method's fillets, the verified curve corrections in their
    proposals' place, the envelope patches) is drawn piece by piece as it is proved:
    pave this layer alone and the route's check passes when the label says verified.
    """
    feats = []
    direction = result.directions[0].direction
    for method, rp in result.proofs.items():
        cor = rp.corrected
        if cor is None or not cor.pave:
            continue
        key = correction_key(method)
        for poly in cor.pave:
            feats.append(Feature(key, "polygon", code, direction, geometry=poly, hatch=True, pave=True,
                                 name=f"{method} corrected set pavement"))
        patches = len(polygons(*(g for g, _ in rp.patches)))
        what = ([f"curve{'s' * (len(cor.curves) > 1)} {', '.join(str(c + 1) for c in cor.curves)} corrected"]
                if cor.curves else []) + ([f"{patches} envelope patch{'es' * (patches != 1)}"] if patches else [])
        where = np.asarray(max(cor.pave, key=lambda g: g.area).representative_point().coords)[0]
        feats.append(Feature(key, "text", code, direction, anchor=where, height=0.8 * h, text=(
            f"{method} fillets corrected over route {result.route.id} ({', '.join(what)}): "
            f"{proof_text(cor.verified, cor.min_margin, fmt)}; pave this layer's "
            f"{counted(len(cor.pave), 'piece')}, {fmt.area_text(sum(g.area for g in cor.pave))}")))
    return feats


def fillet_features(dr: DirectionResult, code: str, h: float, fmt: DrawingLengths) -> list[Feature]:
    """Each fillet proposal: its new pavement edge (lines and arcs), the pavement it adds
    hatched (exactly what was proved: pave it and the proof holds), and a label saying
    what it is and whether re-sweeping proves it."""
    feats = []
    curves = {c.index: c for c in dr.sweep.curves}
    for index, cf in dr.fillets.items():
        for p in cf.proposals:
            drawn = p.drawn
            key = fillet_key(p.method)
            if not p.applies and index in curves:
                # no geometry: say so where the fillet would be, on the curve
                c = curves[index]
                mid = dr.sweep.centerline.point(np.array([(c.station_start + c.station_end) / 2.0]))[0]
                feats.append(Feature(key, "text", code, dr.direction, anchor=mid,
                                     height=0.8 * h, text=f"{p.method} fillet not applicable: {p.not_applicable}"))
                continue
            if not drawn:
                continue
            if p.edge:
                feats.append(Feature(key, "edge", code, dr.direction, geometry=p.edge,
                                     name=f"{p.method} fillet edge ({p.side} side)"))
            for poly in drawn:
                feats.append(Feature(key, "polygon", code, dr.direction, geometry=poly, hatch=True, pave=True,
                                     name=f"{p.method} fillet pavement"))
            feats += curve_correction_features(p, index, code, dr.direction, h, fmt)
            q = p.quantities
            size = (f"r {fmt.text(q.get('r'))}, l {fmt.text(q.get('l'))}" if p.method.startswith("icao") else
                    f"F {fmt.text(q.get('F'))}, L {fmt.text(q.get('L'))}" if p.method == "faa" else
                    f"r {fmt.text(q['r'])}" if q.get("r") is not None else "tyre-edge envelope")
            patches = len(polygons(*p.patches))
            if patches:
                size += f" + {patches} route patch{'es' * (patches > 1)}"
            proof = proof_text(p.verified, p.min_margin, fmt)
            area = fmt.area_text(p.added_area)
            where = np.asarray(drawn[0].representative_point().coords)[0]
            feats.append(Feature(key, "text", code, dr.direction, anchor=where, height=0.8 * h,
                                 text=f"{p.method} fillet ({p.side}): {size}; {proof}; +{area}"))
    return feats


def curve_correction_features(p: FilletProposal, index: int, code: str, direction: str, h: float,
                              fmt: DrawingLengths) -> list[Feature]:
    """A curve's correction: its new edge and a label, on the method's correction layer.

    Its pavement is drawn there as part of the route's corrected set
    (:func:`correction_features`), which is what is proved on the whole route.
    """
    corr = p.correction
    if corr is None or not corr.edge:
        return []
    key = correction_key(p.method)
    feats = [Feature(key, "edge", code, direction, geometry=corr.edge,
                     name=f"{p.method} corrected fillet edge, curve {index + 1}")]
    where = np.asarray(corr.fill.representative_point().coords)[0]
    q = corr.params
    change = (f"tangents x{q['scale']:.3f}" if corr.kind == "longer tangents" else f"arc r {fmt.text(q['r'])}")
    feats.append(Feature(key, "text", code, direction, anchor=where, height=0.8 * h,
                         text=f"{p.method} fillet curve {index + 1} corrected ({change}): "
                              f"{proof_text(corr.verified, corr.min_margin, fmt)} on the curve; +"
                              f"{fmt.area_text(corr.added_area)}"))
    return feats



# -- heights -----------------------------------------------------------------------------

def reached(results: list[RouteResult]) -> dict[str, tuple[float, float]]:
    """The obstacles a movement came within reach of (by handle), each with the point
    on the aircraft that came nearest to it (local metres): the nearest obstacle of each
    part, every obstacle violation's and every over- or under-flight's object."""
    near: dict[str, tuple[float, tuple[float, float]]] = {}

    def add(handle: str | None, value: float | None, x: float, y: float) -> None:
        if handle is not None and value is not None and (handle not in near or value < near[handle][0]):
            near[handle] = (value, (x, y))

    for rr in results:
        for dr in rr.directions:
            for e in dr.checks.min_obstacle_clearance.values():
                if isinstance(e, dict):
                    add(e.get("obstacle"), e.get("value"), e.get("x", 0.0), e.get("y", 0.0))
            for v in dr.checks.violations:
                if v.kind == "obstacle":
                    add(v.obstacle, v.worst, v.x, v.y)
    for _, _, o in run_overflights(results):
        add(o.obstacle, o.plan_distance, o.x, o.y)
    return {h: xy for h, (_, xy) in near.items()}


def height_features(results: list[RouteResult], obstacles: list[Obstacle], code: str, h: float,
                    fmt: DrawingLengths) -> list[Feature]:
    """The heights used, as labels on the ``heights`` layer of aircraft ``code``.

    At each place where a part passes over or under an object, one label
    (:func:`overflight_text`, once per part, object and text: several movements over
    one spot say it once); for each object with a known height that a movement came
    within reach of (:func:`reached`), its height (:func:`height_text`) at its point
    nearest to the aircraft. Nothing without known heights: a run without them draws
    as before.
    """
    by_handle = {o.handle: o for o in obstacles}
    feats, seen = [], set()
    for _, _, o in run_overflights(results):
        ob = by_handle.get(o.obstacle)
        text = overflight_text(o, ob.layer if ob is not None else f"object {o.obstacle}", fmt)
        where = (round(o.x), round(o.y))
        if (text, where) in seen:
            continue
        seen.add((text, where))
        feats.append(Feature("heights", "text", code, anchor=np.array([o.x, o.y]), height=h, text=text,
                             name=f"{o.label} {o.how} {o.obstacle}"))
    for handle, xy in reached(results).items():
        ob = by_handle.get(handle)
        if ob is None or ob.band is None or not ob.band.known:
            continue
        spot = nearest_points(ob.geometry, shapely.Point(xy))[0]
        feats.append(Feature("heights", "text", code, anchor=np.array([spot.x, spot.y]), height=0.8 * h,
                             text=f"{ob.layer} {height_text(ob.band, fmt)}", name=f"height of {handle}"))
    return feats


def place_features(places: Sequence[RankedPlace], code: str, h: float) -> list[Feature]:
    """The numbered marker of each violation place (the run's one list,
    :attr:`dxfturn.pipeline.Result.places`): a ring around its worst point with the
    place's number inside, on the violations layer of the role of the movement failing
    worst there. The report, the terminal and the preview give the same numbers."""
    feats = []
    for p in places:
        text, th = str(p.number), 1.2 * h
        called = f"violation place {p.number}" + (f" {p.name}" if p.name else "")
        w = 0.75 * th * len(text)          # annotation.CHAR_WIDTH: a generous estimate
        at = np.array([[p.worst.x, p.worst.y]])
        direction = p.worst.direction or "FWD"
        feats.append(Feature("violations", "circle", code, direction, points=at, radius=max(1.6 * h, 0.6 * w + 0.5 * h),
                             severity="violation", role=p.role, name=called))
        # not anchored: the number sits in its ring, where no label is placed
        feats.append(Feature("violations", "text", code, direction, points=at + [[-w / 2, th / 2]], height=th,
                             text=text, severity="violation", role=p.role, name=called))
        if p.name:      # the place in the drawing's words, as the report and the terminal say it
            feats.append(Feature("violations", "text", code, direction, anchor=at[0], height=0.8 * h,
                                 text=f"place {p.number}: {p.name}", severity="violation", role=p.role,
                                 name=called))
    return feats
