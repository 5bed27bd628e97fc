"""Issue 21, places: one list of violation places per run (dxfturn.analysis.places), ranked
by severity, that the report, the terminal, the drawing's numbered markers and the
preview all show with the same count, order and numbers."""
import json
import re

import ezdxf
import pytest

from conftest import SHARED, invoke, straight_taxiway
from dxfturn.analysis.places import KIND_ORDER, merged, severity, shortfall, violation_places
from dxfturn.io.preview import sheet as preview_sheet
from dxfturn.model import Violation


def _v(kind, worst, required, x=0.0, part="nose gear", **kw):
    return Violation(kind, part, "", 0.0, 1.0, worst, 0.5, x, 0.0, required, **kw)


def test_severity_is_the_shortfall_as_a_share_of_the_required_value():
    """Metres and degrees compare as shares: 1.0 where the margin is used up."""
    gear = _v("pavement", 0.0, 3.0)                  # a wheel at the edge: the 3 m margin used up
    wing = _v("obstacle", 3.75, 7.5)                 # half the wingtip clearance
    steer = _v("steering", 77.0, 70.0)               # 7 degrees over a 70-degree limit
    assert shortfall(gear) == pytest.approx(3.0) and severity(gear) == pytest.approx(1.0)
    assert severity(wing) == pytest.approx(0.5)
    assert shortfall(steer) == pytest.approx(7.0) and severity(steer) == pytest.approx(0.1)
    # a zero margin divides by LEAST_REQUIRED (1 m), not by zero
    assert severity(_v("pavement", -0.5, 0.0)) == pytest.approx(0.5)
    # a vertical clearance that failed: its own shortfall and required value
    over = _v("obstacle", 2.0, 7.5, clearance="vertical", vertical=1.0, required_vertical=4.0)
    assert shortfall(over) == pytest.approx(3.0) and severity(over) == pytest.approx(0.75)


def test_places_rank_by_severity_then_kind_and_list_their_causes():
    found = [("M1", _v("steering", 77.0, 70.0, x=0.0)),
             ("M2", _v("pavement", 1.5, 3.0, x=10.0)),
             ("M3", _v("obstacle", 3.75, 7.5, x=20.0, part="wingtip")),
             ("M4", _v("pavement", 0.0, 3.0, x=10.2)),            # M2's place, worse
             ("M5", _v("pavement", 1.0, 3.0, x=30.0, severity="warning"))]
    places = violation_places(found, aircraft="A320", roles={"M4": "push-back"})
    assert [p.number for p in places] == [1, 2, 3]
    # M2 and M4 at one place (its worst M4's), then the obstacle before the steering
    assert [p.movements for p in places] == [["M2", "M4"], ["M3"], ["M1"]]
    assert places[0].worst is found[3][1] and places[0].severity == pytest.approx(1.0)
    assert places[0].role == "push-back" and places[0].aircraft == ["A320"] and places[0].parts == ["nose gear"]
    # equal severity: the kind decides (an obstacle, then pavement, then steering)
    tie = violation_places([("S", _v("steering", 77.0, 70.0)), ("P", _v("pavement", 2.7, 3.0, x=5.0))])
    assert [p.kind for p in tie] == ["pavement", "steering"] and KIND_ORDER["obstacle"] < KIND_ORDER["pavement"]
    # a fleet's places in one order, each run keeping its numbers
    other = violation_places([("M9", _v("pavement", -3.0, 3.0, x=50.0))], aircraft="B744")
    fleet = merged([places, other])
    assert [(p.aircraft, p.number) for p in fleet][:2] == [(["B744"], 1), (["A320"], 2)]
    assert places[0].number == 1 and other[0].number == 1


def _numbered_markers(path) -> list[int]:
    """The numbers of the place markers in an output drawing: the texts that are a
    number alone on a violations layer."""
    doc = ezdxf.readfile(path)
    return sorted(int(e.dxf.text) for e in doc.modelspace().query("TEXT")
                  if "VIOL" in e.dxf.layer.upper() and re.fullmatch(r"\d+", e.dxf.text))


def test_routes_without_a_network_have_their_places_everywhere(tmp_path):
    """A run of plain routes (no network): the report lists the places, the terminal
    counts them and the drawing numbers them."""
    src = straight_taxiway(tmp_path / "t.dxf")
    res = invoke(src, "-a", "A320", "--fillet", "none", "--both-directions")
    assert res.exit_code == 0, res.output
    rep = json.loads((tmp_path / "t_dxfturn.json").read_text())
    assert "network" not in rep
    places = rep["violation_places"]
    assert places and [p["number"] for p in places] == list(range(1, len(places) + 1))
    assert f"{len(places)} place{'s' * (len(places) != 1)} with violations, most severe first" in res.output
    assert all(p["aircraft"] == ["A320"] and p["parts"] and p["causes"] for p in places)
    assert _numbered_markers(tmp_path / "t_dxfturn.dxf") == [p["number"] for p in places]


@pytest.fixture(scope="module")
def krakow(tmp_path_factory, request):
    """The A320 default run on Krakow with a preview, the preview's titles recorded."""
    src = SHARED / "data" / "real-airports" / "EPKK_Krakow.dxf"
    if not src.is_file():
        pytest.skip(f"{src} not found: the real-airport test needs ../shared")
    folder = tmp_path_factory.mktemp("places")
    titles = []
    mp = pytest.MonkeyPatch()
    real = preview_sheet.Sheet._title

    def record(self, text):
        real(self, text)
        titles.append(self.title.get_text())

    mp.setattr(preview_sheet.Sheet, "_title", record)
    try:
        res = invoke(src, "-a", "A320", "-o", folder / "k.dxf", "--preview", folder / "k.png",
                     "--preview-pages", "1")
    finally:
        mp.undo()
    assert res.exit_code == 0, res.output
    return res, json.loads((folder / "k.json").read_text()), folder / "k.dxf", titles


def test_krakow_counts_one_list_everywhere(krakow):
    """Report, terminal, preview title and the drawing's numbered markers agree, in the
    order of severity (issue 21: the terminal said 25 on this run, the title 18: the
    preview's page list counted the 7 curves with fillets as places)."""
    res, rep, dxf, titles = krakow
    places = rep["violation_places"]
    n = len(places)
    assert n > 5 and rep["network"]["violation_places"] == places
    assert f"; {n} places with violations" in res.output
    assert f"\n{n} places with violations, most severe first" in res.output
    assert titles and all(f"at {n} places" in t for t in titles)
    shown = [p for p in rep["preview"]["places"] if p["kind"] == "violation"]
    assert [p["number"] for p in shown] == [p["number"] for p in places] == list(range(1, n + 1))
    assert [(p["x"], p["y"]) for p in shown] == [(round(p["x"], 3), round(p["y"], 3)) for p in places]
    more = re.search(r"and (\d+) more violation places", res.output)
    assert more and int(more.group(1)) == n - 1          # one inset page
    assert _numbered_markers(dxf) == list(range(1, n + 1))
    sev = [p["severity"] for p in places]
    assert sev == sorted(sev, reverse=True)
    assert all(p["movements"] and p["aircraft"] == ["A320"] and p["parts"] for p in places)


def test_krakow_drawing_draws_each_shared_line_once(krakow):
    """Issue 21: the network's output was 5.9 times the input (2.56 MB of 430 kB), most
    of it movements' tracks drawn over each other. Each layer's shared ink is drawn once
    (dxfturn.present.ink), which brought it to 3.9 times; the bound below is that
    measurement with a margin, so that a return of the repeats fails here. (The issue's
    goal of 3 times is not met by the default drawing: what is left is each movement's
    own eleven tracks, envelope and snapshots, see the guide's 5.6.)"""
    _, rep, dxf, _ = krakow
    src = SHARED / "data" / "real-airports" / "EPKK_Krakow.dxf"
    assert dxf.stat().st_size <= 4.1 * src.stat().st_size
    doc = ezdxf.readfile(dxf)
    # a layer's envelopes as their union: a hatch per separate area (one per movement,
    # 100 on this layer, before)
    hatches = [e for e in doc.modelspace().query("HATCH") if e.dxf.layer == "DXFTURN-A320-FWD-ENVELOPE"]
    assert 1 <= len(hatches) <= 10
