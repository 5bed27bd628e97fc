"""Signed distance to the edge of a paved region, indexed for many points; and the
closing of the cracks between pavement pieces that no designer means as edges.

Positive inside the pavement, negative outside; local metres.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import shapely
from shapely import STRtree

from dxfturn.errors import DxfturnError
from dxfturn.geom.edgecells import EdgeCells

if TYPE_CHECKING:
    from collections.abc import Iterable

#: First search radius for the nearest pavement edge (metres).
NEAREST_REACH = 30.0
#: A direct window (up to DIRECT_EDGES) is measured through cells too (its segments'
#: tree built on first use), for a call of at least BOUND_POINTS points on BOUND_EDGES
#: edges: GEOS then spends some 2-4 us a point visiting every edge.
BOUND_POINTS = 256
BOUND_EDGES = 200
#: Pavement with at most this many edges is measured without a tree (each distance
#: visits every edge: about 20 ns an edge, against some 40 us a query of the tree).
DIRECT_EDGES = 2000


# --------------------------------------------------------------------------- pavement


def edge_segments(rings: np.ndarray) -> np.ndarray:
    """The single segments (2-point LineStrings) of ``rings``, ring by ring, in order."""
    xy, ring = shapely.get_coordinates(rings, return_index=True)
    keep = ring[:-1] == ring[1:]
    return shapely.linestrings(np.stack([xy[:-1][keep], xy[1:][keep]], axis=1))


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
    the distance of a geometry is that of its nearest segment (``query_nearest``).
    Points are measured through a grid of cells that keep the segments that can be
    nearest to them (:mod:`dxfturn.geom.edgecells`): the least of GEOS's distances to
    the single segments, in numpy (the tree's number but for ties at a vertex). A
    point's sign is that of its cell when no edge crosses the cell, and otherwise
    comes from a prepared point-in-polygon test. Up to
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
        self.tree, self._bound_tree, self._edge_cells, self.n_edges = None, None, None, edges
        if edges <= DIRECT_EDGES:
            # a proof's window: one distance to all its rings beats building a tree
            self.edges = shapely.multilinestrings(rings)
        else:
            self.segments = edge_segments(rings)
            self.tree = STRtree(self.segments)
        shapely.prepare(geom)

    def _segment_tree(self) -> STRtree:
        """The tree of single edge segments (built on first use for a direct window)."""
        if self.tree is not None:
            return self.tree
        if self._bound_tree is None:
            self.segments = edge_segments(shapely.get_parts(self.edges))
            self._bound_tree = STRtree(self.segments)
        return self._bound_tree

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
        direct = self.tree is None and (len(xy) < BOUND_POINTS or self.n_edges < BOUND_EDGES)
        if direct or not np.isfinite(xy).all():
            d, side = self.edge_distance(shapely.points(xy)), np.zeros(len(xy), np.int8)
        else:
            d, side = self.cells().distance(xy)
        return self._signed(xy, d, side)

    def _signed(self, xy: np.ndarray, d: np.ndarray, side: np.ndarray) -> np.ndarray:
        """The distances ``d`` of the points ``xy`` signed: the side of a point in a cell
        no edge crosses is its cell's (``side``); the others are tested."""
        inside = side > 0
        test = np.flatnonzero(side == 0)
        if len(test):
            inside[test] = shapely.intersects_xy(self.geometry, xy[test, 0], xy[test, 1])
        return np.where(inside, d, -d)

    def signed_distance_or_bound(self, xy: np.ndarray, group: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`signed_distance` of the points (n, 2), but for the points that cannot
        be the nearest of their ``group`` (n,): there a lower bound of it, and ``lower``
        True.

        A point's cell bounds its distance (:meth:`EdgeCells.bounds`). Where the cell
        lies inside and its lower bound exceeds the least upper bound in the point's
        group, the point is farther than that group's nearest point: a gear check's
        track on a wide taxiway (some 70 % of a library's tyre-edge samples on Krakow),
        which :func:`dxfturn.checks.engine._refine` measures only if a decision needs
        it. The other points are measured as :meth:`signed_distance` measures them,
        bit for bit. Only a pavement with a tree is bounded (every call then measures
        through the cells, whatever its size: a point measured later in a small call
        gets the same number); elsewhere every point is measured.
        """
        xy = np.atleast_2d(np.asarray(xy, float))
        if self.tree is None or not len(xy) or not np.isfinite(xy).all():
            return self.signed_distance(xy), np.zeros(len(xy), bool)
        cells = self.cells()
        row, lo, hi = cells.bounds(xy)
        group = np.asarray(group, np.int64)
        least = np.full(int(group.max()) + 1, np.inf)
        np.minimum.at(least, group, hi)
        # strictly farther: the group's nearest point, whose lower bound is at most its
        # upper bound, is always measured
        lower = lo > least[group]
        out = lo.copy()
        keep = np.flatnonzero(~lower)
        if len(keep):
            d, side = cells.distance(xy[keep], row[keep])
            out[keep] = self._signed(xy[keep], d, side)
        return out, lower

    def cells(self) -> EdgeCells:
        """The grid of the nearest edges' candidates (:mod:`dxfturn.geom.edgecells`),
        made on first use: :meth:`edge_distance` of points, in numpy (see its ties)."""
        if self._edge_cells is None:
            tree = self._segment_tree()
            self._edge_cells = EdgeCells(tree, self.segments, self.edge_distance, self.geometry)
        return self._edge_cells

    def chord_distance(self, a: np.ndarray, b: np.ndarray, near: np.ndarray | None = None) -> np.ndarray:
        """Distance from each segment a[i]-b[i] to the nearest pavement edge.

        ``near``, when given, bounds each chord's distance from above (the distance of
        one of its ends): the chords are then measured through the cells where they can
        be (:meth:`dxfturn.geom.edgecells.EdgeCells.chord_distance`), the same numbers
        but for the ties of :mod:`dxfturn.geom.edgecells`.
        """
        if not len(a):
            return np.zeros(0)
        out = np.full(len(a), np.nan)
        if near is not None and (self.tree is not None or self._edge_cells is not None):
            out = self.cells().chord_distance(a, b, np.asarray(near, float))
        rest = np.flatnonzero(np.isnan(out))
        if len(rest):
            out[rest] = self.edge_distance(shapely.linestrings(np.stack([a[rest], b[rest]], axis=1)))
        return out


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




# --------------------------------------------------------------------------- closing gaps

#: Default of ``--close-gaps`` (metres): unpaved gaps narrower than this between
#: pavement pieces are closed. A gap that narrow is never an edge a designer means. It
#: is about half the width of one main-gear tyre of the jets dxfturn checks (A320
#: 46x17R20 and B737-800 H44.5x16.5-21: 0.42-0.43 m; B747-400 H49x19-22: 0.48 m; A380
#: 1400x530R23: 0.53 m), so a tyre over such a gap stands on pavement on both sides of it.
#: It is a sixth of the smallest gear-edge margin of the standards (M = 1.5 m, code A):
#: unpaved ground that a wheel must keep metres away from is never drawn a hand wide
#: inside the pavement. And it is wider than the cracks real drawings show where pieces
#: were drawn edge to edge without snapping (4-20 cm, digitised from imagery).
DEFAULT_CLOSE_GAPS = 0.25
#: Pieces of a closing thinner than this everywhere are round-off of the two offsets
#: along edges that did not move, not gaps (metres).
ROUND_OFF = 0.0005
#: The offsets of a closing join their edges with mitres up to this ratio: a straight
#: edge offset out and back lands on itself, and a corner on its corner.
MITRE_LIMIT = 10.0


@dataclass(frozen=True)
class ClosedGap:
    """One gap between pavement pieces closed by :func:`close_gaps` (local metres).

    Attributes
    ----------
    x, y : float
        A point inside the pavement added (on the gap).
    width : float
        The widest the gap is: the diameter of the largest circle inside the added piece.
    area : float
        The pavement added (m2).
    """

    x: float
    y: float
    width: float
    area: float


def close_gaps(area: shapely.Geometry, width: float) -> tuple[shapely.Geometry, list[ClosedGap]]:
    """Close every unpaved gap narrower than ``width`` inside or between pavement pieces.

    A morphological closing, offset out by ``width / 2`` and back with mitred joins: where
    unpaved ground is narrower than ``width`` (a crack between two pieces, a thin hole,
    a narrow notch, the tip of a sharp unpaved wedge) the two offsets fill it, and
    elsewhere an edge offset out and back lands on itself (to the round-off of the
    offsets, far below a micrometre), never inside the area as read, which the result
    covers. A gap ``width`` wide or wider stays open (its two edges meet in a line when
    offset: a piece of the closing as wide as ``width``, to :data:`ROUND_OFF`, is not
    added). Pieces of the closing thinner than :data:`ROUND_OFF` everywhere are
    round-off along edges that did not move: they are not listed.

    Parameters
    ----------
    area : shapely Polygon or MultiPolygon
        The pavement, local metres.
    width : float
        Gaps narrower than this are closed (metres); 0 closes none.

    Returns
    -------
    (shapely.Polygon or shapely.MultiPolygon, list of ClosedGap)
        The pavement with the gaps closed, and the gaps, largest first.
    """
    if width <= 0 or area.is_empty:
        return area, []
    half = width / 2.0
    closed = area.buffer(half, join_style="mitre", mitre_limit=MITRE_LIMIT).buffer(
        -half, join_style="mitre", mitre_limit=MITRE_LIMIT)
    gaps, wide = [], []
    for piece in shapely.get_parts(closed.difference(area)):
        if not isinstance(piece, shapely.Polygon) or piece.buffer(-ROUND_OFF).is_empty:
            continue        # round-off of the two offsets along an edge that did not move
        # the search's tolerance is a tenth of a millimetre, whatever the piece's size
        across = 2.0 * float(shapely.maximum_inscribed_circle(piece, tolerance=1e-4).length)
        if across >= width - ROUND_OFF:
            wide.append(piece)  # a gap W wide: its offset edges meet in a line, it is not narrower
            continue
        at = piece.representative_point()
        gaps.append(ClosedGap(float(at.x), float(at.y), across, float(piece.area)))
    if not gaps:
        return area, []
    gaps.sort(key=lambda g: -g.area)
    # the closing's own outline, not its pieces laid on the area: a piece laid on the
    # area meets it to round-off only, and leaves a crack a nanometre wide that the
    # distance to the edge would find; the union with the area keeps what the offsets
    # round (a corner sharper than the mitre limit) where it was drawn
    kept = closed.difference(shapely.union_all(wide)) if wide else closed
    merged = shapely.union_all([area, kept])
    parts = [p for p in shapely.get_parts(merged) if isinstance(p, shapely.Polygon) and not p.is_empty]
    return (parts[0] if len(parts) == 1 else shapely.MultiPolygon(parts)), gaps
