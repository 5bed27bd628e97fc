"""``dxfturn study``: many drawings and fleets on a Dask cluster, with the results of serial runs.

The study file's refusals need no Dask; the runs on a cluster skip without it. The
cluster runs are kept few and small (two sample drawings, two aircraft, ``--fillet
none``): starting worker processes is most of their time.
"""
from __future__ import annotations

import json
import multiprocessing
import shutil
from pathlib import Path

import pytest

import dxfturn
from dxfturn.errors import DxfturnError
from dxfturn.pipeline.options import Options
from dxfturn.pipeline import study as study_module
from dxfturn.pipeline.study import STUDY_JSON, Study, check_study_outputs, run_study
from dxfturn.rules.aircraft.library import list_aircraft

from conftest import REPO, invoke

#: What may differ between a report written by a study and one of a serial run: when,
#: and where the output was written.
LEGITIMATELY_DIFFERENT = {"created", "output"}


def _write_study(folder: Path, text: str, drawings: tuple[str, ...] = ("turn90_metric", "junction")) -> Path:
    for name in drawings:
        shutil.copy(REPO / "samples" / f"{name}.dxf", folder / f"{name}.dxf")
    (folder / "broken.dxf").write_text("0\nSECTION\n2\nHEADER\nthis is not a drawing\n", encoding="utf-8")
    path = folder / "study.toml"
    path.write_text(text, encoding="utf-8")
    return path


SMALL_STUDY = """
name = "two samples"
[defaults]
fleet = ["A320", "B738"]
options = { fillets = "none" }

[[drawings]]
path = "turn90_metric.dxf"

[[drawings]]
path = "junction.dxf"
options = { envelope = false, centerline_layers = "TWY_CL" }

[[drawings]]
path = "broken.dxf"
fleet = ["A320"]
"""


def _differences(a: object, b: object, where: str = "") -> list[str]:
    """Every key path at which two reports differ (those in LEGITIMATELY_DIFFERENT left out)."""
    if isinstance(a, dict) and isinstance(b, dict):
        keys = sorted(set(a) | set(b))
        return [d for k in keys if k not in LEGITIMATELY_DIFFERENT
                for d in (_differences(a[k], b[k], f"{where}.{k}") if k in a and k in b else [f"{where}.{k} missing"])]
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{where}: {len(a)} items vs {len(b)}"]
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in _differences(x, y, f"{where}[{i}]")]
    return [] if a == b else [f"{where}: {a!r} vs {b!r}"]


# -- the study file ------------------------------------------------------------------------


def test_a_study_file_is_read_with_its_defaults_and_paths(tmp_path):
    study = Study.load(_write_study(tmp_path, SMALL_STUDY))
    assert study.name == "two samples"
    assert [d.name for d in study.drawings] == ["turn90_metric", "junction", "broken"]
    assert study.drawings[0].path == (tmp_path / "turn90_metric.dxf").resolve()
    assert study.drawings[0].fleet == ("A320", "B738") and study.drawings[2].fleet == ("A320",)
    assert study.drawings[0].options == Options(fillets="none")
    assert study.drawings[1].options == Options(fillets="none", envelope=False, centerline_layers=("TWY_CL",))
    tasks = study.tasks(tmp_path / "out")
    assert [(t.drawing, t.aircraft) for t in tasks] == [("turn90_metric", "A320"), ("turn90_metric", "B738"),
                                                        ("junction", "A320"), ("junction", "B738"),
                                                        ("broken", "A320")]
    assert tasks[0].output.name == "turn90_metric_A320.dxf" and tasks[0].report.name == "turn90_metric_A320.json"


def test_a_fleet_file_and_all(tmp_path):
    (tmp_path / "fleet.toml").write_text('aircraft = ["A388", "B744"]\n', encoding="utf-8")
    study = Study.load(_write_study(tmp_path, '[[drawings]]\npath = "junction.dxf"\nfleet = "fleet.toml"\n'
                                              '[[drawings]]\npath = "turn90_metric.dxf"\nfleet = "all"\n'))
    assert study.drawings[0].fleet == ("A388", "B744")
    assert study.drawings[1].fleet == tuple(a.code for a in list_aircraft()) and len(study.drawings[1].fleet) > 300


@pytest.mark.parametrize("text, words", [
    ('[[drawings]]\npath = "junction.dxf"\nfleet = ["A320"]\noptions = { fillet = "none" }\n',
     ["unknown option(s) fillet", "did you mean fillets", "dxfturn/pipeline/options.py"]),
    ('[[drawings]]\npath = "junction.dxf"\nfleet = ["A320"]\noptions = { jobs = 2 }\n',
     ["`jobs` is not a study option", "--workers"]),
    ('[[drawings]]\npath = "junction.dxf"\nfleets = ["A320"]\n', ["unknown key(s) fleets", "did you mean fleet"]),
    ('[[drawings]]\npath = "junction.dxf"\n', ["no fleet", "[defaults]"]),
    ('[[drawings]]\npath = "junction.dxf"\nfleet = ["A320"]\noptions = { step = -1 }\n', ["drawing 1", "--step"]),
    ('[[drawings]]\npath = "junction.dxf"\nfleet = ["A320"]\n[[drawings]]\npath = "junction.dxf"\nfleet = ["B738"]\n',
     ["junction", "`name` of its own"]),
    ('[[drawings]]\npath = "junction.dxf"\nfleet = ["A320", "A320"]\n', ["A320 given twice"]),
    ('[[drawings]]\npath = "junction.dxf"\nfleet = "missing.toml"\n', ["fleet file missing.toml not found"]),
    ('[[drawings]]\npath = "junction.dxf"\nfleet = ["A320"]\noptions = { heights = "no" }\n', ["`heights` is true or false"]),
    ('[[drawings]]\npath = "junction.dxf"\nfleet = ["A320"]\noptions = { from_point = "1,2" }\n', ["`from_point` is a point"]),
    ('name = "x"\n', ["list the drawings"]),
    ('[[drawings]\n', ["not valid TOML"]),
])
def test_a_study_file_that_cannot_be_meant_is_refused_saying_what_to_do(tmp_path, text, words):
    with pytest.raises(DxfturnError) as err:
        Study.load(_write_study(tmp_path, text))
    for w in words:
        assert w in str(err.value)


def test_no_result_is_written_over_an_input_or_a_foreign_file(tmp_path):
    path = _write_study(tmp_path, '[[drawings]]\npath = "junction.dxf"\nfleet = ["A320"]\nname = "x"\n')
    study = Study.load(path)
    shutil.copy(tmp_path / "junction.dxf", tmp_path / "x_A320.dxf")     # a drawing dxfturn did not write
    with pytest.raises(DxfturnError, match="not written by dxfturn"):
        check_study_outputs(study, study.tasks(tmp_path), tmp_path)
    study = Study.load(_write_study(tmp_path, '[[drawings]]\npath = "junction.dxf"\nfleet = ["A320"]\nname = "x"\n'
                                              '[[drawings]]\npath = "x_A320.dxf"\nfleet = ["A320"]\n'))
    with pytest.raises(DxfturnError, match="would be written over an input of the study"):
        check_study_outputs(study, study.tasks(tmp_path), tmp_path)
    check_study_outputs(study, study.tasks(tmp_path / "out"), tmp_path / "out")


# -- on a cluster --------------------------------------------------------------------------


@pytest.fixture
def dask_distributed():
    return pytest.importorskip("dask.distributed", reason="dxfturn study runs on Dask: pip install 'dxfturn[study]'")


def test_a_study_on_a_local_cluster_gives_the_serial_runs_reports(tmp_path, dask_distributed):
    """Each drawing and aircraft on a LocalCluster of two processes (one thread each),
    its report key by key that of a serial ``dxfturn.run`` and ``write``; the broken
    drawing is reported and the others complete."""
    study = Study.load(_write_study(tmp_path, SMALL_STUDY))
    seen = []
    result = run_study(study, tmp_path / "out", workers=2, progress=lambda r, n, total: seen.append((n, total)),
                       keep_reports=True)
    assert multiprocessing.active_children() == [], "the local cluster's processes are left running"
    assert seen == [(n, 5) for n in range(1, 6)]
    assert result.cluster == "local cluster of 2 workers"
    assert [r.verdict for r in result.results[:4]] == ["pass"] * 4
    broken = result.results[4]
    assert broken.verdict == "error" and "not a readable DXF file" in broken.error and not broken.internal
    serial_dir = tmp_path / "serial"
    serial_dir.mkdir()
    for r in result.results[:4]:
        t = r.task
        serial = dxfturn.run(t.source, t.aircraft, t.options)
        rep = dxfturn.write(serial, serial_dir / t.output.name, serial_dir / t.report.name)
        assert _differences(r.report, rep) == [], f"{t.drawing} {t.aircraft}"
        assert json.loads(t.report.read_text(encoding="utf-8")) == r.report
        assert t.output.is_file()
    entry = json.loads((tmp_path / "out" / STUDY_JSON).read_text(encoding="utf-8"))
    assert entry["totals"] == {"tasks": 5, "pass": 4, "fail": 0, "incomplete": 0, "error": 1, "violations": 0}
    assert entry["results"][1]["counts"]["routes"] == 1 and entry["results"][1]["report"] == str(
        result.results[1].task.report)
    assert entry["results"][4]["error"] == broken.error and "counts" not in entry["results"][4]


@pytest.fixture
def cluster(dask_distributed):
    """A cluster the user already runs, as far as the study knows: one in-process worker."""
    with dask_distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                       dashboard_address=None) as c:
        yield c


def test_the_command_on_a_running_scheduler_reports_the_broken_drawing_and_goes_on(tmp_path, cluster):
    path = _write_study(tmp_path, '[defaults]\noptions = { fillets = "none" }\n'
                                  '[[drawings]]\npath = "turn90_metric.dxf"\nfleet = "B738,XX99"\n'
                                  '[[drawings]]\npath = "broken.dxf"\nfleet = ["A320"]\n', drawings=("turn90_metric",))
    res = invoke("study", path, "--scheduler", cluster.scheduler_address, "-o", tmp_path / "results")
    assert res.exit_code == 2, res.output
    assert "Traceback" not in res.output
    assert "turn90_metric  B738      PASS" in res.output
    assert "error: turn90_metric XX99: no aircraft 'XX99' in the library" in res.output
    assert "error: broken A320: " in res.output and "not a readable DXF file" in res.output
    entry = json.loads((tmp_path / "results" / STUDY_JSON).read_text(encoding="utf-8"))
    assert entry["cluster"] == cluster.scheduler_address
    assert [r["verdict"] for r in entry["results"]] == ["pass", "error", "error"]
    assert (tmp_path / "results" / "turn90_metric_B738.json").is_file()


def test_the_command_refuses_workers_with_a_scheduler_and_an_absent_scheduler(tmp_path, dask_distributed,
                                                                             monkeypatch):
    monkeypatch.setattr(study_module, "CONNECT_TIMEOUT", "1s")
    path = _write_study(tmp_path, '[[drawings]]\npath = "junction.dxf"\nfleet = ["A320"]\n')
    res = invoke("study", path, "--scheduler", "tcp://127.0.0.1:9", "--workers", "2")
    assert res.exit_code == 2 and "--workers sizes the local cluster" in res.output
    res = invoke("study", path, "--scheduler", "tcp://127.0.0.1:9")
    assert res.exit_code == 2 and "no Dask scheduler answers there" in res.output, res.output


# -- the guide -----------------------------------------------------------------------------


def _guide_section() -> str:
    text = (REPO / "docs" / "guide.md").read_text(encoding="utf-8")
    start = text.index("### 4.6 `dxfturn study`")
    return text[start:text.index("\n## ", start)]


def test_every_option_of_the_command_is_in_the_guide():
    from dxfturn.cli.study import study_cmd

    section = _guide_section()
    names = sorted({o for p in study_cmd.params for o in p.opts if o.startswith("--")})
    assert names and not [o for o in names if f"`{o}" not in section]


def test_the_guides_study_file_is_read(tmp_path):
    """The example study file of the guide is a study file, with its defaults, a fleet
    file and a name given for two drawings of one file name."""
    text = _guide_section().split("```toml\n", 1)[1].split("```", 1)[0]
    (tmp_path / "fleets").mkdir()
    (tmp_path / "fleets" / "narrowbodies.toml").write_text('aircraft = ["A320", "B738"]\n', encoding="utf-8")
    (tmp_path / "study.toml").write_text(text, encoding="utf-8")
    study = Study.load(tmp_path / "study.toml")
    assert study.name == "Polish airports 2027"
    assert [d.name for d in study.drawings] == ["EPKK_Krakow", "EPGD", "EPGD_2030"]
    assert study.drawings[1].fleet == ("A320", "B738") and study.drawings[2].fleet == ("A320", "B738", "A333")
    assert study.drawings[1].options == Options(fillets="none", standard="icao", step=0.5, context="apron-taxiway")
