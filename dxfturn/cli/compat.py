"""``dxfturn compat``: a fleet against every movement of a drawing, as a compatibility matrix.

The command resolves the fleet (``all``: the whole aircraft library; a fleet file; codes
separated by commas) and checks the study's files (:func:`dxfturn.io.compat.check_study`)
before anything is computed, runs the fleet through
:func:`dxfturn.pipeline.running.run_each`, reducing each aircraft's result to what the
matrix needs as soon as it is done (:func:`dxfturn.present.compat.aircraft_facts`: one
aircraft's result in memory at a time, ``--jobs`` with ``--jobs``), makes the typed
matrix of them (:func:`dxfturn.present.compat.matrix_of`), writes
``PREFIX.csv``, ``PREFIX.json`` and ``PREFIX.png`` as one set
(:func:`dxfturn.io.compat.write_study`), prints the summary, and sets the exit status as
``run`` does (violations with ``--fail-on-violation``, an incomplete run with it or
``--strict``).
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import click

from dxfturn.cli.helpers import Status, fail
from dxfturn.cli.options import RUN_OPTIONS, options, to_options
from dxfturn.cli.run import _exit_status
from dxfturn.errors import DxfturnError
from dxfturn.io.files import OutputLock
from dxfturn.present.compat import aircraft_facts, compat_summary, matrix_of, outcome, verdict_text
from dxfturn.rules.aircraft import list_aircraft

#: ``run``'s options that ``compat`` does not take: it writes no drawing, report or
#: preview of its own (``--fleet`` and ``-o`` it takes with another meaning), and it
#: designs no fillets (``--fillet``, ``--taxiway-width``, ``--m1``): the matrix is of the
#: drawing as it is paved. A route's violations and the run's incomplete reasons are found
#: before any fillet is designed (:func:`dxfturn.analysis.route.analyse_route`), so no
#: figure of the matrix depends on them, and their design and proofs were half of a
#: compat run's time (tests/test_compat.py checks the matrix against a run with fillets).
NOT_TAKEN = ("aircraft_name", "fleet", "output", "in_place", "report", "preview", "preview_pages", "html",
             "save_expected", "fillet_method", "taxiway_width", "m1")
#: ``compat``'s options, in the order of its ``--help``.
COMPAT_OPTIONS = ("fleet", "output", *(n for n in RUN_OPTIONS if n not in NOT_TAKEN))


@click.command("compat")
@click.argument("input", type=click.Path(dir_okay=False, path_type=Path))
@options(*COMPAT_OPTIONS, fleet={
    "type": str, "required": True, "metavar": "all|FILE|A320,B744,...",
    "help": "The fleet: `all` (every aircraft of the library, `dxfturn aircraft list`), a fleet file (TOML: "
            "aircraft = [\"A320\", \"B744\"]) or codes separated by commas."},
    output={"metavar": "PREFIX", "help": "Write PREFIX.csv, PREFIX.json and PREFIX.png (default: INPUT_compat "
                                          "beside the input)."})
def compat_cmd(input: Path, fleet: str, output: Path | None, fail_on_violation: bool, strict: bool, verbose: bool,
               quiet: bool, **analysis: Any) -> None:
    """Run a fleet over every movement of INPUT and write the compatibility matrix.

    One row per movement and aircraft (verdict, worst margins, places), per taxiway,
    stand and runway the largest aircraft passing every movement over it, and a map
    coloured by it. Lengths given here are in the drawing's units.
    """
    from dxfturn.pipeline.running import run_each    # lazily: importing the command line loads no pipeline

    # loaded on use: the study's writer reads dxfturn.io.marks, which loads ezdxf, and importing
    # the command line loads no adapter (tests/test_architecture.py)
    import dxfturn.io.compat as study
    aircraft = fleet_of(fleet)
    # the matrix and the map need no drawing and no fillets (NOT_TAKEN): neither is built
    options = replace(to_options(analysis), draw=False, fillets="none")
    options.validate()
    if not input.is_file():
        fail(f"input drawing {input} not found" if not input.exists() else
             f"input {input} is not a regular file; give the path of a .dxf drawing")
    paths = study.study_paths(output or input.with_name(f"{input.stem}_compat"))
    study.check_study(paths, input)
    status = Status(quiet)
    with OutputLock(*paths.values()):
        study.check_study(paths, input)
        # each aircraft's run reduced to the matrix's facts as it is done (in the worker
        # that made it, with --jobs), then let go; the matrix reads no curve's figures:
        # they are not measured (motion.sweep.CurveInfo)
        facts = run_each(input, aircraft, lambda n, result: aircraft_facts(result, first=n == 0), options,
                         progress=status, figures=False, keep_in_workers=True)
        status("building the matrix")
        matrix = matrix_of(facts)
        status("writing the matrix and drawing the map")
        study.write_study(matrix, paths, input)
    status.done()
    if not quiet:
        click.echo(compat_summary(matrix, [str(p) for p in paths.values()], verbose=verbose))
    else:
        for w in matrix.warnings:
            click.echo(f"warning: {w}", err=True)
        if matrix.verdict != "pass":
            click.echo(verdict_text(matrix), err=True)
    _exit_status(outcome(facts), fail_on_violation, strict, quiet)


def fleet_of(text: str) -> list:
    """The aircraft of ``--fleet``: the library for ``all``, a fleet file's, or codes
    separated by commas; each one found now, before the drawing is read."""
    from dxfturn import pipeline     # lazily, as above

    spec = text.strip()
    if spec.lower() == "all":
        found = list_aircraft()
        if not found:
            fail("--fleet all: the aircraft library is empty; check the installation (`dxfturn aircraft list`)")
        return found
    path = Path(spec)
    if path.suffix.lower() == ".toml" and path.is_file():
        if not pipeline._is_fleet_file(path):
            fail(f"--fleet {spec}: not a fleet file; it needs a list `aircraft = [\"A320\", \"B744\"]`")
        items: Any = str(path)
    else:
        items = [a.strip() for a in spec.split(",") if a.strip()]
        if not items:
            fail("--fleet: no aircraft given; name them (--fleet A320,B744), give a fleet file, or `all`")
    try:
        return pipeline.fleet_aircraft(items)
    except DxfturnError as exc:
        fail(f"--fleet {spec}: {exc}")
