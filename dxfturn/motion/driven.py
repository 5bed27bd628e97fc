"""The network as an aircraft turning its corners at one radius drives it.

Each corner passage (a vertex drawn without an arc where two centerlines meet) whose
arc fits at the aircraft's radius keeps it; one whose arc does not fit is no longer
drivable (:func:`for_radius`). A fleet asks for a few radii of one network (4 in the
library; a push-back's tow radius is each type's own): the fits are remembered by radius
(:func:`corner_fits`) and the drivable states by the passages that fit (:func:`_driven`),
both for the last network. Metres and local coordinates; core: no DXF.
"""
from __future__ import annotations

import math
from dataclasses import replace
from typing import TYPE_CHECKING

import networkx as nx

from dxfturn.geom.joints import DRIVEN_AS_DRAWN, fit_corner
from dxfturn.motion.movements import _walk
from dxfturn.remember import ForLast

if TYPE_CHECKING:
    from collections.abc import Mapping
    from dxfturn.motion.network import Network


def for_radius(net: Network, radius: float, fits: tuple[dict, list] | None = None) -> Network:
    """The network as an aircraft turning corners at ``radius`` drives it.

    Each corner passage whose arc fits (:func:`dxfturn.geom.joints.fit_corner`) on its
    straightest approach and exit keeps it (``joints``; :func:`joined` fits it again on
    each path); one whose arc does not fit is removed from the drivable states and listed
    in ``kinks`` with why, unless it turns less than
    :data:`dxfturn.geom.joints.DRIVEN_AS_DRAWN` (then it is driven as drawn). The network itself is left as it is (every aircraft of a fleet
    derives its own). ``fits``: :func:`corner_fits` of the same network and radius, when
    already made (an incremental check keeps them).
    """
    joints, kinks = corner_fits(net, radius) if fits is None else fits
    return replace(net, states=_driven(net, joints), joints=joints, kinks=kinks, radius=radius)


#: The last network's drivable states by the corner passages that fit (:func:`_driven`):
#: a fleet's aircraft turn its corners at a few radii, and many tow radii fit the same
#: corners. At most 8 (a copy of the network's states each) are kept.
_DRIVEN = ForLast(kept=8)


def _driven(net: Network, joints: Mapping) -> nx.DiGraph:
    """The states of ``net`` without the corner passages that do not fit (not in
    ``joints``) and turn more than ``DRIVEN_AS_DRAWN``: a function of which passages
    fit, remembered by them (:data:`_DRIVEN`) and frozen (shared, so never changed:
    networkx refuses any change)."""
    def make() -> nx.DiGraph:
        states = net.states.copy()
        states.remove_edges_from([(a, out) for _, a, out, turn in net.corners if (a, out) not in joints
                                  and math.radians(turn) > DRIVEN_AS_DRAWN])
        return nx.freeze(states)

    return _DRIVEN.get(net, frozenset(joints), make)


#: The last network's corner fits by radius (:func:`corner_fits`): a fleet's aircraft turn
#: at a few radii (4 in the library), and each type tows at its own.
_FITS = ForLast()


def corner_fits(net: Network, radius: float) -> tuple[dict, list]:
    """(the joint of each corner passage whose arc fits at ``radius``, the kinks: those
    whose arc does not fit and that turn more than ``DRIVEN_AS_DRAWN``, with why), as
    :func:`for_radius` reads them; remembered for the last network (a pure function of
    the network and the radius), each caller given its own dict and list."""
    joints, kinks = _FITS.get(net, radius, lambda: _corner_fits(net, radius))
    return dict(joints), list(kinks)


def _corner_fits(net: Network, radius: float) -> tuple[dict, list]:
    """:func:`corner_fits` worked out."""
    joints, kinks = {}, []
    for n, a, out, turn in net.corners:
        reach = 2.0 * radius + 10.0
        before = [sg for st in _walk(net, a, reach, back=True)[::-1] + [a] for sg in net.guideline(st).segments]
        after = [sg for st in [out] + _walk(net, out, reach, back=False) for sg in net.guideline(st).segments]
        joint, why = fit_corner(before, after, radius, reach=net.snap)
        if joint is not None:
            joints[(a, out)] = joint
        elif math.radians(turn) > DRIVEN_AS_DRAWN:
            kinks.append((n, a[0], out[0], turn, why))
    return joints, kinks
