"""``dxfturn compat``: the compatibility matrix of a fleet (issue 22, deliverable 3).

One generated drawing, run once for the module: taxiway A, a wide turn both aircraft
take; taxiway B, a tight turn on narrow pavement the A320 passes and the B744 fails; a
runway both take (the A320 also turns on its ends). The CSV and JSON rows are held
against each aircraft's own ``dxfturn.run``.
"""
from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import LineString

import dxfturn
from dxfturn.cli import compat as compat_cli
from dxfturn.errors import DxfturnError
from dxfturn.io.compat import COLUMNS, csv_is_ours, study_paths
from dxfturn.present.compat import FleetType, compat_matrix, rank
from dxfturn.present.entries import entry_id
from dxfturn.rules.aircraft import list_aircraft

from conftest import invoke, new_drawing, save

FLEET = ("A320", "B744")


def _turn(msp, origin, radius: float, width: float, name: str, lead: float = 80.0) -> None:
    """A 90-degree left turn named ``name`` (XDATA) on TWY_CL, its pavement without fillets."""
    ox, oy = origin
    e = msp.add_lwpolyline([(ox - lead, oy, 0, 0, 0), (ox, oy, 0, 0, math.tan(math.pi / 8)),
                            (ox + radius, oy + radius, 0, 0, 0), (ox + radius, oy + radius + lead, 0, 0, 0)],
                           format="xyseb", dxfattribs={"layer": "TWY_CL"})
    e.set_xdata("AIRPORT_SRC", [(1000, f"name={name}")])
    arc = [(ox + radius * math.sin(t), oy + radius - radius * math.cos(t)) for t in np.linspace(0, math.pi / 2, 120)]
    strip = LineString([(ox - lead - 60, oy)] + arc + [(ox + radius, oy + radius + lead + 60)]).buffer(
        width / 2, cap_style="flat", join_style="mitre")
    msp.add_lwpolyline(list(strip.exterior.coords)[:-1], close=True, dxfattribs={"layer": "PAVEMENT"})


def compat_drawing(folder: Path) -> Path:
    doc, msp = new_drawing(layers=["TWY_CL", "RWY_CL", "PAVEMENT", "OBSTACLES"])
    doc.appids.new("AIRPORT_SRC")
    _turn(msp, (0, 0), 60.0, 40.0, "A")
    _turn(msp, (500, 0), 30.0, 23.0, "B")
    rwy = msp.add_lwpolyline([(-200, -400), (900, -400)], dxfattribs={"layer": "RWY_CL"})
    rwy.set_xdata("AIRPORT_SRC", [(1000, "runway=09/27")])
    msp.add_lwpolyline([(-300, -422.5), (1000, -422.5), (1000, -377.5), (-300, -377.5)], close=True,
                       dxfattribs={"layer": "PAVEMENT"})
    # a building beside A's second leg: both wingtips clear it (a clearance is measured)
    msp.add_lwpolyline([(115, 80), (135, 80), (135, 110), (115, 110)], close=True, dxfattribs={"layer": "OBSTACLES"})
    return save(folder, doc, "compat.dxf")


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    folder = tmp_path_factory.mktemp("compat")
    drawing = compat_drawing(folder)
    res = invoke("compat", drawing, "--fleet", ",".join(FLEET), "-o", folder / "study",
                 "--fail-on-violation")
    # each aircraft's own run designs and proves its fillets: compat designs none, and
    # its rows must be the same (cli/compat.py NOT_TAKEN)
    singles = {code: dxfturn.run(drawing, code) for code in FLEET}
    return {"folder": folder, "drawing": drawing, "cli": res, "singles": singles,
            "csv": list(csv.DictReader(open(folder / "study.csv", encoding="utf-8"))),
            "json": json.loads((folder / "study.json").read_text(encoding="utf-8"))}


def test_the_command_writes_the_three_files_and_says_so(study):
    res = study["cli"]
    # the B744's violations with --fail-on-violation: exit status 1, as run's; the files are written
    assert res.exit_code == 1, res.output
    for suffix in (".csv", ".json", ".png"):
        assert str(study["folder"] / f"study{suffix}") in res.output
    assert f"results: {len(study['csv'])} computed, 0 bounded" in res.output
    assert "VERDICT: FAIL" in res.output


def test_rows_are_each_aircrafts_own_results(study):
    rows = {(r["aircraft"], r["movement"]): r for r in study["csv"]}
    entries = {(r["aircraft"], m["movement"]): m for r in [None] for m in []}
    entries = {(m["aircraft"], m["movement"]): m for m in study["json"]["movements"]}
    n = 0
    for code, run in study["singles"].items():
        report = run.report()
        for e in report["routes"]:
            key = (code, e["id"])
            row, entry = rows[key], entries[key]
            n += 1
            assert row["verdict"] == entry["verdict"] == e["verdict"]
            assert row["role"] == e["role"]
            assert e["name"] == f"{row['name']} ({code})"
            gear = e["min_gear_edge_margin"]
            assert entry["gear_margin"]["value"] == pytest.approx(gear["value"])
            assert entry["gear_margin"]["required"] == pytest.approx(gear["required"])
            assert float(row["gear_margin"]) == pytest.approx(gear["value"], abs=5e-4)
            clear = e["min_obstacle_clearance"] or {"value": None}
            assert entry["clearance"]["value"] == (None if clear["value"] is None else pytest.approx(clear["value"]))
            places = sorted(p["number"] for p in report["violation_places"] if e["id"] in p["movements"])
            assert entry["places"] == places
            assert row["places"] == " ".join(str(p) for p in places)
            assert row["bounded_by"] == "computed" and entry["bounded_by"] is None
    assert n == len(rows) == len(study["csv"]) == study["json"]["results"]["total"]
    # the singles did design and prove fillets, so the rows are the same with and without them
    assert any(e["fillet_proofs"] for e in study["singles"]["B744"].report()["routes"])
    # the small aircraft passes the tight turn, the big one fails it, with its places
    b = [r for r in study["csv"] if r["elements"] == "taxiway:B"]
    assert {r["aircraft"]: r["verdict"] for r in b} == {"A320": "pass", "B744": "fail"}
    assert all(r["places"] for r in b if r["aircraft"] == "B744")
    assert any(r["clearance"] for r in study["csv"] if r["elements"] == "taxiway:A")


def test_largest_aircraft_per_element(study):
    elements = {e["name"]: e for e in study["json"]["elements"]}
    assert {n: (e["kind"], e["largest"]) for n, e in elements.items()} == {
        "A": ("taxiway", "B744"), "B": ("taxiway", "A320"), "runway 09/27": ("runway", "B744")}
    b = {a["aircraft"]: a for a in elements["B"]["aircraft"]}
    assert b["B744"]["verdict"] == "fail" and b["A320"]["verdict"] == "pass"
    # the critical movement: the one with the smallest margin against its requirement
    worst = min((m for m in study["json"]["movements"] if m["aircraft"] == "B744"
                 and {"kind": "taxiway", "name": "B"} in m["elements"]),
                key=lambda m: m["gear_margin"]["value"] - m["gear_margin"]["required"])
    assert b["B744"]["critical"]["movement"] == worst["movement"]
    assert b["B744"]["critical"]["verdict"] == "fail"
    # the runway's ends: the A320 turns there, the B744 cannot (a finding, noted)
    rwy = {a["aircraft"]: a for a in elements["runway 09/27"]["aircraft"]}
    assert rwy["B744"]["verdict"] == "pass" and any("180-degree" in n for n in rwy["B744"]["notes"])
    assert "B744 fails" in study["cli"].output


def test_ranking_is_code_letter_then_wingspan():
    small = FleetType("X1", "", "E", 70.0, "pass", 0, 0)
    wide = FleetType("X2", "", "D", 75.0, "pass", 0, 0)
    same = FleetType("X3", "", "E", 64.0, "pass", 0, 0)
    assert sorted([small, wide, same], key=rank) == [wide, same, small]


def test_bounded_results_are_counted(study):
    """A result the lead's sharing marks ``bounded_by`` is counted as bounded, not computed."""
    runs = list(study["singles"].values())
    fake = [{entry_id(rr.route, dr.direction): ("A320" if run.settings.aircraft_code == "B744" else None)
             for rr in run.routes for dr in rr.directions} for run in runs]
    m = compat_matrix(dxfturn.pipeline.FleetResult(runs), fake)
    b744 = sum(len(rr.directions) for rr in runs[1].routes)
    assert m.bounded == b744 and m.computed == len(m.rows) - b744
    assert all(r.bounded_by == "A320" for r in m.rows if r.aircraft == "B744")


def test_the_map_is_a_real_image(study):
    png = study["folder"] / "study.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    import matplotlib.image as mpimg

    img = mpimg.imread(png)
    assert img.shape[0] > 1000 and img.shape[1] > 1500
    assert len(np.unique(img.reshape(-1, img.shape[-1])[:, :3].round(2), axis=0)) > 10   # not blank


def test_files_it_did_not_make_are_kept(study, tmp_path):
    other = tmp_path / "mine.csv"
    other.write_text("a,b\n1,2\n", encoding="utf-8")
    res = invoke("compat", study["drawing"], "--fleet", "A320", "-o", tmp_path / "mine")
    assert res.exit_code == 2 and "was not written by dxfturn compat" in res.output
    assert other.read_text(encoding="utf-8") == "a,b\n1,2\n"
    assert csv_is_ours(study["folder"] / "study.csv") and not csv_is_ours(other)
    assert study_paths(tmp_path / "x.csv")["json"] == tmp_path / "x.json"
    assert (study["folder"] / "study.csv").read_text(encoding="utf-8").splitlines()[0] == ",".join(COLUMNS)


@pytest.mark.parametrize("fleet, words", [("A320,NOSUCH", "--fleet A320,NOSUCH"), (" , ", "no aircraft given")])
def test_fleet_errors_say_what_to_do(fleet, words):
    # the fleet is looked up before the drawing is read
    res = invoke("compat", Path(__file__).parents[1] / "samples" / "network.dxf", "--fleet", fleet)
    assert res.exit_code == 2 and words in res.output and "Traceback" not in res.output


def test_fleet_all_is_the_library(monkeypatch):
    every = list_aircraft()
    assert len(compat_cli.fleet_of("all")) == len(every) > 300
    monkeypatch.setattr(compat_cli, "list_aircraft", lambda: [])
    with pytest.raises(DxfturnError, match="library is empty"):
        compat_cli.fleet_of("ALL")


def test_one_aircraft_is_a_matrix_too(study):
    run = study["singles"]["A320"]
    m = compat_matrix(run)
    assert [r.aircraft for r in m.rows] == ["A320"] * sum(len(rr.directions) for rr in run.routes)
    assert m.computed == len(m.rows) and m.bounded == 0
    assert {e.name: e.largest for e in m.elements} == {"A": "A320", "B": "A320", "runway 09/27": "A320"}


def test_the_summary_says_which_smaller_aircraft_do_not_pass():
    """A larger aircraft may pass where a smaller one does not (each makes its own
    movements there): the summary names them beside the largest."""
    from dxfturn.present.compat import CompatMatrix, Element, ElementAircraft, compat_summary

    fleet = (FleetType("S", "small", "C", 30.0, "fail", 1, 0), FleetType("L", "large", "F", 80.0, "pass", 1, 0))
    e = Element("taxiway", "T", (ElementAircraft("S", "fail"), ElementAircraft("L", "pass")), "L")
    text = compat_summary(CompatMatrix("m", fleet, (), (e,), verdict="fail"))
    assert "L (code F)" in text and "smaller not passing: S" in text


def test_a_twin_in_the_fleet_is_bounded_not_computed(tmp_path):
    """MD81 and MD88 have the same analysis data (rules.aircraft.twins): the matrix holds
    both aircraft's rows, the MD88's bounded by the MD81, with the same figures."""
    drawing = compat_drawing(tmp_path)
    res = invoke("compat", drawing, "--fleet", "MD81,MD88", "-o", tmp_path / "twins")
    rows = list(csv.DictReader(open(tmp_path / "twins.csv", encoding="utf-8")))
    md81 = [r for r in rows if r["aircraft"] == "MD81"]
    md88 = [r for r in rows if r["aircraft"] == "MD88"]
    assert md81 and len(md81) == len(md88)
    assert all(r["bounded_by"] == "computed" for r in md81) and all(r["bounded_by"] == "MD81" for r in md88)
    skip = {"aircraft", "bounded_by", "name"}
    assert [{k: v for k, v in r.items() if k not in skip} for r in md88] == \
        [{k: v for k, v in r.items() if k not in skip} for r in md81]
    assert f"results: {len(md81)} computed, {len(md88)} bounded" in res.output


def test_compat_designs_no_fillets_and_says_so_if_asked(tmp_path, study):
    res = invoke("compat", study["drawing"], "--fleet", "A320", "-o", tmp_path / "f", "--fillet", "icao")
    assert res.exit_code == 2 and "--fillet" in res.output


def test_a_fleet_through_the_cache_says_what_it_took_from_it(tmp_path, study):
    store = tmp_path / "store"
    first = invoke("compat", study["drawing"], "--fleet", "A320,B744", "-o", tmp_path / "one", "--cache", store)
    again = invoke("compat", study["drawing"], "--fleet", "A320,B744", "-o", tmp_path / "two", "--cache", store)
    assert "cache: 0 of " in first.output
    n = json.loads((tmp_path / "two.json").read_text(encoding="utf-8"))["fleet"]
    total = sum(t["from_cache"]["movements"] for t in n)
    assert all(t["from_cache"]["reused"] == t["from_cache"]["movements"] for t in n)
    assert f"cache: {total} of {total} movements taken from it" in again.output
    # the same rows as without the store
    rows = list(csv.DictReader(open(tmp_path / "two.csv", encoding="utf-8")))
    assert rows == [r for r in study["csv"] if r["aircraft"] in ("A320", "B744")]


def test_compat_measures_no_curve_figures_and_a_run_the_same_ones(tmp_path, study, monkeypatch):
    """The curves' figures are measured when first read (motion.sweep.CurveInfo): compat reads
    none, so measures none; a run reads them all, lazily, and reports what a run with two
    processes reports, whose workers measure them as each movement is swept."""
    from dxfturn.motion.sweep import Sweep

    calls = []
    real = Sweep._measure_curve
    monkeypatch.setattr(Sweep, "_measure_curve", lambda self, c: calls.append(c.index) or real(self, c))
    invoke("compat", study["drawing"], "--fleet", "A320", "-o", tmp_path / "m")
    assert calls == []
    rows = list(csv.DictReader(open(tmp_path / "m.csv", encoding="utf-8")))
    assert rows == [r for r in study["csv"] if r["aircraft"] == "A320"]
    lazy = dxfturn.run(study["drawing"], "A320").report()
    assert calls
    eager = dxfturn.run(study["drawing"], "A320", jobs=2).report()
    assert [r["curves"] for r in lazy["routes"]] == [r["curves"] for r in eager["routes"]]
    assert any(c["lambda_max"] for r in lazy["routes"] for c in r["curves"])


def test_a_fleet_on_two_processes_measures_the_figures_in_them(study, monkeypatch):
    """A fleet with ``jobs`` analyses each aircraft in a worker process: the curves' figures a
    run's reports read are measured there, not one after the other in this process; compat
    (run_each(figures=False)) measures them nowhere."""
    from dxfturn.motion.sweep import Sweep

    calls = []
    real = Sweep._measure_curve

    def _measure_curve(self, c):
        calls.append(c.index)
        return real(self, c)

    monkeypatch.setattr(Sweep, "_measure_curve", _measure_curve)
    fleet = dxfturn.run(study["drawing"], list(FLEET), jobs=2)
    reports = [r.report() for r in fleet.results]
    assert calls == []          # measured in the workers (their calls are theirs)
    assert [r["curves"] for r in reports[0]["routes"]] == \
        [r["curves"] for r in study["singles"][FLEET[0]].report()["routes"]]
