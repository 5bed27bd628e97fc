"""The output drawing (issue 21, deliverable 5): labels, tracks as arcs, printing.

- a movement without violations gets no label by default, ``--label all`` gives it one;
- tracks and swept areas are written as polylines with bulges, fitted within the
  ``--detail`` chord tolerance of the exact tracks: every exact sample lies within
  it of the written polyline, measured on the polyline as ezdxf expands its arcs;
- LibreCAD's ``dxf2pdf`` prints the output at its plot scale (tests/test_librecad.py).
"""
from __future__ import annotations

import math

import ezdxf
import ezdxf.bbox
import numpy as np
import pytest
import shapely

from conftest import invoke, make_turn_dxf, ogrinfo, straight_taxiway

import dxfturn
from dxfturn.analysis.paper import PlotScale
from dxfturn.geom.arcfit import ArcPath, fit_arcs, ring_arcs, three_point_bulge
from dxfturn.present.draw import drawn_stretch


#: How far inside its circle a chord of an expanded arc may cut (metres): what the
#: measurement itself may add.
CHORD = 1e-6


def as_line(polyline) -> shapely.LineString:
    """A polyline entity with bulges as ezdxf reads it: its LINE and ARC pieces
    (``virtual_entities``), each arc in chords within :data:`CHORD` of its circle (ezdxf's
    path flattening would go through Bezier curves, 14 mm off a 50 m quarter circle)."""
    pts = []
    for piece in polyline.virtual_entities():
        if piece.dxftype() == "ARC":
            run = [(v.x, v.y) for v in piece.flattening(CHORD)]
            start = piece.start_point
            # ezdxf's ARC runs counter-clockwise: turn it to run from the piece's start
            if pts and math.dist(pts[-1], (start.x, start.y)) > math.dist(pts[-1], run[-1]):
                run.reverse()
        else:
            run = [(piece.dxf.start.x, piece.dxf.start.y), (piece.dxf.end.x, piece.dxf.end.y)]
        pts += run
    return shapely.LineString(pts)


def expanded(vertices: np.ndarray, bulges) -> shapely.LineString:
    """A bulge polyline as ezdxf reads it: an LWPOLYLINE of these vertices and bulges."""
    doc = ezdxf.new()
    pl = doc.modelspace().add_lwpolyline([(x, y, b) for (x, y), b in zip(vertices, [*bulges, 0.0])], format="xyb")
    return as_line(pl)


def turn_track(radius: float = 50.0, step: float = 1.0) -> np.ndarray:
    """Samples of a straight - arc - straight turn (90 degrees)."""
    s = np.arange(0.0, 100.0 + math.pi / 2 * radius + 100.0, step)
    a = np.clip((s - 100.0) / radius, 0.0, math.pi / 2)
    arc = np.column_stack([100.0 + radius * np.sin(a), radius - radius * np.cos(a)])
    before = np.column_stack([s, np.zeros_like(s)])
    after = np.column_stack([np.full_like(s, 100.0 + radius), radius + s - 100.0 - math.pi / 2 * radius])
    return np.where((s < 100.0)[:, None], before, np.where((a < math.pi / 2)[:, None], arc, after))


def spiral_track(length: float = 400.0, radius: float = 30.0, step: float = 1.0) -> np.ndarray:
    """Samples of a transition whose curvature grows linearly (a clothoid) to 1/radius."""
    s = np.arange(0.0, length, step)
    heading = s * s / (2.0 * length * radius)
    return np.column_stack([np.cumsum(np.cos(heading)) * step, np.cumsum(np.sin(heading)) * step])


# -- the fit -------------------------------------------------------------------------------------

@pytest.mark.parametrize("track", [turn_track(), turn_track(radius=22.0, step=0.5), spiral_track()],
                         ids=["turn R50", "turn R22", "spiral"])
@pytest.mark.parametrize("tolerance", [0.04, 0.01])
def test_every_exact_sample_lies_within_the_tolerance_of_the_fitted_arcs(track, tolerance):
    fit = fit_arcs(track, tolerance)
    line = expanded(fit.vertices, fit.bulges)
    worst = float(np.max(shapely.distance(line, shapely.points(track))))
    assert worst <= tolerance + CHORD
    # and the other way: the written path stays near the track (within the tolerance and
    # the chord error of the samples themselves)
    assert shapely.hausdorff_distance(line, shapely.LineString(track), densify=0.01) <= tolerance + 0.01
    # the vertices are samples: the path goes through the exact track there
    assert shapely.distance(shapely.LineString(track), shapely.points(fit.vertices)).max() < 1e-9


def test_a_straight_arc_straight_turn_is_a_line_an_arc_and_a_line():
    fit = fit_arcs(turn_track(), 0.04)
    assert len(fit.vertices) == 4
    assert fit.bulges[0] == 0.0 and fit.bulges[2] == 0.0
    # the arc's sweep is the turn's quarter circle (its ends are the samples nearest the tangent points)
    assert math.degrees(4.0 * math.atan(fit.bulges[1])) == pytest.approx(90.0, abs=2.5)


def test_a_spiral_needs_more_arcs_the_finer_the_tolerance():
    coarse, fine = fit_arcs(spiral_track(), 0.2), fit_arcs(spiral_track(), 0.01)
    assert 2 < len(coarse.vertices) < len(fine.vertices) < 60
    assert np.all(np.abs(fine.bulges) <= 1.0)


def test_a_straight_is_one_line():
    pts = np.column_stack([np.linspace(0.0, 500.0, 501), np.zeros(501)])
    fit = fit_arcs(pts, 0.01)
    assert len(fit.vertices) == 2 and fit.bulges.tolist() == [0.0]


def test_the_bulges_through_many_points_are_each_points_three_point_bulge():
    # the vectorised bulges (dxfturn.geom.arcfit._bulges_through) against the scalar
    # formula, on points off the chord's line and on it (inside the chord: a line, 0;
    # outside: no arc, infinite), in one call and with the in-line points left out
    from dxfturn.geom.arcfit import _bulges_through
    rng = np.random.default_rng(3)
    a, b = np.array([-3.0, 1.0]), np.array([5.0, 2.0])
    off = rng.uniform(-10.0, 10.0, (200, 2))
    t = np.array([0.25, 0.5, -0.5, 1.5])
    on = a + t[:, None] * (b - a)
    on[1] = [1.0, 1.5]                      # the chord's middle, exactly on it
    on = on[[1, 2, 3]]
    want = [three_point_bulge(a, m, b) for m in off]
    got_off = _bulges_through(a, b, off)
    np.testing.assert_allclose(got_off, want, rtol=1e-9)
    both = _bulges_through(a, b, np.concatenate([off, on]))
    assert np.array_equal(both[:len(off)], got_off)     # the same numbers with the in-line points
    assert both[len(off)] == 0.0 and np.isinf(both[len(off) + 1:]).all()


def test_an_arc_of_no_sweep_is_no_arc():
    # strokes that admit only the chord's line (here the mean of what they admit is a
    # bulge of exactly 0) give no arc, not a division by the zero sweep (found by an
    # independent review: the points repeat their last, which fit_arcs itself drops)
    from dxfturn.geom.arcfit import _arc_bulge
    assert _arc_bulge(np.array([[1.0, 3.0], [2.0, -3.0], [2.0, -3.0]]), 0.0) is None


def test_three_point_bulge_is_counter_clockwise_positive():
    assert three_point_bulge(np.array([1.0, 0.0]), np.array([0.0, 1.0]), np.array([-1.0, 0.0])) == \
        pytest.approx(1.0)
    assert three_point_bulge(np.array([-1.0, 0.0]), np.array([0.0, 1.0]), np.array([1.0, 0.0])) == \
        pytest.approx(-1.0)
    assert three_point_bulge(np.array([0.0, 0.0]), np.array([1.0, 0.0]), np.array([2.0, 0.0])) == 0.0


def test_a_ring_is_fitted_closed_within_the_tolerance():
    area = shapely.Point(0.0, 0.0).buffer(30.0, quad_segs=64).union(shapely.box(0.0, -30.0, 120.0, 30.0))
    (rings,) = ring_arcs(area, 0.02, 0.5)
    ring = rings[0]
    assert ring.closed and len(ring.vertices) < 12
    line = expanded(ring.vertices, ring.bulges)
    dense = shapely.segmentize(area.exterior, 0.5)
    assert float(np.max(shapely.distance(line, shapely.points(np.asarray(dense.coords))))) <= 0.02
    assert ArcPath(ring.vertices, ring.bulges).points(1e-3).shape[1] == 2


# -- the written drawing -----------------------------------------------------------------------

@pytest.fixture(scope="module")
def turn(tmp_path_factory):
    folder = tmp_path_factory.mktemp("arcs")
    src = make_turn_dxf(folder / "turn.dxf", radius=30.0)
    res = dxfturn.run(src, "A320", fillets="none")
    out = folder / "out.dxf"
    dxfturn.write(res, out)
    return res, out


def written_lines(out, layer_part: str) -> list[shapely.LineString]:
    """The polylines whose layer ends with ``layer_part``, as ezdxf expands their arcs."""
    doc = ezdxf.readfile(out)
    found = []
    for e in doc.modelspace().query("LWPOLYLINE"):
        if e.dxf.layer.endswith(layer_part):
            found.append(as_line(e))
    return found


@pytest.mark.parametrize("key, layer", [("wingtip", "-WINGTIP"), ("main_gear_outer", "-MAIN-GEAR-OUTER"),
                                        ("nose_gear", "-NOSE-GEAR"), ("wingtip_clearance", "-WINGTIP-CLEARANCE"),
                                        ("gear_margin", "-GEAR-MARGIN")])
def test_written_tracks_hold_every_exact_sample_within_the_chord_tolerance(turn, key, layer):
    res, out = turn
    tol = PlotScale().chord_tolerance          # 1:1000 normal: 5 cm; the drawing is in metres
    lines = written_lines(out, layer)
    assert lines
    checked = 0
    for rr in res.routes:
        for dr in rr.directions:
            sw = dr.sweep
            start, end = drawn_stretch(rr.route, sw)
            keep = (sw.stations >= start) & (sw.stations <= end)
            for tr in sw.tracks():
                if tr.key != key:
                    continue
                exact = res.drawing.to_drawing(tr.points[keep])
                worst = min(float(np.max(shapely.distance(line, shapely.points(exact)))) for line in lines)
                assert worst <= tol, f"{tr.name}: {worst:.4f} m from the drawn track"
                checked += 1
    assert checked


def test_tracks_are_written_with_arcs_and_few_vertices(turn):
    _, out = turn
    doc = ezdxf.readfile(out)
    tips = [e for e in doc.modelspace().query("LWPOLYLINE") if e.dxf.layer.endswith("-WINGTIP")]
    assert tips
    for e in tips:
        bulges = [b for *_, b in e.get_points("xyb")]
        assert any(b != 0.0 for b in bulges)
        assert len(e) < 40           # a 90-degree turn: straights, the turn and its transitions


def test_the_envelope_hatch_is_bounded_by_arcs(turn):
    _, out = turn
    doc = ezdxf.readfile(out)
    hatches = [h for h in doc.modelspace().query("HATCH") if h.dxf.layer.endswith("-ENVELOPE")]
    assert hatches
    paths = [p for h in hatches for p in h.paths]
    assert any(any(v[2] for v in p.vertices) for p in paths if hasattr(p, "vertices"))


def test_ogrinfo_reads_the_arcs(turn):
    _, out = turn
    assert "DXFTURN-A320-FWD-WINGTIP" in ogrinfo(out, "-geom=SUMMARY")


# -- labels ---------------------------------------------------------------------------------------

def _labels(out):
    doc = ezdxf.readfile(out)
    texts = [e for e in doc.modelspace() if e.dxftype() in ("TEXT", "MTEXT")]
    return [e.plain_text() if e.dxftype() == "MTEXT" else e.dxf.text for e in texts]


def test_a_movement_without_violations_gets_no_label_unless_asked(tmp_path):
    src = straight_taxiway(tmp_path / "clear.dxf", obstacle_at=60.0)     # nothing in the way: no violation
    quiet, loud = tmp_path / "quiet.dxf", tmp_path / "loud.dxf"
    assert invoke("run", src, "-a", "A320", "-o", quiet, fillets=False).exit_code == 0
    res = invoke("run", src, "-a", "A320", "-o", loud, "--label", "all", fillets=False)
    assert res.exit_code == 0, res.output
    assert not any("no violations" in t for t in _labels(quiet))
    assert not any("over centerline" in t for t in _labels(quiet))
    assert any("no violations" in t for t in _labels(loud))
    assert any("over centerline" in t for t in _labels(loud))


def test_a_movement_with_violations_keeps_its_labels(tmp_path):
    src = straight_taxiway(tmp_path / "near.dxf")      # a building inside the wingtip clearance
    out = tmp_path / "out.dxf"
    invoke("run", src, "-a", "A320", "-o", out, fillets=False)
    texts = _labels(out)
    assert any("violation" in t and "no violations" not in t for t in texts)
    assert any("over centerline" in t for t in texts)


def test_label_refuses_other_values(tmp_path):
    res = invoke("run", make_turn_dxf(tmp_path / "t.dxf"), "-a", "A320", "--label", "some")
    assert res.exit_code != 0 and "--label" in res.output


def test_the_legend_lies_within_the_extents_and_the_sheet(tmp_path):
    # the legend has no frame in the drawing: its text, measured with ezdxf's fonts, must
    # lie inside the extents the writer reserved for it, which the printing sheet holds
    out = tmp_path / "out.dxf"
    assert invoke("run", straight_taxiway(tmp_path / "near.dxf"), "-a", "A320", "-o", out,
                  fillets=False).exit_code == 0
    doc = ezdxf.readfile(out)
    legend = [e for e in doc.modelspace().query("INSERT") if e.dxf.name.endswith("_LEGEND")]
    assert len(legend) == 1
    box = ezdxf.bbox.extents(legend, fast=False)
    low, high = doc.header["$EXTMIN"], doc.header["$EXTMAX"]
    assert low[0] <= box.extmin.x and box.extmax.x <= high[0]
    assert low[1] <= box.extmin.y and box.extmax.y <= high[1]


def test_an_r12_drawing_gets_its_tracks_as_bulged_polylines_too(tmp_path):
    src = make_turn_dxf(tmp_path / "r12.dxf", radius=30.0, version="R12")
    out = tmp_path / "out.dxf"
    res = invoke("run", src, "-a", "A320", "-o", out, fillets=False)
    assert res.exit_code == 0, res.output
    doc = ezdxf.readfile(out)
    tips = [e for e in doc.modelspace().query("POLYLINE") if e.dxf.layer.endswith("-WINGTIP")]
    assert tips and all(any(v.dxf.bulge for v in e.vertices) for e in tips)
    exact = dxfturn.run(src, "A320", fillets="none").routes[0].directions[0].sweep
    tip = next(t for t in exact.tracks() if t.key == "wingtip")
    worst = min(float(np.max(shapely.distance(as_line(e), shapely.points(tip.points)))) for e in tips)
    assert worst <= PlotScale().chord_tolerance
