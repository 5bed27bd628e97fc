"""Reading adapter: routes, pavement and obstacles out of a DXF drawing.

This is the only module (with the writer) that talks to ezdxf. It turns entities
into the core's objects, in local metres:

* :func:`open_drawing` reads the file (recovering a damaged one when ezdxf can),
  settles the units and chooses a local origin;
* :func:`read_routes` makes one :class:`~dxfturn.geom.guideline.Guideline` per centerline
  (polylines as drawn, LINE/ARC/SPLINE/ELLIPSE pieces chained end to end);
* :func:`read_pavement` makes the paved area as one shapely (Multi)Polygon;
* :func:`read_obstacles` makes one shapely geometry per obstacle entity.

Entities inside block references (INSERT, nested, MINSERT arrays) are read at their
inserted position; entities on layer ``0`` inside a block take the layer of the
INSERT that places them, as CAD programs display them. Such an entity's handle is
written as the path of handles ``"<INSERT>:<entity>"`` (``"<INSERT>#k:<entity>"`` for
the k-th copy of a MINSERT array, nested inserts add more ``:`` parts).

Decisions, with the reasons:

* **Units.** ``units=`` wins, then ``$INSUNITS``. A drawing without units (code 0 or
  no header variable, which is what many exported and old R12 files are) is read as
  metres with a warning naming the assumption and ``--units``; ``require_units=True``
  turns that into a :class:`DrawingError` for callers that must not guess.
* **Origin.** The median of the centres of the analysed entities (:func:`focus`, on
  the layers of the roles in use; :func:`open_drawing` starts from all of modelspace),
  so that one stray entity far away moves nothing; each coordinate rounded to a
  whole 1000 drawing units when its size exceeds 1e4 and 0 otherwise, so local
  coordinates stay below about 1e4 units; a double then resolves better than
  1e-12 of them, while map-grid coordinates (1e5 to 1e7 m) would resolve only 1e-9
  to 1e-10 m. All geometry (bulge arcs, arc centres, curve samples) is computed
  after the shift, in local metres.
* **Accounting.** Every entity on a role's layers is used, counted as an annotation or
  refused with the reason (:class:`Accounting`, ``drawing.accounting``); a coordinate
  that is NaN, infinite or beyond ABSURD_COORDINATE refuses its entity. Nothing on a
  role layer is skipped without a word.
* **Chaining.** Only single-curve entities (LINE, ARC, open SPLINE, open ELLIPSE) are
  joined; a polyline is already a chain the designer drew and is one route, so two
  polylines meeting end to end stay two routes. At a branch point (three or more
  piece ends within the tolerance) every chain ends; a route is never continued
  through a junction by guessing which branch was meant. A chain runs in the
  direction of its earliest-drawn piece.
* **Pavement nesting.** The closed boundaries of each pavement layer are nested
  together: a boundary inside an odd number of others is a hole, inside an even
  number it is paved again (CAD's normal hatch island detection); boundaries that
  merely overlap are unioned; an exact duplicate (a hatch drawn over its own
  boundary polyline) counts once. The layers then unite: pavement on another layer
  (a fillet drawn over an apron, say) adds pavement, it never cuts a hole. Holes
  drawn on a layer of their own belong on an exclusion layer, which is subtracted.
* **Widths.** On obstacle and exclusion layers a LWPOLYLINE or 2D POLYLINE drawn with
  a width (constant, or start/end widths per vertex) is the area it covers: a wall
  drawn 20 wide is 20 wide, not its centre line. On pavement layers a width is a
  drawing style and the centre line is the edge. See :func:`_wide_area`.
"""
from __future__ import annotations

import math
import warnings as pywarnings
from collections import Counter, defaultdict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterator

import numpy as np
import shapely

import ezdxf
from ezdxf import bbox as ezbbox
from ezdxf import recover as ezrecover
from ezdxf.entities.boundary_paths import ArcEdge, EdgePath, EllipseEdge, LineEdge, PolylinePath, SplineEdge
from ezdxf.math import BSpline, Vec3
from ezdxf.math.transformtools import OCSTransform

from dxfturn.errors import DrawingError, DxfturnError
from dxfturn.geom.segments import Arc, Curve, Line, arc_points, bulge_arc
from dxfturn.geom.guideline import Guideline
from dxfturn.units import UNITS, parse_units, unit_for_code

#: Chord error allowed when arcs and curves are flattened to polygons (metres).
FLATTEN_TOL = 0.01

#: Default tolerance for joining piece ends into a chain (metres).
CHAIN_TOL = 0.01

#: Ends closer than this are one point: no gap is reported or closed (metres).
JOIN_EPS = 1e-6

#: An open pavement outline whose ends are closer than this is closed (metres).
CLOSE_GAP = 1.0

#: Largest arc-length step of a sampled curve (metres), and the fraction of its length.
CURVE_STEP = 0.25
CURVE_FRACTION = 1.0 / 200.0

#: A bulge arc with a radius above this is drawn straight (metres): its sagitta is
#: far below anything measurable and the arc's centre would lose precision.
STRAIGHT_RADIUS = 1e7

#: Block nesting deeper than this is taken as a cycle in the block definitions.
MAX_BLOCK_DEPTH = 16

#: A coordinate farther than this from the map grid's origin cannot be a place on the
#: Earth in any projection (metres): such an entity is refused, not read.
ABSURD_COORDINATE = 1.0e8

#: An analysed entity farther than this from the origin of the analysed layers is
#: reported (metres): it is usually a stray or a mis-scaled copy.
FAR_AWAY = 50_000.0

#: Ends of two centerlines closer than this that are not joined are listed (metres).
NEAR_MISS = 1.0

#: A polyline bulge above this (a sweep beyond 359.77 degrees) is no drawn arc.
MAX_BULGE = 1.0e3

#: More vertices than this in one entity is no drawing a designer made.
MAX_VERTICES = 1_000_000

LINEAR_TYPES = {"LINE", "ARC", "LWPOLYLINE", "POLYLINE", "SPLINE", "ELLIPSE"}
AREA_TYPES = {"LWPOLYLINE", "POLYLINE", "HATCH", "MPOLYGON", "CIRCLE", "SOLID", "TRACE",
              "3DFACE", "ELLIPSE", "SPLINE", "LINE", "ARC", "REGION", "MLINE", "WIPEOUT", "MESH"}
_GEOMETRIC_TYPES = LINEAR_TYPES | AREA_TYPES | {"INSERT", "POINT"}

#: Entities that carry no geometry to check: they are counted, never refused.
ANNOTATION_TYPES = {"TEXT", "MTEXT", "DIMENSION", "ARC_DIMENSION", "LARGE_RADIAL_DIMENSION", "ATTDEF",
                    "ATTRIB", "LEADER", "MULTILEADER", "MLEADER", "TOLERANCE", "VIEWPORT", "ACAD_TABLE"}

#: True 3D bodies: their plan outline needs a modeller dxfturn does not have.
SOLID_TYPES = {"3DSOLID", "BODY", "SURFACE", "EXTRUDEDSURFACE", "LOFTEDSURFACE", "REVOLVEDSURFACE",
               "SWEPTSURFACE", "PLANESURFACE", "NURBSURFACE"}

#: The roles an input layer plays.
ROLES = ("centerline", "pavement", "exclusion", "obstacle")

_FLATTEN = ("flatten it to 2D outlines in your CAD program (AutoCAD: FLATSHOT, or EXPLODE down to "
            "polylines) on the same layer")


class Refused(DrawingError):
    """One entity cannot be read; the message says why (and what to do)."""


@dataclass
class Accounting:
    """What became of every entity found on the layers of each role.

    Every entity on a role's layers (inside block references too) is either used,
    counted as an annotation (text, dimensions: nothing to check), or refused with
    the reason. A refused entity leaves its check incomplete, which the verdict
    reports unless the designer names its type in ``--ignore-type``.

    Attributes
    ----------
    used : dict
        ``role -> number of entities used``.
    refused : list of dict
        ``{"role", "layer", "handle", "type", "why"}`` per refused entity.
    annotations : dict
        ``role -> {type: count}`` of annotation entities.
    notes : list of (str, str)
        ``(role, text)``: things done to entities that the designer should know
        (block content claimed for the role of its INSERT's layer).
    """

    _state: dict = field(default_factory=dict, repr=False)
    annotations: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)

    def use(self, role: str, handle: str):
        """Count an entity as used (a refusal of it stands)."""
        self._state.setdefault((role, handle), None)

    def refuse(self, role: str, handle: str, layer: str, dxftype: str, why: str):
        """Refuse an entity (this overrides its use)."""
        self._state[(role, handle)] = {"role": role, "layer": layer, "handle": handle, "type": dxftype,
                                       "why": why}

    def annotate(self, role: str, dxftype: str):
        kinds = self.annotations.setdefault(role, {})
        kinds[dxftype] = kinds.get(dxftype, 0) + 1

    @property
    def used(self) -> dict:
        out = {role: 0 for role in ROLES}
        for (role, _), entry in self._state.items():
            out[role] += entry is None
        return out

    @property
    def refused(self) -> list:
        return [entry for entry in self._state.values() if entry is not None]

    def incomplete(self, ignore_types=()) -> list:
        """One reason per refused entity whose type is not in ``ignore_types``."""
        ignored = {str(t).upper() for t in ignore_types}
        return [f"{r['role']} {r['type']} {r['handle']} on layer {r['layer']} was not read: {r['why']}"
                for r in self.refused if r["type"].upper() not in ignored]

    def entry(self, ignore_types=()) -> dict:
        """The report's ``entities`` object: per role, used, refused, annotations and notes."""
        ignored = {str(t).upper() for t in ignore_types}
        used = self.used
        out = {}
        for role in ROLES:
            refused = [{**r, "ignored": r["type"].upper() in ignored} for r in self.refused if r["role"] == role]
            out[role] = {"used": used[role], "refused": refused,
                         "annotations": dict(self.annotations.get(role, {})),
                         "notes": [text for r, text in self.notes if r == role]}
        return out

_REEXPORT = "re-export the drawing as DXF from your CAD program (AutoCAD: SAVEAS, type DXF R2013)"


# --------------------------------------------------------------------------- opening


@dataclass
class Drawing:
    """An opened drawing, its units and its local origin.

    Parameters
    ----------
    doc : ezdxf.document.Drawing
    path : Path
    units : str
        Short unit name (``"m"``, ``"ft"``, ``"usft"``, ``"mm"``, ``"in"``, ...).
    metres_per_unit : float
    origin : (float, float)
        Local origin in drawing units, subtracted before any computation.
    recovered : bool
        True when the file was damaged and opened through ``ezdxf.recover``.
    warnings : list of str
        Things the user should know about the reading (assumed units, repairs, ...).
    insunits : int
        The drawing's own ``$INSUNITS`` code (0 when absent).
    """

    doc: "ezdxf.document.Drawing"
    path: Path
    units: str
    metres_per_unit: float
    origin: tuple
    recovered: bool = False
    warnings: list = field(default_factory=list)
    insunits: int = 0
    accounting: Accounting = field(default_factory=Accounting)
    incomplete: list = field(default_factory=list)
    analysed_layers: set = field(default_factory=set)   # lower case, every role (see focus)
    _used: dict | None = field(default=None, repr=False, compare=False)

    def to_local(self, xy) -> np.ndarray:
        """Drawing coordinates (..., 2 or 3) to local metres (..., 2).

        Raises
        ------
        Refused
            For a NaN or infinite coordinate, or one beyond any place on the Earth.
        """
        xy = np.asarray(xy, dtype=float)[..., :2]
        check_coordinates(xy, self.metres_per_unit)
        return (xy - np.asarray(self.origin, float)) * self.metres_per_unit

    def to_drawing(self, xy) -> np.ndarray:
        """Local metres (..., 2) back to drawing coordinates (..., 2)."""
        xy = np.asarray(xy, dtype=float)[..., :2]
        return xy / self.metres_per_unit + np.asarray(self.origin, float)

    def layer_names(self) -> list[str]:
        """Names of the layers in the layer table."""
        return [layer.dxf.name for layer in self.doc.layers]

    def used_layers(self) -> dict[str, str]:
        """Layers entities are on, in modelspace and in blocks: upper case -> as written.

        Entities may name layers the layer table lacks (DXF allows it), so this looks
        at the entities themselves. Computed once per drawing.
        """
        if self._used is None:
            used = {_layer_of(e).upper(): _layer_of(e) for e in self.doc.modelspace()}
            for block in self.doc.blocks:
                used.update({_layer_of(e).upper(): _layer_of(e) for e in block})
            self._used = used
        return self._used


def _layer_of(entity) -> str:
    """An entity's layer; ``"0"`` for one that has none (a table record left in ENTITIES
    by damage)."""
    try:
        return str(entity.dxf.get("layer", "0"))
    except Exception:  # noqa: BLE001 - ezdxf raises for entities without the attribute
        return "0"


def check_coordinates(xy, metres_per_unit: float = 1.0):
    """Raise :class:`Refused` unless every coordinate is finite and on the Earth."""
    xy = np.asarray(xy, dtype=float)
    if xy.size == 0:
        return
    if not np.all(np.isfinite(xy)):
        raise Refused("a coordinate is not a finite number (NaN or infinity); redraw the entity or delete it")
    big = float(np.max(np.abs(xy))) * metres_per_unit
    if big > ABSURD_COORDINATE:
        raise Refused(f"a coordinate lies {big:.3g} m from the drawing's origin, beyond any place on the Earth; "
                      "delete the entity or move it where it belongs")


def open_drawing(path, units: str | None = None, require_units: bool = False, progress=None) -> Drawing:
    """Open a DXF file for reading routes, pavement and obstacles.

    Parameters
    ----------
    path : str or Path
    units : str, optional
        Drawing unit (``--units``), overriding ``$INSUNITS``; any name
        :func:`dxfturn.units.parse_units` accepts.
    require_units : bool
        Raise instead of assuming metres when neither ``units`` nor ``$INSUNITS``
        gives the unit.
    progress : callable, optional
        Called with a short text before a large file is read.

    Returns
    -------
    Drawing

    Raises
    ------
    DrawingError
        When the file is missing, not DXF (a DWG, say), damaged beyond recovery, or
        has no units and ``require_units`` is set.
    """
    path = Path(path)
    doc, recovered, warnings, incomplete = _read_document(path, progress)

    code = doc.header.get("$INSUNITS", 0)
    own = unit_for_code(code)
    # the message names the value written, not the code it falls back to
    written = code if isinstance(code, (int, float, str)) else own.code
    if units is not None:
        unit = parse_units(units)
        if own.known and own.code != unit.code:
            warnings.append(
                f"--units {unit.name} overrides the drawing's own units ({own.label}, $INSUNITS {own.code})"
            )
    elif own.known:
        unit = own
    else:
        hint = ""
        if doc.header.get("$MEASUREMENT", 1) == 0:
            hint = " (its $MEASUREMENT says imperial, so feet are likely)"
        if require_units:
            raise DrawingError(
                f"the drawing does not say its units ($INSUNITS is {_units_text(written)}){hint}; "
                "give --units m or --units ft"
            )
        unit = UNITS[6]
        warnings.append(
            f"the drawing does not say its units ($INSUNITS is {_units_text(written)}){hint}; "
            "assumed metres: give --units ft (or the right unit) if that is wrong"
        )
        if hint:
            # metres assumed against the drawing's own imperial hint: every length may be
            # 3.28 times off, so no verdict can stand on it
            incomplete.append("units unknown and assumed metres although $MEASUREMENT says imperial: "
                              "give --units ft (or --units m) to check this drawing")

    drawing = Drawing(doc=doc, path=path, units=unit.name, metres_per_unit=unit.metres,
                      origin=(0.0, 0.0), recovered=recovered, warnings=warnings,
                      insunits=own.code, incomplete=incomplete)
    # a first origin from a sample of modelspace; focus() sets it from the analysed layers
    every = [e for e in doc.modelspace() if e.dxftype() in _GEOMETRIC_TYPES]
    drawing.origin = _choose_origin(drawing, every[::max(1, len(every) // 5000)])
    return drawing


def _units_text(code) -> str:
    if code in (0, None):
        return "0, unitless" if code == 0 else "missing"
    return f"{code}, which is no unit code (0 to 24)"


#: Files larger than this get a progress line before ezdxf reads them (bytes).
LARGE_FILE = 20_000_000


def _read_document(path: Path, progress=None):
    """Read with ezdxf, falling back to ezdxf.recover; (doc, recovered, warnings, incomplete)."""
    try:
        exists, is_file, is_dir = path.exists(), path.is_file(), path.is_dir()
        size = path.stat().st_size if is_file else 0
    except OSError as exc:
        raise DrawingError(f"{path} cannot be reached ({exc.strerror or exc}); check the permissions of "
                           "its folders") from None
    if is_dir:
        raise DrawingError(f"{path} is a folder, not a drawing; give the path of a .dxf file")
    if not exists:
        raise DrawingError(f"{path}: no such file")
    if not is_file:
        raise DrawingError(f"{path} is not a regular file; give the path of a .dxf drawing")
    try:
        with open(path, "rb") as fh:
            head = fh.read(32)
            fh.seek(max(0, size - 256))
            tail = fh.read()
    except OSError as exc:
        raise DrawingError(f"{path} cannot be read ({exc.strerror}); check its permissions") from None
    if size > LARGE_FILE and progress is not None:
        progress(f"reading {path.name} ({size / 1e6:.0f} MB)")
    if not head.strip():
        raise DrawingError(f"{path} is empty; {_REEXPORT}")
    # DWG files start with their version string (AC1015 ...) and are binary; ezdxf
    # cannot read them and recover would "succeed" with an empty drawing.
    if head[:4] == b"AC10" and head[4:6].isdigit():
        raise DrawingError(f"{path} is a DWG file, not DXF; {_REEXPORT}")

    binary = head.startswith(b"AutoCAD Binary DXF")
    truncated = not binary and b"EOF" not in tail
    try:
        return ezdxf.readfile(path), False, [], []
    except Exception as exc:  # noqa: BLE001 - any failure of the strict reader: try recover
        first = exc
    try:
        doc, auditor = ezrecover.readfile(path)
    except Exception as exc:  # noqa: BLE001 - unrecoverable: tell the user what to do
        raise DrawingError(
            f"{path} is not a readable DXF file{_where(path, first)} ({_describe(first)}; recovery failed too: "
            f"{_describe(exc)}); {_REEXPORT}"
        ) from None
    if len(doc.modelspace()) == 0 and isinstance(first, OSError):
        # recover accepts any text; an empty result of a file ezdxf did not
        # recognise as DXF means it is something else
        raise DrawingError(f"{path} is not a DXF file ({_describe(first)}); {_REEXPORT}")
    fixes, errors = len(auditor.fixes), len(auditor.errors)
    if truncated:
        what = (f"{path.name} was damaged and was recovered: it is truncated (it ends without the EOF marker "
                "of a complete DXF file), so whatever followed the cut is missing; save or copy the drawing again")
        return doc, True, [what], [what]
    repairs = (f"ezdxf's recovery repaired {fixes} and dropped {errors} record(s)" if fixes or errors else
               "ezdxf's recovery reported no repair, so whatever was damaged may simply be missing")
    what = (f"{path.name} was damaged{_where(path, first)} and was recovered: {_describe(first)}; {repairs}; "
            "check the result, or save the drawing again from CAD")
    # the strict reader failed: part of the drawing may be lost, so no check is complete
    return doc, True, [what], [what]


def _where(path: Path, exc: BaseException) -> str:
    """`` in the ENTITIES section, near line N`` for an error that names a line, else ``""``."""
    import re

    found = re.search(r"line:?\s*(\d+)", str(exc))
    if not found:
        return ""
    target = int(found.group(1))
    section = None
    try:
        with open(path, "r", errors="replace") as fh:
            lines = [next(fh).strip() for _ in range(target + 2)]
    except (OSError, StopIteration, RuntimeError):
        return f" near line {target}"
    for k in range(min(target, len(lines)) - 3):
        if lines[k] == "0" and lines[k + 1] == "SECTION" and lines[k + 2] == "2":
            section = lines[k + 3]
    return f" in the {section} section, near line {target}" if section else f" near line {target}"


def _describe(exc: BaseException) -> str:
    text = str(exc).strip() or type(exc).__name__
    return text if len(text) < 200 else text[:197] + "..."


def _entity_centres(entities, metres_per_unit: float):
    """(entity, centre) of the entities with a finite, earthly bounding box."""
    for e in entities:
        try:
            # absurd values (a bulge of 1e300) overflow inside ezdxf: their readers refuse them
            with pywarnings.catch_warnings(), np.errstate(all="ignore"):
                pywarnings.simplefilter("ignore", RuntimeWarning)
                box = ezbbox.extents([e], fast=True)
        except Exception:  # noqa: BLE001 - a broken entity is refused by its reader
            continue
        if not box.has_data:
            continue
        c = np.array([(box.extmin.x + box.extmax.x) / 2, (box.extmin.y + box.extmax.y) / 2])
        if np.all(np.isfinite(c)) and float(np.max(np.abs(c))) * metres_per_unit <= ABSURD_COORDINATE:
            yield e, c


def _choose_origin(drawing: Drawing, entities) -> tuple:
    """The median of the entities' centres, rounded (see module docstring).

    A median, not the centre of the extents: one stray entity far away must not move
    the origin away from everything else.
    """
    centres = [c for _, c in _entity_centres(entities, drawing.metres_per_unit)]
    if not centres:
        return (0.0, 0.0)
    centre = np.median(np.array(centres), axis=0)
    out = []
    for c in centre:
        if not math.isfinite(c) or abs(c) <= 1e4:
            out.append(0.0)
        else:
            out.append(float(round(c / 1000.0) * 1000.0))
    return tuple(out)


# --------------------------------------------------------------------------- entity walk


@dataclass
class _Item:
    entity: object      # an ezdxf entity in WCS position (virtual when from a block)
    layer: str          # effective layer (layer 0 in a block takes the INSERT's)
    handle: str         # handle, or handle path for block contents
    order: int          # drawing order


#: Roles that take the content of an INSERT on their layer whatever layer it is drawn
#: on: more obstacle or more island is the safe side. Pavement and centerlines are not
#: guessed: such content is refused (see :class:`_Walker`).
_CLAIMING_ROLES = ("obstacle", "exclusion")


class _Walker:
    """Yields the entities on some layers, from modelspace and from block references.

    Block content follows CAD: an entity on layer ``0`` inside a block takes the
    layer of the INSERT that places it. An INSERT on a role layer whose block holds
    content on *other* layers, none of them a layer of another role (a building block
    drawn on layer WALLS, inserted on OBSTACLES), is an object the designer gave that role: obstacles and islands take
    all of it (a note says so); for pavement and centerlines such content is refused
    with a reason, since treating it as paved or as a route would be a guess.
    A block reference nested deeper than MAX_BLOCK_DEPTH (a cycle, usually), or one
    that cannot be expanded, is refused when it holds content of interest.
    """

    def __init__(self, drawing: Drawing, layers, warnings: list, role: str | None = None):
        self.doc = drawing.doc
        self.wanted = {str(name).lower() for name in layers}
        self.warnings = warnings
        self.role = role
        self.acc = drawing.accounting
        self.others = set(drawing.analysed_layers) - self.wanted
        self._block_layers: dict[str, set] = {}
        self._order = 0

    def __iter__(self) -> Iterator[_Item]:
        for entity in self.doc.modelspace():
            yield from self._visit(entity, _layer_of(entity), self._handle(entity), 0, None)

    @staticmethod
    def _handle(entity) -> str:
        handle = entity.dxf.get("handle")
        if handle:
            return str(handle)
        source = entity.source_of_copy
        return str(source.dxf.get("handle", "?")) if source is not None else "?"

    def refuse(self, handle, layer, dxftype, why):
        if self.role is not None:
            self.acc.refuse(self.role, handle, layer, dxftype, why)

    def _visit(self, entity, layer, handle, depth, claim):
        if entity.dxftype() == "INSERT":
            yield from self._expand(entity, layer, handle, depth, claim)
            return
        self._order += 1
        if layer.lower() in self.wanted:
            yield _Item(entity, layer, handle, self._order)
        elif claim is not None and entity.dxftype() not in ANNOTATION_TYPES and layer.lower() not in self.others:
            # content on a layer of another role is that role's: only the rest is claimed
            if self.role in _CLAIMING_ROLES:
                self.acc.notes.append((self.role, f"{entity.dxftype()} {handle} on layer {layer} inside the block "
                                                  f"reference on layer {claim} was read as {self.role} with it"))
                yield _Item(entity, claim, handle, self._order)
            else:
                self.refuse(handle, claim, entity.dxftype(),
                            f"it is drawn on layer {layer} inside a block reference on layer {claim}; put it on "
                            f"layer 0 or {claim} inside the block, or name {layer} as a {self.role} layer too")

    def _expand(self, insert, layer, handle, depth, claim):
        name = insert.dxf.get("name", "")
        inside = self._layers_in_block(name, set())
        own = layer.lower() in self.wanted
        if claim is None and own:
            claim = layer
        if claim is None and not (inside & self.wanted):
            return  # nothing of interest in this block: do not transform its contents
        if depth >= MAX_BLOCK_DEPTH:
            self.refuse(handle, layer, "INSERT",
                        f"block {name!r} is nested more than {MAX_BLOCK_DEPTH} deep (a block that contains "
                        "itself, usually); its contents were not read: fix the block definitions")
            self.warnings.append(f"block reference {handle} is nested more than {MAX_BLOCK_DEPTH} deep; "
                                 "its contents were not read")
            return

        def skipped(entity, reason):
            sub_layer = _layer_of(entity)
            sub_layer = layer if sub_layer == "0" else sub_layer
            if sub_layer.lower() in self.wanted or claim is not None:
                self.refuse(f"{handle}:{self._handle(entity)}", sub_layer, entity.dxftype(),
                            f"it cannot be placed by block reference {handle} ({reason}); explode the block")

        try:
            copies = list(insert.multi_insert()) if insert.mcount > 1 else [insert]
            for k, ins in enumerate(copies):
                prefix = handle if len(copies) == 1 else f"{handle}#{k + 1}"
                if self.role in _WIDTH_ROLES:
                    self._refuse_unscalable_widths(ins, prefix, layer, claim)
                for sub in ins.virtual_entities(skipped_entity_callback=skipped):
                    sub_layer = _layer_of(sub)
                    if sub_layer == "0":
                        sub_layer = layer
                    yield from self._visit(sub, sub_layer, f"{prefix}:{self._handle(sub)}", depth + 1, claim)
        except Exception as exc:  # noqa: BLE001 - damaged block definitions are common
            self.refuse(handle, layer, "INSERT", f"block {name!r} could not be read ({_describe(exc)}); "
                        "fix or explode the block")
            self.warnings.append(f"block reference {handle} ({name!r}) could not be read: {_describe(exc)}")

    def _refuse_unscalable_widths(self, insert, prefix, layer, claim):
        """Refuse the wide polylines with arcs that ``insert`` scales unevenly.

        ezdxf explodes such a polyline into lines and elliptic arcs, which have no
        width: read so, a wall would shrink to its centre line.
        """
        block = self.doc.blocks.get(insert.dxf.get("name", ""))
        if block is None:
            return
        m = insert.matrix44()
        for entity in block:
            if entity.dxftype() not in ("LWPOLYLINE", "POLYLINE"):
                continue
            if not (entity.has_width and entity.has_arc) or OCSTransform(entity.dxf.extrusion, m).scale_uniform:
                continue
            sub_layer = _layer_of(entity)
            sub_layer = layer if sub_layer == "0" else sub_layer
            if sub_layer.lower() in self.wanted or claim is not None:
                self.refuse(f"{prefix}:{self._handle(entity)}", sub_layer, entity.dxftype(),
                            f"block reference {prefix} scales its width and arcs unevenly, which dxfturn "
                            "cannot follow; give the block reference the same X and Y scale, or explode it")

    def _layers_in_block(self, name: str, stack: set) -> set:
        """Lower-case layers used in a block, "0" meaning "inherits the INSERT's"."""
        if name in self._block_layers:
            return self._block_layers[name]
        block = self.doc.blocks.get(name)
        found: set = set()
        if block is None or name in stack:
            return found
        stack = stack | {name}
        for entity in block:
            layer = _layer_of(entity).lower()
            if entity.dxftype() == "INSERT":
                nested = self._layers_in_block(entity.dxf.get("name", ""), stack)
                found |= nested - {"0"}
                if "0" in nested:
                    found.add(layer)
            else:
                found.add(layer)
        self._block_layers[name] = found
        return found


def focus(drawing: Drawing, layers, progress=None) -> list[str]:
    """Set the local origin from the entities on the analysed layers; report far-away ones.

    The origin is the rounded median of the centres of the entities on ``layers``
    (inside block references too), so a stray entity on another layer (a POINT at
    1e16 on layer 0) can neither move it nor cost precision. Call it before reading.

    Returns
    -------
    list of str
        One warning per analysed entity over FAR_AWAY from the origin.
    """
    if progress is not None:
        progress("finding the analysed entities")
    drawing.analysed_layers = {str(name).lower() for name in layers}
    items = {id(it.entity): it for it in _Walker(drawing, layers, [])}
    centres = list(_entity_centres((it.entity for it in items.values()), drawing.metres_per_unit))
    if not centres:
        return []
    drawing.origin = (0.0, 0.0)
    drawing.origin = _choose_origin(drawing, (e for e, _ in centres))
    middle = np.median(np.array([c for _, c in centres]), axis=0)
    out = []
    for e, c in centres:
        far = float(np.hypot(*(c - middle))) * drawing.metres_per_unit
        if far > FAR_AWAY:
            it = items[id(e)]
            out.append(f"{e.dxftype()} {it.handle} on layer {it.layer} lies {far / 1000:.3g} km from the rest of "
                       "the analysed drawing: a stray or a mis-scaled copy? (it is analysed where it is)")
    if len(out) > 20:
        out = out[:20] + [f"... and {len(out) - 20} more entities far from the rest"]
    return out


# --------------------------------------------------------------------------- entities to segments


class _Plane:
    """Maps an entity's object coordinate system (OCS) onto the plan, in local metres.

    2D entities (LWPOLYLINE, 2D POLYLINE, ARC, CIRCLE, HATCH) store their points in
    the OCS of their extrusion vector. For extrusion +Z the OCS is the WCS; for -Z it
    is the WCS mirrored in x (the arbitrary-axis algorithm gives x = (-1, 0, 0)), so
    arcs stay exact arcs with the sense of rotation flipped. A tilted plane projects
    arcs to elliptic arcs, which become sampled curves.
    """

    def __init__(self, ocs, elevation: float, d: Drawing):
        uz = Vec3(ocs.uz)
        self.d = d
        self.flat = abs(abs(uz.z) - 1.0) <= 1e-9
        self.sign = -1.0 if uz.z < 0 else 1.0
        ux, uy = Vec3(ocs.ux), Vec3(ocs.uy)
        self.A = np.array([[ux.x, uy.x], [ux.y, uy.y]], dtype=float)
        self.offset = np.array([uz.x, uz.y], dtype=float) * float(elevation)

    @classmethod
    def of(cls, entity, d: Drawing, elevation: float = 0.0) -> "_Plane":
        return cls(entity.ocs(), elevation, d)

    def points(self, xy) -> np.ndarray:
        """OCS points (n, 2) to local metres (n, 2)."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        if self.flat:
            # exact: no products with the big absolute coordinates, only a sign
            return self.d.to_local(xy * np.array([self.sign, 1.0]))
        return self.d.to_local(xy @ self.A.T + self.offset)

    def vectors(self, v) -> np.ndarray:
        """OCS vectors (n, 2) to local metres (n, 2)."""
        v = np.asarray(v, dtype=float).reshape(-1, 2)
        if self.flat:
            return v * np.array([self.sign, 1.0]) * self.d.metres_per_unit
        return (v @ self.A.T) * self.d.metres_per_unit

    def arc(self, centre, radius: float, start: float, sweep: float):
        """An OCS circular arc (radians, ``sweep`` signed, + counter-clockwise in the OCS)."""
        if self.flat:
            c = self.points([centre])[0]
            a0 = start if self.sign > 0 else math.pi - start
            return Arc((float(c[0]), float(c[1])), radius * self.d.metres_per_unit, a0, self.sign * sweep)
        centre = np.asarray(centre, dtype=float)

        def evaluate(t):
            ang = start + sweep * t
            cs, sn = np.cos(ang)[:, None], np.sin(ang)[:, None]
            p = centre + radius * np.hstack([cs, sn])
            d1 = sweep * radius * np.hstack([-sn, cs])
            d2 = -(sweep**2) * radius * np.hstack([cs, sn])
            return self.points(p), self.vectors(d1), self.vectors(d2)

        return _sample_curve(evaluate, 0.0, 1.0)

    def polyline(self, xy, bulges, closed: bool) -> list:
        """Lines and exact arcs (sampled curves when tilted) of an OCS polyline."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        local = self.points(xy)
        segments = []
        n = len(xy)
        pairs = [(i, i + 1) for i in range(n - 1)]
        if closed and n > 1:
            pairs.append((n - 1, 0))
        for i, j in pairs:
            chord = math.hypot(*(local[j] - local[i]))
            if chord <= 1e-12:
                continue
            b = float(bulges[i])
            if b == 0.0 or chord / (4.0 * abs(b)) > STRAIGHT_RADIUS:
                segments.append(Line(tuple(local[i]), tuple(local[j])))
            elif self.flat:
                # the bulge is computed on local points: the arc centre never sees
                # the big absolute coordinates; a mirror reverses the sense of rotation
                segments.append(bulge_arc(local[i], local[j], self.sign * b))
            else:
                arc = bulge_arc(xy[i], xy[j], b)
                segments.append(self.arc(arc.center, arc.radius, arc.start_angle, arc.sweep))
        return segments


def _polyline_segments(entity, d: Drawing):
    """Segments (local metres) and closed flag of a LWPOLYLINE or 2D POLYLINE."""
    if entity.dxftype() == "LWPOLYLINE":
        raw = list(entity.get_points("xyb"))
        plane = _Plane.of(entity, d, float(entity.dxf.get("elevation", 0.0)))
        xy = [(x, y) for x, y, _ in raw]
        bulges = [b for _, _, b in raw]
        closed = bool(entity.closed)
    else:
        if entity.is_polygon_mesh or entity.is_poly_face_mesh:
            raise Refused("a mesh is an area, not a line; draw the line as a polyline")
        if entity.is_3d_polyline:
            # vertices are in WCS; the plan is their projection (heights: see _heights)
            pts = d.to_local([(v.dxf.location[0], v.dxf.location[1]) for v in entity.vertices
                              if not v.dxf.get("flags", 0) & 16])
            _check_size(len(pts))
            closed = bool(entity.is_closed)
            n = len(pts)
            pairs = [(i, i + 1) for i in range(n - 1)] + ([(n - 1, 0)] if closed and n > 1 else [])
            return [Line(tuple(pts[i]), tuple(pts[j])) for i, j in pairs
                    if math.hypot(*(pts[j] - pts[i])) > 1e-12], closed
        plane = _Plane.of(entity, d, Vec3(entity.dxf.get("elevation", (0, 0, 0))).z)
        xy, bulges = [], []
        for v in entity.vertices:
            if v.dxf.get("flags", 0) & 16:  # spline frame control point, not on the curve
                continue
            loc = Vec3(v.dxf.location)
            xy.append((loc.x, loc.y))
            bulges.append(float(v.dxf.get("bulge", 0.0)))
        closed = bool(entity.is_closed)
    _check_size(len(xy))
    bad = [k for k, b in enumerate(bulges) if not (math.isfinite(b) and abs(b) <= MAX_BULGE)]
    if bad:
        raise Refused(f"vertex {bad[0] + 1} has the bulge {bulges[bad[0]]:.4g}, which is no drawn arc "
                      f"(|bulge| must be below {MAX_BULGE:g}); redraw that segment")
    return plane.polyline(xy, bulges, closed), closed


def _check_size(n: int):
    if n > MAX_VERTICES:
        raise Refused(f"it has {n} vertices, more than the {MAX_VERTICES} dxfturn reads in one entity; "
                      "simplify it in CAD (AutoCAD: PEDIT, Decurve, or OVERKILL)")


def _arc_segment(entity, d: Drawing, full: bool = False):
    """An ARC (or, with ``full``, a CIRCLE) as an exact Arc in local metres."""
    plane = _Plane.of(entity, d)
    c = Vec3(entity.dxf.center)
    if full:
        a0, sweep = 0.0, 2.0 * math.pi
    else:
        a0 = math.radians(entity.dxf.start_angle)
        sweep = math.radians((entity.dxf.end_angle - entity.dxf.start_angle) % 360.0)
        if sweep == 0.0:
            raise DxfturnError("it is an arc of zero sweep")
    return plane.arc((c.x, c.y), float(entity.dxf.radius), a0, sweep)


def _sample_curve(evaluate, t0: float, t1: float) -> Curve:
    """A Curve from a parametric curve given as ``evaluate(t) -> (r, r', r'')``.

    ``evaluate`` takes an array of parameters and returns three (n, 2) arrays in local
    metres. The step is chosen from a pre-sampling so that consecutive samples are at
    most CURVE_STEP and 1/200 of the length apart in arc length, and close enough for
    a chord error below FLATTEN_TOL where the curve is tight.
    """
    pre = np.linspace(t0, t1, 2001)
    p, d1, d2 = evaluate(pre)
    speed = np.hypot(d1[:, 0], d1[:, 1])
    length = float(np.sum(np.hypot(*np.diff(p, axis=0).T)))
    if length <= 0:
        raise DxfturnError("it has no length")
    with np.errstate(divide="ignore", invalid="ignore"):
        kappa = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / speed**3
    kmax = float(np.nanmax(kappa)) if np.any(np.isfinite(kappa)) else 0.0
    step = min(CURVE_STEP, length * CURVE_FRACTION)
    if kmax > 0:
        step = min(step, math.sqrt(8.0 * FLATTEN_TOL / kmax))
    # the parameter step is set by the fastest part of the curve, +5% for the
    # pre-sampling missing the true maximum of the speed
    n = int(math.ceil(1.05 * float(speed.max()) * (t1 - t0) / step))
    n = min(max(n, 200), 400_000)
    return Curve.from_derivatives(*evaluate(np.linspace(t0, t1, n + 1)))


def _spline_curve(entity, d: Drawing) -> tuple[Curve, bool]:
    """A SPLINE as a densely sampled Curve in local metres, and its closed flag."""
    tool = entity.construction_tool()
    knots = tool.knots()
    t0, t1 = float(knots[tool.order - 1]), float(knots[tool.count])
    order = min(2, tool.degree)
    mpu = d.metres_per_unit

    def evaluate(t):
        rows = list(tool.derivatives(t, n=order))
        p = d.to_local([(r[0].x, r[0].y) for r in rows])
        d1 = np.array([(r[1].x, r[1].y) for r in rows]) * mpu
        d2 = np.array([(r[2].x, r[2].y) for r in rows]) * mpu if order >= 2 else np.zeros_like(d1)
        return p, d1, d2

    curve = _sample_curve(evaluate, t0, t1)
    closed = bool(entity.closed) or float(np.hypot(*(curve.xy[0] - curve.xy[-1]))) <= JOIN_EPS
    return curve, closed


def _ellipse_curve(entity, d: Drawing) -> tuple[Curve, bool]:
    """An ELLIPSE (arc) as a densely sampled Curve in local metres, and its closed flag."""
    major = Vec3(entity.dxf.major_axis)
    uz = Vec3(entity.dxf.get("extrusion", (0, 0, 1))).normalize()
    minor = uz.cross(major).normalize(major.magnitude * float(entity.dxf.ratio))
    # projecting both axes onto the plan handles mirrored (extrusion -Z) ellipses too
    centre = d.to_local(tuple(Vec3(entity.dxf.center)))
    a = np.array([major.x, major.y]) * d.metres_per_unit
    b = np.array([minor.x, minor.y]) * d.metres_per_unit
    t0 = float(entity.dxf.start_param)
    t1 = float(entity.dxf.end_param)
    while t1 <= t0 + 1e-12:
        t1 += 2.0 * math.pi
    closed = abs((t1 - t0) - 2.0 * math.pi) < 1e-9

    def evaluate(t):
        c, s = np.cos(t)[:, None], np.sin(t)[:, None]
        return centre + a * c + b * s, -a * s + b * c, -a * c - b * s

    return _sample_curve(evaluate, t0, t1), closed


@dataclass
class _Piece:
    segments: list
    handle: str
    layer: str
    order: int
    dxftype: str
    chainable: bool
    closed: bool

    @property
    def start(self):
        return np.asarray(self.segments[0].start, float)

    @property
    def end(self):
        return np.asarray(self.segments[-1].end, float)


def _entity_segments(entity, d: Drawing):
    """Segments (local metres), closed flag and chainable flag of one linear entity.

    Returns ``None`` for entity types that are not linear.
    """
    kind = entity.dxftype()
    if kind in ("LWPOLYLINE", "POLYLINE"):
        segments, closed = _polyline_segments(entity, d)
        return segments, closed, False
    if kind == "LINE":
        p0 = d.to_local(tuple(entity.dxf.start))
        p1 = d.to_local(tuple(entity.dxf.end))
        return [Line(tuple(p0), tuple(p1))], False, True
    if kind == "ARC":
        return [_arc_segment(entity, d)], False, True
    if kind == "CIRCLE":
        return [_arc_segment(entity, d, full=True)], True, False
    if kind == "SPLINE":
        curve, closed = _spline_curve(entity, d)
        return [curve], closed, not closed
    if kind == "ELLIPSE":
        curve, closed = _ellipse_curve(entity, d)
        return [curve], closed, not closed
    return None


# --------------------------------------------------------------------------- chaining


def _cluster(points: np.ndarray, tol: float) -> np.ndarray:
    """Node number of each point; points within ``tol`` of a node's first point share it."""
    tol = max(tol, 1e-9)
    keys = np.floor(points / tol).astype(np.int64)
    grid: dict = defaultdict(list)
    reps: list = []
    node = np.empty(len(points), dtype=int)
    for k, (p, key) in enumerate(zip(points, keys)):
        best, best_d = -1, math.inf
        kx, ky = int(key[0]), int(key[1])
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for nid in grid.get((kx + dx, ky + dy), ()):
                    dist = math.hypot(*(p - reps[nid]))
                    if dist <= tol and dist < best_d:
                        best, best_d = nid, dist
        if best < 0:
            best = len(reps)
            reps.append(p)
            grid[(kx, ky)].append(best)
        node[k] = best
    return node


def _chain(starts: np.ndarray, ends: np.ndarray, tol: float):
    """Join pieces end to end.

    Parameters
    ----------
    starts, ends : (n, 2) arrays
        End points of the pieces, in drawing order.
    tol : float
        Ends closer than this meet.

    Returns
    -------
    chains : list of (list of (int, bool), bool, list of int)
        For each chain: its pieces in travel order with a reversed flag, whether it is
        closed, and the node numbers of its two ends that are branch points.
    """
    n = len(starts)
    if n == 0:
        return []
    node = _cluster(np.vstack([starts, ends]), tol)
    incident = defaultdict(list)
    for k, nid in enumerate(node):
        incident[nid].append((k % n, k // n))
    degree = {nid: len(lst) for nid, lst in incident.items()}
    used = [False] * n

    def node_of(piece, end):
        return node[piece + end * n]

    def extend(nid):
        """Walk on from node ``nid`` through degree-2 nodes; (piece, reversed) list."""
        out = []
        while degree[nid] == 2:
            nxt = [(q, e) for q, e in incident[nid] if not used[q]]
            if not nxt:
                break
            q, e = nxt[0]
            used[q] = True
            out.append((q, e == 1))          # entered at its end: travelled reversed
            nid = node_of(q, 1 - e)
        return out, nid

    chains = []
    for p in range(n):
        if used[p]:
            continue
        used[p] = True
        first = node_of(p, 0)
        ahead, last = extend(node_of(p, 1))
        if last == first and degree[first] == 2:
            chains.append(([(p, False)] + ahead, True, []))
            continue
        behind, first = extend(first)
        seq = [(q, not rev) for q, rev in reversed(behind)] + [(p, False)] + ahead
        branch = [nid for nid in (first, last) if degree[nid] > 2]
        chains.append((seq, False, branch))
    return chains


def _join(parts: list, closed: bool):
    """Concatenate oriented segment lists, closing small gaps; (segments, gaps in metres)."""
    segments = list(parts[0])
    gaps = []
    for part in parts[1:]:
        part = list(part)
        gap = _close_gap(segments, part)
        if gap is not None:
            gaps.append(gap)
        segments.extend(part)
    if closed:
        head = [segments[0]]
        gap = _close_gap(segments, head)
        if gap is not None:
            gaps.append(gap)
            segments[0] = head[-1]
            if len(head) == 2:      # a bridging line was needed: it ends the loop
                segments.append(head[0])
    return segments, gaps


def _close_gap(segments: list, part: list):
    """Make ``part`` continue ``segments`` (either may be changed); the gap closed, or None."""
    a, b = np.asarray(segments[-1].end, float), np.asarray(part[0].start, float)
    gap = float(math.hypot(*(b - a)))
    if gap <= JOIN_EPS:
        return None
    # a straight piece can take the other's end exactly; arcs and curves keep theirs
    if isinstance(part[0], Line) and math.hypot(*np.subtract(part[0].p1, a)) > 0:
        part[0] = Line(tuple(a), part[0].p1)
    elif isinstance(segments[-1], Line) and math.hypot(*np.subtract(b, segments[-1].p0)) > 0:
        segments[-1] = Line(segments[-1].p0, tuple(b))
    else:
        part.insert(0, Line(tuple(a), tuple(b)))
    return gap


# --------------------------------------------------------------------------- routes


@dataclass
class Route:
    """One centerline to analyse.

    Parameters
    ----------
    id : str
        ``"R1"``, ``"R2"``, ... in drawing order.
    handle : str
        Handle (or block handle path) of the route's first source entity.
    handles : list of str
        All source entities, in travel order.
    layer : str
    guideline : Guideline
        In local metres.
    gaps : list of float
        Joint gaps closed when chaining, drawing units.
    warnings : list of str
    movement : network.Movement, optional
        When the route is a movement through a taxiway network.
    """

    id: str
    handle: str
    handles: list
    layer: str
    guideline: Guideline
    gaps: list = field(default_factory=list)
    warnings: list = field(default_factory=list)
    closed: bool = False
    movement: object = None         # the network.Movement this route is, if any
    movement_info: dict | None = None   # its edges and stations, for the report

    @property
    def check_from(self) -> float:
        """Station from which the route is checked (a movement's history only sets the state)."""
        return self.movement.check_from if self.movement is not None else 0.0

    @property
    def draw_to(self) -> float:
        """Station up to which its tracks are drawn."""
        return self.movement.draw_to if self.movement is not None else math.inf

    @property
    def dead_ends(self) -> tuple[bool, bool]:
        """Whether the route starts and ends where the network ends (start and end poses count)."""
        mv = self.movement
        return (True, True) if mv is None else (mv.start_dead_end, mv.end_dead_end)


def read_routes(drawing: Drawing, layers, handles=None, chain_tolerance: float | None = None) -> list[Route]:
    """Read the centerlines on some layers as guidelines.

    Parameters
    ----------
    drawing : Drawing
    layers : list of str
        Centerline layers, matched without regard to case.
    handles : list of str, optional
        Keep only the routes containing one of these entity handles (or block
        handle paths; an INSERT's handle selects everything it places).
    chain_tolerance : float, optional
        Largest gap (drawing units) closed when joining LINE/ARC/SPLINE/ELLIPSE
        pieces; default 0.01 m expressed in drawing units.

    Returns
    -------
    list of Route
        In drawing order of their first-drawn piece, with ids R1, R2, ... given
        before the ``handles`` selection so that ids do not depend on it.

    Raises
    ------
    DrawingError
        When no centerline is on the layers, or a handle matches no route.
    """
    layers = list(layers)
    mpu = drawing.metres_per_unit
    tol_m = (CHAIN_TOL if chain_tolerance is None else float(chain_tolerance) * mpu)
    warnings: list = []
    pieces: list[_Piece] = []
    acc = drawing.accounting
    for item in _Walker(drawing, layers, warnings, "centerline"):
        kind = item.entity.dxftype()
        if kind in ANNOTATION_TYPES:
            acc.annotate("centerline", kind)
            continue
        if kind not in LINEAR_TYPES:
            why = ("a closed circle is not a route; draw the loop as a closed polyline" if kind == "CIRCLE" else
                   f"a {kind} is not a centerline; draw routes as polylines, lines, arcs or splines")
            acc.refuse("centerline", item.handle, item.layer, kind, why)
            continue
        try:
            segments, closed, chainable = _entity_segments(item.entity, drawing)
            segments = [sg for sg in segments if sg.length > 0]
            if not segments:
                raise Refused("it has no length")
            _check_segments(segments)
        except Exception as exc:  # noqa: BLE001 - one bad entity must not stop the reading
            acc.refuse("centerline", item.handle, item.layer, kind, _describe(exc))
            continue
        acc.use("centerline", item.handle)
        pieces.append(_Piece(segments, item.handle, item.layer, item.order, kind, chainable, closed))

    routes = _build_routes(pieces, tol_m, mpu, acc)
    if not routes:
        raise DrawingError(
            f"no centerline found on layer(s) {', '.join(layers) or '(none given)'}; "
            f"the drawing's layers with most lines are: {_layer_summary(drawing, LINEAR_TYPES)}; "
            "give the right one with --centerline-layer"
            + (f" ({'; '.join(warnings[:3])})" if warnings else "")
        )
    for i, route in enumerate(routes):
        route.id = f"R{i + 1}"
    if warnings:
        # problems not tied to one route go with the first, so the report shows them
        routes[0].warnings[:0] = warnings

    if handles:
        wanted = [str(h).upper() for h in handles]

        def matches(route, h):
            return any(x.upper() == h or x.upper().startswith(h + ":") or x.upper().startswith(h + "#")
                       for x in route.handles)

        unknown = [h for h in wanted if not any(matches(r, h) for r in routes)]
        if unknown:
            listing = ", ".join(f"{r.handle} ({r.id})" for r in routes[:40])
            more = f" and {len(routes) - 40} more" if len(routes) > 40 else ""
            raise DrawingError(
                f"no route on layer(s) {', '.join(layers)} has handle {', '.join(unknown)}; "
                f"the routes' handles are: {listing}{more}"
            )
        routes = [r for r in routes if any(matches(r, h) for h in wanted)]
    return routes


def _check_segments(segments: list):
    """Raise :class:`Refused` unless every segment has finite, earthly geometry."""
    for sg in segments:
        pts = sg.xy if isinstance(sg, Curve) else np.array([sg.start, sg.end])
        check_coordinates(pts)
        if not math.isfinite(sg.length):
            raise Refused("its length is not a finite number")


def near_misses(routes, joined: float = 0.0, limit: float = NEAR_MISS) -> list[dict]:
    """Route ends closer than ``limit`` to another route, or to their own other end,
    that are not joined (further than ``joined``); local metres.

    Returns
    -------
    list of dict
        ``{"route", "other", "gap_m", "x", "y"}`` (``x, y``: the end, local metres),
        nearest first per end.
    """
    live = [r for r in routes if not r.closed]
    if not live:
        return []
    lines = [shapely.LineString(r.guideline.point(r.guideline.drawing_stations(1.0))) for r in routes]
    tree = shapely.STRtree(lines)
    out = []
    for r in live:
        g = r.guideline
        ends = g.point(np.array([0.0, g.length]))
        for k, p in enumerate(ends):
            best = None
            for j in tree.query(shapely.Point(p).buffer(limit)):
                other = routes[int(j)]
                if other is r:
                    dist = float(math.hypot(*(p - ends[1 - k])))
                else:
                    dist = other.guideline.project(p)[1]
                if joined < dist < limit or (joined == 0.0 and dist < limit and other is not r):
                    if best is None or dist < best[0]:
                        best = (dist, other.id)
            if best is not None:
                out.append({"route": r.id, "other": best[1], "gap_m": round(best[0], 4),
                            "x": float(p[0]), "y": float(p[1])})
    return out


def _build_routes(pieces: list, tol_m: float, mpu: float, acc: Accounting | None = None) -> list[Route]:
    """Routes from pieces: polylines as they are, chainable pieces joined."""
    groups = []  # (first order, [(piece, reversed)], closed, branch)
    chainable = [p for p in pieces if p.chainable]
    for p in pieces:
        if not p.chainable:
            groups.append((p.order, [(p, False)], p.closed, False))
    if chainable:
        starts = np.array([p.start for p in chainable])
        ends = np.array([p.end for p in chainable])
        for seq, closed, branch in _chain(starts, ends, tol_m):
            groups.append((chainable[seq[0][0]].order, [(chainable[q], rev) for q, rev in seq], closed, bool(branch)))
    groups.sort(key=lambda g: g[0])

    routes = []
    for _, seq, closed, branch in groups:
        parts = [[sg.reversed() for sg in reversed(p.segments)] if rev else list(p.segments) for p, rev in seq]
        multi = len(seq) > 1
        segments, gaps = _join(parts, closed and multi)
        warnings = []
        names = [p.handle for p, _ in seq]
        for g in gaps:
            warnings.append(f"closed a gap of {g / mpu:.4g} drawing units ({g * 1000:.3g} mm) between the "
                            f"entities of the route {'-'.join(names)}")
        if branch:
            warnings.append(f"the route {'-'.join(names)} ends at a branch point where three or more "
                            "entities meet; chains are not continued through junctions")
        try:
            guideline = Guideline(segments, [g for g in gaps])
        except DxfturnError as exc:
            for p, _ in seq:
                if acc is not None:
                    acc.refuse("centerline", p.handle, p.layer, p.dxftype, f"it makes no route ({exc})")
            continue
        routes.append(Route(id="", handle=names[0], handles=names, layer=seq[0][0].layer,
                            guideline=guideline, gaps=[g / mpu for g in gaps], warnings=warnings,
                            closed=closed))
    return routes


# --------------------------------------------------------------------------- outlines


def _flatten(segments: list, tol: float = FLATTEN_TOL) -> np.ndarray:
    """Vertices (n, 2) of segments with a chord error of at most ``tol``, ends included."""
    out = []
    for sg in segments:
        if isinstance(sg, Arc):
            pts = arc_points(sg.center, sg.radius, sg.start_angle, sg.start_angle + sg.sweep, tol)
        elif isinstance(sg, Curve):
            pts = sg.xy
        else:
            pts = np.array([sg.start, sg.end])
        out.append(pts[:-1])
    out.append(np.asarray(segments[-1].end, float)[None, :])
    return np.vstack(out)


def _orient_sequence(parts: list) -> list:
    """Orient consecutive boundary edges (hatch edge paths) so each starts where the last ended."""
    if len(parts) < 2:
        return parts

    def rev(part):
        return [sg.reversed() for sg in reversed(part)]

    out = []
    first = parts[0]
    nxt = parts[1]
    ends = [np.asarray(nxt[0].start), np.asarray(nxt[-1].end)]
    if min(math.hypot(*(np.asarray(first[0].start) - e)) for e in ends) < \
            min(math.hypot(*(np.asarray(first[-1].end) - e)) for e in ends):
        first = rev(first)
    out.append(first)
    for part in parts[1:]:
        last = np.asarray(out[-1][-1].end)
        if math.hypot(*(np.asarray(part[-1].end) - last)) < math.hypot(*(np.asarray(part[0].start) - last)):
            part = rev(part)
        out.append(part)
    return out


def _hatch_boundaries(hatch, d: Drawing) -> list:
    """Segments (local metres) of each boundary path of a HATCH or MPOLYGON.

    Edge paths are read here rather than through ezdxf's virtual entities: edges are
    in the hatch's OCS, and arc and ellipse edges come back counter-clockwise from
    ezdxf whatever their drawn sense, so each edge is oriented after the one before.
    """
    plane = _Plane.of(hatch, d, Vec3(hatch.dxf.get("elevation", (0, 0, 0))).z)
    out = []
    for path in hatch.paths:
        if isinstance(path, PolylinePath):
            xy = [(x, y) for x, y, _ in path.vertices]
            bulges = [b for _, _, b in path.vertices]
            out.append(plane.polyline(xy, bulges, True))
            continue
        if not isinstance(path, EdgePath):
            continue
        parts = []
        for edge in path.edges:
            if isinstance(edge, LineEdge):
                p = plane.points([tuple(edge.start), tuple(edge.end)])
                part = [Line(tuple(p[0]), tuple(p[1]))] if math.hypot(*(p[1] - p[0])) > 1e-12 else []
            elif isinstance(edge, ArcEdge):
                sweep = math.radians((edge.end_angle - edge.start_angle) % 360.0) or 2.0 * math.pi
                part = [plane.arc(tuple(edge.center), float(edge.radius), math.radians(edge.start_angle), sweep)]
            elif isinstance(edge, EllipseEdge):
                part = [_ocs_ellipse(plane, edge)]
            elif isinstance(edge, SplineEdge):
                part = [_ocs_spline(plane, edge)]
            else:
                part = []
            if part:
                parts.append(part)
        if parts:
            out.append([sg for part in _orient_sequence(parts) for sg in part])
    return out


def _ocs_ellipse(plane: _Plane, edge) -> Curve:
    centre = np.array(tuple(edge.center)[:2], float)
    a = np.array(tuple(edge.major_axis)[:2], float)
    b = np.array([-a[1], a[0]]) * float(edge.ratio)
    t0, t1 = float(edge.start_param), float(edge.end_param)
    while t1 <= t0 + 1e-12:
        t1 += 2.0 * math.pi

    def evaluate(t):
        c, s = np.cos(t)[:, None], np.sin(t)[:, None]
        return plane.points(centre + a * c + b * s), plane.vectors(-a * s + b * c), plane.vectors(-a * c - b * s)

    return _sample_curve(evaluate, t0, t1)


def _ocs_spline(plane: _Plane, edge) -> Curve:
    tool = BSpline([Vec3(p) for p in edge.control_points], order=edge.degree + 1,
                   knots=list(edge.knot_values) or None, weights=list(edge.weights) or None)
    knots = tool.knots()
    order = min(2, tool.degree)

    def evaluate(t):
        rows = list(tool.derivatives(t, n=order))
        p = plane.points([(r[0].x, r[0].y) for r in rows])
        d1 = plane.vectors([(r[1].x, r[1].y) for r in rows])
        d2 = plane.vectors([(r[2].x, r[2].y) for r in rows]) if order >= 2 else np.zeros_like(d1)
        return p, d1, d2

    return _sample_curve(evaluate, float(knots[tool.order - 1]), float(knots[tool.count]))


@dataclass
class _Outline:
    points: np.ndarray       # local metres
    closed: bool
    handle: str
    layer: str
    dxftype: str
    group: int = -1          # hatch boundaries of one entity share a group
    area: object = None      # a plan area read directly (mesh, region, mline), local metres
    heights: object = None   # vertex heights of 3D entities (metres), kept for height checks


def _is_mesh(e) -> bool:
    return e.dxftype() == "POLYLINE" and (e.is_polygon_mesh or e.is_poly_face_mesh)


def _faces_area(faces, d: Drawing):
    """The plan area of 3D faces (lists of WCS points): the union of their projections.

    Faces seen edge-on from above (walls) have no plan area; a body of walls only is
    the union of their plan lines.
    """
    polys, lines = [], []
    for face in faces:
        pts = d.to_local([(v[0], v[1]) for v in face])
        if len(pts) < 2:
            continue
        poly = shapely.Polygon(pts) if len(pts) >= 3 else None
        if poly is not None and not poly.is_valid:
            poly = shapely.make_valid(poly)
        if poly is not None and poly.area > 1e-9:
            polys.append(poly)
        else:
            lines.append(shapely.LineString(np.vstack([pts, pts[:1]])))
    if polys:
        return _polygonal(shapely.union_all(polys))
    if lines:
        return shapely.union_all(lines)
    raise Refused("it has no faces")


def _region_faces(e):
    from ezdxf.acis import api as acis

    try:
        faces = [[mesh.vertices[i] for i in f] for body in acis.load_dxf(e) for mesh in acis.mesh_from_body(body)
                 for f in mesh.faces]
    except Exception as exc:  # noqa: BLE001 - ACIS data ezdxf cannot turn into faces (curved edges)
        raise Refused(f"its ACIS outline cannot be read ({_describe(exc)}); explode the region into "
                      "polylines (AutoCAD: EXPLODE) on the same layer") from None
    return faces


def _mline_area(e, d: Drawing):
    """A multiline's plan area: per segment, the quad between its outermost elements."""
    vertices = list(e.vertices)
    if len(vertices) < 2:
        raise Refused("it has fewer than two vertices")
    rows = []
    for v in vertices:
        offsets = [params[0] for params in v.line_params if len(params)] or [0.0]
        loc, miter = Vec3(v.location), Vec3(v.miter_direction)
        rows.append([tuple(loc + miter * min(offsets))[:2], tuple(loc + miter * max(offsets))[:2]])
    pairs = list(zip(rows[:-1], rows[1:])) + ([(rows[-1], rows[0])] if e.is_closed else [])
    return _faces_area([[a[0], b[0], b[1], a[1]] for a, b in pairs], d)


def _entity_outlines(item: _Item, d: Drawing, group: int, widths: bool = False) -> list:
    """Outlines of one entity (several for a HATCH), or a point as a 1-vertex outline.

    With ``widths``, a LWPOLYLINE or 2D POLYLINE drawn with a width is its drawn
    area (:func:`_wide_area`), not its centre line.
    """
    e, kind = item.entity, item.entity.dxftype()

    def outline(points, closed, **kw):
        return _Outline(points, closed, item.handle, item.layer, kind, **kw)

    if kind in ("HATCH", "MPOLYGON"):
        return [_Outline(_flatten(segs), True, item.handle, item.layer, kind, group)
                for segs in _hatch_boundaries(e, d) if segs]
    if kind in ("SOLID", "TRACE", "3DFACE"):
        return [outline(d.to_local([(v.x, v.y) for v in e.wcs_vertices()]), True)]
    if kind == "POINT":
        return [outline(d.to_local(tuple(e.dxf.location))[None, :], False)]
    if kind == "WIPEOUT":
        return [outline(d.to_local([(v.x, v.y) for v in e.boundary_path_wcs()]), True)]
    if kind == "MESH":
        faces = [[e.vertices[i] for i in f] for f in e.faces]
        _check_size(len(e.vertices))
        return [outline(np.zeros((0, 2)), True, area=_faces_area(faces, d),
                        heights=np.asarray(e.vertices, float)[:, 2] * d.metres_per_unit)]
    if _is_mesh(e):
        _check_size(len(e.vertices))
        faces = [[tuple(v) for v in f.wcs_vertices()] for f in e.virtual_entities()]
        return [outline(np.zeros((0, 2)), True, area=_faces_area(faces, d),
                        heights=np.array([v[2] for f in faces for v in f]) * d.metres_per_unit)]
    if kind == "REGION":
        return [outline(np.zeros((0, 2)), True, area=_faces_area(_region_faces(e), d))]
    if kind == "MLINE":
        return [outline(np.zeros((0, 2)), True, area=_mline_area(e, d))]
    heights = None
    if kind == "POLYLINE" and e.is_3d_polyline:
        heights = np.array([v.dxf.location[2] for v in e.vertices], float) * d.metres_per_unit
    got = _entity_segments(e, d)
    if got is None:
        return []
    segments, closed, _ = got
    segments = [sg for sg in segments if sg.length > 0]
    half = _half_width(e, d) if widths else 0.0
    if not segments:
        # a zero-length line, a one-vertex polyline: a point (a mast, a light)
        pts = _first_point(e, d)[None, :]
    else:
        pts = _flatten(segments)
        check_coordinates(pts)
    if half > 0:
        area = _wide_area(pts, closed, half)
        check_coordinates(np.reshape(area.bounds, (2, 2)))
        return [outline(np.zeros((0, 2)), True, area=area)]
    if not segments:
        return [outline(pts, False)]
    return [outline(pts, closed, heights=heights)]


def _half_width(e, d: Drawing) -> float:
    """Half the largest width of a LWPOLYLINE or 2D POLYLINE (metres; 0 when drawn without).

    A width of a block's content is already scaled by its INSERT (ezdxf transforms
    widths with the entity; a non-uniform scale takes the larger factor).
    """
    kind = e.dxftype()
    if kind == "LWPOLYLINE":
        widths = [e.dxf.get("const_width", 0.0)] + [w for pair in e.get_points("se") for w in pair]
    elif kind == "POLYLINE" and e.is_2d_polyline:
        widths = [e.dxf.get("default_start_width", 0.0), e.dxf.get("default_end_width", 0.0)]
        widths += [v.dxf.get(key, 0.0) for v in e.vertices if not v.dxf.get("flags", 0) & 16
                   for key in ("start_width", "end_width")]
    else:
        return 0.0
    widths = [abs(float(w)) for w in widths]
    bad = [w for w in widths if not math.isfinite(w) or w * d.metres_per_unit > ABSURD_COORDINATE]
    if bad:
        raise Refused(f"its width {bad[0]:.4g} is no width a drawing has; set the polyline's width "
                      "again (AutoCAD: PEDIT, Width)")
    # a tapered polyline is taken at its widest along all its length: more obstacle
    # (or more island) than drawn is the safe side, never less
    return 0.5 * max(widths) * d.metres_per_unit


def _wide_area(points: np.ndarray, closed: bool, half: float):
    """The plan area of a polyline drawn ``2 * half`` wide around its centre line ``points``.

    Ends are square and joints mitred, as CAD draws a wide polyline; a closed one
    covers its inside too, as any closed obstacle or island outline does. A polyline
    without length (one vertex) is a round point obstacle grown by ``half``.
    """
    if len(points) == 1:
        return shapely.Point(points[0]).buffer(half)
    if closed:
        points = np.vstack([points, points[:1]])
    band = shapely.LineString(points).buffer(half, cap_style="flat", join_style="mitre", mitre_limit=10.0)
    if closed:
        inside = _ring_polygon(points, "", False, [])
        if inside is not None:
            band = shapely.union_all([band, inside])
    return _polygonal(band)


def _first_point(e, d: Drawing) -> np.ndarray:
    """The place of an entity without length (a zero-length LINE, a one-vertex polyline)."""
    kind = e.dxftype()
    if kind == "LINE":
        return d.to_local(tuple(e.dxf.start))
    if kind == "LWPOLYLINE":
        pts = list(e.get_points("xy"))
        plane = _Plane.of(e, d, float(e.dxf.get("elevation", 0.0)))
    elif kind == "POLYLINE":
        pts = [tuple(v.dxf.location)[:2] for v in e.vertices]
        plane = None if e.is_3d_polyline else _Plane.of(e, d, Vec3(e.dxf.get("elevation", (0, 0, 0))).z)
    else:
        raise Refused("it has no length")
    if not pts:
        raise Refused("it has no vertices")
    return d.to_local(pts[0]) if plane is None else plane.points(pts[:1])[0]


#: What each role reads, beyond the types every role reads.
_POINT_ROLES = ("obstacle",)

#: Roles that read a wide polyline as the area it covers (a wall, an island drawn as
#: a thick line). A pavement outline's width is a drawing style: its centre line is
#: the edge.
_WIDTH_ROLES = ("obstacle", "exclusion")


def _collect_outlines(drawing: Drawing, layers, warnings: list, role: str) -> list:
    """The outlines of the entities on some layers; each entity used, counted or refused."""
    acc = drawing.accounting
    outlines = []
    for k, item in enumerate(_Walker(drawing, layers, warnings, role)):
        kind = item.entity.dxftype()
        if kind in ANNOTATION_TYPES:
            acc.annotate(role, kind)
            continue
        if kind in SOLID_TYPES:
            acc.refuse(role, item.handle, item.layer, kind, f"a 3D solid or surface is not read: {_FLATTEN}")
            continue
        if kind in ("XLINE", "RAY"):
            acc.refuse(role, item.handle, item.layer, kind, "an infinite construction line has no place or "
                       "extent to check; draw the object's outline instead")
            continue
        if kind not in AREA_TYPES and kind != "POINT":
            acc.refuse(role, item.handle, item.layer, kind, f"dxfturn does not read {kind} entities; "
                       "draw the outline as a closed polyline")
            continue
        try:
            got = _entity_outlines(item, drawing, k, widths=role in _WIDTH_ROLES)
        except Exception as exc:  # noqa: BLE001 - one bad entity must not stop the reading
            acc.refuse(role, item.handle, item.layer, kind, _describe(exc))
            continue
        if not got:
            acc.refuse(role, item.handle, item.layer, kind, "it has no outline")
            continue
        if role not in _POINT_ROLES and all(len(o.points) == 1 and o.area is None for o in got):
            acc.refuse(role, item.handle, item.layer, kind, f"a point has no area to read as {role}; "
                       "draw the outline as a closed polyline")
            continue
        acc.use(role, item.handle)
        outlines += got
    return outlines


def _ring_polygon(points: np.ndarray, label: str, strict: bool, warnings: list):
    """A valid polygon from a closed ring; repairs slips, rejects real self-crossings."""
    pts = np.asarray(points, float)
    # joints of chained pieces repeat a vertex up to round-off: such near-twins make
    # needle slivers that shapely calls self-intersections
    keep = np.concatenate([[True], np.hypot(*np.diff(pts, axis=0).T) > JOIN_EPS])
    pts = pts[keep]
    if len(pts) > 1 and math.hypot(*(pts[0] - pts[-1])) <= JOIN_EPS:
        pts = pts[:-1]
    if len(np.unique(pts, axis=0)) < 3:
        warnings.append(f"the outline {label} has fewer than three distinct vertices and was skipped")
        return None
    x, y = pts[:, 0] - pts[:, 0].mean(), pts[:, 1] - pts[:, 1].mean()
    area = 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)))
    poly = shapely.Polygon(pts)
    if poly.is_valid:
        if poly.area <= 0:
            warnings.append(f"the outline {label} encloses no area and was skipped")
            return None
        return poly
    fixed = shapely.make_valid(poly)
    parts = [g for g in shapely.get_parts(fixed) if isinstance(g, shapely.Polygon)]
    biggest = max((g.area for g in parts), default=0.0)
    parts = [g for g in parts if g.area > 1e-9 * max(biggest, area)]  # round-off slivers
    if not parts:
        warnings.append(f"the outline {label} encloses no area and was skipped")
        return None
    if len(parts) == 1 and area > 0 and abs(parts[0].area - area) <= 0.01 * area:
        warnings.append(f"the outline {label} touched or crossed itself slightly and was repaired")
        return parts[0]
    if strict:
        raise DrawingError(
            f"the outline {label} crosses itself (it falls into {len(parts)} pieces of "
            f"{sum(p.area for p in parts):.4g} m2 against its drawn area {area:.4g} m2); "
            "redraw it as a simple closed polyline (AutoCAD: OVERKILL, or BOUNDARY inside it)"
        )
    warnings.append(f"the outline {label} crosses itself; its {len(parts)} enclosed pieces were used")
    return shapely.union_all(parts) if parts else None


def _even_odd(polys: list, labels: list, warnings: list):
    """Union of polygons with holes by nesting depth (see module docstring)."""
    if not polys:
        return None
    tree = shapely.STRtree(polys)
    outer, inner = tree.query(polys, predicate="covers")
    keep = np.ones(len(polys), dtype=bool)
    covered_by = defaultdict(set)
    for i, j in zip(outer, inner):
        if i != j:
            covered_by[j].add(i)
    for j in range(len(polys)):
        for i in list(covered_by[j]):
            if j in covered_by[i] and i < j and keep[i]:
                # two identical boundaries (a hatch over its own outline): count once
                keep[j] = False
                warnings.append(f"the outline {labels[j]} repeats {labels[i]} and was counted once")
                break
    depth = {j: sum(1 for i in covered_by[j] if keep[i]) for j in range(len(polys)) if keep[j]}
    pieces = []
    for i, d in depth.items():
        if d % 2:
            continue
        holes = [polys[j] for j, dj in depth.items() if dj == d + 1 and i in covered_by[j]]
        pieces.append(polys[i].difference(shapely.union_all(holes)) if holes else polys[i])
    return shapely.union_all(pieces)


def _dxfturn_layer(drawing: Drawing, name: str) -> bool:
    """True for a layer dxfturn made (its description carries dxfturn's mark)."""
    from dxfturn.io.templates import MARK

    try:
        return drawing.doc.layers.get(name).description.startswith(MARK)
    except Exception:  # noqa: BLE001 - a layer without a table entry or description is the designer's
        return False


def _refuse_all(drawing: Drawing, role: str, sources, why: str):
    for o in sources:
        drawing.accounting.refuse(role, o.handle, o.layer, o.dxftype, why)


def _rings_of_layers(drawing: Drawing, layers, strict: bool, warnings: list, role: str):
    """Closed rings on the layers as polygons (open outlines chained and closed), with labels.

    An outline that gives no area is refused (see :class:`Accounting`): on a pavement
    layer an open outline whose ends are over CLOSE_GAP apart, on an exclusion layer
    (an island) any open outline whose ends do not meet within the chaining tolerance,
    since closing an island across a gap would be a guess at its shape.
    """
    outlines = _collect_outlines(drawing, layers, warnings, role)
    closed = [o for o in outlines if o.closed and o.area is None]
    # open lines on dxfturn's own layers are drawn edges (a fillet's new edge beside the
    # piece to pave), never parts of an outline: chaining them would make false rings
    open_ = [o for o in outlines if not o.closed and len(o.points) > 1 and not _dxfturn_layer(drawing, o.layer)]
    for o in outlines:
        if not o.closed and len(o.points) == 1:
            _refuse_all(drawing, role, [o], f"it has no length, so no area to read as {role}")
    rings = [(o.points, f"{o.dxftype} {o.handle} on layer {o.layer}", o.dxftype, [o]) for o in closed]
    if open_:
        starts = np.array([o.points[0] for o in open_])
        ends = np.array([o.points[-1] for o in open_])
        for seq, is_closed, _ in _chain(starts, ends, CHAIN_TOL):
            pts = np.vstack([open_[q].points[::-1] if rev else open_[q].points for q, rev in seq])
            sources = [open_[q] for q, _ in seq]
            names = "-".join(o.handle for o in sources)
            label = f"{sources[0].dxftype if len(seq) == 1 else 'chain'} {names} on layer {sources[0].layer}"
            gap = float(math.hypot(*(pts[0] - pts[-1])))
            if is_closed or gap <= JOIN_EPS:
                rings.append((pts, label, "chain", sources))
            elif gap < CLOSE_GAP and role != "exclusion":
                warnings.append(f"the open outline {label} was closed across its {gap:.3g} m gap")
                rings.append((pts, label, "chain", sources))
            else:
                what = "island" if role == "exclusion" else "outline"
                _refuse_all(drawing, role, sources, f"the open {what} {label} has its ends {gap:.3g} m apart; "
                            "close it in CAD (PEDIT, Close)")
    polys, labels = [], []
    for pts, label, kind, sources in rings:
        # a SOLID or 3DFACE drawn in ring order shows as a bow-tie in CAD too: take
        # the two triangles CAD fills rather than refuse the drawing
        poly = _ring_polygon(pts, label, strict and kind not in ("SOLID", "TRACE", "3DFACE"), warnings)
        if poly is None:
            _refuse_all(drawing, role, sources, f"the outline {label} encloses no area")
            continue
        for part in shapely.get_parts(poly):
            polys.append(part)
            labels.append(label)
    for o in outlines:
        if o.area is None:
            continue
        label = f"{o.dxftype} {o.handle} on layer {o.layer}"
        parts = [g for g in shapely.get_parts(o.area) if isinstance(g, shapely.Polygon) and g.area > 0]
        if not parts:
            _refuse_all(drawing, role, [o], "it has no area in plan (its faces are seen edge-on)")
        for part in parts:
            polys.append(part)
            labels.append(label)
    return polys, labels


def read_pavement(drawing: Drawing, layers, exclusion_layers=()) -> tuple:
    """The paved area of some layers, in local metres.

    Parameters
    ----------
    drawing : Drawing
    layers : list of str
        Pavement layers (closed polylines, hatches, circles, solids, 3D faces, and
        LINE/ARC outlines that chain into closed loops).
    exclusion_layers : list of str
        Layers whose areas are not paved (subtracted from the result).

    Returns
    -------
    (shapely.Polygon or shapely.MultiPolygon, list of str)
        The area and the warnings of the reading.

    Raises
    ------
    DrawingError
        When an outline crosses itself beyond repair (naming its handle), or nothing
        paved is found.
    """
    warnings: list = []
    # each layer's outlines nest among themselves; layers unite (pavement drawn on
    # another layer, e.g. a fillet, never cuts a hole)
    areas = [_even_odd(*_rings_of_layers(drawing, [layer], True, warnings, "pavement"), warnings)
             for layer in layers]
    areas = [a for a in areas if a is not None and not a.is_empty]
    area = shapely.union_all(areas) if areas else None
    if area is None or area.is_empty:
        raise DrawingError(
            f"no closed pavement outline found on layer(s) {', '.join(layers) or '(none given)'}; "
            f"the drawing's layers with most outlines are: {_layer_summary(drawing, AREA_TYPES)}; "
            "give the right one with --pavement-layer"
            + (f" ({'; '.join(warnings[:3])})" if warnings else "")
        )
    exclusion_layers = list(exclusion_layers)
    if exclusion_layers:
        holes, hole_labels = _rings_of_layers(drawing, exclusion_layers, True, warnings, "exclusion")
        cut = _even_odd(holes, hole_labels, warnings)
        if cut is None or cut.is_empty:
            warnings.append(f"no closed outline on the exclusion layer(s) {', '.join(exclusion_layers)}")
        else:
            area = area.difference(cut)
            if area.is_empty:
                raise DrawingError(
                    f"the exclusion layer(s) {', '.join(exclusion_layers)} cover all the pavement of "
                    f"{', '.join(layers)}; check the layer names"
                )
    area = _close_slivers(_polygonal(area), warnings)
    return area, warnings


#: Gaps narrower than this between pavement pieces (and holes that thin) are closed:
#: pieces drawn edge to edge in CAD rarely meet exactly, and a 1 cm sliver between two
#: pieces of pavement is not a pavement edge a tyre must keep clear of.
SLIVER = 0.04


def _close_slivers(area, warnings):
    """Morphological closing by SLIVER/2 (mitred, so corners stay where they are)."""
    closed = _polygonal(area.buffer(SLIVER / 2, join_style="mitre", mitre_limit=10.0)
                        .buffer(-SLIVER / 2, join_style="mitre", mitre_limit=10.0))
    if closed.is_empty:
        return area

    def count(g):
        parts = list(getattr(g, "geoms", [g]))
        return len(parts), sum(len(p.interiors) for p in parts)

    before, after = count(area), count(closed)
    if after != before:
        warnings.append(f"closed gaps narrower than {SLIVER * 100:g} cm between pavement pieces "
                        f"({before[0]} pieces with {before[1]} holes became {after[0]} with {after[1]})")
    return closed


def _polygonal(geom):
    """Only the polygonal parts of a geometry, as Polygon or MultiPolygon."""
    parts = [g for g in shapely.get_parts(geom) if isinstance(g, shapely.Polygon) and not g.is_empty]
    if len(parts) == 1:
        return parts[0]
    return shapely.MultiPolygon(parts)


# --------------------------------------------------------------------------- obstacles


@dataclass
class Obstacle:
    """An object the aircraft must keep clear of.

    Parameters
    ----------
    handle : str
    layer : str
    kind : str
        ``"building"`` for outlines with area (closed outlines, circles, hatches,
        solids, meshes, regions, multilines, wipeouts, polylines drawn with a
        width; a Polygon or MultiPolygon),
        ``"line"`` for open ones (a LineString), ``"point"`` for entities without
        extent (POINT, a zero-length LINE, a one-vertex polyline: a mast, a light).
    geometry : shapely.Geometry
        In local metres.
    dxftype : str
        The entity type it came from.
    heights : numpy.ndarray, optional
        Vertex heights (metres) of 3D entities (3D polylines, meshes), for height
        checks; the plan check uses their projection.
    """

    handle: str
    layer: str
    kind: str
    geometry: object
    dxftype: str = ""
    heights: object = None


def _obstacle_of(o: _Outline, warnings: list) -> Obstacle:
    """One obstacle from one outline; an outline without area is kept as its line or point."""
    label = f"{o.dxftype} {o.handle} on layer {o.layer}"
    if o.area is not None:
        geom = o.area
    elif len(o.points) == 1:
        geom = shapely.Point(o.points[0])
    elif o.closed:
        geom = _ring_polygon(o.points, label, False, [])
        if geom is None:
            # a flat or degenerate outline still stands there: keep its line
            geom = shapely.LineString(np.vstack([o.points, o.points[:1]]))
    else:
        geom = shapely.LineString(o.points)
    if geom.length == 0 and geom.area == 0 and geom.geom_type != "Point":
        geom = shapely.Point(o.points[0]) if len(o.points) else geom
    kind = "point" if geom.geom_type == "Point" else ("building" if geom.area > 0 else "line")
    return Obstacle(o.handle, o.layer, kind, geom, o.dxftype, o.heights)


def read_obstacles(drawing: Drawing, layers) -> list[Obstacle]:
    """Obstacles on some layers, in local metres.

    A layer missing from the drawing is not an error (the result is empty and the
    caller says so). Warnings of the reading are appended to ``drawing.warnings``;
    what became of each entity is in ``drawing.accounting`` (role ``"obstacle"``).

    Parameters
    ----------
    drawing : Drawing
    layers : list of str

    Returns
    -------
    list of Obstacle
        One per entity (per placed entity for block contents), in drawing order.
    """
    warnings: list = []
    outlines = _collect_outlines(drawing, layers, warnings, "obstacle")
    out, hatches = [], defaultdict(list)
    for o in outlines:
        if o.group >= 0:
            hatches[o.group].append(o)
            if len(hatches[o.group]) == 1:
                out.append(o.group)  # placeholder, filled below in drawing order
            continue
        out.append(_obstacle_of(o, warnings))
    for k, ob in enumerate(out):
        if isinstance(ob, Obstacle):
            continue
        group = hatches[ob]
        polys, labels = [], []
        for o in group:
            label = f"{o.dxftype} {o.handle} on layer {o.layer}"
            poly = _ring_polygon(o.points, label, False, warnings)
            if poly is not None:
                polys.append(poly)
                labels.append(label)
        area = _even_odd(polys, labels, warnings)
        if area is None or area.is_empty:
            out[k] = _obstacle_of(_Outline(group[0].points, False, group[0].handle, group[0].layer,
                                           group[0].dxftype), warnings)
        else:
            out[k] = Obstacle(group[0].handle, group[0].layer, "building", _polygonal(area), group[0].dxftype)
    drawing.warnings += warnings
    return out


# --------------------------------------------------------------------------- messages


def _layer_summary(drawing: Drawing, types, limit: int = 10) -> str:
    """The layers holding most entities of some types, for error messages."""
    counts = Counter(_layer_of(e) for e in drawing.doc.modelspace() if e.dxftype() in types)
    if not counts:
        names = drawing.layer_names()
        return ("none hold such entities; layers: " + ", ".join(names[:limit])) if names else "none"
    return ", ".join(f"{name} ({n})" for name, n in counts.most_common(limit))
