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
from .checks import CheckResult, check_route, violation_tracks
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
    """One route swept in one direction, and what the checks found."""

    direction: str
    sweep: Sweep
    checks: CheckResult
    notes: list = field(default_factory=list)

    @property
    def max_nose_steering(self):
        """(station, degrees) of the largest nose-wheel steering angle."""
        ms = self.checks.max_steering
        return ms["station"], ms["value"]

    @property
    def steering_exceeded(self):
        """[(start, end)] where the aircraft's steering limit is exceeded."""
        return [(v.station_start, v.station_end) for v in self.checks.violations
                if v.kind == "steering" and v.severity == "violation"]

    @property
    def violations(self):
        return [v for v in self.checks.violations if v.severity == "violation"]


@dataclass
class RouteResult:
    route: object
    directions: list


def guideline_for(route, settings: Settings, direction: str):
    """The centerline travelled in ``direction`` and the guideline the datum follows."""
    centerline = route.guideline if direction == "FWD" else route.guideline.reversed()
    return centerline, centerline.offset(settings.guide_offset)


def analyse_route(route, settings: Settings, pavement=None, obstacles=()) -> RouteResult:
    """Sweep ``route`` in every requested direction and check it.

    Parameters
    ----------
    pavement : shapely geometry or checks.PavementIndex, optional
        Existing pavement (local metres); None skips the gear-margin check.
    obstacles : sequence of Obstacle
    """
    out = []
    ac = settings.aircraft
    for direction in settings.directions:
        centerline, guideline = guideline_for(route, settings, direction)
        sw = Sweep(guideline, ac, settings.guide, settings.step, settings.margin,
                   settings.clearance, centerline=centerline)
        res = check_route(sw.motion, ac, pavement, obstacles, settings.margin, settings.clearance,
                          step=settings.step)
        notes = merge_unreached(res.notes)
        if sw.ignored_turns:
            notes.append(f"{sw.ignored_turns} arcs or sharp vertices in runs turning less than 2 degrees "
                         "in all are not listed as curves (they still steer the aircraft)")
        if sw.motion.numeric_error > 0:
            notes.append(f"numeric curves integrated by RK4, estimated steering-angle error "
                         f"{math.degrees(sw.motion.numeric_error):.1e} deg")
        out.append(DirectionResult(direction, sw, res, notes))
    return RouteResult(route, out)


def merge_unreached(notes):
    """One note for all the parts no obstacle comes near, instead of one per part."""
    prefix = "no obstacle within "
    far = [n for n in notes if n.startswith(prefix)]
    if len(far) < 2:
        return list(notes)
    head, _, _ = far[0].rpartition(" of the ")
    parts = [n.rpartition(" of the ")[2] for n in far]
    return [n for n in notes if not n.startswith(prefix)] + [f"{head} of: {', '.join(parts)}"]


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


class Lengths:
    """Formats local metres in the drawing's units, for text drawn in the drawing."""

    def __init__(self, metres_per_unit: float = 1.0, unit: str = "m"):
        self.k, self.unit = metres_per_unit, unit

    def __call__(self, metres: float, digits: int = 2) -> str:
        return f"{metres / self.k:.{digits}f} {self.unit}"


def label_text(route, settings: Settings, direction: str, version: str, fmt: Lengths) -> str:
    ac = settings.aircraft
    guide = "cockpit over centerline" if settings.guide == "cockpit" else "nose gear over centerline"
    if settings.guide_offset:
        guide += f", offset {fmt(settings.guide_offset)} (left +)"
    return "\n".join([
        f"dxfturn {version}: {ac.code} {ac.name}",
        f"route {route.id} (handle {route.handle}), {'as drawn' if direction == 'FWD' else 'reversed'}; {guide}",
        f"d {ac.datum_length(settings.guide):.3f} m, T {ac.main_gear_width:.3f} m, "
        f"edge margin M {fmt(settings.margin)}, wingtip clearance {fmt(settings.clearance)} ({settings.standard})",
    ])


def violation_text(v, fmt: Lengths) -> str:
    """What a violation marker says: kind, part, value, station."""
    what = f"{v.part} {v.side}".strip()
    if v.kind == "steering":
        value = f"{v.worst:.1f} deg > {v.required:g} deg"
    else:
        value = f"{fmt(v.worst)} < {fmt(v.required)}"
    tag = "WARNING " if v.severity == "warning" else ""
    return f"{tag}{v.kind}: {what} {value} at station {fmt(v.station, 1)}"


#: Drawn polylines drop vertices that lie within this distance (m) of the chord through
#: their neighbours: straights collapse to a few vertices, curves keep their density.
DRAWING_TOLERANCE = 0.002


def thin(points, tolerance=DRAWING_TOLERANCE):
    """Douglas-Peucker thinning of a drawn track (never moves a kept vertex)."""
    if len(points) < 3:
        return points
    return np.asarray(shapely.simplify(shapely.LineString(points), tolerance).coords)


#: Violation colours (ACI): red for what fails, orange for design warnings, green for a pass.
RED, ORANGE, GREEN = 1, 30, 3


def features_for(result: RouteResult, settings: Settings, version: str, fmt: Lengths | None = None) -> list[Feature]:
    """Everything drawn for one route: tracks, envelope, snapshots, violations, labels."""
    fmt = fmt or Lengths()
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
        feats += violation_features(dr, code, h, fmt)
        # labels beside the start of the route, outside the wingtip clearance track
        p0 = sw.guideline.point(np.array([0.0]))[0]
        phi = float(sw.guideline.heading(np.array([0.0]))[0])
        span = settings.aircraft.wingspan or 30.0
        side = 1.0 if dr.direction == "FWD" else -1.0
        normal = side * np.array([-math.sin(phi), math.cos(phi)])
        pos = p0 + (span / 2 + settings.clearance + 4 * h) * normal
        feats.append(Feature("label", "text", code, dr.direction, points=np.array([pos]), height=h,
                             rotation=phi, text=label_text(result.route, settings, dr.direction, version, fmt)))
        n_fail, n_warn = len(dr.violations), len(dr.checks.violations) - len(dr.violations)
        verdict = "no violations" if not n_fail else f"{n_fail} violation{'s' * (n_fail != 1)}"
        if n_warn:
            verdict += f", {n_warn} warning{'s' * (n_warn != 1)}"
        feats.append(Feature("violations", "text", code, dr.direction, points=np.array([pos + 2.0 * h * normal]),
                             height=1.5 * h, rotation=phi, color=RED if n_fail else (ORANGE if n_warn else GREEN),
                             text=f"{result.route.id} {'as drawn' if dr.direction == 'FWD' else 'reversed'}: {verdict}"))
    return feats


def violation_features(dr: DirectionResult, code: str, h: float, fmt: Lengths) -> list[Feature]:
    """The offending stretch of each track, a marker and a label at each worst point."""
    feats, placed = [], []
    tracks = violation_tracks(dr.sweep.motion, dr.checks.violations)
    for v, track in zip(dr.checks.violations, tracks):
        color = RED if v.severity == "violation" else ORANGE
        feats.append(Feature("violations", "polyline", code, dr.direction, points=thin(track), color=color,
                             name=f"{v.kind} {v.part} {v.side}"))
        at = np.array([[v.x, v.y]])
        feats.append(Feature("violations", "circle", code, dr.direction, points=at, radius=0.8 * h, color=color))
        pos = at[0] + np.array([1.2 * h, 0.6 * h])
        # worst points of several violations often sit together: stack their labels
        while any(abs(pos[0] - q[0]) < 20 * h and abs(pos[1] - q[1]) < 1.6 * h for q in placed):
            pos = pos - np.array([0.0, 1.6 * h])
        placed.append(pos)
        # a leader from the marker to its label, so stacked labels still point at their spot
        feats.append(Feature("violations", "polyline", code, dr.direction, color=color,
                             points=np.array([at[0], pos + np.array([-0.2 * h, 0.3 * h])])))
        feats.append(Feature("violations", "text", code, dr.direction, points=np.array([pos]),
                             height=h, color=color, text=violation_text(v, fmt)))
    return feats
