"""Reading routes, pavement and obstacles from small drawings made here with ezdxf."""
from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from dxfturn.io.read.dxfread import open_drawing, read_obstacles, read_pavement, read_routes
from dxfturn.errors import DrawingError, DxfturnError
from dxfturn.geom.guideline import Guideline
from dxfturn.geom.nearmiss import NEAR_MISS, end_neighbours, nearest_misses
from dxfturn.geom.segments import Curve, Line
from dxfturn.units import metres_per_unit, parse_units, unit_for_code

from conftest import new_drawing, save

B90 = math.tan(math.radians(90) / 4)  # bulge of a quarter circle


def l_shape(msp, dx=0.0, dy=0.0, layer="CL", **kw):
    """Line 100, quarter arc R 50 left, line 100: length 200 + 25 pi."""
    pts = [(0 + dx, 0 + dy, 0), (100 + dx, 0 + dy, B90), (150 + dx, 50 + dy, 0), (150 + dx, 150 + dy, 0)]
    return msp.add_lwpolyline(pts, format="xyb", dxfattribs={"layer": layer, **kw})


L_LENGTH = 200 + 25 * math.pi


def stations_points(route, n=57):
    g = route.guideline
    return g.point(np.linspace(0, g.length, n))


# --------------------------------------------------------------------------- units


def test_units_table_and_parsing():
    assert metres_per_unit(2) == 0.3048
    assert metres_per_unit(21) == pytest.approx(1200 / 3937, rel=1e-15)
    assert unit_for_code(6).name == "m" and unit_for_code(None).code == 0
    assert not unit_for_code(0).known
    assert metres_per_unit(18) == 149_597_870_700.0
    for text, name in [("m", "m"), ("Metres", "m"), ("meters", "m"), ("ft", "ft"), ("feet", "ft"),
                       ("usft", "usft"), ("US survey feet", "usft"), ("mm", "mm"), ("in", "in"),
                       ("inches", "in"), ("6", "m")]:
        assert parse_units(text).name == name
    with pytest.raises(DxfturnError, match="unknown unit"):
        parse_units("furlong")


# --------------------------------------------------------------------------- guidelines


def test_lwpolyline_bulge_is_exact_arc(tmp_path):
    doc, msp = new_drawing()
    l_shape(msp)
    d = open_drawing(save(tmp_path, doc))
    (route,) = read_routes(d, ["cl"])  # layer match ignores case
    segs = route.guideline.segments
    assert [s.kind for s in segs] == ["line", "arc", "line"]
    arc = segs[1]
    assert arc.radius == pytest.approx(50.0, rel=1e-12)
    assert np.allclose(arc.center, (100.0, 50.0), atol=1e-12)
    assert arc.sweep == pytest.approx(math.pi / 2, rel=1e-12)
    assert route.guideline.length == pytest.approx(L_LENGTH, rel=1e-9)
    assert route.id == "R1" and route.layer == "CL" and route.handles == [route.handle]


def test_polyline2d_with_bulges(tmp_path):
    doc, msp = new_drawing()
    msp.add_polyline2d([(0, 0, 0), (100, 0, B90), (150, 50, 0), (150, 150, 0)], format="xyb",
                       dxfattribs={"layer": "CL"})
    d = open_drawing(save(tmp_path, doc))
    (route,) = read_routes(d, ["CL"])
    assert route.guideline.segments[1].radius == pytest.approx(50.0, rel=1e-12)
    assert route.guideline.length == pytest.approx(L_LENGTH, rel=1e-9)


def test_closed_polyline_includes_closing_segment(tmp_path):
    doc, msp = new_drawing()
    # a 100 x 50 rectangle whose closing edge is a half circle bulge
    msp.add_lwpolyline([(0, 0, 0), (100, 0, 0), (100, 50, 0), (0, 50, 1.0)], format="xyb", close=True,
                       dxfattribs={"layer": "CL"})
    d = open_drawing(save(tmp_path, doc))
    (route,) = read_routes(d, ["CL"])
    assert route.guideline.length == pytest.approx(100 + 50 + 100 + 25 * math.pi, rel=1e-9)


def test_line_arc_chain_scrambled_with_gap(tmp_path):
    doc, msp = new_drawing()
    a = msp.add_arc((100, 50), 50, -90, 0, dxfattribs={"layer": "CL"})            # drawn first
    b = msp.add_line((150, 150), (150, 50.003), dxfattribs={"layer": "CL"})      # reversed, 3 mm gap
    c = msp.add_line((0, 0), (100, 0), dxfattribs={"layer": "CL"})
    d = open_drawing(save(tmp_path, doc))
    (route,) = read_routes(d, ["CL"])
    assert route.handles == [c.dxf.handle, a.dxf.handle, b.dxf.handle]
    assert route.handle == c.dxf.handle
    assert len(route.gaps) == 1 and route.gaps[0] == pytest.approx(0.003, abs=1e-9)
    assert any("gap" in w for w in route.warnings)
    g = route.guideline
    assert np.allclose(g.point([0.0])[0], (0, 0)) and np.allclose(g.point([g.length])[0], (150, 150))
    # the line took the arc's end exactly, so the length is the analytic one
    assert g.length == pytest.approx(L_LENGTH, rel=1e-9)
    assert [s.kind for s in g.segments] == ["line", "arc", "line"]
    assert g.segments[1].sweep > 0 and not g.kinks


def test_chain_through_arc_clockwise_reverses_it(tmp_path):
    doc, msp = new_drawing()
    msp.add_line((150, 150), (150, 50), dxfattribs={"layer": "CL"})   # drawn first: defines direction
    msp.add_arc((100, 50), 50, -90, 0, dxfattribs={"layer": "CL"})
    msp.add_line((0, 0), (100, 0), dxfattribs={"layer": "CL"})
    d = open_drawing(save(tmp_path, doc))
    (route,) = read_routes(d, ["CL"])
    arc = route.guideline.segments[1]
    assert arc.sweep == pytest.approx(-math.pi / 2) and route.gaps == []
    assert np.allclose(route.guideline.point([route.guideline.length])[0], (0, 0))


def test_gap_above_tolerance_starts_new_route_and_branch_splits(tmp_path):
    doc, msp = new_drawing()
    msp.add_line((0, 0), (10, 0), dxfattribs={"layer": "CL"})
    msp.add_line((10.05, 0), (20, 0), dxfattribs={"layer": "CL"})   # 5 cm: too far at 1 cm
    # a junction of three lines at (50, 0)
    for end in [(40, 0), (60, 0), (50, 10)]:
        msp.add_line((50, 0), end, dxfattribs={"layer": "CL"})
    d = open_drawing(save(tmp_path, doc))
    routes = read_routes(d, ["CL"])
    assert len(routes) == 5
    assert [r.id for r in routes] == ["R1", "R2", "R3", "R4", "R5"]
    assert any("branch" in w for r in routes for w in r.warnings)
    # a looser tolerance (drawing units) joins the first two
    assert len(read_routes(d, ["CL"], chain_tolerance=0.1)) == 4


def test_spline_length_and_curvature(tmp_path):
    doc, msp = new_drawing()
    r = 40.0
    fit = [(r * math.cos(a), r * math.sin(a)) for a in np.linspace(0, math.pi / 2, 9)]
    sp = msp.add_spline(fit_points=fit, dxfattribs={"layer": "CL"})
    # with the end tangents given, the interpolating spline follows the circle closely
    sp.dxf.start_tangent, sp.dxf.end_tangent = (0, 1, 0), (-1, 0, 0)
    free = msp.add_spline(fit_points=[(0, 100), (30, 120), (60, 95), (100, 130)], dxfattribs={"layer": "CL"})
    d = open_drawing(save(tmp_path, doc))
    routes = read_routes(d, ["CL"])
    assert len(routes) == 2
    for route, entity in zip(routes, (sp, free)):
        curve = route.guideline.segments[0]
        assert isinstance(curve, Curve)
        ref = np.array([(v.x, v.y) for v in entity.construction_tool().flattening(1e-5)])
        ref_len = np.hypot(*np.diff(ref, axis=0).T).sum()
        assert curve.length == pytest.approx(ref_len, abs=1e-3)
        steps = np.diff(curve.s)
        assert steps.max() <= min(0.25, curve.length / 200) + 1e-12
    kappa = routes[0].guideline.curvature(np.linspace(0, routes[0].guideline.length, 50))
    assert np.allclose(kappa, 1 / r, rtol=0.01)


def test_ellipse_circle_curvature(tmp_path):
    doc, msp = new_drawing()
    msp.add_ellipse((10, 20), major_axis=(0, 30), ratio=1.0, start_param=0.2, end_param=2.5,
                    dxfattribs={"layer": "CL"})
    d = open_drawing(save(tmp_path, doc))
    (route,) = read_routes(d, ["CL"])
    g = route.guideline
    # chords lengthened by the local arc/chord ratio (geometry.Curve): exact to O(c^5 k^4)
    assert g.length == pytest.approx(30 * 2.3, rel=1e-9)
    assert np.allclose(g.curvature(np.linspace(0, g.length, 101)), 1 / 30, atol=1e-6)
    assert np.allclose(np.hypot(*(g.point(np.linspace(0, g.length, 33)) - (10, 20)).T), 30, atol=1e-9)


def _transform(pts, scale, angle, insert, mirror=False):
    pts = np.asarray(pts, float) * scale
    if mirror:
        pts[:, 0] *= -1
    c, s = math.cos(angle), math.sin(angle)
    return pts @ np.array([[c, s], [-s, c]]) + insert


def test_block_insert_rotation_scale_and_mirror(tmp_path):
    doc, msp = new_drawing()
    blk = doc.blocks.new("GUIDE")
    blk.add_lwpolyline([(0, 0, 0), (100, 0, B90), (150, 50, 0), (150, 150, 0)], format="xyb")  # layer 0
    ang = math.radians(30)
    ins = msp.add_blockref("GUIDE", (1000, 500), dxfattribs={"layer": "TWY", "rotation": 30,
                                                             "xscale": 2, "yscale": 2})
    mir = msp.add_blockref("GUIDE", (-300, 200), dxfattribs={"layer": "TWY", "rotation": 30,
                                                             "xscale": -1.5, "yscale": 1.5})
    verts = [(0, 0), (100, 0), (150, 50), (150, 150)]
    p1 = _transform(verts, 2, ang, (1000, 500))
    p2 = _transform(verts, 1.5, ang, (-300, 200), mirror=True)
    msp.add_lwpolyline([(*p1[0], 0), (*p1[1], B90), (*p1[2], 0), (*p1[3], 0)], format="xyb", dxfattribs={"layer": "REF"})
    msp.add_lwpolyline([(*p2[0], 0), (*p2[1], -B90), (*p2[2], 0), (*p2[3], 0)], format="xyb", dxfattribs={"layer": "REF"})
    d = open_drawing(save(tmp_path, doc))
    got = read_routes(d, ["TWY"])
    ref = read_routes(d, ["REF"])
    assert len(got) == 2 and len(ref) == 2
    for g, r in zip(got, ref):
        assert g.layer == "TWY"  # layer 0 in the block takes the INSERT's layer
        assert g.guideline.length == pytest.approx(r.guideline.length, rel=1e-12)
        assert np.allclose(stations_points(g), stations_points(r), atol=1e-9)
    assert got[0].handle.startswith(ins.dxf.handle + ":")
    assert got[1].handle.startswith(mir.dxf.handle + ":")
    assert got[1].guideline.segments[1].sweep < 0  # the mirror turns the left turn into a right one
    # an INSERT handle selects what it places
    assert [r.handle for r in read_routes(d, ["TWY"], handles=[mir.dxf.handle])] == [got[1].handle]


def test_nested_insert_and_minsert(tmp_path):
    doc, msp = new_drawing()
    inner = doc.blocks.new("INNER")
    inner.add_line((0, 0), (10, 0))
    outer = doc.blocks.new("OUTER")
    outer.add_blockref("INNER", (5, 5))
    msp.add_blockref("OUTER", (100, 0), dxfattribs={"layer": "CL"})
    arr = msp.add_blockref("INNER", (0, 100), dxfattribs={"layer": "CL"})
    arr.grid(size=(2, 3), spacing=(20, 30))
    d = open_drawing(save(tmp_path, doc))
    routes = read_routes(d, ["CL"])
    assert len(routes) == 1 + 6
    assert np.allclose(routes[0].guideline.segments[0].p0, (105, 5))
    assert routes[0].handle.count(":") == 2
    assert all(h.layer == "CL" for h in routes)


def test_feet_drawing_converts_to_metres(tmp_path):
    doc, msp = new_drawing()
    l_shape(msp)
    d = open_drawing(save(tmp_path, doc, insunits=2))
    assert d.units == "ft" and d.metres_per_unit == 0.3048
    (route,) = read_routes(d, ["CL"])
    assert route.guideline.length == pytest.approx(L_LENGTH * 0.3048, rel=1e-12)
    assert np.allclose(d.to_drawing(d.to_local([[150.0, 150.0]])), [[150.0, 150.0]])


def test_utm_offset_gives_identical_local_geometry(tmp_path):
    def make(dx, dy, name):
        doc, msp = new_drawing()
        l_shape(msp, dx, dy)
        msp.add_arc((300 + dx, 20 + dy), 35.5, 10, 170, dxfattribs={"layer": "CL"})
        msp.add_line((300 + dx + 35.5 * math.cos(math.radians(10)), 20 + dy + 35.5 * math.sin(math.radians(10))),
                     (400 + dx, 0 + dy), dxfattribs={"layer": "CL"})
        return open_drawing(save(tmp_path, doc, name))

    near = make(0.0, 0.0, "near.dxf")
    far = make(5e6, 1e6, "far.dxf")
    assert far.origin == (5_000_000.0, 1_000_000.0) and near.origin == (0.0, 0.0)
    for a, b in zip(read_routes(near, ["CL"]), read_routes(far, ["CL"])):
        assert np.allclose(stations_points(a), stations_points(b), rtol=0, atol=1e-9)
        assert a.guideline.length == pytest.approx(b.guideline.length, abs=1e-9)
    # local coordinates come back to the drawing's to the last digit that matters
    back = far.to_drawing(far.to_local([[5_000_150.125, 1_000_150.5]]))
    assert np.allclose(back, [[5_000_150.125, 1_000_150.5]], rtol=0, atol=1e-9)


def test_ocs_mirrored_polyline(tmp_path):
    doc, msp = new_drawing()
    # in the OCS of extrusion -Z, x runs the other way: draw it mirrored, and the
    # plain drawing of what CAD shows beside it
    msp.add_lwpolyline([(0, 0, 0), (100, 0, B90), (150, 50, 0), (150, 150, 0)], format="xyb",
                       dxfattribs={"layer": "OCS", "extrusion": (0, 0, -1)})
    msp.add_lwpolyline([(0, 0, 0), (-100, 0, -B90), (-150, 50, 0), (-150, 150, 0)], format="xyb",
                       dxfattribs={"layer": "WCS"})
    d = open_drawing(save(tmp_path, doc))
    (a,) = read_routes(d, ["OCS"])
    (b,) = read_routes(d, ["WCS"])
    assert np.allclose(stations_points(a), stations_points(b), atol=1e-9)
    assert a.guideline.segments[1].sweep < 0
    # ezdxf's own OCS -> WCS of the vertices agrees
    e = next(iter(msp.query("LWPOLYLINE[layer=='OCS']")))
    wcs = [(v.x, v.y) for v in e.ocs().points_to_wcs(e.vertices_in_ocs())]
    assert np.allclose(wcs[2], a.guideline.segments[1].end, atol=1e-9)


def test_handles_selection_and_errors(tmp_path):
    doc, msp = new_drawing()
    p = l_shape(msp)
    l_shape(msp, 500, 0)
    msp.add_line((0, 0), (1, 0), dxfattribs={"layer": "OTHER"})
    d = open_drawing(save(tmp_path, doc))
    routes = read_routes(d, ["CL"], handles=[p.dxf.handle.lower()])
    assert [r.handle for r in routes] == [p.dxf.handle] and routes[0].id == "R1"
    with pytest.raises(DrawingError, match="handles are: .*" + p.dxf.handle):
        read_routes(d, ["CL"], handles=["FFFF"])
    with pytest.raises(DrawingError, match=r"NOPE.*CL \(2\).*--centerline-layer"):
        read_routes(d, ["NOPE"])


def test_zero_length_segments_dropped(tmp_path):
    doc, msp = new_drawing()
    msp.add_lwpolyline([(0, 0), (10, 0), (10, 0), (10, 10)], dxfattribs={"layer": "CL"})
    msp.add_line((50, 50), (50, 50), dxfattribs={"layer": "CL"})
    d = open_drawing(save(tmp_path, doc))
    (route,) = read_routes(d, ["CL"])
    assert len(route.guideline.segments) == 2 and route.guideline.length == pytest.approx(20)


# --------------------------------------------------------------------------- opening


def test_units_missing_assumed_metres_or_required(tmp_path):
    doc, msp = new_drawing()
    l_shape(msp)
    path = save(tmp_path, doc, insunits=0)
    d = open_drawing(path)
    assert d.units == "m" and any("--units" in w and "assumed metres" in w for w in d.warnings)
    with pytest.raises(DrawingError, match=r"\$INSUNITS is 0.*--units m or --units ft"):
        open_drawing(path, require_units=True)
    d = open_drawing(path, units="usft")
    assert d.units == "usft" and d.metres_per_unit == pytest.approx(1200 / 3937)
    (route,) = read_routes(d, ["CL"])
    assert route.guideline.length == pytest.approx(L_LENGTH * 1200 / 3937, rel=1e-12)


def test_origin_rounded_for_big_coordinates(tmp_path):
    doc, msp = new_drawing()
    l_shape(msp, 58_123.4, 42_456.7)
    d = open_drawing(save(tmp_path, doc))
    # extents centre (58198.4, 42531.7) rounded to whole thousands
    assert d.origin == (58_000.0, 43_000.0)
    (route,) = read_routes(d, ["CL"])
    assert np.allclose(route.guideline.point([0.0])[0], (123.4, -543.3), atol=1e-9)


@pytest.mark.parametrize("content, match", [
    (b"", "empty"),
    (b"hello, this is a text file\n", "not a DXF"),
    (b"AC1032\x00\x00\x00\x1f\x8b binary", "DWG"),
])
def test_not_dxf_files_give_clear_errors(tmp_path, content, match):
    path = tmp_path / "x.dxf"
    path.write_bytes(content)
    with pytest.raises(DrawingError, match=match) as err:
        open_drawing(path)
    assert "DXF" in str(err.value)


def test_missing_file(tmp_path):
    with pytest.raises(DrawingError, match="no such file"):
        open_drawing(tmp_path / "nope.dxf")


# --------------------------------------------------------------------------- pavement


def square(msp, x0, y0, size, layer="PAVE"):
    return msp.add_lwpolyline([(x0, y0), (x0 + size, y0), (x0 + size, y0 + size), (x0, y0 + size)],
                              close=True, dxfattribs={"layer": layer})


def test_pavement_nesting_even_odd_and_overlap(tmp_path):
    doc, msp = new_drawing()
    square(msp, 0, 0, 100)
    square(msp, 40, 40, 20)        # hole
    square(msp, 45, 45, 10)        # island in the hole: paved again
    square(msp, 80, 80, 40)        # overlaps the big one: unioned
    d = open_drawing(save(tmp_path, doc))
    area, warnings = read_pavement(d, ["pave"])
    assert area.area == pytest.approx(10000 - 400 + 100 + 1600 - 400)
    assert isinstance(area, (shapely.Polygon, shapely.MultiPolygon)) and area.is_valid
    assert warnings == []


def test_pavement_exclusion_layer(tmp_path):
    doc, msp = new_drawing()
    square(msp, 0, 0, 100)
    square(msp, 10, 10, 10, layer="HOLES")
    square(msp, 95, 0, 10, layer="HOLES")
    d = open_drawing(save(tmp_path, doc))
    area, _ = read_pavement(d, ["PAVE"], ["HOLES"])
    assert area.area == pytest.approx(10000 - 100 - 50)


def test_pavement_hatch_with_arc_edges_and_circle(tmp_path):
    doc, msp = new_drawing()
    hatch = msp.add_hatch(dxfattribs={"layer": "PAVE"})
    ep = hatch.paths.add_edge_path()
    ep.add_line((0, 0), (100, 0))
    ep.add_arc((100, 25), 25, -90, 90, ccw=True)          # half disc bulging out at x = 100
    ep.add_line((100, 50), (0, 50))
    ep.add_arc((0, 25), 25, 90, 270, ccw=True)            # and at x = 0
    msp.add_circle((300, 0), 20, dxfattribs={"layer": "PAVE"})
    d = open_drawing(save(tmp_path, doc))
    area, _ = read_pavement(d, ["PAVE"])
    parts = sorted(shapely.get_parts(area), key=lambda p: p.centroid.x)
    # the chord error of the flattening is at most 1 cm
    assert parts[0].area == pytest.approx(5000 + math.pi * 25**2, abs=0.01 * 2 * math.pi * 25)
    assert parts[1].area == pytest.approx(math.pi * 400, abs=0.01 * 2 * math.pi * 20)
    ring = np.asarray(parts[1].exterior.coords)
    assert np.allclose(np.hypot(ring[:, 0] - 300, ring[:, 1]), 20, atol=1e-9)


def test_pavement_hatch_clockwise_arc_edge(tmp_path):
    doc, msp = new_drawing()
    hatch = msp.add_hatch(dxfattribs={"layer": "PAVE"})
    ep = hatch.paths.add_edge_path()
    ep.add_line((0, 0), (0, 50))
    ep.add_line((0, 50), (100, 50))
    # ezdxf keeps arc edge angles counter-clockwise ordered, ccw=False marks the drawn sense
    ep.add_arc((100, 25), 25, -90, 90, ccw=False)        # clockwise from the top to the bottom
    ep.add_line((100, 0), (0, 0))
    d = open_drawing(save(tmp_path, doc))
    area, _ = read_pavement(d, ["PAVE"])
    assert area.area == pytest.approx(5000 + math.pi * 25**2 / 2, abs=1)


def test_pavement_open_outlines(tmp_path):
    doc, msp = new_drawing()
    near = msp.add_lwpolyline([(0, 0), (100, 0), (100, 100), (0, 100), (0, 0.5)], dxfattribs={"layer": "PAVE"})
    far = msp.add_lwpolyline([(200, 0), (300, 0), (300, 100), (200, 100), (200, 5)], dxfattribs={"layer": "PAVE"})
    # an outline of LINE entities closes by chaining
    for a, b in [((500, 0), (520, 0)), ((520, 20), (520, 0)), ((520, 20), (500, 20)), ((500, 20), (500, 0))]:
        msp.add_line(a, b, dxfattribs={"layer": "PAVE"})
    d = open_drawing(save(tmp_path, doc))
    area, warnings = read_pavement(d, ["PAVE"])
    assert area.area == pytest.approx(10000 + 400)
    assert any(near.dxf.handle in w and "closed" in w for w in warnings)
    (refused,) = d.accounting.refused
    assert refused["handle"] == far.dxf.handle and "apart" in refused["why"] and refused["role"] == "pavement"


def test_pavement_bow_tie_names_handle(tmp_path):
    doc, msp = new_drawing()
    square(msp, 0, 0, 100)
    bow = msp.add_lwpolyline([(200, 0), (300, 100), (300, 0), (200, 100)], close=True, dxfattribs={"layer": "PAVE"})
    d = open_drawing(save(tmp_path, doc))
    with pytest.raises(DrawingError, match=f"{bow.dxf.handle}.*crosses itself"):
        read_pavement(d, ["PAVE"])


def test_pavement_slightly_self_touching_is_repaired(tmp_path):
    doc, msp = new_drawing()
    # a spike back along an edge: make_valid gives one polygon of the same area
    msp.add_lwpolyline([(0, 0), (100, 0), (100, 100), (50, 100), (50, 120), (50, 100), (0, 100)],
                       close=True, dxfattribs={"layer": "PAVE"})
    d = open_drawing(save(tmp_path, doc))
    area, warnings = read_pavement(d, ["PAVE"])
    assert area.area == pytest.approx(10000) and any("repaired" in w for w in warnings)


def test_pavement_in_block_and_solid(tmp_path):
    doc, msp = new_drawing()
    blk = doc.blocks.new("APRON")
    square(blk, 0, 0, 10, layer="0")
    msp.add_blockref("APRON", (100, 100), dxfattribs={"layer": "PAVE", "xscale": 2, "yscale": 3})
    msp.add_solid([(0, 0), (10, 0), (0, 5), (10, 5)], dxfattribs={"layer": "PAVE"})
    d = open_drawing(save(tmp_path, doc))
    area, _ = read_pavement(d, ["PAVE"])
    assert area.area == pytest.approx(600 + 50)


def test_pavement_empty_is_an_error(tmp_path):
    doc, msp = new_drawing()
    square(msp, 0, 0, 10, layer="APRON")
    d = open_drawing(save(tmp_path, doc))
    with pytest.raises(DrawingError, match=r"PAVE.*APRON \(1\)"):
        read_pavement(d, ["PAVE"])


# --------------------------------------------------------------------------- obstacles


def test_obstacles(tmp_path):
    doc, msp = new_drawing()
    b = square(msp, 0, 0, 10, layer="OBST")
    msp.add_line((20, 0), (30, 0), dxfattribs={"layer": "OBST"})
    msp.add_arc((50, 0), 5, 0, 90, dxfattribs={"layer": "OBST"})
    msp.add_point((60, 60), dxfattribs={"layer": "OBST"})
    msp.add_circle((80, 0), 3, dxfattribs={"layer": "OBST"})
    hatch = msp.add_hatch(dxfattribs={"layer": "OBST"})
    hatch.paths.add_polyline_path([(100, 0), (120, 0), (120, 20), (100, 20)], is_closed=True)
    hatch.paths.add_polyline_path([(105, 5), (115, 5), (115, 15), (105, 15)], is_closed=True)
    blk = doc.blocks.new("HANGAR")
    square(blk, 0, 0, 5, layer="0")
    ins = msp.add_blockref("HANGAR", (200, 0), dxfattribs={"layer": "OBST", "rotation": 90})
    msp.add_text("label", dxfattribs={"layer": "OBST"})
    d = open_drawing(save(tmp_path, doc))
    obs = read_obstacles(d, ["obst"])
    kinds = [o.kind for o in obs]
    assert kinds == ["building", "line", "line", "point", "building", "building", "building"]
    assert obs[0].handle == b.dxf.handle and obs[0].geometry.area == pytest.approx(100)
    assert obs[2].geometry.length == pytest.approx(5 * math.pi / 2, rel=1e-3)  # 1 cm chords
    assert obs[3].geometry.equals(shapely.Point(60, 60))
    assert obs[5].geometry.area == pytest.approx(400 - 100)     # hatch island is a hole
    assert obs[6].handle.startswith(ins.dxf.handle + ":")
    assert obs[6].geometry.bounds == pytest.approx((195, 0, 200, 5))
    assert read_obstacles(d, ["NO_SUCH_LAYER"]) == []


def test_one_near_miss_search_read_with_each_users_rules():
    """The reader's nearest miss per end and the network's neighbours come from one search."""
    main = Guideline([Line((0.0, 0.0), (20.0, 0.0))], [])
    side = Guideline([Line((5.0, 0.5), (5.0, 10.0))], [])       # starts 0.5 m off the main line
    loop = Guideline([Line((30.0, 0.0), (40.0, 0.0)), Line((40.0, 0.0), (40.0, 10.0)),
                      Line((40.0, 10.0), (30.0, 0.3))], [])      # a loop left 0.3 m open
    lines, closed = [main, side, loop], [False, False, False]
    ends = end_neighbours(lines, closed, NEAR_MISS)
    assert [(e.line, e.station) for e in ends] == [(0, 0.0), (0, 20.0), (1, 0.0), (1, side.length),
                                                  (2, 0.0), (2, loop.length)]
    # the network's rules: never the line itself, every other line within reach
    assert [(nb.other, round(nb.station, 6), round(nb.gap, 6)) for nb in ends[2].neighbours] == [(0, 5.0, 0.5)]
    assert all(nb.other != e.line for e in ends for nb in e.neighbours)
    # the reader's rules: its own other end counts (the loop), the nearest per end
    found = nearest_misses(lines, closed)
    assert [(i, j, round(g, 6)) for i, _, j, g in found] == [(1, 0, 0.5), (2, 2, 0.3), (2, 2, 0.3)]
    assert nearest_misses(lines, [True, True, True]) == []

