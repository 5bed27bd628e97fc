"""The places of a preview: what is worth a look, numbered, and how they are reported.

A **place** is a violation place (several routes, movements or directions failing the
same way at one spot are one place, :func:`same_place`) or a curve with fillet
proposals. :func:`places` numbers them in one sequence, violation places worst first
(pavement and obstacle violations by shortfall, then steering by excess angle), then
the curves by added area. :func:`report_entry` says in the report where each is,
and :func:`dxfturn.present.lines.summary_lines` on the terminal, and which page shows it; :func:`page_paths`
names the files of the pages.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import shapely

from dxfturn.model import Violation
from dxfturn.present.draw import violation_text
from dxfturn.units import DrawingLengths

#: Worst points of the same kind, part and side closer than this (m) are one place.
SAME_PLACE = 1.0
#: How fillet methods are named in captions and in the legend.
FILLET_NAMES = {"icao": "ICAO fillet", "icao-composite": "ICAO composite fillet", "faa": "FAA fillet",
                "exact": "exact fillet", "outer": "outer side fillet"}


@dataclass(eq=False)
class Place:
    """One numbered place of the preview: a violation or a curve's fillets.

    Attributes
    ----------
    number : int
        From 1, in the order of :func:`places`.
    kind : str
        ``"violation"`` or ``"fillet"``.
    xy : array (2,)
        Local metres: the worst point, or the middle of the fillets.
    frame : (xmin, ymin, xmax, ymax)
        Local metres the inset page shows (before it is grown to the page's aspect).
    caption : str
        What it is, in the drawing's units.
    rank : float
        Shortfall (m; degrees for steering), or added area (m2).
    check : str
        For a violation: ``"pavement"``, ``"obstacle"`` or ``"steering"``.
    routes : list of str
        The routes (movements) that fail there, or whose curve it is.
    same : tuple
        A violation's kind, part and side: what makes two worst points one place.
    """

    number: int
    kind: str
    xy: np.ndarray
    frame: tuple
    caption: str
    rank: float
    routes: list = field(default_factory=list)
    check: str = ""
    same: tuple = ()


def page_paths(path, n: int) -> list[Path]:
    """The files a preview of ``n`` inset pages writes: one PDF, or the overview and
    ``NAME-1.EXT`` ... ``NAME-n.EXT`` beside it."""
    path = Path(path)
    if path.suffix.lower() == ".pdf":
        return [path]
    return [path] + [path.with_name(f"{path.stem}-{i}{path.suffix}") for i in range(1, n + 1)]


def places(result) -> list[Place]:
    """Every place worth a look, numbered: violation places worst first, then the
    curves with fillet proposals, largest added area first.

    A place where several routes (network movements, directions) fail the same way is
    one place (:func:`same_place`), shown with its worst violation.
    """
    runs = each_run(result)
    drawing = runs[0].drawing
    fmt = DrawingLengths(drawing.metres_per_unit, drawing.units)
    found = _violation_places(runs, fmt)
    # lengths before angles: a metre short and a degree over do not compare
    ordered = sorted(found, key=lambda p: (p.check == "steering", -p.rank))
    curves = _fillet_places(runs, fmt)
    ordered += sorted(curves, key=lambda p: -p.rank)
    for n, p in enumerate(ordered, 1):
        p.number = n
    return ordered


def same_place(found: list[Place], v: Violation, xy: np.ndarray) -> Place | None:
    """The violation place already ``found`` that violation ``v``, worst point ``xy``
    (local metres), is one with: the same kind, part and side, worst points closer than
    :data:`SAME_PLACE` (the preview's "same place" rule). None when it is a new place."""
    return next((p for p in found if p.same == (v.kind, v.part, v.side)
                 and np.hypot(*(p.xy - xy)) < SAME_PLACE), None)


def _violation_places(runs: list, fmt: DrawingLengths) -> list[Place]:
    """One place per violation place (:func:`same_place`), each with its worst violation
    and every route that fails there, in the order found."""
    drawing = runs[0].drawing
    found: list = []
    for rr, span, code in _routes(runs):
        for dr in rr.directions:
            for v in dr.violations:
                steering = v.kind == "steering"
                short = (v.worst - v.required) if steering else (v.required - v.worst)
                xy = np.array([v.x, v.y])
                old = same_place(found, v, xy)
                if old is not None:
                    old.routes.append(rr.route.id)
                    if short <= old.rank:
                        continue
                st = np.linspace(v.station_start, v.station_end, 50)
                pts = np.vstack([dr.sweep.guideline.point(st), [xy]])
                x, y = drawing.to_drawing(xy)
                where = f"{code}route {rr.route.id}" + ("" if dr.direction == "FWD" else " reversed")
                caption = (f"{violation_text(v, fmt)} ({where}; short by "
                           + (f"{short:.1f} deg" if steering else fmt.text(short)) + f"; x {x:.1f}, y {y:.1f})")
                place = Place(0, "violation", xy, _frame(pts, span), caption, short,
                              (old.routes if old else [rr.route.id]), v.kind, (v.kind, v.part, v.side))
                if old is None:
                    found.append(place)
                else:
                    found[next(i for i, p in enumerate(found) if p is old)] = place
    return found


def _fillet_places(runs: list, fmt: DrawingLengths) -> list[Place]:
    """One place per curve with drawn fillet proposals (each proposal once), in the
    order found."""
    drawing = runs[0].drawing
    seen = set()
    curves = []
    for rr, span, code in _routes(runs):
        for dr in rr.directions:
            for index, cf in dr.fillets.items():
                props = [p for p in cf.proposals if p.drawn and id(p) not in seen]
                if not props:
                    continue
                seen.update(id(p) for p in props)
                geom = shapely.union_all([g for p in props for g in p.drawn])
                lo, hi = np.array(geom.bounds[:2]), np.array(geom.bounds[2:])
                what = "; ".join(f"{FILLET_NAMES.get(p.method, p.method)} ({p.side}) +{fmt.area_text(p.added_area)}, "
                                 + {True: "verified", False: "NOT verified", None: "not proved"}[p.verified]
                                 for p in props)
                x, y = drawing.to_drawing((lo + hi) / 2)
                caption = f"{code}fillets of route {rr.route.id} curve {index + 1}: {what} (x {x:.1f}, y {y:.1f})"
                curves.append(Place(0, "fillet", (lo + hi) / 2, _frame(np.array([lo, hi]), span), caption,
                                    max(p.added_area for p in props), [rr.route.id]))
    return curves


def report_entry(files, every, pages: int, drawing) -> dict:
    """The report's ``preview`` object: the files written and every numbered place
    (drawing coordinates), with the page showing it when it has one."""
    files = [str(f) for f in files]
    pdf = len(files) == 1 and files[0].lower().endswith(".pdf")
    out = []
    for p in every:
        x, y = drawing.to_drawing(p.xy)
        page = None
        if p.number <= pages:
            page = f"{files[0]} page {p.number + 1}" if pdf else files[p.number]
        out.append({"number": p.number, "kind": p.kind, "check": p.check or None, "x": round(float(x), 3),
                    "y": round(float(y), 3), "routes": list(dict.fromkeys(p.routes)), "caption": p.caption,
                    "page": page})
    return {"files": files, "places": out}


def each_run(result) -> list:
    """The runs of a result: one, or each aircraft's of a fleet."""
    return list(getattr(result, "results", None) or [result])


def _routes(runs):
    """(route result, wingspan, caption prefix) of every route of every run; the prefix
    names the aircraft when there are several."""
    for run in runs:
        code = f"{run.settings.aircraft_code} " if len(runs) > 1 else ""
        for rr in run.routes:
            yield rr, run.settings.aircraft.wingspan or 40.0, code


def _frame(pts, span: float) -> tuple:
    """A window around some points: padded by a wingspan, at least 2.5 wingspans wide."""
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    c, half = (lo + hi) / 2, np.maximum((hi - lo) / 2 + span, 1.25 * span)
    return (*(c - half), *(c + half))


def overview_frame(result) -> tuple:
    """Local-metre window around the analysed routes, padded for the wingtip tracks."""
    runs = each_run(result)
    pts = np.concatenate([r.guideline.point(r.guideline.drawing_stations(10.0)) for r in runs[0].found])
    pad = 1.5 * max(run.settings.aircraft.wingspan or 40.0 for run in runs) + 40.0
    lo, hi = pts.min(axis=0) - pad, pts.max(axis=0) + pad
    return (*lo, *hi)
