"""Writing a compatibility study: the matrix as CSV and JSON, and its map as a PNG.

Contract: the writers present a :class:`dxfturn.present.compat.CompatMatrix` and change
nothing in it. :func:`study_paths` names the three files of a prefix, :func:`check_study`
refuses, before anything is computed, a file there that dxfturn did not make (a CSV
whose header is not the matrix's, a JSON that is not a dxfturn report, a PNG without
the preview's mark, :mod:`dxfturn.io.marks`), and :func:`write_study` writes the three
as one set (:class:`dxfturn.io.files.FileSet`: all or none, each atomically).

The map draws the pavement (grey) and the obstacles as read, every centerline analysed
thin, and each element's centerlines (a stand: its lead-in and a marker at its
position) in the colour of the largest aircraft it takes; the colours run through the
fleet from the smallest to the largest, and red is an element no aircraft passes.
matplotlib is loaded on use, as the preview loads it.
"""
from __future__ import annotations

import csv
import io as textio
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely

from dxfturn import __version__
from dxfturn.errors import DxfturnError
from dxfturn.io.files import FileSet, check_target, replace_atomically, write_report
from dxfturn.io.marks import file_is_ours, file_metadata, report_is_ours
from dxfturn.present.network import violation_place_entry
from dxfturn.present.report import _sha256 as sha256
from dxfturn.present.scale import Scale

if TYPE_CHECKING:
    from dxfturn.present.compat import CompatMatrix, Element, MovementRow, Underlay

#: The CSV's columns, in order (its header row is how a CSV is known as ours).
COLUMNS = ("movement", "name", "role", "aircraft", "verdict", "gear_margin", "gear_margin_required",
           "gear_margin_part", "clearance", "clearance_required", "clearance_part", "steering",
           "steering_deg", "steering_limit_deg", "places", "bounded_by", "elements")
SUFFIXES = (".csv", ".json", ".png")
#: Colours of the map: pavement, obstacles, every centerline analysed, an element no aircraft passes.
PAVEMENT, OBSTACLE, CENTERLINE, NONE = "#c8c8c8", "#6e6e6e", "#9a9a9a", "#e00000"
PAGE_SIZE, DPI = (11.69, 8.27), 200
#: Aircraft the legend names, largest first (a whole library would not fit beside the map).
MOST_LEGEND = 30
#: Elements up to this many are named on the map (more would hide it).
MOST_LABELS = 150
#: Stands up to this many are named on the map (an apron's names would overlap).
MOST_STAND_LABELS = 20


def study_paths(prefix: str | Path) -> dict[str, Path]:
    """The study's files: ``PREFIX.csv``, ``PREFIX.json``, ``PREFIX.png`` (a prefix given
    with one of those suffixes loses it)."""
    prefix = Path(prefix)
    if prefix.suffix.lower() in SUFFIXES:
        prefix = prefix.with_suffix("")
    return {s[1:]: prefix.with_name(prefix.name + s) for s in SUFFIXES}


def csv_is_ours(path: str | Path) -> bool:
    """True for a CSV whose first row is the matrix's header (:data:`COLUMNS`)."""
    try:
        with open(path, encoding="utf-8", newline="") as fh:
            first = next(csv.reader(fh), None)
    except (OSError, UnicodeDecodeError, csv.Error):
        return False
    return first is not None and tuple(first) == COLUMNS


def check_study(paths: dict[str, Path], input: Path) -> None:
    """Refuse the study's files before anything is computed: the input among them, a
    folder that does not exist, a read-only file, or a file there dxfturn did not make."""
    ours = {"csv": csv_is_ours, "json": report_is_ours, "png": file_is_ours}
    for kind, path in paths.items():
        if not path.name or path.resolve() == Path(input).resolve():
            raise DxfturnError(f"{path}: the study would overwrite the input drawing; give another -o PREFIX")
        if not path.parent.is_dir():
            raise DxfturnError(f"cannot write {path}: its folder {path.parent} does not exist or is not a folder")
        check_target(path)
        if os.path.lexists(path) and not ours[kind](path):
            raise DxfturnError(f"{path} exists and was not written by dxfturn compat: give another -o PREFIX, "
                               "or move that file away")


def write_study(matrix: CompatMatrix, paths: dict[str, Path], input: Path) -> dict:
    """Write the CSV, the JSON and the map as one set; returns the JSON written. The
    map's underlay is the matrix's (:attr:`~dxfturn.present.compat.CompatMatrix.underlay`)."""
    data = matrix_json(matrix, input, paths)
    with FileSet():
        replace_atomically(paths["csv"], lambda tmp: Path(tmp).write_text(matrix_csv(matrix), encoding="utf-8"))
        write_report(data, paths["json"])
        draw_map(matrix, paths["png"], input)
    return data


# -- CSV and JSON ------------------------------------------------------------------------------

def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:.3f}"
    return str(value)


def row_values(r: MovementRow) -> list[Any]:
    """A row's values in the order of :data:`COLUMNS`."""
    return [r.movement, r.name, r.role, r.aircraft, r.verdict, r.gear.value, r.gear.required, r.gear.part,
            r.clearance.value, r.clearance.required, r.clearance.part, r.steering, r.steering_deg,
            r.steering_limit_deg, " ".join(str(n) for n in r.places), r.bounded_by or "computed",
            "; ".join(f"{k}:{n}" for k, n in r.elements)]


def matrix_csv(matrix: CompatMatrix) -> str:
    """The rows as CSV text: one per movement and aircraft, the header :data:`COLUMNS`;
    ``bounded_by`` reads ``computed`` for a result that was computed."""
    buf = textio.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(COLUMNS)
    for r in matrix.rows:
        w.writerow([_cell(v) for v in row_values(r)])
    return buf.getvalue()


def _row_json(r: MovementRow) -> dict:
    return {"movement": r.movement, "name": r.name, "role": r.role, "aircraft": r.aircraft, "verdict": r.verdict,
            "gear_margin": {"value": r.gear.value, "required": r.gear.required, "part": r.gear.part},
            "clearance": {"value": r.clearance.value, "required": r.clearance.required, "part": r.clearance.part},
            "steering": {"verdict": r.steering, "max_deg": r.steering_deg, "limit_deg": r.steering_limit_deg},
            "places": list(r.places), "bounded_by": r.bounded_by,
            "elements": [{"kind": k, "name": n} for k, n in r.elements]}


def _element_json(e: Element) -> dict:
    def one(a: Any) -> dict:
        c = a.critical
        return {"aircraft": a.aircraft, "verdict": a.verdict, "movements": list(a.movements),
                "critical": None if c is None else {"movement": c.movement, "name": c.name, "verdict": c.verdict,
                                                    "slack": None if c.slack is None else round(c.slack, 6)},
                "notes": list(a.notes)}
    return {"kind": e.kind, "name": e.name, "label": e.label, "largest": e.largest,
            "aircraft": [one(a) for a in e.aircraft]}


def matrix_json(matrix: CompatMatrix, input: Path, paths: dict[str, Path]) -> dict:
    """The JSON of the study: the fleet (smallest first), the counts of computed and
    bounded results, every row, every element, each aircraft's places, the files."""
    scale = Scale(_underlay_of(matrix).drawing)
    return {
        "dxfturn_version": __version__, "study": "compat", "input": str(input), "input_sha256": sha256(input),
        "units": matrix.units, "verdict": matrix.verdict, "incomplete_reasons": list(matrix.incomplete),
        "results": {"computed": matrix.computed, "bounded": matrix.bounded, "total": len(matrix.rows)},
        "fleet": [{"code": t.code, "name": t.name, "code_letter": t.code_letter, "wingspan_m": t.wingspan,
                   "verdict": t.verdict, "computed": t.computed, "bounded": t.bounded,
                   "from_cache": None if t.cache is None else {"movements": t.cache[1], "reused": t.cache[0]}}
                  for t in matrix.ranked()],
        "movements": [_row_json(r) for r in matrix.rows],
        "elements": [_element_json(e) for e in matrix.elements],
        "places": {code: [violation_place_entry(p, scale) for p in places] for code, places in matrix.places.items()},
        "files": {k: str(p) for k, p in paths.items()},
        "warnings": list(matrix.warnings),
    }


def _underlay_of(matrix: CompatMatrix) -> Underlay:
    if matrix.underlay is None:
        raise DxfturnError("this matrix has no map underlay (it was not made from a run): make it with "
                           "dxfturn.present.compat.compat_matrix or matrix_of to write it")
    return matrix.underlay


# -- the map ---------------------------------------------------------------------------------

def colours(matrix: CompatMatrix) -> dict[str, tuple]:
    """Each aircraft's colour on the map: the fleet from the smallest (blue) to the
    largest (yellow) along matplotlib's viridis."""
    from matplotlib import colormaps

    ranked = matrix.ranked()
    cmap = colormaps["viridis"]
    n = max(len(ranked) - 1, 1)
    return {t.code: tuple(cmap(0.05 + 0.9 * i / n)) for i, t in enumerate(ranked)}


def draw_map(matrix: CompatMatrix, path: Path, input: Path) -> None:
    """The airport map coloured by the largest aircraft each element takes (a PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    fig = plt.figure(figsize=PAGE_SIZE)
    try:
        ax = fig.add_axes([0.015, 0.05, 0.74, 0.88])
        ax.set_aspect("equal", adjustable="box")
        ax.set_xticks([])
        ax.set_yticks([])
        _underlay(ax, _underlay_of(matrix))
        colour = colours(matrix)
        used = []
        for e in matrix.elements:
            c = colour[e.largest] if e.largest else NONE
            for ln in e.lines:
                ax.plot(ln[:, 0], ln[:, 1], color=c, lw=2.2, solid_capstyle="round", zorder=3)
            if e.point is not None:
                ax.plot([e.point[0]], [e.point[1]], marker="o", ms=6, mfc=c, mec="black", mew=0.5, zorder=4)
            used.append(e.largest)
        _labels(ax, matrix)
        size = {t.code: t for t in matrix.fleet}
        shown = [t for t in reversed(matrix.ranked()) if t.code in used and t.code in size]
        handles = [Line2D([], [], color=colour[t.code], lw=3,
                          label=f"{t.code} (code {t.code_letter or '?'}, {t.wingspan or 0:.1f} m)")
                   for t in shown[:MOST_LEGEND]]
        if len(shown) > MOST_LEGEND:
            handles.append(Line2D([], [], ls="", label=f"... and {len(shown) - MOST_LEGEND} smaller types "
                                                        "(the JSON's elements)"))
        if None in used:
            handles.append(Line2D([], [], color=NONE, lw=3, label="no aircraft of the fleet passes"))
        if any(e.point is not None for e in matrix.elements):
            handles.append(Line2D([], [], marker="o", ls="", mfc="white", mec="black", label="stand"))
        fig.legend(handles=handles, loc="upper left", bbox_to_anchor=(0.765, 0.93), fontsize=8, frameon=False,
                   title="largest aircraft passing", title_fontsize=9)
        fig.text(0.015, 0.965, f"{Path(input).name}: aerodrome compatibility of {len(matrix.fleet)} aircraft "
                 f"({matrix.computed} results computed, {matrix.bounded} bounded)", fontsize=11, weight="bold",
                 va="center")
        fig.text(0.015, 0.02, "each element's centerlines in the colour of the largest aircraft passing every "
                 "movement over it (ICAO code letter, then wingspan)", fontsize=8, va="center")
        replace_atomically(path, lambda tmp: fig.savefig(tmp, format="png", dpi=DPI, metadata=file_metadata()))
    finally:
        plt.close(fig)


def _labels(ax: Any, matrix: CompatMatrix) -> None:
    """Each element's name at the middle of its longest centerline (a stand at its position)."""
    if len(matrix.elements) > MOST_LABELS:
        return
    stands = sum(1 for e in matrix.elements if e.point is not None)
    for e in matrix.elements:
        if e.point is not None and stands > MOST_STAND_LABELS:
            continue        # an apron's stands: their dots, named in the JSON
        if e.point is not None:
            at = e.point
        elif e.lines:
            ln = max(e.lines, key=len)
            at = ln[len(ln) // 2]
        else:
            continue
        ax.annotate(e.label, (float(at[0]), float(at[1])), xytext=(3, 3), textcoords="offset points", fontsize=5,
                    color="#202020", zorder=5, annotation_clip=True)


def _underlay(ax: Any, under: Underlay) -> None:
    """The pavement and obstacles as read, and every centerline analysed, thin."""
    from matplotlib.collections import LineCollection, PathCollection
    from matplotlib.path import Path as MplPath

    drawing = under.drawing

    def xy(pts: Any) -> np.ndarray:
        return drawing.to_drawing(np.asarray(pts, float).reshape(-1, 2))

    def polygon_path(p: shapely.Polygon) -> MplPath:
        rings = [p.exterior, *p.interiors]
        verts = np.vstack([xy(r.coords) for r in rings])
        codes = np.concatenate([[MplPath.MOVETO] + [MplPath.LINETO] * (len(r.coords) - 1) for r in rings])
        return MplPath(verts, codes)

    def areas(geoms: list, face: str, z: float) -> None:
        paths = [polygon_path(p) for g in geoms for p in shapely.get_parts(g)
                 if isinstance(p, shapely.Polygon) and not p.is_empty]
        if paths:
            ax.add_collection(PathCollection(paths, facecolors=[face], edgecolors=[face], linewidths=0.3, zorder=z))

    if under.pavement is not None:
        areas([under.pavement], PAVEMENT, 0)
    obst = list(under.obstacles)
    areas([g for g in obst if g.geom_type.endswith("Polygon")], OBSTACLE, 1)
    lines = [xy(ln.coords) for g in obst if not g.geom_type.endswith("Polygon")
             for ln in shapely.get_parts(g) if ln.geom_type in ("LineString", "LinearRing")]
    if lines:
        ax.add_collection(LineCollection(lines, colors=[OBSTACLE], linewidths=0.8, zorder=1))
    found = list(under.found)
    if found:
        ax.add_collection(LineCollection(found, colors=[CENTERLINE], linewidths=0.4, zorder=2))
    every = np.vstack(found) if found else np.zeros((0, 2))
    if under.pavement is not None and not under.pavement.is_empty:
        every = np.vstack([every, xy(np.array(under.pavement.bounds).reshape(2, 2))])
    if len(every):
        lo, hi = every.min(axis=0), every.max(axis=0)
        pad = 0.03 * max(float(np.max(hi - lo)), 1.0)
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
