"""The parts a run leaves out, typed (``Result.left_out``), and ``compat`` reading them.

Each record is the run's own reason (``Result.not_analysed``, one for one, in order)
with what it concerns as data: a corner's edges, the first and last edges of the
movements whose path cannot be joined, the stand of a push-back or taxi-out not made, a
stand no movement is made at. The matrix reads them instead of finding edge ids and
stand names in the words; on these drawings it finds what the words gave (the rule the
matrix followed before, kept here as the reference).
"""
from __future__ import annotations

import re

import ezdxf
import pytest

import dxfturn
from dxfturn.model import LEFT_OUT_CODES, LeftOut
from dxfturn.present.compat import _kind, _left_out, _runway_layers, compat_matrix
from dxfturn.rules.aircraft import find_aircraft

from conftest import new_drawing, nose_in_stand, save
from test_compat import compat_drawing


def _tee(folder, stub: float = 20.0):
    """A taxiway with a 90-degree side line ``stub`` m long and no arc: an A320's
    corner does not fit at the junction (tests/test_joints.py's tee)."""
    doc, msp = new_drawing()
    msp.add_lwpolyline([(0, 0), (400, 0)], dxfattribs={"layer": "TWY_CL"})
    msp.add_lwpolyline([(200, 0), (200, stub)], dxfattribs={"layer": "TWY_CL"})
    msp.add_lwpolyline([(-500, -500), (900, -500), (900, 500), (-500, 500)], close=True,
                       dxfattribs={"layer": "PAVEMENT"})
    return save(folder, doc, "tee.dxf")


def _stands(folder):
    """The nose-in stand of tests/test_pushback.py with a drawn push-back line no tug can
    turn (its push-back is not made), and a stand far from every centerline without a
    heading (no movement is made there)."""
    d = find_aircraft("A320").datum_length("cockpit")
    doc = ezdxf.readfile(nose_in_stand(folder, name="base.dxf"))
    doc.layers.add("PUSHBACK")
    msp = doc.modelspace()
    msp.add_lwpolyline([(0, 60 - d), (0, 60 - d - 0.7), (100, 60 - d - 0.7)], dxfattribs={"layer": "PUSHBACK"})
    p = msp.add_point((250, 200), dxfattribs={"layer": "STANDS"})
    p.set_xdata("AIRPORT_SRC", [(1000, "name=Stand 9")])
    path = folder / "stands.dxf"
    doc.saveas(path)
    return path


#: How the matrix found the edges in the run's words before the record (the reference).
_EDGES = re.compile(r"\b(E\d+) (?:->|\.\.\.) (E\d+)\b")


def _by_words(run) -> dict:
    """(kind, name) -> reasons, found in the words as the matrix did before."""
    out: dict = {}
    net, runway = run.network, _runway_layers(run)
    stands = [st.stand.name for st in run.stands]
    for reason in run.not_analysed:
        found = set()
        if net is not None:
            for m in _EDGES.finditer(reason):
                found |= {(_kind(net.edges[e].layer, runway), net.edges[e].name) for e in m.groups()
                          if e in net.edges and net.edges[e].name}
        found |= {("stand", n) for n in stands if re.search(rf"\bstand {re.escape(n)}(?![\w])", reason)}
        for el in found:
            out.setdefault(el, []).append(reason)
    return out


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("left_out")
    kw = {"fillets": "none", "draw": False}
    return {"tee": dxfturn.run(_tee(folder), "A320", no_obstacles=True, **kw),
            "stands": dxfturn.run(_stands(folder), "A320", **kw),
            "compat": dxfturn.run(compat_drawing(folder), "B744", **kw)}


@pytest.mark.parametrize("name", ["tee", "stands", "compat"])
def test_each_reason_left_out_has_its_record(runs, name):
    run = runs[name]
    assert all(isinstance(w, LeftOut) and w.code in LEFT_OUT_CODES for w in run.left_out)
    assert [w.reason for w in run.left_out] == run.not_analysed
    # the report is the run's as before: the records add no key
    assert "left_out" not in run.report()


def test_a_corner_left_out_names_its_edges(runs):
    run = runs["tee"]
    corners = [w for w in run.left_out if w.code == "corner"]
    assert corners and all(len(w.edges) == 2 and all(e in run.network.edges for e in w.edges) for w in corners)
    for w in corners:
        a, b = w.edges
        assert f"{a} -> {b}" in w.reason


def test_stand_parts_left_out_name_their_stand(runs):
    run = runs["stands"]
    codes = {w.code: w for w in run.left_out}
    assert codes["push-back"].stands == ("Stand 5",)
    assert "push-back from stand Stand 5 not analysed" in codes["push-back"].reason
    assert codes["stand"].stands == ("Stand 9",)
    # every push-back or taxi-out left out at a stand read names it (at_stands words only)
    assert all(w.stands for w in run.left_out if w.code in ("push-back", "taxi-out"))


@pytest.mark.parametrize("name", ["tee", "stands", "compat"])
def test_the_matrix_finds_what_the_words_gave(runs, name):
    run = runs[name]
    assert _left_out(run) == _by_words(run)
    if name != "compat":
        assert _left_out(run), "these drawings leave parts out"
    # and it marks those elements incomplete for the aircraft, never a pass
    m = compat_matrix(run)
    for e in m.elements:
        if (e.kind, e.name) in _left_out(run):
            assert e.aircraft[0].verdict != "pass" and e.largest is None


def test_a_path_record_holds_every_movement_its_reason_counts():
    """The reason names the first three movements whose path cannot be joined; the record
    holds the first and last edges of every one."""
    from types import SimpleNamespace

    import numpy as np

    from dxfturn.pipeline.running import corner_left_out

    kinks = [(0, f"E{2 * i + 1}", f"E{2 * i + 2}", 0.0, "the gap cannot be bridged") for i in range(5)]
    net = SimpleNamespace(kinks=kinks, radius=30.0, nodes={})
    drawing = SimpleNamespace(metres_per_unit=1.0, units="m", to_drawing=lambda xy: np.asarray(xy))
    (w,) = corner_left_out(net, drawing, "a test")
    assert w.code == "path" and w.edges == tuple(f"E{i}" for i in range(1, 11))
    assert w.reason == "5 movement(s) (E1 ... E2, E3 ... E4, E5 ... E6, ...) not analysed: the gap cannot be bridged"


def test_every_movement_a_path_leaves_out_makes_its_elements_incomplete():
    """A path's reason names its first three movements, but every movement it leaves out
    makes the elements it crosses incomplete (a pass there would not be earned)."""
    from types import SimpleNamespace

    edges = {f"E{i}": SimpleNamespace(layer="TWY_CL", name=f"T{i}") for i in range(1, 11)}
    part = LeftOut("path", "5 movement(s) (...) not analysed: why", edges=tuple(edges))
    run = SimpleNamespace(network=SimpleNamespace(edges=edges), left_out=(part,), stands=[],
                          template=SimpleNamespace(context_layers=lambda kind: ()))
    assert set(_left_out(run)) == {("taxiway", f"T{i}") for i in range(1, 11)}
