"""What a run found: one aircraft's :class:`Result`, several aircraft's :class:`FleetResult`.

Contract: a result holds the typed analysis (settings, route results, features) and
what was read; its ``report`` builds the JSON report from it without changing it.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np

from dxfturn import __version__
from dxfturn.analysis.settings import Settings
from dxfturn.present.fleet import fleet_report
from dxfturn.analysis.places import merged
from dxfturn.present.network import network_entry, run_places, violation_place_entry
from dxfturn.present.scale import Scale
from dxfturn.present.report import build_report
from dxfturn.present.verdicts import run_verdict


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
    settings: Settings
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
    #: the reasons among ``incomplete`` that are parts left out (movements, centerlines):
    #: they keep the run from passing, not the routes that were analysed in full
    not_analysed: list = field(default_factory=list)
    #: the stands with their movements (analysis.stands.StandInfo), and what was found at
    #: every other dead end (analysis.ends.EndTurn)
    stands: list = field(default_factory=list)
    end_turns: list = field(default_factory=list)
    #: the violation places (analysis.places.RankedPlace), most severe first: made once
    #: per run (:func:`dxfturn.present.network.run_places`), with or without a network;
    #: the report, the terminal, the drawing's numbered markers and the preview all
    #: take them from here
    places: list | None = None
    #: False when the run was made without its drawing (``Options.draw``: a report or a
    #: compatibility matrix alone); such a result has no features and cannot be written
    drawn: bool = True
    #: what the incremental store gave (:class:`dxfturn.pipeline.store.CacheStats`), None
    #: without one (``Options.cache``)
    cache_stats: object = None
    #: what ``not_analysed`` says, typed (:class:`dxfturn.model.LeftOut`, one per reason,
    #: in its order): which edges and stands each part left out concerns
    left_out: tuple = ()

    def __post_init__(self) -> None:
        if self.places is None:
            self.places = run_places(self.routes, self.drawing, self.settings.aircraft_code
                                     if self.settings is not None else "", self.network)

    @property
    def caveats(self) -> list:
        """Warnings that change what was checked: the reasons of an incomplete run, and
        the reading's own (assumed units, repairs, closed gaps)."""
        return list(self.incomplete) + [w for w in self.drawing.warnings if w not in self.incomplete]

    @property
    def failed(self) -> int:
        """Number of violations over every route and direction."""
        return sum(len(dr.violations) for r in self.routes for dr in r.directions)

    def report(self, output: str | Path | None = None, notes: Sequence[str] = ()) -> dict:
        """The JSON report (:func:`dxfturn.present.report.build_report`); ``notes`` are
        the writer's, listed after the run's warnings."""
        rep = build_report(version=__version__, drawing=self.drawing, output=output, settings=self.settings,
                           results=self.routes, warnings=list(self.warnings) + list(notes),
                           layer_template=self.template.name,
                           incomplete=self.incomplete,
                           every_route=[w for w in self.incomplete if w not in self.not_analysed])
        rep["layers_read"] = {role: list(names) for role, names in self.layers.items()}
        _reading_entries(self, rep)
        # every run's places, with a network or without (a network's are its entry's too)
        scale = Scale(self.drawing)
        if self.network is not None:
            rep["network"] = network_entry(self.network, self.found, self.routes, self.curve_groups, self.drawing,
                                           self.stands, self.end_turns, self.places)
            rep["violation_places"] = rep["network"]["violation_places"]
        else:
            rep["violation_places"] = [violation_place_entry(p, scale) for p in self.places]
        return rep


@dataclass
class FleetResult:
    """Several aircraft analysed on one drawing read once: one :class:`Result` each.

    The drawing gets one layer set per aircraft; the report has every aircraft's routes
    (ids prefixed with the aircraft code) and, per route, check and curve, the critical
    aircraft (see :func:`dxfturn.present.fleet.fleet_report`).
    """

    results: list

    @property
    def drawing(self):
        return self.results[0].drawing

    @property
    def failed(self) -> int:
        return sum(r.failed for r in self.results)

    @property
    def places(self) -> list:
        """Every aircraft's violation places in one order of severity, numbered from 1
        (:func:`dxfturn.analysis.places.merged`; each aircraft's report keeps its own)."""
        return merged([r.places for r in self.results])

    @property
    def incomplete(self) -> list:
        return list(dict.fromkeys(w for r in self.results for w in r.incomplete))

    @property
    def caveats(self) -> list:
        return list(dict.fromkeys(w for r in self.results for w in r.caveats))

    @property
    def warnings(self) -> list:
        return list(dict.fromkeys(w for r in self.results for w in r.warnings))

    def report(self, output: str | Path | None = None, notes: Sequence[str] = ()) -> dict:
        """The fleet's JSON report (:func:`dxfturn.present.report.fleet_report`)."""
        return fleet_report([r.report(output, notes) for r in self.results],
                            [run_verdict(r.routes, r.incomplete) for r in self.results])


def _reading_entries(result: Result, rep: dict) -> None:
    """The reader's accounting and near misses in the report."""
    if result.accounting is not None:
        rep["entities"] = result.accounting.entry(result.ignore_types)
    scale = result.drawing
    rep["near_misses"] = [{**m, **dict(zip(("x", "y"), (float(v) for v in scale.to_drawing(
        np.array([m["x"], m["y"]])))))} for m in result.near_misses]
