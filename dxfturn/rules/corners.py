"""The radius of the turn analysed at a corner drawn without an arc.

A painted centerline often changes direction at a vertex, or two centerlines meet at an
angle, where a pilot simply turns. dxfturn analyses that turn as the arc tangent to both
legs (:func:`dxfturn.geom.joints.corner_arc`) of the radius :func:`corner_radius` gives:
the larger of the minimum centre-line radius for the aircraft's group (Horonjeff Table
6-23, by ADG; by the code letter of the same wingspan band for ICAO) and the radius its
nose-wheel steering limit allows. The rule and its source are in ``standards.toml``
(``[corner_radius]``).
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

from dxfturn.errors import DxfturnError
from dxfturn.rules.standards.lookup import adg_for, letter_for
from dxfturn.rules.standards.tables import tables
from dxfturn.units import FOOT

if TYPE_CHECKING:
    from dxfturn.rules.aircraft.model import Aircraft


def steering_radius(d: float, w: float, limit_deg: float | None) -> float:
    """Smallest guideline radius whose steady-state nose-wheel angle is within the limit.

    On an arc of radius R the guided turn tends to ``sin(beta) = d / R`` and the nose
    wheel, ``w`` ahead of the main gear, to ``tan(B) = (w / d) tan(beta)``; B grows to
    that value from below, so an arc at this radius never needs more than the limit.
    """
    if not limit_deg or limit_deg >= 90.0:
        return d
    beta = math.atan((d / w) * math.tan(math.radians(limit_deg)))
    return d / math.sin(beta)


def corner_radius(aircraft: Aircraft, standard: str, guide: str = "cockpit") -> tuple[float, str]:
    """(radius in metres, why) of the arc analysed at a corner drawn without one."""
    rule = tables()["corner_radius"]
    table = tables()[rule["table"]]
    try:
        if standard.startswith("icao"):
            letter = letter_for(aircraft, standard).value
            group = rule["groups"][rule["letters"].index(letter)]
            who = f"code letter {letter} (ADG {group} band)"
        else:
            group, _ = adg_for(aircraft)
            who = f"ADG {group}"
        std = table["centerline_radius"][table["groups"].index(group)] * FOOT
    except (DxfturnError, ValueError, KeyError):
        std, who = 0.0, "no group"
    d = aircraft.datum_length(guide)
    steer = steering_radius(d, aircraft.nose_gear_to_main_gear, aircraft.max_steering_angle)
    if steer > std:
        return steer, (f"the radius the {aircraft.max_steering_angle:g} deg steering limit allows "
                       f"(larger than the {std:.1f} m of Horonjeff Table 6-23 for {who})")
    return std, f"Horonjeff Table 6-23 centre-line radius for {who}"
