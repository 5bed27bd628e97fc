"""The typed data that flows from the reader through the analysis to the presenters."""
from __future__ import annotations

from dataclasses import dataclass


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

    @property
    def label(self) -> str:
        return f"{self.part} {self.side}".strip()
