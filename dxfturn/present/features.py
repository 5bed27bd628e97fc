"""What dxfturn draws, as plain data: the bridge from the core to the DXF writer.

The analysis turns tracks, envelopes, violations and fillets into :class:`Feature`
objects in local metres; :mod:`dxfturn.io.write` converts them to drawing units and
entities. Keeping this layer free of ezdxf makes what is drawn testable without a
drawing.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
import shapely

from dxfturn.fillets.proposal import polygons
from dxfturn.geom.arcfit import ArcPath


@dataclass
class Feature:
    """One thing to draw.

    Attributes
    ----------
    key : str
        Layer template key (e.g. ``"wingtip"``).
    kind : str
        ``polyline`` (points), ``polygon`` (shapely geometry, drawn as closed
        polylines and optionally hatched; ``outline=False`` leaves the hatch alone,
        its boundary being the outline), ``edge`` (``geometry`` is a list of
        :class:`~dxfturn.geom.segments.Line` / :class:`~dxfturn.geom.segments.Arc` segments or
        (n, 2) polylines, see :attr:`dxfturn.fillets.proposal.FilletProposal.edge`),
        ``text``, ``insert`` (block reference), ``circle``, ``point``.
    points : array (n, 2), optional
        Local metres; for ``text``/``insert``/``circle``/``point`` the first point is
        the position.
    geometry : shapely geometry, optional
        For ``polygon``.
    anchor : array (2,), optional
        For a ``text``: the spot it labels. Such labels are placed by
        :func:`dxfturn.present.annotation.place_labels` (``points`` then holds the top-left
        corner of the text block) and get a leader to their spot.
    pave : bool
        A ``polygon`` that is pavement to be paved (a fillet's, a correction's). The
        writer draws a layer's pieces disjoint (:func:`disjoint_pieces`): pieces drawn
        over each other on one layer would nest, and nesting makes holes.
    severity : {"violation", "warning", "pass"} or None
        What a check found, for what shows it (a violation's stretch, marker, label and
        leader; a route's verdict line): the layer template gives each severity its
        colour (:meth:`dxfturn.io.templates.LayerStyle.color_for`). None draws in the
        layer's colour. A feature carries no colour of its own.
    role : str
        The movement role of the route it is drawn for (:attr:`dxfturn.model.Route.role`):
        with the direction it picks the layer of a key whose name has ``{role}``.
    arcs : ArcPath or tuple, optional
        A ``polyline``'s lines and arcs fitted to its exact samples within the run's
        chord tolerance (:func:`dxfturn.geom.arcfit.fit_arcs`); for a ``polygon``, per
        polygon its rings' (exterior, then holes: :func:`dxfturn.geom.arcfit.ring_arcs`).
        The drawing writes these (polylines and hatch paths with bulges); whatever only
        plots the feature may use ``points`` and ``geometry``, thinned to the same tolerance.
    share : bool
        A movement's track (exact samples), swept envelope (closed, not thinned) or
        snapshot, which may share its layer's ink with other movements':
        :func:`dxfturn.present.ink.drawn_once` draws what they share once, and thins and
        fits what is left.
    """

    key: str
    kind: str
    aircraft: str
    direction: str = "FWD"
    points: np.ndarray | None = None
    geometry: object = None
    closed: bool = False
    hatch: bool = False
    text: str = ""
    height: float = 1.0          # metres
    rotation: float = 0.0        # radians
    radius: float = 0.0          # metres
    block: str = ""
    severity: str | None = None
    name: str = ""               # what it is, for the designer (stored as XDATA-free comment)
    anchor: np.ndarray | None = None
    outline: bool = True         # a hatched polygon also gets its rings as closed polylines
    pave: bool = False           # a piece to be paved: a layer's pieces are drawn disjoint
    role: str = "taxi"           # the route's movement role (taxi, push-back, ...)
    arcs: ArcPath | tuple | None = None  # lines and arcs, for the drawing
    share: bool = False          # shares its layer's ink with other movements' (present.ink)

    @property
    def layer_id(self) -> tuple:
        """What picks the output layer: template key, aircraft, direction, role."""
        return self.key, self.aircraft, self.direction, self.role


@dataclass
class BlockDef:
    """A block to define: named primitives in metres, base point at the origin.

    The colours (ACI) are the symbol template's (``templates/symbol.toml``).
    """

    name: str
    polylines: list = field(default_factory=list)   # (points (n,2), closed, color)
    circles: list = field(default_factory=list)     # (centre, radius, color)


def disjoint_pieces(features: list[Feature]) -> list[Feature]:
    """``features`` with the pieces to be paved (``pave``) of each layer made disjoint.

    Pieces of one layer that overlap or touch (claims of several routes over one
    curve) become the parts of their union, each drawn as the first of them was;
    everything else is kept as it is, in order. Paving the union paves every claim.
    """
    groups: dict = {}
    for f in features:
        if f.pave and f.kind == "polygon":
            groups.setdefault(f.layer_id, []).append(f)
    out = [f for f in features if not (f.pave and f.kind == "polygon")]
    for group in groups.values():
        parts = polygons(shapely.union_all([f.geometry for f in group]))
        if len(parts) == len(group):
            out += group
        else:
            out += [replace(group[0], geometry=g) for g in parts]
    return out
