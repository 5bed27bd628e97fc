"""Plane geometry in local metres: angles and vectors, guideline segments and chains,
nearest-piece distances, the signed distance to a pavement edge, and maxima of
sampled functions. Knows nothing of aircraft, DXF or the command line."""
from dxfturn.geom.guideline import Guideline, Kink, by_segment, turn
from dxfturn.geom.pavement import PavementIndex
from dxfturn.geom.segments import Arc, Curve, Line, Segment, arc_points, bulge_arc
from dxfturn.geom.vectors import TAU, left_normal, line_intersection, unit, wrap_angle

__all__ = ["Guideline", "Kink", "by_segment", "turn", "PavementIndex", "Arc", "Curve", "Line", "Segment",
           "arc_points", "bulge_arc", "TAU", "left_normal", "line_intersection", "unit", "wrap_angle"]
