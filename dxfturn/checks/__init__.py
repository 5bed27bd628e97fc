"""Clearance checks along a route: pavement-edge margins, obstacle clearance, steering.

Conventions
-----------
- Clearance is measured for **every station of the route from 0 to its length** (or
  the ``station_range`` given): the start pose (datum point S at station 0, U a datum
  length behind it on the start direction) and the end pose count like any other.
- Gear margin: signed distance from a tyre's outer edge point to the pavement edge,
  positive inside the pavement, negative when the point is off it. Each main gear leg
  is checked on both sides at its own x (legs at different x track differently). The
  nose gear is a point on the axis (its tyre width is not in the aircraft data) unless
  the aircraft gives ``nose_gear_width``.
- Obstacle clearance: distance (>= 0, zero when overlapping) from the aircraft's plan
  outline, by part, to each obstacle. Parts: ``wingtip`` (left, right) = the outline
  within the outer ``WINGTIP_FRACTION`` (20 %) of the wing semi-span; ``horizontal
  stabiliser`` (left, right) = the outline within the outer ``STABILISER_FRACTION``
  (50 %) of the stabiliser semi-span and aft of the midpoint between wingtip and
  stabiliser tip stations; ``wing`` (left, right) = the rest of the wing outboard of the
  fuselage side; ``fuselage`` = the rest of the outline (fuselage, nose, tail
  and the stabiliser roots). Obstacles farther than ``clearance +
  search_extra`` from a part everywhere are not measured for it.
- Steering: nose-wheel steering angle magnitude, degrees. Above the aircraft's maximum:
  ``kind="steering"``, ``severity="violation"`` (cannot be flown); above 50 degrees (FAA
  design practice, tyre scrubbing): ``kind="steering"``, ``severity="warning"``.
- **One tolerance.** A requirement counts as met when the value is at least the
  required value less :data:`TOLERANCE` (5 mm, below the precision pavement is drawn
  and built to): a violation is a stretch below the required value whose worst point
  is deeper than that, and its ends are where the value crosses the required value.
  The same tolerance decides every check here and every fillet proof
  (:mod:`dxfturn.fillets.proof`), so that pavement proved to pass passes the check too.
  A violation is one maximal run of samples below the required value; two violations
  separated by less than a sample spacing may be reported as one.

The package is core: plain numpy and shapely, no DXF, no command line.
"""
from dxfturn.checks.gear import gear_margins, gear_points, tyre_edges
from dxfturn.checks.obstacles import SEARCH_EXTRA, obstacle_clearances
from dxfturn.checks.parts import Part, aircraft_parts
from dxfturn.checks.route import CheckResult, check_route, violation_tracks
from dxfturn.checks.steering import STEERING_WARNING_DEG, steering_checks

__all__ = ["CheckResult", "check_route", "violation_tracks", "gear_margins", "gear_points", "tyre_edges",
           "obstacle_clearances", "SEARCH_EXTRA", "Part", "aircraft_parts", "steering_checks",
           "STEERING_WARNING_DEG"]
