"""``compat`` at fleet scale: each aircraft's run reduced to the matrix's facts as it is
done (:func:`dxfturn.pipeline.running.run_each`, :func:`dxfturn.present.compat.aircraft_facts`).

The matrix made that way is the matrix of the whole fleet's results kept together
(CSV and JSON the same text), with one aircraft's result alive at a time, a twin's
made from the earlier aircraft's while that one is still held, and the same with
``--jobs``, where the facts may be made in the worker that analysed the aircraft.
"""
from __future__ import annotations

import gc
import os
import weakref

import numpy as np
import pytest

import dxfturn
from dxfturn.io.compat import matrix_csv, matrix_json
from dxfturn.pipeline.running import run_each
from dxfturn.present.compat import aircraft_facts, compat_matrix, matrix_of, outcome
from dxfturn.rules.aircraft.twins import twins

from test_compat import compat_drawing

#: MD88 is MD81's twin (rules.aircraft.twins), not next to it in the fleet.
FLEET = ("A320", "MD81", "B744", "MD88")
OPTIONS = {"fillets": "none", "draw": False}


@pytest.fixture(scope="module")
def drawing(tmp_path_factory):
    return compat_drawing(tmp_path_factory.mktemp("fleet"))


@pytest.fixture(scope="module")
def whole(drawing):
    """The fleet's results kept together, as compat kept them before."""
    return dxfturn.run(drawing, list(FLEET), **OPTIONS)


def _texts(matrix, drawing):
    paths = {"csv": drawing.with_suffix(".csv"), "json": drawing.with_suffix(".json"),
             "png": drawing.with_suffix(".png")}
    return matrix_csv(matrix), matrix_json(matrix, drawing, paths)


def _keeper(order: list):
    """A ``keep`` that checks, at each aircraft, that no result handed on before is
    alive but the one this aircraft is the twin of (its results are copied from it)."""
    same = twins([dxfturn.rules.aircraft.find_aircraft(c) for c in FLEET])
    seen: list = []          # (index, weak reference to its result)

    def keep(n, result):
        gc.collect()
        alive = [m for m, ref in seen if ref() is not None]
        assert alive in ([], [same[n]]), (n, alive)
        seen.append((n, weakref.ref(result)))
        order.append(n)
        return aircraft_facts(result, first=n == 0)
    return keep


def test_the_fleet_is_reduced_as_it_goes_and_one_result_is_alive_at_a_time(drawing, whole):
    order: list = []
    facts = run_each(drawing, list(FLEET), _keeper(order), **OPTIONS)
    assert order == [0, 1, 3, 2]        # the twin right after its aircraft
    streamed, kept = matrix_of(facts), compat_matrix(whole)
    assert _texts(streamed, drawing) == _texts(kept, drawing)
    assert streamed.rows == kept.rows and streamed.fleet == kept.fleet
    for a, b in zip(streamed.elements, kept.elements, strict=True):
        assert (a.kind, a.name, a.aircraft, a.largest, a.point) == (b.kind, b.name, b.aircraft, b.largest, b.point)
        assert len(a.lines) == len(b.lines) and all(np.array_equal(x, y) for x, y in zip(a.lines, b.lines))
    assert [r.bounded_by for r in streamed.rows if r.aircraft == "MD88"] == ["MD81"] * streamed.fleet[3].bounded
    # what the exit status reads is the fleet result's
    o = outcome(facts)
    assert (o.failed, list(o.incomplete), list(o.caveats)) == (whole.failed, whole.incomplete, whole.caveats)


def test_with_jobs_the_matrix_is_the_same(drawing, whole):
    order: list = []
    facts = run_each(drawing, list(FLEET), _keeper(order), jobs=2, **OPTIONS)
    assert order == [2, 0, 1, 3]        # the largest first (B744, A320, MD81), the twin right after its aircraft
    assert _texts(matrix_of(facts), drawing) == _texts(compat_matrix(whole), drawing)


def test_kept_in_the_workers_the_matrix_is_the_same(drawing, whole):
    """With ``keep_in_workers`` each aircraft's facts are made in the worker process that
    analysed it, its twin's too, and only they come back: the same matrix."""
    def keep(n, result):
        return os.getpid(), aircraft_facts(result, first=n == 0)

    made = run_each(drawing, list(FLEET), keep, jobs=2, keep_in_workers=True, **OPTIONS)
    assert os.getpid() not in {pid for pid, _ in made}
    assert _texts(matrix_of([f for _, f in made]), drawing) == _texts(compat_matrix(whole), drawing)


def test_one_aircraft_keeps_its_own_outcome(drawing):
    run = dxfturn.run(drawing, "B744", **OPTIONS)
    (facts,) = run_each(drawing, "B744", lambda n, r: aircraft_facts(r, first=True), **OPTIONS)
    o = outcome([facts])
    assert (o.failed, list(o.incomplete), list(o.caveats)) == (run.failed, run.incomplete, run.caveats)
    assert _texts(matrix_of([facts]), drawing) == _texts(compat_matrix(run), drawing)


def test_the_map_is_the_first_aircrafts_for_all(whole):
    """The map's geometry is taken from the first aircraft: every aircraft's network has
    the edges the reading made, and every stand listing lists every stand read."""
    first = whole.results[0]
    for r in whole.results[1:]:
        assert r.network.edges is first.network.edges
        assert [st.stand for st in r.stands] == [st.stand for st in first.stands]
    facts = [aircraft_facts(r, first=n == 0) for n, r in enumerate(whole.results)]
    assert facts[0].lines and all(not f.lines and f.underlay is None for f in facts[1:])
