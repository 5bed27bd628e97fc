"""Polylines drawn with a width are read as the area they cover (obstacles and islands).

A wall drawn as a 20 wide LWPOLYLINE must give the violation and clearance of the same
wall drawn as its closed outline; read as its centre line it passed with 10 m to spare.
The drawings are the straight taxiway of ``conftest.taxiway``.
"""
import math

import pytest
import shapely

from dxfturn.io.read.dxfread import open_drawing, read_obstacles, read_pavement
from test_no_false_pass import gear_margin, min_clearance, obstacle_violations, run

from conftest import NEAR, POINT_WAYS, island, new_drawing, save, taxiway

OBSTACLE = {"layer": "OBSTACLES"}

#: the reviewer's wall: 40 m long, 20 m thick, its centre line 35 m left of the axis
WALL_LINE = [(-80.0, 35.0), (-40.0, 35.0)]
WALL_OUTLINE = [(-80.0, 25.0), (-40.0, 25.0), (-40.0, 45.0), (-80.0, 45.0)]


@pytest.fixture(scope="module")
def wall_outline(tmp_path_factory):
    doc, msp = taxiway()
    msp.add_lwpolyline(WALL_OUTLINE, close=True, dxfattribs=OBSTACLE)
    res = run(doc, tmp_path_factory.mktemp("outline"))
    assert obstacle_violations(res) and not res.incomplete
    return res


def same_as_outline(res, outline):
    assert not res.incomplete, res.incomplete
    assert obstacle_violations(res)
    assert min_clearance(res) == pytest.approx(min_clearance(outline), abs=0.01)
    assert res.accounting.used["obstacle"] == 1


def wide_lwpolyline(msp):
    return msp.add_lwpolyline(WALL_LINE, dxfattribs={**OBSTACLE, "const_width": 20.0})


def wide_vertex_widths(msp):
    return msp.add_lwpolyline([(x, y, 20.0, 20.0) for x, y in WALL_LINE], format="xyse", dxfattribs=OBSTACLE)


def wide_polyline2d(msp):
    return msp.add_polyline2d(WALL_LINE, dxfattribs={**OBSTACLE, "default_start_width": 20.0,
                                                     "default_end_width": 20.0})


def tapered(msp):
    # 0 wide at its start, 20 at its end: read 20 wide all along (the safe side)
    return msp.add_lwpolyline([(-80.0, 35.0, 0.0, 20.0), (-40.0, 35.0, 0.0, 0.0)], format="xyse",
                              dxfattribs=OBSTACLE)


def scaled_block(msp):
    block = msp.doc.blocks.new("WALL")
    block.add_lwpolyline([(-10.0, 0.0), (10.0, 0.0)], dxfattribs={"layer": "0", "const_width": 10.0})
    return msp.add_blockref("WALL", (-60.0, 35.0), dxfattribs={**OBSTACLE, "xscale": 2.0, "yscale": 2.0})


@pytest.mark.parametrize("draw", [wide_lwpolyline, wide_vertex_widths, wide_polyline2d, tapered, scaled_block],
                         ids=lambda f: f.__name__)
def test_wide_wall_gives_the_violation_of_its_outline(draw, wall_outline, tmp_path):
    doc, msp = taxiway()
    draw(msp)
    res = run(doc, tmp_path)
    same_as_outline(res, wall_outline)
    assert min_clearance(res) < 8.0          # not the centre line's 17.1 m


def test_closed_wide_polyline_covers_its_inside(wall_outline, tmp_path):
    """A closed ring drawn 4 wide around the wall's outline, 2 m inside it."""
    doc, msp = taxiway()
    ring = [(-78.0, 27.0), (-42.0, 27.0), (-42.0, 43.0), (-78.0, 43.0)]
    msp.add_lwpolyline(ring, close=True, dxfattribs={**OBSTACLE, "const_width": 4.0})
    res = run(doc, tmp_path)
    same_as_outline(res, wall_outline)
    (ob,) = read_obstacles(open_drawing(tmp_path / "t.dxf"), ["OBSTACLES"])
    assert ob.geometry.area == pytest.approx(40 * 20)


def read_one(doc, tmp_path):
    doc.saveas(tmp_path / "r.dxf")
    (ob,) = read_obstacles(open_drawing(tmp_path / "r.dxf"), ["OBSTACLES"])
    return ob


def test_wide_bulged_polyline_is_its_arc_band(tmp_path):
    doc, _ = new_drawing()
    # a half circle of radius 10 (bulge 1), 2 wide: the band between radii 9 and 11
    doc.modelspace().add_lwpolyline([(0.0, 0.0, 0.0, 0.0, 1.0), (20.0, 0.0, 0.0, 0.0, 0.0)], format="xyseb",
                                    dxfattribs={**OBSTACLE, "const_width": 2.0})
    ob = read_one(doc, tmp_path)
    assert ob.kind == "building"
    assert ob.geometry.area == pytest.approx(math.pi / 2 * (11**2 - 9**2), rel=2e-3)


def test_nonuniformly_scaled_wide_polyline_takes_the_larger_scale(tmp_path):
    doc, _ = new_drawing()
    block = doc.blocks.new("W")
    block.add_lwpolyline([(0.0, 0.0), (10.0, 0.0)], dxfattribs={"const_width": 1.0})
    doc.modelspace().add_blockref("W", (0.0, 0.0), dxfattribs={**OBSTACLE, "xscale": 1.0, "yscale": 3.0})
    ob = read_one(doc, tmp_path)
    assert ob.geometry.bounds == pytest.approx((0.0, -1.5, 10.0, 1.5))


def test_unevenly_scaled_wide_arc_is_refused_not_thinned(tmp_path):
    """ezdxf explodes it into lines and elliptic arcs without width: the run must say so."""
    doc, msp = taxiway()
    block = doc.blocks.new("CURVED_WALL")
    wall = block.add_lwpolyline([(0.0, 0.0, 0.0, 0.0, 0.5), (20.0, 0.0, 0.0, 0.0, 0.0)], format="xyseb",
                                dxfattribs={"const_width": 10.0})
    ins = msp.add_blockref("CURVED_WALL", (-60.0, 30.0), dxfattribs={**OBSTACLE, "xscale": 1.0, "yscale": 2.0})
    res = run(doc, tmp_path)
    (reason,) = res.incomplete
    assert f"{ins.dxf.handle}:{wall.dxf.handle}" in reason and "same X and Y scale" in reason


def test_wide_point_is_a_disc(tmp_path):
    doc, msp = taxiway()
    POINT_WAYS["one-vertex LWPOLYLINE"](msp)
    point = min_clearance(run(doc, tmp_path, "point.dxf"))
    doc, msp = taxiway()
    msp.add_lwpolyline([NEAR], dxfattribs={**OBSTACLE, "const_width": 2.0})
    res = run(doc, tmp_path, "disc.dxf")
    assert not res.incomplete and res.accounting.used["obstacle"] == 1
    assert min_clearance(res) == pytest.approx(point - 1.0, abs=0.01)


def test_island_drawn_as_a_wide_polyline_cuts_the_pavement(tmp_path):
    doc, msp = taxiway()
    island(msp, "LWPOLYLINE")
    ref = run(doc, tmp_path, "ref.dxf")
    doc, msp = taxiway()
    # the island's 20 x 6 rectangle as its centre line, 6 wide
    msp.add_lwpolyline([(-60, 6), (-40, 6)], dxfattribs={"layer": "PAVEMENT_HOLES", "const_width": 6.0})
    res = run(doc, tmp_path, no_obstacles=True)
    assert not res.incomplete, res.incomplete
    assert res.failed and gear_margin(res) == pytest.approx(gear_margin(ref), abs=0.01) and gear_margin(res) < 0


def test_pavement_outline_width_is_a_drawing_style(tmp_path):
    doc, msp = taxiway()
    ref = read_pavement(open_drawing(save(tmp_path, doc, "plain.dxf", insunits=None)), ["PAVEMENT"])[0]
    doc, msp = taxiway()
    (edge,) = msp.query("LWPOLYLINE[layer=='PAVEMENT']")
    edge.dxf.const_width = 3.0
    area = read_pavement(open_drawing(save(tmp_path, doc, "wide.dxf", insunits=None)), ["PAVEMENT"])[0]
    assert shapely.equals_exact(area.normalize(), ref.normalize(), tolerance=1e-9)


def test_absurd_width_is_refused(tmp_path):
    doc, msp = taxiway()
    wall = msp.add_lwpolyline(WALL_LINE, dxfattribs={**OBSTACLE, "const_width": 1e12})
    res = run(doc, tmp_path)
    assert any(wall.dxf.handle in r and "width" in r for r in res.incomplete), res.incomplete
