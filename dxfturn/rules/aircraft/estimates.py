"""Estimates and defaults for what an aircraft file leaves out, with the rules as text.

A file needs only ``name``, ``cockpit_to_main_gear`` and ``main_gear_width``; the
loader fills the rest by the rules here (``ESTIMATE_RULES`` and ``DEFAULT_RULES`` hold
the text the reports quote) and lists the estimated field names in
:attr:`~dxfturn.rules.aircraft.model.Aircraft.estimated`.
"""
from __future__ import annotations

import math

ESTIMATE_RULES = {
    "nose_gear_to_main_gear": "0.9 x cockpit_to_main_gear (seed types 0.83-0.94)",
    "length": "2.4 x max(cockpit_to_main_gear, nose_gear_to_main_gear) (seed types 2.25-2.53)",
    "wingspan": "0.95 x length (seed types 0.87-1.10)",
    "gear": "single main leg at x = 0, outer tyre edge at main_gear_width / 2",
    "outline": "generic swept-wing jet from seed-template proportions (dxfturn.rules.aircraft.estimate_outline)",
    "wingtip": "from the outline",
    "stabiliser_tip": "from the outline",
}

#: Used when a file gives no maximum nose-wheel steering angle (degrees). At or below
#: 32 of the 33 limits cited in the library (NTUA Table 2.1: 65-78; seed turn data:
#: 60-75, and 50 for the A300B-B2's tabulated turn), so a route that passes with the
#: default is within the steering of nearly every cited type; the run reports its use.
DEFAULT_MAX_STEERING_ANGLE = 60.0

DEFAULT_RULES = {
    "max_steering_angle": f"{DEFAULT_MAX_STEERING_ANGLE:g} deg, dxfturn's default for a type without a cited "
                          "limit (at or below 32 of the 33 limits cited in the library)",
}


def default_source(field_name: str) -> str:
    """The ``[sources]`` text of a field given dxfturn's default."""
    return f"default: {DEFAULT_RULES[field_name]}"


def estimate_outline(
    length: float, wingspan: float, nose_x: float
) -> tuple[list[tuple[float, float]], tuple[float, float], tuple[float, float]]:
    """Left half of a generic swept-wing jet outline in the body frame.

    Proportions come from the seed plan templates (A319, B737-800, A380, B747-8 of
    the NTUA study), measured relative to U, the nose tip and the tail end and rounded:
    fuselage half width 0.05 L; wing root leading edge 0.16 L ahead of U, trailing
    edge 0.03 L behind it; leading-edge sweep 32 degrees; tip chord 0.1 of the
    semi-span; stabiliser root 0.145 L ahead of the tail end, tip leading and trailing
    edges 0.05 L and 0.01 L ahead of it, stabiliser semi-span 0.36 of the wing's. The
    wingtip's trailing edge is kept ahead of the stabiliser tip's leading edge (less
    sweep) so that short, wide types (the B-2 flying wing) still get a simple polygon.

    Parameters
    ----------
    length, wingspan : float
        Metres.
    nose_x : float
        Body x of the nose tip; the tail end is at ``nose_x - length``.

    Returns
    -------
    left : list of (x, y)
        From the nose tip to the tail end, both on the axis.
    wingtip, stabiliser_tip : (x, y)
        Left tips: the trailing point of each tip chord, the one farther from the
        main gear axle, which sweeps the wider arc in a turn.
    """
    L = float(length)
    b2 = 0.5 * float(wingspan)
    tail_x = nose_x - L
    fw = min(0.05 * L, 0.4 * b2)
    root_le = 0.16 * L
    root_te = -0.03 * L
    st_root = tail_x + 0.145 * L
    st_y = max(0.36 * b2, fw * 1.5)
    st_le = tail_x + 0.05 * L
    st_te = tail_x + 0.01 * L
    tip_te = max(root_le - math.tan(math.radians(32.0)) * max(b2 - fw, 0.0) - 0.1 * b2, st_le)
    tip_le = tip_te + 0.1 * b2
    left = [
        (nose_x, 0.0),
        (nose_x - 0.13 * L, fw),
        (root_le, fw),
        (tip_le, b2),
        (tip_te, b2),
        (root_te, fw),
        (st_root, fw),
        (st_le, st_y),
        (st_te, st_y),
        (tail_x, 0.0),
    ]
    return left, (tip_te, b2), (st_te, st_y)


def estimated_nose_x(d: float, w: float, length: float) -> float:
    """Body x of the nose tip when no outline is given.

    The nose is 0.07 L ahead of the farther of cockpit and nose gear (A320 and
    B747-400 within 0.3 m, A380 2 m), kept between 0.3 L and 0.7 L ahead of U so that
    the generic outline stays a simple polygon for any proportions.
    """
    return min(max(max(d, w) + 0.07 * length, 0.3 * length), 0.7 * length)
