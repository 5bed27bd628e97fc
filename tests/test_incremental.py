"""Incremental re-checks (issue 22, deliverable 4): a run through the cache of movement
results (:mod:`dxfturn.pipeline.cache`) re-analyses only the movements whose inputs
changed, and its report and drawing are those of a full run."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import ezdxf
import pytest

from conftest import REPO, invoke
from dxfturn import pipeline
from dxfturn.pipeline.store import MAGIC, store_digest

NETWORK = REPO / "samples" / "network.dxf"
#: Buildings beside the sample network: west and east on the main taxiway, north on the
#: side taxiway (x0, y0, x1, y1), each about 30 m from its centerline.
BUILDINGS = [(-335.0, 30.0, -320.0, 42.0), (320.0, -42.0, 335.0, -30.0), (95.0, 300.0, 110.0, 312.0)]


def network_with_buildings(path: Path, shift: float = 0.0) -> Path:
    """The sample network with :data:`BUILDINGS`, the first moved ``shift`` m along x."""
    doc = ezdxf.readfile(NETWORK)
    msp = doc.modelspace()
    for n, (x0, y0, x1, y1) in enumerate(BUILDINGS):
        dx = shift if n == 0 else 0.0
        msp.add_lwpolyline([(x0 + dx, y0), (x1 + dx, y0), (x1 + dx, y1), (x0 + dx, y1)], close=True,
                           dxfattribs={"layer": "OBSTACLES"})
    doc.saveas(path)
    return path


def same_report(a: dict, b: dict, path: str = "") -> list[str]:
    """Where two reports differ, key by key; only the time each report was made
    (``created``, to the second: two reports made a moment apart may straddle a second)
    is left out. The cache's own entry is added by ``check`` only."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = [f"{path}.{k}: only in one" for k in set(a) ^ set(b)]
        for k in (set(a) & set(b)) - ({"created"} if not path else set()):
            out += same_report(a[k], b[k], f"{path}.{k}")
        return out
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{path}: {len(a)} against {len(b)} entries"]
        return [d for n, (x, y) in enumerate(zip(a, b)) for d in same_report(x, y, f"{path}[{n}]")]
    return [] if a == b else [f"{path}: {a!r} against {b!r}"]


@pytest.fixture(scope="module")
def moved(tmp_path_factory):
    """Expected results saved with the cache, one building moved 3 m, checked through the
    cache and in full."""
    tmp = tmp_path_factory.mktemp("incremental")
    before, after = network_with_buildings(tmp / "before.dxf"), network_with_buildings(tmp / "after.dxf", 3.0)
    cache = tmp / "E.cache"
    saved = pipeline.run(before, "A320", cache=cache)
    again = pipeline.run(after, "A320", cache=cache)
    full = pipeline.run(after, "A320")
    return saved, again, full


def test_moving_a_building_reanalyses_only_the_movements_near_it(moved):
    saved, again, full = moved
    assert saved.cache_stats.analysed == saved.cache_stats.total == len(full.routes)
    stats = again.cache_stats
    assert 0 < stats.analysed < stats.total, stats.line()
    assert stats.reused == stats.total - stats.analysed and not stats.warnings
    # only a building moved: the movements re-analysed are those whose windows hold it,
    # before or after, and only for their obstacles (their fillets and proofs are made
    # from the sweeps and the pavement, which did not change)
    assert stats.obstacles_only == stats.analysed
    assert (f"re-analysed {stats.analysed} of {stats.total} movements ({stats.analysed} for their obstacles only); "
            f"{stats.reused} from the cache") in stats.line()
    assert full.obstacles and len(full.curve_groups) == len(again.curve_groups)
    assert any(r.proofs for r in again.routes), "no proved fillet in the sample: the graft is not tested"


def test_moved_pavement_is_analysed_in_full(tmp_path):
    """A changed pavement edge is no obstacle-only change: its clusters are analysed again
    with their fillets, and the result is the full run's."""
    import ezdxf

    before = network_with_buildings(tmp_path / "before.dxf")
    cache = tmp_path / "E.cache"
    pipeline.run(before, "A320", cache=cache)
    doc = ezdxf.readfile(before)
    paved = [e for e in doc.modelspace() if e.dxf.layer == "PAVEMENT"]
    paved[0].translate(0.5, 0.0, 0.0)
    after = tmp_path / "after.dxf"
    doc.saveas(after)
    again = pipeline.run(after, "A320", cache=cache)
    stats = again.cache_stats
    assert stats.analysed > stats.obstacles_only == 0, stats.line()
    assert same_report(pipeline.run(after, "A320").report(), again.report()) == []


def test_the_incremental_result_is_the_full_runs(moved):
    _, again, full = moved
    assert same_report(full.report(), again.report()) == []
    # the drawing too: every feature the same, to the bit
    assert store_digest(full.features) == store_digest(again.features)
    assert [r.route is f for r, f in zip(again.routes, again.found)] == [True] * len(again.found)


def test_a_changed_aircraft_or_option_invalidates_everything(tmp_path):
    drawing = network_with_buildings(tmp_path / "n.dxf")
    cache = tmp_path / "c"
    first = pipeline.run(drawing, "A320", cache=cache, fillets="none")
    assert first.cache_stats.analysed == first.cache_stats.total
    same = pipeline.run(drawing, "A320", cache=cache, fillets="none", draw=False)
    assert same.cache_stats.reused == same.cache_stats.total and same.cache_stats.analysed == 0
    # a check without -o draws nothing, and its report is the same
    assert same.features == [] and first.features
    assert same_report(first.report(), same.report()) == []
    other = pipeline.run(drawing, "B738", cache=cache, fillets="none")
    assert other.cache_stats.analysed == other.cache_stats.total
    margin = pipeline.run(drawing, "A320", cache=cache, fillets="none", margin=5.0)
    assert margin.cache_stats.analysed == margin.cache_stats.total
    assert same_report(pipeline.run(drawing, "A320", fillets="none", margin=5.0).report(), margin.report()) == []
    # what only draws changes no key
    drawn = pipeline.run(drawing, "A320", cache=cache, fillets="none", snapshot_every=20.0)
    assert drawn.cache_stats.reused == drawn.cache_stats.total


def test_a_corrupt_or_foreign_cache_file_is_ignored_with_a_warning(tmp_path):
    drawing = network_with_buildings(tmp_path / "n.dxf")
    cache = tmp_path / "c"
    pipeline.run(drawing, "A320", cache=cache, fillets="none")
    files = sorted(cache.glob("cluster-*.pickle"))
    assert files
    files[0].write_bytes(files[0].read_bytes()[:-20] + b"x" * 20)       # damaged
    if len(files) > 1:
        blob = files[1].read_bytes()
        files[1].write_bytes(blob.replace(MAGIC, b"dxfturn-cache 9 " + MAGIC.split(b" ", 2)[2], 1))   # another format
    res = pipeline.run(drawing, "A320", cache=cache, fillets="none")
    assert any("checksum" in w for w in res.cache_stats.warnings)
    assert len(files) == 1 or any("another dxfturn version" in w for w in res.cache_stats.warnings)
    assert 0 < res.cache_stats.analysed
    assert same_report(pipeline.run(drawing, "A320", fillets="none").report(), res.report()) == []
    # rewritten: the next run takes everything from it
    assert pipeline.run(drawing, "A320", cache=cache, fillets="none").cache_stats.analysed == 0


def test_pieces_are_cached_one_by_one(tmp_path):
    drawing = network_with_buildings(tmp_path / "n.dxf")
    cache = tmp_path / "c"
    a = pipeline.run(drawing, "A320", cache=cache, fillets="none", network=False)
    b = pipeline.run(drawing, "A320", cache=cache, fillets="none", network=False)
    assert a.cache_stats.analysed == a.cache_stats.total == len(a.routes)
    assert b.cache_stats.reused == b.cache_stats.total
    assert same_report(a.report(), b.report()) == []


def test_check_says_what_was_reused(tmp_path):
    before = network_with_buildings(tmp_path / "before.dxf")
    after = network_with_buildings(tmp_path / "after.dxf", 3.0)
    expect = tmp_path / "E.json"
    res = invoke("run", before, "-a", "A320", "--fillet", "none", "-q", "-o", tmp_path / "out.dxf",
                 "--save-expected", expect)
    assert res.exit_code == 0, res.output
    assert (tmp_path / "E.cache").is_dir() and "cache" not in json.loads(expect.read_text())["inputs"]["options"]
    report = tmp_path / "check.json"
    res = invoke("check", after, "--expect", expect, "-q", "--report", report)
    line = next(x for x in res.output.splitlines() if x.startswith("re-analysed "))
    rep = json.loads(report.read_text())
    assert rep["cache"]["analysed"] < rep["cache"]["movements"] and rep["cache"]["summary"] == line
    assert line.endswith("from the cache (inputs unchanged)")
    # --no-cache analyses everything and says nothing of a cache
    res = invoke("check", after, "--expect", expect, "-q", "--no-cache")
    assert "re-analysed" not in res.output and "from the cache" not in res.output
    # without the store beside the file, check makes none
    shutil.rmtree(tmp_path / "E.cache")
    invoke("check", before, "--expect", expect, "-q")
    assert not (tmp_path / "E.cache").exists()


def test_the_movements_are_kept_too_and_remade_when_what_they_read_changes(tmp_path, monkeypatch):
    """An unchanged check takes the movements from the store as well (pipeline.running.
    _network_movements not called); a damaged file of them is ignored with a warning and
    they are made again; the result is always the full run's."""
    from dxfturn.pipeline import running
    calls = []
    real = running._network_movements
    monkeypatch.setattr(running, "_network_movements", lambda *a: calls.append(1) or real(*a))
    drawing = network_with_buildings(tmp_path / "n.dxf")
    cache = tmp_path / "c"
    first = pipeline.run(drawing, "A320", cache=cache, fillets="none")
    assert len(calls) == 1
    kept = sorted(cache.glob("movements-*.pickle"))
    assert len(kept) == 1
    again = pipeline.run(drawing, "A320", cache=cache, fillets="none", snapshot_every=20.0)
    assert len(calls) == 1 and again.cache_stats.analysed == 0
    assert same_report(first.report(), again.report()) == []
    # another aircraft, or an option a movement reads, makes them again under its own key
    pipeline.run(drawing, "A320", cache=cache, fillets="none", max_kink=5.0)
    assert len(calls) == 2 and len(list(cache.glob("movements-*.pickle"))) == 2
    kept[0].write_bytes(kept[0].read_bytes()[:-20] + b"x" * 20)
    damaged = pipeline.run(drawing, "A320", cache=cache, fillets="none")
    assert len(calls) == 3
    assert any("movements-" in w and "checksum" in w for w in damaged.cache_stats.warnings)
    assert same_report(first.report(), damaged.report()) == []


def test_the_keys_are_the_same_in_every_process(tmp_path):
    """Keys are made of canonical forms only: two processes with other string hashes
    (PYTHONHASHSEED, which orders sets) keep one file of movements, and the second takes
    everything from the store."""
    import os
    import subprocess
    import sys
    drawing = network_with_buildings(tmp_path / "n.dxf")
    cache = tmp_path / "c"
    code = ("import sys; from dxfturn import pipeline; r = pipeline.run(sys.argv[1], 'A320', cache=sys.argv[2], "
            "fillets='none', draw=False); print(r.cache_stats.analysed)")
    said = []
    for seed in ("1", "5"):      # two orders of the template's runway layers (a set)
        env = {**os.environ, "PYTHONHASHSEED": seed, "PYTHONPATH": str(REPO)}
        done = subprocess.run([sys.executable, "-c", code, str(drawing), str(cache)], env=env, capture_output=True,
                              text=True, check=True)
        said.append(int(done.stdout.split()[-1]))
    assert said[0] > 0 and said[1] == 0
    assert len(list(cache.glob("movements-*.pickle"))) == 1


def test_the_pavement_windows_are_kept_and_found_again(tmp_path, monkeypatch):
    """The query of the pavement's edges within each movement's window is kept in the
    store under the digest of what it reads: a re-check of the same pavement and movements
    (only a building moved) finds it there and asks the tree only for the obstacles; a
    moved pavement edge keys a new one. The results are the full run's (tests above)."""
    from dxfturn.pipeline import cache as cache_module

    asked = []
    near = cache_module.Windows._near
    monkeypatch.setattr(cache_module.Windows, "_near",
                        staticmethod(lambda tree, lines, distance: asked.append(tree) or near(tree, lines, distance)))
    before, after = network_with_buildings(tmp_path / "before.dxf"), network_with_buildings(tmp_path / "after.dxf", 3.0)
    cache = tmp_path / "E.cache"
    pipeline.run(before, "A320", cache=cache)
    assert len(asked) == 2 and len(list(cache.glob("windows-*.pickle"))) == 1
    asked.clear()
    pipeline.run(after, "A320", cache=cache)
    assert len(asked) == 1 and len(list(cache.glob("windows-*.pickle"))) == 1
    doc = ezdxf.readfile(after)
    next(e for e in doc.modelspace() if e.dxf.layer == "PAVEMENT").translate(0.5, 0.0, 0.0)
    doc.saveas(tmp_path / "paved.dxf")
    pipeline.run(tmp_path / "paved.dxf", "A320", cache=cache)
    assert len(list(cache.glob("windows-*.pickle"))) == 2


def test_a_stored_result_holds_no_route_and_no_global_settings(tmp_path):
    """What a re-check puts back into a stored result (this run's route, the settings'
    GLOBAL_FIELDS) is not stored: it would be loaded only to be replaced. The results
    loaded are the full run's (:func:`test_the_incremental_result_is_the_full_runs`)."""
    from dxfturn.pipeline.cache import GLOBAL_FIELDS
    from dxfturn.pipeline.store import CacheStats, Store

    cache = tmp_path / "E.cache"
    pipeline.run(network_with_buildings(tmp_path / "a.dxf"), "A320", cache=cache)
    store = Store(cache, CacheStats())
    stored = [r for p in cache.glob("cluster-*.pickle") for r in store.load(p.stem)]
    assert stored and all(r.route is None for r in stored)
    assert all(getattr(r.settings, f) is None for r in stored for f in GLOBAL_FIELDS)


def test_the_collector_is_as_it_was_after_a_run_and_a_load():
    """A run raises the collector's first threshold and puts it back, once however many
    runs overlap; a store file's load turns the collector off and on again only if it
    was on."""
    import gc

    from dxfturn.collector import FACTOR, fewer_collections, no_collection

    before = gc.get_threshold()
    with fewer_collections():
        assert gc.get_threshold() == (before[0] * FACTOR, *before[1:])
        with fewer_collections():         # a run inside a run, or in another thread: raised once
            assert gc.get_threshold() == (before[0] * FACTOR, *before[1:])
        assert gc.get_threshold() == (before[0] * FACTOR, *before[1:])
    assert gc.get_threshold() == before
    for enabled in (True, False):
        (gc.enable if enabled else gc.disable)()
        try:
            with no_collection():
                assert not gc.isenabled()
            assert gc.isenabled() is enabled
        finally:
            gc.enable()
