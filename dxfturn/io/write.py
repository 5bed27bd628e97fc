"""The writing adapter: result layers into a copy of the designer's drawing.

Rules it keeps (the designer's work is never lost):

- every original entity stays untouched. Every layer and entity dxfturn writes carries
  XDATA of the application ``DXFTURN`` (:mod:`dxfturn.io.marks`); a re-run for the same aircraft removes only
  entities that carry it, and a layer only once nothing else is left on it, so what
  a designer draws on a layer named like an output layer is kept. Layers made by
  versions before the marker (description ``dxfturn:``, no XDATA) are emptied as
  those versions announced, with a warning;
- the output is written to a temporary file beside the target and moved into place
  atomically, so a crash never leaves half a drawing;
- ``$EXTMIN``/``$EXTMAX`` are the input's extents grown by what dxfturn drew (known
  here, so no pass over the designer's entities), so other viewers zoom correctly;
  the paper limits ``$PLIMMIN``/``$PLIMMAX`` a sheet holding them at the plot scale
  (:func:`set_paper`), which LibreCAD prints on.

How it reads in CAD (sizes from :class:`dxfturn.present.annotation.PlotScale`):

- tracks and swept areas are polylines (and hatch boundaries) of lines and arcs, their
  bulges fitted within the chord tolerance (:mod:`dxfturn.geom.arcfit`);
- the envelope is one HATCH (its boundary is the hatch's; a fillet's added pavement
  also gets its closed outline, to pave from), areas written before every line
  and listed first in the sort-entities table, so tracks are drawn over them; the
  envelope is a transparent light grey;
- dashed layers get a per-entity linetype scale such that their pattern repeats every
  6 mm on paper at the plot scale: ``ltscale = dash_period / (pattern length x
  $LTSCALE)``, the designer's ``$LTSCALE`` left as it is;
- a legend block (a sample and the name of each layer written) is inserted to the
  right of what was drawn.
"""
from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import shapely
from ezdxf.enums import TextEntityAlignment
from ezdxf.lldxf.const import DXF12, DXFValueError

from dxfturn.present.annotation import LINE_SPACING, PlotScale, text_box
from dxfturn.io.files import replace_atomically
from dxfturn.present.features import BlockDef, Feature, disjoint_pieces
from dxfturn.geom.segments import Arc, Line
from dxfturn.io.marks import APP, MARK, is_legacy, is_ours, mark
from dxfturn.io.templates import BUILTIN, LayerTemplate, load_template, symbol_block_name

if TYPE_CHECKING:
    from collections.abc import Iterable, Sequence
    from ezdxf.document import Drawing as Document
    from ezdxf.entities import LWPolyline, Polyline
    from ezdxf.layouts import BaseLayout
    from dxfturn.geom.arcfit import ArcPath
    from dxfturn.geom.segments import Segment
    from dxfturn.io.read.document import Drawing
    from dxfturn.io.templates import LayerStyle

#: Linetypes the templates use, defined when the drawing lacks them.
LINETYPES = {
    "DASHED": ("Dashed __ __ __", [0.75, 0.5, -0.25]),
    "CENTER": ("Center ____ _ ____", [2.0, 1.25, -0.25, 0.25, -0.25]),
}

def output_layer_names(aircraft: str, templates: Iterable[LayerTemplate] = ()) -> set[str]:
    """Every layer name dxfturn writes for one aircraft, in the built-in templates and
    any others given, for both directions and every movement role (upper case)."""
    names = set()
    for t in [load_template(k) for k in BUILTIN] + list(templates):
        for key in t.layers:
            for direction in ("FWD", "REV"):
                for role in t.role_names():
                    names.add(t.layer(key, aircraft, direction, role)[0].upper())
    return names


def legend_block_name(aircraft: str) -> str:
    """Name of the legend block of one aircraft."""
    return symbol_block_name(aircraft) + "_LEGEND"


def remove_previous_output(doc: Document, aircraft: str, templates: Iterable[LayerTemplate] = (),
                           warnings: list | None = None) -> int:
    """Delete what an earlier dxfturn run added for this aircraft.

    Layers of other aircraft stay, so that several aircraft can be compared in one
    drawing; a re-run for the same aircraft replaces its output instead of adding a
    second set. On this aircraft's output layers only entities carrying dxfturn's
    XDATA are deleted (all of a layer made before the marker existed, which
    ``warnings`` then reports); a layer is removed once nothing is left on it.
    Returns the number of entities removed.
    """
    mine = output_layer_names(aircraft, templates)
    layers = {ly.dxf.name.upper(): ly for ly in doc.layers if ly.dxf.name.upper() in mine}
    ours = {name for name, ly in layers.items() if is_ours(ly)}
    legacy = {name for name in ours if is_legacy(layers[name])}
    removed, from_legacy, kept = 0, 0, set()
    for layout in doc.layouts:
        for e in list(layout):
            name = e.dxf.layer.upper()
            if name not in layers:
                continue
            if is_ours(e) or name in legacy:
                layout.delete_entity(e)
                removed += 1
                from_legacy += name in legacy and not is_ours(e)
            else:
                kept.add(name)
    if from_legacy and warnings is not None:
        warnings.append(f"{from_legacy} entities removed from layers an earlier dxfturn version wrote "
                        f"({', '.join(sorted(legacy))}); from now on dxfturn marks what it writes and "
                        "keeps anything else drawn on its layers")
    for block in (legend_block_name(aircraft), symbol_block_name(aircraft)):
        if block in doc.blocks:
            try:
                doc.blocks.delete_block(block, safe=True)
            except DXFValueError:
                pass
    for name in ours - kept:
        try:
            doc.layers.remove(name)
        except DXFValueError:  # the current layer or otherwise protected: leave it empty
            pass
    return removed


def _ensure_linetypes(doc: Document) -> None:
    for name, (desc, pattern) in LINETYPES.items():
        if name not in doc.linetypes:
            doc.linetypes.add(name, pattern=pattern, description=desc)
    if APP not in doc.appids:
        doc.appids.new(APP)


def role_description(style: LayerStyle, role: str) -> str:
    """A layer's description (and legend text): the template's, with the movement role
    when the layer is one role's (its name has ``{role}``), that is not taxi and the
    description does not already say it."""
    if role == "taxi" or "{role}" not in style.name or role in style.description:
        return style.description
    return f"{style.description} ({role})"


#: Draw order of the features: areas first, then aircraft, tracks, markers, text.
def _draw_rank(f: Feature) -> int:
    if f.kind == "polygon":
        return 0 if f.key == "envelope" else 1
    return {"insert": 2, "text": 5}.get(f.kind, 4 if f.key == "violations" else 3)


class Writer:
    """Adds features to one drawing in its own units.

    Parameters
    ----------
    drawing : dxfread.Drawing
    template : LayerTemplate
    paper : PlotScale, optional
        Sizes text, dashes and the legend (default 1:1000).
    """

    def __init__(self, drawing: Drawing, template: LayerTemplate, paper: PlotScale | None = None) -> None:
        self.drawing = drawing
        self.doc = drawing.doc
        self.msp = self.doc.modelspace()
        self.template = template
        self.paper = paper or PlotScale()
        self.r12 = self.doc.dxfversion <= DXF12
        self.scale = 1.0 / drawing.metres_per_unit
        self.warnings: list[str] = []
        self.written: dict[str, tuple] = {}          # layer name -> (style, aircraft), in the order written
        self.areas: list = []                        # hatches, drawn behind everything
        self.low = np.full(2, np.inf)
        self.high = np.full(2, -np.inf)
        self._before = {e.dxf.handle for e in self.msp}
        _ensure_linetypes(self.doc)
        self._ltscales: dict[str, float] = {}
        self.decimals: int | None = None

    # -- coordinates ---------------------------------------------------------------
    def xy(self, pts: np.ndarray | Sequence[Sequence[float]], pad: float = 0.0) -> np.ndarray:
        """Local metres to drawing units (rounded for a thinned feature, see :meth:`add`);
        grows the extents of what was drawn by ``pad`` drawing units around the points."""
        out = self.drawing.to_drawing(np.atleast_2d(np.asarray(pts, dtype=float)))
        if self.decimals is not None:
            out = np.round(out, self.decimals)
        if len(out):
            self.low = np.minimum(self.low, out.min(axis=0) - pad)
            self.high = np.maximum(self.high, out.max(axis=0) + pad)
        return out

    # -- layers and blocks -----------------------------------------------------------
    def layer(self, key: str, aircraft: str, direction: str, role: str = "taxi") -> tuple[str, LayerStyle]:
        """The output layer of ``key`` for an aircraft, direction and movement role, made
        (with the template's style, marked as dxfturn's) when the drawing lacks it."""
        name, style = self.template.layer(key, aircraft, direction, role)
        if name not in self.doc.layers:
            ly = self.doc.layers.add(name, color=style.color)
            if style.linetype in self.doc.linetypes:
                ly.dxf.linetype = style.linetype
            if not self.r12:
                if style.lineweight >= 0:
                    ly.dxf.lineweight = style.lineweight
                ly.description = f"{MARK} {role_description(style, role)}"
            mark(ly)
        self.written.setdefault(name, (style, aircraft, role))
        return name, style

    def ltscale(self, layer: str) -> float | None:
        """Per-entity linetype scale that repeats the layer's pattern every
        :attr:`PlotScale.dash_period` on paper (None for continuous lines)."""
        if layer not in self._ltscales:
            scale = None
            ly = self.doc.layers.get(layer)
            name = ly.dxf.linetype if ly is not None else "CONTINUOUS"
            lt = self.doc.linetypes.get(name) if name in self.doc.linetypes else None
            length = sum(abs(x) for x in lt.simplified_line_pattern()) if lt is not None else 0.0
            if length > 0:
                global_scale = float(self.doc.header.get("$LTSCALE", 1.0)) or 1.0
                scale = self.paper.dash_period * self.scale / (length * global_scale)
            self._ltscales[layer] = scale
        return self._ltscales[layer]

    def define_block(self, block: BlockDef) -> None:
        if block.name in self.doc.blocks:
            self.doc.blocks.delete_block(block.name, safe=False)
        blk = self.doc.blocks.new(block.name)
        for pts, closed, color in block.polylines:
            self._polyline(blk, np.asarray(pts) * self.scale, closed, {"layer": "0", "color": color})
        for centre, radius, color in block.circles:
            blk.add_circle(tuple(np.asarray(centre) * self.scale), radius * self.scale,
                           dxfattribs={"layer": "0", "color": color})

    # -- entities ----------------------------------------------------------------------
    def _polyline(self, layout: BaseLayout, pts: Iterable[Sequence[float]], closed: bool,
                  attribs: dict, bulges: Sequence[float] | None = None) -> LWPolyline | Polyline:
        """A polyline in drawing units; with ``bulges`` (one per piece) its arcs."""
        if bulges is None:
            pts = [tuple(p) for p in pts]
            fmt = "xy"
        else:
            # the last vertex's bulge would be a closing piece's: none
            pts = [(p[0], p[1], b) for p, b in zip(pts, [*bulges, 0.0])]
            fmt = "xyb"
        if self.r12:
            return layout.add_polyline2d(pts, format=fmt, close=closed, dxfattribs=attribs)
        return layout.add_lwpolyline(pts, format=fmt, close=closed, dxfattribs=attribs)

    def _arcs(self, path: ArcPath, attribs: dict) -> None:
        """A track as a polyline of lines and arcs (:class:`~dxfturn.geom.arcfit.ArcPath`)."""
        pts, bulges = self._arc_vertices(path)
        self._polyline(self.msp, pts, False, attribs, bulges)

    def _arc_vertices(self, path: ArcPath) -> tuple[np.ndarray, list[float]]:
        """An arc path's vertices and bulges as written.

        The vertices are rounded like a thinned feature's (:meth:`xy`), each bulge to
        the decimals that move its arc's sagitta (chord / 2 x bulge) by at most a
        twentieth of the chord tolerance; the extents grow by each arc's sagitta.
        """
        pts = self.xy(path.vertices)
        chords = np.hypot(*np.diff(pts, axis=0).T)
        tol = self.paper.chord_tolerance * self.scale
        sag = chords / 2.0 * np.abs(path.bulges)
        self.low = np.minimum(self.low, pts.min(axis=0) - sag.max(initial=0.0))
        self.high = np.maximum(self.high, pts.max(axis=0) + sag.max(initial=0.0))
        digits = np.ceil(-np.log10(np.maximum(0.2 * tol / np.maximum(chords, 1e-12), 1e-15))).astype(int)
        return pts, [round(float(b), max(int(d), 0)) if b else 0.0 for b, d in zip(path.bulges, digits)]

    def add(self, f: Feature) -> None:
        layer, style = self.layer(f.key, f.aircraft, f.direction, f.role)
        attribs = {"layer": layer}
        if f.severity is not None:
            # on the entity: one layer shows violations and warnings, each in its colour
            attribs["color"] = style.color_for(f.severity)
        lts = self.ltscale(layer)
        if lts is not None and f.kind in ("polyline", "edge", "circle"):
            attribs["ltscale"] = lts
        # what was thinned or fitted to the chord tolerance (tracks, swept areas) is written
        # to a tenth of it (short numbers); a fillet's edge and pavement exactly, as proved
        thinned = f.kind in ("polyline", "insert") or (f.kind == "polygon" and (not f.outline or f.arcs is not None))
        self.decimals = self.paper.decimals(self.scale) if thinned else None
        if f.kind == "polyline" and f.arcs is not None and len(f.arcs.vertices) >= 2:
            self._arcs(f.arcs, attribs)
        elif f.kind == "polyline":
            if f.points is not None and len(f.points) >= 2:
                self._polyline(self.msp, self.xy(f.points), f.closed, attribs)
        elif f.kind == "polygon":
            self._polygon(f, attribs, style)
        elif f.kind == "edge":
            self._edge(f.geometry, attribs)
        elif f.kind == "text":
            self._text(f, attribs)
        elif f.kind == "insert":
            p = self.xy(f.points[:1])[0]
            # a snapshot's heading to 0.001 degrees: its wingtip 40 m out moves 0.7 mm
            self.msp.add_blockref(f.block, tuple(p), dxfattribs={**attribs, "rotation": round(math.degrees(f.rotation), 3)})
        elif f.kind == "circle":
            p = self.xy(f.points[:1], pad=f.radius * self.scale)[0]
            self.msp.add_circle(tuple(p), f.radius * self.scale, dxfattribs=attribs)
        elif f.kind == "point":
            p = self.xy(f.points[:1])[0]
            self.msp.add_point(tuple(p), dxfattribs=attribs)
        else:  # pragma: no cover - programming error
            raise ValueError(f"unknown feature kind {f.kind}")

    def _edge(self, segments: Iterable[Segment | np.ndarray], attribs: dict) -> None:
        """An edge as real LINE and ARC entities (polylines for (n, 2) arrays)."""
        for sg in segments:
            if isinstance(sg, Line):
                a, b = self.xy([sg.p0, sg.p1])
                self.msp.add_line(tuple(a), tuple(b), dxfattribs=attribs)
            elif isinstance(sg, Arc):
                c = self.xy([sg.center], pad=sg.radius * self.scale)[0]
                # DXF arcs run counter-clockwise from start to end
                a0, a1 = sorted((sg.start_angle, sg.start_angle + sg.sweep))
                self.msp.add_arc(tuple(c), sg.radius * self.scale, math.degrees(a0) % 360.0,
                                 math.degrees(a1) % 360.0, dxfattribs=attribs)
            else:
                self._polyline(self.msp, self.xy(sg), False, attribs)

    def _rings(self, f: Feature) -> list[list[tuple[np.ndarray, list | None]]]:
        """Per polygon of a ``polygon`` feature its rings (exterior first) in drawing
        units, each as its vertices (not repeating the first) and their bulges (the last
        the closing piece's; None: straight), from the feature's arcs where it has them."""
        if isinstance(f.arcs, tuple):
            out = []
            for rings in f.arcs:
                drawn = [(pts[:-1], bulges) for pts, bulges in map(self._arc_vertices, rings) if len(pts) >= 4]
                if drawn:
                    out.append(drawn)
            return out
        polys = [g for g in getattr(f.geometry, "geoms", [f.geometry]) if isinstance(g, shapely.Polygon) and not g.is_empty]
        out = []
        for poly in polys:
            rings = [np.asarray(poly.exterior.coords)[:-1]] + [np.asarray(r.coords)[:-1] for r in poly.interiors]
            out.append([(self.xy(r), None) for r in rings if len(r) >= 3])
        return out

    def _polygon(self, f: Feature, attribs: dict, style: LayerStyle) -> None:
        hatched = f.hatch and not self.r12
        polys = self._rings(f)
        for rings in polys:
            if f.outline or not hatched:
                # an outline to pave from (fillets); the envelope's hatch is its own boundary
                for ring, bulges in rings:
                    self._polyline(self.msp, ring, True, attribs, bulges)
            if not hatched:
                continue
            color = style.hatch_color if style.hatch_color is not None else style.color
            # add_hatch's own colour argument would override the attribs' colour
            hatch = self.msp.add_hatch(color=color, dxfattribs={**attribs, "color": color})
            if style.hatch_pattern:
                # ANSI31 lines are 3.175 units apart at scale 1: about 1 m here
                hatch.set_pattern_fill(style.hatch_pattern, color=color,
                                       angle=style.hatch_angle, scale=0.3 * self.scale)
            for i, (ring, bulges) in enumerate(rings):
                path = [tuple(p) for p in ring] if bulges is None else \
                    [(p[0], p[1], b) for p, b in zip(ring, bulges)]
                hatch.paths.add_polyline_path(path, is_closed=True, flags=1 if i == 0 else 16)
            if style.transparency is not None:
                hatch.transparency = style.transparency
            self.areas.append(hatch)
        if f.hatch and self.r12 and polys:
            self.warnings.append("R12 drawings cannot hold hatches: areas are drawn as outlines only")

    def _text(self, f: Feature, attribs: dict, layout: BaseLayout | None = None,
              at: Sequence[float] | None = None) -> None:
        """A text block with its top-left corner at the feature's point."""
        layout = layout if layout is not None else self.msp
        height = f.height * self.scale
        if at is None:
            w, hb = text_box(f.text, height)
            p = self.xy(f.points[:1])[0]
            self.low = np.minimum(self.low, p - [0.0, hb])
            self.high = np.maximum(self.high, p + [w, 0.0])
        else:
            p = np.asarray(at, dtype=float)
        lines = f.text.splitlines() or [""]
        if self.r12 or len(lines) == 1:
            down = np.array([math.sin(f.rotation), -math.cos(f.rotation)])
            for i, line in enumerate(lines):
                t = layout.add_text(line, height=height,
                                    dxfattribs={**attribs, "rotation": math.degrees(f.rotation)})
                t.set_placement(tuple(p + down * LINE_SPACING * height * i), align=TextEntityAlignment.TOP_LEFT)
        else:
            # a column as wide as the estimated box (which is generous): no viewer wraps it
            layout.add_mtext(f.text, dxfattribs={**attribs, "char_height": height, "width": text_box(f.text, height)[0],
                                                 "insert": tuple(p), "rotation": math.degrees(f.rotation),
                                                 "attachment_point": 1})

    # -- finishing ----------------------------------------------------------------------
    def legend(self, aircraft: str) -> None:
        """A legend block beside what was drawn: per layer written for ``aircraft``, a
        sample in the layer's own colour and linetype and its name; inserted on the
        aircraft's legend layer (a fleet's legends side by side)."""
        if not self.written or not np.all(np.isfinite(self.low)):
            return
        key = "legend" if "legend" in self.template.layers else "label"
        layer, _ = self.layer(key, aircraft, "FWD")
        h = self.paper.text_height * self.scale
        rows = [(name, style, role) for name, (style, code, role) in self.written.items()
                if name != layer and code == aircraft]
        if legend_block_name(aircraft) in self.doc.blocks:
            self.doc.blocks.delete_block(legend_block_name(aircraft), safe=False)
        blk = self.doc.blocks.new(legend_block_name(aircraft))
        title = Feature(key, "text", aircraft, text=f"dxfturn layers for {aircraft}", height=1.4 * h / self.scale)
        self._text(title, {"layer": "0"}, blk, at=(0.0, 0.0))
        width = text_box(title.text, 1.4 * h)[0]
        for i, (name, style, role) in enumerate(rows):
            y = -(i + 1.5) * 2.0 * h
            sample = {"layer": name}
            if style.hatch_color is not None and not self.r12:
                hatch = blk.add_hatch(color=style.hatch_color, dxfattribs={**sample, "color": style.hatch_color})
                hatch.paths.add_polyline_path([(0, y - 0.5 * h), (8 * h, y - 0.5 * h), (8 * h, y + 0.5 * h),
                                               (0, y + 0.5 * h)], is_closed=True)
                if style.transparency is not None:
                    hatch.transparency = style.transparency
            lts = self.ltscale(name)
            self._polyline(blk, [(0.0, y), (8 * h, y)], False, {**sample, **({"ltscale": lts} if lts else {})})
            text = f"{name}: {role_description(style, role)}"
            self._text(Feature(key, "text", aircraft, text=text, height=h / self.scale),
                       {"layer": "0"}, blk, at=(10 * h, y + 0.5 * h))
            width = max(width, 10 * h + text_box(text, h)[0])
        depth = (len(rows) + 2) * 2.0 * h
        at = np.array([self.high[0] + 10 * h, self.high[1]])
        self.msp.add_blockref(blk.name, tuple(at), dxfattribs={"layer": layer})
        self.low = np.minimum(self.low, at - [0.0, depth])
        self.high = np.maximum(self.high, at + [width, 0.0])

    def finish(self) -> None:
        """Mark every entity written, draw the areas behind the rest, set the extents."""
        for e in self.msp:
            if e.dxf.handle not in self._before:
                mark(e)
        if self.areas and not self.r12:
            order = dict(self.msp.get_redraw_order())
            # sort handles below every entity handle: the areas go behind everything
            order.update({h.dxf.handle: f"{n + 1:X}" for n, h in enumerate(self.areas)})
            self.msp.set_redraw_order(order)
        set_extents(self.doc, self.low, self.high)
        set_paper(self.doc, self.paper, self.scale)


def _header_extents(doc: Document) -> tuple[np.ndarray, np.ndarray] | None:
    """The drawing's own $EXTMIN/$EXTMAX when they hold real values, else None."""
    try:
        lo = np.asarray(doc.header.get("$EXTMIN", (1e20, 1e20, 1e20)), dtype=float)[:2]
        hi = np.asarray(doc.header.get("$EXTMAX", (-1e20, -1e20, -1e20)), dtype=float)[:2]
    except (TypeError, ValueError):
        return None
    if np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(lo <= hi) and np.all(np.abs(lo) < 1e19):
        return lo, hi
    return None


def set_extents(doc: Document, low: np.ndarray, high: np.ndarray) -> None:
    """Set $EXTMIN/$EXTMAX (and the initial view) to the drawing's own extents grown
    by the box ``low``-``high`` that dxfturn drew (drawing units)."""
    own = _header_extents(doc)
    if own is not None:
        low, high = np.minimum(low, own[0]), np.maximum(high, own[1])
    if not (np.all(np.isfinite(low)) and np.all(np.isfinite(high))):
        return
    doc.header["$EXTMIN"] = (float(low[0]), float(low[1]), 0.0)
    doc.header["$EXTMAX"] = (float(high[0]), float(high[1]), 0.0)
    msp = doc.modelspace()
    # ezdxf copies the modelspace layout's extents into the header when saving
    if msp.dxf.is_supported("extmin"):
        msp.dxf.extmin = doc.header["$EXTMIN"]
        msp.dxf.extmax = doc.header["$EXTMAX"]
    size = high - low
    try:
        doc.set_modelspace_vport(height=max(size[1], size[0] / 1.6) * 1.05, center=tuple((low + high) / 2))
    except Exception:  # noqa: BLE001 - a view is a nicety; a missing VPORT table must not stop the save
        pass


#: Margin (metres on paper) around the drawing on the sheet of :func:`set_paper`.
PAPER_MARGIN = 10.0e-3


def set_paper(doc: Document, paper: PlotScale, units_per_metre: float) -> None:
    """Set the paper limits ``$PLIMMIN``/``$PLIMMAX`` to a sheet that holds the drawing's
    extents at the plot scale, with :data:`PAPER_MARGIN` around them.

    The sheet is in drawing units, whole millimetres on paper: LibreCAD takes its page
    size from these limits, converted from the drawing's units to millimetres, so a
    metre drawing left at their default (420 x 297) printed as a 420 m page. With them,
    ``librecad dxf2pdf -c -s 1/N`` prints the drawing at 1:N on one page of this size
    (docs/guide.md). Nothing else reads them but CAD's paper-space LIMITS.
    """
    own = _header_extents(doc)
    if own is None:
        return
    low, high = own
    sheet = np.ceil(((high - low) / units_per_metre / paper.denominator + 2.0 * PAPER_MARGIN) * 1000.0)
    top = tuple(float(v) for v in sheet / 1000.0 * units_per_metre)
    doc.header["$PLIMMIN"] = (0.0, 0.0)
    doc.header["$PLIMMAX"] = top
    # ezdxf copies the active paper layout's limits into the header when saving
    layout = doc.active_layout()
    if layout.dxf.is_supported("limmax"):
        layout.dxf.limmin = (0.0, 0.0)
        layout.dxf.limmax = top


def with_correction_layers(template: LayerTemplate, keys: Iterable[str] = (),
                           warnings: list | None = None) -> LayerTemplate:
    """``template`` with a style for every fillet correction layer it lacks, and for
    the heights layer (``heights``, the label layer's style) when it has none.

    A template written before the correction layers existed has no
    ``fillet_METHOD_correction`` key: the correction is then drawn on a layer of its
    own all the same, named and styled like the method's layer with ``-CORRECTION``
    appended (never on the method's layer, where its pieces would nest with the
    fillets' and become holes). ``warnings`` says so for the ``keys`` drawn.
    """
    layers = dict(template.layers)
    for key, style in template.layers.items():
        own = key + "_correction"
        if key.startswith("fillet_") and not key.endswith("_correction") and own not in layers:
            layers[own] = replace(style, key=own, name=style.name + "-CORRECTION",
                                  description=f"corrected set of the {style.description}")
            if warnings is not None and own in keys:
                warnings.append(f"layer template {template.name!r} has no [layers.{own}]: the corrections "
                                f"are drawn on the layer {style.name}-CORRECTION, styled like [layers.{key}]")
    if "heights" not in layers and "label" in layers:
        # a template from before heights were drawn: its label layer's style, a layer of their own
        style = layers["label"]
        layers["heights"] = replace(style, key="heights", name=style.name + "-HEIGHTS",
                                    description="heights used: objects within reach, over- and under-flights")
        if warnings is not None and "heights" in keys:
            warnings.append(f"layer template {template.name!r} has no [layers.heights]: the heights are drawn "
                            f"on the layer {style.name}-HEIGHTS, styled like [layers.label]")
    return replace(template, layers=layers) if len(layers) > len(template.layers) else template


def save_atomic(doc: Document, path: Path) -> None:
    """Write ``doc`` to ``path`` safely (:func:`dxfturn.io.files.replace_atomically`)."""
    replace_atomically(path, doc.saveas)


def write_output(drawing: Drawing, features: Iterable[Feature], blocks: Iterable[BlockDef],
                 template: LayerTemplate, path: Path, aircraft: str | Sequence[str],
                 paper: PlotScale | None = None) -> list[str]:
    """Replace earlier dxfturn output for ``aircraft`` (a code, or the codes of a fleet),
    add ``features``, save atomically.

    Areas are written first and the labels last (see the module notes on draw order).

    Returns
    -------
    list of str
        Warnings for the designer.
    """
    warnings: list[str] = []
    features = disjoint_pieces(list(features))
    template = with_correction_layers(template, {f.key for f in features}, warnings)
    codes = [aircraft] if isinstance(aircraft, str) else list(aircraft)
    for code in codes:
        remove_previous_output(drawing.doc, code, [template], warnings)
    w = Writer(drawing, template, paper)
    for b in blocks:
        w.define_block(b)
    for f in sorted(features, key=_draw_rank):
        w.add(f)
    for code in codes:
        w.legend(code)
    w.finish()
    save_atomic(drawing.doc, path)
    return sorted(set(w.warnings + warnings))
