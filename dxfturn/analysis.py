"""One analysis run: routes in, sweeps, checks and fillets out, as features and data.

This is the glue between the core modules and the adapters: it knows which margin
comes from which rule, which directions to sweep and what to draw, but nothing of DXF
or of the command line. Everything here is in metres and local coordinates.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely

from . import standards
from .features import BlockDef, Feature
from .sweep import Sweep
from .templates import load_symbol, safe_name


@dataclass
class Settings:
    """What to analyse and how (metres and degrees).

    Attributes
    ----------
    directions : tuple of {"FWD", "REV"}
        FWD travels each route as drawn, REV the other way.
    margin, clearance : float or None
        Overrides of the gear edge margin M and the wingtip clearance C; None takes
        them from ``standard`` for the aircraft.
    """

    aircraft: object
    guide: str = "cockpit"
    guide_offset: float = 0.0
    step: float = 1.0
    directions: tuple = ("FWD",)
    standard: str = "icao"
    margin: float | None = None
    clearance: float | None = None
    snapshot_every: float = 50.0
    fillet: str = "none"
    taxiway_width: float | None = None
    envelope: bool = True

    def __post_init__(self):
        ac = self.aircraft
        if self.margin is None:
            sv = standards.gear_margin(ac, self.standard, on_curve=True)
            self.margin, self.margin_source = float(sv.value), sv.as_dict()
        else:
            self.margin_source = {"value": self.margin, "unit": "m", "provenance": {"rule": "--margin"}}
        if self.clearance is None:
            sv = standards.wingtip_clearance(ac, self.standard)
            self.clearance, self.clearance_source = float(sv.value), sv.as_dict()
        else:
            self.clearance_source = {"value": self.clearance, "unit": "m", "provenance": {"rule": "--wingtip-clearance"}}

    @property
    def aircraft_code(self) -> str:
        return safe_name(self.aircraft.code)


@dataclass
class DirectionResult:
    """One route swept in one direction."""

    direction: str
    sweep: Sweep
    max_nose_steering: tuple          # (station, degrees)
    steering_exceeded: list           # [(start, end)] beyond the aircraft's limit
    notes: list = field(default_factory=list)


@dataclass
class RouteResult:
    route: object
    directions: list


def guideline_for(route, settings: Settings, direction: str):
    """The centerline travelled in ``direction`` and the guideline the datum follows."""
    centerline = route.guideline if direction == "FWD" else route.guideline.reversed()
    return centerline, centerline.offset(settings.guide_offset)


def analyse_route(route, settings: Settings) -> RouteResult:
    """Sweep ``route`` in every requested direction."""
    out = []
    ac = settings.aircraft
    for direction in settings.directions:
        centerline, guideline = guideline_for(route, settings, direction)
        sw = Sweep(guideline, ac, settings.guide, settings.step, settings.margin,
                   settings.clearance, centerline=centerline)
        notes = []
        if ac.max_steering_angle is not None:
            exceeded = sw.steering_exceeded(ac.max_steering_angle)
        else:
            exceeded = []
            notes.append(f"{ac.name}: maximum nose-wheel steering angle unknown, steering limit not checked")
        if sw.ignored_turns:
            notes.append(f"{sw.ignored_turns} arcs or sharp vertices in runs turning less than 2 degrees "
                         "in all are not listed as curves (they still steer the aircraft)")
        if sw.motion.numeric_error > 0:
            notes.append(f"numeric curves integrated by RK4, estimated steering-angle error "
                         f"{math.degrees(sw.motion.numeric_error):.1e} deg")
        out.append(DirectionResult(direction, sw, sw.max_nose_steering(), exceeded, notes))
    return RouteResult(route, out)


# -- what is drawn ---------------------------------------------------------------------

def symbol_block(settings: Settings) -> BlockDef:
    """The aircraft plan-view symbol, base point at the main gear turn centre."""
    ac = settings.aircraft
    sym = load_symbol()
    name = sym["block_name"].format(aircraft=settings.aircraft_code)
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
    """Annotation height in metres, scaled to the aircraft so labels read at turn scale."""
    span = settings.aircraft.wingspan or 30.0
    return max(1.0, round(span / 25.0, 1))


def label_text(route, settings: Settings, direction: str, version: str) -> str:
    ac = settings.aircraft
    guide = "cockpit over centerline" if settings.guide == "cockpit" else "nose gear over centerline"
    if settings.guide_offset:
        guide += f", offset {settings.guide_offset:+g} m"
    return "\n".join([
        f"dxfturn {version}: {ac.code} {ac.name}",
        f"route {route.id} (handle {route.handle}), {'as drawn' if direction == 'FWD' else 'reversed'}; {guide}",
        f"d {ac.datum_length(settings.guide):.3f} m, T {ac.main_gear_width:.3f} m, "
        f"edge margin M {settings.margin:g} m, wingtip clearance {settings.clearance:g} m ({settings.standard})",
    ])


#: Drawn polylines drop vertices that lie within this distance (m) of the chord through
#: their neighbours: straights collapse to a few vertices, curves keep their density.
DRAWING_TOLERANCE = 0.002


def thin(points, tolerance=DRAWING_TOLERANCE):
    """Douglas-Peucker thinning of a drawn track (never moves a kept vertex)."""
    if len(points) < 3:
        return points
    return np.asarray(shapely.simplify(shapely.LineString(points), tolerance).coords)


def features_for(result: RouteResult, settings: Settings, version: str) -> list[Feature]:
    """Everything drawn for one route: tracks, envelope, snapshots, steering, label."""
    code = settings.aircraft_code
    feats = []
    h = text_height(settings)
    for dr in result.directions:
        sw = dr.sweep
        for tr in sw.tracks():
            feats.append(Feature(tr.key, "polyline", code, dr.direction, points=thin(tr.points), name=tr.name))
        if settings.envelope:
            feats.append(Feature("envelope", "polygon", code, dr.direction, geometry=sw.envelope(),
                                 hatch=True, name="swept envelope"))
        block = symbol_block(settings).name
        for st, u, psi in sw.snapshots(settings.snapshot_every):
            feats.append(Feature("snapshots", "insert", code, dr.direction, points=np.array([u]),
                                 rotation=psi, block=block, name=f"aircraft at station {st:.0f} m"))
        for a, b in dr.steering_exceeded:
            st = np.linspace(a, b, max(2, int(math.ceil((b - a) / 0.5)) + 1))
            feats.append(Feature("steering", "polyline", code, dr.direction,
                                 points=sw.guideline.point(st),
                                 name="nose-wheel steering limit exceeded"))
        # label beside the start of the route, outside the wingtip track
        p0 = sw.guideline.point(np.array([0.0]))[0]
        phi = float(sw.guideline.heading(np.array([0.0]))[0])
        span = settings.aircraft.wingspan or 30.0
        side = 1.0 if dr.direction == "FWD" else -1.0
        pos = p0 + side * (span / 2 + settings.clearance + 4 * h) * np.array([-math.sin(phi), math.cos(phi)])
        feats.append(Feature("label", "text", code, dr.direction, points=np.array([pos]), height=h,
                             rotation=phi, text=label_text(result.route, settings, dr.direction, version)))
    return feats
