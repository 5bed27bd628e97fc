"""The ``dxfturn`` command line (a thin adapter over the core, laid out like rio).

``dxfturn IN.dxf --aircraft B744`` runs the analysis (the ``run`` command, which is
the default); ``dxfturn aircraft list|show`` browses the aircraft library;
``dxfturn fillet`` computes fillet figures without a drawing; ``dxfturn check IN.dxf
--expect FILE`` repeats a run saved with ``--save-expected FILE`` and lists what moved.

Exit status: 0 success, 1 violations found with ``--fail-on-violation`` (or results
that moved, for ``check``), 2 usage or
input errors (with a message that says what to do), 3 an internal error (a bug).
"""
from __future__ import annotations

import copy
import json
import math
import os
import shutil
import sys
import traceback
from pathlib import Path

import click

from dxfturn import __version__
from dxfturn.errors import DxfturnError

EXIT_VIOLATIONS = 1
EXIT_USAGE = 2
EXIT_BUG = 3


class DefaultGroup(click.Group):
    """A group whose first argument, when it is not a command name, goes to ``run``."""

    def parse_args(self, ctx, args):
        if args and args[0] not in self.commands and args[0] not in ("--help", "-h", "--version"):
            args = ["run", *args]
        return super().parse_args(ctx, args)

    def invoke(self, ctx):
        # user errors become a message and exit status 2, also under click's CliRunner
        try:
            return super().invoke(ctx)
        except DxfturnError as exc:
            click.echo(f"error: {exc}", err=True)
            ctx.exit(EXIT_USAGE)


@click.group(cls=DefaultGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="dxfturn")
def cli():
    """Aircraft ground-manoeuvre analysis on DXF drawings.

    \b
    dxfturn IN.dxf --aircraft B744     sweep the aircraft along the centerlines
    dxfturn aircraft list              the aircraft library
    dxfturn aircraft show A388         one aircraft's data and sources
    dxfturn fillet --aircraft B744 --angle 90 --radius 45.6 --width 23
    dxfturn check IN.dxf --expect expected.json   what moved since --save-expected
    """


def _fail(message: str):
    raise DxfturnError(message)


# -- run ------------------------------------------------------------------------------

@cli.command("run")
@click.argument("input", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--aircraft", "-a", "aircraft_name",
              help="Aircraft: ICAO code (B744), FAA designator, common name (747-400) or a TOML file; "
                   "several separated by commas (A320,B744,A388) analyse a fleet in one run.")
@click.option("--fleet", type=click.Path(exists=True, dir_okay=False, path_type=Path),
              help="A fleet file (TOML: aircraft = [\"A320\", \"B744\", \"my/A35K.toml\"]) instead of --aircraft.")
@click.option("--output", "-o", type=click.Path(dir_okay=False, path_type=Path),
              help="Output DXF (default: INPUT_dxfturn.dxf beside the input).")
@click.option("--in-place", is_flag=True, help="Write the result into the input file itself.")
@click.option("--report", type=click.Path(dir_okay=False, path_type=Path),
              help="JSON report (default: beside the output, same name with .json).")
@click.option("--preview", type=click.Path(dir_okay=False, path_type=Path),
              help="Also draw a preview: an overview with legend, scale bar and numbered violation places "
                   "(.png, .svg or .pdf).")
@click.option("--preview-pages", type=click.IntRange(min=0), metavar="N",
              help="Inset pages of the preview, one per worst place (default 6): in the PDF, or as NAME-1.png ...")
@click.option("--route", "routes", multiple=True, metavar="HANDLE",
              help="Analyse only the route holding this entity handle (repeatable; default all).")
@click.option("--centerline-layer", multiple=True, help="Layer(s) holding the centerlines (default from --layers).")
@click.option("--pavement-layer", multiple=True, help="Layer(s) holding the pavement outlines.")
@click.option("--exclusion-layer", multiple=True, help="Layer(s) holding unpaved islands.")
@click.option("--obstacle-layer", multiple=True, help="Layer(s) holding obstacles.")
@click.option("--no-obstacles", is_flag=True,
              help="The drawing has no obstacles near the routes: read none and leave the wingtip clearance "
                   "check out knowingly (without it, a run that finds no obstacles is incomplete).")
@click.option("--layers", "layer_template", default="default", show_default=True,
              help="Layer template: default, ncs (US National CAD Standard style) or a TOML file.")
@click.option("--guide", type=click.Choice(["cockpit", "nose"]), default="cockpit", show_default=True,
              help="Aircraft point kept on the centerline (ICAO and FAA design: cockpit).")
@click.option("--guide-offset", type=float, default=0.0, show_default=True,
              help="The guided point follows the centerline offset sideways by this much (left positive).")
@click.option("--reverse", is_flag=True, help="Travel the routes against their drawn direction.")
@click.option("--both-directions", is_flag=True, help="Travel each route both ways (layers per direction).")
@click.option("--step", type=float,
              help="Drawing density of the tracks (default 1 m); changes no result.")
@click.option("--snapshot-every", type=float,
              help="Distance between aircraft outline snapshots (default 50 m).")
@click.option("--no-envelope", is_flag=True, help="Do not draw the swept envelope.")
@click.option("--plot-scale", default="1:1000", show_default=True, metavar="1:N",
              help="Plot scale the drawing is sized for: text 2.5 mm, dashes and detail on paper at 1:N.")
@click.option("--detail", type=click.Choice(["coarse", "normal", "fine"]), default="normal", show_default=True,
              help="Chord tolerance of the drawn tracks: 0.2, 0.05, 0.01 mm on paper (5 cm at 1:1000 normal).")
@click.option("--units", help="Drawing units when $INSUNITS is missing or wrong (m, ft, usft, mm...).")
@click.option("--chain-tolerance", type=float,
              help="Largest gap closed when joining LINE/ARC chains (default 0.01 m).")
@click.option("--standard", type=click.Choice(["icao", "icao-2013", "faa"]),
              help="Rule for the margins and fillets (default: faa for a drawing in feet, else icao).")
@click.option("--context", type=click.Choice(["taxiway", "apron-taxiway", "stand-taxilane", "stand"]),
              help="Where the aircraft moves, setting the wingtip clearance (default: the layer template's "
                   "context for each centerline layer, else taxiway).")
@click.option("--margin", type=float, help="Gear edge margin M, overriding the standard.")
@click.option("--wingtip-clearance", type=float, help="Wingtip clearance C, overriding the standard.")
@click.option("--fillet", "fillet_method",
              type=click.Choice(["default", "icao", "icao-composite", "faa", "exact", "all", "none"]),
              default="default", show_default=True,
              help="Fillet proposals for every curve, each on its own layer. default: the standard's own "
                   "method and the exact fillet (icao + exact, or faa + exact).")
@click.option("--taxiway-width", type=float,
              help="Taxiway width X for the fillets (default: measured from the pavement, else the standard's).")
@click.option("--two-way", is_flag=True, help="Taxiways are used both ways: both directions are swept and checked and the fillets proved for both.")
@click.option("--m1", type=float,
              help="Reduced margin M1 of the ICAO composite fillet (default 1.5 m).")
@click.option("--network/--pieces", "network", default=None,
              help="Analyse the centerlines as a network (the default when they meet one another): every "
                   "centerline both ways and every movement from one onto another, each with its real approach. "
                   "--pieces: every polyline is a route of its own.")
@click.option("--snap", type=float,
              help="Network: centerline ends this close to another centerline meet it (default 0.5 m).")
@click.option("--max-kink", type=float, default=3.0, show_default=True,
              help="Network: largest change of direction (degrees) driven straight through a node.")
@click.option("--ignore-type", "ignore_types", multiple=True, metavar="TYPE",
              help="An entity type (e.g. 3DSOLID, XLINE) the reader refuses that may stay unread: listed in "
                   "the report, but the run is not incomplete because of it. Repeatable.")
@click.option("--path", "path", metavar="H1,H2,...",
              help="Only the taxi route through the entities with these handles, in that order.")
@click.option("--from", "from_point", metavar="X,Y", help="With --to: only the shortest drivable path between "
              "two points of the network (drawing coordinates), e.g. from a stand to a holding point.")
@click.option("--to", "to_point", metavar="X,Y", help="See --from.")
@click.option("--jobs", "-j", type=int, default=1, show_default=True,
              help="Processes for the routes, movements and fillet designs (0: every core); results are the same.")
@click.option("--fail-on-violation", is_flag=True,
              help="Exit with status 1 when any violation is found, 2 when the run is incomplete (something "
                   "could not be checked) (for regression tests of drawings).")
@click.option("--strict", is_flag=True,
              help="Exit with status 2 when any warning changes what was checked (an incomplete check, "
                   "assumed units, a repaired drawing), even without violations.")
@click.option("--verbose", "-v", is_flag=True, help="The per-route detail: curves, fillet figures, violations.")
@click.option("--quiet", "-q", is_flag=True, help="No summary, no progress (warnings are still printed).")
@click.option("--save-expected", type=click.Path(dir_okay=False, path_type=Path), metavar="FILE",
              help="Also write the results a designer signs off on to FILE, for `dxfturn check IN.dxf --expect FILE`.")
def run_cmd(input, aircraft_name, fleet, output, in_place, report, preview, preview_pages, routes, centerline_layer,
            pavement_layer, exclusion_layer, obstacle_layer, no_obstacles, layer_template, guide, guide_offset,
            reverse, both_directions, step, snapshot_every, no_envelope, plot_scale, detail, units, chain_tolerance,
            standard, context, margin, wingtip_clearance, fillet_method, taxiway_width, two_way, m1,
            network, snap, max_kink, ignore_types, path, from_point, to_point, jobs, fail_on_violation, strict, verbose, quiet,
            save_expected):
    """Sweep an aircraft along the centerlines of INPUT and write the result drawing.

    Lengths given here (offsets, step, margins) are in the drawing's units.
    """
    from dxfturn import pipeline
    from dxfturn.present.report import summary

    if aircraft_name and fleet:
        _fail("--aircraft and --fleet exclude each other: list every aircraft in the fleet file, or give "
              "them to --aircraft separated by commas")
    if not (aircraft_name or fleet):
        _fail("name the aircraft: --aircraft B744 (or several, --aircraft A320,B744), or a --fleet file")
    if fleet:
        from dxfturn.pipeline import _is_fleet_file

        if not _is_fleet_file(fleet):
            _fail(f"--fleet {fleet}: not a fleet file; it needs a list `aircraft = [\"A320\", \"B744\"]`")
        aircraft_name = str(fleet)
    if save_expected is not None and len(pipeline.fleet_aircraft(aircraft_name)) > 1:
        _fail("--save-expected pins one aircraft: run it once per aircraft of the fleet")
    if in_place and output:
        _fail("--in-place and --output exclude each other: pick one")
    options = _run_options(**click.get_current_context().params)
    options.validate()       # before any file is looked at
    if preview_pages is not None and preview is None:
        _fail("--preview-pages draws pages of the preview: give --preview FILE too")
    out, report_path = _output_paths(input, output, in_place, report, preview)
    if save_expected is not None:
        _expected_target(save_expected, input, out, report_path, preview)
    status = _Status(quiet)
    result = pipeline.run(input, aircraft_name, options, progress=status)
    if in_place:
        # the designer's drawing is replaced: keep the previous version beside it
        backup = input.with_name(input.name + ".dxfturn-backup")
        try:
            shutil.copy2(input, backup)
        except OSError as exc:
            _fail(f"cannot keep a backup of {input} as {backup} ({exc.strerror or exc}); nothing was written")
    rep = pipeline.write(result, out, report_path, preview, progress=status, preview_pages=preview_pages)
    if save_expected is not None:
        from dxfturn.regress.expect import expected_from_report, save_expected as save

        save(expected_from_report(rep, options, aircraft_name), save_expected)
    status.done()
    if not quiet:
        click.echo(summary(rep, verbose=verbose))
        if "preview" in rep:
            from dxfturn.io.preview import summary_lines

            click.echo("\n" + "\n".join(summary_lines(rep["preview"])))
        click.echo(f"\nwrote {out} and {report_path}" + (" and the preview" if "preview" in rep else "")
                   + (f" and {save_expected}" if save_expected else ""))
    else:
        # quiet hides the summary, never a warning: one may change what was checked
        for w in rep["warnings"]:
            click.echo(f"warning: {w}", err=True)
        if rep["verdict"] != "pass":
            from dxfturn.present.report import verdict_line

            click.echo(verdict_line(rep), err=True)
    ctx = click.get_current_context()
    if fail_on_violation and result.failed:
        if not quiet:
            click.echo(f"{result.failed} violation{'s' * (result.failed != 1)}: exit status {EXIT_VIOLATIONS}",
                       err=True)
        ctx.exit(EXIT_VIOLATIONS)
    if (fail_on_violation or strict) and result.incomplete:
        click.echo(f"incomplete: {len(result.incomplete)} thing(s) not checked: exit status {EXIT_USAGE}", err=True)
        ctx.exit(EXIT_USAGE)
    if strict and result.caveats:
        click.echo(f"--strict: {len(result.caveats)} warning(s) change what was checked: exit status {EXIT_USAGE}",
                   err=True)
        ctx.exit(EXIT_USAGE)


def _run_options(*, layer_template, centerline_layer, pavement_layer, exclusion_layer, obstacle_layer, no_obstacles,
                 routes,
                 units, chain_tolerance, guide, guide_offset, reverse, both_directions, step, snapshot_every,
                 no_envelope, standard, context, margin, wingtip_clearance, fillet_method, taxiway_width, two_way,
                 m1, network, snap, max_kink, path, from_point, to_point, jobs=1, ignore_types=(), plot_scale="1:1000",
                 detail="normal", **_):
    """The analysis options of ``run``'s command line (``check`` reads them the same way)."""
    from dxfturn import pipeline

    if reverse and both_directions:
        _fail("--reverse and --both-directions exclude each other: pick one")
    return pipeline.Options(
        layers=layer_template, centerline_layers=centerline_layer, pavement_layers=pavement_layer,
        exclusion_layers=exclusion_layer, obstacle_layers=obstacle_layer, no_obstacles=no_obstacles,
        routes=routes, units=units,
        chain_tolerance=chain_tolerance, guide=guide, guide_offset=guide_offset, step=step,
        snapshot_every=snapshot_every, envelope=not no_envelope, plot_scale=plot_scale, detail=detail,
        directions=("FWD", "REV") if both_directions else (("REV",) if reverse else ("FWD",)),
        standard=standard, context=context, margin=margin, wingtip_clearance=wingtip_clearance,
        fillets=fillet_method, taxiway_width=taxiway_width, two_way=two_way, m1=m1, network=network, snap=snap,
        max_kink=max_kink, jobs=jobs, ignore_types=tuple(t.strip().upper() for t in ignore_types if t.strip()),
        path=tuple(h.strip() for h in path.split(",") if h.strip()) if path else (),
        from_point=_point("--from", from_point), to_point=_point("--to", to_point))


def _point(name, text):
    """An X,Y option as a pair of finite numbers."""
    if text is None:
        return None
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError:
        _fail(f"{name} {text!r}: give a point as X,Y in drawing coordinates, e.g. {name} 1250.5,830")
    if not (math.isfinite(x) and math.isfinite(y)):
        _fail(f"{name} {text!r}: the coordinates must be finite numbers")
    return (x, y)


def _output_paths(input, output, in_place, report, preview):
    """The output drawing and report paths, checked before anything is computed: three
    different writable files, none of them the input (unless ``--in-place``)."""
    try:
        found, folder = input.is_file(), input.is_dir()
    except OSError as exc:
        _fail(f"input drawing {input} cannot be reached ({exc.strerror or exc}); check the permissions of its "
              "folders")
    if folder:
        _fail(f"input {input} is a folder, not a drawing; give the path of a .dxf file")
    if not found:
        _fail(f"input drawing {input} not found" if not input.exists() else
              f"input {input} is not a regular file; give the path of a .dxf drawing")
    out = input if in_place else (output or input.with_name(f"{input.stem}_dxfturn.dxf"))
    if in_place and not input.stat().st_mode & 0o222:
        _fail(f"{input} is read-only: dxfturn does not overwrite it; give -o for a new drawing")
    if not in_place and out.resolve() == input.resolve():
        _fail(f"the output {out} is the input drawing: give another --output, or --in-place to overwrite it")
    if not out.name or (report is not None and not report.name) or (preview is not None and not preview.name):
        _fail("an output path is empty: give a file name")
    report_path = report or out.with_suffix(".json")
    from dxfturn.io.files import check_target

    for p in (out, report_path, preview):
        if p is not None and not _writable_place(p):
            _fail(f"cannot write {p}: its folder {p.parent} does not exist or is not a folder")
        if p is not None:
            check_target(p)
    targets = [("--report", report_path), ("--preview", preview)]
    for name, p in targets:
        if p is not None and p.resolve() in (input.resolve(), out.resolve()):
            _fail(f"{name} {p} would overwrite the {'input drawing' if p.resolve() == input.resolve() else 'output drawing'}; "
                  "give another file name")
    if preview is not None and report_path.resolve() == preview.resolve():
        _fail("--report and --preview name the same file; give two file names")
    if preview is not None and preview.suffix.lower() not in (".png", ".svg", ".pdf"):
        _fail(f"--preview {preview}: the preview is written as .png (or .svg, .pdf); give one of those")
    return out, report_path


def _writable_place(path: Path) -> bool:
    """True when ``path``'s folder exists as a folder, or can be made under one."""
    for parent in (path.parent, *path.parent.parents):
        if parent.exists():
            return parent.is_dir()
    return False


class _Status:
    """One progress line on stderr, rewritten in place on a terminal."""

    def __init__(self, quiet: bool):
        self.quiet = quiet
        self.tty = sys.stderr.isatty()

    def __call__(self, text: str):
        if self.quiet:
            return
        if self.tty:
            click.echo(f"\r\033[K{text}", err=True, nl=False)
        else:
            click.echo(text, err=True)

    def done(self):
        if not self.quiet and self.tty:
            click.echo("\r\033[K", err=True, nl=False)


def _expected_target(path: Path, *taken, option="--save-expected"):
    """A JSON file of its own (none of ``taken``) in a folder that exists."""
    from dxfturn.io.files import check_target

    if not path.name or path.suffix.lower() in (".dxf", ".png", ".svg", ".pdf"):
        _fail(f"{option} {path}: give a .json file name")
    if any(t is not None and path.resolve() == t.resolve() for t in taken):
        _fail(f"{option} {path} would overwrite another file of this run; give another name")
    if not _writable_place(path):
        _fail(f"cannot write {path}: its folder {path.parent} does not exist or is not a folder")
    check_target(path)


# -- regression check ------------------------------------------------------------------------

EXIT_MOVED = 1
# run's options that check does not take
_NOT_CHECKED = ("input", "in_place", "fail_on_violation", "save_expected", "fleet", "strict", "verbose")
# what check writes or prints: the file records none of them
_CHECK_OUTPUTS = ("output", "report", "preview", "quiet", "preview_pages")
# run's option names whose Options field is named otherwise
_OPTION_FIELDS = {"aircraft_name": "aircraft", "layer_template": "layers", "centerline_layer": "centerline_layers",
                  "pavement_layer": "pavement_layers", "exclusion_layer": "exclusion_layers",
                  "obstacle_layer": "obstacle_layers", "reverse": "directions", "both_directions": "directions",
                  "no_envelope": "envelope", "fillet_method": "fillets"}


@cli.command("check")
@click.argument("input", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--expect", "expect", required=True, type=click.Path(dir_okay=False, path_type=Path), metavar="FILE",
              help="Expected results, written by `dxfturn run IN.dxf ... --save-expected FILE`.")
@click.pass_context
def check_cmd(ctx, input, expect, **given):
    """Run INPUT again with the options recorded in the expected file and list what moved.

    Margins, violations, verdicts and fillet numbers are compared with the file's
    tolerances. No other option is needed; one of run's options given here must agree
    with the file. Writes no drawing unless -o is given. Exit status 0 nothing moved,
    1 something moved, 2 a problem with the input or the options.
    """
    from dxfturn import pipeline
    from dxfturn.regress.expect import compare, input_notes, load_expected, run_inputs

    expected = load_expected(expect)
    options, aircraft = _agreed_options(ctx, given, *run_inputs(expected), expect)
    output, report, preview, quiet, preview_pages = (given[k] for k in _CHECK_OUTPUTS)
    if output is not None:
        output, report = _output_paths(input, output, False, report, preview)
    elif preview is not None:
        _fail("--preview renders the output drawing: give -o OUT.dxf as well")
    elif not input.is_file():
        _fail(f"input drawing {input} not found")
    elif report is not None:
        _expected_target(report, input, expect, option="--report")
    status = _Status(quiet)
    result = pipeline.run(input, aircraft, options, progress=status)
    if output is not None:
        rep = pipeline.write(result, output, report, preview, progress=status, preview_pages=preview_pages)
    else:
        rep = result.report()
        if report is not None:
            from dxfturn.present.report import write_report

            write_report(rep, report)
    status.done()
    for note in input_notes(expected, rep):
        click.echo(f"note: {note}", err=True)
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


def _agreed_options(ctx, given, options, aircraft, expect):
    """The expected file's options and aircraft, with what the command line adds.

    An analysis option given on the command line must agree with the file; one that
    only changes the drawing (``--snapshot-every``, ``--no-envelope``) applies.
    """
    from click.core import ParameterSource

    from dxfturn.regress.expect import DRAWING_ONLY, same_value

    wrong, mine = [], None
    for param in ctx.command.params:
        name = param.name
        if name in ("input", "expect", *_CHECK_OUTPUTS) or \
                ctx.get_parameter_source(name) not in (ParameterSource.COMMANDLINE, ParameterSource.ENVIRONMENT):
            continue
        field, flag = _OPTION_FIELDS.get(name, name), param.opts[0]
        if field == "aircraft":
            from dxfturn.rules.aircraft import find_aircraft

            if find_aircraft(given[name]).code != find_aircraft(aircraft).code:
                wrong.append(f"{flag} {given[name]} (the file's aircraft is {aircraft})")
            continue
        if not hasattr(options, field):
            _fail(f"{flag}: check does not take it (the expected file holds no such option); leave it out")
        mine = mine or _run_options(**given)
        if field in DRAWING_ONLY:
            setattr(options, field, getattr(mine, field))
        elif not same_value(getattr(mine, field), getattr(options, field)):
            wrong.append(f"{flag} gives {field} = {getattr(mine, field)!r}, the file has {getattr(options, field)!r}")
    if wrong:
        _fail(f"the command line contradicts the expected file {expect}: {'; '.join(wrong)}. A check repeats the "
              "file's run: leave these options out, or save new expected results with `dxfturn run ... "
              "--save-expected`")
    return options, aircraft


def _optional(param):
    """A copy of one of run's parameters that check takes without requiring it."""
    param = copy.copy(param)
    param.required = False
    if param.name == "output":
        param.help = "Also write the result drawing (and its report beside it); check writes none without it."
    elif param.name == "report":
        param.help = "Also write the JSON report of the new run."
    return param


check_cmd.params.extend(_optional(p) for p in run_cmd.params if p.name not in _NOT_CHECKED)


# -- fillet calculator ---------------------------------------------------------------------

@cli.command("fillet")
@click.option("--aircraft", "-a", "aircraft_name", required=True, help="Aircraft code, name or TOML file.")
@click.option("--angle", type=float, required=True, help="Change of direction of the turn, degrees.")
@click.option("--radius", type=float, required=True, help="Centerline radius R.")
@click.option("--width", type=float, required=True, help="Taxiway width X.")
@click.option("--margin", type=float, help="Gear edge margin M (default from --standard).")
@click.option("--method", type=click.Choice(["icao", "icao-composite", "faa", "exact", "all"]), default="all",
              show_default=True)
@click.option("--guide", type=click.Choice(["cockpit", "nose"]), default="cockpit", show_default=True)
@click.option("--standard", type=click.Choice(["icao", "icao-2013", "faa"]),
              help="Rule for the default margin (default: faa with --units ft, else icao).")
@click.option("--m1", type=float, help="Reduced margin of the composite fillet, in --units (default 1.5 m).")
@click.option("--right", is_flag=True, help="A right turn (default left; the figures are the mirror image).")
@click.option("--two-way", is_flag=True, help="The taxiway is used both ways (the exact fillet serves both).")
@click.option("--units", type=click.Choice(["m", "ft"]), default="m", show_default=True,
              help="Units of --radius, --width, --margin and --m1, and of the results (angles in degrees).")
@click.option("--json", "as_json", is_flag=True, help="Print a JSON object instead of a table.")
def fillet_cmd(aircraft_name, angle, radius, width, margin, method, guide, standard, m1, right, two_way,
               units, as_json):
    """Fillet figures for a textbook turn, without a drawing.

    ICAO arc-and-tangent (lambda_max, r, lambda_allowed, beta_max, beta_residual, F, l),
    the ICAO composite variant, the FAA analytic method (A_max, B_max, F, L), the 13A TDG
    table row, and the exact fillet; each proposal proved by re-sweeping the aircraft.
    """
    import math

    from dxfturn.rules.aircraft import find_aircraft
    from dxfturn.fillets.fillet import calculate
    from dxfturn.fillets.handbook import DEFAULT_M1
    from dxfturn.present.report import calculator_entry, calculator_table
    from dxfturn.rules.standards import default_standard
    from dxfturn.units import parse_units

    if not all(math.isfinite(v) for v in (angle, radius, width)):
        _fail("--angle, --radius and --width must be finite numbers")
    if angle < 2 or angle > 360 or radius <= 0 or width <= 0:
        _fail("--angle must be in [2, 360] degrees (smaller changes of direction are not curves) "
              "and --radius, --width positive")
    for name, value in (("--margin", margin), ("--m1", m1)):
        if value is not None and not (math.isfinite(value) and value > 0):
            _fail(f"{name} must be a positive number")
    standard, _ = default_standard(standard, units)
    ac = find_aircraft(aircraft_name)
    if m1 is None:
        m1 = DEFAULT_M1 / parse_units(units).metres   # 1.5 m, given in --units
    res = calculator_entry(calculate(ac, angle, radius, width, margin=margin, method=method, guide=guide,
                                     standard=standard, m1=m1, left=not right, units=units,
                                     both_directions=two_way))
    if as_json:
        click.echo(json.dumps(res, indent=2, default=_json_default, allow_nan=False))
    else:
        click.echo(calculator_table(res))


def _json_default(obj):
    import numpy as np

    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


# -- aircraft ---------------------------------------------------------------------------

@cli.group("aircraft")
def aircraft_group():
    """Browse the aircraft library."""


@aircraft_group.command("list")
@click.argument("filter", required=False)
@click.option("--code-letter", help="Only this ICAO aerodrome reference code letter (A-F).")
@click.option("--tdg", help="Only this FAA taxiway design group (1A, 1B, 2A, 2B, 3, 4, 5, 6).")
@click.option("--adg", help="Only this FAA airplane design group (I-VI).")
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of a table.")
def aircraft_list(filter, code_letter, tdg, adg, as_json):
    """List the library, optionally filtered by a text in code, name or maker."""
    from dxfturn.rules.aircraft import list_aircraft

    for name, value, allowed in (("--code-letter", code_letter, "A B C D E F"),
                                 ("--tdg", tdg, "1A 1B 2A 2B 3 4 5 6 7"),
                                 ("--adg", adg, "I II III IV V VI")):
        if value is not None and value.upper() not in allowed.split():
            _fail(f"{name} {value!r} is not one of {allowed}")
    found = list_aircraft(filter, code_letter=code_letter, tdg=tdg, adg=adg)
    if as_json:
        click.echo(json.dumps([a.summary() for a in found], indent=2))
        return
    click.echo(f"{'code':<6} {'name':<42} {'d m':>7} {'T m':>6} {'span m':>7} {'ICAO':>4} {'ADG':>4} {'TDG':>4}")
    for a in found:
        c = a.classification
        click.echo(f"{a.code:<6} {a.name[:42]:<42} {a.cockpit_to_main_gear:>7.2f} {a.main_gear_width:>6.2f} "
                   f"{(a.wingspan or float('nan')):>7.2f} {c.get('icao_code_letter') or '-':>4} "
                   f"{c.get('faa_adg') or '-':>4} {c.get('faa_tdg') or '-':>4}")
    click.echo(f"{len(found)} aircraft")


@aircraft_group.command("show")
@click.argument("name")
@click.option("--json", "as_json", is_flag=True, help="Print JSON.")
def aircraft_show(name, as_json):
    """Dimensions, classification and sources of one aircraft.

    Every field says where it comes from: source (cited in the file), estimated,
    default (what a run uses when no source gives it), uncited (given without a
    citation) or absent. An implausible file is refused with what to fix.
    """
    import dataclasses

    from dxfturn.rules.aircraft import find_aircraft

    a = find_aircraft(name)
    if as_json:
        data = a.summary()
        data.update(sources=a.sources, gear_legs=[dataclasses.asdict(g) for g in a.gear_legs],
                    classification=a.classification, tail_height=a.tail_height)
        click.echo(json.dumps(data, indent=2, default=str))
        return

    def row(label, value, field, unit="m"):
        val = "-" if value is None else (f"{value:.3f} {unit}" if isinstance(value, float) else f"{value} {unit}")
        click.echo(f"  {label:<34} {val:<14} ({a.provenance.get(field, 'absent')})")
    click.echo(f"{a.code}: {a.name}" + (f" ({a.manufacturer})" if a.manufacturer else ""))
    if a.aliases:
        click.echo(f"  also known as: {', '.join(a.aliases)}")
    row("cockpit to main gear d (CMG)", a.cockpit_to_main_gear, "cockpit_to_main_gear")
    row("main gear width T (MGW)", a.main_gear_width, "main_gear_width")
    row("main gear track", a.main_gear_track, "main_gear_track")
    row("nose gear to main gear w", a.nose_gear_to_main_gear, "nose_gear_to_main_gear")
    row("wingspan", a.wingspan, "wingspan")
    row("length", a.length, "length")
    row("tail height", a.tail_height, "tail_height")
    row("max nose steering angle", a.max_steering_angle, "max_steering_angle", "deg")
    for leg in a.gear_legs:
        click.echo(f"  gear leg {leg.name:<25} x {leg.x:+.3f} m, outer tyre edge {leg.y_outer:.3f} m "
                   f"({a.provenance.get('gear', 'absent')})")
    click.echo(f"  {'plan outline':<34} {len(a.outline)} points, wingtip at y {a.wingtip[1]:.3f} m "
               f"({a.provenance.get('outline', 'absent')})")
    c = a.classification
    click.echo(f"  ICAO code letter {c.get('icao_code_letter') or '-'}, FAA ADG {c.get('faa_adg') or '-'}, "
               f"TDG {c.get('faa_tdg') or '-'} ({'FAA-assigned' if c.get('faa_tdg_source') == 'faa' else 'computed'})")
    if a.sources:
        click.echo("  sources:")
        for k, v in a.sources.items():
            click.echo(f"    {k}: {v}")
    for note in a.corrections:
        click.echo(f"  corrected: {note}")
    for w in a.warnings:
        click.echo(f"  warning: {w}")
    if a.path:
        click.echo(f"  file: {a.path}")


# -- entry point ---------------------------------------------------------------------------

def main(argv=None):
    """Console entry point: runs the group and turns errors into messages and exit codes."""
    try:
        rv = cli.main(args=argv, prog_name="dxfturn", standalone_mode=False)
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except click.ClickException as exc:
        exc.show()
        return EXIT_USAGE
    except click.exceptions.Abort:
        click.echo("aborted", err=True)
        return EXIT_USAGE
    except DxfturnError as exc:
        click.echo(f"error: {exc}", err=True)
        return EXIT_USAGE
    except KeyboardInterrupt:
        click.echo("interrupted; the output was not written", err=True)
        return EXIT_USAGE
    except Exception:  # noqa: BLE001 - the last line of defence: no bare traceback for a designer
        if os.environ.get("DXFTURN_DEBUG"):
            traceback.print_exc()
        else:
            click.echo("dxfturn hit an internal error (a bug). Run again with DXFTURN_DEBUG=1 to see the "
                       "traceback and please report it with the drawing.", err=True)
        return EXIT_BUG
    return rv if isinstance(rv, int) else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
