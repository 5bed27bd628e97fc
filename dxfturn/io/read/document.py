"""Opening a drawing: the file (damaged ones recovered), its units and its local origin.

:func:`open_drawing` reads the file (recovering a damaged one when ezdxf can), settles
the units and chooses a first local origin; :class:`Drawing` maps drawing coordinates to
local metres and back. Decisions, with the reasons:

* **Units.** ``units=`` wins, then ``$INSUNITS``. A drawing without units (code 0 or
  no header variable, which is what many exported and old R12 files are) is read as
  metres with a warning naming the assumption and ``--units``; ``require_units=True``
  turns that into a :class:`DrawingError` for callers that must not guess. When the
  drawing's own header hints at imperial units (``$MEASUREMENT`` 0, or ``$LUNITS`` 3 or
  4: engineering or architectural feet and inches), the metres assumed make the run
  incomplete: every length may be 3.28 (feet) or 39.4 (inches) times off.
* **Origin.** The median of the centres of the analysed entities
  (:func:`dxfturn.io.read.walk.focus`, on the layers of the roles in use;
  :func:`open_drawing` starts from all of modelspace), so that one stray entity far
  away moves nothing; each coordinate rounded to a whole 1000 drawing units when its
  size exceeds 1e4 and 0 otherwise, so local coordinates stay below about 1e4 units; a
  double then resolves better than 1e-12 of them, while map-grid coordinates (1e5 to
  1e7 m) would resolve only 1e-9 to 1e-10 m. All geometry (bulge arcs, arc centres,
  curve samples) is computed after the shift, in local metres.
* **Earthly coordinates.** A coordinate that is NaN, infinite or beyond
  ABSURD_COORDINATE refuses its entity (:func:`check_coordinates`).
"""
from __future__ import annotations

import math
import re
import warnings as pywarnings
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Iterator

import numpy as np

import ezdxf
from ezdxf import bbox as ezbbox
from ezdxf import recover as ezrecover

from dxfturn.errors import DrawingError
from dxfturn.io.read import structure
from dxfturn.io.read.accounting import GEOMETRIC_TYPES, Accounting, Refused, describe
from dxfturn.units import UNITS, parse_units, unit_for_code

if TYPE_CHECKING:
    from collections.abc import Callable, Iterable, Sequence
    from ezdxf.entities import DXFEntity

#: A coordinate farther than this from the map grid's origin cannot be a place on the
#: Earth in any projection (metres): such an entity is refused, not read.
ABSURD_COORDINATE = 1.0e8

_REEXPORT = "re-export the drawing as DXF from your CAD program (AutoCAD: SAVEAS, type DXF R2013)"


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
    xref_docs: dict = field(default_factory=dict, repr=False, compare=False)   # xrefs.load's, per file
    #: id -> (entity, centre or None) of the entities whose box was measured (entity_centres)
    centres: dict = field(default_factory=dict, repr=False, compare=False)

    def to_local(self, xy: np.ndarray | Sequence[Sequence[float]]) -> np.ndarray:
        """Drawing coordinates (..., 2 or 3) to local metres (..., 2).

        Raises
        ------
        Refused
            For a NaN or infinite coordinate, or one beyond any place on the Earth.
        """
        xy = np.asarray(xy, dtype=float)[..., :2]
        check_coordinates(xy, self.metres_per_unit)
        return (xy - np.asarray(self.origin, float)) * self.metres_per_unit

    def to_drawing(self, xy: np.ndarray | Sequence[Sequence[float]]) -> np.ndarray:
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
            used = {layer_of(e).upper(): layer_of(e) for e in self.doc.modelspace()}
            for block in self.doc.blocks:
                used.update({layer_of(e).upper(): layer_of(e) for e in block})
            self._used = used
        return self._used


def layer_of(entity: DXFEntity) -> str:
    """An entity's layer; ``"0"`` for one that has none (a table record left in ENTITIES
    by damage)."""
    try:
        return str(entity.dxf.get("layer", "0"))
    except Exception:  # noqa: BLE001 - ezdxf raises for entities without the attribute
        return "0"


def check_coordinates(xy: np.ndarray, metres_per_unit: float = 1.0) -> None:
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


def open_drawing(path: str | Path, units: str | None = None, require_units: bool = False,
                 progress: Callable[[str], None] | None = None) -> Drawing:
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
        hint, said = _imperial_hint(doc.header)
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
            incomplete.append(f"units unknown and assumed metres although {said}: "
                              "give --units in or --units ft (or --units m) to check this drawing")

    drawing = Drawing(doc=doc, path=path, units=unit.name, metres_per_unit=unit.metres,
                      origin=(0.0, 0.0), recovered=recovered, warnings=warnings,
                      insunits=own.code, incomplete=incomplete)
    # a first origin from a sample of modelspace; focus() sets it from the analysed layers
    every = [e for e in doc.modelspace() if e.dxftype() in GEOMETRIC_TYPES]
    drawing.origin = choose_origin(drawing, every[::max(1, len(every) // 5000)])
    return drawing


#: ``$LUNITS`` codes that display lengths in feet and inches (engineering 3,
#: architectural 4): a drawing set so is drawn in inches as surely as an imperial
#: ``$MEASUREMENT`` says feet or inches.
IMPERIAL_LUNITS = {3: "engineering", 4: "architectural"}


def _imperial_hint(header: object) -> tuple[str, str]:
    """The drawing's own hint that it is imperial, for a drawing without units.

    Returns
    -------
    (str, str)
        The text added to the units warning (``""`` when there is no hint) and the
        hint as the incomplete reason names it.
    """
    lunits = header.get("$LUNITS", 2)
    if lunits in IMPERIAL_LUNITS:
        name = IMPERIAL_LUNITS[lunits]
        said = f"$LUNITS {lunits} ({name}, feet and inches) says imperial"
        return f" (its $LUNITS {lunits} shows lengths as {name} feet and inches, so inches are likely)", said
    if header.get("$MEASUREMENT", 1) == 0:
        return " (its $MEASUREMENT says imperial, so feet are likely)", "$MEASUREMENT says imperial"
    return "", ""


def _units_text(code: int | None) -> str:
    if code in (0, None):
        return "0, unitless" if code == 0 else "missing"
    return f"{code}, which is no unit code (0 to 24)"


#: Files larger than this get a progress line before ezdxf reads them (bytes).
LARGE_FILE = 20_000_000


def _read_document(path: Path, progress: Callable[[str], None] | None = None):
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
            data = fh.read()
        head, tail = data[:32], data[-256:]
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
    # damage the strict reader accepts without a word (a second ENTITIES section, tags
    # outside any section): found first, then read in recover mode and said
    defects = structure.damage(path, data)
    del data
    first: BaseException | None = None
    if not defects:
        try:
            return ezdxf.readfile(path), False, [], []
        except Exception as exc:  # noqa: BLE001 - any failure of the strict reader: try recover
            first = exc
    try:
        doc, auditor = ezrecover.readfile(path)
    except Exception as exc:  # noqa: BLE001 - unrecoverable: tell the user what to do
        why = describe(first) if first is not None else "its sections are damaged: " + "; ".join(defects)
        raise DrawingError(
            f"{path} is not a readable DXF file{_where(path, first)} ({why}; recovery failed too: "
            f"{describe(exc)}); {_REEXPORT}"
        ) from None
    if len(doc.modelspace()) == 0 and isinstance(first, OSError):
        # recover accepts any text; an empty result of a file ezdxf did not
        # recognise as DXF means it is something else
        raise DrawingError(f"{path} is not a DXF file ({describe(first)}); {_REEXPORT}")
    fixes, errors = len(auditor.fixes), len(auditor.errors)
    if truncated:
        more = f"; its sections are damaged too: {'; '.join(defects)}" if defects else ""
        what = (f"{path.name} was damaged and was recovered: it is truncated (it ends without the EOF marker "
                f"of a complete DXF file), so whatever followed the cut is missing{more}; save or copy the drawing "
                "again")
        return doc, True, [what], [what]
    if first is None:
        what = (f"{path.name} is damaged: {'; '.join(defects)}; it was recovered (read in ezdxf's recover mode, "
                "which reads every copy of a section given twice and drops what lies outside the sections): check "
                "the result, or save the drawing again from CAD")
        # the strict reader would have lost entities without a word: no check is complete
        return doc, True, [what], [what]
    repairs = (f"ezdxf's recovery repaired {fixes} and dropped {errors} record(s)" if fixes or errors else
               "ezdxf's recovery reported no repair, so whatever was damaged may simply be missing")
    what = (f"{path.name} was damaged{_where(path, first)} and was recovered: {describe(first)}; {repairs}; "
            "check the result, or save the drawing again from CAD")
    # the strict reader failed: part of the drawing may be lost, so no check is complete
    return doc, True, [what], [what]


def _where(path: Path, exc: BaseException | None) -> str:
    """`` in the ENTITIES section, near line N`` for an error that names a line, else ``""``."""
    if exc is None:
        return ""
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


def entity_centres(entities: Iterable[DXFEntity], metres_per_unit: float,
                   known: dict | None = None) -> Iterator[tuple[object, np.ndarray]]:
    """(entity, centre) of the entities with a finite, earthly bounding box.

    ``known`` (:attr:`Drawing.centres`) keeps each entity's centre once measured: the
    first origin and :func:`dxfturn.io.read.walk.focus` measure the same entities. It
    holds the entity itself, so that its ``id`` is never another's while it is kept.
    """
    for e in entities:
        got = None if known is None else known.get(id(e))
        if got is not None and got[0] is e:
            c = got[1]
        else:
            c = _centre(e)
            if known is not None:
                known[id(e)] = (e, c)
        if c is not None and float(np.max(np.abs(c))) * metres_per_unit <= ABSURD_COORDINATE:
            yield e, c.copy()


def _centre(e: DXFEntity) -> np.ndarray | None:
    """The centre of an entity's bounding box (ezdxf's, fast), None without a finite one."""
    c = _vertex_centre(e)
    if c is None:
        c = _box_centre(e)
    return c if c is not None and np.all(np.isfinite(c)) else None


def _box_centre(e: DXFEntity) -> np.ndarray | None:
    """The centre of ezdxf's fast bounding box of ``e``, None when it has none."""
    try:
        # absurd values (a bulge of 1e300) overflow inside ezdxf: their readers refuse them
        with pywarnings.catch_warnings(), np.errstate(all="ignore"):
            pywarnings.simplefilter("ignore", RuntimeWarning)
            box = ezbbox.extents([e], fast=True)
    except Exception:  # noqa: BLE001 - a broken entity is refused by its reader
        return None
    if not box.has_data:
        return None
    return np.array([(box.extmin.x + box.extmax.x) / 2, (box.extmin.y + box.extmax.y) / 2])


def _vertex_centre(e: DXFEntity) -> np.ndarray | None:
    """ezdxf's box centre of a plain LWPOLYLINE (no bulge, no width, in the world's plane),
    from its vertices: the same numbers (every such polyline of the shared drawings, in
    tests) at a tenth of the time. None for any other entity."""
    if e.dxftype() != "LWPOLYLINE":
        return None
    try:
        if tuple(e.dxf.extrusion) != (0.0, 0.0, 1.0) or e.dxf.const_width:
            return None
        pts = np.array(e.get_points("xyseb"), float).reshape(-1, 5)
    except Exception:  # noqa: BLE001 - ezdxf's own path decides
        return None
    if len(pts) == 0 or np.any(pts[:, 2:] != 0.0):
        return None
    return (pts[:, :2].min(axis=0) + pts[:, :2].max(axis=0)) / 2


def choose_origin(drawing: Drawing, entities: Iterable[DXFEntity]) -> tuple:
    """The median of the entities' centres, rounded (see module docstring).

    A median, not the centre of the extents: one stray entity far away must not move
    the origin away from everything else.
    """
    centres = [c for _, c in entity_centres(entities, drawing.metres_per_unit, drawing.centres)]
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


def layer_summary(drawing: Drawing, types: Iterable[str], limit: int = 10) -> str:
    """The layers holding most entities of some types, for error messages."""
    counts = Counter(layer_of(e) for e in drawing.doc.modelspace() if e.dxftype() in types)
    if not counts:
        names = drawing.layer_names()
        return ("none hold such entities; layers: " + ", ".join(names[:limit])) if names else "none"
    return ", ".join(f"{name} ({n})" for name, n in counts.most_common(limit))
