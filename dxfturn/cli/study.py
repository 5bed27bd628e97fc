"""``dxfturn study``: many drawings, each with its fleet, on a Dask cluster.

The command reads the study file (:meth:`dxfturn.pipeline.study.Study.load`), runs it
(:func:`dxfturn.pipeline.study.run_study`: one task per drawing and aircraft, on a local
cluster or the scheduler at ``--scheduler``), says each task's verdict as it ends and
prints the summary table. Exit status: 0 every run passed;
:data:`~dxfturn.cli.helpers.EXIT_VIOLATIONS` a run has violations;
:data:`~dxfturn.cli.helpers.EXIT_USAGE` a drawing failed to run (its error is in the
table and ``study.json``), a run is incomplete, or the study file or options are wrong;
:data:`~dxfturn.cli.helpers.EXIT_BUG` a task hit an internal error.
"""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import click

from dxfturn.cli.helpers import EXIT_BUG, EXIT_USAGE, EXIT_VIOLATIONS, Status, fail
from dxfturn.cli.options import options

if TYPE_CHECKING:
    from dxfturn.pipeline.study import StudyResult, TaskResult


@click.command("study")
@click.argument("study_file", metavar="STUDY.toml", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--scheduler", metavar="ADDRESS",
              help="Run on the Dask cluster whose scheduler is at ADDRESS (tcp://host:8786), started with "
                   "`dask scheduler` and `dask worker ADDRESS`; default: a local cluster for this study.")
@click.option("--workers", type=click.IntRange(0, 256), default=None, metavar="N",
              help="Processes of the local cluster (one thread each); default or 0: one per core. "
                   "Not with --scheduler.")
@click.option("--output", "-o", "output", type=click.Path(file_okay=False, path_type=Path), metavar="DIR",
              help="Folder of the results (made if missing); default STUDY_dxfturn beside the study file.")
@options("quiet", quiet={"help": "No progress and no table (each error is still printed)."})
def study_cmd(study_file: Path, scheduler: str | None, workers: int | None, output: Path | None,
              quiet: bool) -> None:
    """Run every drawing of STUDY.toml with each aircraft of its fleet on a Dask cluster.

    Each drawing and aircraft is one run, as `dxfturn run` makes it, written into DIR as
    NAME_AIRCRAFT.dxf and .json; DIR/study.json gathers them. A drawing that fails to
    run is reported and the others go on.
    """
    from dxfturn.pipeline.study import Study, run_study    # lazily: importing the command line loads no pipeline

    if scheduler and workers is not None:
        fail("--workers sizes the local cluster; with --scheduler the cluster's own workers run the study "
             "(start more with `dask worker ADDRESS`)")
    study = Study.load(study_file)
    out = output or study_file.with_name(f"{study_file.stem}_dxfturn")
    status = Status(quiet)

    def said(r: TaskResult, n: int, total: int) -> None:
        status(f"{n} of {total}: {r.task.drawing} {r.task.aircraft} {r.verdict.upper()}")

    status(f"study {study.name}: {sum(len(d.fleet) for d in study.drawings)} runs of "
           f"{len(study.drawings)} drawing(s)" + (f" on {scheduler}" if scheduler else ""))
    result = run_study(study, out, scheduler=scheduler, workers=workers, progress=said)
    status.done()
    if not quiet:
        click.echo("\n".join(result.lines()))
        click.echo(f"\nwrote {result.out / 'study.json'} and the runs' drawings and reports in {result.out}")
    else:
        for r in result.errors:
            click.echo(f"error: {r.task.drawing} {r.task.aircraft}: {r.error}", err=True)
    click.get_current_context().exit(exit_status(result))


def exit_status(result: StudyResult) -> int:
    """The study's exit status: an internal error, then a drawing that failed, then
    violations, then an incomplete run (as ``run --fail-on-violation`` orders them)."""
    if any(r.internal for r in result.errors):
        return EXIT_BUG
    if result.errors:
        return EXIT_USAGE
    if result.violations:
        return EXIT_VIOLATIONS
    if result.incomplete:
        return EXIT_USAGE
    return 0
