"""The sample drawings: regenerated from ``scripts/make_samples.py`` and checked.

The script is run twice into temporary folders. The tests check that ezdxf reads and
audits the files cleanly, that layers, units, extents and entity counts are what
``samples/README.md`` promises, that the geometry is what it claims to be (the real
Santorini alignment with exact 35 m curves, pavement covering every route, the 3 mm
gap, feet = metres / 0.3048), that two runs are identical and that the committed
``samples/`` are up to date with the script.
"""
from __future__ import annotations

import math
import os
import subprocess
import sys
from collections import Counter
from pathlib import Path

import ezdxf
import numpy as np
import pytest
import shapely
from ezdxf import bbox, recover
from shapely.geometry import LineString, Point, Polygon

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "make_samples.py"
SAMPLES_DIR = ROOT / "samples"
SANTORINI_CSV = ROOT.parent / "shared" / "data" / "santorini_route.csv"
HAVE_SHARED = SANTORINI_CSV.is_file()
NAMES = ["turn90_metric", "turn90_feet", "junction", "network"] + (["santorini"] if HAVE_SHARED else [])
needs_shared = pytest.mark.skipif(not HAVE_SHARED, reason="../shared (Santorini CSV) absent")

FOOT = 0.3048

# (layer, dxftype) -> count, per sample; the README lists the same numbers.
EXPECTED = {
    "santorini": {
        ("TWY_CL", "LWPOLYLINE"): 1,
        ("PAVEMENT", "LWPOLYLINE"): 3,
        ("PAVEMENT_HOLES", "LWPOLYLINE"): 6,
        ("OBSTACLES", "LWPOLYLINE"): 3,
        ("OBSTACLES", "CIRCLE"): 1,
        ("OBSTACLES", "POINT"): 1,
    },
    "turn90_metric": {
        ("TWY_CL", "LWPOLYLINE"): 1,
        ("PAVEMENT", "LWPOLYLINE"): 1,
        ("OBSTACLES", "LWPOLYLINE"): 1,
    },
    "junction": {
        ("TWY_CL", "LINE"): 2,
        ("TWY_CL", "ARC"): 1,
        ("TWY_CL", "SPLINE"): 1,
        ("PAVEMENT", "LWPOLYLINE"): 2,
        ("PAVEMENT", "HATCH"): 1,
        ("OBSTACLES", "INSERT"): 1,
        ("OBSTACLES", "CIRCLE"): 1,
    },
}
EXPECTED["turn90_feet"] = EXPECTED["turn90_metric"]
EXPECTED["network"] = {("TWY_CL", "LWPOLYLINE"): 4, ("PAVEMENT", "LWPOLYLINE"): 3}
UNITS = {"santorini": 6, "turn90_metric": 6, "turn90_feet": 2, "junction": 6, "network": 6}


def _generate(out: Path, hash_seed: str) -> Path:
    args = [sys.executable, str(SCRIPT), "--out", str(out)]
    for name in NAMES:
        args += ["--only", name]
    # Different string hash seeds for the two runs: set iteration order must not leak
    # into the files.
    env = {**os.environ, "PYTHONHASHSEED": hash_seed}
    done = subprocess.run(args, capture_output=True, text=True, cwd=ROOT, env=env)
    assert done.returncode == 0, done.stderr
    return out


@pytest.fixture(scope="module")
def run_a(tmp_path_factory) -> Path:
    return _generate(tmp_path_factory.mktemp("samples_a"), "1")


@pytest.fixture(scope="module")
def run_b(tmp_path_factory) -> Path:
    return _generate(tmp_path_factory.mktemp("samples_b"), "5")


@pytest.fixture(scope="module")
def docs(run_a):
    return {name: ezdxf.readfile(run_a / f"{name}.dxf") for name in NAMES}


# ------------------------------------------------------------------ helpers


def bulge_points(vertices, closed: bool, step: float = math.radians(0.1)) -> np.ndarray:
    """Exact sampling of a bulge polyline (ezdxf's paths use Bezier arcs, 1e-4 R off).

    Parameters
    ----------
    vertices : sequence of (x, y, bulge)
    closed : bool
        Whether the last vertex connects back to the first.
    """
    v = [tuple(map(float, p)) for p in vertices]
    if closed:
        v = v + [v[0]]
    out = [v[0][:2]]
    for (x0, y0, b), (x1, y1, _) in zip(v[:-1], v[1:]):
        if abs(b) < 1e-15:
            out.append((x1, y1))
            continue
        p0, p1 = np.array([x0, y0]), np.array([x1, y1])
        c = p1 - p0
        n = np.array([-c[1], c[0]])
        centre = (p0 + p1) / 2 + n * (1 - b * b) / (4 * b)
        theta = 4 * math.atan(b)
        a0 = math.atan2(*(p0 - centre)[::-1])
        r = float(np.hypot(*(p0 - centre)))
        k = max(2, int(abs(theta) / step))
        for a in np.linspace(a0, a0 + theta, k + 1)[1:-1]:
            out.append(tuple(centre + r * np.array([math.cos(a), math.sin(a)])))
        out.append((x1, y1))
    return np.array(out)


def bulge_arcs(vertices, closed: bool):
    """Centre, radius and signed sweep of every bulge segment."""
    v = [tuple(map(float, p)) for p in vertices]
    if closed:
        v = v + [v[0]]
    arcs = []
    for (x0, y0, b), (x1, y1, _) in zip(v[:-1], v[1:]):
        if abs(b) < 1e-15:
            continue
        p0, p1 = np.array([x0, y0]), np.array([x1, y1])
        c = p1 - p0
        centre = (p0 + p1) / 2 + np.array([-c[1], c[0]]) * (1 - b * b) / (4 * b)
        arcs.append((centre, float(np.hypot(*(p0 - centre))), 4 * math.atan(b)))
    return arcs


def bulge_area(vertices) -> float:
    """Exact signed area of a closed bulge polyline: polygon plus circular segments."""
    v = [tuple(map(float, p)) for p in vertices]
    area = 0.0
    for (x0, y0, b), (x1, y1, _) in zip(v, v[1:] + v[:1]):
        area += (x0 * y1 - x1 * y0) / 2
        if b:
            theta = 4 * math.atan(b)
            r = math.hypot(x1 - x0, y1 - y0) / (2 * abs(math.sin(theta / 2)))
            area += r * r / 2 * (theta - math.sin(theta))
    return area


def cross(a, b) -> float:
    """z component of the cross product of two plane vectors."""
    return float(a[0] * b[1] - a[1] * b[0])


def lw(entity, origin=(0.0, 0.0)) -> np.ndarray:
    pts = bulge_points(entity.get_points("xyb"), entity.closed)
    return pts - np.asarray(origin)


def layer_polys(doc, layer: str, origin=(0.0, 0.0)) -> list[Polygon]:
    msp = doc.modelspace()
    return [Polygon(lw(e, origin)) for e in msp.query(f'LWPOLYLINE[layer=="{layer}"]')]


def _rounded(val):
    if isinstance(val, float):
        return round(val, 9)
    if isinstance(val, (tuple, list)) or hasattr(val, "__iter__") and not isinstance(val, str):
        return tuple(_rounded(v) for v in val)
    return val


def signature(doc) -> list:
    """Everything geometric about a drawing, rounded far below drawing precision."""
    sig = []
    for e in list(doc.modelspace()) + [e for b in doc.blocks for e in b]:
        attribs = {
            key: _rounded(val)
            for key, val in e.dxf.all_existing_dxf_attribs().items()
            if key not in ("handle", "owner")
        }
        extra = None
        if e.dxftype() == "LWPOLYLINE":
            extra = _rounded(e.get_points("xyseb"))
        elif e.dxftype() == "SPLINE":
            extra = _rounded(e.control_points)
        elif e.dxftype() == "HATCH":
            extra = [
                [(type(ed).__name__, sorted((k, _rounded(v)) for k, v in vars(ed).items()))
                 for ed in path.edges]
                for path in e.paths
            ]
        sig.append((e.dxftype(), sorted(attribs.items()), extra))
    return sig


# ------------------------------------------------------------------ all samples


@pytest.mark.parametrize("name", NAMES)
def test_reads_and_audits_clean(run_a, name):
    path = run_a / f"{name}.dxf"
    assert path.stat().st_size < 1_000_000
    doc = ezdxf.readfile(path)
    assert doc.dxfversion == "AC1027"
    assert not doc.audit().has_errors
    doc2, auditor = recover.readfile(path)
    assert not auditor.has_errors
    assert not doc2.audit().has_errors


@pytest.mark.parametrize("name", NAMES)
def test_layers_units_extents_counts(docs, name):
    doc = docs[name]
    for layer in ("TWY_CL", "PAVEMENT", "PAVEMENT_HOLES", "OBSTACLES"):
        assert layer in doc.layers
    assert doc.header["$INSUNITS"] == UNITS[name]
    msp = doc.modelspace()
    counts = Counter((e.dxf.layer, e.dxftype()) for e in msp)
    assert dict(counts) == EXPECTED[name]
    ext = bbox.extents(msp, fast=False)
    lo, hi = doc.header["$EXTMIN"], doc.header["$EXTMAX"]
    assert abs(lo[0]) < 1e19 and abs(hi[0]) < 1e19
    assert np.allclose(lo[:2], (ext.extmin.x, ext.extmin.y), atol=1e-6)
    assert np.allclose(hi[:2], (ext.extmax.x, ext.extmax.y), atol=1e-6)


@pytest.mark.parametrize("name", NAMES)
def test_deterministic(run_a, run_b, name):
    a, b = run_a / f"{name}.dxf", run_b / f"{name}.dxf"
    assert signature(ezdxf.readfile(a)) == signature(ezdxf.readfile(b))
    # ezdxf's fixed-metadata mode makes even the bytes repeat (no dates, no GUIDs).
    assert a.read_bytes() == b.read_bytes()


@pytest.mark.parametrize("name", NAMES)
def test_committed_samples_are_current(run_a, name):
    committed = SAMPLES_DIR / f"{name}.dxf"
    if not committed.is_file():
        pytest.fail(f"{committed} missing: run python scripts/make_samples.py")
    fresh = ezdxf.readfile(run_a / f"{name}.dxf")
    assert signature(ezdxf.readfile(committed)) == signature(fresh), (
        "samples/ is stale: run python scripts/make_samples.py"
    )


# ------------------------------------------------------------------ Santorini


def _santorini_csv():
    lines = SANTORINI_CSV.read_text().splitlines()
    rows = [r.split(",") for r in lines if r and not r.startswith(("#", "vertex"))]
    return np.array([[float(r[1]), float(r[2])] for r in rows]), [float(r[3]) for r in rows]


@needs_shared
def test_santorini_route_is_the_real_alignment(docs):
    grid, radii = _santorini_csv()
    (route,) = docs["santorini"].modelspace().query('LWPOLYLINE[layer=="TWY_CL"]')
    assert not route.closed
    pts = route.get_points("xyb")
    assert len(pts) == 2 + 2 * (len(grid) - 2)
    assert np.allclose(pts[0][:2], grid[0], atol=1e-9)
    assert np.allclose(pts[-1][:2], grid[-1], atol=1e-9)
    # Every interior vertex: PC on the incoming leg, PT on the outgoing one, equal
    # tangent lengths, radius 35 m from the bulge, tangent to both legs.
    for k in range(1, len(grid) - 1):
        pc, pt = np.array(pts[2 * k - 1][:2]), np.array(pts[2 * k][:2])
        b = pts[2 * k - 1][2]
        d1 = (grid[k] - grid[k - 1]) / np.linalg.norm(grid[k] - grid[k - 1])
        d2 = (grid[k + 1] - grid[k]) / np.linalg.norm(grid[k + 1] - grid[k])
        t1, t2 = np.linalg.norm(grid[k] - pc), np.linalg.norm(pt - grid[k])
        assert abs(cross(d1, grid[k] - pc)) < 1e-6 and abs(cross(d2, pt - grid[k])) < 1e-6
        assert abs(t1 - t2) < 1e-6
        delta = math.atan2(cross(d1, d2), d1 @ d2)
        assert b == pytest.approx(math.tan(delta / 4), abs=1e-12)
        (centre, r, sweep), = bulge_arcs([pts[2 * k - 1], pts[2 * k]], closed=False)
        assert r == pytest.approx(radii[k], abs=1e-6)
        assert abs((centre - pc) @ d1) < 1e-6 and abs((centre - pt) @ d2) < 1e-6


@needs_shared
def test_santorini_pavement(docs):
    doc = docs["santorini"]
    msp = doc.modelspace()
    grid, _ = _santorini_csv()
    o = grid[0]
    pave = layer_polys(doc, "PAVEMENT", o)
    holes = layer_polys(doc, "PAVEMENT_HOLES", o)
    assert all(p.is_valid for p in pave + holes)
    for p in msp.query('LWPOLYLINE[layer=="PAVEMENT" | layer=="PAVEMENT_HOLES"]'):
        assert p.closed
    # The taxiway network overlaps the runway and the apron (union logic exercised).
    net, runway, apron = sorted(pave, key=lambda p: -len(p.exterior.coords))
    assert net.intersection(runway).area > 1000 and net.intersection(apron).area > 100
    # Runway 45 m x 2100 m.
    rect = runway.minimum_rotated_rectangle
    sides = sorted(LineString(rect.exterior.coords[i:i + 2]).length for i in range(2))
    assert sides == pytest.approx([45.0, 2100.0], abs=1e-6)
    # Holes are unpaved islands inside the network's outline that neither the runway
    # nor the apron covers, so "union of PAVEMENT minus union of holes" and "each
    # outline minus the holes inside it" read the same.
    outline = shapely.union_all(pave)
    for h in holes:
        assert net.buffer(1e-6).contains(h)
        assert runway.intersection(h).area < 1e-3 and apron.intersection(h).area < 1e-3
    paved = outline.difference(shapely.union_all(holes))
    # The route is on pavement everywhere, at least the half width from any edge.
    (route,) = msp.query('LWPOLYLINE[layer=="TWY_CL"]')
    cl = LineString(lw(route, o))
    assert paved.buffer(1e-6).contains(cl)
    assert paved.boundary.distance(cl) == pytest.approx(7.5, abs=2e-3)
    # Outer corners are round: the edge circles are R +/- 7.5 = 42.5 / 27.5 m.
    radii = {round(r, 6) for e in msp.query('LWPOLYLINE[layer=="PAVEMENT"]')
             for _, r, _ in bulge_arcs(e.get_points("xyb"), True)}
    assert radii == {42.5, 27.5}


@needs_shared
def test_santorini_obstacles(docs):
    doc = docs["santorini"]
    grid, _ = _santorini_csv()
    o = grid[0]
    msp = doc.modelspace()
    paved = shapely.union_all(layer_polys(doc, "PAVEMENT", o))
    blds = [Polygon(lw(e, o)) for e in msp.query('LWPOLYLINE[layer=="OBSTACLES"]') if e.closed]
    assert len(blds) == 2
    gaps = sorted(paved.distance(b) for b in blds)
    assert 10.0 < gaps[0] < 15.0  # wingtip check material
    assert gaps[1] > 20.0
    (mast,) = msp.query("CIRCLE")
    assert mast.dxf.radius == pytest.approx(0.5)
    fences = [e for e in msp.query('LWPOLYLINE[layer=="OBSTACLES"]') if not e.closed]
    assert len(fences) == 1 and len(fences[0]) >= 2
    for e in [mast] + list(msp.query("POINT")):
        p = Point(np.array(e.dxf.center if e.dxftype() == "CIRCLE" else e.dxf.location)[:2] - o)
        assert not paved.contains(p)


# ------------------------------------------------------------------ turn 90


def _turn90(doc, origin=(0.0, 0.0)):
    msp = doc.modelspace()
    (route,) = msp.query('LWPOLYLINE[layer=="TWY_CL"]')
    (pave,) = msp.query('LWPOLYLINE[layer=="PAVEMENT"]')
    (bld,) = msp.query('LWPOLYLINE[layer=="OBSTACLES"]')
    return route, pave, bld


def test_turn90_metric_geometry(docs):
    route, pave, bld = _turn90(docs["turn90_metric"])
    pts = route.get_points("xyb")
    assert np.allclose([p[:2] for p in pts], [(0, 0), (150, 0), (195.6, 45.6), (195.6, 195.6)],
                       rtol=0, atol=1e-12)
    assert pts[1][2] == pytest.approx(math.tan(math.radians(22.5)), abs=1e-12)
    (c, r, sweep), = bulge_arcs(pts, closed=False)
    assert r == pytest.approx(45.6, abs=1e-9) and sweep == pytest.approx(math.pi / 2, abs=1e-12)
    assert np.allclose(c, (150, 45.6), atol=1e-9)
    arcs = bulge_arcs(pave.get_points("xyb"), True)
    assert sorted(round(a[1], 9) for a in arcs) == [34.1, 57.1]
    assert all(np.allclose(a[0], (150, 45.6), atol=1e-9) for a in arcs)
    poly = Polygon(lw(pave))
    straights = 23 * ((60 + 150) + (150 + 30))
    exact = straights + math.pi / 4 * (57.1**2 - 34.1**2)
    assert bulge_area(pave.get_points("xyb")) == pytest.approx(exact, rel=1e-12)
    assert poly.area == pytest.approx(exact, rel=1e-6)  # sampled, for the checks below
    cl = LineString(lw(route))
    assert poly.buffer(1e-6).contains(cl)
    assert poly.boundary.distance(cl) == pytest.approx(11.5, abs=1e-3)
    assert Polygon(lw(bld)).distance(poly) == pytest.approx(20.0, abs=1e-3)


def test_turn90_feet_is_metric_in_feet(docs):
    m_route, m_pave, m_bld = _turn90(docs["turn90_metric"])
    f_route, f_pave, f_bld = _turn90(docs["turn90_feet"])
    shift = np.array([2_000_000.0, 500_000.0, 0.0, 0.0, 0.0])
    scale = np.array([1 / FOOT, 1 / FOOT, 1, 1, 1])
    for m, f in ((m_route, f_route), (m_pave, f_pave), (m_bld, f_bld)):
        mp = np.array(m.get_points("xyseb"))
        fp = np.array(f.get_points("xyseb"))
        assert mp.shape == fp.shape
        assert np.allclose(mp * scale + shift, fp, rtol=0, atol=1e-6)
    (c, r, _), = bulge_arcs(f_route.get_points("xyb"), closed=False)
    assert r == pytest.approx(45.6 / FOOT, abs=1e-6)
    assert docs["turn90_feet"].header["$MEASUREMENT"] == 0


# ------------------------------------------------------------------ junction


def test_junction_routes(docs):
    msp = docs["junction"].modelspace()
    l1, l2 = msp.query('LINE[layer=="TWY_CL"]')
    (arc,) = msp.query('ARC[layer=="TWY_CL"]')
    a0, a1 = arc.start_point, arc.end_point
    # LINE end meets the ARC exactly; the ARC and the exit LINE are 3 mm apart.
    assert (l1.dxf.end - a1).magnitude < 1e-9
    assert (l2.dxf.start - a0).magnitude == pytest.approx(0.003, abs=1e-9)
    (spline,) = msp.query("SPLINE")
    ctrl = np.array(spline.control_points)[:, :2]
    assert len(ctrl) == 7 and spline.dxf.degree == 3
    # Leaves and joins straight: first and last three control points collinear.
    assert np.allclose(ctrl[:3, 1], ctrl[0, 1]) and np.allclose(ctrl[-3:, 1], ctrl[-1, 1])


def test_junction_pavement_and_insert(docs):
    doc = docs["junction"]
    msp = doc.modelspace()
    (hatch,) = msp.query("HATCH")
    (path,) = hatch.paths
    kinds = [type(e).__name__ for e in path.edges]
    assert kinds.count("ArcEdge") == 2 and kinds.count("LineEdge") == 4
    assert sorted(e.ccw for e in path.edges if type(e).__name__ == "ArcEdge") == [False, True]
    # HATCH through ezdxf's path (Bezier arcs, ~1 cm off on these radii) is enough here.
    hpoly = Polygon([(v.x, v.y) for v in next(ezdxf.path.from_hatch(hatch)).flattening(0.001)])
    pave = layer_polys(doc, "PAVEMENT") + [hpoly]
    assert all(p.is_valid for p in pave)
    assert pave[0].intersection(hpoly).area > 100  # overlapping pieces
    paved = shapely.union_all(pave)
    for e in msp.query('*[layer=="TWY_CL"]'):
        pts = [(v.x, v.y) for v in ezdxf.path.make_path(e).flattening(0.001)]
        line = LineString(pts)
        assert paved.contains(line)
        assert paved.boundary.distance(line) > 11.5 - 0.02
    (ins,) = msp.query("INSERT")
    assert ins.dxf.layer == "OBSTACLES"
    block = doc.blocks[ins.dxf.name]
    assert [(e.dxftype(), e.dxf.layer) for e in block] == [("LWPOLYLINE", "0")]
    (footprint,) = list(ins.virtual_entities())
    bld = Polygon([(v.x, v.y) for v in ezdxf.path.make_path(footprint).flattening(0.01)])
    assert bld.area == pytest.approx(24 * 14)
    assert 15.0 < paved.distance(bld) < 40.0


# ------------------------------------------------------------------ network


def test_network_sample_is_a_t_junction_drawn_the_cad_way(docs):
    """Four centerlines: the main taxiway (drawn east to west), the side taxiway stopping
    2 cm short of the two lead-in curves, which end tangentially on the main one's
    interior; the island between the lead-ins is a ring inside the pavement outline."""
    from dxfturn.motion import network
    from dxfturn.io.read.dxfread import open_drawing, read_routes

    drawing = open_drawing(SAMPLES_DIR / "network.dxf")
    routes = read_routes(drawing, ["TWY_CL"])
    net = network.build(routes)
    c = net.counts()
    assert len(routes) == 4 and c["junctions"] == 3 and c["dead_ends"] == 3 and c["kinks"] == 0
    assert [round(g, 3) for _, g, _ in net.snaps if g > 0.01] == [0.02]
    main = max(routes, key=lambda r: r.guideline.length)
    h = float(main.guideline.heading(np.array([0.0]))[0])
    assert abs(abs(h) - math.pi) < 1e-9          # drawn from east to west
