"""One dxfturn run as a library call: read, sweep, check, design and prove, then write.

>>> import dxfturn
>>> result = dxfturn.run("in.dxf", "B744", fillets="exact")    # doctest: +SKIP
>>> result.failed, result.report()["routes"][0]["fillet_proofs"]  # doctest: +SKIP
>>> dxfturn.write(result, "out.dxf")                              # doctest: +SKIP

:func:`run` does all the analysis and returns a :class:`Result`; :func:`write` puts
its layers into the drawing, and the JSON report and the preview beside it. The command
line only parses options, calls these two and prints: whatever a test of the pipeline
proves holds for the command line too.

Lengths given in :class:`Options` are in the drawing's units (like on the command line);
the core works in metres.
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields, replace
from pathlib import Path

import numpy as np
import shapely

from dxfturn import __version__
from dxfturn.analysis import analysis
from dxfturn.io.read import dxfread
from dxfturn.rules.aircraft import aircraft_for_run, find_aircraft
from dxfturn.geom.pavement import PavementIndex
from dxfturn.errors import DxfturnError
from dxfturn.fillets.fillet import METHODS
from dxfturn.fillets.handbook import DEFAULT_M1
from dxfturn.present import draw
from dxfturn.present.annotation import PlotScale, parse_plot_scale, place_labels
from dxfturn.io.templates import load_symbol, load_template, symbol_block_name
from dxfturn.units import DrawingLengths
from dxfturn.rules.standards import default_standard
from dxfturn.values import finite_number


@dataclass
class Options:
    """What to read and how to analyse it; lengths in the drawing's units.

    Attributes
    ----------
    layers : str
        Layer template: ``default``, ``ncs`` or a TOML file.
    centerline_layers, pavement_layers, exclusion_layers, obstacle_layers : tuple of str
        Input layers; empty takes the template's defaults present in the drawing.
    routes : tuple of str
        Only the routes holding these entity handles.
    units : str, optional
        Drawing units when ``$INSUNITS`` is missing or wrong.
    chain_tolerance : float, optional
        Largest gap closed when joining LINE/ARC chains (metres).
    guide, guide_offset, step, snapshot_every, envelope :
        See :class:`dxfturn.analysis.Settings`.
    directions : tuple of {"FWD", "REV"}
    standard : {"icao", "icao-2013", "faa"}, optional
        The rule for the default margins and the fillets; None: FAA for a drawing in
        feet (US practice), ICAO otherwise (the summary says which and why).
    context : str, optional
        Where the aircraft moves (:data:`dxfturn.standards.CONTEXTS`), setting the
        wingtip clearance; None: the layer template's context for each centerline
        layer, else ``taxiway``.
    margin, wingtip_clearance : float, optional
        Override the standard's gear edge margin M and wingtip clearance.
    fillets : str or tuple of str
        ``default`` (the standard's own method and the exact fillet: ICAO arc-and-tangent
        and exact, or FAA and exact), ``all``, ``none``, a method or methods
        (:data:`dxfturn.fillet.METHODS`).
    taxiway_width, two_way, m1 :
        Fillet design (see :class:`dxfturn.analysis.Settings`).
    plot_scale : str or float
        Plot scale ``1:N`` (or N) the drawing's text, dashes and detail are sized for.
    detail : {"coarse", "normal", "fine"}
        Chord tolerance of the drawn tracks (:data:`dxfturn.annotation.DETAIL`).
    ignore_types : tuple of str
        Entity types (``"TEXT"``, ``"3DSOLID"``, ...) whose refusal by the reader is
        listed in the report but does not make the run incomplete.
    """

    layers: str = "default"
    centerline_layers: tuple = ()
    pavement_layers: tuple = ()
    exclusion_layers: tuple = ()
    obstacle_layers: tuple = ()
    routes: tuple = ()
    units: str | None = None
    chain_tolerance: float | None = None
    guide: str = "cockpit"
    guide_offset: float = 0.0
    step: float | None = None
    snapshot_every: float | None = None
    envelope: bool = True
    directions: tuple = ("FWD",)
    standard: str | None = None
    context: str | None = None
    margin: float | None = None
    wingtip_clearance: float | None = None
    fillets: object = "default"
    taxiway_width: float | None = None
    two_way: bool = False
    m1: float | None = None
    network: bool | None = None
    snap: float | None = None
    max_kink: float = 3.0
    path: tuple = ()
    no_obstacles: bool = False
    jobs: int = 1
    from_point: tuple | None = None
    to_point: tuple | None = None
    plot_scale: object = "1:1000"
    detail: str = "normal"
    ignore_types: tuple = ()

    def validate(self):
        """Every number is finite and in its range; raises DxfturnError naming the option."""
        checks = [("--step", self.step, 0.0, False), ("--snapshot-every", self.snapshot_every, 0.0, False),
                  ("--margin", self.margin, 0.0, False), ("--wingtip-clearance", self.wingtip_clearance, 0.0, False),
                  ("--taxiway-width", self.taxiway_width, 0.0, False), ("--m1", self.m1, 0.0, False),
                  ("--chain-tolerance", self.chain_tolerance, 0.0, True), ("--snap", self.snap, 0.0, True),
                  ("--guide-offset", self.guide_offset, None, True)]
        for name, value, low, inclusive in checks:
            finite_number(name, value, low, inclusive)
        finite_number("--max-kink", self.max_kink, 0.0, False)
        finite_number("--chain-tolerance", self.chain_tolerance, 0.0, True, 50.0)    # metres
        PlotScale(parse_plot_scale(self.plot_scale), self.detail)
        if not isinstance(self.jobs, int) or isinstance(self.jobs, bool) or not 0 <= self.jobs <= 256:
            raise DxfturnError(f"--jobs {self.jobs!r}: give a whole number of processes, 0 for every core")
        if not self.max_kink < 90.0:
            raise DxfturnError(f"--max-kink {self.max_kink:g}: give an angle below 90 degrees")

    def methods(self, standard: str = "icao") -> tuple:
        """The fillet methods to propose, ``default`` resolved for ``standard``."""
        f = self.fillets
        if f in (None, "none", ()):
            return ()
        if f == "all":
            return METHODS
        if f == "default":
            return ("faa", "exact") if standard == "faa" else ("icao", "exact")
        return (f,) if isinstance(f, str) else tuple(f)


@dataclass
class Result:
    """Everything one run found, ready for the writer and the report.

    Attributes
    ----------
    drawing : dxfread.Drawing
    settings : analysis.Settings
    routes : list of RouteResult
        One per route read, every direction and fillet proof inside.
    features : list of Feature
        What is drawn, in local metres.
    blocks : list of BlockDef
    warnings : list of str
    template : LayerTemplate
    layers : dict
        The layers read for each role (``centerline``, ``pavement``, ``exclusion``,
        ``obstacles``).
    found : list of Route
        The routes read.
    pavement : shapely geometry or None
        The existing pavement as read (local metres), for the preview.
    obstacles : list of Obstacle
        The obstacles as read.
    """

    drawing: object
    settings: analysis.Settings
    routes: list
    features: list
    blocks: list
    warnings: list
    template: object
    layers: dict = field(default_factory=dict)
    found: list = field(default_factory=list)
    network: object = None
    curve_groups: list = field(default_factory=list)
    incomplete: list = field(default_factory=list)
    pavement: object = None
    obstacles: list = field(default_factory=list)
    accounting: object = None
    near_misses: list = field(default_factory=list)
    ignore_types: tuple = ()

    @property
    def caveats(self) -> list:
        """Warnings that change what was checked: the reasons of an incomplete run, and
        the reading's own (assumed units, repairs, closed gaps)."""
        return list(self.incomplete) + [w for w in self.drawing.warnings if w not in self.incomplete]

    @property
    def failed(self) -> int:
        """Number of violations over every route and direction."""
        return sum(len(dr.violations) for r in self.routes for dr in r.directions)

    def report(self, output=None) -> dict:
        """The JSON report (:func:`dxfturn.report.build_report`)."""
        from dxfturn.present.report import build_report

        rep = build_report(version=__version__, drawing=self.drawing, output=output, settings=self.settings,
                           results=self.routes, warnings=self.warnings, layer_template=self.template.name,
                           incomplete=self.incomplete)
        rep["layers_read"] = {role: list(names) for role, names in self.layers.items()}
        _reading_entries(self, rep)
        if self.network is not None:
            from dxfturn.present.report import network_entry

            rep["network"] = network_entry(self.network, self.found, rep, self.curve_groups, self.drawing)
        return rep


@dataclass
class FleetResult:
    """Several aircraft analysed on one drawing read once: one :class:`Result` each.

    The drawing gets one layer set per aircraft; the report has every aircraft's routes
    (ids prefixed with the aircraft code) and, per route, check and curve, the critical
    aircraft (see :func:`dxfturn.report.fleet_report`).
    """

    results: list

    @property
    def drawing(self):
        return self.results[0].drawing

    @property
    def failed(self) -> int:
        return sum(r.failed for r in self.results)

    @property
    def incomplete(self) -> list:
        return list(dict.fromkeys(w for r in self.results for w in r.incomplete))

    @property
    def caveats(self) -> list:
        return list(dict.fromkeys(w for r in self.results for w in r.caveats))

    @property
    def warnings(self) -> list:
        return list(dict.fromkeys(w for r in self.results for w in r.warnings))

    def report(self, output=None) -> dict:
        from dxfturn.present.report import fleet_report

        return fleet_report([r.report(output) for r in self.results])


def run(source, aircraft, options: Options | None = None, progress=None, **kw) -> Result | FleetResult:
    """Analyse a drawing: read it, sweep every route, check, propose and prove fillets.

    Parameters
    ----------
    source : str or Path
        The DXF drawing.
    aircraft : str, Aircraft or list
        An aircraft (or its code, designator, name or TOML file), or a fleet: a list,
        codes separated by commas, or a fleet TOML file (:func:`fleet_aircraft`).
    options : Options, optional
    progress : callable, optional
        Called with a short text as the run goes.
    **kw
        :class:`Options` fields, overriding ``options``.

    Returns
    -------
    Result or FleetResult
        A FleetResult when more than one aircraft is given.
    """
    names = {f.name for f in fields(Options)}
    bad = sorted(set(kw) - names)
    if bad:
        raise TypeError(f"unknown option(s) {', '.join(bad)}")
    opt = Options(**{**(vars(options) if options else {}), **kw})
    opt.validate()
    say = progress or (lambda text: None)
    template = load_template(opt.layers)
    fleet = [aircraft_for_run(a) for a in fleet_aircraft(aircraft)]
    drawing = dxfread.open_drawing(Path(source), units=opt.units, progress=say)
    k = drawing.metres_per_unit
    standard, standard_why = default_standard(opt.standard, drawing.units)
    _check_sizes(opt, k, drawing.units)
    roles = _role_layers(drawing, template, opt)
    far = dxfread.focus(drawing, [n for names in roles.values() for n in names], progress=say)

    layers = roles["centerline"]
    net = None
    routed = bool(opt.path or opt.from_point or opt.to_point)
    if opt.network is False and routed:
        raise DxfturnError("--path, --from and --to follow the network; leave out --pieces")
    if opt.network is not False:
        from dxfturn.motion import network

        every = dxfread.read_routes(drawing, layers, chain_tolerance=opt.chain_tolerance)
        net = network.build(every, metres_or(opt.snap, k, DEFAULT_SNAP), opt.max_kink)
        if not (opt.network or routed or net.meets()):
            net = None
    pieces = None
    if net is None:
        pieces = dxfread.read_routes(drawing, layers, handles=list(opt.routes) or None,
                                     chain_tolerance=opt.chain_tolerance)
    warnings, incomplete = list(far), []
    read = {"centerline": layers}
    pavement, obstacles = _pavement_and_obstacles(drawing, template, opt, warnings, read, incomplete, roles)
    if pavement is not None:
        warnings += _centerlines_over_islands(drawing, every if net is not None else pieces, pavement.geometry)

    def one(n, ac, aircraft_notes, o=opt):
        tell = say if len(fleet) == 1 else (lambda text: say(f"{ac.code} ({n + 1} of {len(fleet)}): {text}"))
        return _analyse(ac, aircraft_notes, o, drawing, template, standard, standard_why, net, pieces, pavement,
                        obstacles, list(warnings), list(incomplete), read, roles, tell)

    if len(fleet) == 1:
        return one(0, *fleet[0])
    if opt.jobs == 1:
        return FleetResult([one(n, ac, notes) for n, (ac, notes) in enumerate(fleet)])
    # a fleet with --jobs: one aircraft per process; the drawing stays in this one
    from dxfturn.parallel import map_jobs

    serial = replace(opt, jobs=1)
    light = map_jobs(lambda item: replace(one(item[0], *item[1], o=serial), drawing=None, template=None,
                                          network=None), list(enumerate(fleet)), opt.jobs,
                     lambda n, total: say(f"aircraft analysed: {n} of {total}"))
    return FleetResult([replace(r, drawing=drawing, template=template, network=net) for r in light])


#: Defaults of the length options, in metres whatever the drawing's units (a default
#: in drawing units would be 1 km in a kilometre drawing and 1 mm in a millimetre one).
DEFAULT_STEP, DEFAULT_SNAPSHOT_EVERY, DEFAULT_SNAP = 1.0, 50.0, 0.5


def metres_or(value, k: float, default: float) -> float:
    """A length option in metres: ``value`` (drawing units) times ``k``, else ``default``."""
    return default if value is None else value * k


#: Largest values (metres) the length options can mean; beyond them a unit is wrong.
SIZE_LIMITS = {"--step": ("step", 1000.0), "--snapshot-every": ("snapshot_every", 1.0e5),
               "--margin": ("margin", 100.0), "--wingtip-clearance": ("wingtip_clearance", 500.0),
               "--taxiway-width": ("taxiway_width", 500.0), "--m1": ("m1", 100.0),
               "--guide-offset": ("guide_offset", 100.0), "--snap": ("snap", 50.0)}


def _check_sizes(opt: Options, k: float, units: str):
    """Length options in the drawing's units that cannot be meant (a metre value given
    for millimetres, 1e9): refused, naming the option, before any work."""
    for name, (attr, limit) in SIZE_LIMITS.items():
        v = getattr(opt, attr)
        if v is not None and abs(v) * k > limit:
            raise DxfturnError(f"{name} {v:g} {units} is {abs(v) * k:.4g} m, more than {limit:g} m can be meant; "
                               f"check the value and the drawing's units (--units)")


def fleet_aircraft(aircraft) -> list:
    """The aircraft of a run: one (an Aircraft, a code, a name or a TOML file), several
    (a list, or codes separated by commas: ``"A320,B744,A388"``), or a fleet file
    (``fleet.toml`` with ``aircraft = ["A320", "B744", ...]``)."""
    from dxfturn.rules.aircraft import Aircraft

    if not isinstance(aircraft, (str, Path, list, tuple)):
        return [aircraft]
    if isinstance(aircraft, (str, Path)):
        text = str(aircraft)
        if "," in text:
            items = [a.strip() for a in text.split(",") if a.strip()]
        elif Path(text).suffix.lower() == ".toml" and Path(text).is_file() and _is_fleet_file(Path(text)):
            items = _fleet_file(Path(text))
        else:
            items = [text]
    else:
        items = list(aircraft)
    if not items:
        raise DxfturnError("no aircraft given: name one (--aircraft B744) or several (--aircraft A320,B744)")
    out = [a if isinstance(a, Aircraft) else find_aircraft(a) for a in items]
    codes = [getattr(a, "code", str(a)) for a in out]
    dup = sorted({c for c in codes if codes.count(c) > 1})
    if dup:
        raise DxfturnError(f"aircraft {', '.join(dup)} given twice: name each aircraft of a fleet once")
    return out


def _is_fleet_file(path: Path) -> bool:
    import tomllib

    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        return False
    return isinstance(data.get("aircraft"), list)


def _fleet_file(path: Path) -> list:
    """The aircraft a fleet file lists; relative TOML paths are relative to the file."""
    import tomllib

    data = tomllib.loads(path.read_text(encoding="utf-8"))
    unknown = sorted(set(data) - {"aircraft", "name", "description"})
    if unknown:
        raise DxfturnError(f"fleet file {path}: unknown key(s) {', '.join(unknown)}; a fleet file holds "
                           "`aircraft = [...]` (and optionally `name`, `description`)")
    items = []
    for a in data["aircraft"]:
        if not isinstance(a, str):
            raise DxfturnError(f"fleet file {path}: each entry of `aircraft` is a code, name or TOML file "
                               f"(a string), not {a!r}")
        p = path.parent / a
        items.append(str(p) if a.lower().endswith(".toml") and p.is_file() else a)
    return items


def _analyse(ac, aircraft_notes, opt, drawing, template, standard, standard_why, net, pieces, pavement, obstacles,
             warnings, incomplete, read, roles, say) -> "Result":
    """One aircraft's analysis of a drawing already read."""
    k = drawing.metres_per_unit

    def metres(v):
        return None if v is None else v * k

    settings = analysis.Settings(
        aircraft=ac, guide=opt.guide, guide_offset=opt.guide_offset * k, step=metres_or(opt.step, k, DEFAULT_STEP),
        directions=tuple(opt.directions), standard=standard, margin=metres(opt.margin),
        clearance=metres(opt.wingtip_clearance), snapshot_every=metres_or(opt.snapshot_every, k, DEFAULT_SNAPSHOT_EVERY), envelope=opt.envelope,
        fillets=opt.methods(standard), taxiway_width=metres(opt.taxiway_width), two_way=opt.two_way,
        m1=DEFAULT_M1 if opt.m1 is None else opt.m1 * k, context=opt.context or "taxiway",
        layer_contexts=template.input.get("context", {}), context_given=opt.context is not None,
        plot_scale=parse_plot_scale(opt.plot_scale), detail=opt.detail)
    settings.standard_reason = standard_why
    found = _movements(net, opt, settings, drawing) if net is not None else pieces
    total = sum(r.guideline.length for r in found) * len(settings.directions)
    if total / settings.step > 2.0e6:
        raise DxfturnError(f"--step {settings.step / k:g} would draw {total / settings.step:.3g} points per track over "
                           f"{total / k:.4g} {drawing.units} of routes; give a larger step (results do not depend "
                           "on it), or check the centerlines' lengths")
    if total / settings.snapshot_every > 20000:
        raise DxfturnError(f"--snapshot-every {settings.snapshot_every / k:g} would place "
                           f"{total / settings.snapshot_every:.3g} aircraft snapshots; give a larger spacing")
    warnings = list(drawing.warnings) + aircraft_notes + settings.warnings + warnings

    fmt = DrawingLengths(k, drawing.units)
    results, features, groups = [], [], []
    if net is not None:
        if len(settings.directions) > 1 or settings.directions[0] != "FWD":
            warnings.append("network movements cover both directions of travel: --reverse and "
                            "--both-directions do not apply (--pieces analyses polylines that way)")
        settings.directions = ("FWD",)
        results, groups = analysis.analyse_network(found, settings, pavement, obstacles, progress=say,
                                                   jobs=opt.jobs)
    elif opt.jobs == 1:
        for n, route in enumerate(found):
            where = f"route {route.id} ({n + 1} of {len(found)})"
            say(f"{where}: sweeping and checking")
            results.append(analysis.analyse_route(route, settings, pavement, obstacles,
                                                  progress=lambda msg, where=where: say(f"{where}: {msg}")))
    else:
        from dxfturn.parallel import map_jobs

        results = map_jobs(lambda route: analysis.analyse_route(route, settings, pavement, obstacles), found,
                           opt.jobs, lambda n, total: say(f"routes analysed: {n} of {total}"))
    for res in results:
        features.extend(draw.features_for(res, settings, __version__, fmt, symbol_block_name(settings.aircraft_code)))
    features = place_labels(features, draw.text_height(settings))
    symbol = draw.symbol_block(settings, load_symbol(), symbol_block_name(settings.aircraft_code))
    result = Result(drawing, settings, results, features, [symbol], warnings, template,
                    read, found, net, groups, incomplete,
                    None if pavement is None else pavement.geometry, obstacles)
    return _account(result, opt, roles)


def _centerlines_over_islands(drawing, routes, pavement) -> list[str]:
    """Warnings for centerlines that run over unpaved ground inside the pavement.

    A hole in the pavement (an exclusion outline, or a ring nested in another) under a
    centerline is where the gear checks will fail; it is usually an apron or a building
    footprint drawn on an exclusion layer, so the warning names where, to be looked at.
    """
    holes = [shapely.Polygon(ring) for poly in shapely.get_parts(pavement) for ring in poly.interiors]
    if not holes or not routes:
        return []
    tree = shapely.STRtree(holes)
    out = []
    for r in routes:
        line = shapely.LineString(r.guideline.point(r.guideline.drawing_stations(2.0)))
        for i in tree.query(line, predicate="intersects"):
            over = line.intersection(holes[i]).length
            if over > 1.0:
                c = holes[i].representative_point()
                x, y = drawing.to_drawing(np.array([[c.x, c.y]]))[0]
                out.append(f"centerline {r.id} (handle {r.handle}) runs {over:.0f} m over unpaved ground inside "
                           f"the pavement: a hole of {holes[i].area:.0f} m2 around ({x:.1f}, {y:.1f}); if that area "
                           "is paved, take its outline off the exclusion layer (or out of the pavement's nesting)")
    return out


def _role_layers(drawing, template, opt: Options) -> dict:
    """The layers read for each role: those given, else the template's defaults present."""
    return {"centerline": _layers(drawing, opt.centerline_layers, template.input["centerline"]),
            "pavement": _layers(drawing, opt.pavement_layers, template.input["pavement"], keep_missing=False),
            "exclusion": _layers(drawing, opt.exclusion_layers, template.input.get("exclusion", []),
                                 keep_missing=False),
            "obstacles": _layers(drawing, opt.obstacle_layers, template.input["obstacles"], keep_missing=False)}


def _account(result: Result, opt: Options, roles: dict) -> Result:
    """What the reading could not use: the accounting, near misses, and why the run is incomplete.

    A refused entity (not of an ``--ignore-type`` type) leaves a check incomplete; so
    does a damaged file missing part of its content. Layers named on the command line
    that give nothing are found by :func:`_pavement_and_obstacles` (a missing layer,
    no obstacle read) and by the pavement reader (no outline: an error).
    """
    d = result.drawing
    result.accounting, result.ignore_types = d.accounting, tuple(opt.ignore_types)
    result.incomplete = list(dict.fromkeys(list(result.incomplete) + list(d.incomplete)
                                           + d.accounting.incomplete(opt.ignore_types)))
    if result.network is not None:
        result.near_misses = [{"route": r, "other": None, "gap_m": round(g, 4), "x": float(p[0]),
                               "y": float(p[1])} for p, g, r in result.network.near_misses]
    else:
        result.near_misses = dxfread.near_misses(result.found)
    return result


def _reading_entries(result: Result, rep: dict):
    """The reader's accounting and near misses in the report."""
    if result.accounting is not None:
        rep["entities"] = result.accounting.entry(result.ignore_types)
    scale = result.drawing
    rep["near_misses"] = [{**m, **dict(zip(("x", "y"), (float(v) for v in scale.to_drawing(
        np.array([m["x"], m["y"]])))))} for m in result.near_misses]


def _movements(net, opt: Options, settings, drawing):
    """Network movements as routes to analyse (see :mod:`dxfturn.network`)."""
    from dxfturn.motion import network
    from dxfturn.io.read.dxfread import Route

    d = settings.aircraft.datum_length(settings.guide)
    if opt.path:
        mvs = [network.path_movement(net, network.path_states(net, opt.path), d)]
    elif opt.from_point or opt.to_point:
        if not (opt.from_point and opt.to_point):
            raise DxfturnError("--from and --to go together: give both points")
        a, b = drawing.to_local(np.array([opt.from_point, opt.to_point], float))
        mvs = [network.path_movement(net, network.shortest_states(net, a, b), d)]
    else:
        mvs = network.movements(net, d)
    if opt.routes:
        wanted = {str(h).upper() for h in opt.routes}
        mvs = [mv for mv in mvs if wanted & {h.upper() for h in mv.handles(net)}]
        if not mvs:
            raise DxfturnError(f"--route {', '.join(opt.routes)}: no movement of the network passes that entity")
    routes = []
    for mv in mvs:
        handles = mv.handles(net)
        r = Route(id=mv.id, handle=handles[0], handles=handles, layer=net.edges[mv.states[0][0]].layer,
                  guideline=mv.guideline, movement=mv)
        r.movement_info = {
            "kind": mv.notes[0], "also": mv.notes[1:], "junction_node": mv.node,
            "edges": [{"edge": e, "centerline": net.edges[e].route, "handles": net.edges[e].handles,
                       "layer": net.edges[e].layer,
                       "direction": "as drawn" if fw else "reversed", "role": role}
                      for i, (e, fw) in enumerate(mv.states)
                      for role in ["history" if i < mv.into else "in" if i == mv.into else
                                   "out" if i == mv.out else "on"]],
            "checked_from_station": mv.check_from, "junction_station": mv.junction_station,
            "drawn_to_station": min(mv.draw_to, mv.guideline.length),
            "starts_at_dead_end": mv.start_dead_end, "ends_at_dead_end": mv.end_dead_end}
        routes.append(r)
    return routes


def write(result: Result, output, report=None, preview=None, progress=None, preview_pages=None) -> dict:
    """Write the result: the drawing with dxfturn's layers, a preview, the JSON report,
    as one set (:class:`dxfturn.files.FileSet`): when one fails, none is replaced.

    Parameters
    ----------
    output : str or Path
        The output drawing (replaced atomically).
    report : str or Path, optional
        The JSON report; default beside the output with ``.json``.
    preview : str or Path, optional
        A PNG, SVG or PDF preview of the analysed routes (:func:`dxfturn.io.preview.render`).
    preview_pages : int, optional
        Inset pages of the preview, one per worst place (default
        :data:`dxfturn.io.preview.DEFAULT_PAGES`); the report's ``preview`` lists the files
        and the numbered places.

    Returns
    -------
    dict
        The report written.
    """
    from dxfturn.io import write as dxfwrite
    from dxfturn.present.report import write_report

    say = progress or (lambda text: None)
    output = Path(output)
    report_path = Path(report) if report else output.with_suffix(".json")
    runs = result.results if isinstance(result, FleetResult) else [result]
    first = runs[0]
    say("writing the drawing")
    features = [f for r in runs for f in r.features]
    blocks = [b for r in runs for b in r.blocks]
    codes = [r.settings.aircraft_code for r in runs]
    from dxfturn.io.files import FileSet

    # the drawing, the report and the preview are written as one set: all or none
    with FileSet():
        notes = dxfwrite.write_output(first.drawing, features, blocks, first.template, output,
                                      codes[0] if len(codes) == 1 else codes, first.settings.paper)
        for r in runs:
            r.warnings += notes
        rep = result.report(output)
        if preview and first.found:
            say("rendering the preview")
            from dxfturn.io import preview as pv

            pages = pv.DEFAULT_PAGES if preview_pages is None else preview_pages
            files, places = pv.render(result, Path(preview), pages)
            rep["preview"] = pv.report_entry(files, places, pages, first.drawing)
        write_report(rep, report_path)
    return rep


def _layers(drawing, given, defaults, keep_missing=True):
    """The layers to read: those given, else the template's defaults present in the drawing."""
    if given:
        return list(given)
    used = drawing.used_layers()
    chosen = [used[n.upper()] for n in defaults if n.upper() in used]
    return chosen or (list(defaults) if keep_missing else [])


def _pavement_and_obstacles(drawing, template, opt: Options, warnings, read: dict, incomplete: list, roles: dict):
    """Existing pavement (as a dxfturn.geom.PavementIndex) and obstacles, or None / [] with a warning;
    the layers read for each role go into ``read``, and a check left without its input
    into ``incomplete``."""
    pave_layers = roles["pavement"]
    read["pavement"], read["exclusion"] = pave_layers, []
    if pave_layers:
        holes = roles["exclusion"]
        read["exclusion"] = holes
        geom, w = dxfread.read_pavement(drawing, pave_layers, holes)
        warnings += w
        pavement = PavementIndex(geom)
    else:
        pavement = None
        why = ("no pavement layer found (looked for " + ", ".join(opt.pavement_layers or template.input["pavement"])
               + "): gear margins not checked; name it with --pavement-layer")
        warnings.append(why)
        incomplete.append(why)
    # a layer named on the command line that the drawing does not have: whatever it
    # should hold was not checked (centerlines included: a route may be missing)
    for what, given, lost in (("centerline", opt.centerline_layers, "the routes drawn on it"),
                              ("pavement", opt.pavement_layers, "the gear margins to that pavement"),
                              ("exclusion", opt.exclusion_layers, "the islands they should hold (counted as paved)"),
                              ("obstacle", opt.obstacle_layers, "the wingtip clearance to what they should hold")):
        missing = [n for n in given if n.upper() not in drawing.used_layers()]
        if missing:
            why = (f"{what} layer{'s' * (len(missing) > 1)} {', '.join(missing)} not in the drawing (or empty): "
                   f"{lost} not checked; check the spelling (layers in use: see `layers_read` in the report)")
            warnings.append(why)
            incomplete.append(why)
    read["centerline"] = [n for n in read.get("centerline", []) if n.upper() in drawing.used_layers()]
    obs_layers = roles["obstacles"]
    if opt.no_obstacles:
        # the designer states there is nothing to clear: the check is left out knowingly;
        # entities on the obstacle layers contradict that
        read["obstacles"] = []
        warnings.append("--no-obstacles: no obstacle layer read, wingtip clearance not checked")
        present = [n for n in obs_layers if n.upper() in drawing.used_layers()]
        if present:
            why = (f"--no-obstacles, yet the obstacle layer(s) {', '.join(present)} hold entities: their "
                   "wingtip clearance was not checked; leave out --no-obstacles to check them")
            warnings.append(why)
            incomplete.append(why)
        return pavement, []
    read["obstacles"] = obs_layers
    obstacles = dxfread.read_obstacles(drawing, obs_layers) if obs_layers else []
    refused = [r for r in drawing.accounting.refused if r["role"] == "obstacle"]
    if not obstacles:
        # nothing to clear was read (none drawn, or all refused or ignored): the wingtip
        # clearance is unchecked, which only --no-obstacles may state
        why = (f"no obstacle could be read: {len(refused)} entit{'ies' if len(refused) != 1 else 'y'} on "
               f"{', '.join(obs_layers)} refused or ignored (see the report's entities): wingtip clearance not "
               "checked" if refused else
               "no obstacles found (looked on " + ", ".join(opt.obstacle_layers or template.input["obstacles"])
               + "): wingtip clearance not checked; name them with --obstacle-layer, or give --no-obstacles "
                 "when the drawing truly has none near the routes")
        warnings.append(why)
        incomplete.append(why)
    return pavement, obstacles
