"""Never a false pass on the reading side (issue 10, items 1-6 and 11).

Every entity on a role's layers is used or refused with its handle; a refused one
makes the run incomplete. The drawings are conftest's builders: a straight taxiway with
an obstacle (or an island) beside it, drawn in every way CAD allows, must give the same
violation as the plain LWPOLYLINE.

The hypothesis test draws the same turn several ways; CI runs a few examples, the
long run is ``DXFTURN_HYPOTHESIS_EXAMPLES=50 python -m pytest tests/test_no_false_pass.py
-k same_turn``. The reader fuzz mutates the real files of ``../shared/data/real-dxf``;
CI runs ``DXFTURN_FUZZ_CASES`` (default 24) mutations, the long run is
``DXFTURN_FUZZ_CASES=2000 python -m pytest tests/test_no_false_pass.py -k fuzz``.
"""
import math
import os
import random

import hypothesis
import hypothesis.strategies as st
import numpy as np
import pytest
from ezdxf.acis import api as acis
from ezdxf.render import forms

from dxfturn.io.read import curves, dxfread
from dxfturn import pipeline
from dxfturn.cli.main import main
from dxfturn.errors import DxfturnError

from conftest import POINT_WAYS, SQUARE, SQUARE_WAYS, far_mast, island, new_drawing, taxiway, two_piece_curve
# hypothesis seeds a derandomized test from its source: the name in it stays, so do its examples
from conftest import turn_ways as _turn_ways


EXAMPLES = int(os.environ.get("DXFTURN_HYPOTHESIS_EXAMPLES", "2"))
FUZZ_CASES = int(os.environ.get("DXFTURN_FUZZ_CASES", "24"))

def run(doc, tmp_path, name="t.dxf", **kw):
    path = tmp_path / name
    doc.saveas(path)
    kw.setdefault("fillets", "none")
    kw.setdefault("envelope", False)
    kw.setdefault("step", 2.0)
    return pipeline.run(path, "A320", **kw)


def obstacle_violations(result):
    return [v for r in result.routes for dr in r.directions for v in dr.violations if v.kind == "obstacle"]


def min_clearance(result):
    return min(dr.checks.min_obstacle_clearance["overall"]["value"] for r in result.routes for dr in r.directions)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    doc, msp = taxiway()
    SQUARE_WAYS["LWPOLYLINE"](msp)
    res = run(doc, tmp_path_factory.mktemp("ref"))
    assert obstacle_violations(res) and not res.incomplete
    return res


@pytest.mark.parametrize("kind", sorted(SQUARE_WAYS) + sorted(POINT_WAYS))
def test_obstacle_drawn_any_way_gives_the_same_violation(kind, reference, tmp_path):
    """Outlines and point obstacles (a mast at the square's nearest point) alike."""
    doc, msp = taxiway()
    {**SQUARE_WAYS, **POINT_WAYS}[kind](msp)
    res = run(doc, tmp_path)
    assert not res.incomplete, res.incomplete
    assert obstacle_violations(res)
    assert min_clearance(res) == pytest.approx(min_clearance(reference), abs=0.01)
    assert res.accounting.used["obstacle"] == 1


def test_insert_on_obstacle_layer_with_content_on_other_layers(reference, tmp_path):
    doc, msp = taxiway()
    block = doc.blocks.new("HANGAR")
    block.add_lwpolyline([(x + 58, y - 21) for x, y in SQUARE], close=True, dxfattribs={"layer": "WALLS"})
    block.add_text("HANGAR 3", dxfattribs={"layer": "WALLS"})
    msp.add_blockref("HANGAR", (-58, 21), dxfattribs={"layer": "OBSTACLES"})
    res = run(doc, tmp_path)
    assert obstacle_violations(res) and not res.incomplete
    assert min_clearance(res) == pytest.approx(min_clearance(reference), abs=0.01)
    assert any("WALLS" in n for n in res.report()["entities"]["obstacle"]["notes"])


@pytest.mark.parametrize("kind", ["3DSOLID", "BODY", "XLINE", "RAY", "IMAGE-like"])
def test_unreadable_obstacles_make_the_run_incomplete(kind, tmp_path):
    doc, msp = taxiway()
    attribs = {"layer": "OBSTACLES"}
    if kind in ("3DSOLID", "BODY"):
        e = msp.add_3dsolid(dxfattribs=attribs) if kind == "3DSOLID" else msp.add_body(dxfattribs=attribs)
        acis.export_dxf(e, [acis.body_from_mesh(forms.cube().translate(-58, 21, 0))])  # saved with its body
    elif kind == "XLINE":
        e = msp.add_xline((-58, 19), (1, 0), dxfattribs=attribs)
    elif kind == "RAY":
        e = msp.add_ray((-58, 19), (1, 0), dxfattribs=attribs)
    else:
        e = msp.add_shape("X", (-58, 19), dxfattribs=attribs)
    res = run(doc, tmp_path)
    (reason,) = [why for why in res.incomplete if e.dxf.handle in why]
    assert e.dxftype() in reason
    rep = res.report()
    (refused,) = rep["entities"]["obstacle"]["refused"]
    assert refused["handle"] == e.dxf.handle and refused["type"] == e.dxftype() and refused["why"]
    assert rep["incomplete_reasons"] == res.incomplete
    # named in --ignore-type, it is listed and no longer a reason ...
    res = run(doc, tmp_path, ignore_types=(e.dxftype(),))
    assert res.report()["entities"]["obstacle"]["refused"][0]["ignored"]
    assert not any(e.dxf.handle in why for why in res.incomplete)
    # ... but with nothing else on the obstacle layers the wingtip clearance is unchecked
    assert any("no obstacle could be read" in why for why in res.incomplete)
    msp.add_lwpolyline(far_mast(), close=True, dxfattribs=attribs)
    assert not run(doc, tmp_path, ignore_types=(e.dxftype(),)).incomplete


def test_incomplete_exits_2_under_fail_on_violation(tmp_path, capsys):
    doc, msp = taxiway()
    solid = msp.add_3dsolid(dxfattribs={"layer": "OBSTACLES"})
    acis.export_dxf(solid, [acis.body_from_mesh(forms.cube().translate(-58, 21, 0))])
    doc.saveas(tmp_path / "s.dxf")
    args = ["run", str(tmp_path / "s.dxf"), "-a", "A320", "-o", str(tmp_path / "o.dxf"), "--fillet", "none",
            "--fail-on-violation", "-q"]
    assert main(args) == 2
    # ignoring the solid leaves no obstacle read: still incomplete, until one is drawn
    assert main(args + ["--ignore-type", "3dsolid"]) == 2
    msp.add_lwpolyline(far_mast(), close=True, dxfattribs={"layer": "OBSTACLES"})
    doc.saveas(tmp_path / "s.dxf")
    assert main(args + ["--ignore-type", "3dsolid"]) == 0


def gear_margin(res):
    return min(dr.checks.min_gear_edge_margin["overall"]["value"] for r in res.routes for dr in r.directions)


@pytest.mark.parametrize("kind", ["WIPEOUT", "REGION"])
def test_islands_drawn_any_way_cut_the_pavement(kind, tmp_path):
    doc, msp = taxiway()
    island(msp, "LWPOLYLINE")
    ref = run(doc, tmp_path, "ref.dxf")
    doc, msp = taxiway()
    island(msp, kind)
    res = run(doc, tmp_path, no_obstacles=True)       # nothing to clear in this drawing: said so
    assert not res.incomplete
    assert res.failed and gear_margin(res) == pytest.approx(gear_margin(ref), abs=0.01) and gear_margin(res) < 0


def test_open_island_with_a_gap_is_refused(tmp_path):
    doc, msp = taxiway()
    e = msp.add_lwpolyline([(-60, 3), (-40, 3), (-40, 9), (-60, 9), (-60, 3.5)], dxfattribs={"layer": "PAVEMENT_HOLES"})
    res = run(doc, tmp_path)
    assert any(e.dxf.handle in r and "0.5 m apart" in r for r in res.incomplete)


def test_blocks_nested_too_deep_are_refused(tmp_path):
    doc, msp = taxiway()
    loop = doc.blocks.new("LOOP")
    loop.add_lwpolyline(SQUARE, close=True, dxfattribs={"layer": "OBSTACLES"})
    loop.add_blockref("LOOP", (0.001, 0))  # contains itself
    msp.add_blockref("LOOP", (0, 0))
    res = run(doc, tmp_path)
    assert obstacle_violations(res)
    assert any("nested more than" in r for r in res.incomplete)


def _with_nan(doc, tmp_path, marker="777.125"):
    """Save, then write ``nan`` where the marker coordinate was (ezdxf writes no NaN itself)."""
    path = tmp_path / "nan.dxf"
    doc.saveas(path)
    text = path.read_text()
    assert marker in text
    path.write_text(text.replace(marker, "nan"))
    return path


def test_nan_centerline_vertex_refuses_the_entity(tmp_path):
    doc, msp = taxiway()
    bad = msp.add_lwpolyline([(-150, 5), (-100, 5), (777.125, 5), (50, 5)], dxfattribs={"layer": "TWY_CL"})
    path = _with_nan(doc, tmp_path)
    res = pipeline.run(path, "A320", fillets="none", envelope=False, step=2.0, network=False)
    assert len(res.found) == 1
    assert any(bad.dxf.handle in r and "NaN" in r for r in res.incomplete)


@pytest.mark.parametrize("layer", ["PAVEMENT", "OBSTACLES"])
def test_nan_pavement_or_obstacle_vertex_is_refused(layer, tmp_path):
    doc, msp = taxiway()
    bad = msp.add_lwpolyline([(-50, 30), (777.125, 30), (-40, 40)], close=True, dxfattribs={"layer": layer})
    path = _with_nan(doc, tmp_path)
    res = pipeline.run(path, "A320", fillets="none", envelope=False, step=2.0)
    assert any(bad.dxf.handle in r and "finite" in r for r in res.incomplete)


@pytest.mark.parametrize("far", [1e16, 3e12])
def test_a_stray_far_point_changes_nothing(far, reference, tmp_path):
    doc, msp = taxiway()
    SQUARE_WAYS["LWPOLYLINE"](msp)
    msp.add_point((far, far), dxfattribs={"layer": "0"})
    res = run(doc, tmp_path)
    assert res.drawing.origin == (0.0, 0.0)
    assert min_clearance(res) == pytest.approx(min_clearance(reference), abs=1e-6)
    assert not res.incomplete


def test_far_entities_on_role_layers_are_reported(tmp_path):
    doc, msp = taxiway()
    SQUARE_WAYS["LWPOLYLINE"](msp)
    far = msp.add_lwpolyline([(9e5, 0), (9e5 + 4, 0), (9e5 + 4, 4)], close=True, dxfattribs={"layer": "OBSTACLES"})
    res = run(doc, tmp_path)
    assert res.drawing.origin == (0.0, 0.0)
    assert any(far.dxf.handle in w and "km from the rest" in w for w in res.warnings)
    # beyond the Earth: refused, not read
    doc, msp = taxiway()
    absurd = msp.add_point((3e12, 0), dxfattribs={"layer": "OBSTACLES"})
    res = run(doc, tmp_path)
    assert any(absurd.dxf.handle in r and "beyond any place" in r for r in res.incomplete)


def test_two_piece_curve_with_a_gap_is_a_near_miss(tmp_path):
    doc, msp = new_drawing()
    two_piece_curve(msp, 0.02)
    res = run(doc, tmp_path, network=False)
    assert len(res.found) == 2
    (m, *more) = res.near_misses
    assert m["gap_m"] == pytest.approx(0.02, abs=1e-3)
    rep = res.report()
    assert rep["near_misses"][0]["gap_m"] == pytest.approx(0.02, abs=1e-3)
    from dxfturn.present.report import summary

    rep.setdefault("output", None)
    assert "near miss" in summary(rep)
    # the network joins the pieces (snap 0.5 m): one movement through the curve
    res = run(doc, tmp_path, network=True)
    assert all(r.guideline.length > 300 for r in res.found)


def test_wide_chain_tolerance_joins_them(tmp_path):
    doc, msp = new_drawing()
    two_piece_curve(msp, 0.02)
    res = run(doc, tmp_path, network=False, chain_tolerance=0.05)
    assert len(res.found) == 1 and not res.near_misses


# -------------------------------------------------------------- misleading messages (item 11)


def test_unknown_insunits_is_named(tmp_path):
    doc, _ = taxiway()
    doc.header["$INSUNITS"] = 99
    doc.saveas(tmp_path / "u.dxf")
    d = dxfread.open_drawing(tmp_path / "u.dxf")
    assert any("$INSUNITS is 99" in w for w in d.warnings)


def test_directory_input_is_called_a_folder(tmp_path):
    with pytest.raises(DxfturnError, match="folder"):
        dxfread.open_drawing(tmp_path)
    assert main(["run", str(tmp_path), "-a", "A320", "-q"]) == 2


def square_text(tmp_path) -> str:
    """The DXF text of the taxiway with the square obstacle, to damage."""
    doc, msp = taxiway()
    SQUARE_WAYS["LWPOLYLINE"](msp)
    doc.saveas(tmp_path / "full.dxf")
    return (tmp_path / "full.dxf").read_text()


def test_truncated_file_says_truncated(tmp_path):
    text = square_text(tmp_path)
    cut = text.index("ENTITIES") + 300
    (tmp_path / "cut.dxf").write_text(text[:cut])
    try:
        d = dxfread.open_drawing(tmp_path / "cut.dxf")
    except DxfturnError as exc:
        assert "0 problems" not in str(exc)
        return
    assert d.recovered and any("truncated" in w for w in d.warnings)
    assert any("truncated" in w for w in d.incomplete)
    assert not any("0 problems" in w for w in d.warnings)


def test_bad_bulge_is_named_not_blamed_on_step(tmp_path):
    doc, msp = taxiway()
    bad = msp.add_lwpolyline([(-150, 5, 0, 0, 1e300), (50, 5)], format="xyseb", dxfattribs={"layer": "TWY_CL"})
    doc.saveas(tmp_path / "b.dxf")
    res = pipeline.run(tmp_path / "b.dxf", "A320", fillets="none", envelope=False, network=False)
    (reason,) = [r for r in res.incomplete if bad.dxf.handle in r]
    assert "bulge" in reason and "step" not in reason and len(reason) < 300


def test_damage_inside_entities_is_not_called_a_layer_problem(tmp_path):
    text = square_text(tmp_path)
    at = text.index("LWPOLYLINE", text.index("ENTITIES"))
    (tmp_path / "bad.dxf").write_text(text[:at] + "LWPOLYLINE\n 10\nnot-a-number\n" + text[at + 11:])
    at = text.index("AcDbEntity", at)  # a layer name where a group code belongs
    (tmp_path / "worse.dxf").write_text(text[:at] + "AcDbEntity\n  8\n" + text[at + 11:])
    d = dxfread.open_drawing(tmp_path / "bad.dxf")
    assert "in the ENTITIES section" in d.warnings[0] and "0 problems" not in d.warnings[0]
    assert d.incomplete  # the strict reader failed: something may be lost
    with pytest.raises(DxfturnError, match="in the ENTITIES section"):
        dxfread.open_drawing(tmp_path / "worse.dxf")


def test_unreachable_input_is_a_message(tmp_path):
    if os.geteuid() == 0:
        pytest.skip("root reaches every folder")
    locked = tmp_path / "locked"
    locked.mkdir()
    doc, _ = taxiway()
    doc.saveas(locked / "t.dxf")
    locked.chmod(0)
    try:
        with pytest.raises(DxfturnError, match="permission"):
            dxfread.open_drawing(locked / "t.dxf")
    finally:
        locked.chmod(0o755)


def test_fillet_radius_beyond_any_taxiway_is_refused(capsys):
    assert main(["fillet", "-a", "A320", "--angle", "90", "--radius", "1e9", "--width", "23"]) == 2
    assert "no taxiway curve is this large" in capsys.readouterr().err


# -------------------------------------------------------------- property: the same turn, drawn several ways


@hypothesis.settings(max_examples=EXAMPLES, deadline=None, derandomize=True,
                     phases=[hypothesis.Phase.explicit, hypothesis.Phase.generate],
                     suppress_health_check=list(hypothesis.HealthCheck))
@hypothesis.given(radius=st.floats(30.0, 80.0), deflection=st.floats(30.0, 120.0),
                  gap=st.floats(0.0, 0.009), angle=st.floats(0.0, 360.0), mirror=st.booleans(),
                  width=st.floats(15.0, 25.0))
def test_same_turn_drawn_several_ways_same_verdict(radius, deflection, gap, angle, mirror, width, tmp_path_factory):
    """Gaps up to the chaining tolerance, pieces, blocks rotated and mirrored: one verdict."""
    tmp = tmp_path_factory.mktemp("ways")
    seen = {}
    for name, doc, kw in _turn_ways(radius, deflection, gap, angle, mirror, width):
        res = run(doc, tmp, f"{name.replace(' ', '_')}.dxf", no_obstacles=True, **kw)
        assert not res.incomplete, (name, res.incomplete)
        margins = [dr.checks.min_gear_edge_margin["overall"]["value"] for r in res.routes for dr in r.directions]
        seen[name] = (res.failed > 0, min(margins))
    verdicts = {v[0] for v in seen.values()}
    assert len(verdicts) == 1, seen
    ref = seen["polyline"][1]
    for name, (_, margin) in seen.items():
        assert margin == pytest.approx(ref, abs=0.03), (name, seen)


# -------------------------------------------------------------- fuzz of the reader on real files


def _mutate(text: str, rng: random.Random) -> str:
    lines = text.split("\n")
    for _ in range(rng.randint(1, 4)):
        k = rng.randrange(len(lines))
        how = rng.random()
        if how < 0.35:
            lines[k] = rng.choice(["nan", "inf", "-inf", "1e300", "-1e308", "1e16", "0", "x", ""])
        elif how < 0.55:
            del lines[k: k + rng.randint(1, 6)]
        elif how < 0.7:
            lines.insert(k, rng.choice(["0", "INSERT", "POLYLINE", "ENDSEC", "  8", "  2"]))
        elif how < 0.85:
            lines = lines[: max(1, k)]
        else:
            lines[k] = lines[k][::-1]
    return "\n".join(lines)


def _read_everything(path):
    d = dxfread.open_drawing(path)
    layers = list(d.used_layers().values())
    dxfread.focus(d, layers)
    for call in (lambda: dxfread.read_routes(d, layers), lambda: dxfread.read_pavement(d, layers),
                 lambda: dxfread.read_obstacles(d, layers)):
        try:
            call()
        except DxfturnError:
            pass


def test_fuzz_reader_on_mutated_real_files(shared, tmp_path):
    real = sorted(p for p in (shared / "data" / "real-dxf").glob("*.dxf") if p.stat().st_size < 400_000)
    assert real
    rng = random.Random(10)
    for case in range(FUZZ_CASES):
        source = real[case % len(real)]
        path = tmp_path / f"m{case}.dxf"
        path.write_text(_mutate(source.read_text(errors="replace"), rng))
        try:
            _read_everything(path)
        except DxfturnError:
            pass  # a message saying what to do: fine; anything else is a bug


# -------------------------------------------------------------- bounded work (item 10)


def test_entity_with_too_many_vertices_is_refused(monkeypatch, tmp_path):
    monkeypatch.setattr(curves, "MAX_VERTICES", 10)
    doc, msp = taxiway()
    big = msp.add_lwpolyline([(-60 + k * 0.1, 19) for k in range(20)], dxfattribs={"layer": "OBSTACLES"})
    res = run(doc, tmp_path)
    assert any(big.dxf.handle in r and "20 vertices" in r for r in res.incomplete)


def test_nearest_piece_index_gives_the_brute_force_distances(monkeypatch):
    """The box tree behind a densely drawn centerline's distances changes no value."""
    from dxfturn.geom import guideline as geometry
    from dxfturn.geom.segments import Arc, Line
    from dxfturn.geom.guideline import Guideline

    x = np.linspace(0.0, 100.0, 801)
    y = 0.5 * np.sin(x / 10.0)
    segments = [Line((x[i], y[i]), (x[i + 1], y[i + 1])) for i in range(800)]
    segments.append(Arc((100.0, 20.0 + y[-1]), 20.0, -math.pi / 2, 1.0))
    pts = np.random.default_rng(1).uniform(-10.0, 110.0, (300, 2))
    cases = [(0, None, True), (0, None, False), (100, 600, False), (0, 50, True), (700, None, True)]
    fast = [Guideline(segments).signed_distance(pts, *c) for c in cases]
    monkeypatch.setattr(geometry, "NEAREST_BRUTE", 10**9)
    brute = [Guideline(segments).signed_distance(pts, *c) for c in cases]
    for a, b in zip(fast, brute):
        assert np.max(np.abs(a - b)) < 1e-9
    for c, a in zip(cases, fast):
        assert np.allclose(Guideline(segments).distance(pts, *c), np.abs(a))


def test_entity_without_a_layer_in_entities_is_no_crash(tmp_path):
    """Found by the fuzz: damage leaves a record without a layer attribute in ENTITIES."""
    text = square_text(tmp_path)
    at = text.index("  0\nLWPOLYLINE", text.index("ENTITIES"))
    (tmp_path / "odd.dxf").write_text(text[:at] + "  0\nLTYPE\n  5\nFF1\n  2\nDASHED\n" + text[at:])
    res = pipeline.run(tmp_path / "odd.dxf", "A320", fillets="none", envelope=False, step=2.0)
    assert obstacle_violations(res)
