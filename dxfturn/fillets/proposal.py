"""Fillet proposals as data: what a method proposes for one curve, and its proof.

:class:`FilletProposal` (with its :class:`Correction`) is what the per-curve design
(:mod:`dxfturn.fillets.curve`) returns and the route design
(:mod:`dxfturn.fillets.route`) completes; :class:`CurveFillets` carries one curve's
proposals and the taxiway width they were built for; :func:`paving` cuts a fill into
the pieces drawn for paving. :data:`METHODS` names the methods, in report order.

Metres, local coordinates; core: no DXF, no click.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import shapely
from shapely.geometry import Polygon

from dxfturn.fillets.proof import MarginResult

if TYPE_CHECKING:
    from collections.abc import Sequence

#: Methods understood by :func:`dxfturn.fillets.curve.propose` and
#: :func:`dxfturn.fillets.calculator.calculate`, in report order.
METHODS = ("icao", "icao-composite", "faa", "exact")


@dataclass
class Correction:
    """The smallest change of a proposal that verifies.

    Attributes
    ----------
    kind : str
        ``"longer tangents"`` or ``"smaller arc radius"``.
    params : dict
        The corrected figures (``r``, ``l_entry``, ``l_exit``, ``scale``), metres.
    edge, fill, added : as in :class:`FilletProposal`
    min_margin : float
    verified : bool
    alternatives : list of dict
        Every option tried: ``kind``, ``added_area`` and its figures.
    pave : list of Polygon
        The corrected fill's pieces to be paved (as ``FilletProposal.pave``), when the
        drawing's pavement was given.
    existing_given : bool
    """

    kind: str
    params: dict
    edge: list
    fill: Polygon
    added: Polygon
    min_margin: float
    verified: bool
    alternatives: list = field(default_factory=list)
    pave: list = field(default_factory=list)
    existing_given: bool = False

    @property
    def added_area(self) -> float:
        return float(self.added.area)

    @property
    def drawn(self) -> list:
        """The corrected fill's pieces to be paved (see ``pave``)."""
        return list(self.pave) if self.existing_given else polygons(self.fill)


@dataclass
class FilletProposal:
    """One fillet proposal for one curve, with its proof.

    Attributes
    ----------
    method : str
        ``icao``, ``icao-composite``, ``faa`` or ``exact``.
    side : str
        ``inner`` (towards the turn centre) or ``outer``.
    edge : list or None
        The new pavement edge from the entry straight to the exit straight:
        :class:`~dxfturn.geom.segments.Line` / :class:`~dxfturn.geom.segments.Arc` segments, or
        (n, 2) polylines; ``None`` when the method gives no edge.
    fill : Polygon
        The fillet's pavement: from its edge to inside the old taxiway.
    pave : list of Polygon
        What is drawn on the method's layer to be paved: the fill (and patches) less the
        existing pavement grown by :data:`PAVE_CLEARANCE`. Drawn this way a piece lies
        clearly outside every existing outline or clearly inside an unpaved island, so
        that CAD island detection (and dxfturn's reader, which nests the outlines of the
        pavement layers) never takes it for a hole; the reader closes the hair gap.
    added : Polygon
        The fill outside the reference taxiway.
    quantities : dict
        The method's numbers (metres, degrees).
    verified : bool or None
        See the module docstring; ``None`` when not proved.
    min_margin : float or None
        Smallest tyre-edge-to-pavement-edge distance the proof found (metres).
    margin_at : MarginResult or None
        Where.
    missing_area : float or None
    correction : Correction or None
    notes : list of str
    patches : list of Polygon
        Exact method: route-level envelope patches serving this curve (part of the
        proposal, drawn and proved with it).
    """

    method: str
    edge: list | None
    fill: Polygon
    added: Polygon
    quantities: dict
    verified: bool | None = None
    min_margin: float | None = None
    margin_at: MarginResult | None = None
    missing_area: float | None = None
    correction: Correction | None = None
    notes: list = field(default_factory=list)
    side: str = "inner"
    patches: list = field(default_factory=list)
    pave: list = field(default_factory=list)
    existing_given: bool = False
    not_applicable: str | None = None

    @property
    def applies(self) -> bool:
        """False when the method is outside its validity here (no geometry, see
        :func:`validity`)."""
        return self.not_applicable is None

    @property
    def added_area(self) -> float:
        return float(self.added.area) + sum(float(p.area) for p in self.patches)

    @property
    def proved(self) -> list:
        """The pavement the proofs add to the existing one: the fill and the patches."""
        return polygons(self.fill, *self.patches)

    @property
    def drawn(self) -> list:
        """The polygons drawn on the method's layer, to be paved (see ``pave``)."""
        return list(self.pave) if self.existing_given else self.proved


def empty_proposal(method: str, quantities: dict, notes: Sequence[str], side: str = "inner",
                   verified: bool | None = None) -> FilletProposal:
    """A proposal with no geometry (the method gives no edge here)."""
    return FilletProposal(method, None, Polygon(), Polygon(), quantities, verified, notes=list(notes), side=side)


def inapplicable(method: str, quantities: dict, notes: Sequence[str], why: str) -> FilletProposal:
    """A handbook method outside its validity: no geometry, and why."""
    prop = empty_proposal(method, quantities, list(notes) + [f"not applicable: {why}"])
    prop.not_applicable = why
    return prop


def polygons(*geoms: shapely.Geometry | None) -> list[Polygon]:
    """Every polygon of ``geoms`` with an area: MultiPolygons and collections exploded
    (nested ones too), so that no piece of a claim is lost on the way to the user."""
    out = []
    for g in geoms:
        if g is None or g.is_empty:
            continue
        for part in shapely.get_parts(g):
            if part.geom_type == "Polygon":
                if part.area > 0:
                    out.append(part)
            elif part.geom_type in ("MultiPolygon", "GeometryCollection"):
                out.extend(polygons(part))
    return out


#: Drawn pavement keeps this far from the existing outlines (metres); see ``pave``.
PAVE_CLEARANCE = 0.005


def paving(fill: shapely.Geometry | None, existing: shapely.Geometry) -> list:
    """The pieces of ``fill`` to draw for paving: outside ``existing`` grown by
    :data:`PAVE_CLEARANCE`, pieces under 1 cm2 left out."""
    if fill is None or fill.is_empty:
        return []
    rest = fill.difference(existing.buffer(PAVE_CLEARANCE, quad_segs=4))
    return [g for g in polygons(rest) if g.area >= 1e-4]


@dataclass
class CurveFillets:
    """The fillet proposals of one curve and the taxiway width they were built for."""

    width: float
    width_source: str
    proposals: list
    note: str = ""
