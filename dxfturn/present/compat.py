"""The compatibility matrix of a fleet on one drawing: typed, from the typed results.

A fleet run (:class:`dxfturn.pipeline.FleetResult`, or one :class:`~dxfturn.pipeline.Result`)
in, a :class:`CompatMatrix` out; the CSV, JSON and map writers
(:mod:`dxfturn.io.compat`) and the terminal only present it. The matrix is made from
each aircraft's :class:`AircraftFacts` (:func:`aircraft_facts`, :func:`matrix_of`),
which a fleet's run is reduced to as each aircraft is done, so that a whole library
runs in the memory of one aircraft's run and the light rows.

**Rows.** One :class:`MovementRow` per movement (route entry: movement and direction) and
aircraft: its verdict (the report's rule: its violations and the reasons that keep every
route of the run from passing), the worst gear margin and the worst obstacle clearance
(each with its requirement), the steering verdict and the numbers of the run's violation
places it causes (:attr:`dxfturn.pipeline.Result.places`, numbered per aircraft as that
aircraft's own report numbers them). A result *bounded* by another aircraft's result
(proved, not computed) names that aircraft (``bounded_by``); see :func:`bounded_by`.

**Elements.** The drawing's named elements (:class:`Element`): each taxiway by its
centerlines' name, each runway (centerlines on a layer of the runway context), each
stand of the stand listing. A movement is over an element when it runs along it where
it is checked (its history only sets the aircraft's state) or, for a stand, when the
listing names it as made there. An aircraft **passes** an element when it has a
movement over it, every one of them passes, and its run left no part out there
(:attr:`dxfturn.pipeline.Result.left_out`, typed: a corner or path its movements could
not be made through, by its edges; a stand movement not analysed, a stand where nothing
is made, by the stand): a pass is earned, never assumed for what was not analysed. It **fails** when one
of them fails, else it is **incomplete**. A 180-degree turn that does not fit at an end
of the element is a finding of the drawing (:mod:`dxfturn.analysis.ends`), listed in
its notes. The element's **largest** aircraft is the
largest that passes, ranked by ICAO code letter, then wingspan (:func:`rank`); its
critical movement for each aircraft is the one with the smallest margin against its
requirement (:attr:`MovementRow.slack`), failing movements first.

Values are in the drawing's units and coordinates (:class:`dxfturn.present.scale.Scale`).
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from dxfturn.analysis.names import movement_name, stand_words
from dxfturn.errors import DxfturnError
from dxfturn.present.entries import entry_id
from dxfturn.present.scale import Scale, deg
from dxfturn.present.verdicts import run_verdict
from dxfturn.present.wording import verdict, verdict_line
from dxfturn.rules.aircraft import icao_code_letter

if TYPE_CHECKING:
    from dxfturn.analysis.route import DirectionResult

#: The kinds of element, in the order the matrix lists them.
KINDS = ("taxiway", "runway", "stand")
#: The ICAO code letters, smallest first (an aircraft without one ranks below A).
CODE_LETTERS = ("", "A", "B", "C", "D", "E", "F")


@dataclass(frozen=True)
class Measure:
    """A worst value and its requirement (drawing units; None when nothing was measured)."""

    value: float | None = None
    required: float | None = None
    part: str = ""

    @property
    def slack(self) -> float | None:
        """The value less the requirement (negative: short of it)."""
        if self.value is None or self.required is None:
            return None
        return self.value - self.required


@dataclass(frozen=True)
class MovementRow:
    """One movement (route entry) of one aircraft.

    Attributes
    ----------
    movement : str
        The route entry's id (``M12``, ``R1-REV``), as in the aircraft's report.
    name : str
        The movement in the drawing's words (:func:`dxfturn.analysis.names.movement_name`).
    role, aircraft, verdict : str
    gear, clearance : Measure
        The worst gear edge margin and the worst obstacle (wingtip, wing, ...) clearance.
    steering : str
        ``pass``, ``warning`` (above the FAA's 50 degrees, within the limit) or ``fail``.
    steering_deg, steering_limit_deg : float or None
    places : tuple of int
        The numbers of the aircraft's violation places it causes.
    bounded_by : str or None
        The aircraft whose result bounds this one (proved, not computed); None: computed.
    elements : tuple of (str, str)
        The (kind, name) of each element it is over.
    """

    movement: str
    name: str
    role: str
    aircraft: str
    verdict: str
    gear: Measure
    clearance: Measure
    steering: str
    steering_deg: float | None
    steering_limit_deg: float | None
    places: tuple = ()
    bounded_by: str | None = None
    elements: tuple = ()

    @property
    def slack(self) -> float | None:
        """The smallest margin against its requirement, gear or clearance (drawing units)."""
        found = [s for s in (self.gear.slack, self.clearance.slack) if s is not None]
        return min(found) if found else None


@dataclass(frozen=True)
class ElementAircraft:
    """One aircraft at one element: its verdict there and its critical movement."""

    aircraft: str
    verdict: str
    movements: tuple = ()
    critical: MovementRow | None = None
    notes: tuple = ()


@dataclass(frozen=True)
class Element:
    """One named element of the drawing and what each aircraft does there.

    ``lines`` are its centerlines and ``point`` a stand's position, in drawing
    coordinates, for the map; ``largest`` the code of the largest aircraft passing
    every movement over it (None: none does).
    """

    kind: str
    name: str
    aircraft: tuple
    largest: str | None
    lines: tuple = ()
    point: tuple | None = None

    @property
    def label(self) -> str:
        return stand_words(self.name) if self.kind == "stand" else self.name


@dataclass(frozen=True)
class FleetType:
    """One aircraft of the fleet: its size for the ranking and its run's outcome."""

    code: str
    name: str
    code_letter: str
    wingspan: float | None
    verdict: str
    computed: int
    bounded: int
    #: (movements taken from an incremental store, movements in all); None: no store used
    cache: tuple | None = None


@dataclass(frozen=True)
class CompatMatrix:
    """The compatibility study of a fleet on one drawing (see the module)."""

    units: str
    fleet: tuple
    rows: tuple
    elements: tuple
    places: Mapping = field(default_factory=dict)
    verdict: str = "pass"
    incomplete: tuple = ()
    warnings: tuple = ()
    #: what the map draws beneath the elements (None: a matrix made by hand, no map)
    underlay: Underlay | None = field(default=None, compare=False, repr=False)

    @property
    def bounded(self) -> int:
        """Results proved by another aircraft's result, not computed."""
        return sum(1 for r in self.rows if r.bounded_by)

    @property
    def computed(self) -> int:
        return len(self.rows) - self.bounded

    def ranked(self) -> list[FleetType]:
        """The fleet, smallest first (:func:`rank`)."""
        return sorted(self.fleet, key=rank)


def rank(t: FleetType) -> tuple:
    """How large an aircraft is: its ICAO code letter, then its wingspan."""
    letter = t.code_letter if t.code_letter in CODE_LETTERS else ""
    return CODE_LETTERS.index(letter), t.wingspan or 0.0


@dataclass(frozen=True)
class Underlay:
    """What the map draws beneath the elements, from the fleet's first run: the drawing
    (its coordinates), the pavement and obstacles as read, every centerline analysed
    (drawing coordinates, one array each)."""

    drawing: Any
    pavement: Any
    obstacles: tuple
    found: tuple


@dataclass(frozen=True)
class AircraftFacts:
    """What the matrix takes of one aircraft's run (:func:`aircraft_facts`), and no more.

    A fleet's run is reduced to these as each aircraft is done
    (:func:`dxfturn.pipeline.running.run_each`), so that the study holds one aircraft's
    :class:`~dxfturn.pipeline.Result` at a time, not the fleet's.

    Twins: a twin's facts are made from its own result, which the run makes from the
    earlier aircraft's result (:func:`dxfturn.pipeline.running._twin_results`), kept
    for that only until its twins are made, right after it. They are not derived from
    the earlier aircraft's facts with the twin's code: its warnings (its own data's
    notes), its settings, its stand listing, its places' causes and its left-out parts
    are its own run's, and only the run makes them (tests/test_compat_fleet.py holds the
    matrix so made to the one of the fleet's results kept together).

    ``left_out`` and ``end_notes`` are by element: (kind, name) -> reasons, and
    centerline name -> what its dead ends found; ``stands`` is (name, departure, note) of
    each stand of the listing; ``failed``, ``incomplete`` and ``caveats`` are the run's,
    for the exit status (:class:`Outcome`). ``underlay``, ``lines`` and ``points`` (the
    map) are the first aircraft's only (see :func:`aircraft_facts`).
    """

    aircraft: FleetType
    rows: tuple
    places: tuple
    stands: tuple
    left_out: Mapping
    end_notes: Mapping
    incomplete: tuple
    warnings: tuple
    failed: int = 0
    caveats: tuple = ()
    underlay: Underlay | None = None
    lines: Mapping = field(default_factory=dict)
    points: Mapping = field(default_factory=dict)


@dataclass(frozen=True)
class Outcome:
    """What the exit status reads of a fleet's run, as of a FleetResult (one aircraft:
    its Result's): the violations, the reasons it is incomplete, the caveats."""

    failed: int
    incomplete: tuple
    caveats: tuple


def runs_of(result: Any) -> list:
    """The per-aircraft results of a fleet run (one for a single aircraft's)."""
    return list(getattr(result, "results", None) or [result])


def bounded_by(run: Any) -> dict[str, str | None]:
    """Route entry id -> the aircraft whose result is this one's, not computed for it
    (:attr:`dxfturn.analysis.route.RouteResult.bounded_by`; None: computed)."""
    return {entry_id(rr.route, dr.direction): rr.bounded_by for rr in run.routes for dr in rr.directions}


def compat_matrix(result: Any, bounds: Sequence[Mapping[str, str | None]] | None = None) -> CompatMatrix:
    """The matrix of a fleet run (or one aircraft's run): :func:`matrix_of` its
    :func:`aircraft_facts`.

    Parameters
    ----------
    result : FleetResult or Result
    bounds : sequence of mappings, optional
        Per aircraft (in the fleet's order), route entry id -> bounding aircraft;
        default :func:`bounded_by` of each run.
    """
    runs = runs_of(result)
    bounds = list(bounds) if bounds is not None else [None] * len(runs)
    return matrix_of([aircraft_facts(run, bound, first=n == 0) for n, (run, bound) in enumerate(zip(runs, bounds))])


def aircraft_facts(run: Any, bound: Mapping[str, str | None] | None = None, first: bool = False) -> AircraftFacts:
    """One aircraft's run reduced to what the matrix needs (:class:`AircraftFacts`).

    ``bound``: route entry id -> bounding aircraft (default :func:`bounded_by`). The
    map's geometry is taken with ``first`` (the fleet's first aircraft) only: it is the
    same for every aircraft of a fleet, since every aircraft's network has the edges the
    reading made (:func:`dxfturn.motion.driven.for_radius` derives its own network
    keeping them) and every stand listing lists every stand read, so the first aircraft
    gives each element's centerlines and each stand's position and lead-in.
    """
    scale = Scale(run.drawing)
    rows = tuple(_rows(run, scale, bounded_by(run) if bound is None else bound))
    ac = run.settings.aircraft
    letter = (ac.classification or {}).get("icao_code_letter") or icao_code_letter(ac.wingspan) or ""
    n_bounded = sum(1 for r in rows if r.bounded_by)
    stats = run.cache_stats
    size = FleetType(run.settings.aircraft_code, ac.name, letter, ac.wingspan,
                     run_verdict(run.routes, run.incomplete).verdict, len(rows) - n_bounded, n_bounded,
                     None if stats is None else (stats.reused, stats.total))
    lines, points = _geometry(run, scale) if first else ({}, {})
    return AircraftFacts(size, rows, tuple(run.places), tuple((st.stand.name, st.departure, st.note)
                                                               for st in run.stands),
                         _left_out(run), _end_notes(run), tuple(run.incomplete), tuple(run.warnings), run.failed,
                         tuple(run.caveats), _underlay(run) if first else None, lines, points)


def matrix_of(facts: Sequence[AircraftFacts]) -> CompatMatrix:
    """The matrix of a fleet from each aircraft's facts, in the fleet's order (the map's
    geometry from the first's, made with ``first``)."""
    first = facts[0]
    if first.underlay is None:
        raise DxfturnError("the fleet's first aircraft's facts have no map: make them with aircraft_facts(..., "
                           "first=True)")
    rows = [r for f in facts for r in f.rows]
    fleet = [f.aircraft for f in facts]
    places = {f.aircraft.code: list(f.places) for f in facts}
    elements = _elements(facts, rows, fleet)
    failing = sum(1 for r in rows if r.verdict == "fail")
    reasons = tuple(dict.fromkeys(w for f in facts for w in f.incomplete))
    warnings = tuple(dict.fromkeys(w for f in facts for w in f.warnings))
    return CompatMatrix(Scale(first.underlay.drawing).unit, tuple(fleet), tuple(rows), tuple(elements), places,
                        verdict(failing, reasons), reasons, warnings, first.underlay)


def outcome(facts: Sequence[AircraftFacts]) -> Outcome:
    """What the exit status reads (:class:`Outcome`): a FleetResult's sums and unions,
    one aircraft's own."""
    if len(facts) == 1:
        return Outcome(facts[0].failed, facts[0].incomplete, facts[0].caveats)
    return Outcome(sum(f.failed for f in facts), tuple(dict.fromkeys(w for f in facts for w in f.incomplete)),
                   tuple(dict.fromkeys(w for f in facts for w in f.caveats)))


# -- rows ------------------------------------------------------------------------------------

def _rows(run: Any, scale: Scale, bound: Mapping[str, str | None]) -> list[MovementRow]:
    """One aircraft's rows, in its report's order."""
    code = run.settings.aircraft_code
    every_route = [w for w in run.incomplete if w not in run.not_analysed]
    runway = _runway_layers(run)
    numbers: dict[str, list[int]] = {}
    for p in run.places:
        for m in dict.fromkeys(p.movements):
            numbers.setdefault(m, []).append(p.number)
    at_stand = {mid: st.stand.name for st in run.stands for ids in st.movements.values() for mid in ids}
    out = []
    for rr in run.routes:
        for dr in rr.directions:
            mid = entry_id(rr.route, dr.direction)
            over = _over(rr.route, dr.direction, runway)
            if rr.route.id in at_stand:
                over += (("stand", at_stand[rr.route.id]),)
            out.append(MovementRow(
                mid, movement_name(rr.route, "", dr.direction), rr.route.role, code,
                verdict(len(dr.violations), every_route),
                _measure(dr.checks.min_gear_edge_margin, scale), _measure(dr.checks.min_obstacle_clearance, scale),
                _steering(dr), deg(dr.checks.max_steering.get("value")), deg(_limit(dr, run)),
                tuple(sorted(numbers.get(mid, ()))), bound.get(mid), over))
    return out


def _measure(minima: Mapping, scale: Scale) -> Measure:
    m = minima.get("overall") if minima else None
    if not m or m.get("value") is None:
        return Measure(None, None if not m else scale.length(m.get("required")))
    return Measure(scale.length(m["value"]), scale.length(m.get("required")),
                   str(m.get("label") or f"{m.get('part', '')} {m.get('side', '')}".strip()))


def _steering(dr: DirectionResult) -> str:
    kinds = [v.severity for v in dr.checks.violations if v.kind == "steering"]
    return "fail" if "violation" in kinds else "warning" if kinds else "pass"


def _limit(dr: DirectionResult, run: Any) -> float | None:
    ms = dr.checks.max_steering
    return ms.get("limit") if ms.get("towed") else run.settings.aircraft.max_steering_angle


def _runway_layers(run: Any) -> frozenset:
    return frozenset(str(x).upper() for x in run.template.context_layers("runway"))


def _kind(layer: str, runway: frozenset) -> str:
    return "runway" if str(layer).upper() in runway else "taxiway"


def _checked_edges(route: Any) -> list:
    info = route.movement_info
    return [e for e in info.edges if e.role != "history"] or list(info.edges)


def _over(route: Any, direction: str, runway: frozenset) -> tuple:
    """The (kind, name) of the named centerlines a movement runs along where checked."""
    if route.movement_info is None:
        name = route.name or route.layer
        return ((_kind(route.layer, runway), name),) if name else ()
    found = [(_kind(e.layer, runway), e.name) for e in _checked_edges(route) if e.name]
    return tuple(dict.fromkeys(found))


# -- elements --------------------------------------------------------------------------------

def _elements(facts: Sequence[AircraftFacts], rows: list[MovementRow], fleet: list[FleetType]) -> list[Element]:
    """Every named element, with each aircraft's verdict there and the largest passing."""
    by_element: dict[tuple, dict[str, list[MovementRow]]] = {}
    for r in rows:
        for el in r.elements:
            by_element.setdefault(el, {}).setdefault(r.aircraft, []).append(r)
    for f in facts:
        for name, _, _ in f.stands:
            by_element.setdefault(("stand", name), {})
    size = {t.code: t for t in fleet}
    lines, points = facts[0].lines, facts[0].points
    out = []
    for (kind, name), per in sorted(by_element.items(), key=lambda kv: (KINDS.index(kv[0][0]), kv[0][1])):
        entries = [_at(f, kind, name, per.get(f.aircraft.code, [])) for f in facts]
        passing = [size[e.aircraft] for e in entries if e.verdict == "pass"]
        largest = max(passing, key=rank).code if passing else None
        out.append(Element(kind, name, tuple(entries), largest, tuple(lines.get((kind, name), ())),
                           points.get((kind, name))))
    return out


def _at(facts: AircraftFacts, kind: str, name: str, rows: list[MovementRow]) -> ElementAircraft:
    """One aircraft at one element (see the module for the rule)."""
    code = facts.aircraft.code
    notes = list(facts.left_out.get((kind, name), ()))
    none_made = kind == "stand" and any(n == name and departure == "none" for n, departure, _ in facts.stands)
    if kind == "stand":
        notes += [note for n, departure, note in facts.stands if n == name and departure == "none" and note]
    if not rows:
        notes.append(f"no movement of {code} is made over it")
    notes += [] if kind == "stand" else facts.end_notes.get(name, [])
    critical = min(rows, key=lambda r: (r.verdict != "fail", r.slack if r.slack is not None else float("inf")),
                   default=None)
    if any(r.verdict == "fail" for r in rows):
        v = "fail"
    elif rows and all(r.verdict == "pass" for r in rows) and (kind, name) not in facts.left_out and not none_made:
        v = "pass"
    else:
        v = "incomplete"
    return ElementAircraft(code, v, tuple(r.movement for r in rows), critical, tuple(notes))


def _left_out(run: Any) -> dict[tuple, list[str]]:
    """(kind, name) -> the run's reasons for a part left out there
    (:attr:`dxfturn.pipeline.Result.left_out`): a corner or path its movements could not
    be made through (by the edges it names), a stand movement not analysed, a stand
    where none is made (by the stands it names)."""
    out: dict[tuple, list[str]] = {}
    edges = run.network.edges if run.network is not None else {}
    runway = _runway_layers(run)
    stands = {st.stand.name for st in run.stands}
    for part in run.left_out:
        # every movement left out makes its elements incomplete, not only those the reason
        # names (its first PATHS_NAMED): a pass over an element one of them crosses is not earned
        found = {(_kind(edges[e].layer, runway), edges[e].name) for e in part.edges if e in edges and edges[e].name}
        found |= {("stand", n) for n in part.stands if n in stands}
        for el in found:
            out.setdefault(el, []).append(part.reason)
    return out


def _end_notes(run: Any) -> dict[str, list[str]]:
    """Centerline name -> what was found at the dead ends of its centerlines where no
    turn fits (each end's note once per name, in the run's order)."""
    net = run.network
    if net is None:
        return {}
    names: dict[int, set] = {}
    for e in net.edges.values():
        for n in (e.start, e.end):
            names.setdefault(n, set()).add(e.name)
    out: dict[str, list[str]] = {}
    for t in run.end_turns:
        if t.movement is None and t.turn is not None:
            for name in names.get(t.node, ()):
                out.setdefault(name, []).append(t.note)
    return out


def _geometry(run: Any, scale: Scale) -> tuple[dict, dict]:
    """Each element's centerlines (drawing coordinates) and each stand's position."""
    lines: dict[tuple, list[np.ndarray]] = {}
    points: dict[tuple, tuple] = {}
    drawing = run.drawing
    runway = _runway_layers(run)
    if run.network is not None:
        edges = run.network.edges
        for e in edges.values():
            if e.name:
                lines.setdefault((_kind(e.layer, runway), e.name), []).append(_drawn(e.guideline, drawing))
        for st in run.stands:
            key = ("stand", st.stand.name)
            if key not in points:
                points[key] = tuple(float(v) for v in drawing.to_drawing(np.array([[st.stand.x, st.stand.y]]))[0])
                lines[key] = [_drawn(edges[e].guideline, drawing) for e in st.lead_in if e in edges]
    else:
        for r in run.found:
            name = r.name or r.layer
            lines.setdefault((_kind(r.layer, runway), name), []).append(_drawn(r.guideline, drawing))
    return lines, points


def _underlay(run: Any) -> Underlay:
    """What the map draws beneath the elements (:class:`Underlay`), from ``run``."""
    found = tuple(_drawn(r.guideline, run.drawing) for r in run.found)
    return Underlay(run.drawing, run.pavement, tuple(o.geometry for o in run.obstacles), found)


def _drawn(guideline: Any, drawing: Any) -> np.ndarray:
    return drawing.to_drawing(guideline.point(guideline.drawing_stations(2.0)))


# -- the terminal ------------------------------------------------------------------------------

#: Elements the summary lists without ``--verbose``.
SUMMARY_ELEMENTS = 40


def compat_summary(matrix: CompatMatrix, files: Sequence[str] = (), verbose: bool = False) -> str:
    """The terminal summary: the fleet, the counts (computed and bounded, verdicts), per
    element the largest aircraft passing and what limits the next larger one, the
    warnings, the files written and the verdict."""
    ranked = matrix.ranked()
    lines = [f"fleet of {len(ranked)}: " + ", ".join(f"{t.code} ({t.code_letter or '?'})" for t in ranked[:30])
             + (" ..." if len(ranked) > 30 else ""),
             f"results: {matrix.computed} computed, {matrix.bounded} bounded (proved by another aircraft's "
             f"result, not computed), {len(matrix.rows)} in all"]
    stored = [t.cache for t in ranked if t.cache is not None]
    if stored:
        lines.append(f"cache: {sum(r for r, _ in stored)} of {sum(n for _, n in stored)} movements taken from it "
                     "(inputs unchanged), the others analysed again")
    counts = {t.code: {"pass": 0, "fail": 0, "incomplete": 0} for t in ranked}
    for r in matrix.rows:
        counts[r.aircraft][r.verdict] += 1
    for t in ranked[:None if verbose else 30]:
        c = counts[t.code]
        lines.append(f"  {t.code:<6} {t.name[:30]:<30} {t.verdict.upper():<10} movements: {c['pass']} pass, "
                     f"{c['fail']} fail, {c['incomplete']} incomplete")
    lines += ["", f"{'element':<28} {'kind':<8} {'largest aircraft passing':<26} next larger: why not"]
    order = {t.code: i for i, t in enumerate(ranked)}
    for e in matrix.elements[:None if verbose else SUMMARY_ELEMENTS]:
        size = next((t for t in ranked if t.code == e.largest), None)
        largest = f"{size.code} (code {size.code_letter or '?'})" if size else "NONE passes"
        lines.append(f"{e.label[:28]:<28} {e.kind:<8} {largest:<26} {_next_larger(e, order)}")
    if len(matrix.elements) > SUMMARY_ELEMENTS and not verbose:
        lines.append(f"... and {len(matrix.elements) - SUMMARY_ELEMENTS} more elements (--verbose, or the JSON)")
    lines += [f"warning: {w}" for w in matrix.warnings]
    if files:
        lines.append("\nwrote " + ", ".join(str(f) for f in files))
    lines.append(verdict_text(matrix))
    return "\n".join(lines)


def _next_larger(e: Element, order: Mapping[str, int]) -> str:
    """Why the smallest aircraft larger than the element's largest does not pass it, and
    which smaller ones do not pass either (a larger aircraft may pass where a smaller one
    does not: the movements each makes there differ)."""
    floor = order.get(e.largest, -1) if e.largest else -1
    above = sorted((a for a in e.aircraft if order.get(a.aircraft, -1) > floor), key=lambda a: order[a.aircraft])
    below = [b.aircraft for b in e.aircraft if order.get(b.aircraft, -1) < floor and b.verdict != "pass"]
    text = "-"
    if above:
        a, c = above[0], above[0].critical
        text = (f"{a.aircraft} fails {c.movement} ({c.name})" if a.verdict == "fail" and c is not None else
                f"{a.aircraft} {a.verdict}" + (f": {a.notes[0]}" if a.notes else ""))
    if below:
        text += f" (smaller not passing: {', '.join(below[:4])}{' ...' if len(below) > 4 else ''})"
    return text


def verdict_text(matrix: CompatMatrix) -> str:
    """The last line, worded as every run's (:func:`dxfturn.present.wording.verdict_line`)."""
    return verdict_line({"verdict": matrix.verdict, "incomplete_reasons": list(matrix.incomplete),
                         "failing_routes": [f"{r.aircraft}/{r.movement}" for r in matrix.rows if r.verdict == "fail"]})
