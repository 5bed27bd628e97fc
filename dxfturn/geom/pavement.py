"""Signed distance to the edge of a paved region, indexed for many points.

Positive inside the pavement, negative outside; local metres.
"""
from __future__ import annotations

from typing import TYPE_CHECKING


import numpy as np
import shapely
from shapely import STRtree

from dxfturn.errors import DxfturnError

if TYPE_CHECKING:
    from collections.abc import Iterable

#: First search radius for the nearest pavement edge (metres).
NEAREST_REACH = 30.0
#: Pavement with at most this many edges is measured without a tree (each distance
#: visits every edge: about 20 ns an edge, against some 40 us a query of the tree).
DIRECT_EDGES = 2000


# --------------------------------------------------------------------------- pavement


class PavementIndex:
    """Signed distance to the pavement edge, indexed for many points.

    Parameters
    ----------
    pavement : shapely Polygon, MultiPolygon, or a sequence of polygons
        Local metres. Overlapping or touching pieces are merged first, so that the
        edges between two pieces of pavement are not taken for pavement edges.

    Notes
    -----
    The boundary (outer rings and holes) is cut into single segments in an STRtree;
    the distance of a point is that of its nearest segment (``query_nearest``), and
    its sign comes from a prepared point-in-polygon test. Up to
    :data:`DIRECT_EDGES` edges (a proof's window) the distance is taken to the rings
    directly: the same nearest segment, the same number, without building the tree.
    """

    def __init__(self, pavement: shapely.Geometry | Iterable[shapely.Geometry] | PavementIndex) -> None:
        geom = _pavement_geometry(pavement)
        self.geometry = geom
        rings = shapely.get_rings(shapely.get_parts(geom))
        edges = int(np.sum(shapely.get_num_coordinates(rings))) - len(rings)
        if edges < 1:
            raise DxfturnError("the pavement has no edges")
        self.tree = None
        if edges <= DIRECT_EDGES:
            # a proof's window: one distance to all its rings beats building a tree
            self.edges = shapely.multilinestrings(rings)
        else:
            xy, ring = shapely.get_coordinates(rings, return_index=True)
            keep = ring[:-1] == ring[1:]
            self.segments = shapely.linestrings(np.stack([xy[:-1][keep], xy[1:][keep]], axis=1))
            self.tree = STRtree(self.segments)
        shapely.prepare(geom)

    def edge_distance(self, geoms: np.ndarray) -> np.ndarray:
        """Distance from each geometry to the nearest pavement edge."""
        if self.tree is None:
            return shapely.distance(self.edges, geoms)
        out = np.full(len(geoms), np.inf)
        todo = np.arange(len(geoms))
        # a bounded nearest search prunes the tree far better; the few geometries with
        # no edge within reach are searched again with a larger bound
        reach = NEAREST_REACH
        while len(todo):
            idx, dist = self.tree.query_nearest(geoms[todo], max_distance=reach, all_matches=False,
                                                return_distance=True)
            out[todo[idx[0]]] = dist
            todo = todo[~np.isfinite(out[todo])]
            reach = reach * 8.0 if reach < 1e6 else None
        return out

    def signed_distance(self, xy: np.ndarray) -> np.ndarray:
        """Signed distance (m) of points (n, 2): + inside the pavement, - outside."""
        xy = np.atleast_2d(np.asarray(xy, float))
        if not len(xy):
            return np.zeros(0)
        d = self.edge_distance(shapely.points(xy))
        inside = shapely.intersects_xy(self.geometry, xy[:, 0], xy[:, 1])
        return np.where(inside, d, -d)

    def chord_distance(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Distance from each segment a[i]-b[i] to the nearest pavement edge."""
        if not len(a):
            return np.zeros(0)
        return self.edge_distance(shapely.linestrings(np.stack([a, b], axis=1)))


def _pavement_geometry(pavement: shapely.Geometry | Iterable[shapely.Geometry] | PavementIndex) -> shapely.Geometry:
    if isinstance(pavement, PavementIndex):
        return pavement.geometry
    if isinstance(pavement, shapely.Geometry):
        geoms = [pavement]
    else:
        geoms = list(pavement)
    geoms = [g for g in geoms if g is not None and not g.is_empty]
    polys = [p for g in geoms for p in shapely.get_parts(g) if p.geom_type == "Polygon"]
    if not polys:
        raise DxfturnError("no pavement polygons to check the gear against")
    if len(polys) == 1 and polys[0].is_valid:
        return polys[0]
    merged = shapely.union_all(shapely.make_valid(np.asarray(polys, dtype=object)))
    return shapely.MultiPolygon([p for p in shapely.get_parts(merged) if p.geom_type == "Polygon"]) \
        if merged.geom_type != "Polygon" else merged


