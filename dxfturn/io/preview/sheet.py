"""The preview's page: one matplotlib figure holding every artist once.

:class:`Sheet` draws the input underneath (pavement and obstacles as read, the rest of
the drawing in grey, :func:`dxfturn.io.preview.underlay.underlay`), dxfturn's features
in their layer template's colours (:func:`rgb`; a violation or warning in its
severity's, :meth:`dxfturn.io.templates.LayerStyle.color_for`), the numbered places
and a legend; a page (:meth:`Sheet.overview`, :meth:`Sheet.inset`) only moves the window
and changes the title, scale bar and caption. Sizes are points at A4 (``k`` scales
them with the page); matplotlib and ezdxf are loaded on use.
"""
from __future__ import annotations

import datetime
import math
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import shapely

from dxfturn.fillets.proposal import METHODS
from dxfturn.geom.stations import even_stations
from dxfturn.io.preview.focus import CLUSTER_ABOVE, CLUSTER_MM, MOVEMENT_KEYS, causing_directions, clusters, movement_lines
from dxfturn.io.preview.places import FILLET_NAMES, Place, each_run, overview_frame
from dxfturn.io.preview.underlay import underlay
from dxfturn.present.draw import correction_key, fillet_key
from dxfturn.present.wording import counted, violations_text

if TYPE_CHECKING:
    from collections.abc import Callable, Iterable, Sequence
    from matplotlib.collections import LineCollection, PathCollection
    from matplotlib.path import Path as MplPath
    from matplotlib.typing import ColorType
    from dxfturn.geom.segments import Segment
    from dxfturn.pipeline.result import FleetResult, Result
    from dxfturn.present.features import Feature

#: A4 landscape, inches.
PAGE_SIZE = (11.69, 8.27)

#: Colours of the input drawn underneath dxfturn's layers.
PAVEMENT_FILL, PAVEMENT_EDGE = "#e8e4d8", "#a39c88"
OBSTACLE_FILL, OBSTACLE_EDGE = "#b9b9b9", "#555555"
UNDERLAY = "#b4b4b4"
CENTERLINE = "#8a7a00"
VIOLATION = "#e00000"
#: Leaders and label boxes: thin, dashed and dark grey, never read as a violation stretch.
LEADER = "#505050"

#: How each output layer is drawn: legend text, line width (points at A4), drawing
#: order. Fillet layers are added from :data:`dxfturn.fillets.proposal.METHODS`. Colours and line
#: styles are the layer template's (:data:`LINETYPES`).
STYLES = {
    "envelope": ("swept envelope", 0.3, 2),
    "snapshots": ("aircraft snapshots", 0.3, 3),
    "tug": ("push-back (tug)", 0.6, 3.5),
    "stabiliser": ("stabiliser tip tracks", 0.4, 4),
    "main_gear_legs": ("gear leg wheel tracks", 0.35, 4),
    "nose_gear": ("nose gear track", 0.45, 4),
    "main_gear_centre": ("main gear centre track", 0.45, 4),
    "wingtip_clearance": ("wingtip clearance offset", 0.5, 5),
    "wingtip": ("wingtip tracks", 0.6, 5),
    "gear_margin": ("gear edge margin offset", 0.6, 6),
    "main_gear_outer": ("outer main wheel tracks", 0.9, 6),
    "steering": ("steering limit exceeded", 2.4, 8),
    "violations": ("violation stretch", 2.4, 8),
    "corner_arcs": ("corner arc analysed", 0.9, 6),
    "heights": ("leader to a height label (in the drawing)", 0.4, 4),
    "leaders": ("leader to a label (in the drawing)", 0.35, 3.5),
}
#: The preview's line style of each template linetype (any other is continuous).
LINETYPES = {"DASHED": "dashed", "CENTER": "center"}
DASHES = {"-": "-", "dashed": (0, (5.0, 2.5)), "center": (0, (9.0, 2.5, 2.0, 2.5))}


def scale_length(width: float) -> float:
    """A round length (1, 2 or 5 times a power of ten) of about a fifth of ``width``."""
    target = width / 5.0
    power = 10.0 ** math.floor(math.log10(target))
    return max(m for m in (1.0, 2.0, 5.0) if m * power <= target) * power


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

    def __init__(self, result: Result | FleetResult, page_size: tuple[float, float]) -> None:
        import matplotlib.pyplot as plt

        self.result = result
        self.runs = each_run(result)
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
        self.movement_art = []      # every movement's collections: hidden on inset pages
        self.inset_art = []         # the inset page's own movements
        self.cluster_art = []       # the overview's cluster labels
        self.clustered = []         # (cluster number, indices into numbers)

    # -- drawing ---------------------------------------------------------------------
    def xy(self, pts: np.ndarray | Sequence[Sequence[float]]) -> np.ndarray:
        return self.drawing.to_drawing(np.asarray(pts, float).reshape(-1, 2))

    def draw(self, every: Sequence[Place]) -> None:
        """Add every artist: the input underneath, dxfturn's features, the places."""
        self._input()
        self._features()
        self._places(every)
        self._legend()

    def _lines(self, lines: Sequence[np.ndarray], colour: ColorType, width: float, style: str = "-", z: float = 1,
               label: str | None = None, alpha: float = 1.0) -> LineCollection | None:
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

    def _areas(self, polygons: Iterable[shapely.Geometry], face: ColorType, edge: ColorType, width: float,
               z: float, label: str | None = None) -> PathCollection | None:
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

    def _input(self) -> None:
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

    def _features(self) -> None:
        tmpl = self.first.template
        lines, areas = {}, {}
        for f in (f for run in self.runs for f in run.features):
            group = (f.key, f.severity)
            if f.kind == "polyline" and f.points is not None:
                pts = np.vstack([f.points, f.points[:1]]) if f.closed else f.points
                lines.setdefault(group, []).append(self.xy(pts))
            elif f.kind == "edge":
                lines.setdefault(group, []).extend(self.xy(_flatten(sg)) for sg in f.geometry)
            elif f.kind == "polygon" and not f.hatch:
                # an outline (the area a tug sweeps): its rings, not a fill
                lines.setdefault(group, []).extend(self.xy(np.asarray(r.coords)) for r in _rings(f.geometry))
            elif f.kind == "polygon":
                areas.setdefault(f.key, []).append(f.geometry)
            elif f.kind == "insert":
                lines.setdefault(group, []).extend(self._symbol(f))
        fillet_styles = {fillet_key(m): (FILLET_NAMES.get(m, m), 1.0, 7) for m in (*METHODS, "outer")}
        # the corrected sets of the handbook methods: what to pave for each
        fillet_styles.update({correction_key(m): (f"{FILLET_NAMES.get(m, m)}, corrected", 1.0, 7)
                              for m in METHODS if m != "exact"})
        styles = {**STYLES, **fillet_styles}
        self.styles = styles = {**STYLES, **fillet_styles}
        for key, polys in areas.items():
            base = rgb(tmpl.layers[key].color) if key in tmpl.layers else (0.5, 0.5, 0.5)
            label, width, z = styles.get(key, (key, 0.5, 2))
            fill = (*base, 0.10) if key == "envelope" else (*base, 0.35)
            art = self._areas(polys, fill, (*base, 0.6 if key == "envelope" else 1.0), width, z, label)
            if key in MOVEMENT_KEYS and art is not None:
                self.movement_art.append(art)
        for (key, severity), segs in sorted(lines.items(), key=lambda kv: styles.get(kv[0][0], ("", 0, 4))[2]):
            label, width, z, style, colour = self._line_style(key, severity)
            if key in fillet_styles and key in areas:
                label = None        # the hatched area stands for the method in the legend
            art = self._lines(segs, colour, width, style, z, label)
            if key in MOVEMENT_KEYS and art is not None:
                self.movement_art.append(art)
        self._roles()

    def _line_style(self, key: str, severity: str | None) -> tuple:
        """(legend label, width, z, line style, colour) of lines of layer ``key`` at
        ``severity``: the template's colour and linetype, the preview's width."""
        tmpl = self.first.template
        label, width, z = self.styles.get(key, (key, 0.5, 4))
        style = LINETYPES.get(tmpl.layers[key].linetype.upper(), "-") if key in tmpl.layers else "-"
        colour = rgb(tmpl.layers[key].color_for(severity)) if key in tmpl.layers else (0.3, 0.3, 0.3)
        if key == "violations" and severity == "warning":
            # a design warning and a violation each have their legend entry
            label = "warning stretch"
        elif key == "violations" and severity == "pass":
            # the leader of a passing route's verdict line, in the pass colour: not a violation
            label = "leader to a route's verdict (passes)"
        if key == "snapshots":
            colour = (0.35, 0.35, 0.35)
        return label, width, z, style, colour

    def _roles(self) -> None:
        """Legend lines naming the movement roles other than taxi that were drawn, with
        how many movements each (each role's tracks are on layers of its own)."""
        count: dict[str, int] = {}
        for run in self.runs:
            for rr in run.routes:
                if rr.directions:
                    count[rr.route.role] = count.get(rr.route.role, 0) + 1
        if set(count) <= {"taxi"}:
            return
        self.legend_entries.append(("movements by role:", None))
        for role, n in count.items():
            self.legend_entries.append((f"   {role}: {counted(n, 'movement')}", None))

    def _symbol(self, f: Feature) -> list[np.ndarray]:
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

    def _places(self, every: Sequence[Place]) -> None:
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
            self.numbers.append((p, self._label(str(p.number), (x, y), colour)))

    def _label(self, text: str, xy: tuple[float, float], colour: ColorType):
        """A number beside a marker: bold text in the place's colour in a white box, its
        leader and box edge thin, dashed and grey (:data:`LEADER`), unlike a violation
        stretch."""
        return self.ax.annotate(text, xy, xytext=(9 * self.k, 9 * self.k), textcoords="offset points",
                                fontsize=8 * self.k, weight="bold", color=colour, zorder=21,
                                bbox=dict(boxstyle="round,pad=0.2", fc="white", ec=LEADER, lw=0.5 * self.k),
                                arrowprops=dict(arrowstyle="-", color=LEADER, lw=0.5 * self.k, ls=(0, (3, 2)),
                                                shrinkA=0, shrinkB=4 * self.k),
                                annotation_clip=True)

    def _legend(self) -> None:
        from matplotlib.lines import Line2D
        from matplotlib.patches import Patch
        from matplotlib.collections import PathCollection

        handles, labels = [], []
        seen = set()
        for label, art in self.legend_entries:
            if label in seen:
                continue
            seen.add(label)
            if art is None:
                # a line of text (the movement roles): no sample
                h = Line2D([], [], ls="", marker="")
            elif label == "obstacle points":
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
        self._fit_legend(handles, [_wrap(label, 40) for label in labels])
        self.side = self.fig.text(0.785, self.ax.get_position().y0, "", fontsize=7 * self.k, va="bottom",
                                  wrap=True)

    def panel(self) -> tuple[float, float, float, float]:
        """The legend's frame: the strip right of the map, as high as the map (figure
        fractions x0, y0, x1, y1)."""
        pos = self.ax.get_position(original=True)      # the map's frame as every page shows it
        return 0.785, pos.y0, 0.985, pos.y1

    def _fit_legend(self, handles: list, labels: list[str]) -> None:
        """The legend framed, in the strip right of the map (:meth:`panel`): its text
        shrunk, then set in two columns, until the legend's box lies inside the strip
        (measured on the drawn figure), so that no text overruns the frame."""
        x0, y0, x1, y1 = self.panel()
        renderer = self.fig.canvas.get_renderer()
        strip = self.fig.transFigure.transform([[x0, y0], [x1, y1]])
        for columns, size in ((1, 7.5), (1, 6.5), (1, 5.5), (2, 5.5), (2, 4.5), (2, 3.5)):
            if getattr(self, "legend", None) is not None:
                self.legend.remove()
            self.legend = self.fig.legend(handles, labels, loc="upper left", bbox_to_anchor=(x0, y1),
                                          fontsize=size * self.k, frameon=True, fancybox=False, edgecolor=LEADER,
                                          framealpha=1.0, handlelength=2.6, borderaxespad=0.0, ncols=columns,
                                          title="legend", title_fontsize=(size + 1.0) * self.k, alignment="left")
            self.legend.get_frame().set_linewidth(0.5 * self.k)
            box = self.legend.get_window_extent(renderer)
            if box.x1 <= strip[1][0] and box.y0 >= strip[0][1]:
                break
        self.legend.set_gid("legend")

    # -- pages --------------------------------------------------------------------------
    def _window(self, frame: tuple[float, float, float, float]) -> None:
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

    def _dodge_numbers(self, labels: Sequence | None = None) -> None:
        """Put each place number (or ``labels``, the cluster labels) beside its marker
        where it covers no earlier one (trying eight directions, then further out), in
        page points."""
        taken = []
        size = 12 * self.k          # a number's box, points
        to_points = 72.0 / self.fig.dpi
        (x0, x1), (y0, y1) = self.ax.get_xlim(), self.ax.get_ylim()
        for t in (labels if labels is not None else [t for _, t in self.numbers if t.get_visible()]):
            x, y = t.xy
            if not (x0 <= x <= x1 and y0 <= y <= y1):
                continue
            px, py = self.ax.transData.transform((x, y)) * to_points
            # a long label (a cluster's) must stay inside the map, clear of the legend's frame
            width = 0.62 * 8 * self.k * len(t.get_text()) + 4 * self.k
            left, right = self.ax.bbox.x0 * to_points, self.ax.bbox.x1 * to_points
            best = None
            for reach in (1.0, 1.8, 2.6):
                for dx, dy in ((1, 1), (1, -1), (-1, 1), (-1, -1), (1, 0), (-1, 0), (0, 1), (0, -1)):
                    off = np.array([dx, dy]) * 9 * self.k * reach
                    centre = np.array([px, py]) + off + np.array([size / 2 * (dx >= 0) - size / 2 * (dx < 0), 0])
                    inside = left <= px + off[0] - width * (dx < 0) and px + off[0] + width * (dx >= 0) <= right
                    if inside and all(np.abs(centre - q).max() > size for q in taken):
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

    def _scalebar(self) -> None:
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

    def _title(self, text: str) -> None:
        aircraft = ", ".join(f"{run.settings.aircraft.code} {run.settings.aircraft.name}" for run in self.runs)
        verdict = violations_text(self.result.failed)
        viol = sum(1 for p, _ in self.numbers if p.kind == "violation")
        if viol:
            verdict += f" at {counted(viol, 'place')}"
        self.title.set_text(f"{Path(self.drawing.path).name}  |  {aircraft}  |  {verdict}  |  "
                            f"{datetime.date.today().isoformat()}{text}")

    def _focus_on(self, place: Place | None) -> None:
        """Ring the place an inset page is about (nothing on the overview)."""
        if self.focus is not None:
            self.focus.remove()
            self.focus = None
        if place is not None:
            x, y = self.xy(place.xy)[0]
            colour = VIOLATION if place.kind == "violation" else (0.2, 0.2, 0.2)
            self.focus = self.ax.scatter([x], [y], s=(34 * self.k) ** 2, facecolors="none", edgecolors=[colour],
                                         linewidths=1.2 * self.k, linestyles="dashed", zorder=19)

    def _show_movements(self, place: Place | None) -> None:
        """Every movement's collections (overview), or only the movements causing
        ``place`` (an inset page: :func:`dxfturn.io.preview.focus.causing_directions`),
        drawn from their sweeps in their layers' styles."""
        for art in self.inset_art:
            art.remove()
        self.inset_art = []
        for art in self.movement_art:
            art.set_visible(place is None)
        if place is None:
            return
        lines: dict[tuple, list] = {}
        for _run, rr, dr in causing_directions(place, self.runs):
            for key, severity, pts in movement_lines(_run, rr, dr):
                lines.setdefault((key, severity), []).append(self.xy(pts))
        for (key, severity), segs in lines.items():
            _, width, z, style, colour = self._line_style(key, severity)
            art = self._lines(segs, colour, width, style, z)
            if art is not None:
                self.inset_art.append(art)

    def _cluster(self) -> None:
        """On the overview, beyond :data:`CLUSTER_ABOVE` places: number the clusters of
        places (:func:`dxfturn.io.preview.focus.clusters`, within :data:`CLUSTER_MM` on
        the page) instead of the places, each label giving its count of places."""
        for art in self.cluster_art:
            art.remove()
        self.cluster_art, self.clustered = [], []
        for p, t in self.numbers:
            t.set_visible(True)
        if len(self.numbers) <= CLUSTER_ABOVE:
            return
        xy = np.array([t.xy for _, t in self.numbers])
        page = self.ax.transData.transform(xy) * 72.0 / self.fig.dpi          # points
        radius = CLUSTER_MM / 25.4 * 72.0 * self.k
        for n, members in enumerate(clusters(page, radius), 1):
            seed = self.numbers[members[0]]
            places = [self.numbers[i][0] for i in members]
            colour = VIOLATION if any(p.kind == "violation" for p in places) else (0.25, 0.25, 0.25)
            label = self._label(f"C{n}: {len(places)} place{'s' * (len(places) != 1)}", seed[1].xy, colour)
            self.cluster_art.append(label)
            self.clustered.append((n, places))
            for p in places:
                p.cluster = n
        for _, t in self.numbers:
            t.set_visible(False)
        self._dodge_numbers(self.cluster_art)

    def overview(self, _place: Place | None = None) -> None:
        self._focus_on(None)
        self._show_movements(None)
        self._window(overview_frame(self.result))
        self._cluster()
        self._title("")
        fillets = sum(1 for p, _ in self.numbers if p.kind == "fillet")
        order = "violations most severe first" + (", then curves with fillet proposals by added area" if fillets else "")
        if self.clustered:
            # the title's place count (violations) and the curves with proposals, apart
            viol = len(self.numbers) - fillets
            what = counted(viol, "violation place") + (f" and {counted(fillets, 'curve')} with fillet proposals"
                                                       if fillets else "")
            self.caption.set_text(_wrap(f"Overview. {what} in {len(self.clustered)} clusters "
                                        f"(C1, C2, ...: places within {CLUSTER_MM:g} mm of a cluster's first place, "
                                        f"numbered by it; {order}); the report's preview.places name each "
                                        "place's cluster; inset pages follow.", 160))
        else:
            self.caption.set_text(f"Overview. Numbers mark the places ({order}); inset pages follow.")
        self.side.set_text("")
        self.page = "overview"

    def inset(self, place: Place) -> None:
        for art in self.cluster_art:
            art.remove()
        self.cluster_art = []
        for _, t in self.numbers:
            t.set_visible(True)
        self._focus_on(place)
        self._show_movements(place)
        self._window(place.frame)
        self._title(f"  |  place {place.number}")
        side = f"; side profile on {Path(place.profile).name}" if place.profile else ""
        shown = len({(id(rr), dr.direction) for _, rr, dr in causing_directions(place, self.runs)})
        only = (f" Tracks drawn: only the {'movement' if shown == 1 else counted(shown, 'movement')} "
                f"causing it." if shown else "")
        self.caption.set_text(f"{place.number}: {_wrap(place.caption + side + only, 160)}")
        self.page = f"place {place.number}"


def _wrap(text: str, width: int) -> str:
    return "\n   ".join(textwrap.wrap(text, width))


def _rings(geometry: shapely.Geometry) -> list:
    """Every ring (exterior and holes) of the polygons of ``geometry``."""
    return [r for p in shapely.get_parts(geometry) if isinstance(p, shapely.Polygon) and not p.is_empty
            for r in (p.exterior, *p.interiors)]


def _flatten(segment: Segment | np.ndarray) -> np.ndarray:
    """A Line/Arc edge segment, or an (n, 2) polyline, as points every metre or so."""
    if isinstance(segment, np.ndarray):
        return segment
    return segment.point(even_stations(0.0, segment.length, 1.0))


def _path(xy: Callable[[np.ndarray], np.ndarray], polygon: shapely.Polygon) -> MplPath:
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
