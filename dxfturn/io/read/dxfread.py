"""Reading adapter: routes, pavement and obstacles out of a DXF drawing (the names, in one place).

This module and the writer are the only ones that talk to ezdxf. The reading is split
by job into the modules of :mod:`dxfturn.io.read`; this module gathers their public
names, so that callers keep writing ``dxfread.open_drawing`` and ``dxfread.Route``:

* :func:`open_drawing` (:mod:`~dxfturn.io.read.document`) reads the file (recovering a
  damaged one when ezdxf can), settles the units and chooses a local origin;
  :func:`focus` (:mod:`~dxfturn.io.read.walk`) sets it from the analysed layers;
* :func:`read_routes` (:mod:`~dxfturn.io.read.routes`) makes one
  :class:`~dxfturn.geom.guideline.Guideline` per centerline (polylines as drawn,
  LINE/ARC/SPLINE/ELLIPSE pieces chained end to end), :func:`near_misses` lists the
  route ends that almost meet;
* :func:`read_pavement` (:mod:`~dxfturn.io.read.areas`) makes the paved area as one
  shapely (Multi)Polygon;
* :func:`read_obstacles` (:mod:`~dxfturn.io.read.obstacles`) makes one shapely
  geometry per obstacle entity;
* every entity on a role's layers is used, counted or refused with the reason
  (:class:`Accounting`, :mod:`~dxfturn.io.read.accounting`).

The entity walk through block references is :mod:`~dxfturn.io.read.walk`, entities to
segments :mod:`~dxfturn.io.read.curves`, entities to outlines
:mod:`~dxfturn.io.read.outlines`, rings to polygons :mod:`~dxfturn.io.read.rings`, and
the chaining of pieces end to end :mod:`~dxfturn.geom.chain`.
"""
from __future__ import annotations

from dxfturn.geom.chain import CHAIN_TOL, JOIN_EPS
from dxfturn.geom.nearmiss import NEAR_MISS
from dxfturn.io.read.accounting import (ANNOTATION_TYPES, AREA_TYPES, LINEAR_TYPES, ROLES, SOLID_TYPES,
                                        Accounting, Refused)
from dxfturn.io.read.areas import CLOSE_GAP, SLIVER, read_pavement
from dxfturn.io.read.curves import (CURVE_FRACTION, CURVE_STEP, FLATTEN_TOL, MAX_BULGE, MAX_VERTICES,
                                    STRAIGHT_RADIUS)
from dxfturn.io.read.document import ABSURD_COORDINATE, LARGE_FILE, Drawing, check_coordinates, open_drawing
from dxfturn.io.read.obstacles import Obstacle, read_obstacles
from dxfturn.io.read.routes import Route, near_misses, read_routes
from dxfturn.io.read.walk import FAR_AWAY, MAX_BLOCK_DEPTH, focus

__all__ = ["ANNOTATION_TYPES", "AREA_TYPES", "LINEAR_TYPES", "ROLES", "SOLID_TYPES", "Accounting", "Refused",
           "CLOSE_GAP", "SLIVER", "read_pavement", "CHAIN_TOL", "JOIN_EPS", "CURVE_FRACTION", "CURVE_STEP",
           "FLATTEN_TOL", "MAX_BULGE", "MAX_VERTICES", "STRAIGHT_RADIUS", "ABSURD_COORDINATE", "LARGE_FILE",
           "Drawing", "check_coordinates", "open_drawing", "Obstacle", "read_obstacles", "NEAR_MISS", "Route",
           "near_misses", "read_routes", "FAR_AWAY", "MAX_BLOCK_DEPTH", "focus"]
