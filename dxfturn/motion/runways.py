"""Movements on and off a runway: their roles, and where a movement along it starts and ends.

A movement from a runway centre line onto a taxiway is a ``runway-exit``, one from a
taxiway onto a runway centre line a ``runway-entry``. A runway centre line is drawn end
to end, so at its ends the aircraft is not put down or stopped with its datum on the
runway's last metre (its main gear would stand beyond the runway end): a movement
along it from a runway end starts lined up, its datum ``lined_up`` in from the end (the
caller's: the datum length plus the rear-most wheel's distance behind the main gear
plus the wheel-to-edge clearance, so that every wheel keeps it from the runway's end
edge), and one towards a runway end stops with its
datum a datum length short of it, where the 180-degree turn there begins (checked as
its own movement, :mod:`dxfturn.analysis.ends`); or farther, ``stop_short`` (the
caller's), when its front-most wheel would otherwise come nearer the end edge than the
clearance. Core: metres, no DXF.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

# through the network, which loads the movements module at its end
from dxfturn.motion.network import end_node, start_node
from dxfturn.motion.roles import RUNWAY_ENTRY, RUNWAY_EXIT

if TYPE_CHECKING:
    from collections.abc import Sequence
    from dxfturn.motion.movements import Movement
    from dxfturn.motion.network import Network



def passage(mv: Movement) -> tuple[int, int]:
    """The indexes in ``mv.states`` of the in-edge and out-edge of the passage a movement
    makes at its junction.

    A junction movement whose path and first checked station are a centerline
    movement's is kept once, as the centerline movement, with ``"junction"`` added to
    its kinds (:func:`dxfturn.motion.movements.movements`): its ``into`` and ``out``
    are then both the centerline's edge, and the junction's passage is from that edge
    onto the next state (a taxiway's movement from its dead end onto the runway is
    such a one). Any other movement's are its own ``into`` and ``out``.
    """
    if mv.into == mv.out and "junction" in mv.notes and mv.into + 1 < len(mv.states):
        return mv.into, mv.into + 1
    return mv.into, mv.out


def on_runways(net: Network, movements: Sequence[Movement], runway: set, d: float,
               lined_up: float | None = None, stop_short: float | None = None) -> list[Movement]:
    """The movements with their runway roles, and those along a runway starting and
    ending where the aircraft does (see the module docstring).

    Parameters
    ----------
    runway : set of str
        The ids of the network's edges on runway centre lines.
    d : float
        The aircraft's datum length.
    lined_up : float, optional
        Where the datum stands, from the runway's end, when the aircraft is lined up
        (default ``d``).
    stop_short : float, optional
        How far short of a runway's end the datum of a movement towards it stops
        (default ``d``; never less).
    """
    if not runway:
        return list(movements)
    lined_up = d if lined_up is None else lined_up
    stop = d if stop_short is None else max(d, stop_short)
    out = []
    for mv in movements:
        a, b = passage(mv)
        into, onto = mv.states[a][0] in runway, mv.states[b][0] in runway
        if mv.role == "taxi" and into and not onto:
            mv.role = RUNWAY_EXIT
        elif mv.role == "taxi" and onto and not into:
            mv.role = RUNWAY_ENTRY
        first, last = mv.states[0], mv.states[-1]
        g = mv.guideline
        if mv.start_dead_end and first[0] in runway and start_node(net, first).kind == "dead end":
            mv.check_from = max(mv.check_from, lined_up)
            mv.notes.append(f"starts lined up at the runway's end, its datum {lined_up:.1f} m in: every wheel "
                            "the wheel-to-edge clearance from the runway's end edge")
        end = net.nodes[end_node(net, last)]
        # never cut into the junction's own turn: the trim stops at the junction
        keep = max(g.length - stop, mv.junction_station if onto and not into else 0.0)
        if (mv.end_dead_end and last[0] in runway and end.kind == "dead end" and keep > mv.check_from + 1e-6
                and keep < g.length - 1e-6):
            mv.guideline = g.slice(0.0, keep)
            mv.draw_to = min(mv.draw_to, mv.guideline.length)
            mv.full_length = g.length if mv.full_length is None else mv.full_length
            mv.notes.append(f"stops with its datum {g.length - keep:.1f} m short of the runway's end, where its "
                            "180-degree turn begins (checked on its own)" + (
                                "" if stop == d else ", its front wheel the wheel-to-edge clearance from the "
                                "runway's end edge"))
        out.append(mv)
    return out


def runway_edges(net: Network, layers: set) -> set:
    """The ids of the edges drawn on the runway layers ``layers`` (upper case)."""
    return {e.id for e in net.edges.values() if str(e.layer).upper() in layers}

