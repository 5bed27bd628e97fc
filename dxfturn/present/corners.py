"""What is drawn for the corners drawn without an arc: the arc analysed at each.

A corner's arc (:func:`dxfturn.motion.driven.for_radius`, fitted again on each path
by :func:`dxfturn.motion.movements.joined`) is a stated assumption about how a pilot
turns there, so the designer sees it: on its own layer (template key ``corner_arcs``),
each arc once, labelled with its radius. Typed network in, :class:`Feature` out.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from dxfturn.present.features import Feature

if TYPE_CHECKING:
    from collections.abc import Iterable
    from dxfturn.geom.joints import Joint
    from dxfturn.units import DrawingLengths


#: Corner arcs whose middles lie closer than this many text heights share one label.
LABEL_APART = 8.0


def corner_features(joints: Iterable[Joint], code: str, height: float, fmt: DrawingLengths) -> list[Feature]:
    """The arc of every corner the aircraft turns (``Network.joints``, or the corners of
    the pieces), once per place, with its label."""
    out, seen, labelled = [], [], []
    for j in joints:
        arc = j.between[0]
        mid = arc.point(np.array([arc.length / 2.0]))[0]
        if any(np.hypot(*(mid - m)) < 0.01 for m in seen):     # the same arc the other way
            continue
        seen.append(mid)
        out.append(Feature("corner_arcs", "edge", code, geometry=[arc],
                           name=f"corner drawn without an arc: R {fmt.length(j.radius):g} {fmt.unit} analysed"))
        # one label for the arcs of a junction (they share the radius): the drawing stays legible
        if any(np.hypot(*(mid - m)) < LABEL_APART * height for m in labelled):
            continue
        labelled.append(mid)
        out.append(Feature("corner_arcs", "text", code, anchor=mid, height=height,
                           text=f"corner R {fmt.length(j.radius):.1f} {fmt.unit}"))
    return out
