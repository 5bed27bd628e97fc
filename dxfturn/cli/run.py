"""``dxfturn run``: sweep the aircraft along a drawing's centerlines and write the result.

The command checks what excludes what and every output path before anything is computed
(:func:`dxfturn.pipeline.writing.check_outputs`: no two outputs one file, no page or backup
over a file dxfturn did not make), holds the output set against a second run from then on
(:class:`dxfturn.io.files.OutputLock`), calls :func:`dxfturn.pipeline.run` and
:func:`dxfturn.pipeline.write`, prints the summary
and sets the exit status (:data:`~dxfturn.cli.helpers.EXIT_VIOLATIONS` for violations
with ``--fail-on-violation``, :data:`~dxfturn.cli.helpers.EXIT_USAGE` for an incomplete
or, with ``--strict``, a caveated run).
"""
from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import click

from dxfturn.cli.helpers import (EXIT_USAGE, EXIT_VIOLATIONS, Status, expected_target, fail,
                                 output_paths)
from dxfturn.cli.options import RUN_OPTIONS, options, to_options
from dxfturn.io.files import OutputLock
from dxfturn.present.lines import summary_lines
from dxfturn.present.summary import summary
from dxfturn.present.wording import counted, verdict_line
from dxfturn.regress.expected import expected_from_report
from dxfturn.regress.store import cache_dir, prune, save_expected as save


@click.command("run")
@click.argument("input", type=click.Path(dir_okay=False, path_type=Path))
@options(*RUN_OPTIONS)
def run_cmd(input: Path, aircraft_name: str | None, fleet: Path | None, output: Path | None, in_place: bool,
            report: Path | None, preview: Path | None, preview_pages: int | None, html: Path | None,
            fail_on_violation: bool, strict: bool, verbose: bool, quiet: bool, save_expected: Path | None,
            no_cache: bool, **analysis: Any) -> None:
    """Sweep an aircraft along the centerlines of INPUT and write the result drawing.

    Lengths given here (offsets, step, margins) are in the drawing's units.
    """
    from dxfturn import pipeline     # lazily: importing the command line loads no pipeline

    aircraft_name = _aircraft(aircraft_name, fleet)
    if save_expected is not None and len(pipeline.fleet_aircraft(aircraft_name)) > 1:
        fail("--save-expected pins one aircraft: run it once per aircraft of the fleet")
    if in_place and output:
        fail("--in-place and --output exclude each other: pick one")
    options = to_options(analysis)
    options.validate()       # before any file is looked at
    if no_cache:
        options.cache = None
    elif save_expected is not None and options.cache is None:
        options.cache = cache_dir(save_expected)     # the store the checks against it reuse
    if preview_pages is not None and preview is None:
        fail("--preview-pages draws pages of the preview: give --preview FILE too")
    out, report_path = output_paths(input, output, in_place, report, preview)
    if save_expected is not None:
        expected_target(save_expected, input, out, report_path, preview)
    from dxfturn.pipeline.writing import backup_path, check_outputs   # lazily, as above

    backup = backup_path(input) if in_place else None
    status = Status(quiet)
    # one run at a time writes these files: a second refuses now, before computing
    with OutputLock(out, report_path, preview, save_expected, html):
        check_outputs(out, report_path, preview, preview_pages, backup, report_named=report is not None,
                      html=html)
        started = time.time()
        result = pipeline.run(input, aircraft_name, options, progress=status)
        rep = pipeline.write(result, out, report_path, preview, progress=status, preview_pages=preview_pages,
                             backup=backup, html=html)
        if save_expected is not None:
            save(expected_from_report(rep, options, aircraft_name), save_expected)
            if options.cache is not None:
                prune(options.cache, started)     # what this run did not use is stale
    status.done()
    for w in getattr(result, "cache_stats", None) and result.cache_stats.warnings or ():
        click.echo(f"warning: {w}", err=True)
    _print_outcome(rep, out, report_path, save_expected, quiet, verbose)
    _exit_status(result, fail_on_violation, strict, quiet)


def _aircraft(aircraft_name: str | None, fleet: Path | None) -> str:
    """The aircraft to run: ``--aircraft`` or the ``--fleet`` file (exactly one of them)."""
    from dxfturn.pipeline import _is_fleet_file     # lazily: importing the command line loads no pipeline

    if aircraft_name and fleet:
        fail("--aircraft and --fleet exclude each other: list every aircraft in the fleet file, or give "
             "them to --aircraft separated by commas")
    if not (aircraft_name or fleet):
        fail("name the aircraft: --aircraft B744 (or several, --aircraft A320,B744), or a --fleet file")
    if fleet:
        if not _is_fleet_file(fleet):
            fail(f"--fleet {fleet}: not a fleet file; it needs a list `aircraft = [\"A320\", \"B744\"]`")
        aircraft_name = str(fleet)
    return aircraft_name


def _print_outcome(rep: dict, out: Path, report_path: Path, save_expected: Path | None, quiet: bool,
                   verbose: bool) -> None:
    """The summary and what was written; with ``--quiet`` only the warnings and a failing verdict."""
    if not quiet:
        click.echo(summary(rep, verbose=verbose))
        if "preview" in rep:
            click.echo("\n" + "\n".join(summary_lines(rep["preview"])))
        click.echo(f"\nwrote {out} and {report_path}" + (" and the preview" if "preview" in rep else "")
                   + (f" and the view {rep['view']['file']}" if "view" in rep else "")
                   + (f" and {save_expected}" if save_expected else ""))
    else:
        # quiet hides the summary, never a warning: one may change what was checked
        for w in rep["warnings"]:
            click.echo(f"warning: {w}", err=True)
        if rep["verdict"] != "pass":
            click.echo(verdict_line(rep), err=True)


def _exit_status(result: Any, fail_on_violation: bool, strict: bool, quiet: bool) -> None:
    """Exit 1 for violations (``--fail-on-violation``), 2 for an incomplete run (with it
    or ``--strict``) or, with ``--strict``, for warnings that change what was checked."""
    ctx = click.get_current_context()
    if fail_on_violation and result.failed:
        if not quiet:
            click.echo(f"{counted(result.failed, 'violation')}: exit status {EXIT_VIOLATIONS}",
                       err=True)
        ctx.exit(EXIT_VIOLATIONS)
    if (fail_on_violation or strict) and result.incomplete:
        click.echo(f"incomplete: {len(result.incomplete)} thing(s) not checked: exit status {EXIT_USAGE}", err=True)
        ctx.exit(EXIT_USAGE)
    if strict and result.caveats:
        click.echo(f"--strict: {len(result.caveats)} warning(s) change what was checked: exit status {EXIT_USAGE}",
                   err=True)
        ctx.exit(EXIT_USAGE)
