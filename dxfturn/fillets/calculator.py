"""The fillet calculator: a textbook turn's fillets, without a drawing.

:func:`calculate` builds the turn straight - arc - straight with straights long enough
for the aircraft to settle, sweeps it, and gives the handbook quantities and, with
``geometry``, every method's proposal proved on the curve and on the route
(:mod:`dxfturn.fillets.curve`, :mod:`dxfturn.fillets.route`).

Metres and degrees out; core: no DXF, no click.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from dxfturn import checks
from dxfturn.errors import DxfturnError
from dxfturn.fillets import handbook
from dxfturn.fillets.curve import propose
from dxfturn.fillets.handbook import DEFAULT_M1
from dxfturn.fillets.proposal import METHODS, CurveFillets
from dxfturn.fillets.route import design_route
from dxfturn.fillets.turnframe import frame_from_curve
from dxfturn.geom.guideline import turn
from dxfturn.motion.sweep import Sweep
from dxfturn.rules import standards
from dxfturn.units import parse_units

if TYPE_CHECKING:
    from dxfturn.motion.sweep import CurveInfo
    from dxfturn.rules.aircraft import Aircraft

#: The calculator's bounds (metres): beyond them the figures cannot be meant, and the
#: straights it builds would need unbounded memory.
MAX_RADIUS = 10000.0
MAX_WIDTH = 500.0


def calculate(aircraft: Aircraft, angle_deg: float, radius: float, width: float, margin: float | None = None,
              method: str = "all", guide: str = "cockpit", standard: str = "icao",
              m1: float = DEFAULT_M1, left: bool = True, units: str = "m",
              both_directions: bool = False, geometry: bool = True,
              keep_geometry: bool = False) -> dict:
    """Fillet calculator for a textbook turn, without a drawing.

    The turn is straight - arc of radius R and change of direction ``angle_deg`` -
    straight, with straights long enough for the aircraft to settle; the aircraft starts
    aligned on the entry centerline.

    Parameters
    ----------
    aircraft : Aircraft
    angle_deg : float
        Change of direction Delta, degrees.
    radius, width : float
        Centerline radius R and taxiway width X, in ``units``.
    margin : float, optional
        Gear edge margin M in ``units``; default ``standards.gear_margin(aircraft,
        standard, on_curve=True)``, whose provenance goes in ``margin_source``.
    method : str
        ``"all"`` or one of :data:`METHODS`.
    guide : {"cockpit", "nose"}
    standard : str
        For the default margin.
    m1 : float
        Composite reduced margin, in ``units``.
    left : bool
        Turn direction (a right turn is the mirror image: same numbers).
    units : str
        Units of the lengths given (m, ft, ...). Results are metres and degrees; the
        report layer converts them back (:func:`dxfturn.present.report.fillet_result`).
    both_directions : bool
        Two-way taxiway: proved both ways, outer side checked too.
    geometry : bool
        False: numbers only, no construction and no proof (fast).
    keep_geometry : bool
        Also return the :class:`FilletProposal` objects under ``"_proposals"`` and the
        sweep and frame under ``"_context"``.

    Returns
    -------
    dict
        ``inputs``, ``aircraft``, ``margin_source``, ``motion``, ``quantities`` (the
        :func:`dxfturn.fillets.handbook.curve_quantities` blocks), ``proposals`` (list of
        FilletProposal, when ``geometry``), ``route`` (method -> RouteProof), ``notes``.
        Metres and degrees.
    """
    k = parse_units(units).metres
    radius, width, m1 = radius * k, width * k, m1 * k
    _check_figures(angle_deg, radius, width)
    margin, margin_source = _margin(aircraft, standard, margin, k)
    methods = list(METHODS) if method in (None, "all") else [method.lower()]
    d = aircraft.datum_length(guide)
    lead = _settled_lead(aircraft, guide, angle_deg, radius, width, margin, m1, left)
    g = turn(radius, angle_deg, lead, lead, left)
    sweep = Sweep(g, aircraft, guide)
    sweeps = [("FWD", sweep)] + ([("REV", Sweep(g.reversed(), aircraft, guide))] if both_directions else [])
    curve = sweep.curves[0]
    q = handbook.curve_quantities(sweep, curve, width, margin, m1)
    result = {
        "inputs": {"angle_deg": angle_deg, "radius": radius, "width": width, "margin": margin, "m1": m1,
                   "guide": guide, "standard": standard, "direction": "left" if left else "right",
                   "both_directions": both_directions, "units": units},
        "aircraft": _aircraft_entry(aircraft, d),
        "margin_source": margin_source,
        "methods": methods,
        "quantities": q,
        "notes": list(q["notes"]),
        "proposals": [],
        "route": {},
    }
    if geometry and "icao" in q:
        _prove(result, aircraft, sweeps, curve, d, width, margin, methods, m1, both_directions, keep_geometry)
    return result


def _check_figures(angle_deg: float, radius: float, width: float) -> None:
    """Refuse a turn the calculator cannot mean (metres and degrees)."""
    if not (radius > 0 and width > 0 and 0 < angle_deg <= 360):
        raise DxfturnError("radius and width must be positive and the angle in (0, 360] degrees")
    if radius > MAX_RADIUS or width > MAX_WIDTH:
        raise DxfturnError(f"radius {radius:.6g} m and width {width:.6g} m: no taxiway curve is this large "
                           f"(at most {MAX_RADIUS:g} m and {MAX_WIDTH:g} m); check the figures and --units")


def _margin(aircraft: Aircraft, standard: str, margin: float | None, k: float) -> tuple[float, dict]:
    """The gear edge margin in metres and its provenance: the standard's on a curve, or
    ``margin`` given in units of ``k`` metres."""
    if margin is None:
        sv = standards.gear_margin(aircraft, standard, on_curve=True)
        return float(sv.value), sv.as_dict()
    margin = float(margin) * k
    return margin, {"value": margin, "unit": "m", "provenance": {"rule": "given by the user"}}


def _settled_lead(aircraft: Aircraft, guide: str, angle_deg: float, radius: float, width: float, margin: float,
                  m1: float, left: bool) -> float:
    """Length of the turn's straights: long enough for the tangent points and the decay
    of the deviation below what the straight allows (at most 40 datum lengths)."""
    d = aircraft.datum_length(guide)
    probe = Sweep(turn(radius, angle_deg, 2.0 * d, 6.0 * d, left), aircraft, guide)
    q0 = handbook.curve_quantities(probe, probe.curves[0], width, margin, m1)
    need = [6.0 * d, 60.0]
    if "icao" in q0 and q0["icao"]["F"] is not None:
        need.append(q0["icao"]["F"] + 2.0 * d + width)
    if "faa" in q0 and q0["faa"]["L"] is not None:
        need.append(q0["faa"]["L"] + 3.0 * d + width)
    return min(max(need), 40.0 * d)


def _aircraft_entry(aircraft: Aircraft, d: float) -> dict:
    """The aircraft's figures the calculator's report shows."""
    return {"name": aircraft.name, "datum_length": d,
            "main_gear_width": aircraft.main_gear_width,
            "nose_gear_to_main_gear": aircraft.nose_gear_to_main_gear,
            "max_steering_angle": aircraft.max_steering_angle,
            "gear_legs": [{"name": p, "x": x, "y_outer": y}
                          for p, side, x, y in checks.tyre_edges(aircraft, "left")]}


def _prove(result: dict, aircraft: Aircraft, sweeps: list, curve: CurveInfo, d: float, width: float, margin: float,
           methods: list, m1: float, both_directions: bool, keep_geometry: bool) -> None:
    """Add the proposals, proved on the curve and on the route, to ``result``."""
    sweep = sweeps[0][1]
    props = propose(sweeps, curve, width, margin, methods, m1, None, both_directions, result["quantities"])
    result["proposals"] = props
    frame = frame_from_curve(sweep.guideline, curve, width)
    reference = frame.reference_taxiway(d + width)
    result["route"] = design_route(sweeps, {curve.index: CurveFillets(width, "--width", props)}, aircraft, margin,
                                   reference)
    if keep_geometry:
        result["_proposals"] = props
        result["_context"] = {"sweep": sweep, "curve": curve, "frame": frame, "reference": reference}
