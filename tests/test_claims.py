"""Whole claims: every fillet or correction dxfturn calls verified holds on exactly what it draws.

For each fillet method (``--fillet all``) on a two-way route (``--both-directions``), on
a route with a guide offset (``--guide-offset``) and on both at once (the case of issue
17, where a route correction said "2 patches" and listed one), a sceptical designer:

- reads the report's claims: the route proofs (``fillet_proofs``), their corrections,
  each curve's proposals and their corrections;
- checks that the report lists every piece that is drawn (the count in a correction's
  description is the count of pieces listed and drawn, areas agree);
- takes exactly what is drawn on the claim's layer (the method's layer for a fillet,
  the method's correction layer for a correction), adds its closed outlines to the
  pavement layer of a copy of the input drawing, re-runs dxfturn with the same options
  and expects no gear (pavement) violation, and at least the claimed margin.

The drawing is the small B744 turn of ``conftest.draw_route`` (one 90 degree arc of
R 50 m on a 23 m band): its handbook fillets fall short, so every kind of claim is made.
"""
from __future__ import annotations

import json
import math
import re
from pathlib import Path

import ezdxf
import pytest
import shapely

from dxfturn.fillets.proposal import METHODS
from dxfturn.io.templates import load_template
from dxfturn.present.draw import correction_key, fillet_key

from conftest import draw_route, invoke

AIRCRAFT = "B744"
TEMPLATE = load_template("default")
ROUTES = {
    "two-way": ("--both-directions",),
    "guide offset": ("--guide-offset", "2"),
    "two-way with guide offset": ("--both-directions", "--guide-offset", "2"),
}


def layer_name(key: str) -> str:
    return TEMPLATE.layer(key, AIRCRAFT)[0]


def run(src: Path, out: Path, options: tuple, *more: str) -> dict:
    """dxfturn on ``src`` with ``options``; the JSON report."""
    report = out.with_suffix(".json")
    res = invoke("run", src, "--aircraft", AIRCRAFT, "--no-obstacles", "--snapshot-every", "1000",
                 *options, *more, "-o", out, "--report", report)
    assert res.exit_code in (0, 1), res.output
    return json.loads(report.read_text(encoding="utf-8"))


def drawn_rings(path: Path, layer: str) -> list[list[tuple[float, float]]]:
    """Every closed outline drawn on ``layer``: what a designer paves."""
    doc = ezdxf.readfile(path)
    return [[tuple(p)[:2] for p in e.get_points("xy")]
            for e in doc.modelspace().query(f'LWPOLYLINE[layer=="{layer}"]') if e.closed]


def paved_area(rings: list) -> float:
    """The area the rings enclose read as CAD islands (even-odd nesting)."""
    region = shapely.Polygon()
    for ring in rings:
        region = region.symmetric_difference(shapely.Polygon(ring))
    return region.area


def claims(report: dict) -> dict:
    """Layer key -> the claims made verified that pave it: (what, route min margin, curve).

    A route's claim has the route's margin and no curve; a curve's claim is proved over
    the curve's stretch: its margin is not the route's (None), and it answers for that
    curve's stretch only (its index)."""
    out: dict = {}
    for r in report["routes"]:
        for m, rp in (r.get("fillet_proofs") or {}).items():
            if rp["verified"]:
                out.setdefault(fillet_key(m), []).append((f"{r['id']} {m} route proof", rp["min_margin"], None))
            cor = rp.get("correction")
            if cor and cor["verified"]:
                out.setdefault(correction_key(m), []).append((f"{r['id']} {m} route correction", cor["min_margin"],
                                                              None))
        for c in r["curves"]:
            for key, p in (c.get("fillet") or {}).items():
                if not isinstance(p, dict) or "verified" not in p:
                    continue
                if p["verified"]:
                    out.setdefault(fillet_key(p["method"]), []).append(
                        (f"{r['id']} curve {c['index'] + 1} {key}", None, c["index"]))
                if p.get("correction") and p["correction"]["verified"]:
                    out.setdefault(correction_key(p["method"]), []).append(
                        (f"{r['id']} curve {c['index'] + 1} {key} correction", None, c["index"]))
    return out


def unserved(report: dict, curves: set) -> list[dict]:
    """The route proofs' shortfalls that none of ``curves`` serves, with their route."""
    return [{**s, "route": r["id"]} for r in report["routes"] for rp in (r.get("fillet_proofs") or {}).values()
            for s in rp["shortfalls"] if s["curve"] not in curves]


def covers(shortfall: dict, route: dict, v: dict) -> bool:
    """A re-run's violation lies within a shortfall of the same route and direction."""
    rev = shortfall["direction"] == "REV"
    return (route["id"] == shortfall["route"] + ("-REV" if rev else "")
            and shortfall["station_start"] - 0.01 <= v["station_start"]
            and v["station_end"] <= shortfall["station_end"] + 0.01)


@pytest.fixture(scope="module", params=sorted(ROUTES))
def designed(request, tmp_path_factory):
    """One route's design with every method: (source, output, report, options)."""
    tmp = tmp_path_factory.mktemp("claims")
    src = tmp / "turn.dxf"
    draw_route(src, [("arc", 50.0, math.radians(90))])
    options = ROUTES[request.param]
    out = tmp / "turn_dxfturn.dxf"
    return src, out, run(src, out, options, "--fillet", "all"), options


def test_every_piece_is_listed_and_drawn(designed):
    """The report lists every piece drawn, per claim; a description counts what it lists."""
    src, out, report, _ = designed
    (r, *_) = report["routes"]
    assert set(METHODS) <= set(r["fillet_proofs"])
    corrections = 0
    for m, rp in r["fillet_proofs"].items():
        cor = rp.get("correction")
        rings = drawn_rings(out, layer_name(correction_key(m))) if m != "exact" else []
        if not cor:
            assert not rings, m
            continue
        corrections += 1
        pieces = cor["pieces"]
        n = int(re.search(r"(\d+) pieces?", cor["description"]).group(1))
        assert n == len(pieces) and len(rings) == n + sum(len(p["holes"]) for p in pieces), cor["description"]
        assert paved_area(rings) == pytest.approx(sum(p["area"] for p in pieces), rel=1e-3)
        # every patch is listed with its area (MultiPolygons exploded)
        assert rp["route_patches_area"] == pytest.approx(sum(p["area"] for p in cor["patches"]), abs=0.05)
    assert corrections, "the drawing was chosen for its handbook corrections"
    for m in METHODS:
        listed = [p for c in r["curves"] for key, f in (c.get("fillet") or {}).items()
                  if isinstance(f, dict) and f.get("method") == m for p in f["pieces"]]
        rings = drawn_rings(out, layer_name(fillet_key(m)))
        assert paved_area(rings) == pytest.approx(sum(p["area"] for p in listed), rel=1e-3, abs=0.01), m


def test_paving_what_is_drawn_for_each_verified_claim_passes(designed, tmp_path):
    """Pave exactly what a verified claim draws, re-run: no gear violation, the margin claimed."""
    src, out, report, options = designed
    made = claims(report)
    assert any(key.endswith("_correction") for key in made), made
    for key, said in made.items():
        doc = ezdxf.readfile(src)
        for ring in drawn_rings(out, layer_name(key)):
            doc.modelspace().add_lwpolyline(ring, close=True, dxfattribs={"layer": "PAVEMENT"})
        paved = tmp_path / f"{key}.dxf"
        doc.saveas(paved)
        again = run(paved, tmp_path / f"{key}_out.dxf", options, "--fillet", "none")
        # a curve's claim answers for its curve: where the route proof finds the route short
        # on no claiming curve's stretch (another curve's, or the route's own) it may stay
        # short when only curves claim
        excused = [] if any(curve is None for _, _, curve in said) else unserved(report, {c for *_, c in said})
        bad = [(r["id"], v["part"], v["side"], v["worst"]) for r in again["routes"] for v in r["violations"]
               if v["kind"] == "pavement" and not any(covers(u, r, v) for u in excused)]
        assert not bad, (key, [w for w, _, _ in said], bad)
        got = min(r["min_gear_edge_margin"]["value"] for r in again["routes"])
        for what, margin, _ in said:
            assert margin is None or got >= margin - 1e-3, (key, what, got, margin)


def test_a_multipolygon_correction_is_listed_whole():
    """Issue 17: a route correction of two patches, one of them a MultiPolygon, said
    "2 patches" and listed one. Every polygon part is listed, with its area, and the
    description counts the pieces it lists."""
    from dxfturn.fillets.proposal import polygons
    from dxfturn.fillets.route import RouteProof
    from dxfturn.present.entries import route_proof_entry
    from dxfturn.present.scale import Scale

    two = shapely.MultiPolygon([shapely.box(0, 0, 4, 4), shapely.box(10, 0, 13, 4)])
    one = shapely.box(20, 0, 22, 2)
    mixed = shapely.GeometryCollection([shapely.LineString([(0, 0), (1, 1)]), two])
    assert [g.area for g in polygons(mixed, None, one)] == [16.0, 12.0, 4.0]
    corrected = RouteProof("icao", True, 4.01, None, pave=polygons(two, one))
    rp = RouteProof("icao", False, 2.9, None, patches=[(two, 0), (one, 0)], corrected=corrected)
    entry = route_proof_entry(rp, Scale())["correction"]
    assert [p["area"] for p in entry["patches"]] == [16.0, 12.0, 4.0]
    assert [p["area"] for p in entry["pieces"]] == [16.0, 12.0, 4.0]
    assert entry["description"].startswith("pave the corrected set: 3 pieces of 32.0 m2 in all")
    assert "3 envelope patches of 32.0 m2" in entry["description"]


def test_a_template_without_correction_layers_still_draws_them_apart(tmp_path):
    """A template written before the correction layers: the correction gets a layer of its
    own all the same (the method's name plus -CORRECTION), and the run says so."""
    text = (Path(__file__).resolve().parents[1] / "templates" / "layers-default.toml").read_text(encoding="utf-8")
    old = re.sub(r"\[layers\.fillet_\w+_correction\]\n(?:\w+ = .*\n)*", "", text)
    assert "_correction]" not in old
    (tmp_path / "old.toml").write_text(old, encoding="utf-8")
    src = tmp_path / "turn.dxf"
    draw_route(src, [("arc", 45.0, math.radians(90))])
    out = tmp_path / "out.dxf"
    res = invoke("run", src, "--aircraft", "A320", "--no-obstacles", "--fillet", "icao", "--guide-offset", "2",
                 "--layers", tmp_path / "old.toml", "-o", out)
    assert "has no [layers.fillet_icao_correction]" in res.output, res.output
    assert drawn_rings(out, "DXFTURN-A320-FILLET-ICAO-CORRECTION")
