"""The typed data that flows from the reader through the analysis to the presenters.

What the reader or the network gives the analysis (a :class:`Route`, each
:class:`Obstacle`, a movement's :class:`MovementInfo`), what a check finds (a
:class:`Violation`), where violations are one place (:class:`ViolationPlace`) and
a run's verdict (:class:`RunVerdict`) and what it left out (:class:`LeftOut`).
Plain dataclasses: nothing here computes, reads or draws.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable


@dataclass
class Violation:
    """One stretch of the route where a check fails.

    Attributes
    ----------
    kind : str
        ``"pavement"``, ``"obstacle"`` or ``"steering"``.
    part : str
        ``"main gear <leg> leg"``, ``"nose gear"``, ``"wingtip"``, ``"horizontal
        stabiliser"``, ``"wing"`` or ``"fuselage"``.
    side : str
        ``"left"``, ``"right"`` or ``""`` (on the axis / whole part).
    station_start, station_end : float
        The stretch, metres of station (each end to 1 mm).
    worst : float
        Clearance (m) at the worst point, or steering angle magnitude (degrees).
    station : float
        Station of the worst point.
    x, y : float
        Local drawing coordinates (m) of the worst point, on the aircraft.
    required : float
        Margin M, clearance C, or steering limit (degrees).
    obstacle : str or None
        Handle of the obstacle (obstacle violations only).
    severity : str
        ``"violation"`` or ``"warning"``.
    body_x, body_y : float
        Body-frame coordinates of the worst point (for drawing its track).
    direction : str
        The direction of travel of the run checked (``"FWD"``, ``"REV"``), when known.
    clearance : str
        For obstacle violations, which clearance failed: ``"horizontal"`` (the part
        and the object are at the same height, or a height is unknown: only distance
        in plan could clear them) or ``"vertical"`` (their heights are apart, by less
        than the required vertical clearance). Empty for other kinds.
    vertical : float or None
        The vertical clearance between the part and the object (m; negative by their
        overlap), when both heights are known.
    required_vertical : float or None
        The vertical clearance required (m), when heights were used.
    part_band, object_band : HeightBand or None
        The heights of the part and of the object, when heights were used.
    """

    kind: str
    part: str
    side: str
    station_start: float
    station_end: float
    worst: float
    station: float
    x: float
    y: float
    required: float
    obstacle: str | None = None
    severity: str = "violation"
    body_x: float = 0.0
    body_y: float = 0.0
    direction: str = ""
    clearance: str = ""
    vertical: float | None = None
    required_vertical: float | None = None
    part_band: HeightBand | None = None
    object_band: HeightBand | None = None

    @property
    def label(self) -> str:
        return f"{self.part} {self.side}".strip()


@dataclass(frozen=True)
class MovementEdge:
    """One centerline edge a network movement travels, and its role in the movement.

    Attributes
    ----------
    edge : int
        The edge's index in the network.
    centerline : str
        Id of the centerline the edge is part of.
    handles : sequence of str
        Handles of the entities the edge was read from.
    layer : str
        Its centerline layer (which sets the context of the movement).
    direction : str
        ``"as drawn"`` or ``"reversed"``.
    role : str
        ``"history"`` (travelled before the movement is checked: it only sets the
        aircraft's state), ``"in"`` (into the junction), ``"out"`` (out of it) or ``"on"``.
    name, name_source : str
        The name of its centerline in the drawing and where it comes from
        (:attr:`Route.name`, :attr:`Route.name_source`), "" when it has none (a
        centerline dxfturn constructed).
    """

    edge: int
    centerline: str
    handles: Any
    layer: str
    direction: str
    role: str
    name: str = ""
    name_source: str = ""

    def entry(self) -> dict:
        """The report's entry for the edge."""
        return {"edge": self.edge, "centerline": self.centerline, "handles": self.handles, "layer": self.layer,
                "direction": self.direction, "role": self.role, "name": self.name}


@dataclass(frozen=True)
class MovementInfo:
    """What a network movement is: its kind, its edges and the stations that bound it
    (metres along its guideline).

    Attributes
    ----------
    kind : str
        The movement's kind (``"junction"``, ...); ``also`` its further notes.
    junction_node : int or None
        The network node of its junction.
    edges : tuple of MovementEdge
    checked_from_station, junction_station, drawn_to_station : float or None
        Where it is checked from, where its junction is, where its drawing ends.
    starts_at_dead_end, ends_at_dead_end : bool
    role : str
        What the aircraft does (``taxi``, ``taxi-in``, ``push-back``, ``taxi-out``,
        ``runway-exit``, ``runway-entry``, ``turn-pad``, ``u-turn``).
    stand : str or None
        The stand a stand movement belongs to.
    """

    kind: str
    also: tuple
    junction_node: Any
    edges: tuple
    checked_from_station: float
    junction_station: float | None
    drawn_to_station: float
    starts_at_dead_end: bool
    ends_at_dead_end: bool
    role: str = "taxi"
    stand: str | None = None

    def checked_layers(self) -> list:
        """The layers of the edges the movement is checked on (not its history)."""
        return [e.layer for e in self.edges if e.role != "history"]

    def entry(self, length: Callable[[Any], Any]) -> dict:
        """The report's ``movement`` entry; ``length`` converts the stations (metres) to
        the drawing's units."""
        return {"kind": self.kind, "also": list(self.also), "junction_node": self.junction_node,
                "edges": [e.entry() for e in self.edges],
                "checked_from_station": length(self.checked_from_station),
                "junction_station": length(self.junction_station),
                "drawn_to_station": length(self.drawn_to_station),
                "starts_at_dead_end": self.starts_at_dead_end, "ends_at_dead_end": self.ends_at_dead_end,
                "role": self.role, "stand": self.stand}


@dataclass
class Route:
    """One centerline to analyse.

    Parameters
    ----------
    id : str
        ``"R1"``, ``"R2"``, ... in drawing order.
    handle : str
        Handle (or block handle path) of the route's first source entity.
    handles : list of str
        All source entities, in travel order.
    layer : str
    guideline : dxfturn.geom.guideline.Guideline
        In local metres.
    gaps : list of float
        Joint gaps closed when chaining, drawing units.
    warnings : list of str
    movement : network.Movement, optional
        When the route is a movement through a taxiway network.
    name : str
        Its name in the drawing: a taxiway's, a runway's (``"Taxi Line 1L"``,
        ``"runway 07/25"``); "" when nothing names it (a centerline dxfturn constructed).
    name_source : str
        Where the name comes from (``"XDATA name=Taxi Line 1L"``, ``"attribute NAME=A
        of INSERT 2F"``, ``"TEXT 61 on LABELS, 4.2 m away"``, ``"layer TWY_CL (...)"``).
    """

    id: str
    handle: str
    handles: list
    layer: str
    guideline: Any
    gaps: list = field(default_factory=list)
    warnings: list = field(default_factory=list)
    closed: bool = False
    movement: object = None         # the network.Movement this route is, if any
    movement_info: MovementInfo | None = None   # its edges and stations, typed

    start_at: float = 0.0           # a piece's: where it is checked from (a runway's lined-up start)
    name: str = ""
    name_source: str = ""

    @property
    def check_from(self) -> float:
        """Station from which the route is checked (a movement's history only sets the
        state; a piece along a runway starts lined up)."""
        return self.movement.check_from if self.movement is not None else self.start_at

    @property
    def draw_to(self) -> float:
        """Station up to which its tracks are drawn."""
        return self.movement.draw_to if self.movement is not None else math.inf

    @property
    def role(self) -> str:
        """What the aircraft does on it: ``taxi`` unless its movement says otherwise
        (``taxi-in``, ``push-back``, ``taxi-out``, ...; :attr:`network.Movement.role`)."""
        return "taxi" if self.movement is None else self.movement.role

    @property
    def dead_ends(self) -> tuple[bool, bool]:
        """Whether the route starts and ends where the network ends (start and end poses count)."""
        mv = self.movement
        return (True, True) if mv is None else (mv.start_dead_end, mv.end_dead_end)


@dataclass
class Obstacle:
    """An object the aircraft must keep clear of.

    Parameters
    ----------
    handle : str
    layer : str
    kind : str
        ``"building"`` for outlines with area (closed outlines, circles, hatches,
        solids, meshes, regions, multilines, wipeouts, polylines drawn with a
        width; a Polygon or MultiPolygon),
        ``"line"`` for open ones (a LineString), ``"point"`` for entities without
        extent (POINT, a zero-length LINE, a one-vertex polyline: a mast, a light).
    geometry : shapely.Geometry
        In local metres.
    dxftype : str
        The entity type it came from.
    band : HeightBand, optional
        The heights the object occupies above the pavement: ``bottom`` 0 for an object
        standing on the ground, the underside for an overhead one (a bridge, a jet
        bridge); ``top`` its top. None: its height is unknown, and it is an infinitely
        tall wall from the ground up (the conservative reading, named in the report).
    """

    handle: str
    layer: str
    kind: str
    geometry: object
    dxftype: str = ""
    band: HeightBand | None = None


@dataclass(frozen=True)
class HeightBand:
    """The heights something occupies above the pavement surface (metres).

    Attributes
    ----------
    bottom, top : float
        Its lowest and highest points (``top`` may be ``math.inf``: no known top).
    source : str
        Where the values come from, for the report (``"XDATA height_m"``, ``"layer
        default FENCES"``, ``"FAA ACD tail height"``, ...).
    known : bool
        False when the band is a conservative stand-in for a height nobody gave (an
        aircraft part taken as reaching the ground, an object as an infinite wall).
    """

    bottom: float
    top: float
    source: str = ""
    known: bool = True

    def gap_to(self, other: HeightBand) -> float:
        """The vertical distance between the two bands (metres): positive when one lies
        wholly above the other, negative by their overlap when they overlap."""
        return max(other.bottom - self.top, self.bottom - other.top)


@dataclass
class Overflight:
    """A part that passes over or under an object within its horizontal clearance.

    The part's plan outline comes closer to the object's than the required horizontal
    clearance, but their height bands are apart by at least the required vertical
    clearance: no conflict, and said as such ("wingtip 4.1 m above a 1.0 m fence:
    passes over, 3.1 m vertical clearance").

    Attributes
    ----------
    part, side : str
        The aircraft part (see :class:`Violation`).
    obstacle : str
        The object's handle.
    how : str
        ``"over"`` (the part above the object) or ``"under"`` (below an overhead one).
    station_start, station_end, station : float
        The stretch within the horizontal clearance, and its closest point in plan.
    x, y : float
        Local coordinates (m) of the closest point, on the aircraft.
    plan_distance, required : float
        The smallest plan distance there and the required horizontal clearance (m).
    part_band, object_band : HeightBand
        The heights of the part and of the object.
    vertical, required_vertical : float
        The vertical clearance between them and the required one (m).
    direction : str
        The direction of travel of the run checked, when known.
    """

    part: str
    side: str
    obstacle: str
    how: str
    station_start: float
    station_end: float
    station: float
    x: float
    y: float
    plan_distance: float
    required: float
    part_band: HeightBand
    object_band: HeightBand
    vertical: float
    required_vertical: float
    direction: str = ""

    @property
    def label(self) -> str:
        return f"{self.part} {self.side}".strip()


@dataclass
class ViolationPlace:
    """One place where violations of one kind, part and side occur.

    Attributes
    ----------
    kind, part, side : str
        What fails there (see :class:`dxfturn.model.Violation`).
    worst : Violation
        The worst violation at the place (the first one with the smallest measure).
    movements : list of str
        The ids of the movements (route entries) failing there, one per violation, in
        the order the violations were given.
    """

    kind: str
    part: str
    side: str
    worst: Violation
    movements: list[str] = field(default_factory=list)


@dataclass(frozen=True)
class RunVerdict:
    """The verdict of one run (one aircraft on one drawing).

    Attributes
    ----------
    verdict : str
        ``pass``, ``fail`` or ``incomplete`` (:func:`dxfturn.present.wording.verdict`).
    failing : tuple of str
        The ids of the route entries (route and direction) with violations, in order.
    incomplete : tuple of str
        Why the run could not check everything.
    """

    verdict: str
    failing: tuple[str, ...]
    incomplete: tuple[str, ...]


@dataclass(frozen=True)
class Stand:
    """An aircraft stand's parking position, read from a stands layer.

    Conventions: positions and directions are in local metres and local axes, which are
    the drawing's own axes shifted and scaled (``Drawing.to_local`` rotates nothing),
    so a direction in the drawing is the same angle locally. ``heading`` is the number
    the drawing gives, as given; ``direction`` is what dxfturn uses.

    Attributes
    ----------
    name : str
        Its name: the entity's XDATA ``name=...``, a block attribute, a TEXT on a labels
        layer nearby, else its handle (``sources`` says which).
    x, y : float
        The position, local metres.
    handle, layer, dxftype : str
        The entity it was read from (a POINT or an INSERT).
    heading : float or None
        The parked heading (degrees, as the drawing gives it: XDATA ``heading=``/
        ``heading_true=`` or a ``HEADING`` attribute), when given.
    direction : float or None
        The parked nose direction in local coordinates, radians, counter-clockwise from
        +x (math convention), in (-pi, pi], whatever way it was given: a heading (an
        azimuth, clockwise from the drawing's +y, becomes 90 deg - azimuth), a tick
        line, an INSERT's block +x axis. None: the drawing gives no direction.
    kind : str
        ``"nose-in"`` (the default) or ``"drive-through"``.
    sources : tuple of str
        Where the name, the heading and the kind came from, one short text each
        (``"heading: tick LINE 2A3"``), with any disagreement noticed.
    """

    name: str
    x: float
    y: float
    handle: str
    layer: str
    dxftype: str = "POINT"
    heading: float | None = None
    direction: float | None = None
    kind: str = "nose-in"
    sources: tuple = ()


@dataclass(frozen=True)
class ContextStretch:
    """One stretch of a route and the context its wingtip clearance comes from.

    Attributes
    ----------
    start, end : float
        Stations of the stretch (metres along the route's guideline as travelled).
    context : str
        :data:`dxfturn.rules.standards.CONTEXTS`.
    clearance : float
        The wingtip (obstacle) clearance C required on it (metres).
    why : str
        What decided the context ("layer TAXILANE_CL", "lead-in to stand 12 (ends 3 m
        from its position)", "runway centre line", "--context").
    """

    start: float
    end: float
    context: str
    clearance: float
    why: str


#: Why a part of a run was left out (:attr:`LeftOut.code`): a corner drawn without an arc
#: its turn does not fit, movements whose path cannot be joined, a stand's push-back or a
#: taxi-out after one that cannot be made, a stand no movement is made at, a piece
#: (``--pieces``) whose corner cannot be turned, the stands of a run analysed as pieces.
LEFT_OUT_CODES = ("corner", "path", "push-back", "taxi-out", "stand", "centerline", "pieces")
#: How many of its movements a path's reason names (the record holds every one).
PATHS_NAMED = 3


@dataclass(frozen=True)
class LeftOut:
    """One part of a run left out (not analysed), typed: the run is incomplete there.

    Made where the run decides to leave the part out; its ``reason`` is the text the run
    lists among its incomplete reasons (``Result.not_analysed``), and what it names is
    here as data, so that no reader needs to find it in the words.

    Attributes
    ----------
    code : str
        :data:`LEFT_OUT_CODES`.
    reason : str
        The reason as the run words it.
    edges : tuple of str
        The network edges it concerns: a corner's two edges; for a path, the first and
        last edges of each movement whose path cannot be joined, in pairs, in the
        reason's order (it names the first :data:`PATHS_NAMED`).
    stands : tuple of str
        The names of the stands (of the stand listing) it concerns.
    route : str
        The piece left out (``--pieces``), by its route id; "" otherwise.
    """

    code: str
    reason: str
    edges: tuple[str, ...] = ()
    stands: tuple[str, ...] = ()
    route: str = ""
