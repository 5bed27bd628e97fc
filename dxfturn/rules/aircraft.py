"""Aircraft model, TOML aircraft files, the aircraft library and classification.

An :class:`Aircraft` gives every point in the body frame of kinematics.md: origin at
the main gear turn centre U, x forward along the aircraft axis, y to the left, metres.
The datum point (cockpit, pilot's eye) is at ``(d, 0)`` with
``d = cockpit_to_main_gear``; the nose gear at ``(w, 0)`` with
``w = nose_gear_to_main_gear``.

A file needs only ``name``, ``cockpit_to_main_gear`` and ``main_gear_width``; every
other field is either read from the file or estimated here by the documented rules
below, and the estimated field names are listed in :attr:`Aircraft.estimated` so that
reports can say so.

Estimates (``ESTIMATE_RULES`` holds the same text for reports):

- ``nose_gear_to_main_gear`` w = 0.9 d (seed types: w/d from 0.83, A320, to 0.94, A380).
- ``length`` = 2.4 max(d, w) (A320 2.46, B737-800 2.30, B747-400 2.53, A380 2.25).
- ``wingspan`` = 0.95 length (A320 0.95, B737-800 0.87, B747-400 0.92, A380 1.10).
- ``gear``: one leg ``"main"`` at x = 0 with its outer tyre edge at T/2.
- ``outline``: a typical swept-wing jet built from proportions of the seed studies'
  plan templates (A319, B737-800, A380, B747-8), see :func:`estimate_outline`.
- ``tail_height`` and ``main_gear_track`` are not estimated: ``None`` when unknown.

Defaults (``DEFAULT_RULES``): a file without ``max_steering_angle`` gets
:data:`DEFAULT_MAX_STEERING_ANGLE`; the run says so in its warnings.

Every field's provenance is in :attr:`Aircraft.provenance`: ``"source"`` (cited in
``[sources]``), ``"uncited"`` (given in the file without a citation), ``"estimated"``,
``"default"`` or ``"absent"``.

Plausibility is a gate, not a remark: :func:`plausibility_problems` lists what cannot be
true of one aircraft, the loader refuses such a file and :func:`aircraft_for_run`
refuses such an aircraft (see there for what is refused and what is corrected).
"""
from __future__ import annotations

import dataclasses
import difflib
import functools
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

import numpy as np

from dxfturn.rules import standards
from dxfturn.errors import AircraftNotFound, DxfturnError
from dxfturn.values import finite_number

ESTIMATE_RULES = {
    "nose_gear_to_main_gear": "0.9 x cockpit_to_main_gear (seed types 0.83-0.94)",
    "length": "2.4 x max(cockpit_to_main_gear, nose_gear_to_main_gear) (seed types 2.25-2.53)",
    "wingspan": "0.95 x length (seed types 0.87-1.10)",
    "gear": "single main leg at x = 0, outer tyre edge at main_gear_width / 2",
    "outline": "generic swept-wing jet from seed-template proportions (dxfturn.rules.aircraft.estimate_outline)",
    "wingtip": "from the outline",
    "stabiliser_tip": "from the outline",
}

#: Used when a file gives no maximum nose-wheel steering angle (degrees). At or below
#: 32 of the 33 limits cited in the library (NTUA Table 2.1: 65-78; seed turn data:
#: 60-75, and 50 for the A300B-B2's tabulated turn), so a route that passes with the
#: default is within the steering of nearly every cited type; the run reports its use.
DEFAULT_MAX_STEERING_ANGLE = 60.0
#: Most points an aircraft file's half outline may have (a few hundred describe any
#: aircraft to centimetres; millions would only make every check slow).
MAX_OUTLINE_POINTS = 5000

DEFAULT_RULES = {
    "max_steering_angle": f"{DEFAULT_MAX_STEERING_ANGLE:g} deg, dxfturn's default for a type without a cited "
                          "limit (at or below 32 of the 33 limits cited in the library)",
}

#: Narrowest tyre a main gear can have (m): a light aircraft's 4.00-6 is 0.10 m wide.
#: Outer-to-outer width is the track plus at least one tyre width.
MIN_TYRE_WIDTH = 0.10

#: An outline's half-span may differ from half the wingspan by this fraction of the
#: wingspan, and by at least OUTLINE_SPAN_MIN_TOLERANCE metres (rounding of templates).
OUTLINE_SPAN_TOLERANCE = 0.01
OUTLINE_SPAN_MIN_TOLERANCE = 0.10

#: Largest accepted difference (m) between twice the widest gear leg's ``y_outer`` and
#: main_gear_width T: both say where the outer tyre edge is, and the gear margins use
#: the legs while M, the TDG and the handbook formulae use T.
GEAR_WIDTH_TOLERANCE = 0.02

#: Values a file may give in [classification]: ICAO code letters, FAA ADGs, and the FAA
#: TDGs of AC 150/5300-13B plus 13A's group 7 (its fillet table is shipped;
#: shared/reference/standards.md); ``faa_tdg_13a`` keeps a 13A group as the FAA
#: database gives it. Anything else would be looked up in no table.
CLASSIFICATION_VALUES = {
    "icao_code_letter": standards.CODE_LETTERS,
    "icao_code_letter_2013": standards.CODE_LETTERS,
    "faa_adg": standards.ADG_GROUPS,
    "faa_tdg": (*standards.TDG_GROUPS, "7"),
    "faa_tdg_13a": ("1", "2", "3", "4", "5", "6", "7"),
}

#: Fields whose provenance :attr:`Aircraft.provenance` tells.
PROVENANCE_FIELDS = (
    "cockpit_to_main_gear", "main_gear_width", "main_gear_track", "nose_gear_to_main_gear", "wingspan",
    "length", "tail_height", "max_steering_angle", "gear", "outline", "wingtip", "stabiliser_tip",
)

_TOP_KEYS = {
    "name", "main_gear_track", "icao_code", "faa_designator", "manufacturer", "model", "aliases",
    "hand_checked", "units", "cockpit_to_main_gear", "main_gear_width",
    "nose_gear_to_main_gear", "wingspan", "wingspan_basis", "length", "tail_height",
    "max_steering_angle", "gear", "outline", "classification", "sources", "estimated",
    "warnings", "notes", "faa_row", "seed_turn_data",
}
_GEAR_KEYS = {"name", "x", "y_outer", "notes"}
_OUTLINE_KEYS = {"left", "wingtip", "stabiliser_tip", "notes"}


# ------------------------------------------------------------------------------------
# model
# ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class GearLeg:
    """One main gear leg, mirrored left and right of the axis.

    Attributes
    ----------
    name : str
        ``"main"``, ``"wing"``, ``"body"``, ``"centre"``...
    x : float
        Body x of the leg's axle (U is x = 0), metres.
    y_outer : float
        Lateral distance of the leg's outer tyre edge from the axis (>= 0), metres. A
        centre leg has half its own width.
    """

    name: str
    x: float
    y_outer: float


# eq=False: the outline is an array and the dicts are unhashable, so field-wise
# equality and hashing would fail; identity is what callers need.
@dataclass(frozen=True, eq=False)
class Aircraft:
    """An aircraft type in the body frame (origin U, x forward, y left, metres).

    Attributes
    ----------
    name : str
    cockpit_to_main_gear : float
        d: the datum point (cockpit / pilot's eye) is at body ``(d, 0)``.
    main_gear_width : float
        T: outer tyre edge to outer tyre edge, overall.
    nose_gear_to_main_gear : float
        w: nose gear at body ``(w, 0)``; estimated when the file lacks it.
    gear_legs : tuple of GearLeg
    outline : numpy.ndarray
        ``(n, 2)`` closed plan outline of the full aircraft, counter-clockwise, first
        point not repeated. Read-only.
    wingtip, stabiliser_tip : tuple of float
        Left tips ``(x, y > 0)``; the right ones are ``(x, -y)``.
    nose_x, tail_x : float
        Body x of the nose tip and of the tail end.
    wingspan, length, tail_height : float or None
    max_steering_angle : float or None
        Degrees; a file without one gets :data:`DEFAULT_MAX_STEERING_ANGLE` (its
        provenance is then ``"default"``); ``None`` only for aircraft built in code.
    main_gear_track : float or None
        Distance between the left and right main gear leg centrelines, when a file
        gives it; the outer-to-outer width T must exceed it by a tyre at least.
    icao_code, faa_designator, manufacturer : str or None
    aliases : tuple of str
    classification : dict
        FAA-assigned values as given (``faa_adg``, ``faa_tdg``, ``faa_aac``,
        ``icao_wtc``...) plus computed ones (``icao_code_letter`` by the 2018 rule,
        ``icao_code_letter_2013``, ``faa_adg_computed``, ``faa_tdg_computed``,
        ``outer_main_gear_wheel_span``). ``faa_adg_source`` / ``faa_tdg_source`` is
        ``"computed"`` when no FAA value was given.
    sources : dict
        Field name -> citation.
    estimated : tuple of str
        Field names whose values are estimated, not sourced.
    warnings : tuple of str
        Data-quality flags.
    path : str or None
        File it was loaded from.
    provenance : dict
        Field name -> ``"source"``, ``"uncited"``, ``"estimated"``, ``"default"`` or
        ``"absent"`` (see :data:`PROVENANCE_FIELDS`).
    corrections : tuple of str
        What the loader corrected, loudly: the run puts these in its warnings.
    """

    name: str
    cockpit_to_main_gear: float
    main_gear_width: float
    nose_gear_to_main_gear: float
    gear_legs: tuple[GearLeg, ...]
    outline: np.ndarray
    wingtip: tuple[float, float]
    stabiliser_tip: tuple[float, float]
    nose_x: float
    tail_x: float
    wingspan: float | None = None
    length: float | None = None
    tail_height: float | None = None
    max_steering_angle: float | None = None
    icao_code: str | None = None
    faa_designator: str | None = None
    manufacturer: str | None = None
    aliases: tuple[str, ...] = ()
    classification: dict = field(default_factory=dict)
    sources: dict = field(default_factory=dict)
    estimated: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()
    path: str | None = None
    main_gear_track: float | None = None
    provenance: dict = field(default_factory=dict)
    corrections: tuple[str, ...] = ()

    def datum_length(self, guide: str = "cockpit") -> float:
        """Distance from the guided point to U.

        Parameters
        ----------
        guide : {"cockpit", "nose"}
            ``"cockpit"``: cockpit over centerline, d. ``"nose"`` (or
            ``"nose_gear"``): nose gear over centerline, w.
        """
        g = str(guide).strip().lower().replace("-", "_")
        if g == "cockpit":
            return self.cockpit_to_main_gear
        if g in ("nose", "nose_gear"):
            return self.nose_gear_to_main_gear
        raise DxfturnError(f"unknown guide {guide!r}; use 'cockpit' or 'nose'")

    def body_points(self) -> dict[str, tuple[float, float]]:
        """Named body-frame points for tracking.

        Returns
        -------
        dict
            ``cockpit``, ``nose_gear``, ``main_gear_centre``, ``wingtip_left/right``,
            ``stabiliser_left/right``, ``nose``, ``tail`` and per leg
            ``<leg>_outer_left/right``.
        """
        wx, wy = self.wingtip
        sx, sy = self.stabiliser_tip
        pts = {
            "cockpit": (self.cockpit_to_main_gear, 0.0),
            "nose_gear": (self.nose_gear_to_main_gear, 0.0),
            "main_gear_centre": (0.0, 0.0),
            "wingtip_left": (wx, wy),
            "wingtip_right": (wx, -wy),
            "stabiliser_left": (sx, sy),
            "stabiliser_right": (sx, -sy),
            "nose": (self.nose_x, 0.0),
            "tail": (self.tail_x, 0.0),
        }
        for leg in self.gear_legs:
            pts[f"{leg.name}_outer_left"] = (leg.x, leg.y_outer)
            pts[f"{leg.name}_outer_right"] = (leg.x, -leg.y_outer)
        return pts

    @property
    def code(self) -> str:
        """Short identifier: ICAO code, else FAA designator, else file stem or name."""
        if self.icao_code:
            return self.icao_code
        if self.faa_designator:
            return self.faa_designator
        if self.path:
            return Path(self.path).stem
        return self.name

    def is_estimated(self, field_name: str) -> bool:
        """True when ``field_name`` holds an estimate rather than a sourced value."""
        return field_name in self.estimated

    def summary(self) -> dict[str, Any]:
        """Plain-data summary for listings and reports."""
        c = self.classification
        return {
            "code": self.code,
            "name": self.name,
            "manufacturer": self.manufacturer,
            "cockpit_to_main_gear": self.cockpit_to_main_gear,
            "main_gear_width": self.main_gear_width,
            "nose_gear_to_main_gear": self.nose_gear_to_main_gear,
            "wingspan": self.wingspan,
            "length": self.length,
            "max_steering_angle": self.max_steering_angle,
            "main_gear_track": self.main_gear_track,
            "icao_code_letter": c.get("icao_code_letter"),
            "faa_adg": c.get("faa_adg"),
            "faa_tdg": c.get("faa_tdg"),
            "estimated": list(self.estimated),
            "provenance": dict(self.provenance),
            "corrections": list(self.corrections),
            "warnings": list(self.warnings),
            "path": self.path,
        }


# ------------------------------------------------------------------------------------
# classification helpers (plain strings; standards.py has the versions with provenance)
# ------------------------------------------------------------------------------------


def icao_code_letter(wingspan: float | None, omgws: float | None = None, edition: str = "2018") -> str | None:
    """ICAO code letter: ``"2018"`` by wingspan only, ``"2013"`` by the more demanding
    of wingspan and OMGWS. ``None`` when unknown or beyond code F. Metres."""
    return standards.icao_code_letter(wingspan, omgws, edition).value


def faa_adg(wingspan: float | None, tail_height: float | None = None) -> str | None:
    """FAA ADG (``"I"``..``"VI"``) by the more demanding of wingspan and tail height (m)."""
    return standards.faa_adg(wingspan, tail_height).value


def faa_tdg(main_gear_width: float, cockpit_to_main_gear: float) -> str:
    """FAA 13B TDG from MGW and CMG in metres (chart boxes [unverified])."""
    return standards.faa_tdg(main_gear_width, cockpit_to_main_gear).value


# ------------------------------------------------------------------------------------
# estimates
# ------------------------------------------------------------------------------------


def estimate_outline(
    length: float, wingspan: float, nose_x: float
) -> tuple[list[tuple[float, float]], tuple[float, float], tuple[float, float]]:
    """Left half of a generic swept-wing jet outline in the body frame.

    Proportions come from the seed plan templates (A319, B737-800, A380, B747-8 of
    the NTUA study), measured relative to U, the nose tip and the tail end and rounded:
    fuselage half width 0.05 L; wing root leading edge 0.16 L ahead of U, trailing
    edge 0.03 L behind it; leading-edge sweep 32 degrees; tip chord 0.1 of the
    semi-span; stabiliser root 0.145 L ahead of the tail end, tip leading and trailing
    edges 0.05 L and 0.01 L ahead of it, stabiliser semi-span 0.36 of the wing's. The
    wingtip's trailing edge is kept ahead of the stabiliser tip's leading edge (less
    sweep) so that short, wide types (the B-2 flying wing) still get a simple polygon.

    Parameters
    ----------
    length, wingspan : float
        Metres.
    nose_x : float
        Body x of the nose tip; the tail end is at ``nose_x - length``.

    Returns
    -------
    left : list of (x, y)
        From the nose tip to the tail end, both on the axis.
    wingtip, stabiliser_tip : (x, y)
        Left tips: the trailing point of each tip chord, the one farther from the
        main gear axle, which sweeps the wider arc in a turn.
    """
    L = float(length)
    b2 = 0.5 * float(wingspan)
    tail_x = nose_x - L
    fw = min(0.05 * L, 0.4 * b2)
    root_le = 0.16 * L
    root_te = -0.03 * L
    st_root = tail_x + 0.145 * L
    st_y = max(0.36 * b2, fw * 1.5)
    st_le = tail_x + 0.05 * L
    st_te = tail_x + 0.01 * L
    tip_te = max(root_le - math.tan(math.radians(32.0)) * max(b2 - fw, 0.0) - 0.1 * b2, st_le)
    tip_le = tip_te + 0.1 * b2
    left = [
        (nose_x, 0.0),
        (nose_x - 0.13 * L, fw),
        (root_le, fw),
        (tip_le, b2),
        (tip_te, b2),
        (root_te, fw),
        (st_root, fw),
        (st_le, st_y),
        (st_te, st_y),
        (tail_x, 0.0),
    ]
    return left, (tip_te, b2), (st_te, st_y)


def estimated_nose_x(d: float, w: float, length: float) -> float:
    """Body x of the nose tip when no outline is given.

    The nose is 0.07 L ahead of the farther of cockpit and nose gear (A320 and
    B747-400 within 0.3 m, A380 2 m), kept between 0.3 L and 0.7 L ahead of U so that
    the generic outline stays a simple polygon for any proportions.
    """
    return min(max(max(d, w) + 0.07 * length, 0.3 * length), 0.7 * length)


def full_outline(left: Iterable[Iterable[float]]) -> np.ndarray:
    """Mirror a left half (nose to tail) into a closed counter-clockwise outline.

    Points on the axis (y = 0) at either end are not duplicated.
    """
    return _mirrored(left)[0]


def _mirrored(left: Iterable[Iterable[float]]) -> tuple[np.ndarray, list[str]]:
    """:func:`full_outline` and, per vertex, which point of the left half it comes from."""
    pts = [(float(x), float(y)) for x, y in left]
    right = [(x, -y) for x, y in reversed(pts) if y != 0.0]
    labels = [f"outline.left[{i}]" for i in range(len(pts))]
    labels += [f"the mirror of outline.left[{i}]" for i in reversed(range(len(pts))) if pts[i][1] != 0.0]
    # Middle on-axis points would fold the polygon; only the ends may lie on the axis.
    out = np.array(pts + right, dtype=float)
    if _signed_area(out) < 0:
        out = out[::-1].copy()
        labels = labels[::-1]
    return out, labels


def outline_crossing(poly: np.ndarray) -> tuple[int, int] | None:
    """First pair of edges of a closed polygon that cross or touch, else ``None``.

    Edge ``i`` runs from vertex ``i`` to vertex ``i + 1`` (the last back to vertex 0).
    Neighbouring edges share a vertex and do not count; a zero-length edge (a repeated
    vertex) counts as touching its neighbours' neighbours only.
    """
    p = np.asarray(poly, dtype=float)
    n = len(p)
    if n < 4:
        return None
    scale = float(np.max(np.abs(p)))
    eps = 1e-12 * max(scale, 1.0) ** 2
    # every pair of edges at once (an outline has tens of vertices): edge i = a->b,
    # edge j = c->d, for j >= i + 2 and not the closing pair (0, n - 1)
    i, j = np.triu_indices(n, k=2)
    keep = ~((i == 0) & (j == n - 1))
    i, j = i[keep], j[keep]
    a, b, c, d = p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]

    def orient(u, v, w):
        val = (v[:, 0] - u[:, 0]) * (w[:, 1] - u[:, 1]) - (v[:, 1] - u[:, 1]) * (w[:, 0] - u[:, 0])
        return np.where(np.abs(val) <= eps, 0, np.sign(val)).astype(int)

    def on_segment(u, v, w):
        return np.all((np.minimum(u, v) - 1e-12 <= w) & (w <= np.maximum(u, v) + 1e-12), axis=1)

    o1, o2, o3, o4 = orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)
    proper = (o1 != o2) & (o3 != o4) & (o1 != 0) & (o2 != 0) & (o3 != 0) & (o4 != 0)
    touch = (((o1 == 0) & on_segment(a, b, c)) | ((o2 == 0) & on_segment(a, b, d))
             | ((o3 == 0) & on_segment(c, d, a)) | ((o4 == 0) & on_segment(c, d, b)))
    hit = np.flatnonzero(proper | touch)
    # triu_indices runs row by row: the first hit is the loop's first pair
    return (int(i[hit[0]]), int(j[hit[0]])) if len(hit) else None


def _signed_area(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


# ------------------------------------------------------------------------------------
# plausibility: the gate
# ------------------------------------------------------------------------------------


def outline_span_tolerance(wingspan: float) -> float:
    """Largest accepted difference (m) between an outline's half-span and half the wingspan."""
    return max(OUTLINE_SPAN_TOLERANCE * wingspan, OUTLINE_SPAN_MIN_TOLERANCE)


def plausibility_problems(aircraft: Aircraft, vertex_labels: list[str] | None = None) -> list[str]:
    """What cannot be true of one aircraft; each item says how to fix the file.

    Every item is a refusal (see :func:`aircraft_for_run`):

    - main gear width T (outer tyre edge to outer tyre edge) less than the gear track
      plus :data:`MIN_TYRE_WIDTH`: T is then a track, and M, the TDG and every gear
      margin would be computed on a gear narrower than the real one;
    - gear legs whose widest outer tyre edges (2 x ``y_outer``) differ from T by more
      than :data:`GEAR_WIDTH_TOLERANCE`: the gear margins would be checked on one gear
      and M, the TDG and the fillet formulae computed on another;
    - wingspan below T, or length below the cockpit or nose gear distance: one of
      them is wrong (feet for metres, swapped keys) and nothing says which;
    - an outline whose half-span (widest point or wingtip) is more than
      :func:`outline_span_tolerance` from half the wingspan: clearances would be
      computed on a wing of the wrong size;
    - a self-intersecting or self-touching outline, named by its vertices: repairing
      it would guess at the shape.

    Parameters
    ----------
    aircraft : Aircraft
    vertex_labels : list of str, optional
        Names of the outline's vertices for the messages (the loader gives the
        ``outline.left`` indices); default ``outline vertex k``.
    """
    a = aircraft
    T, d, w = a.main_gear_width, a.cockpit_to_main_gear, a.nose_gear_to_main_gear
    out = []
    if a.main_gear_track is not None and T < a.main_gear_track + MIN_TYRE_WIDTH - 1e-9:
        out.append(
            f"main_gear_width {T:.3f} m is not wider than main_gear_track {a.main_gear_track:.3f} m by a tyre "
            f"({MIN_TYRE_WIDTH:g} m at least): it is a gear track, not the outer-to-outer width; set "
            "main_gear_width to the outer tyre edge to outer tyre edge width of the manufacturer's airport "
            "planning document (ACAP) and cite it in [sources]")
    if a.gear_legs:
        widest = max(a.gear_legs, key=lambda leg: leg.y_outer)
        if abs(2 * widest.y_outer - T) > GEAR_WIDTH_TOLERANCE:
            out.append(
                f"the widest gear leg '{widest.name}' has its outer tyre edges {2 * widest.y_outer:.3f} m apart "
                f"(2 x y_outer {widest.y_outer:.3f} m) but main_gear_width is {T:.3f} m: the gear margins would be "
                f"checked on a gear of another width than M and the TDG; set that leg's y_outer to "
                f"main_gear_width / 2 ({0.5 * T:.3f} m) or correct main_gear_width, from the manufacturer's airport "
                "planning document, and cite it in [sources]")
    if a.wingspan is not None and a.wingspan < T:
        out.append(f"wingspan {a.wingspan:g} m is smaller than main_gear_width {T:g} m: one of them is wrong "
                   "(feet for metres? swapped keys?); correct it and cite the source in [sources]")
    if a.length is not None and a.length < max(d, w):
        out.append(f"length {a.length:g} m is shorter than cockpit_to_main_gear {d:g} m or "
                   f"nose_gear_to_main_gear {w:g} m: correct the wrong one from the manufacturer's airport "
                   "planning document and cite it in [sources]")
    if a.wingspan is not None and len(a.outline):
        tol = outline_span_tolerance(a.wingspan)
        for what, half in (("outline's widest point", float(np.max(a.outline[:, 1]))),
                           ("wingtip", abs(a.wingtip[1]))):
            if abs(half - 0.5 * a.wingspan) > tol:
                out.append(f"the {what} is {half:.3f} m from the axis but half the wingspan is "
                           f"{0.5 * a.wingspan:.3f} m (tolerance {tol:.2f} m): clearances would use the wrong "
                           "wing; make the outline's wingtip y half the wingspan, or correct wingspan")
                break
    crossing = outline_crossing(a.outline) if len(a.outline) >= 4 else None
    if crossing is not None:
        n = len(a.outline)
        labels = vertex_labels or [f"{'estimated ' if 'outline' in a.estimated else ''}outline vertex {k}"
                                   for k in range(n)]

        def edge(k):
            k2 = (k + 1) % n
            return (f"{labels[k]} ({a.outline[k][0]:g}, {a.outline[k][1]:g}) to {labels[k2]} "
                    f"({a.outline[k2][0]:g}, {a.outline[k2][1]:g})")

        i, j = crossing
        out.append(f"the outline crosses itself: the edge from {edge(i)} meets the edge from {edge(j)}; "
                   "list outline.left from the nose tip to the tail end along the left side, each point once, "
                   "only the first and last on the axis (y = 0)")
    return out


def _refuse(aircraft: Aircraft, problems: list[str]) -> DxfturnError:
    where = _where(aircraft.path)
    return DxfturnError(f"{where} ({aircraft.code}) is not plausible, so it is not used: "
                        + "; and ".join(problems))


def aircraft_for_run(aircraft) -> tuple[Any, list[str]]:
    """The aircraft a run uses, through the plausibility gate, and the run's notes.

    Refused (:class:`~dxfturn.errors.DxfturnError` naming the file and how to fix it):
    every item of :func:`plausibility_problems`, because each either makes the
    analysis unsafe (a track taken for the gear width, a wing of the wrong size) or
    leaves nothing to say which value is right.

    Corrected, with a loud note in the run's warnings and report:

    - no cited maximum nose-wheel steering angle: :data:`DEFAULT_MAX_STEERING_ANGLE`
      (the loader sets it; an aircraft built in code without one gets it here);
    - a file's outline marked estimated whose half-span disagrees with a sourced
      wingspan: the loader scales the outline's y to the wingspan
      (:attr:`Aircraft.corrections`).

    Parameters
    ----------
    aircraft : str, Path or Aircraft
        A name or file for :func:`find_aircraft`, or an aircraft. Objects that are not
        :class:`Aircraft` (stand-ins in tests) pass unchanged.

    Returns
    -------
    aircraft : Aircraft
    notes : list of str
        For the run's warnings.
    """
    ac = find_aircraft(aircraft) if isinstance(aircraft, (str, Path)) else aircraft
    if not isinstance(ac, Aircraft):
        return ac, []
    problems = plausibility_problems(ac)
    if problems:
        raise _refuse(ac, problems)
    if ac.max_steering_angle is None:
        ac = dataclasses.replace(ac, max_steering_angle=DEFAULT_MAX_STEERING_ANGLE,
                                 provenance={**ac.provenance, "max_steering_angle": "default"},
                                 sources={**ac.sources, "max_steering_angle": _default_source("max_steering_angle")})
    notes = [f"aircraft {ac.code}: {c}" for c in ac.corrections]
    if ac.provenance.get("max_steering_angle") == "default":
        notes.append(f"aircraft {ac.code}: no cited maximum nose-wheel steering angle; the default "
                     f"{ac.max_steering_angle:g} deg is used for the steering check (give max_steering_angle "
                     "with its source in the aircraft file)")
    return ac, notes


def _default_source(field_name: str) -> str:
    return f"default: {DEFAULT_RULES[field_name]}"


# ------------------------------------------------------------------------------------
# loading
# ------------------------------------------------------------------------------------


def _where(path: str | None) -> str:
    return f"aircraft file {path}" if path else "aircraft definition"


#: Magnitudes an aircraft dimension (metres) or angle (degrees) can have at all.
SANE = (1e-3, 1e4)


def _number(data: dict, key: str, where: str, *, required: bool = False, positive: bool = True,
            allow_zero: bool = False, label: str | None = None, high: float | None = None) -> float | None:
    label = label or key
    if key not in data:
        if required:
            raise DxfturnError(f"{where}: required key '{label}' is missing (metres)")
        return None
    value = data[key]
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        raise DxfturnError(f"{where}: '{label}' must be a number (metres or degrees), got {value!r}")
    return finite_number(f"{where}: '{label}'", value, 0.0 if positive else None, allow_zero, high,
                         magnitude=SANE, fix="correct it in the file (metres, angles in degrees)")


def _point(value: Any, where: str, label: str) -> tuple[float, float]:
    if (not isinstance(value, (list, tuple)) or len(value) != 2
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
        raise DxfturnError(f"{where}: '{label}' must be a point [x, y] in metres, got {value!r}")
    x, y = (finite_number(f"{where}: '{label}' {axis}", v, -SANE[1], True, SANE[1],
                          fix="give the point [x, y] in metres in the body frame")
            for axis, v in zip("xy", value))
    return x, y


def _string(data: dict, key: str, where: str) -> str | None:
    if key not in data:
        return None
    value = data[key]
    if not isinstance(value, str):
        raise DxfturnError(f"{where}: '{key}' must be a string, got {value!r}")
    return value.strip() or None


def _strings(data: dict, key: str, where: str) -> tuple[str, ...]:
    value = data.get(key, [])
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise DxfturnError(f"{where}: '{key}' must be a list of strings")
    return tuple(v for v in value)


def _check_keys(data: dict, allowed: set[str], where: str, section: str = "") -> None:
    for key in data:
        if key not in allowed:
            near = difflib.get_close_matches(key, sorted(allowed), n=1)
            hint = f" (did you mean '{near[0]}'?)" if near else ""
            prefix = f"{section}." if section else ""
            raise DxfturnError(
                f"{where}: unknown key '{prefix}{key}'{hint}; allowed keys: {', '.join(sorted(allowed))}"
            )


def _classification(given: dict, where: str) -> dict:
    """The file's [classification] with its code letters and groups checked and upper-cased."""
    cls = dict(given)
    for key, allowed in CLASSIFICATION_VALUES.items():
        if key not in cls:
            continue
        value = cls[key]
        text = str(value).strip().upper() if isinstance(value, (str, int)) and not isinstance(value, bool) else None
        if text not in allowed:
            raise DxfturnError(
                f"{where}: classification.{key} = {value!r} is not one of {', '.join(allowed)}; correct it "
                "(the FAA database or the ICAO code letter of the type) or remove the key to have it computed")
        cls[key] = text
    return cls


def aircraft_from_dict(data: dict, path: str | None = None) -> Aircraft:
    """Build an :class:`Aircraft` from the contents of an aircraft file.

    Parameters
    ----------
    data : dict
        Parsed TOML (see ``aircraft/README.md`` for the schema).
    path : str, optional
        File name, for messages and :attr:`Aircraft.path`.

    Raises
    ------
    DxfturnError
        Naming the file and the key, for a missing required key, a value of the wrong
        type or sign, or an unknown (probably misspelt) key.
    """
    where = _where(path)
    if not isinstance(data, dict):
        raise DxfturnError(f"{where}: expected a TOML table")
    _check_keys(data, _TOP_KEYS, where)
    units = data.get("units", "m")
    if units not in ("m", "metres", "meters"):
        raise DxfturnError(f"{where}: 'units' must be \"m\" (give lengths in metres, angles in degrees), got {units!r}")

    name = _string(data, "name", where)
    if name is None:
        raise DxfturnError(f"{where}: required key 'name' is missing")
    d = _number(data, "cockpit_to_main_gear", where, required=True)
    T = _number(data, "main_gear_width", where, required=True)
    w = _number(data, "nose_gear_to_main_gear", where)
    wingspan = _number(data, "wingspan", where)
    length = _number(data, "length", where)
    tail_height = _number(data, "tail_height", where)
    track = _number(data, "main_gear_track", where)
    steer = _number(data, "max_steering_angle", where, high=90.0)

    sources = data.get("sources", {})
    if not isinstance(sources, dict) or not all(isinstance(v, str) for v in sources.values()):
        raise DxfturnError(f"{where}: [sources] must map field names to citation strings")
    sources = dict(sources)
    estimated = list(_strings(data, "estimated", where))
    warnings = list(_strings(data, "warnings", where))
    corrections: list[str] = []
    defaults: list[str] = []
    given = {k for k in PROVENANCE_FIELDS if k in data}

    def mark(field_name: str) -> None:
        if field_name not in estimated:
            estimated.append(field_name)
        sources.setdefault(field_name, f"estimated: {ESTIMATE_RULES.get(field_name, 'see aircraft/README.md')}")

    if w is None:
        w = 0.9 * d
        mark("nose_gear_to_main_gear")
    if w > d + 1e-9:
        warnings.append(
            f"nose gear ({w:.2f} m) is farther from the main gear than the cockpit ({d:.2f} m): "
            "cockpit behind the nose gear; check cockpit_to_main_gear"
        )

    # gear legs
    gear_data = data.get("gear")
    legs: list[GearLeg] = []
    if gear_data is None:
        legs = [GearLeg("main", 0.0, 0.5 * T)]
        mark("gear")
    else:
        if not isinstance(gear_data, list) or not gear_data:
            raise DxfturnError(f"{where}: 'gear' must be an array of tables [[gear]] with name, x, y_outer")
        seen = set()
        for i, g in enumerate(gear_data):
            gw = f"{where} [[gear]] #{i + 1}"
            if not isinstance(g, dict):
                raise DxfturnError(f"{gw}: expected a table with name, x, y_outer")
            _check_keys(g, _GEAR_KEYS, gw, "gear")
            gname = _string(g, "name", gw) or f"leg{i + 1}"
            if gname in seen:
                raise DxfturnError(f"{gw}: gear leg name '{gname}' used twice")
            seen.add(gname)
            gx = _number(g, "x", gw, required=True, positive=False, label="gear.x")
            gy = _number(g, "y_outer", gw, required=True, allow_zero=True, label="gear.y_outer")
            legs.append(GearLeg(gname, gx, gy))
        mid = 0.5 * (min(leg.x for leg in legs) + max(leg.x for leg in legs))
        if abs(mid) > 0.05:
            warnings.append(
                f"gear legs are centred at x = {mid:.3f} m, not at U (x = 0): U should be the legs' midpoint"
            )

    # outline
    outline_data = data.get("outline")
    if outline_data is not None:
        if not isinstance(outline_data, dict):
            raise DxfturnError(f"{where}: [outline] must be a table with 'left' (and optionally wingtip, stabiliser_tip)")
        _check_keys(outline_data, _OUTLINE_KEYS, where, "outline")
        left_raw = outline_data.get("left")
        if not isinstance(left_raw, list) or len(left_raw) < 3:
            raise DxfturnError(f"{where}: 'outline.left' must list at least 3 points [x, y] from nose tip to tail end")
        if len(left_raw) > MAX_OUTLINE_POINTS:
            raise DxfturnError(f"{where}: 'outline.left' has {len(left_raw)} points; a plan outline needs at most "
                               f"{MAX_OUTLINE_POINTS} (every clearance check walks it): simplify it")
        left = [_point(p, where, f"outline.left[{i}]") for i, p in enumerate(left_raw)]
        if any(y < 0 for _, y in left):
            raise DxfturnError(f"{where}: 'outline.left' is the left half: every y must be >= 0 (y is to the left)")
        xs = [x for x, _ in left]
        nose_x, tail_x = max(xs), min(xs)
        if length is None:
            length = nose_x - tail_x
            mark("length")
            sources["length"] = "estimated: extent of the outline"
        if wingspan is None:
            wingspan = 2 * max(y for _, y in left)
            mark("wingspan")
            sources["wingspan"] = "estimated: twice the outline's largest y"
        if "wingtip" in outline_data:
            wingtip = _point(outline_data["wingtip"], where, "outline.wingtip")
        else:
            ymax = max(y for _, y in left)
            tips = [p for p in left if abs(p[1] - ymax) < 1e-9]
            wingtip = max(tips, key=lambda p: abs(p[0]))
        if "stabiliser_tip" in outline_data:
            stab = _point(outline_data["stabiliser_tip"], where, "outline.stabiliser_tip")
        else:
            rear = [p for p in left if p[0] <= tail_x + 0.3 * (nose_x - tail_x) and p[1] > 0]
            if not rear:
                raise DxfturnError(f"{where}: give 'outline.stabiliser_tip'; no outline point in the rear 30 %")
            ymax = max(p[1] for p in rear)
            stab = max((p for p in rear if abs(p[1] - ymax) < 1e-9), key=lambda p: abs(p[0]))
        half = max(max(y for _, y in left), abs(wingtip[1]))
        if ("outline" in estimated and "wingspan" not in estimated
                and abs(half - 0.5 * wingspan) > outline_span_tolerance(wingspan)):
            # the outline is itself an estimate: the sourced wingspan is the better value
            k = 0.5 * wingspan / half
            left = [(x, y * k) for x, y in left]
            wingtip, stab = (wingtip[0], wingtip[1] * k), (stab[0], stab[1] * k)
            corrections.append(f"the estimated outline's half-span {half:.3f} m disagrees with the wingspan "
                               f"{wingspan:g} m: its y coordinates were scaled by {k:.4f} to the wingspan")
        outline, labels = _mirrored(left)
    else:
        if length is None:
            length = 2.4 * max(d, w)
            mark("length")
        if wingspan is None:
            wingspan = 0.95 * length
            mark("wingspan")
        nose_x = estimated_nose_x(d, w, length)
        left, wingtip, stab = estimate_outline(length, wingspan, nose_x)
        tail_x = nose_x - length
        outline, labels = full_outline(left), None
        for f in ("outline", "wingtip", "stabiliser_tip"):
            mark(f)
    outline.setflags(write=False)
    if d > nose_x + 1e-9:
        warnings.append(f"cockpit (x = {d:.2f} m) lies ahead of the outline's nose (x = {nose_x:.2f} m)")

    # classification: FAA-assigned values as given, plus computed ones
    cls_in = data.get("classification", {})
    if not isinstance(cls_in, dict):
        raise DxfturnError(f"{where}: [classification] must be a table")
    cls = _classification(cls_in, where)
    letter = icao_code_letter(wingspan, T, "2018")
    letter_old = icao_code_letter(wingspan, T, "2013")
    for key, value in (("icao_code_letter", letter), ("icao_code_letter_2013", letter_old)):
        if key in cls and cls[key] != value:
            warnings.append(f"classification.{key} = {cls[key]!r} in the file, {value!r} by the rule")
        cls.setdefault(key, value)
    adg_c = faa_adg(wingspan, tail_height)
    tdg_c = faa_tdg(T, d)
    cls["faa_adg_computed"] = adg_c
    cls["faa_tdg_computed"] = tdg_c
    for key, value in (("faa_adg", adg_c), ("faa_tdg", tdg_c)):
        if key not in cls:
            cls[key] = value
            cls[f"{key}_source"] = "computed"
        else:
            cls.setdefault(f"{key}_source", "faa")
    cls["outer_main_gear_wheel_span"] = T

    if steer is None:
        steer = DEFAULT_MAX_STEERING_ANGLE
        defaults.append("max_steering_angle")
        sources["max_steering_angle"] = _default_source("max_steering_angle")
    values = {"main_gear_track": track, "tail_height": tail_height}

    def provenance(f: str) -> str:
        if f in defaults:
            return "default"
        if f in estimated or sources.get(f, "").startswith("estimated"):
            return "estimated"
        if f in values and values[f] is None:
            return "absent"
        if f in ("wingtip", "stabiliser_tip") and f not in given and f not in sources:
            return provenance("outline")
        if f in given or f in ("wingtip", "stabiliser_tip"):
            return "source" if sources.get(f) else "uncited"
        return "absent"

    aircraft = Aircraft(
        name=name,
        cockpit_to_main_gear=d,
        main_gear_width=T,
        nose_gear_to_main_gear=w,
        gear_legs=tuple(legs),
        outline=outline,
        wingtip=(float(wingtip[0]), float(wingtip[1])),
        stabiliser_tip=(float(stab[0]), float(stab[1])),
        nose_x=float(nose_x),
        tail_x=float(tail_x),
        wingspan=wingspan,
        length=length,
        tail_height=tail_height,
        max_steering_angle=steer,
        icao_code=_string(data, "icao_code", where),
        faa_designator=_string(data, "faa_designator", where),
        manufacturer=_string(data, "manufacturer", where),
        aliases=_strings(data, "aliases", where),
        classification=cls,
        sources=sources,
        estimated=tuple(estimated),
        warnings=tuple(dict.fromkeys(warnings)),
        path=path,
        main_gear_track=track,
        provenance={f: provenance(f) for f in PROVENANCE_FIELDS},
        corrections=tuple(corrections),
    )
    problems = plausibility_problems(aircraft, labels)
    if problems:
        raise _refuse(aircraft, problems)
    return aircraft


def load_aircraft_file(path: str | Path) -> Aircraft:
    """Load an aircraft TOML file.

    Raises
    ------
    DxfturnError
        When the file is missing, is not valid TOML, or fails validation (the message
        names the file and the key).
    """
    p = Path(path)
    try:
        with open(p, "rb") as fh:
            data = tomllib.load(fh)
    except FileNotFoundError:
        raise DxfturnError(f"aircraft file {p} not found") from None
    except tomllib.TOMLDecodeError as exc:
        raise DxfturnError(f"aircraft file {p} is not valid TOML: {exc}") from None
    except UnicodeDecodeError as exc:
        raise DxfturnError(f"aircraft file {p} is not UTF-8 text (byte {exc.start}): save it as UTF-8") from None
    except OSError as exc:
        raise DxfturnError(f"aircraft file {p} cannot be read: {exc}") from None
    return aircraft_from_dict(data, str(p))


# ------------------------------------------------------------------------------------
# library
# ------------------------------------------------------------------------------------


def _norm(text: str) -> str:
    return re.sub(r"[^0-9A-Z]", "", text.upper())


def _library_dir(library: str | Path | None) -> Path:
    if library is not None:
        return Path(library)
    from dxfturn.resources import aircraft_dir

    return aircraft_dir()


@functools.lru_cache(maxsize=8)
def _load_library(folder: str, signature: tuple) -> tuple[Aircraft, ...]:
    # `signature` (file names and mtimes) is only the cache key: an edited file
    # invalidates the cache.
    return tuple(load_aircraft_file(Path(folder) / name) for name, _ in signature)


def library(folder: str | Path | None = None) -> tuple[Aircraft, ...]:
    """All aircraft in the library folder, parsed once and cached.

    Parameters
    ----------
    folder : path, optional
        Library folder; default ``dxfturn.resources.aircraft_dir()``.
    """
    root = _library_dir(folder)
    if not root.is_dir():
        raise DxfturnError(f"aircraft library folder {root} not found")
    files = sorted(root.glob("*.toml"))
    signature = tuple((f.name, f.stat().st_mtime_ns) for f in files)
    return _load_library(str(root.resolve()), signature)


def _keys(ac: Aircraft) -> tuple[list[str], list[str]]:
    """Strong keys (codes, file stem) and weak keys (aliases, name) of an aircraft."""
    strong = [k for k in (ac.icao_code, ac.faa_designator, Path(ac.path).stem if ac.path else None) if k]
    weak = [*ac.aliases, ac.name]
    return strong, weak


def find_aircraft(name_or_path: str | Path, library_dir: str | Path | None = None) -> Aircraft:
    """Find an aircraft by file path or by name in the library.

    Parameters
    ----------
    name_or_path : str or path
        An existing file (or anything ending in ``.toml``) is loaded. Otherwise it is
        matched, case-insensitively, against ICAO codes, FAA designators and file
        stems, then aliases and names, then the same with spaces, hyphens and other
        punctuation ignored. A generic name such as ``B747`` resolves through the
        aliases of the documented default variant (``aircraft/README.md``).
    library_dir : path, optional
        Library folder; default ``dxfturn.resources.aircraft_dir()``.

    Raises
    ------
    AircraftNotFound
        With close matches and a hint to run ``dxfturn aircraft list``.
    DxfturnError
        When a name matches several aircraft equally well.
    """
    text = str(name_or_path).strip()
    p = Path(text)
    if text.lower().endswith(".toml") or (p.exists() and p.is_file()):
        return load_aircraft_file(p)
    if not text:
        raise AircraftNotFound("no aircraft name given; run `dxfturn aircraft list` to see the library")
    lib = library(library_dir)
    up, nk = text.upper(), _norm(text)
    levels: list[list[Aircraft]] = [[], [], []]
    for ac in lib:
        strong, weak = _keys(ac)
        if any(k.upper() == up for k in strong):
            levels[0].append(ac)
        elif any(k.upper() == up for k in weak):
            levels[1].append(ac)
        elif nk and any(_norm(k) == nk for k in strong + weak):
            levels[2].append(ac)
    for found in levels:
        if len(found) == 1:
            return found[0]
        if len(found) > 1:
            names = ", ".join(f"{a.code} ({a.name})" for a in found)
            raise DxfturnError(f"aircraft name {text!r} is ambiguous: it matches {names}; use the ICAO code")
    choices: dict[str, str] = {}
    for ac in lib:
        strong, weak = _keys(ac)
        for k in strong + weak:
            choices.setdefault(k.upper(), k)
    near = difflib.get_close_matches(up, list(choices), n=6, cutoff=0.6)
    hint = f" Did you mean {', '.join(choices[n] for n in near)}?" if near else ""
    raise AircraftNotFound(
        f"no aircraft {text!r} in the library ({len(lib)} types).{hint} "
        "Run `dxfturn aircraft list` to see them, or give the path of an aircraft .toml file."
    )


def list_aircraft(
    filter: str | None = None,
    *,
    code_letter: str | None = None,
    tdg: str | None = None,
    adg: str | None = None,
    library_dir: str | Path | None = None,
) -> list[Aircraft]:
    """Aircraft in the library, optionally filtered, sorted by code.

    Parameters
    ----------
    filter : str, optional
        Case-insensitive substring of the code, FAA designator, name, manufacturer or
        an alias.
    code_letter : str, optional
        ICAO code letter by the 2018 rule (``"E"``).
    tdg, adg : str, optional
        FAA TDG (``"5"``, ``"2A"``) and ADG (``"V"``), FAA-assigned where given.
    library_dir : path, optional
        Library folder; default ``dxfturn.resources.aircraft_dir()``.
    """
    out = []
    sub = filter.strip().lower() if filter else None
    for ac in library(library_dir):
        if sub:
            hay = [ac.icao_code, ac.faa_designator, ac.name, ac.manufacturer, *ac.aliases]
            if not any(sub in h.lower() for h in hay if h):
                continue
        c = ac.classification
        if code_letter and str(c.get("icao_code_letter") or "").upper() != code_letter.strip().upper():
            continue
        if tdg and str(c.get("faa_tdg") or "").upper() != tdg.strip().upper():
            continue
        if adg and str(c.get("faa_adg") or "").upper() != adg.strip().upper():
            continue
        out.append(ac)
    return sorted(out, key=lambda a: a.code)
