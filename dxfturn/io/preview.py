"""The preview a designer looks at: an overview page and one inset page per worst place.

:func:`render` draws a run's :class:`~dxfturn.pipeline.Result` with matplotlib (no
screen) straight from its data, not by rendering the output DXF: dxfturn's features
(local metres, mapped back to drawing coordinates), the pavement and obstacles as they
were read, and the rest of the input drawing as thin grey lines underneath. Rendering
the whole output modelspace with ezdxf's drawing add-on took most of a minute on a real
airport; this takes seconds.

Pages
-----
The **overview** shows the analysed area with a title line (drawing, aircraft, verdict,
date), a legend with one entry per kind of thing drawn, a scale bar with a round length
in the drawing's units, and every violation place marked and numbered. The **places**
are numbered in one sequence: violation places first, worst first (pavement and
obstacle violations by shortfall, then steering by excess angle), then the curves with
fillet proposals, largest added area first. Each of the first ``pages`` places gets an
**inset page** framed on it, with its own scale bar and a caption saying what, where and
its number.

Files: a ``.pdf`` holds every page in one document (overview first). A ``.png`` or
``.svg`` holds the overview; the inset pages go beside it as ``NAME-1.png``,
``NAME-2.png``, ... (:func:`page_paths`). Every file is written atomically.

Sizes
-----
Pages are A4 landscape by default. Line widths, markers and text are in points (not
drawing units, which vanish on an airport and swamp a turn) and scale with the page's
size, so a larger page reads the same when fitted to a screen. Colours are the layer
template's, darkened where they are too light to read on white paper (yellow, cyan).
The drawing's +Y is drawn up; a DXF does not say where north is, so no north arrow.
"""
from __future__ import annotations

import datetime
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import shapely

from dxfturn.errors import DxfturnError
from dxfturn.io.files import replace_atomically
from dxfturn.io.marks import is_ours

#: A4 landscape, inches.
PAGE_SIZE = (11.69, 8.27)
#: Resolution of PNG pages (dots per inch).
DPI = 200
#: Inset pages written when the caller does not say.
DEFAULT_PAGES = 6
FORMATS = ("png", "svg", "pdf")
#: Worst points of the same kind, part and side closer than this (m) are one place.
SAME_PLACE = 1.0

#: Colours of the input drawn underneath dxfturn's layers.
PAVEMENT_FILL, PAVEMENT_EDGE = "#e8e4d8", "#a39c88"
OBSTACLE_FILL, OBSTACLE_EDGE = "#b9b9b9", "#555555"
UNDERLAY = "#b4b4b4"
CENTERLINE = "#8a7a00"
VIOLATION = "#e00000"

#: How each output layer is drawn: legend text, line width (points at A4), line style,
#: drawing order. Fillet layers are added from :data:`dxfturn.fillet.METHODS`.
STYLES = {
    "envelope": ("swept envelope", 0.3, "-", 2),
    "snapshots": ("aircraft snapshots", 0.3, "-", 3),
    "stabiliser": ("stabiliser tip tracks", 0.4, "-", 4),
    "main_gear_legs": ("gear leg wheel tracks", 0.35, "-", 4),
    "nose_gear": ("nose gear track", 0.45, "-", 4),
    "main_gear_centre": ("main gear centre track", 0.45, "center", 4),
    "wingtip_clearance": ("wingtip clearance offset", 0.5, "dashed", 5),
    "wingtip": ("wingtip tracks", 0.6, "-", 5),
    "gear_margin": ("gear edge margin offset", 0.6, "dashed", 6),
    "main_gear_outer": ("outer main wheel tracks", 0.9, "-", 6),
    "steering": ("steering limit exceeded", 2.4, "-", 8),
    "violations": ("violation stretch", 2.4, "-", 8),
}
FILLET_NAMES = {"icao": "ICAO fillet", "icao-composite": "ICAO composite fillet", "faa": "FAA fillet",
                "exact": "exact fillet", "outer": "outer side fillet"}
DASHES = {"-": "-", "dashed": (0, (5.0, 2.5)), "center": (0, (9.0, 2.5, 2.0, 2.5))}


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

    A place where several routes (network movements, directions) fail the same way
    (same kind, part and side, worst points within :data:`SAME_PLACE`) is one place,
    shown with its worst violation.
    """
    from dxfturn.present.draw import violation_text
    from dxfturn.units import DrawingLengths

    runs = _runs(result)
    drawing = runs[0].drawing
    fmt = DrawingLengths(drawing.metres_per_unit, drawing.units)
    found: list = []
    for rr, span, code in _routes(runs):
        for dr in rr.directions:
            for v in dr.violations:
                steering = v.kind == "steering"
                short = (v.worst - v.required) if steering else (v.required - v.worst)
                xy = np.array([v.x, v.y])
                old = next((p for p in found if p.same == (v.kind, v.part, v.side)
                            and np.hypot(*(p.xy - xy)) < SAME_PLACE), None)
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
    # lengths before angles: a metre short and a degree over do not compare
    ordered = sorted(found, key=lambda p: (p.check == "steering", -p.rank))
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
    ordered += sorted(curves, key=lambda p: -p.rank)
    for n, p in enumerate(ordered, 1):
        p.number = n
    return ordered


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


def summary_lines(entry: dict) -> list[str]:
    """Terminal lines for the report's ``preview`` object: the files and the places
    that have a page."""
    lines = ["preview: " + ", ".join(entry["files"])]
    for p in entry["places"]:
        if p["page"]:
            lines.append(f"  {p['number']:>3}  {p['caption']}")
    rest = sum(1 for p in entry["places"] if not p["page"])
    if rest:
        lines.append(f"  ... and {rest} more place{'s' * (rest != 1)} numbered on the overview "
                     "and listed in the report (--preview-pages)")
    return lines


def _runs(result) -> list:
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
    runs = _runs(result)
    pts = np.concatenate([r.guideline.point(r.guideline.drawing_stations(10.0)) for r in runs[0].found])
    pad = 1.5 * max(run.settings.aircraft.wingspan or 40.0 for run in runs) + 40.0
    lo, hi = pts.min(axis=0) - pad, pts.max(axis=0) + pad
    return (*lo, *hi)


def scale_length(width: float) -> float:
    """A round length (1, 2 or 5 times a power of ten) of about a fifth of ``width``."""
    target = width / 5.0
    power = 10.0 ** math.floor(math.log10(target))
    return max(m for m in (1.0, 2.0, 5.0) if m * power <= target) * power


def render(result, path, pages: int = DEFAULT_PAGES, page_size=PAGE_SIZE, dpi: int = DPI) -> tuple:
    """Draw the preview of ``result``: the overview and up to ``pages`` inset pages.

    Parameters
    ----------
    result : dxfturn.pipeline.Result or FleetResult
        A fleet's aircraft are drawn together, their places numbered in one sequence.
    path : str or Path
        ``.png``, ``.svg`` or ``.pdf``; the format follows the suffix.
    pages : int
        Inset pages, one per place (:func:`places`), worst first.
    page_size : (float, float)
        Page width and height, inches.
    dpi : int
        PNG resolution.

    Returns
    -------
    (list of Path, list of Place)
        The files written (overview first) and every place, numbered.

    Raises
    ------
    DxfturnError
        When the format is not one of :data:`FORMATS` or a file cannot be written.
    """
    path = Path(path)
    fmt = path.suffix.lstrip(".").lower()
    if fmt not in FORMATS:
        raise DxfturnError(f"preview {path}: give a .png, .svg or .pdf file name")
    if pages < 0:
        raise DxfturnError(f"--preview-pages {pages}: give 0 or more pages")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    every = places(result)
    inset = every[:pages]
    sheet = Sheet(result, page_size)
    try:
        sheet.draw(every)
        jobs = [(sheet.overview, None)] + [(sheet.inset, p) for p in inset]
        if fmt == "pdf":
            from matplotlib.backends.backend_pdf import PdfPages

            def write_pdf(tmp):
                with PdfPages(tmp) as pdf:
                    for page, place in jobs:
                        page(place)
                        pdf.savefig(sheet.fig)

            replace_atomically(path, write_pdf)
            return [path], every
        written = []
        for (page, place), target in zip(jobs, page_paths(path, len(inset))):
            page(place)
            replace_atomically(target, lambda tmp: sheet.fig.savefig(tmp, format=fmt, dpi=dpi))
            written.append(target)
        return written, every
    finally:
        plt.close(sheet.fig)


def rgb(aci: int) -> tuple:
    """An AutoCAD colour as RGB (0-1) readable on white: black for 7, light ones darkened."""
    from ezdxf.colors import aci2rgb

    if aci in (7, 0, 256, None):
        return (0.0, 0.0, 0.0)
    c = np.array(aci2rgb(int(aci)), float) / 255.0
    luminance = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
    if luminance > 0.55:
        c = c * 0.55 / luminance
    return tuple(c)


class Sheet:
    """One matplotlib figure holding every artist once; pages only move the window.

    The map axes show drawing coordinates (drawing units); the title, legend, scale
    bar and caption change from page to page.
    """

    def __init__(self, result, page_size):
        import matplotlib.pyplot as plt

        self.result = result
        self.runs = _runs(result)
        self.first = self.runs[0]
        self.drawing = self.first.drawing
        self.width, self.height = page_size
        # widths, markers and text grow with the page (points at A4)
        self.k = math.sqrt(self.width * self.height / (PAGE_SIZE[0] * PAGE_SIZE[1]))
        self.fig = plt.figure(figsize=page_size)
        top, bottom = 1 - 0.55 / self.height * self.k, 0.45 / self.height * self.k
        self.ax = self.fig.add_axes([0.015, bottom, 0.76, top - bottom])
        self.ax.set_aspect("equal", adjustable="box")
        self.ax.set_xticks([])
        self.ax.set_yticks([])
        for s in self.ax.spines.values():
            s.set_linewidth(0.6 * self.k)
        self.legend_entries = []
        self.title = self.fig.text(0.015, 1 - 0.3 / self.height * self.k, "", fontsize=11 * self.k,
                                   weight="bold", va="center")
        self.caption = self.fig.text(0.015, 0.22 / self.height * self.k, "", fontsize=8.5 * self.k, va="center")
        self.scalebar = []
        self.numbers = []
        self.focus = None

    # -- drawing ---------------------------------------------------------------------
    def xy(self, pts):
        return self.drawing.to_drawing(np.asarray(pts, float).reshape(-1, 2))

    def draw(self, every):
        """Add every artist: the input underneath, dxfturn's features, the places."""
        self._input()
        self._features()
        self._places(every)
        self._legend()

    def _lines(self, lines, colour, width, style="-", z=1, label=None, alpha=1.0):
        from matplotlib.collections import LineCollection

        lines = [ln for ln in lines if len(ln) >= 2]
        if not lines:
            return None
        coll = LineCollection(lines, colors=[colour], linewidths=width * self.k, linestyles=DASHES.get(style, style),
                              zorder=z, alpha=alpha, capstyle="round", joinstyle="round")
        self.ax.add_collection(coll, autolim=False)
        if label:
            self.legend_entries.append((label, coll))
        return coll

    def _areas(self, polygons, face, edge, width, z, label=None):
        from matplotlib.collections import PathCollection

        paths = [_path(self.xy, p) for g in polygons for p in shapely.get_parts(g)
                 if isinstance(p, shapely.Polygon) and not p.is_empty]
        if not paths:
            return None
        coll = PathCollection(paths, facecolors=[face], edgecolors=[edge], linewidths=width * self.k, zorder=z)
        self.ax.add_collection(coll, autolim=False)
        if label:
            self.legend_entries.append((label, coll))
        return coll

    def _input(self):
        r = self.first
        if r.pavement is not None:
            self._areas([r.pavement], PAVEMENT_FILL, PAVEMENT_EDGE, 0.4, 0, "pavement (as read)")
        frame = overview_frame(self.result)
        tol = (frame[2] - frame[0]) / self.drawing.metres_per_unit / 20000.0
        self._lines(underlay(self.drawing, tol), UNDERLAY, 0.3, z=0.5, label="input drawing")
        obst = [o.geometry for o in r.obstacles]
        self._areas([g for g in obst if g.geom_type.endswith("Polygon")], OBSTACLE_FILL, OBSTACLE_EDGE, 0.6, 1,
                    "obstacles")
        lines = [self.xy(np.asarray(ln.coords)) for g in obst if not g.geom_type.endswith("Polygon")
                 for ln in shapely.get_parts(g) if ln.geom_type in ("LineString", "LinearRing")]
        self._lines(lines, OBSTACLE_EDGE, 0.9, z=1, label=None if any(g.geom_type.endswith("Polygon") for g in obst)
                    else "obstacles")
        points = [g for g in obst if g.geom_type in ("Point", "MultiPoint")]
        if points:
            xy = self.xy(shapely.get_coordinates(points))
            art = self.ax.scatter(xy[:, 0], xy[:, 1], s=(5 * self.k) ** 2, marker="x", c=[OBSTACLE_EDGE],
                                  linewidths=1.0 * self.k, zorder=1)
            self.legend_entries.append(("obstacle points", art))
        centerlines = [self.xy(rt.guideline.point(rt.guideline.drawing_stations(2.0))) for rt in r.found]
        self._lines(centerlines, CENTERLINE, 0.5, style="center", z=1.5, label="centerlines analysed")

    def _features(self):
        from dxfturn.fillets.fillet import METHODS
        from dxfturn.present.draw import fillet_key

        tmpl = self.first.template
        lines, areas = {}, {}
        for f in (f for run in self.runs for f in run.features):
            group = (f.key, f.severity)
            if f.kind == "polyline" and f.points is not None:
                lines.setdefault(group, []).append(self.xy(f.points))
            elif f.kind == "edge":
                lines.setdefault(group, []).extend(self.xy(_flatten(sg)) for sg in f.geometry)
            elif f.kind == "polygon":
                areas.setdefault(f.key, []).append(f.geometry)
            elif f.kind == "insert":
                lines.setdefault(group, []).extend(self._symbol(f))
        fillet_styles = {fillet_key(m): (FILLET_NAMES.get(m, m), 1.0, "-", 7) for m in (*METHODS, "outer")}
        styles = {**STYLES, **fillet_styles}
        for key, polys in areas.items():
            base = rgb(tmpl.layers[key].color) if key in tmpl.layers else (0.5, 0.5, 0.5)
            label, width, _, z = styles.get(key, (key, 0.5, "-", 2))
            fill = (*base, 0.10) if key == "envelope" else (*base, 0.35)
            self._areas(polys, fill, (*base, 0.6 if key == "envelope" else 1.0), width, z, label)
        for (key, severity), segs in sorted(lines.items(), key=lambda kv: styles.get(kv[0][0], ("", 0, "", 4))[3]):
            label, width, style, z = styles.get(key, (key, 0.5, "-", 4))
            if key in fillet_styles and key in areas:
                label = None        # the hatched area stands for the method in the legend
            colour = rgb(tmpl.layers[key].color_for(severity)) if key in tmpl.layers else (0.3, 0.3, 0.3)
            if key == "violations" and severity == "warning":
                # a design warning and a violation each have their legend entry
                label = "warning stretch"
            if key == "snapshots":
                colour = (0.35, 0.35, 0.35)
            self._lines(segs, colour, width, style, z, label)

    def _symbol(self, f):
        """The aircraft symbol's polylines placed at a snapshot."""
        block = next((b for run in self.runs for b in run.blocks if b.name == f.block), None)
        if block is None:
            return []
        c, s = math.cos(f.rotation), math.sin(f.rotation)
        rot = np.array([[c, s], [-s, c]])
        out = []
        for pts, closed, _ in block.polylines:
            pts = np.asarray(pts, float)
            if closed:
                pts = np.vstack([pts, pts[:1]])
            out.append(self.xy(pts @ rot + f.points[0]))
        return out

    def _places(self, every):
        """Markers in points (the same size on every page and at every scale), numbered."""
        viol = [p for p in every if p.kind == "violation"]
        if viol:
            xy = self.xy(np.array([p.xy for p in viol]))
            marker = self.ax.scatter(xy[:, 0], xy[:, 1], s=(15 * self.k) ** 2, facecolors="none",
                                     edgecolors=VIOLATION, linewidths=2.0 * self.k, zorder=20, gid="violation-markers")
            self.legend_entries.append(("violation place (numbered)", marker))
        for p in every:
            x, y = self.xy(p.xy)[0]
            colour = VIOLATION if p.kind == "violation" else (0.25, 0.25, 0.25)
            t = self.ax.annotate(str(p.number), (x, y), xytext=(9 * self.k, 9 * self.k), textcoords="offset points",
                                 fontsize=8 * self.k, weight="bold", color=colour, zorder=21,
                                 bbox=dict(boxstyle="round,pad=0.2", fc="white", ec=colour, lw=0.8 * self.k),
                                 arrowprops=dict(arrowstyle="-", color=colour, lw=0.7 * self.k, shrinkA=0,
                                                 shrinkB=4 * self.k),
                                 annotation_clip=True)
            self.numbers.append((p, t))

    def _legend(self):
        from matplotlib.lines import Line2D
        from matplotlib.patches import Patch
        from matplotlib.collections import PathCollection

        handles, labels = [], []
        seen = set()
        for label, art in self.legend_entries:
            if label in seen:
                continue
            seen.add(label)
            if label == "obstacle points":
                h = Line2D([], [], marker="x", ls="", mec=OBSTACLE_EDGE, mew=1.0 * self.k, ms=5 * self.k)
            elif isinstance(art, PathCollection) and art.get_gid() == "violation-markers":
                h = Line2D([], [], marker="o", ls="", mfc="none", mec=VIOLATION, mew=2.0 * self.k, ms=11 * self.k)
            elif isinstance(art, PathCollection):
                h = Patch(fc=art.get_facecolor()[0], ec=art.get_edgecolor()[0], lw=art.get_linewidth()[0])
            else:
                ls = art.get_linestyle()[0]
                h = Line2D([], [], color=art.get_color()[0], lw=max(art.get_linewidth()[0], 0.8 * self.k),
                           ls=(ls[0], ls[1]) if ls[1] is not None else "-")
            handles.append(h)
            labels.append(label)
        self.legend = self.fig.legend(handles, labels, loc="upper left", bbox_to_anchor=(0.785, self.ax.get_position().y1),
                                      fontsize=7.5 * self.k, frameon=False, handlelength=2.6, borderaxespad=0.0,
                                      title="legend", title_fontsize=8.5 * self.k, alignment="left")
        self.legend.set_gid("legend")
        self.side = self.fig.text(0.785, self.ax.get_position().y0, "", fontsize=7 * self.k, va="bottom",
                                  wrap=True)

    # -- pages --------------------------------------------------------------------------
    def _window(self, frame):
        """Show a local-metre window, grown to the map's aspect, and its scale bar."""
        lo = self.xy(frame[:2])[0]
        hi = self.xy(frame[2:])[0]
        pos = self.ax.get_position(original=True)
        aspect = (pos.width * self.width) / (pos.height * self.height)
        c, w, h = (lo + hi) / 2, hi[0] - lo[0], hi[1] - lo[1]
        w, h = max(w, h * aspect), max(h, w / aspect)
        self.ax.set_xlim(c[0] - w / 2, c[0] + w / 2)
        self.ax.set_ylim(c[1] - h / 2, c[1] + h / 2)
        self._scalebar()
        self._dodge_numbers()

    def _dodge_numbers(self):
        """Put each place number beside its marker where it covers no earlier number
        (trying eight directions, then further out), in page points."""
        taken = []
        size = 12 * self.k          # a number's box, points
        to_points = 72.0 / self.fig.dpi
        (x0, x1), (y0, y1) = self.ax.get_xlim(), self.ax.get_ylim()
        for p, t in self.numbers:
            x, y = t.xy
            if not (x0 <= x <= x1 and y0 <= y <= y1):
                continue
            px, py = self.ax.transData.transform((x, y)) * to_points
            best = None
            for reach in (1.0, 1.8, 2.6):
                for dx, dy in ((1, 1), (1, -1), (-1, 1), (-1, -1), (1, 0), (-1, 0), (0, 1), (0, -1)):
                    off = np.array([dx, dy]) * 9 * self.k * reach
                    centre = np.array([px, py]) + off + np.array([size / 2 * (dx >= 0) - size / 2 * (dx < 0), 0])
                    if all(np.abs(centre - q).max() > size for q in taken):
                        best = (off, centre)
                        break
                if best:
                    break
            if best is None:
                off = np.array([9.0, 9.0]) * self.k
                best = (off, np.array([px, py]) + off)
            t.set_position(tuple(best[0]))
            t.set_horizontalalignment("left" if best[0][0] >= 0 else "right")
            t.set_verticalalignment("bottom" if best[0][1] > 0 else ("top" if best[0][1] < 0 else "center"))
            taken.append(best[1])

    def _scalebar(self):
        """A bar of four alternate black and white parts, of a round length in drawing units."""
        from matplotlib.patches import Rectangle

        for a in self.scalebar:
            a.remove()
        (x0, x1), (y0, _) = self.ax.get_xlim(), self.ax.get_ylim()
        length = scale_length(x1 - x0)
        # 3 mm high at A4, 6 mm from the corner
        pos = self.ax.get_position(original=True)
        per_inch = (x1 - x0) / (pos.width * self.width)
        bar_h = 0.12 * self.k * per_inch
        left, base = x0 + 0.25 * self.k * per_inch, y0 + 0.3 * self.k * per_inch
        back = Rectangle((left - 0.08 * self.k * per_inch, base - 0.08 * self.k * per_inch),
                         length + 0.2 * self.k * per_inch, bar_h + 0.35 * self.k * per_inch, fc="white",
                         ec="none", alpha=0.85, zorder=29)
        parts = [back]
        for i in range(4):
            parts.append(Rectangle((left + i * length / 4, base), length / 4, bar_h, fc="black" if i % 2 == 0 else "white",
                                   ec="black", lw=0.6 * self.k, zorder=30))
        parts[1].set_gid("scalebar")
        unit = self.drawing.units
        label = self.ax.text(left + length, base + bar_h * 1.4, f"{length:g} {unit}", fontsize=7.5 * self.k,
                             ha="right", va="bottom", zorder=31)
        zero = self.ax.text(left, base + bar_h * 1.4, "0", fontsize=7.5 * self.k, ha="left", va="bottom", zorder=31)
        for p in parts:
            self.ax.add_patch(p)
        self.scalebar = parts + [label, zero]
        self.scale = (length, unit)

    def _title(self, text):
        aircraft = ", ".join(f"{run.settings.aircraft.code} {run.settings.aircraft.name}" for run in self.runs)
        n = self.result.failed
        verdict = "no violations" if not n else f"{n} violation{'s' * (n != 1)}"
        viol = sum(1 for p, _ in self.numbers if p.kind == "violation")
        if viol:
            verdict += f" at {viol} place{'s' * (viol != 1)}"
        self.title.set_text(f"{Path(self.drawing.path).name}  |  {aircraft}  |  {verdict}  |  "
                            f"{datetime.date.today().isoformat()}{text}")

    def _focus_on(self, place):
        """Ring the place an inset page is about (nothing on the overview)."""
        if self.focus is not None:
            self.focus.remove()
            self.focus = None
        if place is not None:
            x, y = self.xy(place.xy)[0]
            colour = VIOLATION if place.kind == "violation" else (0.2, 0.2, 0.2)
            self.focus = self.ax.scatter([x], [y], s=(34 * self.k) ** 2, facecolors="none", edgecolors=[colour],
                                         linewidths=1.2 * self.k, linestyles="dashed", zorder=19)

    def overview(self, _place=None):
        self._focus_on(None)
        self._window(overview_frame(self.result))
        self._title("")
        fillets = sum(1 for p, _ in self.numbers if p.kind == "fillet")
        self.caption.set_text("Overview. Numbers mark the places (violations worst first"
                              + (", then curves with fillet proposals by added area" if fillets else "")
                              + "); inset pages follow.")
        self.side.set_text("")
        self.page = "overview"

    def inset(self, place: Place):
        self._focus_on(place)
        self._window(place.frame)
        self._title(f"  |  place {place.number}")
        self.caption.set_text(f"{place.number}: {_wrap(place.caption, 160)}")
        self.page = f"place {place.number}"


def _wrap(text: str, width: int) -> str:
    import textwrap

    return "\n   ".join(textwrap.wrap(text, width))


def _flatten(segment):
    """A Line/Arc edge segment, or an (n, 2) polyline, as points every metre or so."""
    if isinstance(segment, np.ndarray):
        return segment
    n = max(2, int(math.ceil(segment.length / 1.0)) + 1)
    return segment.point(np.linspace(0.0, segment.length, n))


def _path(xy, polygon):
    """A shapely polygon (with holes) as one matplotlib path, in drawing coordinates."""
    from matplotlib.path import Path as MplPath

    verts, codes = [], []
    for ring in (polygon.exterior, *polygon.interiors):
        pts = xy(np.asarray(ring.coords))
        if len(pts) < 3:
            continue
        verts.append(pts)
        c = np.full(len(pts), MplPath.LINETO, dtype=np.uint8)
        c[0], c[-1] = MplPath.MOVETO, MplPath.CLOSEPOLY
        codes.append(c)
    return MplPath(np.concatenate(verts), np.concatenate(codes))


def underlay(drawing, tol: float, max_entities: int = 200_000) -> list:
    """The input drawing's lines as polylines in drawing coordinates (dxfturn's own
    layers left out), curves flattened to ``tol`` drawing units, block references
    exploded; at most ``max_entities`` of them."""
    from ezdxf import path as ezpath

    doc = drawing.doc
    ours = {layer.dxf.name.upper() for layer in doc.layers if is_ours(layer)}
    out = []

    def add(entities, depth):
        for e in entities:
            if len(out) > max_entities:
                return
            if e.dxf.get("layer", "0").upper() in ours:
                continue
            t = e.dxftype()
            if t == "INSERT":
                if depth < 4:
                    try:
                        add(e.virtual_entities(), depth + 1)
                    except Exception:  # noqa: BLE001 - a broken block only loses its preview
                        pass
                continue
            if t not in ("LINE", "LWPOLYLINE", "POLYLINE", "ARC", "CIRCLE", "ELLIPSE", "SPLINE", "SOLID", "TRACE",
                         "3DFACE"):
                continue
            try:
                p = ezpath.make_path(e)
                for sub in p.sub_paths():
                    pts = np.array([(v.x, v.y) for v in sub.flattening(tol, segments=4)])
                    if len(pts) >= 2 and np.isfinite(pts).all():
                        out.append(pts)
            except Exception:  # noqa: BLE001 - what cannot be drawn is left out of the preview only
                pass

    add(doc.modelspace(), 0)
    return out
