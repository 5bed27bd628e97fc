"""``dxfturn check``: repeat a run saved with ``--save-expected`` and list what moved.

``check`` takes ``run``'s options from the same registry (:mod:`dxfturn.cli.options`),
less those that make no sense for a repeated run (:data:`NOT_CHECKED`), all optional. An
analysis option given on the command line must agree with the expected file's; one that
only changes the drawing applies. Exit status 0 nothing moved,
:data:`~dxfturn.cli.helpers.EXIT_MOVED` something moved, 2 a problem with the input or
the options.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import click
from click.core import ParameterSource

from dxfturn.cli.helpers import EXIT_MOVED, Status, expected_target, fail, output_paths
from dxfturn.cli.options import RUN_OPTIONS, field_of, options, to_options
from dxfturn.io.files import OutputLock, write_report
from dxfturn.regress.expected import DRAWING_ONLY
from dxfturn.regress.moved import compare, entity_lines, input_notes
from dxfturn.regress.recorded import run_inputs, same_value
from dxfturn.regress.store import cache_dir, load_expected
from dxfturn.rules.aircraft import find_aircraft

#: run's options that check does not take
NOT_CHECKED = ("in_place", "fail_on_violation", "save_expected", "fleet", "strict", "verbose")
#: what check writes or prints: the expected file records none of them (nor the cache)
CHECK_OUTPUTS = ("output", "report", "preview", "quiet", "preview_pages", "no_cache")
#: run's options as check takes them, in run's order
CHECK_OPTIONS = tuple(name for name in RUN_OPTIONS if name not in NOT_CHECKED)
#: what check says of the options whose meaning differs from run's
_CHECK_HELP = {
    "output": {"help": "Also write the result drawing (and its report beside it); check writes none without it."},
    "report": {"help": "Also write the JSON report of the new run."},
    "cache": {"help": "The cache of movement results to reuse and add to (default: FILE.cache beside the "
                      "--expect FILE when run's --save-expected wrote one); changes no result."},
    "no_cache": {"help": "Analyse every movement again: neither read nor write the cache."},
}


@click.command("check")
@click.argument("input", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--expect", "expect", required=True, type=click.Path(dir_okay=False, path_type=Path), metavar="FILE",
              help="Expected results, written by `dxfturn run IN.dxf ... --save-expected FILE`.")
@options(*CHECK_OPTIONS, **_CHECK_HELP)
@click.pass_context
def check_cmd(ctx: click.Context, input: Path, expect: Path, **given: Any) -> None:
    """Run INPUT again with the options recorded in the expected file and list what moved.

    Margins, violations, verdicts and fillet numbers are compared with the file's
    tolerances. No other option is needed; one of run's options given here must agree
    with the file. Writes no drawing unless -o is given. Exit status 0 nothing moved,
    1 something moved, 2 a problem with the input or the options.
    """
    from dxfturn import pipeline     # lazily: importing the command line loads no pipeline

    expected = load_expected(expect)
    options, aircraft = _agreed_options(ctx, given, *run_inputs(expected), expect)
    output, report, preview, quiet, preview_pages, no_cache = (given[k] for k in CHECK_OUTPUTS)
    # the movements whose inputs are unchanged come from the store (identical results):
    # --cache DIR, or the one run's --save-expected left beside the file (none is made)
    beside = cache_dir(expect)
    options.cache = None if no_cache else (options.cache or (beside if beside.is_dir() else None))
    options.draw = output is not None       # without -o nothing is drawn: the report is the same
    if output is not None:
        output, report = output_paths(input, output, False, report, preview)
    elif preview is not None:
        fail("--preview renders the output drawing: give -o OUT.dxf as well")
    elif not input.is_file():
        fail(f"input drawing {input} not found")
    elif report is not None:
        expected_target(report, input, expect, option="--report")
    status = Status(quiet)
    result = pipeline.run(input, aircraft, options, progress=status)
    cached = result.cache_stats
    if output is not None:
        rep = pipeline.write(result, output, report, preview, progress=status, preview_pages=preview_pages)
    else:
        rep = result.report()
    if cached is not None:
        rep["cache"] = cached.entry()      # the report says what was reused; no result differs
    if report is not None and (output is None or cached is not None):
        with OutputLock(report):     # as run's output set: one run writes it at a time
            write_report(rep, report)
    status.done()
    if cached is not None:
        for w in cached.warnings:
            click.echo(f"warning: {w}", err=True)
        click.echo(cached.line())
    _print_moves(ctx, expected, rep, expect)


def _print_moves(ctx: click.Context, expected: dict, rep: dict, expect: Path) -> None:
    """The notes, every move and the one closing line; exit :data:`EXIT_MOVED` when
    something moved."""
    for note in input_notes(expected, rep):
        click.echo(f"note: {note}", err=True)
    # what changed in the drawing, beside what moved in the results (not a move itself)
    for line in entity_lines(expected, rep):
        click.echo(f"drawing: {line}")
    moves = compare(expected, rep)
    for m in moves:
        click.echo(str(m))
    routes = len(expected["results"]["routes"])
    # a check that passes repeats the saved run, failing or incomplete as it was: say which
    reasons = rep.get("incomplete_reasons") or []
    for reason in reasons:
        click.echo(f"not checked: {reason}")
    verdict = f"the run's verdict: {rep['verdict']}" + (f" ({len(reasons)} thing{'s' * (len(reasons) != 1)} not "
                                                       "checked, above)" if reasons else "")
    if moves:
        click.echo(f"check FAILED: {len(moves)} move{'s' * (len(moves) != 1)} beyond the tolerances of {expect} "
                   f"({routes} routes expected); {verdict}")
        ctx.exit(EXIT_MOVED)
    click.echo(f"check passed: nothing moved beyond the tolerances of {expect} ({routes} routes); {verdict}")


def _agreed_options(ctx: click.Context, given: dict, options: Any, aircraft: str, expect: Path) -> tuple[Any, str]:
    """The expected file's options and aircraft, with what the command line adds.

    An analysis option given on the command line must agree with the file; one that
    only changes the drawing (``--snapshot-every``, ``--no-envelope``) applies.
    """
    wrong, mine = [], None
    for param in ctx.command.params:
        name = param.name
        if name in ("input", "expect", *CHECK_OUTPUTS) or \
                ctx.get_parameter_source(name) not in (ParameterSource.COMMANDLINE, ParameterSource.ENVIRONMENT):
            continue
        field, flag = field_of(name), param.opts[0]
        if field == "aircraft":
            if find_aircraft(given[name]).code != find_aircraft(aircraft).code:
                wrong.append(f"{flag} {given[name]} (the file's aircraft is {aircraft})")
            continue
        if not hasattr(options, field):
            fail(f"{flag}: check does not take it (the expected file holds no such option); leave it out")
        mine = mine or to_options(given)
        if field in DRAWING_ONLY:
            setattr(options, field, getattr(mine, field))
        elif not same_value(getattr(mine, field), getattr(options, field)):
            wrong.append(f"{flag} gives {field} = {getattr(mine, field)!r}, the file has {getattr(options, field)!r}")
    if wrong:
        fail(f"the command line contradicts the expected file {expect}: {'; '.join(wrong)}. A check repeats the "
             "file's run: leave these options out, or save new expected results with `dxfturn run ... "
             "--save-expected`")
    return options, aircraft
