"""A study: many drawings, each with its fleet, run on a Dask cluster.

Contract: :meth:`Study.load` reads a study file (TOML) and refuses, naming the key and
what to do, what cannot be meant (an unknown key or option, an option value
:meth:`Options.validate` refuses, no fleet, two drawings that would write the same
files). :func:`run_study` runs one task per drawing and aircraft on a Dask cluster (a
``LocalCluster`` of processes by default, or the scheduler at an address given), each
task the library's own serial run (:func:`run_task`: :func:`dxfturn.pipeline.run` then
:func:`dxfturn.pipeline.write`, returning the report dict), and gathers them into a
:class:`StudyResult`, written as ``study.json``. A task that fails (an unreadable
drawing, an unknown aircraft, any exception) is that task's result, with its error's
text; it does not stop the others.

The results are those of serial runs because each task *is* a serial run: the same
code on the same inputs, in a process of its own; Dask only decides where and when.
Dask is imported only when a study runs (:func:`run_study`), so reading a study file
and ``import dxfturn`` need no Dask.

A study file::

    [defaults]
    fleet = ["A320", "B738"]          # codes or aircraft files, a fleet file, or "all"
    options = { fillets = "none" }    # any field of dxfturn.pipeline.Options

    [[drawings]]
    path = "krakow.dxf"               # relative to the study file
    fleet = "all"

    [[drawings]]
    path = "gdansk.dxf"
    options = { step = 0.5 }          # over the defaults' options
"""
from __future__ import annotations

import contextlib
import dataclasses
import datetime
import difflib
import logging
import re
import tomllib
import traceback
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Iterator

from dxfturn import __version__
from dxfturn.errors import DxfturnError
from dxfturn.io.files import check_distinct, check_target, drawing_is_ours, write_report
from dxfturn.io.marks import report_is_ours
from dxfturn.parallel import available_jobs
from dxfturn.pipeline.fleet import _fleet_file, _is_fleet_file
from dxfturn.pipeline.options import Options
from dxfturn.pipeline.running import run
from dxfturn.pipeline.writing import write
from dxfturn.present.wording import counted
from dxfturn.rules.aircraft.library import list_aircraft

if TYPE_CHECKING:
    from collections.abc import Sequence

#: The keys of a study file, of its ``[defaults]`` and of each ``[[drawings]]`` entry.
STUDY_KEYS = ("name", "description", "defaults", "drawings")
DEFAULT_KEYS = ("fleet", "options")
DRAWING_KEYS = ("path", "name", "fleet", "options")
#: The fleet that means every aircraft of the library.
ALL = "all"
#: Options a study does not take, and why.
NOT_IN_STUDY = {"jobs": "a study spreads its drawings and aircraft over the cluster's workers: give "
                        "`dxfturn study --workers N` (or run more `dask worker`s) instead"}
#: The file the study's results are gathered in, in the output folder.
STUDY_JSON = "study.json"
#: How long a client waits for the scheduler at ``--scheduler`` to answer.
CONNECT_TIMEOUT = "10s"

_OPTION_DEFAULTS = {f.name: f.default for f in dataclasses.fields(Options)}
_OPTION_FIELDS = set(_OPTION_DEFAULTS)
_SAFE = re.compile(r"[^A-Za-z0-9._-]+")


@dataclass(frozen=True)
class StudyDrawing:
    """One drawing of a study: where it is, what it is called in the outputs, its fleet
    (each an aircraft code, name or aircraft file as the run takes it) and its options
    (the defaults' with its own over them)."""

    path: Path
    name: str
    fleet: tuple[str, ...]
    options: Options


@dataclass(frozen=True)
class StudyTask:
    """One drawing and one aircraft: a serial run, and the files it writes."""

    drawing: str
    source: Path
    aircraft: str
    options: Options
    output: Path
    report: Path


@dataclass(frozen=True)
class Study:
    """A study file as read: its drawings in the file's order.

    Attributes
    ----------
    path : Path
        The study file.
    drawings : tuple of StudyDrawing
    name : str
        The study's ``name``, else the file's stem.
    """

    path: Path
    drawings: tuple[StudyDrawing, ...]
    name: str = ""

    @classmethod
    def load(cls, path: str | Path) -> Study:
        """Read and check a study file; relative paths in it are relative to it.

        Raises
        ------
        DxfturnError
            Naming the file, the entry and the key, and saying what to do.
        """
        path = Path(path)
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise DxfturnError(f"study file {path} not found; give the path of a study file (TOML, see "
                               "docs/guide.md 4.6)") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise DxfturnError(f"study file {path} cannot be read ({exc}); give a UTF-8 TOML file") from None
        except tomllib.TOMLDecodeError as exc:
            raise DxfturnError(f"study file {path} is not valid TOML ({exc}); correct it") from None
        where = f"study file {path}"
        _known(data, STUDY_KEYS, where, "")
        defaults = data.get("defaults", {})
        if not isinstance(defaults, dict):
            raise DxfturnError(f"{where}: `defaults` is a table ([defaults]) of `fleet` and `options`")
        _known(defaults, DEFAULT_KEYS, where, "[defaults]")
        entries = data.get("drawings")
        if not isinstance(entries, list) or not entries or not all(isinstance(e, dict) for e in entries):
            raise DxfturnError(f"{where}: list the drawings, each as a [[drawings]] table with its `path`")
        base = _options(defaults.get("options", {}), where, "[defaults] options")
        drawings = tuple(_drawing(e, n, defaults, base, path) for n, e in enumerate(entries, 1))
        names = [d.name.lower() for d in drawings]
        twice = sorted({d.name for d in drawings if names.count(d.name.lower()) > 1})
        if twice:
            raise DxfturnError(f"{where}: {len(twice)} name(s) given to more than one drawing ({', '.join(twice)}), "
                               "so their results would be written to the same files: give each such drawing a "
                               "`name` of its own")
        name = data.get("name", path.stem)
        return cls(path=path, drawings=drawings, name=str(name))

    def tasks(self, out: Path) -> list[StudyTask]:
        """One task per drawing and aircraft, in the file's order, writing into ``out``:
        ``NAME_AIRCRAFT.dxf`` and ``NAME_AIRCRAFT.json``."""
        out = Path(out).resolve()
        return [StudyTask(drawing=d.name, source=d.path, aircraft=a, options=d.options,
                          output=out / f"{d.name}_{_token(a)}.dxf", report=out / f"{d.name}_{_token(a)}.json")
                for d in self.drawings for a in d.fleet]

    def inputs(self) -> list[Path]:
        """Every file the study reads that a result must never be written over."""
        files = [self.path, *(d.path for d in self.drawings)]
        files += [Path(a) for d in self.drawings for a in d.fleet if a.lower().endswith(".toml")]
        return [f.resolve() for f in files]


def _known(table: dict, keys: Sequence[str], where: str, section: str) -> None:
    """Refuse a key the table does not take, with the nearest one it does."""
    unknown = sorted(set(table) - set(keys))
    if unknown:
        near = [m for k in unknown for m in difflib.get_close_matches(k, keys, 1)]
        raise DxfturnError(f"{where}: unknown key(s) {', '.join(unknown)}{' in ' + section if section else ''}"
                           f"{' (did you mean ' + ', '.join(near) + '?)' if near else ''}; it takes "
                           f"{', '.join(keys)}")


def _options(table: Any, where: str, section: str) -> dict:
    """The options of a table, by their :class:`Options` field names; lists (TOML
    arrays) as the tuples ``Options`` holds."""
    if not isinstance(table, dict):
        raise DxfturnError(f"{where}: {section} is a table of options by name, e.g. options = {{ fillets = \"none\" }}")
    for key in table:
        if key in NOT_IN_STUDY:
            raise DxfturnError(f"{where}: {section}: `{key}` is not a study option: {NOT_IN_STUDY[key]}")
    unknown = sorted(set(table) - _OPTION_FIELDS)
    if unknown:
        near = [m for k in unknown for m in difflib.get_close_matches(k.replace("-", "_"), _OPTION_FIELDS, 1)]
        raise DxfturnError(
            f"{where}: {section}: unknown option(s) {', '.join(unknown)}"
            f"{' (did you mean ' + ', '.join(near) + '?)' if near else ''}; an option is named as the field of "
            "dxfturn's Options (dxfturn/pipeline/options.py: step, margin, fillets, standard, context, ...), "
            "with underscores, not as the command line's --option")
    return {k: _value(k, v, f"{where}: {section}") for k, v in table.items()}


def _value(key: str, value: Any, where: str) -> Any:
    """One option's TOML value as ``Options`` holds it, or refused: a flag is true or
    false, a list of layers (or handles, directions) may be one string, a point is two
    numbers."""
    default = _OPTION_DEFAULTS[key]
    if isinstance(default, bool) and not isinstance(value, bool):
        raise DxfturnError(f"{where}: `{key}` is true or false, not {value!r}")
    if isinstance(default, tuple):
        items = [value] if isinstance(value, str) else value
        if not isinstance(items, list) or not all(isinstance(v, str) for v in items):
            raise DxfturnError(f"{where}: `{key}` is a list of names ([\"A\", \"B\"]) or one name, not {value!r}")
        return tuple(items)
    if key in ("from_point", "to_point"):
        if not (isinstance(value, list) and len(value) == 2 and all(isinstance(v, (int, float)) and not
                                                                    isinstance(v, bool) for v in value)):
            raise DxfturnError(f"{where}: `{key}` is a point, two numbers in drawing coordinates: [1250.5, 830.0]")
        return (float(value[0]), float(value[1]))
    return tuple(value) if isinstance(value, list) else value


def _drawing(entry: dict, n: int, defaults: dict, base: dict, study: Path) -> StudyDrawing:
    """One ``[[drawings]]`` entry, checked, its paths made absolute."""
    where = f"study file {study}, drawing {n}"
    _known(entry, DRAWING_KEYS, where, "[[drawings]]")
    if not isinstance(entry.get("path"), str) or not entry["path"].strip():
        raise DxfturnError(f"{where}: give the drawing's `path` (relative to the study file)")
    path = (study.parent / entry["path"]).resolve()
    where = f"study file {study}, drawing {n} ({entry['path']})"
    name = entry.get("name", path.stem)
    if not isinstance(name, str) or not name or _SAFE.search(name):
        raise DxfturnError(f"{where}: `name` {name!r} names the output files: use letters, digits, '.', '_' "
                           "and '-' only")
    opts = {**base, **_options(entry.get("options", {}), where, "options")}
    try:
        options = Options(**opts)
        options.validate()
    except DxfturnError as exc:
        raise DxfturnError(f"{where}: {exc}") from None
    except (TypeError, ValueError) as exc:
        raise DxfturnError(f"{where}: an option's value is of the wrong kind ({exc}); give it as the guide's "
                           "option table does") from None
    fleet = entry.get("fleet", defaults.get("fleet"))
    if fleet is None:
        raise DxfturnError(f"{where}: no fleet: give `fleet` here or in [defaults] (codes, a fleet file or "
                           f"\"{ALL}\")")
    return StudyDrawing(path=path, name=name, fleet=_fleet(fleet, study.parent, where), options=options)


def _fleet(fleet: Any, folder: Path, where: str) -> tuple[str, ...]:
    """A drawing's aircraft: ``"all"`` (the library), a fleet file, codes separated by
    commas, or a list of codes, names and aircraft files (relative to ``folder``)."""
    if isinstance(fleet, str) and fleet.strip().lower() == ALL:
        items = [a.code for a in list_aircraft()]
    elif isinstance(fleet, str) and fleet.strip().lower().endswith(".toml") and "," not in fleet:
        p = folder / fleet.strip()
        if not p.is_file():
            raise DxfturnError(f"{where}: fleet file {fleet} not found (beside the study file: {p})")
        items = _fleet_file(p) if _is_fleet_file(p) else [str(p)]
    elif isinstance(fleet, str):
        items = [a.strip() for a in fleet.split(",") if a.strip()]
    elif isinstance(fleet, list) and all(isinstance(a, str) for a in fleet):
        items = [str(folder / a) if a.lower().endswith(".toml") else a.strip() for a in fleet]
    else:
        raise DxfturnError(f"{where}: `fleet` is a list of aircraft ([\"A320\", \"B738\"]), a fleet file or "
                           f"\"{ALL}\", not {fleet!r}")
    if not items:
        raise DxfturnError(f"{where}: the fleet is empty; name at least one aircraft")
    tokens = [_token(a).lower() for a in items]
    twice = sorted({a for a, t in zip(items, tokens) if tokens.count(t) > 1})
    if twice:
        raise DxfturnError(f"{where}: aircraft {', '.join(twice)} given twice (or named alike): name each "
                           "aircraft of a fleet once")
    return tuple(str(Path(a).resolve()) if a.lower().endswith(".toml") else a for a in items)


def _token(aircraft: str) -> str:
    """The aircraft's part of an output name: its code as given, or its file's stem."""
    text = Path(aircraft).stem if aircraft.lower().endswith(".toml") else aircraft
    return _SAFE.sub("_", text).strip("_") or "aircraft"


# -- the results ---------------------------------------------------------------------------


@dataclass(frozen=True)
class TaskResult:
    """One task's outcome: what its run's report says, or its error's text.

    Attributes
    ----------
    task : StudyTask
    summary : dict or None
        From the report the run wrote: ``verdict``, ``aircraft_code``, ``dxfturn_version``
        and the ``counts`` (:func:`report_summary`); None when the task failed.
    report : dict or None
        The whole report dict (:func:`dxfturn.pipeline.write`) when the study was asked
        to keep it (``run_study(keep_reports=True)``); it is in the task's report file.
    error : str or None
        What went wrong, in words (no traceback).
    internal : bool
        The error is not the input's (a :class:`DxfturnError`) but a bug or the cluster's.
    traceback : str
        An internal error's traceback, for ``study.json`` (the terminal never shows it).
    """

    task: StudyTask
    summary: dict | None = None
    report: dict | None = None
    error: str | None = None
    internal: bool = False
    traceback: str = ""

    @property
    def verdict(self) -> str:
        """The run's verdict (``pass``, ``fail``, ``incomplete``), ``error`` for a failure."""
        return "error" if self.summary is None else self.summary["verdict"]

    @property
    def violations(self) -> int:
        """Violations over every route (warnings not counted), as the terminal counts them."""
        return 0 if self.summary is None else self.summary["counts"]["violations"]

    def entry(self) -> dict:
        """This task's row of ``study.json``."""
        t = self.task
        row = {"drawing": t.drawing, "input": str(t.source), "aircraft": t.aircraft, "verdict": self.verdict}
        if self.summary is None:
            return {**row, "error": self.error, "internal_error": self.internal,
                    **({"traceback": self.traceback} if self.traceback else {})}
        return {**row, "aircraft_code": self.summary["aircraft_code"], "counts": dict(self.summary["counts"]),
                "output": str(t.output), "report": str(t.report)}


def report_summary(rep: dict) -> dict:
    """What a study keeps of a run's report: its verdict, aircraft, version and counts."""
    violations = sum(1 for r in rep["routes"] for v in r.get("violations") or [] if v["severity"] == "violation")
    return {"verdict": rep["verdict"], "aircraft_code": rep["aircraft"]["code"],
            "dxfturn_version": rep["dxfturn_version"],
            "counts": {"routes": len(rep["routes"]), "failing_routes": len(rep["failing_routes"]),
                       "violations": violations, "places": len(rep.get("violation_places", [])),
                       "incomplete_reasons": len(rep["incomplete_reasons"]), "warnings": len(rep["warnings"])}}


@dataclass(frozen=True)
class StudyResult:
    """Every task's result, in the study's order (drawings, then each one's fleet).

    Attributes
    ----------
    study : Study
    results : list of TaskResult
    out : Path
        The folder the results were written to (``study.json`` among them).
    cluster : str
        Where the tasks ran: the scheduler's address, or the local cluster's size.
    """

    study: Study
    results: list[TaskResult]
    out: Path
    cluster: str = ""
    created: str = field(default_factory=lambda: datetime.datetime.now(datetime.timezone.utc)
                         .isoformat(timespec="seconds"))

    @property
    def errors(self) -> list[TaskResult]:
        return [r for r in self.results if r.summary is None]

    @property
    def violations(self) -> int:
        return sum(r.violations for r in self.results)

    @property
    def incomplete(self) -> list[TaskResult]:
        return [r for r in self.results if r.verdict == "incomplete"]

    def entry(self) -> dict:
        """``study.json``: the study, where it ran, one row per drawing and aircraft, and the totals."""
        verdicts = [r.verdict for r in self.results]
        return {"dxfturn_version": __version__, "created": self.created, "study": str(self.study.path),
                "name": self.study.name, "cluster": self.cluster, "output_folder": str(self.out),
                "results": [r.entry() for r in self.results],
                "totals": {"tasks": len(self.results), **{v: verdicts.count(v) for v in
                                                          ("pass", "fail", "incomplete", "error")},
                           "violations": self.violations}}

    def lines(self) -> list[str]:
        """The summary table: one row per drawing and aircraft, then the totals and the errors."""
        rows = [("drawing", "aircraft", "verdict", "routes", "violations", "report")]
        for r in self.results:
            e = r.entry()
            c = e.get("counts", {})
            rows.append((r.task.drawing, r.task.aircraft if r.summary is None else e["aircraft_code"],
                         r.verdict.upper(), str(c.get("routes", "-")), str(c.get("violations", "-")),
                         Path(e["report"]).name if "report" in e else "-"))
        widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
        lines = ["  ".join(v.ljust(w) for v, w in zip(row, widths)).rstrip() for row in rows]
        t = self.entry()["totals"]
        lines.append(f"{counted(t['tasks'], 'run')}: {t['pass']} pass, {t['fail']} fail, {t['incomplete']} "
                     f"incomplete, {t['error']} failed to run; {counted(t['violations'], 'violation')}")
        lines += [f"error: {r.task.drawing} {r.task.aircraft}: {r.error}" for r in self.errors]
        other = sorted({r.summary["dxfturn_version"] for r in self.results if r.summary is not None} - {__version__})
        if other:
            # a cluster's workers run their own installation: its results are that version's
            lines.append(f"warning: the cluster's workers run dxfturn {', '.join(other)}, not {__version__} as "
                         "here: install one version everywhere for results that agree")
        return lines


# -- running -------------------------------------------------------------------------------


@dataclass(frozen=True)
class TaskFailure:
    """What a task that failed sends back instead of its report: the error in words, and
    for an internal error (a bug, not the input's) the traceback, for ``study.json``."""

    error: str
    internal: bool = False
    traceback: str = ""


def run_task(task: StudyTask) -> dict | TaskFailure:
    """One drawing and one aircraft, as ``dxfturn run --report`` would run it: the
    library's serial run, written into the study's folder. Runs on a Dask worker.

    Returns
    -------
    dict or TaskFailure
        The report written (:func:`dxfturn.pipeline.write`), or why there is none: the
        failure is caught here, so that it is this task's result and no worker logs it
        as a crash.
    """
    try:
        result = run(task.source, task.aircraft, task.options)
        return write(result, task.output, task.report)
    except DxfturnError as exc:
        return TaskFailure(str(exc))
    except Exception as exc:  # noqa: BLE001 - any failure is this task's, never the study's
        return TaskFailure(_internal(task, exc), internal=True, traceback=traceback.format_exc())


def _internal(task: StudyTask, exc: BaseException, traced: bool = True) -> str:
    """An internal error in words, saying how to see its traceback."""
    return (f"internal error ({type(exc).__name__}: {exc}); {f'its traceback is in {STUDY_JSON}; ' if traced else ''}"
            f"run `dxfturn run "
            f"{task.source} --aircraft {task.aircraft}` with DXFTURN_DEBUG=1 to see it, and please report "
            "it with the drawing")


def check_study_outputs(study: Study, tasks: Sequence[StudyTask], out: Path) -> None:
    """Refuse, before any task runs, a result written over an input of the study, over
    a drawing or report dxfturn did not write, or two results that are one file."""
    inputs = set(study.inputs())
    files = [("the study's results", out / STUDY_JSON)]
    files += [(f"{t.drawing} {t.aircraft}'s {kind}", p) for t in tasks
              for kind, p in (("drawing", t.output), ("report", t.report))]
    for role, p in files:
        if p.resolve() in inputs:
            raise DxfturnError(f"{role} would be written over an input of the study ({p}): give another "
                               "output folder (-o DIR)")
        ours = drawing_is_ours(p) if p.suffix == ".dxf" else report_is_ours(p)
        if p.exists() and not ours:
            raise DxfturnError(f"{p} exists and was not written by dxfturn; the study would replace it "
                               f"({role}): give another output folder (-o DIR), or move that file away")
        check_target(p)
    check_distinct(files)


def run_study(study: Study, out: str | Path, scheduler: str | None = None, workers: int | None = None,
              progress: Callable[[TaskResult, int, int], None] | None = None,
              keep_reports: bool = False) -> StudyResult:
    """Run every drawing and aircraft of ``study`` on a Dask cluster; write ``study.json``.

    Parameters
    ----------
    study : Study
    out : str or Path
        The folder the results are written to (made if missing). On a cluster of other
        machines, a folder every worker reaches at the same path.
    scheduler : str, optional
        The address of a running Dask scheduler (``tcp://host:8786``); None starts a
        ``LocalCluster`` of ``workers`` processes, one thread each, for this study.
    workers : int, optional
        The local cluster's processes; None or 0: one per core.
    progress : callable, optional
        Called with (task result, how many done, how many in all) as each task ends.
    keep_reports : bool
        Keep each run's whole report in its :class:`TaskResult` (they are in the report
        files in any case); off, only their summaries are kept, since a fleet of the
        whole library on an airport's network makes hundreds of reports of megabytes.

    Returns
    -------
    StudyResult
        One result per task in the study's order, whatever order they ended in.
    """
    distributed = _dask()
    out = Path(out).resolve()
    tasks = study.tasks(out)
    check_study_outputs(study, tasks, out)
    out.mkdir(parents=True, exist_ok=True)
    done: list[TaskResult | None] = [None] * len(tasks)
    with _client(distributed, scheduler, workers) as (client, where):
        # the largest drawings first, so that the last task to end is a short one
        futures = {client.submit(run_task, t, key=f"dxfturn-{t.drawing}-{_token(t.aircraft)}-{uuid.uuid4().hex[:8]}",
                                 priority=_size(t.source), pure=False): i for i, t in enumerate(tasks)}
        for n, future in enumerate(distributed.as_completed(futures, loop=client.loop), 1):
            i = futures.pop(future)
            done[i] = _outcome(tasks[i], future, keep_reports)
            future.release()    # the cluster forgets the report now, not when the study ends
            if progress:
                progress(done[i], n, len(tasks))
    result = StudyResult(study=study, results=list(done), out=out, cluster=where)
    write_report(result.entry(), out / STUDY_JSON)
    return result


def _size(path: Path) -> int:
    try:
        return path.stat().st_size
    except OSError:
        return 0


def _outcome(task: StudyTask, future: Any, keep: bool) -> TaskResult:
    """A finished task's result: its report's summary (and the report with ``keep``), or
    its error in words (no traceback)."""
    try:
        value = future.result()
    except Exception as exc:  # noqa: BLE001 - the cluster's failure (a worker died): this task's only
        return TaskResult(task, error=_internal(task, exc, traced=False), internal=True)
    if isinstance(value, TaskFailure):
        return TaskResult(task, error=value.error, internal=value.internal, traceback=value.traceback)
    return TaskResult(task, summary=report_summary(value), report=value if keep else None)


def _dask() -> Any:
    """``dask.distributed``, or what to install."""
    try:
        import dask.distributed     # lazily: only a study needs Dask
    except ImportError:
        raise DxfturnError("dxfturn study runs on Dask, which is not installed: pip install 'dxfturn[study]' "
                           "(dask[distributed])") from None
    return dask.distributed


@contextlib.contextmanager
def _client(distributed: Any, scheduler: str | None, workers: int | None) -> Iterator[tuple[Any, str]]:
    """A Dask client on the scheduler at ``scheduler``, or on a local cluster of
    ``workers`` processes started (and closed) here; with where it runs, in words."""
    Client, LocalCluster = distributed.Client, distributed.LocalCluster
    if scheduler:
        try:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT, set_as_default=False)
        except (OSError, TimeoutError, ValueError) as exc:
            raise DxfturnError(f"--scheduler {scheduler}: no Dask scheduler answers there ({exc}); start one "
                               "(`dask scheduler`) and its workers (`dask worker ADDRESS`), or leave out "
                               "--scheduler to run on a local cluster") from None
        with client:
            yield client, scheduler
        return
    n = available_jobs(workers)
    # processes, one thread each: a run holds the GIL, and each task gets a process of its own
    with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=logging.CRITICAL) as cluster, Client(cluster, set_as_default=False) as client:
        yield client, f"local cluster of {counted(n, 'worker')}"
