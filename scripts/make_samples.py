#!/usr/bin/env python
"""Generate the sample drawings in ``samples/``.

Five DXF files (R2013) on dxfturn's default input layers:

``santorini.dxf``
    The real taxi route alignment at Santorini (LGSR) from the NTUA study, in its
    original large grid coordinates, with invented pavement, runway, apron and
    obstacles.
``turn90_metric.dxf``
    Textbook case: 150 m straight, 90 degree left curve of radius 45.6 m, 150 m straight.
``turn90_feet.dxf``
    The same geometry in international feet, shifted to state-plane-sized coordinates.
``junction.dxf``
    Two routes from LINE/ARC/LINE (with a 3 mm gap) and a SPLINE, pavement as
    LWPOLYLINE and HATCH, a building as a block INSERT.
``network.dxf``
    A T junction drawn the CAD way: a side taxiway with a bend stopping 2 cm short of
    two lead-in curves that end on the interior of the main taxiway, drawn against the
    direction of travel.

The output is deterministic: no randomness, and ezdxf's fixed metadata mode replaces
the creation timestamps and GUIDs, so two runs give byte-identical files.

Run ``python scripts/make_samples.py`` from the project root (writes into ``samples/``)
or pass ``--out DIR``; ``--png DIR`` also writes preview renderings (not committed).
"""
from __future__ import annotations

import argparse
import csv
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import ezdxf
import ezdxf.sections.classes
import numpy as np
import shapely
from ezdxf import bbox
from shapely.geometry import LineString, Polygon
from shapely.geometry.polygon import orient

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared"
SANTORINI_CSV = SHARED / "data" / "santorini_route.csv"

FOOT = 0.3048  # international foot, exact by definition

# Layer name -> ACI colour. Light grey pavement and yellow centrelines mimic the
# usual airfield layout plan palette; obstacles red so they stand out.
LAYERS = {
    "TWY_CL": 2,
    "PAVEMENT": 8,
    "PAVEMENT_HOLES": 3,
    "OBSTACLES": 1,
}

# Angular step used to discretise circular pavement edges for the shapely union.
# Every discretisation vertex lies exactly on its circle, so the union's arcs can be
# recognised and written back as exact bulges (see ``rings_with_bulges``).
ARC_STEP = math.radians(0.25)

Ring = list[tuple[float, float, float]]  # (x, y, bulge) per vertex, implicitly closed


# --------------------------------------------------------------------------------------
# Route geometry
# --------------------------------------------------------------------------------------


@dataclass
class Curve:
    """A circular curve fitted at one interior vertex of an alignment.

    Attributes
    ----------
    vertex : int
        1-based number of the alignment vertex (intersection point).
    radius : float
        Curve radius actually used.
    deflection : float
        Signed change of direction in radians, positive for a left (CCW) turn.
    tangent : float
        Tangent length ``radius * tan(|deflection| / 2)``.
    pc, pt : numpy.ndarray
        Tangent points (start and end of the curve).
    centre : numpy.ndarray
        Centre of the circle.
    """

    vertex: int
    radius: float
    deflection: float
    tangent: float
    pc: np.ndarray
    pt: np.ndarray
    centre: np.ndarray

    @property
    def bulge(self) -> float:
        """LWPOLYLINE bulge of the curve, ``tan(deflection / 4)``."""
        return math.tan(self.deflection / 4.0)


@dataclass
class Alignment:
    """A polyline route with circular curves at its interior vertices.

    Attributes
    ----------
    vertices : numpy.ndarray
        (n, 2) intersection points.
    curves : list of Curve
        One per interior vertex, in order.
    notes : list of str
        Radius reductions made because curves did not fit on a leg.
    """

    vertices: np.ndarray
    curves: list[Curve]
    notes: list[str] = field(default_factory=list)

    def polyline(self) -> Ring:
        """Vertices ``(x, y, bulge)`` of the LWPOLYLINE that traces the route.

        Returns
        -------
        list of tuple
            Start point, then PC (with the curve's bulge) and PT of every curve,
            then the end point.
        """
        pts: Ring = [(*self.vertices[0], 0.0)]
        for c in self.curves:
            pts.append((*c.pc, c.bulge))
            pts.append((*c.pt, 0.0))
        pts.append((*self.vertices[-1], 0.0))
        return [(float(x), float(y), float(b)) for x, y, b in pts]


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.hypot(*v)


def _tangent_length(radius: float, deflection: float) -> float:
    return radius * math.tan(abs(deflection) / 2.0)


def fit_curves(vertices: np.ndarray, radii: list[float]) -> Alignment:
    """Fit a circular curve of the given radius at every interior vertex.

    Parameters
    ----------
    vertices : numpy.ndarray
        (n, 2) alignment intersection points.
    radii : list of float
        Wanted radius for each interior vertex (n - 2 values).

    Returns
    -------
    Alignment
        Curves with exact tangent points and centres. Where the tangents of two
        neighbouring curves would overlap on a leg, both radii are scaled down so
        that the curves meet at a common tangent point; each such change is
        recorded in ``notes`` (a leg shared with an end point is handled likewise).
    """
    v = np.asarray(vertices, dtype=float)
    dirs = [_unit(v[i + 1] - v[i]) for i in range(len(v) - 1)]
    legs = [float(np.hypot(*(v[i + 1] - v[i]))) for i in range(len(v) - 1)]
    defl = []
    for i in range(1, len(v) - 1):
        d1, d2 = dirs[i - 1], dirs[i]
        defl.append(math.atan2(d1[0] * d2[1] - d1[1] * d2[0], float(d1 @ d2)))
    radii = [float(r) for r in radii]
    notes: list[str] = []
    # Tangents only need to fit on each leg; a curve shares a leg with at most one
    # neighbour on each side, so a single pass over the legs settles every conflict.
    for leg in range(len(legs)):
        ends = [k for k in (leg - 1, leg) if 0 <= k < len(defl)]
        need = sum(_tangent_length(radii[k], defl[k]) for k in ends)
        if need > legs[leg]:
            scale = legs[leg] / need
            for k in ends:
                notes.append(
                    f"vertex {k + 2}: radius {radii[k]:.3f} reduced to "
                    f"{radii[k] * scale:.3f} (leg {leg + 1}-{leg + 2} is {legs[leg]:.3f} long)"
                )
                radii[k] *= scale
    curves = []
    for k, (delta, r) in enumerate(zip(defl, radii)):
        i = k + 1
        d1, d2 = dirs[i - 1], dirs[i]
        t = _tangent_length(r, delta)
        pc = v[i] - d1 * t
        pt = v[i] + d2 * t
        left = np.array([-d1[1], d1[0]])
        centre = pc + left * r * math.copysign(1.0, delta)
        curves.append(Curve(i + 1, r, delta, t, pc, pt, centre))
    return Alignment(v, curves, notes)


def leg_table(al: Alignment) -> list[tuple[int, int, float, float]]:
    """Per leg: from vertex, to vertex, length, straight left between the curves."""
    rows = []
    n = len(al.vertices)
    tan = {c.vertex: c.tangent for c in al.curves}
    for i in range(n - 1):
        length = float(np.hypot(*(al.vertices[i + 1] - al.vertices[i])))
        free = length - tan.get(i + 1, 0.0) - tan.get(i + 2, 0.0)
        rows.append((i + 1, i + 2, length, free))
    return rows


# --------------------------------------------------------------------------------------
# Pavement geometry
# --------------------------------------------------------------------------------------


def _arc_points(centre, radius, a0, a1) -> np.ndarray:
    """Points exactly on a circle from angle ``a0`` to ``a1`` (either direction)."""
    n = max(2, int(math.ceil(abs(a1 - a0) / ARC_STEP)) + 1)
    a = np.linspace(a0, a1, n)
    return np.column_stack([centre[0] + radius * np.cos(a), centre[1] + radius * np.sin(a)])


def sector_edges(curve: Curve, half_width: float) -> tuple[np.ndarray, np.ndarray]:
    """Left and right edge points of a curve ``half_width`` either side, in travel order.

    The points lie exactly on the circles ``R - w`` and ``R + w`` (inner and outer
    edge), the inner one on the side of the centre.
    """
    c = curve.centre
    a0 = math.atan2(*(curve.pc - c)[::-1])
    a1 = a0 + curve.deflection
    outer = _arc_points(c, curve.radius + half_width, a0, a1)
    inner = _arc_points(c, curve.radius - half_width, a0, a1)
    return (inner, outer) if curve.deflection > 0 else (outer, inner)


def corridor(al: Alignment, half_width: float, before: float = 0.0, after: float = 0.0):
    """Constant-width pavement along an alignment, without fillets.

    Straight strips end at the tangent points and each curve gets the annulus sector
    between ``R - w`` and ``R + w``, so both edges are concentric with the centreline
    curve: the outer corner is rounded, the inner edge is the plain constant-width
    edge with no widening for main gear track-in (that is the fillet's job).

    Parameters
    ----------
    al : Alignment
        The centreline.
    half_width : float
        Half the taxiway width.
    before, after : float
        Extensions of the first and last straight beyond the route ends, so that the
        aircraft body behind the start point is on pavement too.

    Returns
    -------
    polygon : shapely Polygon or MultiPolygon
        Union of the pieces.
    circles : list of tuple
        ``(centre, radius)`` of every edge circle, for :func:`rings_with_bulges`.
    """
    v = al.vertices
    d0 = _unit(v[1] - v[0])
    d1 = _unit(v[-1] - v[-2])
    edges = [sector_edges(c, half_width) for c in al.curves]
    pieces = [Polygon(np.vstack([r, l[::-1]])) for l, r in edges]
    circles = []
    for c in al.curves:
        circles.append((c.centre, c.radius + half_width))
        circles.append((c.centre, c.radius - half_width))
    # A strip takes its corners from the neighbouring sectors' end points, so that
    # strip and sector share identical vertices and the union merges them; corners
    # computed independently differ by 1e-12 and leave hairline gaps between pieces.
    n_c = len(al.curves)
    for k in range(n_c + 1):
        a = al.curves[k - 1].pt if k else v[0] - d0 * before
        b = al.curves[k].pc if k < n_c else v[-1] + d1 * after
        if np.hypot(*(b - a)) <= 1e-9:
            continue  # two curves meet at a common tangent point
        d = _unit(b - a)
        n = np.array([-d[1], d[0]]) * half_width
        a_l, a_r = (edges[k - 1][0][-1], edges[k - 1][1][-1]) if k else (a + n, a - n)
        b_l, b_r = (edges[k][0][0], edges[k][1][0]) if k < n_c else (b + n, b - n)
        pieces.append(Polygon([a_r, b_r, b_l, a_l]))
    return drop_slivers(shapely.union_all(pieces)), circles


def drop_slivers(geom, min_area: float = 1.0):
    """Fill holes smaller than ``min_area``.

    Legs of real data that run along the same taxiway are not exactly collinear
    (centimetres apart), and their strips' nearly coincident edges can enclose
    hairline holes that no surveyor would draw.
    """
    polys = []
    for p in getattr(geom, "geoms", [geom]):
        keep = [r for r in p.interiors if Polygon(r).area >= min_area]
        polys.append(Polygon(p.exterior, keep))
    return polys[0] if len(polys) == 1 else shapely.MultiPolygon(polys)


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _line_circle(p, q, c, r, near):
    """Intersection of line ``p``-``q`` with a circle nearest to ``near``."""
    d = q - p
    f = p - c
    a, b, cc = d @ d, 2 * (f @ d), f @ f - r * r
    disc = max(b * b - 4 * a * cc, 0.0)
    sols = [p + d * ((-b + s * math.sqrt(disc)) / (2 * a)) for s in (1, -1)]
    return min(sols, key=lambda s: np.hypot(*(s - near)))


def _circle_circle(c1, r1, c2, r2, near):
    """Intersection of two circles nearest to ``near``."""
    d = float(np.hypot(*(c2 - c1)))
    a = (r1 * r1 - r2 * r2 + d * d) / (2 * d)
    h = math.sqrt(max(r1 * r1 - a * a, 0.0))
    e = (c2 - c1) / d
    m = c1 + e * a
    n = np.array([-e[1], e[0]])
    return min((m + n * h, m - n * h), key=lambda s: np.hypot(*(s - near)))


def _ring_bulges(coords, circles, eps: float = 1e-6) -> Ring:
    """Turn one shapely ring back into LWPOLYLINE vertices with exact arcs.

    A segment belongs to circle k when it is no longer than one discretisation chord
    and both its ends lie on the chord polygon of that circle (on or just inside the
    circle, by at most the sagitta): union vertices made where another edge crosses a
    chord sit inside the circle, while a straight edge leaving an arc tangentially
    runs outside it, so tangent straights are never swallowed into an arc.
    """
    pts = np.asarray(coords, dtype=float)[:-1]
    n = len(pts)
    nxt = np.roll(pts, -1, axis=0)
    label = np.full(n, -1)
    if circles:
        cs = np.array([c for c, _ in circles])
        rs = np.array([r for _, r in circles])
        sag = rs * (1 - math.cos(ARC_STEP / 2)) + eps
        chord = 2 * rs * math.sin(ARC_STEP / 2) + eps
        da = np.hypot(*(pts[:, None, :] - cs[None]).transpose(2, 0, 1)) - rs
        db = np.hypot(*(nxt[:, None, :] - cs[None]).transpose(2, 0, 1)) - rs
        ln = np.hypot(*(nxt - pts).T)[:, None]
        ok = (da <= eps) & (da >= -sag) & (db <= eps) & (db >= -sag) & (ln <= chord)
        hit = ok.any(axis=1)
        label[hit] = ok[hit].argmax(axis=1)
    starts = [i for i in range(n) if label[i] == -1 or label[i] != label[i - 1]]
    if not starts:
        raise ValueError("ring is a full circle; not needed by the samples")
    # Group segments: a straight segment alone, an arc as the run of its chords.
    groups = []  # (start vertex, circle index or -1, signed span)
    s0 = starts[0]
    order = [(s0 + j) % n for j in range(n)]
    j = 0
    while j < n:
        i = order[j]
        k = label[i]
        if k == -1:
            groups.append([pts[i].copy(), -1, 0.0])
            j += 1
            continue
        c = circles[k][0]
        span = 0.0
        while j < n and label[order[j]] == k:
            a, b = pts[order[j]], nxt[order[j]]
            span += _wrap(math.atan2(*(b - c)[::-1]) - math.atan2(*(a - c)[::-1]))
            j += 1
        groups.append([pts[i].copy(), k, span])
    m = len(groups)
    # Snap the ends of arcs that the union cut off mid-chord exactly onto the circle,
    # moving them along the neighbouring straight so it stays straight.
    orig = [g[0].copy() for g in groups]
    for gi in range(m):
        p = orig[gi]
        k_out = groups[gi][1]
        k_in = groups[gi - 1][1]
        on = [
            k for k in (k_in, k_out)
            if k >= 0 and abs(np.hypot(*(p - circles[k][0])) - circles[k][1]) > 1e-9
        ]
        if not on:
            continue
        if k_in >= 0 and k_out >= 0 and k_in != k_out:
            q = _circle_circle(*circles[k_in], *circles[k_out], p)
        elif k_out >= 0:
            q = _line_circle(orig[gi - 1], p, *circles[k_out], p)
        else:
            q = _line_circle(p, orig[(gi + 1) % m], *circles[k_in], p)
        groups[gi][0] = q
    for gi in range(m):
        k = groups[gi][1]
        if k < 0:
            continue
        c = circles[k][0]
        a_old, b_old = orig[gi], orig[(gi + 1) % m]
        a_new, b_new = groups[gi][0], groups[(gi + 1) % m][0]
        ang = lambda p: math.atan2(*(p - c)[::-1])  # noqa: E731
        groups[gi][2] += _wrap(ang(b_new) - ang(b_old)) - _wrap(ang(a_new) - ang(a_old))
    # Drop straight-straight vertices that are collinear (left over from the union).
    changed = True
    while changed and len(groups) > 3:
        changed = False
        for gi in range(len(groups)):
            prev, cur, nx = groups[gi - 1], groups[gi], groups[(gi + 1) % len(groups)]
            if prev[1] != -1 or cur[1] != -1:
                continue
            u = cur[0] - prev[0]
            w = nx[0] - cur[0]
            lu, lw = np.hypot(*u), np.hypot(*w)
            if lu < 1e-9 or (abs(u[0] * w[1] - u[1] * w[0]) <= 1e-10 * lu * lw and u @ w > 0):
                del groups[gi]
                changed = True
                break
    return [(float(g[0][0]), float(g[0][1]), math.tan(g[2] / 4.0)) for g in groups]


def rings_with_bulges(geom, circles) -> tuple[list[Ring], list[Ring]]:
    """Exterior and interior rings of a (multi)polygon as bulge polylines.

    Parameters
    ----------
    geom : shapely Polygon or MultiPolygon
        Union made from pieces whose arcs were discretised with :data:`ARC_STEP`.
    circles : list of tuple
        ``(centre, radius)`` of every circle the arcs came from.

    Returns
    -------
    exteriors, holes : list of Ring
        Exteriors counter-clockwise, holes clockwise.
    """
    polys = list(getattr(geom, "geoms", [geom]))
    ext, holes = [], []
    for p in polys:
        p = orient(p, 1.0)
        ext.append(_ring_bulges(p.exterior.coords, circles))
        holes.extend(_ring_bulges(r.coords, circles) for r in p.interiors)
    return ext, holes


def rectangle(origin, axis, u0, u1, v0, v1) -> list[tuple[float, float]]:
    """Corners of a rectangle given in a (u along ``axis``, v to its left) frame."""
    t = _unit(np.asarray(axis, float))
    n = np.array([-t[1], t[0]])
    o = np.asarray(origin, float)
    corners = ((u0, v0), (u1, v0), (u1, v1), (u0, v1))
    return [tuple(map(float, o + t * u + n * v)) for u, v in corners]


# --------------------------------------------------------------------------------------
# DXF writing
# --------------------------------------------------------------------------------------


def new_doc(insunits: int) -> ezdxf.document.Drawing:
    """New R2013 drawing with dxfturn's layers and the given ``$INSUNITS``."""
    # Fixed creation/update dates, GUIDs and ezdxf marker (set at creation *and* at
    # save), so that regenerating the samples gives byte-identical files.
    ezdxf.options.write_fixed_meta_data_for_testing = True
    doc = ezdxf.new("R2013")
    doc.units = insunits
    # $MEASUREMENT picks metric or imperial linetype/hatch pattern files in CAD.
    doc.header["$MEASUREMENT"] = 0 if insunits == 2 else 1
    for name, colour in LAYERS.items():
        doc.layers.add(name, color=colour)
    return doc


def add_ring(msp, ring: Ring, layer: str, closed: bool = True, shift=(0.0, 0.0)):
    """Add an LWPOLYLINE from ``(x, y, bulge)`` vertices, translated by ``shift``."""
    sx, sy = shift
    pts = [(x + sx, y + sy, b) for x, y, b in ring]
    return msp.add_lwpolyline(pts, format="xyb", close=closed, dxfattribs={"layer": layer})


def finish(doc, path: Path) -> None:
    """Set real extents and the initial view, then save deterministically."""
    msp = doc.modelspace()
    ext = bbox.extents(msp, fast=False)
    lo, hi = (ext.extmin.x, ext.extmin.y, 0.0), (ext.extmax.x, ext.extmax.y, 0.0)
    # ezdxf copies the layout's extents into the header on save, so set both.
    msp.dxf.extmin, msp.dxf.extmax = lo, hi
    doc.header["$EXTMIN"], doc.header["$EXTMAX"] = lo, hi
    # Viewers that honour the active viewport open on the drawing, not on (0, 0).
    doc.set_modelspace_vport(height=max(ext.size.y, ext.size.x * 0.6) * 1.1, center=ext.center)
    audit = doc.audit()
    if audit.has_errors:
        raise RuntimeError(f"{path.name}: audit errors {audit.errors}")
    _fix_class_order(doc)
    doc.saveas(path)


def _fix_class_order(doc) -> None:
    """Give the CLASSES section a fixed order.

    ezdxf appends a CLASS for every entity type in use by iterating over a set, so the
    order follows Python's string hash seed and changes from run to run. Adding them
    now and sorting the extra ones by name makes the files byte-reproducible; the
    save adds nothing more because every class is already there.
    """
    doc.classes.add_required_classes(doc.dxfversion)
    table = doc.classes.classes
    classes = ezdxf.sections.classes
    required = set(classes.REQUIRED_CLASSES.get(doc.dxfversion, classes.REQ_R2004))
    keys = list(table)
    extra = sorted(k for k in keys if k[0] not in required)
    ordered = [k for k in keys if k[0] in required] + extra
    items = [(k, table[k]) for k in ordered]
    table.clear()
    table.update(items)


# --------------------------------------------------------------------------------------
# Samples
# --------------------------------------------------------------------------------------

SANTORINI_HALF_WIDTH = 7.5  # 15 m code C taxiway (wheelbase < 18 m, A320 / B737)
RUNWAY_HALF_WIDTH = 22.5  # 45 m


def read_santorini(path: Path = SANTORINI_CSV) -> tuple[np.ndarray, list[float]]:
    """Vertices and interior curve radii of the Santorini route CSV."""
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
    pts = np.array([[float(r["x"]), float(r["y"])] for r in rows])
    radii = [float(r["radius"]) for r in rows[1:-1]]
    return pts, radii


def santorini(out: Path) -> dict:
    """Write ``santorini.dxf``; return a summary for the README and the tests."""
    grid, radii = read_santorini()
    # Work relative to vertex 1 so the union and the arc recovery run on small
    # numbers; the grid offset is added back, unchanged, when writing.
    origin = grid[0].copy()
    al = fit_curves(grid - origin, radii)
    axis = al.vertices[1] - al.vertices[0]  # the 2.48 km straight, runway direction
    frame = lambda u0, u1, v0, v1: rectangle((0, 0), axis, u0, u1, v0, v1)  # noqa: E731
    at = lambda u, v: rectangle((0, 0), axis, u, u, v, v)[0]  # noqa: E731

    taxiways, circles = corridor(al, SANTORINI_HALF_WIDTH)
    runway = Polygon(frame(-60.0, 2040.0, -RUNWAY_HALF_WIDTH, RUNWAY_HALF_WIDTH))
    apron = Polygon(frame(1000.0, 1300.0, -330.0, -200.0))
    paved = drop_slivers(shapely.union_all([taxiways, runway, apron]))
    twy_ext, _ = rings_with_bulges(taxiways, circles)
    _, holes = rings_with_bulges(orient(paved, 1.0), circles)

    doc = new_doc(6)
    msp = doc.modelspace()
    sh = tuple(origin)
    add_ring(msp, al.polyline(), "TWY_CL", closed=False, shift=sh)
    for ring in twy_ext:
        add_ring(msp, ring, "PAVEMENT", shift=sh)
    # Runway and apron stay separate outlines overlapping the taxiway network, so a
    # reader has to union PAVEMENT; the holes are those of the union of all three.
    add_ring(msp, [(*p, 0.0) for p in runway.exterior.coords[:-1]], "PAVEMENT", shift=sh)
    add_ring(msp, [(*p, 0.0) for p in apron.exterior.coords[:-1]], "PAVEMENT", shift=sh)
    for ring in holes:
        add_ring(msp, ring, "PAVEMENT_HOLES", shift=sh)

    # Building 1 is 12 m off the west edge of the parallel line: an A320 wingtip
    # (17 m semi-span) passes it with about 2.5 m to spare, less than code C's 4.5 m.
    near = frame(450.0, 510.0, -185.0, -159.5)
    hangar = frame(1330.0, 1410.0, -230.0, -190.0)
    for b in (near, hangar):
        add_ring(msp, [(*p, 0.0) for p in b], "OBSTACLES", shift=sh)
    mast = at(1307.0, -337.0)
    msp.add_circle((mast[0] + sh[0], mast[1] + sh[1]), 0.5, dxfattribs={"layer": "OBSTACLES"})
    fence = [at(985.0, -345.0), at(1315.0, -345.0), at(1315.0, -240.0)]
    add_ring(msp, [(*p, 0.0) for p in fence], "OBSTACLES", closed=False, shift=sh)
    sign = at(1200.0, -162.0)
    msp.add_point((sign[0] + sh[0], sign[1] + sh[1]), dxfattribs={"layer": "OBSTACLES"})

    path = out / "santorini.dxf"
    finish(doc, path)
    return {
        "path": path,
        "alignment": al,
        "origin": origin,
        "legs": leg_table(al),
        "taxiway_rings": len(twy_ext),
        "holes": len(holes),
        "paved_area": paved.area,
    }


TURN_R = 45.6  # A330/A340-300 turn radius in the seed table, ICAO Doc 9157
TURN_HALF_WIDTH = 11.5  # 23 m code D/E taxiway
TURN_STRAIGHT = 150.0
PAVE_BEFORE = 60.0  # pavement behind the route start, for the body behind the cockpit
PAVE_AFTER = 30.0


def turn90_geometry(scale: float = 1.0, shift=(0.0, 0.0)) -> dict:
    """Route, pavement and building of the 90 degree textbook turn.

    Parameters
    ----------
    scale : float
        Drawing units per metre (1 for metres, ``1 / 0.3048`` for feet).
    shift : tuple of float
        Offset added to every coordinate, in drawing units.

    Returns
    -------
    dict
        ``route`` (bulge polyline), ``pavement`` (one ring), ``building`` (corners)
        and ``circles``, all in drawing units with the shift applied.
    """
    r = TURN_R * scale
    s = TURN_STRAIGHT * scale
    w = TURN_HALF_WIDTH * scale
    verts = np.array([[0.0, 0.0], [s + r, 0.0], [s + r, s + r]])
    al = fit_curves(verts, [r])
    poly, circles = corridor(al, w, PAVE_BEFORE * scale, PAVE_AFTER * scale)
    (pave,), _ = rings_with_bulges(poly, circles)
    # Building 20 m outside the outer edge, its corner on the bisector of the turn:
    # the nearest pavement point is the midpoint of the outer arc.
    c = al.curves[0].centre
    corner = c + np.array([1.0, -1.0]) / math.sqrt(2.0) * (r + w + 20.0 * scale)
    b = [corner + np.array(d) * scale for d in ((0, 0), (30, 0), (30, -20), (0, -20))]
    sx, sy = shift
    move = lambda ring: [(x + sx, y + sy, bb) for x, y, bb in ring]  # noqa: E731
    return {
        "alignment": al,
        "route": move(al.polyline()),
        "pavement": move(pave),
        "building": move([(float(p[0]), float(p[1]), 0.0) for p in b]),
    }


def turn90(out: Path, feet: bool) -> dict:
    """Write ``turn90_metric.dxf`` or ``turn90_feet.dxf``."""
    if feet:
        g = turn90_geometry(1.0 / FOOT, (2_000_000.0, 500_000.0))
        doc, name = new_doc(2), "turn90_feet.dxf"
    else:
        g = turn90_geometry()
        doc, name = new_doc(6), "turn90_metric.dxf"
    msp = doc.modelspace()
    add_ring(msp, g["route"], "TWY_CL", closed=False)
    add_ring(msp, g["pavement"], "PAVEMENT")
    add_ring(msp, g["building"], "OBSTACLES")
    path = out / name
    finish(doc, path)
    return {"path": path, **g}


JUNCTION_HALF_WIDTH = 11.5
EXIT_R = 50.0
GAP = 0.003  # 3 mm break between the exit arc and the exit straight
SPLINE_CONTROL = [(280, 0), (330, 0), (380, 0), (420, 30), (460, 60), (510, 60), (560, 60)]


def junction(out: Path) -> dict:
    """Write ``junction.dxf``: LINE/ARC/LINE route, SPLINE route, HATCH pavement, INSERT."""
    doc = new_doc(6)
    msp = doc.modelspace()
    w = JUNCTION_HALF_WIDTH
    c = (200.0, -EXIT_R)  # centre of the exit curve
    # Pavement first: DXF draws in entity order, so the solid HATCH stays under the
    # centrelines in viewers.
    pave = {"layer": "PAVEMENT"}
    msp.add_lwpolyline([(-60.0, -w), (340.0, -w), (340.0, w), (-60.0, w)], close=True,
                       dxfattribs=pave)
    # Exit curve and exit straight as a HATCH with an edge path; the inner arc runs
    # clockwise (ccw=False, angles given CCW as ezdxf and DXF require).
    x0, y_end = 200.0 + EXIT_R, -250.0 - PAVE_AFTER
    hatch = msp.add_hatch(color=253, dxfattribs=pave)
    ep = hatch.paths.add_edge_path()
    ep.add_line((x0 - w, y_end), (x0 + w, y_end))
    ep.add_line((x0 + w, y_end), (x0 + w, -EXIT_R))
    ep.add_arc(c, EXIT_R + w, 0.0, 90.0, ccw=True)
    ep.add_line((200.0, w), (200.0, -w))
    ep.add_arc(c, EXIT_R - w, 0.0, 90.0, ccw=False)
    ep.add_line((x0 - w, -EXIT_R), (x0 - w, y_end))
    # S-bend pavement: buffer of the flattened spline plus a straight run-out. The
    # offset of a spline is not a spline or an arc, so a fine polyline is honest here.
    curve = ezdxf.math.BSpline(SPLINE_CONTROL, order=4)
    pts = np.array([(p.x, p.y) for p in curve.flattening(0.005, 16)])
    pts = np.vstack([pts, pts[-1] + [PAVE_AFTER, 0.0]])
    sbend = LineString(pts).buffer(w, cap_style="flat", join_style="round", quad_segs=32)
    sbend = orient(sbend.simplify(0.005), 1.0)
    msp.add_lwpolyline([tuple(map(float, p)) for p in sbend.exterior.coords[:-1]],
                       close=True, dxfattribs=pave)

    cl = {"layer": "TWY_CL"}
    # Route 1: east along the main taxiway, right-angle right turn into the exit.
    # The ARC entity is CCW by definition, so it runs against the direction of travel;
    # a reader has to orient it from its neighbours.
    msp.add_line((0.0, 0.0), (200.0, 0.0), dxfattribs=cl)
    msp.add_arc(c, EXIT_R, 0.0, 90.0, dxfattribs=cl)
    msp.add_line((200.0 + EXIT_R, -EXIT_R - GAP), (200.0 + EXIT_R, -250.0), dxfattribs=cl)
    # Route 2: clamped cubic B-spline; collinear first and last three control points
    # make it leave and join straight, tangent to the main taxiway and the lane at y=60.
    msp.add_open_spline(SPLINE_CONTROL, degree=3, dxfattribs=cl)

    # Block geometry on layer 0 so it takes the INSERT's layer (OBSTACLES), the
    # usual CAD convention for reusable symbols.
    blk = doc.blocks.new("BLDG_SMALL", base_point=(0, 0))
    blk.add_lwpolyline([(0, 0), (24, 0), (24, 14), (0, 14)], close=True, dxfattribs={"layer": "0"})
    msp.add_blockref("BLDG_SMALL", (285.0, -120.0),
                     dxfattribs={"layer": "OBSTACLES", "rotation": 20.0})
    msp.add_circle((150.0, -30.0), 0.5, dxfattribs={"layer": "OBSTACLES"})

    path = out / "junction.dxf"
    finish(doc, path)
    return {"path": path, "sbend_vertices": len(sbend.exterior.coords) - 1}


NETWORK_R = 50.0            # lead-in curve radius
NETWORK_HALF_WIDTH = 11.5   # 23 m taxiways
NETWORK_GAP = 0.02          # the side taxiway stops 2 cm short of the lead-ins


def _chain(start, heading: float, pieces) -> tuple[list, np.ndarray, float]:
    """``(x, y, bulge)`` vertices of tangent ``("line", L)`` / ``("arc", R, sweep)``
    pieces from ``start`` at ``heading``, and the end point and heading."""
    p, h, out = np.asarray(start, float), heading, []
    for piece in pieces:
        if piece[0] == "line":
            out.append((float(p[0]), float(p[1]), 0.0))
            p = p + piece[1] * np.array([math.cos(h), math.sin(h)])
        else:
            r, sweep = piece[1], piece[2]
            out.append((float(p[0]), float(p[1]), math.tan(sweep / 4.0)))
            chord = 2.0 * r * math.sin(abs(sweep) / 2.0)
            p = p + chord * np.array([math.cos(h + sweep / 2.0), math.sin(h + sweep / 2.0)])
            h += sweep
    out.append((float(p[0]), float(p[1]), 0.0))
    return out, p, h


def network(out: Path) -> dict:
    """Write ``network.dxf``: a T junction drawn the CAD way.

    The main taxiway is one polyline along x, drawn from east to west. A side taxiway
    comes from the north with a 25 degree bend and stops 2 cm short of the point where
    two lead-in curves (R 50 m, each its own polyline) leave it, turning east and west,
    and end tangentially on the main taxiway's interior. 23 m pavement, no fillets,
    running on 60 m beyond the dead ends.
    """
    doc = new_doc(6)
    msp = doc.modelspace()
    r, w = NETWORK_R, NETWORK_HALF_WIDTH
    south = -math.pi / 2
    # the side taxiway, built backwards from its end (0, R + gap) heading south
    rev, _, _ = _chain((0.0, r + NETWORK_GAP), math.pi / 2, [("line", 120.0), ("arc", 80.0, math.radians(-25)),
                                                                ("line", 150.0)])
    side = [(x, y, 0.0) for x, y, _ in rev[::-1]]
    side[1] = (side[1][0], side[1][1], -rev[1][2])      # the bend, travelled the other way
    east, _, _ = _chain((0.0, r), south, [("arc", r, math.pi / 2)])
    west, _, _ = _chain((0.0, r), south, [("arc", r, -math.pi / 2)])
    main = [(400.0, 0.0, 0.0), (-400.0, 0.0, 0.0)]
    lines = [_flat(verts) for verts in (side, east, west, main)]
    # the pavement runs on 60 m beyond the dead ends: an aircraft starting or stopping
    # there has its main gear a datum length behind the cockpit
    for k in (0, 3):
        a, b = lines[k][0], lines[k][-1]
        ua = (lines[k][0] - lines[k][1]) / np.hypot(*(lines[k][0] - lines[k][1]))
        ub = (lines[k][-1] - lines[k][-2]) / np.hypot(*(lines[k][-1] - lines[k][-2]))
        lines[k] = np.vstack([a + 60.0 * ua, lines[k], b + 60.0 * ub] if k == 3 else [a + 60.0 * ua, lines[k]])
    pave = shapely.union_all([LineString(p).buffer(w, cap_style="flat", quad_segs=32) for p in lines])
    pave = orient(pave.simplify(0.002), 1.0)
    for ring in [pave.exterior, *pave.interiors]:
        msp.add_lwpolyline([tuple(map(float, q)) for q in ring.coords[:-1]], close=True,
                           dxfattribs={"layer": "PAVEMENT"})
    for verts in (side, east, west, main):
        msp.add_lwpolyline(verts, format="xyb", dxfattribs={"layer": "TWY_CL"})
    path = out / "network.dxf"
    finish(doc, path)
    return {"path": path}


def _flat(verts) -> np.ndarray:
    """A bulge polyline flattened to 1 mm."""
    from ezdxf.math import bulge_to_arc

    pts = []
    for (x0, y0, b), (x1, y1, _) in zip(verts[:-1], verts[1:]):
        if b == 0:
            pts.append((x0, y0))
            continue
        centre, a0, a1, radius = bulge_to_arc((x0, y0), (x1, y1), b)
        sweep = (a1 - a0) % (2 * math.pi)
        n = max(2, int(math.ceil(sweep / (2 * math.acos(1 - 0.001 / radius)))))
        ang = np.linspace(a0, a0 + sweep, n + 1)
        arc = np.stack([centre[0] + radius * np.cos(ang), centre[1] + radius * np.sin(ang)], axis=1)
        if b < 0:
            arc = arc[::-1]
        pts += [tuple(q) for q in arc[:-1]]
    pts.append(verts[-1][:2])
    return np.array(pts)


# --------------------------------------------------------------------------------------
# Previews and command line
# --------------------------------------------------------------------------------------


SAMPLES = {
    "santorini": santorini,
    "turn90_metric": lambda out: turn90(out, feet=False),
    "turn90_feet": lambda out: turn90(out, feet=True),
    "junction": junction,
    "network": network,
}


def render_png(dxf_path: Path, png_path: Path, window=None) -> None:
    """Render a drawing to PNG with ezdxf's drawing add-on (for eyeballing only).

    Parameters
    ----------
    window : tuple of float, optional
        ``(xmin, ymin, xmax, ymax)`` zoom window in drawing units.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from ezdxf.addons.drawing import Frontend, RenderContext
    from ezdxf.addons.drawing.matplotlib import MatplotlibBackend

    doc = ezdxf.readfile(dxf_path)
    fig = plt.figure(figsize=(8, 8))
    ax = fig.add_axes([0, 0, 1, 1])
    Frontend(RenderContext(doc), MatplotlibBackend(ax)).draw_layout(doc.modelspace())
    if window:
        ax.set_xlim(window[0], window[2])
        ax.set_ylim(window[1], window[3])
    ax.set_aspect("equal")
    fig.savefig(png_path, dpi=100, facecolor="black")
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    """Command line entry point; see the module docstring."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "samples", help="output folder")
    ap.add_argument("--png", type=Path, help="also write preview PNGs into this folder")
    ap.add_argument("--only", action="append", choices=sorted(SAMPLES), metavar="NAME",
                    help=f"write only this sample (repeatable): {', '.join(sorted(SAMPLES))}")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    names = args.only or list(SAMPLES)
    if "santorini" in names and not SANTORINI_CSV.is_file():
        print(f"error: {SANTORINI_CSV} is missing; it holds the real Santorini alignment. "
              "Check out ../shared beside the project or pass --only for the other samples.",
              file=sys.stderr)
        return 2

    results = {name: SAMPLES[name](args.out) for name in names}
    for name, r in results.items():
        print(f"{r['path'].name}: written")
        if name == "santorini":
            al = r["alignment"]
            print(f"   {len(al.curves)} curves, {r['taxiway_rings']} taxiway outline(s), "
                  f"{r['holes']} hole(s)")
            for note in al.notes or ["every curve fits its legs at the radius given"]:
                print("  ", note)
            for a, b, length, free in r["legs"]:
                print(f"   leg {a:2d}-{b:2d}: {length:9.3f} m, straight between curves "
                      f"{free:8.3f} m")
            for c in al.curves:
                print(f"   vertex {c.vertex:2d}: deflection {math.degrees(c.deflection):8.3f} "
                      f"deg, T {c.tangent:7.3f} m, bulge {c.bulge:+.9f}")

    if args.png:
        args.png.mkdir(parents=True, exist_ok=True)
        for r in results.values():
            render_png(r["path"], args.png / (r["path"].stem + ".png"))
        if "santorini" in results:
            # Zoom on the busy middle of the network to see the corners.
            s = results["santorini"]
            t = _unit(s["alignment"].vertices[1])
            mid = s["origin"] + t * 930.0 + np.array([t[1], -t[0]]) * 150.0
            render_png(s["path"], args.png / "santorini_zoom.png",
                       (mid[0] - 250, mid[1] - 250, mid[0] + 250, mid[1] + 250))
    return 0


if __name__ == "__main__":
    sys.exit(main())
