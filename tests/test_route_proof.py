"""A verified fillet means the drawing passes: pave it, re-run, and nothing fails.

Every test here draws a route the CAD way (one LWPOLYLINE with bulge arcs on TWY_CL, a
plain taxiway band on PAVEMENT), runs the pipeline (the same call the command line
makes), and then acts as a sceptical designer would:

- pave every method's fillets that dxfturn calls verified at route level (the fillet
  layer read as pavement) and re-run: no pavement violation anywhere;
- re-sweep the paved drawing with the independent oracle of ``tests/oracle.py`` (DOP853,
  plain shapely distances every 5 cm) and compare with the route-level margin: within
  2 mm (the oracle's sampled minimum is never below the true one and exceeds it by at
  most a few tenths of a millimetre at 5 cm near a smooth minimum);
- check each curve's lambda_max against the oracle's deviation to the curve's inner side.

The aircraft is the library's B744 (wing and body gear legs) with M 4.5 m on a 23 m
taxiway, as in the route-proof issue's measurements.
"""
from __future__ import annotations

import math
import os
from pathlib import Path

import ezdxf
import numpy as np
import pytest
import shapely

import dxfturn
from dxfturn.rules.aircraft import find_aircraft
from dxfturn.rules.criteria import TOLERANCE
from dxfturn.checks.gear import gear_points
from dxfturn.fillets.fillet import curve_runs

# hypothesis seeds a derandomized test from its source: the name in it stays, so do its examples
from conftest import draw_route as draw
from oracle import Route, brute_margin, sweep

X, M = 23.0, 4.5
LEAD, TAIL = 80.0, 200.0
AC = find_aircraft("B744")
D = AC.datum_length("cockpit")


def analyse(path, **kw):
    opts = dict(margin=M, taxiway_width=X, envelope=False, snapshot_every=500.0)
    opts.update(kw)
    return dxfturn.run(path, AC, **opts)


def pavement_violations(result):
    return [v for r in result.routes for dr in r.directions for v in dr.violations if v.kind == "pavement"]


def fillet_layer(method):
    return f"DXFTURN-B744-FILLET-{method.upper()}"


def paved_polygons(path, method):
    """The closed polylines dxfturn drew on a method's fillet layer (what a designer paves)."""
    doc = ezdxf.readfile(path)
    return [shapely.Polygon([tuple(p)[:2] for p in e.get_points("xy")])
            for e in doc.modelspace().query(f'LWPOLYLINE[layer=="{fillet_layer(method)}"]') if e.closed]


def rerun_paved(out, method, **kw):
    """Re-run on dxfturn's own output with the method's fillet layer read as pavement."""
    return analyse(out, fillets="none", pavement_layers=("PAVEMENT", fillet_layer(method)), **kw)


def sceptic(tmp_path, pieces, methods=("icao", "icao-composite", "faa", "exact"), **kw):
    """Design, then pave each route-verified method and re-run; returns the first run."""
    src = tmp_path / "route.dxf"
    route, band = draw(src, pieces)
    res = analyse(src, fillets=methods, **kw)
    out = tmp_path / "route_dxfturn.dxf"
    dxfturn.write(res, out)
    proofs = res.routes[0].proofs
    assert proofs["exact"].verified, [(s.station_start, s.worst, c) for s, c in proofs["exact"].shortfalls]
    for method, rp in proofs.items():
        if not rp.verified:
            continue
        again = rerun_paved(out, method, **kw)
        bad = pavement_violations(again)
        assert not bad, (method, [(v.station_start, v.station_end, v.worst) for v in bad])
        # the re-run reads at least the pavement the proof did (the drawn pieces keep 5 mm
        # clear of the old outlines and the reader closes that gap), so never less margin
        got = min(dr.checks.min_gear_edge_margin["overall"]["value"] for dr in again.routes[0].directions)
        assert got >= rp.min_margin - 1e-3, method
    return route, band, res, out


def oracle_margin(route, band, out, method, beta0=0.0):
    """Brute-force re-sweep of the paved drawing: every gear point the check judges.

    The paved drawing is the band and the polygons drawn on the method's layer, which
    keep 5 mm clear of the band; like any reader that merges pavement pieces drawn edge
    to edge, the hair gap is closed (a 2 cm mitred closing, as dxfturn's reader does).
    """
    pav = shapely.union_all([band, *paved_polygons(out, method)])
    pav = pav.buffer(0.02, join_style="mitre", mitre_limit=10.0).buffer(-0.02, join_style="mitre", mitre_limit=10.0)
    legs = [(x, abs(y)) for _, _, x, y in gear_points(AC)]
    return brute_margin(route, D, legs, pav, spacing=0.05)["value"]


REVERSE = [("arc", 35.0, math.radians(50)), ("arc", 70.0, math.radians(-80)), ("line", 60.0),
           ("arc", 25.0, math.radians(100))]


def test_reverse_curve_lambda_max_by_side():
    """The issue's reverse curve: each curve reports its own inner-side deviation."""
    from dxfturn.geom.guideline import Guideline
    from dxfturn.geom.segments import Line, bulge_arc
    from dxfturn.motion.sweep import Sweep

    route = Route([("line", LEAD), *REVERSE, ("line", TAIL)])
    verts = route.lwpolyline_vertices()
    segs = []
    for (x0, y0, b), (x1, y1, _) in zip(verts[:-1], verts[1:]):
        if b:
            segs.append(bulge_arc((x0, y0), (x1, y1), b))
        else:
            segs.append(Line((x0, y0), (x1, y1)))
    sw = Sweep(Guideline(segs), AC)
    (c0, c1, c2) = sw.curves
    # the issue's figures (independent ODE re-sweep there): curve 1's own maximum 5.057 m at
    # 218.2, curve 0's swing-out 6.15 m carrying on into curve 1
    assert c1.direction == "right" and c1.lambda_max == pytest.approx(5.057, abs=2e-3)
    assert c1.lambda_max_station == pytest.approx(218.2, abs=0.1)
    assert c0.lambda_max == pytest.approx(6.152, abs=2e-3)
    assert c0.influence_end > c1.station_start       # not cut off where curve 1 begins
    # oracle: signed deviation of U from the centerline polyline, to each curve's inner side
    sr = sweep(route, D)
    line = shapely.LineString(route.polyline(0.05))
    dist = shapely.distance(line, shapely.points(sr.u))
    t = route.normal(np.clip(sr.s - D, 0.0, route.length))
    near = route.point(np.clip(sr.s - D, 0.0, route.length))
    side = np.sign(np.einsum("ij,ij->i", sr.u - near, t))
    for c in (c0, c1, c2):
        sigma = 1.0 if c.direction == "left" else -1.0
        m = (sr.s >= c.station_start) & (sr.s <= c.influence_end)
        assert np.max(sigma * side[m] * dist[m]) == pytest.approx(c.lambda_max, abs=2e-3)


def test_reverse_curve_every_verified_method_passes_when_paved(tmp_path):
    route, band, res, out = sceptic(tmp_path, REVERSE)
    proofs = res.routes[0].proofs
    # handbook fillets fall short where curve 0's swing-out carries into curve 1 ...
    faa = proofs["faa"]
    assert not faa.verified and any(c == 0 for s, c in faa.shortfalls)
    # ... so no curve of theirs on that stretch claims verified, and a route correction verifies
    curve0 = {p.method: p for p in res.routes[0].directions[0].fillets[0].proposals}
    # (the FAA lead-in would run into curve 1: outside the method's validity, no geometry)
    assert curve0["faa"].verified is not True
    assert curve0["faa"].applies or "beyond" in curve0["faa"].not_applicable
    assert faa.corrected is not None and faa.corrected.verified
    # the exact set verifies, and an independent re-sweep agrees with its margin
    assert oracle_margin(route, band, out, "exact") == pytest.approx(proofs["exact"].min_margin, abs=2e-3)


@pytest.mark.parametrize("between", [0.0, 10.0, 30.0])
def test_s_bends(tmp_path, between):
    pieces = [("arc", 40.0, math.radians(60)), ("line", between), ("arc", 40.0, math.radians(-60))]
    pieces = [p for p in pieces if p[0] != "line" or p[1] > 0]
    route, band, res, out = sceptic(tmp_path, pieces)
    assert oracle_margin(route, band, out, "exact") == pytest.approx(res.routes[0].proofs["exact"].min_margin,
                                                                     abs=2e-3)


def test_compound_curve(tmp_path):
    """Two arcs of one hand drawn tangent: one curve, its fillets built on an idealised arc."""
    pieces = [("arc", 80.0, math.radians(30)), ("arc", 45.0, math.radians(60))]
    route, band, res, out = sceptic(tmp_path, pieces)
    (c,) = res.routes[0].directions[0].sweep.curves
    assert c.compound


def test_two_way_with_guide_offset(tmp_path):
    """Proofs run on the motions the run swept: the REV run on centerline.reversed().offset(e)."""
    pieces = [("arc", 50.0, math.radians(90))]
    route, band, res, out = sceptic(tmp_path, pieces, methods=("exact",), directions=("FWD", "REV"),
                                    guide_offset=2.0)
    dirs = res.routes[0].directions
    sweeps = [(dr.direction, dr.sweep) for dr in dirs]
    runs = curve_runs(sweeps, dirs[0].sweep.curves[0])
    assert [r.direction for r in runs] == ["FWD", "REV"]
    assert runs[0].motion is dirs[0].sweep.motion and runs[1].motion is dirs[1].sweep.motion
    # the REV guideline is the reversed centerline offset 2 m to the left of the REV travel
    rev = dirs[1].sweep.guideline
    assert rev.distance(dirs[0].sweep.guideline.point(np.array([10.0]))) == pytest.approx(4.0, abs=1e-6)


@pytest.mark.parametrize("pieces,kw", [
    # two-way widening on one curve inside the next curve's fill: drawn as one piece,
    # never as a ring around an island a reader takes for a hole (review finding)
    (REVERSE, {"two_way": True, "guide_offset": 1.5}),
    # fillet edges of tight reverse curves, end to end: never chained into false rings
    ([("arc", 0.7 * D, math.radians(80)), ("arc", 3 * D, math.radians(-40)), ("arc", 0.9 * D, math.radians(70))],
     {"two_way": True}),
])
def test_two_way_sets_pass_when_paved(tmp_path, pieces, kw):
    sceptic(tmp_path, pieces, methods=("exact",), **kw)


def test_one_tolerance_in_the_report(tmp_path):
    src = tmp_path / "t.dxf"
    draw(src, [("arc", 45.6, math.radians(90))])
    res = analyse(src, fillets="none")
    rep = res.report()
    assert rep["settings"]["tolerance"] == pytest.approx(TOLERANCE)


# ---------------------------------------------------------------------------- property

import hypothesis  # noqa: E402 - a declared test dependency (setup.cfg [test])
st = hypothesis.strategies

#: CI runs a handful of random routes (seconds); set DXFTURN_HYPOTHESIS_EXAMPLES=200 for
#: the long run (about 10 minutes on two cores).
EXAMPLES = int(os.environ.get("DXFTURN_HYPOTHESIS_EXAMPLES", "4"))


@st.composite
def routes(draw_):
    n = draw_(st.integers(2, 5))
    pieces = []
    for i in range(n):
        if i:
            gap = draw_(st.sampled_from([0.0, 0.0, 5.0, 20.0, 60.0]))
            if gap:
                pieces.append(("line", gap))
        ratio = draw_(st.floats(0.6, 5.0))
        sweep_deg = draw_(st.floats(20.0, 90.0)) * draw_(st.sampled_from([1.0, -1.0]))
        pieces.append(("arc", round(ratio * D, 3), math.radians(round(sweep_deg, 2))))
    return pieces


@hypothesis.settings(max_examples=EXAMPLES, deadline=None, derandomize=True,
                     suppress_health_check=list(hypothesis.HealthCheck))
@hypothesis.given(pieces=routes())
def test_random_routes_exact_set_verifies(tmp_path_factory, pieces):
    tmp = tmp_path_factory.mktemp("rnd")
    try:
        route, band = draw(tmp / "route.dxf", pieces)
    except ValueError:               # the band overlaps itself: not a drawable taxiway
        hypothesis.assume(False)
    hypothesis.assume(band.is_valid)
    res = analyse(tmp / "route.dxf", fillets="exact")
    rp = res.routes[0].proofs.get("exact")
    assert rp is not None and rp.verified, [(s.station_start, s.worst, c) for s, c in rp.shortfalls]
    out = tmp / "route_dxfturn.dxf"
    dxfturn.write(res, out)
    assert oracle_margin(route, band, out, "exact") == pytest.approx(rp.min_margin, abs=2e-3)


# ---------------------------------------------------------------------------- samples

SAMPLES = [("turn90_metric", "B744"), ("turn90_feet", "B744"), ("junction", "A320"), ("santorini", "A320"),
           ("network", "B744")]


@pytest.mark.parametrize("name,aircraft", SAMPLES)
def test_samples_paved_fillets_pass(tmp_path, name, aircraft):
    """Every sample with its default fillets: the exact set verifies over every route, and
    paving any method that verifies at route level leaves no pavement violation."""
    src = Path(__file__).parents[1] / "samples" / f"{name}.dxf"
    res = dxfturn.run(src, aircraft, envelope=False, snapshot_every=1000.0)
    out = tmp_path / f"{name}_dxfturn.dxf"
    dxfturn.write(res, out)
    pavement = tuple(res.layers["pavement"])
    by_method = {}
    for r in res.routes:
        for m, rp in r.proofs.items():
            by_method.setdefault(m, []).append(rp.verified)
    assert all(by_method["exact"]), name
    for m, verdicts in by_method.items():
        if not all(verdicts):
            continue
        layer = f"DXFTURN-{aircraft}-FILLET-{m.upper()}"
        paved = tmp_path / f"{name}_{m}_paved.dxf"
        pave_into(out, paved, layer, res.layers["exclusion"])
        again = dxfturn.run(paved, aircraft, fillets="none", envelope=False, snapshot_every=1000.0,
                            pavement_layers=pavement + (layer,))
        bad = pavement_violations(again)
        assert not bad, (name, m, [(v.station_start, v.worst) for v in bad])


def outline(e):
    """A closed LWPOLYLINE as a polygon, its bulge arcs flattened to 1 mm."""
    from ezdxf import path

    return shapely.Polygon([(v.x, v.y) for v in path.make_path(e).flattening(0.001)])


def pave_into(src, dst, layer, exclusion_layers):
    """What a designer does to pave a fillet layer: its pieces become pavement, and the
    unpaved islands they cut into (on the exclusion layers) are trimmed back."""
    doc = ezdxf.readfile(src)
    msp = doc.modelspace()
    pieces = shapely.union_all([outline(e) for e in msp.query(f'LWPOLYLINE[layer=="{layer}"]') if e.closed])
    for name in exclusion_layers:
        for e in list(msp.query(f'LWPOLYLINE[layer=="{name}"]')):
            if not e.closed:
                continue
            island = outline(e)
            if not island.intersects(pieces):
                continue
            for part in shapely.get_parts(island.difference(pieces.buffer(0.01))):
                if part.geom_type == "Polygon" and part.area > 1e-3:
                    msp.add_lwpolyline(list(part.exterior.coords)[:-1], close=True, dxfattribs={"layer": name})
            msp.delete_entity(e)
    doc.saveas(dst)
