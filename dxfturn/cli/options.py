"""The registry of the command line's options: each option defined once (like rio's
``rio/options.py``), and the one translation of their values into
:class:`dxfturn.pipeline.Options`.

A command takes its options with :func:`options` (``@options("guide", "margin")``) and
may change what it says about one with :func:`option` (``option("margin", help=...)``);
every command gets options of its own, so no command changes another's. Choice lists come
from the code's own constants (:data:`dxfturn.fillets.fillet.METHODS`,
:data:`dxfturn.rules.standards.CONTEXTS`, :data:`dxfturn.present.annotation.DETAIL`, the
guide points :data:`dxfturn.regress.recorded.GUIDES` the expected files are checked
against), and
the defaults of the analysis options from the fields of ``Options``. Those are read when
a command first needs them (:class:`FieldOption`), so that importing the command line
loads no pipeline.

:func:`to_options` turns a command's parameters into ``Options``; :data:`FIELDS` says
which field each parameter feeds, which ``check`` uses to hold a command line against an
expected file.
"""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any, Callable

import click

from dxfturn.analysis.stands import DEPARTURES
from dxfturn.cli.helpers import fail
from dxfturn.fillets.proposal import METHODS
from dxfturn.present.annotation import DETAIL, LABELS
from dxfturn.regress.recorded import GUIDES
from dxfturn.rules.standards import CONTEXTS, STANDARDS

#: The standards ``--standard`` takes: the canonical names the aliases map to.
#: What ``--fillet`` takes besides one method.
FILLET_CHOICES = ("default", *METHODS, "all", "none")


def options_default(field: str) -> Any:
    """The default of one field of :class:`dxfturn.pipeline.Options`."""
    from dxfturn import pipeline     # lazily: importing the command line loads no pipeline

    return next(f.default for f in dataclasses.fields(pipeline.Options) if f.name == field)


class FieldOption(click.Option):
    """An option whose default is the default of a field of ``Options``.

    The default is read the first time click asks for it (parsing the command line or
    writing its help), not when the command is defined.
    """

    def __init__(self, *decls: Any, field: str, **attrs: Any):
        super().__init__(*decls, **attrs)
        self.field = field
        self._resolved = False

    def get_default(self, ctx: click.Context, call: bool = True) -> Any:
        if not self._resolved:
            self.default = options_default(self.field)
            self._resolved = True
        return super().get_default(ctx, call=call)


@dataclasses.dataclass(frozen=True)
class Entry:
    """One option of the registry: click's declarations and attributes, and the field of
    ``Options`` whose default it takes (None: click's own default)."""

    decls: tuple
    attrs: dict
    default_from: str | None = None


_path = click.Path(dir_okay=False, path_type=Path)

REGISTRY: dict[str, Entry] = {}


def _register(name: str, *decls: str, default_from: str | None = None, **attrs: Any) -> None:
    REGISTRY[name] = Entry(decls, attrs, default_from)


# -- what to run on, and what to write -----------------------------------------------------
_register("aircraft_name", "--aircraft", "-a", "aircraft_name",
          help="Aircraft: ICAO code (B744), FAA designator, common name (747-400) or a TOML file; "
               "several separated by commas (A320,B744,A388) analyse a fleet in one run.")
_register("fleet", "--fleet", type=click.Path(exists=True, dir_okay=False, path_type=Path),
          help="A fleet file (TOML: aircraft = [\"A320\", \"B744\", \"my/A35K.toml\"]) instead of --aircraft.")
_register("output", "--output", "-o", type=_path,
          help="Output DXF (default: INPUT_dxfturn.dxf beside the input).")
_register("in_place", "--in-place", is_flag=True, help="Write the result into the input file itself.")
_register("report", "--report", type=_path,
          help="JSON report (default: beside the output, same name with .json).")
_register("preview", "--preview", type=_path,
          help="Also draw a preview: an overview with legend, scale bar and numbered violation places "
               "(.png, .svg or .pdf).")
_register("preview_pages", "--preview-pages", type=click.IntRange(min=0), metavar="N",
          help="Inset pages of the preview, one per worst place (default 6): in the PDF, or as NAME-1.png ...")
_register("html", "--html", type=_path, metavar="VIEW.html",
          help="Also write an interactive view: one self-contained HTML page (works offline) to pan and zoom "
               "over the airport, toggle layers, click a violation place, show and animate each movement.")
# -- what to read ----------------------------------------------------------------------------
_register("routes", "--route", "routes", multiple=True, metavar="HANDLE",
          help="Analyse only the route holding this entity handle (repeatable; default all).")
_register("centerline_layer", "--centerline-layer", multiple=True,
          help="Layer(s) holding the centerlines (default from --layers).")
_register("pavement_layer", "--pavement-layer", multiple=True, help="Layer(s) holding the pavement outlines.")
_register("exclusion_layer", "--exclusion-layer", multiple=True,
          help="Layer(s) holding unpaved islands; none: read no exclusion layer, not even the template's.")
_register("close_gaps", "--close-gaps", type=float, metavar="W",
          help="Unpaved gaps narrower than W between pavement pieces are closed and listed, never read as "
               "edges (default 0.25 m, about half a jet's main tyre; 0 closes none).")
_register("obstacle_layer", "--obstacle-layer", multiple=True, help="Layer(s) holding obstacles.")
_register("stand_layer", "--stand-layer", multiple=True,
          help="Layer(s) whose POINTs and INSERTs are stand positions: a centerline ending at one is a lead-in, "
               "checked with the stand clearance (default from --layers: STANDS).")
_register("stand_departure", "--stand-departure", type=click.Choice(DEPARTURES), default_from="stand_departure",
          show_default=True,
          help="How aircraft leave a nose-in stand: push-back (by tug, main gear guided back along the lead-in "
               "and onto the taxilane each way, then taxi-out) or power-out (forward). A stand drawn "
               "drive-through is always left forward.")
_register("pushback_layer", "--pushback-layer", multiple=True,
          help="Layer(s) holding drawn push-back lines, read like centerlines (default from --layers: "
               "PUSHBACK, PUSHBACK_CL, PUSH_BACK).")
_register("no_obstacles", "--no-obstacles", is_flag=True,
          help="The drawing has no obstacles near the routes: read none and leave the wingtip clearance "
               "check out knowingly (without it, a run that finds no obstacles is incomplete).")
_register("layer_template", "--layers", "layer_template", type=str, default_from="layers", show_default=True,
          help="Layer template: default, ncs (US National CAD Standard style) or a TOML file.")
# -- how the aircraft moves, and what is drawn ---------------------------------------------
_register("guide", "--guide", type=click.Choice(GUIDES), default_from="guide", show_default=True,
          help="Aircraft point kept on the centerline (ICAO and FAA design: cockpit).")
_register("guide_offset", "--guide-offset", type=float, default_from="guide_offset", show_default=True,
          help="The guided point follows the centerline offset sideways by this much (left positive).")
_register("reverse", "--reverse", is_flag=True, help="Travel the routes against their drawn direction.")
_register("both_directions", "--both-directions", is_flag=True,
          help="Travel each route both ways (layers per direction).")
_register("step", "--step", type=float, help="Drawing density of the tracks (default 1 m); changes no result.")
_register("snapshot_every", "--snapshot-every", type=float,
          help="Distance between aircraft outline snapshots (default 50 m).")
_register("no_envelope", "--no-envelope", is_flag=True, help="Do not draw the swept envelope.")
_register("plot_scale", "--plot-scale", type=str, default_from="plot_scale", show_default=True, metavar="1:N",
          help="Plot scale the drawing is sized for: text 2.5 mm, dashes and detail on paper at 1:N.")
_register("detail", "--detail", type=click.Choice(tuple(DETAIL)), default_from="detail", show_default=True,
          help="Chord tolerance of the drawn tracks: 0.2, 0.05, 0.01 mm on paper (5 cm at 1:1000 normal).")
_register("label", "--label", type=click.Choice(LABELS), default_from="label", show_default=True,
          help="Which movements get a label and verdict line in the drawing: violations (those with violations "
               "or warnings) or all.")
_register("units", "--units", help="Drawing units when $INSUNITS is missing or wrong (m, ft, usft, mm...).")
_register("chain_tolerance", "--chain-tolerance", type=float,
          help="Largest gap closed when joining LINE/ARC chains (default 0.01 m).")
# -- the rules -------------------------------------------------------------------------------
_register("standard", "--standard", type=click.Choice(STANDARDS),
          help="Rule for the margins and fillets (default: faa for a drawing in feet, else icao).")
_register("context", "--context", type=click.Choice(CONTEXTS),
          help="Where the aircraft moves, setting the wingtip clearance (default: the layer template's "
               "context for each centerline layer, else taxiway).")
_register("margin", "--margin", type=float, help="Gear edge margin M, overriding the standard.")
_register("wingtip_clearance", "--wingtip-clearance", type=float,
          help="Wingtip clearance C, overriding the standard.")
_register("vertical_clearance", "--vertical-clearance", type=float,
          help="Vertical clearance a part keeps over or under an object of known height (default 1 m, "
               "dxfturn's rule: no standard gives one).")
_register("heights", "--heights/--no-heights", "heights", default_from="heights", show_default=True,
          help="Check in three dimensions with the heights of the aircraft's parts and the drawing's objects; "
               "--no-heights: every object is a wall at every height.")
_register("fillet_method", "--fillet", "fillet_method", type=click.Choice(FILLET_CHOICES),
          default_from="fillets", show_default=True,
          help="Fillet proposals for every curve, each on its own layer. default: the standard's own "
               "method and the exact fillet (icao + exact, or faa + exact).")
_register("taxiway_width", "--taxiway-width", type=float,
          help="Taxiway width X for the fillets (default: measured from the pavement, else the standard's).")
_register("two_way", "--two-way", is_flag=True,
          help="Taxiways are used both ways: both directions are swept and checked and the fillets proved "
               "for both.")
_register("m1", "--m1", type=float, help="Reduced margin M1 of the ICAO composite fillet (default 1.5 m).")
# -- the network -----------------------------------------------------------------------------
_register("network", "--network/--pieces", "network", default_from="network",
          help="Analyse the centerlines as a network (the default when they meet one another): every "
               "centerline both ways and every movement from one onto another, each with its real approach. "
               "--pieces: every polyline is a route of its own.")
_register("snap", "--snap", type=float,
          help="Network: centerline ends this close to another centerline meet it (default 0.5 m).")
_register("max_kink", "--max-kink", type=float, default_from="max_kink", show_default=True,
          help="Network: largest change of direction (degrees) driven straight through a node.")
_register("ignore_types", "--ignore-type", "ignore_types", multiple=True, metavar="TYPE",
          help="An entity type (e.g. 3DSOLID, XLINE) the reader refuses that may stay unread: listed in "
               "the report, but the run is not incomplete because of it. Repeatable.")
_register("path", "--path", "path", metavar="H1,H2,...",
          help="Only the taxi route through the entities with these handles, in that order.")
_register("from_point", "--from", "from_point", metavar="X,Y",
          help="With --to: only the shortest drivable path between two points of the network (drawing "
               "coordinates), e.g. from a stand to a holding point.")
_register("to_point", "--to", "to_point", metavar="X,Y", help="See --from.")
_register("jobs", "--jobs", "-j", type=int, default_from="jobs", show_default=True,
          help="Processes for the routes, movements and fillet designs (0: every core); results are the same.")
# -- the outcome -----------------------------------------------------------------------------
_register("fail_on_violation", "--fail-on-violation", is_flag=True,
          help="Exit with status 1 when any violation is found, 2 when the run is incomplete (something "
               "could not be checked) (for regression tests of drawings).")
_register("strict", "--strict", is_flag=True,
          help="Exit with status 2 when any warning changes what was checked (an incomplete check, "
               "assumed units, a repaired drawing), even without violations.")
_register("verbose", "--verbose", "-v", is_flag=True, help="The per-route detail: curves, fillet figures, violations.")
_register("quiet", "--quiet", "-q", is_flag=True, help="No summary, no progress (warnings are still printed).")
_register("save_expected", "--save-expected", type=_path, metavar="FILE",
          help="Also write the results a designer signs off on to FILE, for `dxfturn check IN.dxf --expect FILE`.")
_register("cache", "--cache", type=click.Path(file_okay=False, path_type=Path), metavar="DIR",
          help="Keep each movement's result in DIR and take those whose inputs are unchanged from it (default "
               "with --save-expected and check: FILE.cache beside the expected FILE); changes no result.")
_register("no_cache", "--no-cache", is_flag=True,
          help="Analyse every movement: neither read nor write the cache of --save-expected or check.")


def option(name: str, **overrides: Any) -> Callable:
    """The click decorator of one registered option, with ``overrides`` of its attributes
    (another help text, ``required``...)."""
    entry = REGISTRY[name]
    attrs = {**entry.attrs, **overrides}
    if entry.default_from is not None and "default" not in attrs:
        attrs.update(cls=FieldOption, field=entry.default_from)
    return click.option(*entry.decls, **attrs)


def options(*names: str, **overrides: dict) -> Callable:
    """One decorator for several registered options, listed in ``--help`` in this order;
    ``overrides`` maps an option's name to the attributes it changes."""
    def decorate(f: Callable) -> Callable:
        for name in reversed(names):      # click lists the last decorator applied first
            f = option(name, **overrides.get(name, {}))(f)
        return f
    return decorate


#: ``run``'s options in the order its ``--help`` lists them (after the INPUT argument).
RUN_OPTIONS = ("aircraft_name", "fleet", "output", "in_place", "report", "preview", "preview_pages", "html",
               "routes", "centerline_layer", "pavement_layer", "exclusion_layer", "close_gaps", "obstacle_layer",
               "no_obstacles", "stand_layer", "pushback_layer", "stand_departure",
               "layer_template", "guide", "guide_offset", "reverse", "both_directions", "step", "snapshot_every",
               "no_envelope", "plot_scale", "detail", "label", "units", "chain_tolerance", "standard", "context", "margin",
               "wingtip_clearance", "vertical_clearance", "heights", "fillet_method", "taxiway_width", "two_way", "m1", "network", "snap",
               "max_kink", "ignore_types", "path", "from_point", "to_point", "jobs", "fail_on_violation",
               "strict", "verbose", "quiet", "save_expected", "cache", "no_cache")


# -- from parameters to Options --------------------------------------------------------------

def _point(name: str, text: str | None) -> tuple[float, float] | None:
    """An X,Y option as a pair of finite numbers."""
    if text is None:
        return None
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError:
        fail(f"{name} {text!r}: give a point as X,Y in drawing coordinates, e.g. {name} 1250.5,830")
    if not (math.isfinite(x) and math.isfinite(y)):
        fail(f"{name} {text!r}: the coordinates must be finite numbers")
    return (x, y)


def _directions(reverse: bool, both_directions: bool) -> tuple[str, ...]:
    if reverse and both_directions:
        fail("--reverse and --both-directions exclude each other: pick one")
    return ("FWD", "REV") if both_directions else (("REV",) if reverse else ("FWD",))


#: The parameters whose Options field is named otherwise (``aircraft_name`` is the run's
#: aircraft, no field of Options); the others feed the field of their own name.
FIELDS = {"aircraft_name": "aircraft", "layer_template": "layers", "centerline_layer": "centerline_layers",
          "pavement_layer": "pavement_layers", "exclusion_layer": "exclusion_layers",
          "obstacle_layer": "obstacle_layers", "reverse": "directions", "both_directions": "directions",
          "stand_layer": "stand_layers", "pushback_layer": "pushback_layers",
          "no_envelope": "envelope", "fillet_method": "fillets"}

#: How a parameter's value becomes its field's value, where it is not the same value.
_CONVERT: dict[str, Callable[[Any], Any]] = {
    "no_envelope": lambda v: not v,
    "ignore_types": lambda v: tuple(t.strip().upper() for t in v if t.strip()),
    "path": lambda v: tuple(h.strip() for h in v.split(",") if h.strip()) if v else (),
    "from_point": lambda v: _point("--from", v),
    "to_point": lambda v: _point("--to", v),
}


def field_of(name: str) -> str:
    """The field of ``Options`` (or ``aircraft``) that parameter ``name`` feeds."""
    return FIELDS.get(name, name)


def to_options(params: dict) -> Any:
    """The :class:`dxfturn.pipeline.Options` of a command's parameters.

    Parameters that feed no field (outputs, the aircraft) are left out; a field without a
    parameter keeps its default. Raises DxfturnError for values that exclude each other or
    a point that is not X,Y.
    """
    from dxfturn import pipeline     # lazily: importing the command line loads no pipeline

    known = {f.name for f in dataclasses.fields(pipeline.Options)}
    values = {"directions": _directions(params.get("reverse", False), params.get("both_directions", False))}
    for name, value in params.items():
        field = field_of(name)
        if field in known and field != "directions":
            values[field] = _CONVERT[name](value) if name in _CONVERT else value
    return pipeline.Options(**values)
