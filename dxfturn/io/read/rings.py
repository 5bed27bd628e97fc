"""Closed rings to polygons: repairing slips, nesting by depth, keeping the polygonal parts.

* **Nesting.** Boundaries nest together: a boundary inside an odd number of others is
  a hole, inside an even number it is paved again (CAD's normal hatch island
  detection); boundaries that merely overlap are unioned; an exact duplicate (a hatch
  drawn over its own boundary polyline) counts once (:func:`even_odd`).
"""
from __future__ import annotations

import math
from collections import defaultdict

import numpy as np
import shapely

from dxfturn.errors import DrawingError
from dxfturn.geom.chain import JOIN_EPS

def ring_polygon(points: np.ndarray, label: str, strict: bool, warnings: list) -> shapely.Geometry | None:
    """A valid polygon from a closed ring; repairs slips, rejects real self-crossings."""
    pts = np.asarray(points, float)
    # joints of chained pieces repeat a vertex up to round-off: such near-twins make
    # needle slivers that shapely calls self-intersections
    keep = np.concatenate([[True], np.hypot(*np.diff(pts, axis=0).T) > JOIN_EPS])
    pts = pts[keep]
    if len(pts) > 1 and math.hypot(*(pts[0] - pts[-1])) <= JOIN_EPS:
        pts = pts[:-1]
    if len(np.unique(pts, axis=0)) < 3:
        warnings.append(f"the outline {label} has fewer than three distinct vertices and was skipped")
        return None
    x, y = pts[:, 0] - pts[:, 0].mean(), pts[:, 1] - pts[:, 1].mean()
    area = 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)))
    poly = shapely.Polygon(pts)
    if poly.is_valid:
        if poly.area <= 0:
            warnings.append(f"the outline {label} encloses no area and was skipped")
            return None
        return poly
    fixed = shapely.make_valid(poly)
    parts = [g for g in shapely.get_parts(fixed) if isinstance(g, shapely.Polygon)]
    biggest = max((g.area for g in parts), default=0.0)
    parts = [g for g in parts if g.area > 1e-9 * max(biggest, area)]  # round-off slivers
    if not parts:
        warnings.append(f"the outline {label} encloses no area and was skipped")
        return None
    if len(parts) == 1 and area > 0 and abs(parts[0].area - area) <= 0.01 * area:
        warnings.append(f"the outline {label} touched or crossed itself slightly and was repaired")
        return parts[0]
    if strict:
        raise DrawingError(
            f"the outline {label} crosses itself (it falls into {len(parts)} pieces of "
            f"{sum(p.area for p in parts):.4g} m2 against its drawn area {area:.4g} m2); "
            "redraw it as a simple closed polyline (AutoCAD: OVERKILL, or BOUNDARY inside it)"
        )
    warnings.append(f"the outline {label} crosses itself; its {len(parts)} enclosed pieces were used")
    return shapely.union_all(parts) if parts else None


def even_odd(polys: list, labels: list, warnings: list) -> shapely.Geometry | None:
    """Union of polygons with holes by nesting depth (see module docstring)."""
    if not polys:
        return None
    tree = shapely.STRtree(polys)
    outer, inner = tree.query(polys, predicate="covers")
    keep = np.ones(len(polys), dtype=bool)
    covered_by = defaultdict(set)
    for i, j in zip(outer, inner):
        if i != j:
            covered_by[j].add(i)
    for j in range(len(polys)):
        for i in list(covered_by[j]):
            if j in covered_by[i] and i < j and keep[i]:
                # two identical boundaries (a hatch over its own outline): count once
                keep[j] = False
                warnings.append(f"the outline {labels[j]} repeats {labels[i]} and was counted once")
                break
    depth = {j: sum(1 for i in covered_by[j] if keep[i]) for j in range(len(polys)) if keep[j]}
    pieces = []
    for i, d in depth.items():
        if d % 2:
            continue
        holes = [polys[j] for j, dj in depth.items() if dj == d + 1 and i in covered_by[j]]
        pieces.append(polys[i].difference(shapely.union_all(holes)) if holes else polys[i])
    return shapely.union_all(pieces)


def polygonal(geom: shapely.Geometry) -> shapely.Polygon | shapely.MultiPolygon:
    """Only the polygonal parts of a geometry, as Polygon or MultiPolygon."""
    parts = [g for g in shapely.get_parts(geom) if isinstance(g, shapely.Polygon) and not g.is_empty]
    if len(parts) == 1:
        return parts[0]
    return shapely.MultiPolygon(parts)
