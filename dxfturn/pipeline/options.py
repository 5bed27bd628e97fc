"""The options of a run, as given: what to read and how to analyse it.

Contract: :class:`Options` holds lengths in the drawing's units (like the command
line, which builds its options from these fields and defaults); :meth:`Options.validate`
refuses what cannot be meant, and :func:`check_sizes` what the drawing's units make
absurd. The defaults of the length options are in metres, whatever the drawing's units,
and each is written once where its idea lives: step and snapshot spacing in
:mod:`dxfturn.analysis.settings`, snap and max kink in :mod:`dxfturn.motion.network`, M1
in :mod:`dxfturn.fillets.handbook`, the plot scale in :mod:`dxfturn.present.annotation`,
the pavement gaps closed in :mod:`dxfturn.geom.pavement`.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from dxfturn.analysis.settings import DEFAULT_SNAPSHOT_EVERY, DEFAULT_STEP, ContextSites, Settings
from dxfturn.errors import DxfturnError
from dxfturn.rules.aircraft import Aircraft
from dxfturn.fillets.handbook import DEFAULT_M1
from dxfturn.geom.pavement import DEFAULT_CLOSE_GAPS
from dxfturn.motion.network import MAX_KINK, SNAP as DEFAULT_SNAP
from dxfturn.fillets.proposal import METHODS
from dxfturn.present.annotation import DEFAULT_PLOT_SCALE, LABELS, PlotScale, parse_plot_scale
from dxfturn.units import to_metres
from dxfturn.values import finite_number


#: The layer name that means "no layer" for ``--exclusion-layer`` (a drawing's own layer
#: called NONE cannot be chosen as the exclusion layer; rename it or use a template).
NO_LAYER = "none"
#: Options (and the Settings fields of the same names) that only set how the drawing is made:
#: no analysis result reads them, so the store's keys leave them out (cache.GLOBAL_FIELDS,
#: running.ONLY_RUN). regress.expected.DRAWING_ONLY is another list (the options that change no
#: number an expected file holds), which leaves plot scale and detail in.
DRAWING_SETTINGS = ("snapshot_every", "plot_scale", "detail", "envelope")


@dataclass
class Options:
    """What to read and how to analyse it; lengths in the drawing's units.

    Attributes
    ----------
    layers : str
        Layer template: ``default``, ``ncs`` or a TOML file.
    centerline_layers, pavement_layers, exclusion_layers, obstacle_layers : tuple of str
        Input layers; empty takes the template's defaults present in the drawing.
    stand_layers : tuple of str
        Layers whose POINTs and INSERTs are stand positions (``--stand-layer``); empty
        takes the template's ``stands`` layers present in the drawing.
    stand_departure : {"push-back", "power-out"}
        How aircraft leave a nose-in stand (``--stand-departure``): pushed back by a tug
        (the default), or forward under their own power. A stand drawn drive-through is
        always left forward.
    pushback_layers : tuple of str
        Layers holding drawn push-back lines (``--pushback-layer``), read like
        centerlines; empty takes the template's ``pushback`` layers present.
    routes : tuple of str
        Only the routes holding these entity handles.
    units : str, optional
        Drawing units when ``$INSUNITS`` is missing or wrong.
    chain_tolerance : float, optional
        Largest gap closed when joining LINE/ARC chains (metres).
    close_gaps : float, optional
        Unpaved gaps narrower than this between pavement pieces are closed and listed;
        None: :data:`dxfturn.geom.pavement.DEFAULT_CLOSE_GAPS` metres; 0 closes none.
    guide, guide_offset, step, snapshot_every, envelope :
        See :class:`dxfturn.analysis.Settings`.
    directions : tuple of {"FWD", "REV"}
    standard : {"icao", "icao-2013", "faa"}, optional
        The rule for the default margins and the fillets; None: FAA for a drawing in
        feet (US practice), ICAO otherwise (the summary says which and why).
    context : str, optional
        Where the aircraft moves (:data:`dxfturn.rules.standards.CONTEXTS`), setting the
        wingtip clearance; None: the layer template's context for each centerline
        layer, else ``taxiway``.
    margin, wingtip_clearance : float, optional
        Override the standard's gear edge margin M and wingtip clearance.
    vertical_clearance : float, optional
        Override the vertical clearance a part must keep over or under an object
        (:mod:`dxfturn.rules.standards.vertical`); drawing units.
    heights : bool
        Check in three dimensions with the heights of the parts and the objects (default);
        False: every object is a wall at every part's height, as before heights were read.
    fillets : str or tuple of str
        ``default`` (the standard's own method and the exact fillet: ICAO arc-and-tangent
        and exact, or FAA and exact), ``all``, ``none``, a method or methods
        (:data:`dxfturn.fillets.proposal.METHODS`).
    taxiway_width, two_way, m1 :
        Fillet design (see :class:`dxfturn.analysis.Settings`).
    plot_scale : str or float
        Plot scale ``1:N`` (or N) the drawing's text, dashes and detail are sized for.
    detail : {"coarse", "normal", "fine"}
        Chord tolerance of the drawn tracks (:data:`dxfturn.present.annotation.DETAIL`).
    label : {"violations", "all"}
        Which movements get labels in the drawing (:data:`dxfturn.present.annotation.LABELS`):
        those with violations or warnings (the default), or all; changes no result.
    ignore_types : tuple of str
        Entity types (``"TEXT"``, ``"3DSOLID"``, ...) whose refusal by the reader is
        listed in the report but does not make the run incomplete.
    cache : Path, optional
        A directory of earlier movements' results (:mod:`dxfturn.pipeline.cache`): those
        whose inputs are unchanged are taken from it, the others analysed and added;
        changes no result. None (the default): every movement is analysed.
    draw : bool
        Make what is drawn (``Result.features``: a third or more of a network run's
        time); False for a run whose drawing is not written (``check`` without ``-o``,
        ``compat``): the report is the same, and ``write`` refuses such a result.
    """

    layers: str = "default"
    centerline_layers: tuple = ()
    pavement_layers: tuple = ()
    exclusion_layers: tuple = ()
    obstacle_layers: tuple = ()
    stand_layers: tuple = ()
    stand_departure: str = "push-back"
    pushback_layers: tuple = ()
    routes: tuple = ()
    units: str | None = None
    chain_tolerance: float | None = None
    close_gaps: float | None = None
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
    vertical_clearance: float | None = None
    heights: bool = True
    fillets: object = "default"
    taxiway_width: float | None = None
    two_way: bool = False
    m1: float | None = None
    network: bool | None = None
    snap: float | None = None
    max_kink: float = MAX_KINK
    path: tuple = ()
    no_obstacles: bool = False
    jobs: int = 1
    from_point: tuple | None = None
    to_point: tuple | None = None
    plot_scale: object = f"1:{DEFAULT_PLOT_SCALE:g}"
    detail: str = "normal"
    label: str = "violations"
    ignore_types: tuple = ()
    cache: Path | None = None
    draw: bool = True

    def validate(self):
        """Every number is finite and in its range; raises DxfturnError naming the option."""
        checks = [("--step", self.step, 0.0, False), ("--snapshot-every", self.snapshot_every, 0.0, False),
                  ("--margin", self.margin, 0.0, False), ("--wingtip-clearance", self.wingtip_clearance, 0.0, False),
                  ("--taxiway-width", self.taxiway_width, 0.0, False), ("--m1", self.m1, 0.0, False),
                  ("--chain-tolerance", self.chain_tolerance, 0.0, True), ("--snap", self.snap, 0.0, True),
                  ("--close-gaps", self.close_gaps, 0.0, True),
                  ("--vertical-clearance", self.vertical_clearance, 0.0, True),
                  ("--guide-offset", self.guide_offset, None, True)]
        for name, value, low, inclusive in checks:
            finite_number(name, value, low, inclusive)
        finite_number("--max-kink", self.max_kink, 0.0, False)
        finite_number("--chain-tolerance", self.chain_tolerance, 0.0, True, 50.0)    # metres
        PlotScale(parse_plot_scale(self.plot_scale), self.detail)
        if self.label not in LABELS:
            raise DxfturnError(f"--label {self.label!r}: use one of {', '.join(LABELS)}")
        if not isinstance(self.jobs, int) or isinstance(self.jobs, bool) or not 0 <= self.jobs <= 256:
            raise DxfturnError(f"--jobs {self.jobs!r}: give a whole number of processes, 0 for every core")
        if not self.max_kink < 90.0:
            raise DxfturnError(f"--max-kink {self.max_kink:g}: give an angle below 90 degrees")
        named = self._exclusion_names()
        if NO_LAYER in named and len(named) > 1:
            raise DxfturnError(f"--exclusion-layer {NO_LAYER} reads no exclusion layer: give it alone, or name "
                               "the layers to read without it")

    @property
    def no_exclusions(self) -> bool:
        """``--exclusion-layer none``: no exclusion layer is read, not even the template's
        defaults, and knowingly so (the run is not incomplete for it)."""
        return self._exclusion_names() == [NO_LAYER]

    def _exclusion_names(self) -> list[str]:
        """The ``--exclusion-layer`` names as compared with :data:`NO_LAYER`."""
        return [str(n).strip().lower() for n in self.exclusion_layers]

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

    def in_metres(self, k: float) -> "Lengths":
        """Every length option in metres (``k`` metres per drawing unit), defaults applied:
        the one place where the options are converted."""
        def or_default(value: float | None, default: float) -> float:
            return default if value is None else to_metres(value, k)

        return Lengths(guide_offset=to_metres(self.guide_offset, k), step=or_default(self.step, DEFAULT_STEP),
                       snapshot_every=or_default(self.snapshot_every, DEFAULT_SNAPSHOT_EVERY),
                       snap=or_default(self.snap, DEFAULT_SNAP), margin=to_metres(self.margin, k),
                       clearance=to_metres(self.wingtip_clearance, k),
                       taxiway_width=to_metres(self.taxiway_width, k), m1=or_default(self.m1, DEFAULT_M1),
                       close_gaps=or_default(self.close_gaps, DEFAULT_CLOSE_GAPS),
                       vertical=to_metres(self.vertical_clearance, k))

    def settings(self, k: float, aircraft: Aircraft, standard: str, standard_reason: str, layer_contexts: dict,
                 routes: Sequence, network: bool = False, sites: ContextSites | None = None) -> Settings:
        """The analysis settings these options ask for one aircraft, built once.

        Parameters
        ----------
        k : float
            Metres per drawing unit.
        standard, standard_reason : str
            The standard the run applies, and why.
        layer_contexts : dict
            Centerline layer -> context, from the layer template.
        routes : sequence of Route
            The routes the run checks (their contexts' clearances are looked up).
        network : bool
            The routes are network movements: they cover both directions of travel,
            each swept as it goes (``FWD`` only).
        sites : ContextSites, optional
            Stands, buildings and the network the contexts are read from besides the
            layers (:attr:`dxfturn.pipeline.reading.Reading.sites`).
        """
        m = self.in_metres(k)
        return Settings.resolve(
            aircraft, routes=routes, guide=self.guide, guide_offset=m.guide_offset, step=m.step,
            directions=("FWD",) if network else Settings.travelled(tuple(self.directions), self.two_way),
            standard=standard,
            standard_reason=standard_reason, margin=m.margin, clearance=m.clearance,
            vertical=m.vertical, heights=self.heights, snapshot_every=m.snapshot_every, envelope=self.envelope, fillets=self.methods(standard),
            taxiway_width=m.taxiway_width, two_way=self.two_way, m1=m.m1, context=self.context or "taxiway",
            layer_contexts=layer_contexts, context_given=self.context is not None,
            plot_scale=parse_plot_scale(self.plot_scale), detail=self.detail, sites=sites)


@dataclass(frozen=True)
class Lengths:
    """The length options in metres, their defaults applied (see :meth:`Options.in_metres`)."""

    guide_offset: float
    step: float
    snapshot_every: float
    snap: float
    margin: float | None
    clearance: float | None
    taxiway_width: float | None
    m1: float
    close_gaps: float
    vertical: float | None = None


#: Largest values (metres) the length options can mean; beyond them a unit is wrong.
SIZE_LIMITS = {"--step": ("step", 1000.0), "--snapshot-every": ("snapshot_every", 1.0e5),
               "--margin": ("margin", 100.0), "--wingtip-clearance": ("wingtip_clearance", 500.0),
               "--taxiway-width": ("taxiway_width", 500.0), "--m1": ("m1", 100.0),
               "--guide-offset": ("guide_offset", 100.0), "--snap": ("snap", 50.0),
               "--close-gaps": ("close_gaps", 5.0), "--vertical-clearance": ("vertical_clearance", 50.0)}


def check_sizes(opt: Options, k: float, units: str) -> None:
    """Length options in the drawing's units that cannot be meant (a metre value given
    for millimetres, 1e9): refused, naming the option, before any work."""
    for name, (attr, limit) in SIZE_LIMITS.items():
        v = getattr(opt, attr)
        if v is not None and to_metres(abs(v), k) > limit:
            raise DxfturnError(f"{name} {v:g} {units} is {to_metres(abs(v), k):.4g} m, more than {limit:g} m can be meant; "
                               f"check the value and the drawing's units (--units)")
