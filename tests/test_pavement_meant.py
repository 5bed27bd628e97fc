"""Pavement as the designer meant it (issue 17, deliverable 5).

Each artefact is drawn both ways, which must give the same verdict and numbers within
1 cm: a pad drawn on an apron on the same pavement layer against the apron alone, and an
apron split by a 10 cm crack against the apron in one piece. Also: the gaps closed and
the nesting decisions are listed in the report and the summary; a real gap wider than
``--close-gaps`` stays an edge; a closing moves no real edge by more than a millimetre;
``--close-gaps`` takes drawing units as the other lengths do.
"""
from __future__ import annotations

import json
import math

import ezdxf
import numpy as np
import pytest
import shapely

from conftest import SHARED, invoke, make_turn_dxf, new_drawing, save
from dxfturn.geom.pavement import DEFAULT_CLOSE_GAPS, close_gaps
from dxfturn.io.read.areas import read_pavement
from dxfturn.io.read.document import open_drawing
from dxfturn.io.read.routes import read_routes
from dxfturn.pipeline.options import Options
from dxfturn.pipeline.reading import _lines

#: The strip of make_turn_dxf: 23 m wide around the centerline, lead straights of 150 m.
HALF = 11.5


def _turn(tmp_path, name: str) -> tuple:
    """make_turn_dxf's 90-degree turn (B744 on R 45.6 m: gear violations on the curve),
    its document, modelspace and pavement outline (the one LWPOLYLINE on PAVEMENT)."""
    path = make_turn_dxf(tmp_path / name)
    doc = ezdxf.readfile(path)
    msp = doc.modelspace()
    (pave,) = msp.query("LWPOLYLINE[layer=='PAVEMENT']")
    return path, doc, msp, pave


def _run(path, *args: object) -> tuple[dict, str]:
    out = path.with_name(path.stem + "_out.dxf")
    res = invoke(path, "--aircraft", "B744", "--no-obstacles", "-o", out, *args, fillets=False)
    assert res.exit_code == 0, res.output
    return json.loads(out.with_suffix(".json").read_text()), res.output


def _same_numbers(a: dict, b: dict) -> None:
    """The same verdict, violations and worst gear margins within 1 cm."""
    assert a["verdict"] == b["verdict"]
    for ra, rb in zip(a["routes"], b["routes"], strict=True):
        assert ra["verdict"] == rb["verdict"]
        ma, mb = ra["min_gear_edge_margin"], rb["min_gear_edge_margin"]
        assert ma["value"] == pytest.approx(mb["value"], abs=0.01)
        assert ma["station"] == pytest.approx(mb["station"], abs=0.05)
        va = [(v["kind"], v["part"], v["side"]) for v in ra["violations"]]
        assert va == [(v["kind"], v["part"], v["side"]) for v in rb["violations"]]
        for x, y in zip(ra["violations"], rb["violations"]):
            assert x["worst"] == pytest.approx(y["worst"], abs=0.01)
            assert x["station_start"] == pytest.approx(y["station_start"], abs=0.05)
            assert x["station_end"] == pytest.approx(y["station_end"], abs=0.05)


def _box(msp, x0: float, y0: float, x1: float, y1: float, layer: str = "PAVEMENT"):
    return msp.add_lwpolyline([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], close=True, dxfattribs={"layer": layer})


def _split(msp, pave, x: float, gap: float) -> None:
    """Replace the outline ``pave`` by its two pieces either side of a crack ``gap`` wide
    across the lead-in straight at ``x``."""
    ring = shapely.Polygon([p[:2] for p in pave.get_points("xy")])
    msp.delete_entity(pave)
    cut = shapely.box(x - gap / 2, -HALF - 1, x + gap / 2, HALF + 1)
    for piece in shapely.get_parts(ring.difference(cut)):
        msp.add_lwpolyline(list(piece.exterior.coords)[:-1], close=True, dxfattribs={"layer": "PAVEMENT"})


# -- a pad drawn on an apron ------------------------------------------------------------

def test_a_pad_on_the_apron_is_paved_like_the_apron_alone(tmp_path):
    """A pad on the apron's own layer, under the centerline, is pavement: the run gives
    the verdict and numbers of the apron alone, and says which rule decided the pad."""
    alone, *_ = _turn(tmp_path, "alone.dxf")
    padded, doc, msp, _ = _turn(tmp_path, "pad.dxf")
    _box(msp, -120, -8, -80, 8)                      # 40 m of centerline over it
    doc.saveas(padded)
    ref, _ = _run(alone)
    rep, out = _run(padded)
    assert ref["verdict"] == "fail"                  # the curve is too tight for a B744
    _same_numbers(rep, ref)
    (pad,) = rep["entities"]["pavement"]["nesting"]
    assert pad["paved"] and pad["rule"] == "centerline" and pad["centerline_over"] == pytest.approx(40, abs=0.1)
    assert pad["area"] == pytest.approx(640) and (pad["x"], pad["y"]) == pytest.approx((-100, 0), abs=20)
    assert "paved: a centerline runs over it" in out and not any("over unpaved" in w for w in rep["warnings"])


def test_a_pad_drawn_as_a_hatch_on_the_apron_is_paved_too(tmp_path):
    alone, *_ = _turn(tmp_path, "alone.dxf")
    padded, doc, msp, _ = _turn(tmp_path, "pad.dxf")
    hatch = msp.add_hatch(dxfattribs={"layer": "PAVEMENT"})
    hatch.paths.add_polyline_path([(-120, -8), (-80, -8), (-80, 8), (-120, 8)], is_closed=True)
    doc.saveas(padded)
    rep, _ = _run(padded)
    _same_numbers(rep, _run(alone)[0])
    assert [n["rule"] for n in rep["entities"]["pavement"]["nesting"]] == ["centerline"]


# -- a 10 cm crack --------------------------------------------------------------------

@pytest.mark.parametrize("where", [-60.0, -3.0])
def test_an_apron_split_by_a_10_cm_crack_is_read_in_one_piece(tmp_path, where):
    """A 10 cm crack across the lead-in (mid-straight, and just before the curve where the
    gear is closest to the edge) is closed and listed: the run is that of the apron in
    one piece."""
    whole, *_ = _turn(tmp_path, "whole.dxf")
    cracked, doc, msp, pave = _turn(tmp_path, "crack.dxf")
    _split(msp, pave, where, 0.10)
    doc.saveas(cracked)
    ref, _ = _run(whole)
    rep, out = _run(cracked)
    _same_numbers(rep, ref)
    (gap,) = rep["entities"]["pavement"]["closed_gaps"]
    assert gap["width"] == pytest.approx(0.10, abs=1e-3) and gap["area"] == pytest.approx(0.10 * 2 * HALF, rel=1e-3)
    assert gap["x"] == pytest.approx(where, abs=0.06) and abs(gap["y"]) < HALF
    assert rep["entities"]["pavement"]["close_gaps"] == DEFAULT_CLOSE_GAPS
    assert "pavement gaps closed narrower than 0.25 m (--close-gaps): 1, 2.30 m2 added" in out
    assert f"gap at ({gap['x']:.2f}, {gap['y']:.2f}): up to 0.100 m wide, 2.300 m2 added" in out


def test_the_closing_moves_no_real_edge(tmp_path):
    """Closing a crack between two pieces gives the piece drawn whole to round-off: its
    edges (straight, arcs, convex, concave and sharp corners) stay within a millimetre,
    the crack's mouths included, and every drawn vertex away from the crack stays to a
    micrometre, none inside the pavement as read."""
    doc, msp = new_drawing()
    # an apron with a concave notch, a sharp 20-degree corner and an arc-flattened side
    tip = (160 + 60 / math.tan(math.radians(20)), 0)
    arc = [(50 * math.cos(t), 30 + 50 * math.sin(t)) for t in np.linspace(math.pi / 2, math.pi, 30)]
    ring = [(0, 0), (70, 0), (70, 10), (90, 10), (90, 0), (160, 0), tip, (160, 60), (0, 80)] + arc[::-1][:-1]
    whole = shapely.Polygon(ring).buffer(0)
    for piece in shapely.get_parts(whole.difference(shapely.box(119.94, -5, 120.06, 100))):
        msp.add_lwpolyline(list(piece.exterior.coords)[:-1], close=True, dxfattribs={"layer": "PAVEMENT"})
    area, _ = read_pavement(open_drawing(save(tmp_path, doc)), ["PAVEMENT"])
    assert isinstance(area, shapely.Polygon) and not area.interiors
    assert area.symmetric_difference(whole).area < 1e-6
    assert shapely.hausdorff_distance(area.exterior, whole.exterior) < 1e-3
    kept = shapely.MultiPoint([p for p in ring if abs(p[0] - 120) > 1])
    assert shapely.distance(kept, area.exterior) == pytest.approx(0, abs=1e-6)
    assert area.covers(shapely.Polygon(ring).buffer(-1e-6).difference(shapely.box(119.9, -5, 120.1, 100)))


def test_a_real_gap_wider_than_w_stays_an_edge(tmp_path):
    """A 30 cm unpaved strip across the lead-in is wider than the 25 cm default: it stays
    an edge (the gear crosses it: gear violations there) and nothing is listed; with
    --close-gaps 0.4 it is closed and the run is that of the apron in one piece."""
    whole, *_ = _turn(tmp_path, "whole.dxf")
    strip, doc, msp, pave = _turn(tmp_path, "strip.dxf")
    _split(msp, pave, -60.0, 0.30)
    doc.saveas(strip)
    rep, out = _run(strip)
    assert rep["entities"]["pavement"]["closed_gaps"] == [] and "gaps closed" not in out
    stations = [(v["station_start"], v["station_end"]) for r in rep["routes"] for v in r["violations"]
                if v["kind"] == "pavement" and v["worst"] < 0]
    assert any(a <= 90.0 + 15.3 + 1 and b >= 90.0 - 1 for a, b in stations)     # the cockpit at x = -60
    assert rep["routes"][0]["min_gear_edge_margin"]["value"] < 0
    wide, _ = _run(strip, "--close-gaps", "0.4")
    _same_numbers(wide, _run(whole)[0])
    assert [round(g["width"], 3) for g in wide["entities"]["pavement"]["closed_gaps"]] == [0.3]


def test_close_gaps_is_in_drawing_units_and_zero_closes_none(tmp_path):
    """In a drawing in feet, --close-gaps is in feet like --snap; the default is 0.25 m."""
    doc, msp = new_drawing(units=2)
    ft = 1 / 0.3048
    _box(msp, 0, 0, 100 * ft, 30 * ft)
    _box(msp, 100.1 * ft, 0, 200 * ft, 30 * ft)        # a 10 cm crack
    path = save(tmp_path, doc, insunits=2)

    def gaps(*args: tuple) -> list:
        d = open_drawing(path)
        opt = Options(**dict(args))
        read_pavement(d, ["PAVEMENT"], gaps=opt.in_metres(d.metres_per_unit).close_gaps)
        return d.accounting.entry()["pavement"]["closed_gaps"]

    (g,) = gaps()
    assert g["width"] == pytest.approx(0.1 * ft, abs=1e-3) and g["area"] == pytest.approx(3 * ft * ft, rel=1e-3)
    assert gaps(("close_gaps", 0.2)) == []              # 0.2 ft = 6 cm
    assert len(gaps(("close_gaps", 0.5))) == 1          # 15 cm
    assert gaps(("close_gaps", 0.0)) == []
    res = invoke(path, "--aircraft", "A320", "--close-gaps", "-1", fillets=False)
    assert res.exit_code == 2 and "--close-gaps" in res.output


def test_close_gaps_leaves_a_gap_of_w_open_and_closes_a_thin_hole():
    a = shapely.box(0, 0, 10, 10)
    for gap, closed in ((0.25, False), (0.26, False), (0.24, True)):
        area = shapely.union_all([a, shapely.box(10 + gap, 0, 20, 10)])
        got, listed = close_gaps(area, 0.25)
        assert (len(listed) == 1) is closed and (got.geom_type == "Polygon") is closed
    holed = shapely.box(0, 0, 20, 20).difference(shapely.box(5, 5, 15, 5.1))
    got, (g,) = close_gaps(holed, 0.25)
    assert got.equals(shapely.box(0, 0, 20, 20)) and g.width == pytest.approx(0.1) and g.area == pytest.approx(1.0)


# -- which rule decided each nested outline ---------------------------------------------

def test_each_nested_outline_says_which_rule_decided_it(tmp_path):
    """Pad under a centerline: paved. Grass island beside it: hole by the nesting rule.
    A hatch's own island under the centerline, and a nested outline on the exclusion
    layer too: holes, each with its rule, in the report and the summary."""
    doc, msp = new_drawing(layers=("TWY_CL", "PAVEMENT", "PAVEMENT_HOLES"))
    msp.add_lwpolyline([(0, 0), (400, 0)], dxfattribs={"layer": "TWY_CL"})
    _box(msp, -50, -40, 200, 40)                      # apron
    _box(msp, 20, -10, 60, 10)                        # pad under the centerline
    _box(msp, 80, 20, 100, 35)                        # grass island, no centerline over it
    _box(msp, 120, -5, 140, 5)                        # nested, and on the exclusion layer
    _box(msp, 120, -5, 140, 5, layer="PAVEMENT_HOLES")
    hatch = msp.add_hatch(dxfattribs={"layer": "PAVEMENT"})  # a taxiway hatched around its island
    hatch.paths.add_polyline_path([(200, -12), (450, -12), (450, 12), (200, 12)], is_closed=True)
    hatch.paths.add_polyline_path([(300, -3), (320, -3), (320, 3), (300, 3)], is_closed=True)
    path = save(tmp_path, doc)
    out = tmp_path / "o.dxf"
    res = invoke(path, "--aircraft", "A320", "--no-obstacles", "-o", out, fillets=False)
    assert res.exit_code == 0, res.output
    rep = json.loads(out.with_suffix(".json").read_text())
    rules = {(round(n["area"]), n["rule"], n["paved"]) for n in rep["entities"]["pavement"]["nesting"]}
    assert rules == {(800, "centerline", True), (300, "nesting", False), (200, "exclusion", False),
                     (120, "hatch-island", False)}
    assert "pavement outlines nested in another: 4 (1 paved, 3 holes)" in res.output
    for why in ("paved: a centerline runs over it", "hole: nesting rule, no centerline runs over it",
                "hole: it is on an exclusion layer too", "hole: an island of its hatch"):
        assert why in res.output
    # the two holes under the centerline are still named as unpaved ground under it
    assert len([w for w in rep["warnings"] if "over unpaved ground" in w]) == 2


def test_an_island_inside_a_pad_nests_as_if_the_pad_were_not_drawn(tmp_path):
    """Apron, a pad on it under the centerline, a grass island inside the pad away from
    the centerline: the island is a hole of the apron (the pad cuts nothing)."""
    doc, msp = new_drawing()
    _box(msp, 0, -50, 300, 50)
    _box(msp, 50, -30, 250, 30)
    _box(msp, 100, 15, 120, 25)
    d = open_drawing(save(tmp_path, doc))
    area, _ = read_pavement(d, ["PAVEMENT"], centerlines=[shapely.LineString(d.to_local([(0, 0), (300, 0)]))])
    assert area.area == pytest.approx(300 * 100 - 200)
    assert [n["rule"] for n in d.accounting.nesting] == ["centerline", "nesting"]


# -- a pre-merged pavement layer ------------------------------------------------------

@pytest.mark.skipif(not (SHARED / "data" / "real-airports" / "EPKK_Krakow.dxf").is_file(),
                    reason="../shared/data/real-airports/EPKK_Krakow.dxf not found")
def test_krakows_merged_layer_reads_as_its_pieces_and_holes():
    """PAVEMENT_MERGED (exteriors and holes on one layer, even-odd) read with every
    centerline, as ``--pavement-layer PAVEMENT_MERGED --exclusion-layer none`` does, gives
    the pavement of PAVEMENT minus PAVEMENT_HOLES: no real hole is paved by a centerline."""
    path = SHARED / "data" / "real-airports" / "EPKK_Krakow.dxf"
    d = open_drawing(path)
    lines = _lines(read_routes(d, ["TWY_CL"]))
    merged, _ = read_pavement(d, ["PAVEMENT_MERGED"], centerlines=lines)
    nested = d.accounting.entry()["pavement"]["nesting"]
    d2 = open_drawing(path)
    pieces, _ = read_pavement(d2, ["PAVEMENT"], ["PAVEMENT_HOLES"], centerlines=lines)
    assert merged.symmetric_difference(pieces).area < 0.005 * pieces.area
    assert nested and all(not n["paved"] for n in nested)


def test_every_centerline_decides_the_nesting_whatever_the_run_analyses(tmp_path):
    """--route narrows the routes analysed, not what the drawing means: a pad under a
    centerline that is not analysed is still paved."""
    doc, msp = new_drawing(layers=("TWY_CL", "PAVEMENT"))
    mine = msp.add_lwpolyline([(0, 0), (200, 0)], dxfattribs={"layer": "TWY_CL"})
    msp.add_lwpolyline([(0, 60), (200, 60)], dxfattribs={"layer": "TWY_CL"})
    _box(msp, -50, -30, 250, 90)
    _box(msp, 50, 50, 100, 70)                        # a pad under the other centerline only
    path = save(tmp_path, doc)
    out = tmp_path / "o.dxf"
    res = invoke(path, "--aircraft", "A320", "--no-obstacles", "--pieces", "--route", mine.dxf.handle, "-o", out,
                 fillets=False)
    assert res.exit_code == 0, res.output
    rep = json.loads(out.with_suffix(".json").read_text())
    assert len(rep["routes"]) == 1
    assert [n["rule"] for n in rep["entities"]["pavement"]["nesting"]] == ["centerline"]
