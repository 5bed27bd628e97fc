"""One dxfturn run as a library call: read the drawing once, then analyse each aircraft.

Contract: :func:`run` validates the options, reads the drawing
(:func:`dxfturn.pipeline.reading.read`) and returns a :class:`Result` per aircraft (a
:class:`FleetResult` for several); it writes nothing. Lengths given in :class:`Options`
are in the drawing's units; the core works in metres.
"""
from __future__ import annotations

import copy
import math
from dataclasses import fields, replace
from pathlib import Path
from typing import TYPE_CHECKING, Callable, TypeVar

import numpy as np

from dxfturn import __version__
from dxfturn.analysis.ends import end_turns
from dxfturn.analysis.network import analyse_network
from dxfturn.analysis.route import analyse_route, analyse_routes, measured
from dxfturn.analysis.settings import Settings, stand_depth
from dxfturn.analysis.stands import stand_ends, stand_listing
from dxfturn.checks.gear import gear_points, tyre_edges
from dxfturn.collector import fewer_collections
from dxfturn.errors import DxfturnError
from dxfturn.model import Route
from dxfturn.io.templates import load_symbol, load_template, symbol_block_name
from dxfturn.model import PATHS_NAMED, LeftOut, MovementEdge, MovementInfo, Stand
from dxfturn.motion import network
from dxfturn.motion.movements import NO_APPROACH
from dxfturn.motion.runways import on_runways, runway_edges
from dxfturn.motion.stands import StandEnd, at_stands, pushback_radius
from dxfturn.parallel import each_job
from dxfturn.pipeline.cache import analyse_cached
from dxfturn.pipeline.fleet import fleet_aircraft
from dxfturn.pipeline.options import DRAWING_SETTINGS, Options
from dxfturn.pipeline.reading import Reading, read
from dxfturn.pipeline.result import FleetResult, Result
from dxfturn.pipeline.store import remembered
from dxfturn.present import draw
from dxfturn.present.annotation import place_labels
from dxfturn.present.network import run_places
from dxfturn.present.corners import corner_features
from dxfturn.present.ink import drawn_once
from dxfturn.rules.aircraft import aircraft_for_run
from dxfturn.rules.aircraft.twins import twins
from dxfturn.rules.corners import corner_radius
from dxfturn.rules.standards.turnpad import turn_pad_clearance
from dxfturn.geom.guideline import Guideline
from dxfturn.geom.joints import round_corners
from dxfturn.units import DrawingLengths, to_units

if TYPE_CHECKING:
    from collections.abc import Iterator, Mapping, Sequence
    from dxfturn.io.read.document import Drawing
    from dxfturn.rules.aircraft import Aircraft

#: Options that no movement reads: how a run is carried out or drawn (the key of the
#: movements kept in an incremental check's store leaves them out).
ONLY_RUN = ("jobs", "cache", "draw", "label") + DRAWING_SETTINGS
#: What :func:`run_each` keeps of each aircraft's result.
T = TypeVar("T")


def run(source: str | Path, aircraft: str | Path | Aircraft | Sequence[str | Path | Aircraft],
        options: Options | None = None, progress: Callable[[str], None] | None = None,
        **kw) -> Result | FleetResult:
    """Analyse a drawing: read it, sweep every route, check, propose and prove fillets.

    Parameters
    ----------
    source : str or Path
        The DXF drawing.
    aircraft : str, Aircraft or list
        An aircraft (or its code, designator, name or TOML file), or a fleet: a list,
        codes separated by commas, or a fleet TOML file (:func:`fleet_aircraft`).
    options : Options, optional
    progress : callable, optional
        Called with a short text as the run goes.
    **kw
        :class:`Options` fields, overriding ``options``.

    Returns
    -------
    Result or FleetResult
        A FleetResult when more than one aircraft is given.
    """
    results = run_each(source, aircraft, lambda n, result: result, options, progress, **kw)
    return results[0] if len(results) == 1 else FleetResult(results)


def run_each(source: str | Path, aircraft: str | Path | Aircraft | Sequence[str | Path | Aircraft],
             keep: Callable[[int, Result], T], options: Options | None = None,
             progress: Callable[[str], None] | None = None, figures: bool = True,
             keep_in_workers: bool = False, **kw) -> list[T]:
    """:func:`run`, keeping of each aircraft's :class:`Result` only what ``keep`` takes.

    ``keep(n, result)`` is called with each aircraft's index in the fleet and its result
    as soon as that aircraft is done (not in the fleet's order: with ``jobs`` the largest
    first, a twin right after the aircraft whose results it is given); the result is
    then let go, so a fleet holds one result at a time (``jobs`` results with ``jobs``,
    and an aircraft's while its twins are given its results) beside what ``keep`` keeps.
    ``figures`` False says that ``keep`` reads no curve's figures and no drawing
    stations (a compatibility study): a fleet's worker processes then do not make them
    (:func:`dxfturn.analysis.route.measured`). ``keep_in_workers`` says that ``keep``
    is a function of its arguments alone whose value pickles (a study's facts): with
    ``jobs`` it is then called in the worker process that made the result, and only
    its value is sent back (on Krakow's network a light type's result is 3.6 MB pickled,
    its facts 0.1 MB; the result's trip cost some 0.4 CPU s of an aircraft's 4). The other
    parameters are :func:`run`'s.

    Returns
    -------
    list
        What ``keep`` returned for each aircraft, in the fleet's order.
    """
    names = {f.name for f in fields(Options)}
    bad = sorted(set(kw) - names)
    if bad:
        raise TypeError(f"unknown option(s) {', '.join(bad)}")
    opt = Options(**{**(vars(options) if options else {}), **kw})
    opt.validate()
    say = progress or (lambda text: None)
    template = load_template(opt.layers)
    fleet = [aircraft_for_run(a) for a in fleet_aircraft(aircraft)]
    with fewer_collections():
        reading = read(source, opt, template, say)
        kept = dict(_each(fleet, opt, reading, say, keep, figures, keep_in_workers))
    return [kept[n] for n in range(len(fleet))]


def _each(fleet: list, opt: Options, reading: Reading, say: Callable[[str], None], keep: Callable[[int, Result], T],
          figures: bool = True, in_workers: bool = False) -> Iterator[tuple[int, T]]:
    """(index, what ``keep`` takes of its result) of each aircraft of ``fleet`` as it is
    done (:func:`run_each`), holding no result after ``keep`` has it but while its twins
    are made from it; with ``figures``, the curves' figures and drawing stations of an
    aircraft analysed in a worker process are made there (read here, they would be made
    one after the other); with ``in_workers``, ``keep`` is called there too."""
    def one(n: int, ac: Aircraft, aircraft_notes: list, o: Options = opt, twin: Result | None = None) -> Result:
        tell = say if len(fleet) == 1 else (lambda text: say(f"{ac.code} ({n + 1} of {len(fleet)}): {text}"))
        return _analyse(ac, aircraft_notes, o, reading, tell, twin)

    if len(fleet) == 1:
        yield 0, keep(0, one(0, *fleet[0]))
        return
    # an aircraft whose analysis data is an earlier one's is not analysed again: it is
    # given that one's results (rules.aircraft.twins), right after that one is done
    same = twins([ac for ac, _ in fleet])
    own = [n for n in range(len(fleet)) if same[n] is None]
    twins_of = {n: [m for m in range(len(fleet)) if same[m] == n] for n in own}

    def kept(n: int, result: Result, o: Options = opt) -> Iterator[tuple[int, T]]:
        """``keep`` of ``result``, then of each of its twins' (made from it, one at a time)."""
        yield n, keep(n, result)
        for m in twins_of[n]:
            yield m, keep(m, one(m, *fleet[m], o=o, twin=result))

    if opt.jobs == 1:
        for n in own:
            yield from kept(n, one(n, *fleet[n]))
        return
    # one aircraft per process, the largest first (the longest runs, not left to the
    # end), each result taken as it comes; the drawing stays in this process
    serial = replace(opt, jobs=1)
    order = sorted(own, key=lambda n: -fleet[n][0].wingspan)

    def worked(n: int) -> Result | list[tuple[int, T]]:
        result = one(n, *fleet[n], o=serial)
        if in_workers:
            return list(kept(n, result, serial))
        for r in result.routes if figures else ():
            measured(r)
        return replace(result, drawing=None, template=None, network=None)

    done = each_job(worked, order, opt.jobs, lambda n, total: say(f"aircraft analysed: {n} of {total}"))
    if in_workers:
        for pairs in done:
            yield from pairs
        return
    # (map, not a generator expression: that would hold the last result while the next is awaited)
    made = map(lambda r: replace(r, drawing=reading.drawing, template=reading.template,
                                 network=reading.network), done)
    for n, result in zip(order, made):
        yield from kept(n, result)
        del result


def _analyse(ac: Aircraft, aircraft_notes: list, opt: Options, reading: Reading,
             say: Callable[[str], None], twin: Result | None = None) -> Result:
    """One aircraft's analysis of a drawing already read; with ``twin``, the run of an
    aircraft with the same analysis data (:mod:`dxfturn.rules.aircraft.twins`), whose
    results are this one's (:func:`_twin_results`)."""
    drawing, net, pavement, obstacles = reading.drawing, reading.network, reading.pavement, reading.obstacles
    k = drawing.metres_per_unit
    # the movements depend on the datum only; the settings are then built once, for them
    skipped = []        # what was left out: the run is incomplete, the routes analysed are not
    left = []           # the same, typed (LeftOut), in the same order
    kept: list[str] = []     # the store's warnings on the movements (opt.cache)
    if net is not None:
        radius, why = corner_radius(ac, reading.standard, opt.guide)
        fits = None         # the corners' arcs at this radius: an incremental check keeps them
        if opt.cache is not None:
            fits, kept = remembered(opt.cache, "corners", (net, radius), lambda: network.corner_fits(net, radius))
        net = network.for_radius(net, radius, fits)
        d = ac.datum_length(opt.guide)
        ends = stand_ends(net, reading.sites, stand_depth(ac), opt.stand_departure, reading.pushback, d)
        make = lambda: _network_movements(net, ends, ac, opt, reading, why, d)      # noqa: E731
        if opt.cache is None:
            net, ends, turns, found, skipped, left = make()
        else:
            (net, ends, turns, found, skipped, left), more = remembered(
                opt.cache, "movements", _movements_reads(reading, ac, opt, radius, why, ends), make)
            kept += more
    else:
        found, piece_corners = _rounded(reading.pieces, ac, reading.standard, opt, drawing, left)
        found = [_lined_up(r, ac, reading, opt) for r in found]
        ends, turns = {}, []
    settings = opt.settings(k, ac, reading.standard, reading.standard_reason,
                            reading.template.input.get("context", {}), found, network=net is not None,
                            sites=reading.sites)
    _check_work(found, settings, k, drawing.units)
    warnings = list(drawing.warnings) + aircraft_notes + list(settings.warnings) + list(reading.warnings)

    fmt = DrawingLengths(k, drawing.units)
    results, groups, cached = [], [], None
    if net is not None and Settings.travelled(tuple(opt.directions), opt.two_way) != ("FWD",):
        warnings.append("network movements cover both directions of travel: --reverse and "
                        "--both-directions do not apply (--pieces analyses polylines that way)")
    if twin is not None and [r.id for r in twin.found] == [r.id for r in found]:
        say(f"the same analysis data as {twin.settings.aircraft.code}: its results, not analysed again")
        results, groups = _twin_results(twin, ac, settings, found)
    elif opt.cache is not None:         # incremental: unchanged movements from the store
        results, linked, cached = analyse_cached(found, settings, pavement, obstacles, opt.cache, net is not None,
                                                 say, opt.jobs)
        cached.warnings[:0] = kept
        groups = linked if net is not None else []
    elif net is not None:
        results, groups = analyse_network(found, settings, pavement, obstacles, progress=say, jobs=opt.jobs)
    elif opt.jobs == 1:
        for n, route in enumerate(found):
            where = f"route {route.id} ({n + 1} of {len(found)})"
            say(f"{where}: sweeping and checking")
            results.append(analyse_route(route, settings, pavement, obstacles,
                                         progress=lambda msg, where=where: say(f"{where}: {msg}")))
    else:
        results = analyse_routes(found, settings, pavement, obstacles, opt.jobs,
                                 lambda n, total: say(f"routes analysed: {n} of {total}"))
    listing = [] if net is None else stand_listing(net, reading.sites.stands, ends, found, stand_depth(ac))
    left += _stands_left(listing, reading, net is not None)
    skipped = [w.reason for w in left]
    # the violation places, made once: the drawing numbers them as the report and preview do
    places = run_places(results, drawing, settings.aircraft_code, net)
    corners = [j for r in found if r.movement is not None for _, j in r.movement.corners] \
        if net is not None else piece_corners
    features, blocks = _drawn(results, corners, obstacles, places, settings, opt, fmt) if opt.draw else ([], [])
    return Result(drawing, settings, results, features, blocks, warnings,
                  reading.template, reading.layers, found, net, groups, list(reading.incomplete) + skipped,
                  None if pavement is None else pavement.geometry, obstacles, reading.accounting,
                  list(reading.near_misses), tuple(opt.ignore_types), not_analysed=skipped,
                  stands=listing, end_turns=turns if net is not None else [], places=places, drawn=opt.draw,
                  cache_stats=cached, left_out=tuple(left))


def _network_movements(net: network.Network, ends: dict, ac: Aircraft, opt: Options, reading: Reading,
                       why: str, d: float) -> tuple:
    """An aircraft's movements on its network ``net`` (the reading's, for its corner
    radius), with stand ends ``ends``: (net, ends, the end turns, the routes, the reasons
    and the typed parts left out). They read the network, the stands, the pavement (the
    end turns), the aircraft, the options and the drawing's frame, never the obstacles:
    an incremental check keeps them in its store (:func:`dxfturn.pipeline.store.remembered`).
    ``net`` and ``ends`` are returned with the rest so that what is kept refers to them;
    ``d`` is the aircraft's datum length."""
    drawing, pavement = reading.drawing, reading.pavement
    skipped: list[str] = []
    towed = network.for_radius(reading.network, pushback_radius(ac.nose_gear_to_main_gear))
    runway = runway_edges(net, reading.template.context_layers("runway"))
    turns = [] if (opt.path or opt.from_point or opt.to_point) else end_turns(
        net, ends, runway, pavement, ac, reading.standard, opt.guide)
    found = _movements(net, opt, d, drawing, ends, towed, (runway, lined_up(ac, reading.standard, opt.guide),
                                                           stops_short(ac, reading.standard, opt.guide)),
                       [t.movement for t in turns if t.movement is not None], skipped)
    left = at_stands_left(skipped, ends, _stands(reading))
    left += corner_left_out(net, drawing, why)
    return net, ends, turns, found, skipped, left


def _movements_reads(reading: Reading, ac: Aircraft, opt: Options, radius: float, why: str, ends: dict) -> tuple:
    """Everything :func:`_network_movements` reads, for its key in the store: the network
    (at ``radius``, for ``why``), the stand ends (the stands and the buildings as they were
    read), the stands, the pavement, the aircraft, the standard, the runway layers (sorted:
    a set's order is not the same in every process), the drawing's frame, and the options
    but those that only run or draw (:data:`ONLY_RUN`)."""
    drawing, pavement = reading.drawing, reading.pavement
    return (reading.network, radius, why, ends, _stands(reading), getattr(pavement, "geometry", pavement), ac,
            reading.standard, sorted(reading.template.context_layers("runway")), drawing.origin,
            drawing.metres_per_unit, drawing.units,
            {f.name: getattr(opt, f.name) for f in fields(opt) if f.name not in ONLY_RUN})


def _stands(reading: Reading) -> tuple:
    """The stands read (none without stand layers)."""
    return reading.sites.stands if reading.sites is not None else ()


def _drawn(results: list, corners: list, obstacles: list, places: list, settings: Settings, opt: Options,
           fmt: DrawingLengths) -> tuple[list, list]:
    """What the run draws (features, in local metres) and the aircraft symbol's block."""
    h = draw.text_height(settings)
    block = symbol_block_name(settings.aircraft_code)
    features = []
    for res in results:
        features.extend(draw.features_for(res, settings, __version__, fmt, block, opt.label))
    features = drawn_once(features, settings.paper, settings.snapshot_every)
    features += corner_features(corners, settings.aircraft_code, h, fmt)
    features += draw.height_features(results, obstacles, settings.aircraft_code, h, fmt)
    features += draw.place_features(places, settings.aircraft_code, h)
    return place_labels(features, h), [draw.symbol_block(settings, load_symbol(), block)]


def _twin_results(twin: Result, ac: Aircraft, settings: Settings, found: list[Route]) -> tuple[list, list]:
    """The route results and curve groups of ``twin`` as this aircraft's.

    A copy in which the twin's aircraft, settings and routes are this run's own (equal in
    everything an analysis reads: :func:`dxfturn.rules.aircraft.twins.analysis_key`, and
    the movements made from them), each result marked ``bounded_by`` the twin's code.
    """
    memo = {id(twin.settings.aircraft): ac, id(twin.settings): settings}
    memo.update({id(a): b for a, b in zip(twin.found, found)})
    results, groups = copy.deepcopy((twin.routes, twin.curve_groups), memo)
    for r in results:
        r.bounded_by = r.bounded_by or twin.settings.aircraft.code
    return results, groups


def _check_work(found: list, settings: Settings, k: float, units: str) -> None:
    """Refuse a step or snapshot spacing that would draw more than can be meant."""
    total = sum(r.guideline.length for r in found) * len(settings.directions)
    if total / settings.step > 2.0e6:
        raise DxfturnError(f"--step {to_units(settings.step, k):g} would draw {total / settings.step:.3g} points "
                           f"per track over {to_units(total, k):.4g} {units} of routes; give a larger step (results "
                           "do not depend on it), or check the centerlines' lengths")
    if total / settings.snapshot_every > 20000:
        raise DxfturnError(f"--snapshot-every {to_units(settings.snapshot_every, k):g} would place "
                           f"{total / settings.snapshot_every:.3g} aircraft snapshots; give a larger spacing")


def _movements(net: network.Network, opt: Options, d: float, drawing: Drawing, ends: dict,
               towed: network.Network | None = None, runway: tuple = (frozenset(), None),
               turns: Sequence[network.Movement] = (), skipped: list | None = None) -> list[Route]:
    """Network movements as routes to analyse (see :mod:`dxfturn.motion.network`), for
    an aircraft whose datum is ``d`` metres ahead of its main gear; at the stand ends
    ``ends`` (:func:`dxfturn.analysis.stands.stand_ends`) its push-backs and taxi-outs
    replace the forward departures (:func:`dxfturn.motion.stands.at_stands`)."""
    if opt.path:
        mvs = [network.path_movement(net, network.path_states(net, opt.path), d)]
    elif opt.from_point or opt.to_point:
        if not (opt.from_point and opt.to_point):
            raise DxfturnError("--from and --to go together: give both points")
        a, b = drawing.to_local(np.array([opt.from_point, opt.to_point], float))
        mvs = [network.path_movement(net, network.shortest_states(net, a, b), d)]
    else:
        mvs = on_runways(net, at_stands(net, network.movements(net, d), ends, d, towed=towed, skipped=skipped),
                         runway[0], d, *runway[1:])
        numbers = [int(mv.id[1:]) for mv in mvs if mv.id[1:].isdigit()]
        for n, mv in enumerate(turns):      # the 180-degree turns at the ends (analysis.ends)
            mv.id = f"M{max(numbers, default=0) + n + 1}"
            mvs.append(mv)
    if opt.routes:
        wanted = {str(h).upper() for h in opt.routes}
        mvs = [mv for mv in mvs if wanted & {h.upper() for h in mv.handles(net)}]
        if not mvs:
            raise DxfturnError(f"--route {', '.join(opt.routes)}: no movement of the network passes that entity")
    routes = []
    for mv in mvs:
        mv.notes = [_where(note, net, drawing) for note in mv.notes]
        handles = mv.handles(net)
        r = Route(id=mv.id, handle=handles[0], handles=handles, layer=net.edges[mv.states[0][0]].layer,
                  guideline=mv.guideline, movement=mv)
        r.movement_info = movement_info(net, mv)
        routes.append(r)
    return routes


def _rounded(pieces: Sequence[Route], ac: Aircraft, standard: str, opt: Options, drawing: Drawing,
             left: list[LeftOut]) -> tuple[list[Route], list]:
    """The pieces (``--pieces``) with each vertex drawn without an arc turned as a corner
    (:func:`dxfturn.geom.joints.round_corners`), the corners made, and a
    :class:`~dxfturn.model.LeftOut` added to ``left`` for each piece left out because a
    corner's arc does not fit."""
    radius, why = corner_radius(ac, standard, opt.guide)
    k = drawing.metres_per_unit
    out, made = [], []
    for r in pieces:
        segs, joints, unfit = round_corners(r.guideline.segments, radius, math.radians(opt.max_kink),
                                            math.radians(network.MAX_CORNER))
        if unfit:
            xy = drawing.to_drawing(np.array([unfit[0][0]]))[0]
            left.append(LeftOut("centerline", f"centerline {r.id} not analysed: its corner at {xy[0]:.1f}, "
                                f"{xy[1]:.1f} ({abs(math.degrees(unfit[0][1])):.0f} deg) drawn without an arc cannot "
                                f"be turned at R {to_units(radius, k):.1f} {drawing.units} ({why}): {unfit[0][2]}",
                                route=r.id))
            continue
        if joints:
            notes = [f"{len(joints)} corner(s) drawn without an arc turned as R {to_units(radius, k):.1f} "
                     f"{drawing.units} arcs ({why})"]
            r = replace(r, guideline=Guideline(segs, list(r.guideline.gaps)), warnings=list(r.warnings) + notes)
        made += joints
        out.append(r)
    return out, made


def _stands_left(listing: Sequence, reading: Reading, network_run: bool) -> list[LeftOut]:
    """Why the run is incomplete at its stands: each stand no movement is made at, or
    every stand when the centerlines are analysed as pieces (a piece knows no stand)."""
    stands = _stands(reading)
    if not network_run:
        return [LeftOut("pieces", f"{len(stands)} stand(s) read, but the centerlines are analysed as pieces: no "
                        "taxi-in, push-back or taxi-out is made (draw the lead-ins to the taxilanes, or give "
                        "--network)", stands=tuple(st.name for st in stands))] if stands else []
    return [LeftOut("stand", f"stand {info.stand.name}: no movement analysed there ({info.note})",
                    stands=(info.stand.name,)) for info in listing if info.departure == "none"]


def at_stands_left(reasons: Sequence[str], ends: Mapping[int, StandEnd], stands: Sequence[Stand]) -> list[LeftOut]:
    """The reasons :func:`dxfturn.motion.stands.at_stands` gives for a push-back, or a
    taxi-out after one, that cannot be made, typed: each is about one stand end and says
    so by its label (``push-back from stand 12 not analysed: ...``, ``taxi-out after
    push-back M40 (stand 12) not analysed: ...``), the label being ``stand NAME`` for a
    stand read (:func:`dxfturn.analysis.settings.stand_at`); a stand end at a building
    names no stand. at_stands gives words only, so they are typed here, next to the call,
    and nowhere else (tests/test_compat_left_out.py holds every one to its stand)."""
    names = {f"stand {st.name}": st.name for st in stands}
    out = []
    for reason in reasons:
        code = "push-back" if reason.startswith("push-back from ") else "taxi-out"
        label = next((e.label for e in ends.values() if reason.startswith(f"push-back from {e.label} not analysed")
                      or f" ({e.label}) not analysed" in reason), "")
        out.append(LeftOut(code, reason, stands=(names[label],) if label in names else ()))
    return out


def lined_up(ac: Aircraft, standard: str, guide: str) -> float:
    """Where the datum stands, from a runway's end, when the aircraft is lined up there:
    a datum length, the rear-most wheel's distance behind the main gear and the
    wheel-to-edge clearance (:mod:`dxfturn.motion.runways`)."""
    return (ac.datum_length(guide) + max(0.0, -min(p[2] for p in tyre_edges(ac)))
            + turn_pad_clearance(ac, standard).value)


def stops_short(ac: Aircraft, standard: str, guide: str) -> float:
    """How far short of a runway's end the datum stops (:mod:`dxfturn.motion.runways`):
    a datum length, where the 180-degree turn there begins, or farther when the
    front-most wheel would then be nearer the runway's end edge than the wheel-to-edge
    clearance. That is a light aircraft whose datum length is shorter than the clearance
    (the AA1's nose wheel is at its cockpit, 1.25 m ahead of its main gear, against
    1.5 m): stopped a datum length short, it failed a margin at the runway's end that no
    aircraft is asked to keep there, since it turns before."""
    d = ac.datum_length(guide)
    front = max(p[2] for p in gear_points(ac))      # body x of the front-most wheel
    return max(d, front - d + turn_pad_clearance(ac, standard).value)


def _lined_up(r: Route, ac: Aircraft, reading: Reading, opt: Options) -> Route:
    """A piece on a runway layer as a runway movement is (:func:`on_runways`): checked
    from its lined-up start, its datum stopping :func:`stops_short` of its end."""
    if str(r.layer).upper() not in reading.template.context_layers("runway"):
        return r
    d, start = ac.datum_length(opt.guide), lined_up(ac, reading.standard, opt.guide)
    g = r.guideline
    if g.length - d <= start:
        return r
    # a piece too short to stop farther short still stops a datum length short
    stop = stops_short(ac, reading.standard, opt.guide)
    stop = stop if g.length - stop > start else d
    return replace(r, guideline=g.slice(0.0, g.length - stop), start_at=start,
                   warnings=list(r.warnings) + [f"a runway centre line: checked from the aircraft lined up at its "
                                                f"start (datum {start:.1f} m in) to its datum {stop:.1f} m short of "
                                                "its end (read as a piece, no 180-degree turn is checked at its "
                                                "ends: the network run checks them)"])


def _where(note: str, net: network.Network, drawing: Drawing) -> str:
    """A movement's note on a start with no approach, with its node's drawing coordinates."""
    if not note.startswith(NO_APPROACH + " "):
        return note
    node, rest = note[len(NO_APPROACH) + 1:].split(" ", 1)
    x, y = drawing.to_drawing(net.nodes[int(node)].xy[None, :])[0]
    return f"{NO_APPROACH} {node} ({x:.1f}, {y:.1f}) {rest}"


def corner_left_out(net: network.Network, drawing: Drawing, why: str) -> list[LeftOut]:
    """The corners the run could not turn, left out: one per corner whose arc does not
    fit (drawing coordinates; its two edges), and one per cause for the movements whose
    path cannot be joined (the first and last edges of each, in pairs: the reason names
    the first :data:`~dxfturn.model.PATHS_NAMED`, the record holds every one)."""
    k = drawing.metres_per_unit
    out, paths = [], {}
    for n, a, b, turn, reason in net.kinks:
        if turn:
            xy = drawing.to_drawing(net.nodes[n].xy[None, :])[0]
            out.append(LeftOut("corner", f"corner at {xy[0]:.1f}, {xy[1]:.1f} ({turn:.0f} deg, {a} -> {b}) drawn "
                               f"without an arc: the R {to_units(net.radius, k):.1f} {drawing.units} turn ({why}) "
                               f"does not fit ({reason}); the movements through it are not analysed", edges=(a, b)))
        else:
            paths.setdefault(reason, []).append((a, b))
    for reason, which in paths.items():
        named = ", ".join(f"{a} ... {b}" for a, b in which[:PATHS_NAMED])
        out.append(LeftOut("path", f"{len(which)} movement(s) ({named}{', ...' if len(which) > PATHS_NAMED else ''}) "
                           f"not analysed: {reason}", edges=tuple(e for pair in which for e in pair)))
    return out


def movement_info(net: network.Network, mv: network.Movement) -> MovementInfo:
    """What a movement is, typed: its kind, its edges with their roles, its stations."""
    def role(i: int) -> str:
        return "history" if i < mv.into else "in" if i == mv.into else "out" if i == mv.out else "on"

    edges = tuple(MovementEdge(e, net.edges[e].route, net.edges[e].handles, net.edges[e].layer,
                               "as drawn" if fw else "reversed", role(i), net.edges[e].name, net.edges[e].name_source)
                  for i, (e, fw) in enumerate(mv.states))
    return MovementInfo(mv.notes[0], tuple(mv.notes[1:]), mv.node, edges, mv.check_from, mv.junction_station,
                        min(mv.draw_to, mv.guideline.length), mv.start_dead_end, mv.end_dead_end, mv.role,
                        mv.stand)
