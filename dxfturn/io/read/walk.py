"""The entity walk: the entities on some layers, from modelspace and block references.

Entities inside block references (INSERT, nested, MINSERT arrays) are read at their
inserted position; entities on layer ``0`` inside a block take the layer of the
INSERT that places them, as CAD programs display them. Such an entity's handle is
written as the path of handles ``"<INSERT>:<entity>"`` (``"<INSERT>#k:<entity>"`` for
the k-th copy of a MINSERT array, nested inserts add more ``:`` parts).

An external reference (xref) on a role layer is read like a block from its DXF file
beside the drawing, or refused (:mod:`~dxfturn.io.read.xrefs`). What CAD does not show
in modelspace (frozen or off layers, invisible entities, paper space) is listed with
what was done (:mod:`~dxfturn.io.read.hidden`).

:func:`focus` sets the drawing's local origin from the entities the walk finds on the
analysed layers and reports the ones far from the rest.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Iterator

import numpy as np

from ezdxf.math import Matrix44
from ezdxf.math.transformtools import OCSTransform

from dxfturn.errors import DrawingError
from dxfturn.io.read import hidden, xrefs
from dxfturn.io.read.accounting import ANNOTATION_TYPES, describe
from dxfturn.io.read.document import Drawing, choose_origin, entity_centres, layer_of

if TYPE_CHECKING:
    from collections.abc import Callable, Iterable
    from ezdxf.entities import DXFEntity, Insert

#: Block nesting deeper than this is taken as a cycle in the block definitions.
MAX_BLOCK_DEPTH = 16

#: An analysed entity farther than this from the origin of the analysed layers is
#: reported (metres): it is usually a stray or a mis-scaled copy.
FAR_AWAY = 50_000.0


@dataclass
class Item:
    """One entity the walk found on a wanted layer (or claimed for its role)."""

    entity: object      # an ezdxf entity in WCS position (virtual when from a block)
    layer: str          # effective layer (layer 0 in a block takes the INSERT's)
    handle: str         # handle, or handle path for block contents
    order: int          # drawing order


#: Roles that take the content of an INSERT on their layer whatever layer it is drawn
#: on: more obstacle or more island is the safe side. Pavement and centerlines are not
#: guessed: such content is refused (see :class:`Walker`).
_CLAIMING_ROLES = ("obstacle", "exclusion")

#: Roles that read a wide polyline as the area it covers (a wall, an island drawn as
#: a thick line). A pavement outline's width is a drawing style: its centre line is
#: the edge.
WIDTH_ROLES = ("obstacle", "exclusion")


class Walker:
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

    def __init__(self, drawing: Drawing, layers: Iterable[str], warnings: list, role: str | None = None) -> None:
        self.doc = drawing.doc
        self.drawing = drawing
        self.wanted = {str(name).lower() for name in layers}
        self.warnings = warnings
        self.role = role
        self.acc = drawing.accounting
        self.others = set(drawing.analysed_layers) - self.wanted
        self._block_layers: dict[str, set] = {}
        self._order = 0
        self._shown = hidden.layer_states(self.doc) if role is not None else {}
        self._outer: list[str] = []      # why the block references being expanded are not shown

    def __iter__(self) -> Iterator[Item]:
        for entity in self.doc.modelspace():
            yield from self._visit(entity, layer_of(entity), self._handle(entity), 0, None)
        if self.role is not None:
            self._list_paper_space()

    def _list_paper_space(self) -> None:
        """List the entities on this role's layers in paper-space layouts: not read (see
        :mod:`dxfturn.io.read.hidden`); a block reference there when its block holds any."""
        for layout in self.doc.layouts:
            if layout.is_modelspace:
                continue
            for entity in layout:
                kind, layer = entity.dxftype(), layer_of(entity)
                if kind in ANNOTATION_TYPES:
                    continue
                wanted = layer.lower() in self.wanted
                if kind == "INSERT" and not wanted:
                    inside = self._layers_in_block(entity.dxf.get("name", ""), set())
                    wanted = bool(inside & self.wanted)
                if wanted:
                    self.acc.list_entity(self.role, self._handle(entity), layer, kind,
                                         f"in paper-space layout {layout.name!r}", hidden.NOT_READ)

    def _item(self, entity: DXFEntity, layer: str, handle: str, drawn_on: str | None = None) -> Item:
        """The walk's item, the entity listed when CAD does not show it (it is read all the same);
        ``drawn_on``: the layer it is drawn on inside a block, when it is read on another."""
        if self.role is not None:
            # an entity that takes its block reference's layer is hidden by that layer
            # once: the reference's listing already says so
            own = [w for w in hidden.states(entity, layer, self._shown)
                   if not any(o.endswith(f", {w}") for o in self._outer)]
            why = own + self._outer
            if drawn_on is not None:
                why += [w for w in hidden.states(entity, drawn_on, self._shown) if w.startswith("on layer")]
            for state in dict.fromkeys(why):
                self.acc.list_entity(self.role, handle, layer, entity.dxftype(), state, hidden.READ)
        return Item(entity, layer, handle, self._order)

    @staticmethod
    def _handle(entity: DXFEntity) -> str:
        handle = entity.dxf.get("handle")
        if handle:
            return str(handle)
        source = entity.source_of_copy
        return str(source.dxf.get("handle", "?")) if source is not None else "?"

    def refuse(self, handle: str, layer: str, dxftype: str, why: str) -> None:
        if self.role is not None:
            self.acc.refuse(self.role, handle, layer, dxftype, why)

    def _visit(self, entity: DXFEntity, layer: str, handle: str, depth: int, claim: str | None) -> Iterator[Item]:
        if entity.dxftype() == "INSERT":
            yield from self._expand(entity, layer, handle, depth, claim)
            return
        self._order += 1
        if layer.lower() in self.wanted:
            yield self._item(entity, layer, handle)
        elif claim is not None and entity.dxftype() not in ANNOTATION_TYPES and layer.lower() not in self.others:
            # content on a layer of another role is that role's: only the rest is claimed
            if self.role in _CLAIMING_ROLES:
                self.acc.notes.append((self.role, f"{entity.dxftype()} {handle} on layer {layer} inside the block "
                                                  f"reference on layer {claim} was read as {self.role} with it"))
                yield self._item(entity, claim, handle, drawn_on=layer)
            else:
                self.refuse(handle, claim, entity.dxftype(),
                            f"it is drawn on layer {layer} inside a block reference on layer {claim}; put it on "
                            f"layer 0 or {claim} inside the block, or name {layer} as a {self.role} layer too")

    def _expand(self, insert: Insert, layer: str, handle: str, depth: int, claim: str | None) -> Iterator[Item]:
        name = insert.dxf.get("name", "")
        inside = self._layers_in_block(name, set())
        own = layer.lower() in self.wanted
        if claim is None and own:
            claim = layer
        if claim is None and is_xref(self.doc, name) and self._names_xref_layer(name):
            yield from self._xref(insert, name, handle, depth, None)    # its layers named as CAD shows them
            return
        if claim is None and not (inside & self.wanted):
            if self.role is not None and layer.lower() not in self.drawing.analysed_layers and is_xref(self.doc, name):
                say = (f"xref {name!r} (block reference {handle} on layer {layer}) was not read: it is on no layer "
                       "dxfturn reads; insert it on an obstacle, pavement or other role layer to have it read")
                if say not in self.drawing.warnings:
                    self.drawing.warnings.append(say)
            return  # nothing of interest in this block: do not transform its contents
        if claim is not None and is_xref(self.doc, name):
            yield from self._xref(insert, name, handle, depth, claim)
            return
        if depth >= MAX_BLOCK_DEPTH:
            self.refuse(handle, layer, "INSERT",
                        f"block {name!r} is nested more than {MAX_BLOCK_DEPTH} deep (a block that contains "
                        "itself, usually); its contents were not read: fix the block definitions")
            self.warnings.append(f"block reference {handle} is nested more than {MAX_BLOCK_DEPTH} deep; "
                                 "its contents were not read")
            return

        def skipped(entity: DXFEntity, reason: str) -> None:
            sub_layer = layer_of(entity)
            sub_layer = layer if sub_layer == "0" else sub_layer
            if sub_layer.lower() in self.wanted or claim is not None:
                self.refuse(f"{handle}:{self._handle(entity)}", sub_layer, entity.dxftype(),
                            f"it cannot be placed by block reference {handle} ({reason}); explode the block")

        outer = [f"inside block reference {handle}, {why}" for why in hidden.states(insert, layer, self._shown)]
        self._outer += outer
        try:
            copies = list(insert.multi_insert()) if insert.mcount > 1 else [insert]
            for k, ins in enumerate(copies):
                prefix = handle if len(copies) == 1 else f"{handle}#{k + 1}"
                if self.role in WIDTH_ROLES:
                    self._refuse_unscalable_widths(ins, prefix, layer, claim)
                for sub in ins.virtual_entities(skipped_entity_callback=skipped):
                    sub_layer = layer_of(sub)
                    if sub_layer == "0":
                        sub_layer = layer
                    yield from self._visit(sub, sub_layer, f"{prefix}:{self._handle(sub)}", depth + 1, claim)
        except Exception as exc:  # noqa: BLE001 - damaged block definitions are common
            self.refuse(handle, layer, "INSERT", f"block {name!r} could not be read ({describe(exc)}); "
                        "fix or explode the block")
            self.warnings.append(f"block reference {handle} ({name!r}) could not be read: {describe(exc)}")
        finally:
            del self._outer[len(self._outer) - len(outer):]

    def _names_xref_layer(self, name: str) -> bool:
        """Whether a layer of this role is named ``NAME|LAYER``, as CAD lists an xref's layers."""
        prefix = f"{name.lower()}|"
        return any(w.startswith(prefix) for w in self.wanted)

    def _xref_layer(self, name: str, own: str, claim: str | None) -> str:
        """The layer an xref's entity is read on: the reference's for layer 0, else
        ``NAME|LAYER`` (as CAD lists it) when a role names it that way, else its own name."""
        if own == "0":
            return claim or own
        qualified = f"{name}|{own}"
        return qualified if qualified.lower() in self.wanted | self.others else own

    def _xref(self, insert: Insert, name: str, handle: str, depth: int, claim: str | None) -> Iterator[Item]:
        """An external reference on a role layer: its file read like a block when it lies
        beside the drawing (:mod:`dxfturn.io.read.xrefs`), refused otherwise.

        The block of an xref holds nothing in this drawing, so walked like a block it
        would be read as nothing at all: an obstacle in it would pass unseen.
        """
        written = xref_path(self.doc, name)
        found = xrefs.beside(self.drawing, written)
        on = claim or layer_of(insert)
        try:
            if found is None:
                raise DrawingError("it is not found beside the drawing")
            if depth >= MAX_BLOCK_DEPTH:
                raise DrawingError(f"it is nested more than {MAX_BLOCK_DEPTH} deep")
            doc, scale = xrefs.load(self.drawing, found)
        except DrawingError as exc:
            self.refuse(handle, on, "INSERT",
                        f"it inserts the external reference (xref) {name!r} from {written or 'an unnamed file'}, "
                        f"whose content is not in this drawing ({exc}); bind the xref in CAD (XREF, Bind) and save "
                        "again, or put the xref's DXF file beside the drawing")
            return
        say = f"xref {name!r} of block reference {handle} on layer {on} read from {found} like a block"
        if say not in self.drawing.warnings:
            self.drawing.warnings.append(say)
        sub = Walker(replace(self.drawing, doc=doc, path=found), self.wanted, self.warnings, self.role)
        sub._order, sub._outer = self._order, list(self._outer)
        sub._outer += [f"inside block reference {handle}, {why}" for why in hidden.states(insert, on, self._shown)]
        items = [item for entity in doc.modelspace()
                 for item in sub._visit(entity, self._xref_layer(name, layer_of(entity), claim),
                                        f"{handle}:{sub._handle(entity)}", depth + 1, claim)]
        copies = list(insert.multi_insert()) if insert.mcount > 1 else [insert]
        for k, ins in enumerate(copies):
            # a MINSERT array of an xref places every copy, named as block content is
            prefix = handle if len(copies) == 1 else f"{handle}#{k + 1}"
            m = Matrix44.chain(Matrix44.scale(scale), ins.matrix44())
            for item in items:
                path = prefix + item.handle[len(handle):]
                try:
                    placed = item.entity.copy()
                    placed.transform(m)
                except Exception as exc:  # noqa: BLE001 - an entity the transform cannot carry
                    self.refuse(path, item.layer, item.entity.dxftype(),
                                f"xref {name!r} cannot place it ({describe(exc)}); bind and explode the xref")
                    continue
                yield Item(placed, item.layer, path, item.order)
        self._order = sub._order

    def _refuse_unscalable_widths(self, insert: Insert, prefix: str, layer: str, claim: str | None) -> None:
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
            sub_layer = layer_of(entity)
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
        if block.block is not None and block.block.is_xref:
            # an xref's content is unknown here: like layer-0 content, it takes the
            # INSERT's layer, so an xref on a role layer is found (and refused)
            found = {"0"}
            self._block_layers[name] = found
            return found
        stack = stack | {name}
        for entity in block:
            layer = layer_of(entity).lower()
            if entity.dxftype() == "INSERT":
                nested = self._layers_in_block(entity.dxf.get("name", ""), stack)
                found |= nested - {"0"}
                if "0" in nested:
                    found.add(layer)
            else:
                found.add(layer)
        self._block_layers[name] = found
        return found


def is_xref(doc: object, name: str) -> bool:
    """Whether block ``name`` is an external reference (xref or overlay)."""
    block = doc.blocks.get(name)
    return block is not None and block.block is not None and bool(block.block.is_xref)


def xref_path(doc: object, name: str) -> str:
    """The file an xref block ``name`` points at, as written (``""`` when none)."""
    block = doc.blocks.get(name)
    return str(block.block.dxf.get("xref_path", "") or "") if block is not None and block.block is not None else ""


def focus(drawing: Drawing, layers: Iterable[str], progress: Callable[[str], None] | None = None) -> list[str]:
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
    items = {id(it.entity): it for it in Walker(drawing, layers, [])}
    centres = list(entity_centres((it.entity for it in items.values()), drawing.metres_per_unit, drawing.centres))
    if not centres:
        return []
    drawing.origin = (0.0, 0.0)
    drawing.origin = choose_origin(drawing, (e for e, _ in centres))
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
