"""Handbook fillet formulae, evaluated exactly: ICAO Doc 9157, its composite variant, FAA 1989.

The handbooks read ``lambda_max`` and the steering angle at the curve's end off charts;
here they come from the exact engine (:class:`dxfturn.motion.sweep.Sweep`), and the formulae
of ``../shared/reference/kinematics.md`` are applied to them as written. Nothing in this
module draws or proves a fillet: :mod:`dxfturn.fillets.turnframe` builds the edges and
:mod:`dxfturn.fillets.curve` designs and proves them.

The R/d < 1 rule
----------------
Doc 9157 says "if d > R, use R/d = 1": its charts stop at R/d = 1. dxfturn applies it
exactly where the charts would be read: for the ICAO formulae, when R < d the values
``lambda_max`` and ``beta_max`` are taken from the exact engine on a turn of the same
deflection with radius R' = d (R/d = 1), and ``r = R - (lambda_max + M + T/2)`` keeps
the actual centerline radius R, because the fillet arc is drawn concentric with the
drawn arc. The exact motion on the actual radius is reported beside them and the proof
uses the actual motion, so whether the rule is good enough is checked, not assumed.

Metres and radians inside (degrees in the returned blocks); core: no DXF, no click.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

from dxfturn import checks
from dxfturn.errors import DxfturnError
from dxfturn.geom.guideline import turn
from dxfturn.motion.sweep import Sweep
from dxfturn.checks.steering import STEERING_WARNING_DEG
from dxfturn.rules import standards

if TYPE_CHECKING:
    from dxfturn.motion.sweep import CurveInfo
    from dxfturn.rules.aircraft import Aircraft

#: Reduced margin M1 of the ICAO composite fillet when none is given (metres).
DEFAULT_M1 = 1.5

def tangent_distance(beta_max: float, lambda_allowed: float, d: float) -> tuple[float, float]:
    """ICAO distance F travelled on the exit straight and tangent length l.

    Parameters
    ----------
    beta_max : float
        Steering angle at the end of the curve, radians.
    lambda_allowed : float
        Deviation of U allowed on the straight without fillet, metres (> 0).
    d : float
        Datum length.

    Returns
    -------
    (F, l)
        ``F = d ln(tan(beta_max/2) / tan(beta_res/2))`` with ``beta_res = asin(lambda_a/d)``
        (the tractrix distance for beta to decay from beta_max to beta_res), and
        ``l = F - d``. ``F = 0`` when beta_max <= beta_res (no tangent needed).
    """
    beta_res = math.asin(min(1.0, lambda_allowed / d))
    if beta_max <= beta_res:
        return 0.0, -d
    f = d * math.log(math.tan(beta_max / 2.0) / math.tan(beta_res / 2.0))
    return f, f - d


def icao_quantities(lambda_max: float, beta_max: float, d: float, radius: float,
                    gear_width: float, width: float, margin: float) -> dict:
    """ICAO Doc 9157 arc-and-tangent quantities.

    Parameters
    ----------
    lambda_max : float
        Largest deviation of U from the guideline over the curve and its exit (m).
    beta_max : float
        Steering angle at the end of the curve (radians).
    d, radius, gear_width, width, margin : float
        Datum length, centerline radius R, outer main gear width T, taxiway width X and
        clearance M, metres.

    Returns
    -------
    dict
        ``lambda_max, r, lambda_allowed, beta_max_deg, beta_residual_deg, F, l`` (m and
        degrees), ``feasible`` (False when ``lambda_allowed <= 0``: the taxiway is too
        narrow for the aircraft even on the straight) and ``required_width`` (T + 2M,
        the width that gives ``lambda_allowed = 0``). ``F``, ``l`` and
        ``beta_residual_deg`` are ``None`` when not feasible.
    """
    lam_a = width / 2.0 - (margin + gear_width / 2.0)
    out = {
        "lambda_max": lambda_max,
        "r": radius - (lambda_max + margin + gear_width / 2.0),
        "lambda_allowed": lam_a,
        "beta_max_deg": math.degrees(beta_max),
        "beta_residual_deg": None,
        "F": None,
        "l": None,
        "feasible": lam_a > 0,
        "required_width": gear_width + 2.0 * margin,
    }
    out["notes"] = []
    if lam_a > 0:
        f, l = tangent_distance(beta_max, lam_a, d)
        out.update(beta_residual_deg=math.degrees(math.asin(min(1.0, lam_a / d))), F=f, l=max(l, 0.0))
        if l < 0:
            # Q cannot lie before the curve end: the tangents start at the PC and PT
            out["notes"].append(
                f"l = F - d = {l:.2f} m < 0: no tangent beyond the curve end is needed (beta at the curve "
                f"end {math.degrees(beta_max):.2f} deg, residual {out['beta_residual_deg']:.2f} deg); l taken as 0")
    return out


def composite_quantities(beta_max: float, d: float, gear_width: float, width: float,
                         margin: float, m1: float = DEFAULT_M1) -> dict:
    """ICAO composite fillet: the intermediate point found with a reduced margin M1.

    Returns
    -------
    dict
        ``m1``, ``lambda_allowed_m1 = X/2 - (M1 + T/2)``, ``beta_residual_m1_deg``,
        ``F1``, ``l1`` (distance of the intermediate point beyond the curve end along the
        straight) and ``offset = M - M1`` (how far beyond the straight edge, towards the
        turn centre, the fillet edge passes at that point). ``l1`` is ``None`` when
        ``lambda_allowed_m1 <= 0``.
    """
    lam1 = width / 2.0 - (m1 + gear_width / 2.0)
    out = {"m1": m1, "lambda_allowed_m1": lam1, "beta_residual_m1_deg": None,
           "F1": None, "l1": None, "offset": margin - m1}
    if lam1 > 0:
        f1, l1 = tangent_distance(beta_max, lam1, d)
        out.update(beta_residual_m1_deg=math.degrees(math.asin(min(1.0, lam1 / d))), F1=f1, l1=l1)
    return out


def faa_quantities(d: float, wheelbase: float, radius: float, width: float, gear_width: float,
                   margin: float, a_t: float) -> dict:
    """FAA AC 150/5300-13 (1989) analytic fillet quantities.

    Parameters
    ----------
    d : float
        Cockpit to main gear (CMG), metres.
    wheelbase : float
        Nose gear to main gear w, metres.
    radius, width, gear_width, margin : float
        Centerline radius R, taxiway width W, main gear width u, edge margin M (m).
    a_t : float
        Steering angle A at the PT, radians (from the exact engine, or a chart).

    Returns
    -------
    dict
        ``A_max_deg = asin(d/R)``, ``B_max_deg = atan((w/d) tan A_max)``,
        ``F = sqrt(R^2 + d^2 - 2 R d sin A_max) - u/2 - M`` (fillet radius),
        ``L = d ln(4 d tan(A_t/2) / (W - u - 2M)) - d`` (lead-in length beyond the PT),
        ``A_t_deg`` and ``warnings``. When d >= R there is no steady state (A_max is set
        to 90 degrees); when ``W <= u + 2M``, ``L`` is ``None``.
    """
    warnings = []
    if d < radius:
        a_max = math.asin(d / radius)
    else:
        a_max = math.pi / 2.0
        warnings.append(f"d {d:.2f} m >= R {radius:.2f} m: no steady state on the curve "
                        "(A_max = 90 deg); the nose-wheel steering limit governs")
    b_max = math.atan2(wheelbase * math.sin(a_max), d * math.cos(a_max))
    f = math.sqrt(max(radius**2 + d**2 - 2.0 * radius * d * math.sin(a_max), 0.0)) - gear_width / 2.0 - margin
    if math.degrees(b_max) > STEERING_WARNING_DEG:
        warnings.append(f"B_max {math.degrees(b_max):.1f} deg exceeds {STEERING_WARNING_DEG:g} deg "
                        "(FAA design practice: tyre scrubbing)")
    free = width - gear_width - 2.0 * margin
    l_in = None
    if free <= 0:
        warnings.append(f"W {width:g} m <= u + 2M = {gear_width + 2 * margin:g} m: the lead-in length "
                        "is undefined (taxiway too narrow on the straight)")
    elif a_t > 0:
        l_in = d * math.log(4.0 * d * math.tan(a_t / 2.0) / free) - d
        if l_in < 0:
            warnings.append(f"L = {l_in:.2f} m < 0: no lead-in beyond the PT is needed; L taken as 0")
            l_in = 0.0
    if f <= 0:
        warnings.append(f"fillet radius F = {f:.2f} m <= 0: the fillet fills the inside of the curve")
    return {"A_max_deg": math.degrees(a_max), "B_max_deg": math.degrees(b_max), "F": f, "L": l_in,
            "A_t_deg": math.degrees(a_t), "steady_state": d < radius, "warnings": warnings}


def tdg_row(aircraft: Aircraft, deflection_deg: float) -> dict | None:
    """The 13A TDG fillet row for the aircraft's TDG, as plain data (or None)."""
    cls = aircraft.classification
    tdg = cls.get("faa_tdg")
    how = "FAA-assigned TDG"
    if not tdg:
        try:
            tdg = standards.faa_tdg(aircraft.main_gear_width, aircraft.cockpit_to_main_gear).value
            how = "TDG computed from MGW and CMG [unverified]"
        except Exception:  # noqa: BLE001 - a missing classification is reported, not fatal
            return None
    try:
        row = standards.tdg_fillet_row(str(tdg), deflection_deg).as_dict()
    except DxfturnError as exc:
        return {"tdg": str(tdg), "error": str(exc)}
    row["label"] = "table values (FAA AC 150/5300-13A TDG fillet tables, feet), not geometry"
    row["tdg_source"] = how
    return row


def curve_quantities(sweep: Sweep, curve: CurveInfo, width: float, margin: float, m1: float = DEFAULT_M1) -> dict:
    """Every handbook number for one curve, from the exact engine.

    Returns
    -------
    dict
        Blocks ``motion`` (exact values on the drawn radius), ``icao``, ``composite``,
        ``faa`` and ``tdg_table``, plus ``notes``.
    """
    ac = sweep.aircraft
    d = sweep.motion.d
    gear = float(ac.main_gear_width)
    wheelbase = float(ac.nose_gear_to_main_gear)
    radius = curve.radius
    notes = []
    limit = ac.max_steering_angle
    motion = {
        "datum_length": d, "radius": radius, "deflection_deg": curve.deflection_deg,
        "direction": curve.direction,
        "lambda_max": curve.lambda_max,
        "lambda_max_after_curve_end": curve.lambda_max_station - curve.station_end,
        # unsigned: a right turn is the mirror image of a left one
        "beta_max_deg": abs(curve.beta_end_deg),
        "max_nose_steering_deg": curve.max_nose_steering_deg,
        "steering_limit_deg": limit,
        "steering_exceeded": [],
    }
    if limit is not None and curve.max_nose_steering_deg > limit:
        # the same stretches the route's steering check reports, over this curve and exit
        _, found, _ = checks.steering_checks(sweep.motion, ac, station_range=(
            curve.station_start, max(curve.influence_end, curve.station_start + 1e-9)))
        spans = [(v.station_start, v.station_end) for v in found if v.severity == "violation"]
        motion["steering_exceeded"] = spans
        notes.append(f"nose-wheel steering reaches {curve.max_nose_steering_deg:.1f} deg, above the "
                     f"aircraft's maximum {limit:g} deg, between stations "
                     + ", ".join(f"{a:.1f}-{b:.1f}" for a, b in spans)
                     + ": this guideline cannot be flown as drawn")
    out = {"motion": motion, "notes": notes}
    if radius is None:
        notes.append(curve.note or "curve has no radius")
        return out
    beta_end = math.radians(abs(curve.beta_end_deg))
    lam, beta = curve.lambda_max, beta_end
    icao_notes = []
    if radius < d:
        # Doc 9157: if d > R use R/d = 1 (the charts stop there); evaluate the chart
        # quantities exactly on a turn of radius d with the same deflection
        ref = Sweep(turn(d, curve.deflection_deg, 2.0 * d, 12.0 * d), ac, sweep.guide)
        c1 = ref.curves[0]
        lam, beta = c1.lambda_max, math.radians(abs(c1.beta_end_deg))
        icao_notes.append(f"R/d = {radius / d:.3f} < 1: lambda_max {lam:.2f} m and beta_max "
                          f"{math.degrees(beta):.2f} deg taken at R/d = 1 (Doc 9157); on the drawn radius "
                          f"they are {curve.lambda_max:.2f} m and {math.degrees(beta_end):.2f} deg")
    icao = icao_quantities(lam, beta, d, radius, gear, width, margin)
    icao["R_over_d"] = radius / d
    icao["rule_R_over_d"] = "R/d = 1 used (Doc 9157)" if radius < d else "not needed (R >= d)"
    icao["notes"] = icao_notes + icao["notes"]
    out["icao"] = icao
    out["composite"] = composite_quantities(beta, d, gear, width, margin, m1)
    out["faa"] = faa_quantities(d, wheelbase, radius, width, gear, margin, beta_end)
    if sweep.guide != "cockpit":
        out["faa"]["warnings"].append("the FAA method assumes the cockpit over the centerline; "
                                      f"d here is the {sweep.guide} datum length")
    out["tdg_table"] = tdg_row(ac, curve.deflection_deg)
    return out
