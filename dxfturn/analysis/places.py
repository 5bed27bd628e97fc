"""Where violations are "the same place": the report's rule, typed.

Several movements (network movements, both directions of a route) often fail the same
way at one spot. The report lists each such place once, with every movement that
causes it (:func:`violation_places`): two violations are at the same place when their
kind, part and side agree and their worst points fall in the same cell of a grid one
unit wide in the coordinates ``to_grid`` gives (the report passes the drawing's
coordinates, so the grid is a metre in a drawing in metres, a foot in one in feet).
The place shows its worst violation: the first with the smallest ``measure``.

Violations in (the typed :class:`dxfturn.model.Violation`, each with the id of the
movement it belongs to), places out; nothing here formats or rounds for a report
beyond the grid itself.

The preview numbers these places too, through the report's own call
(:func:`dxfturn.present.network.reported_places`), so that it shows exactly the
places the report counts.
One other grouping is not this one: the network's curve groups
(:func:`dxfturn.analysis.analysis.curve_groups`) join curves whose middles are within
2 m and keep that rule: a group decides which movement's curve the fillets are designed
on, so another rule would change fillets.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable

from dxfturn.model import Violation, ViolationPlace


def _same(x: float, y: float) -> tuple[float, float]:
    return x, y


def place_key(v: Violation, to_grid: Callable[[float, float], tuple[float, float]] = _same) -> tuple:
    """What makes two violations one place: kind, part, side and the grid cell (whole
    units, rounded) of the worst point in the coordinates ``to_grid`` gives."""
    x, y = to_grid(v.x, v.y)
    return v.kind, v.part, v.side, round(x), round(y)


def violation_places(found: Iterable[tuple[str, Violation]],
                     to_grid: Callable[[float, float], tuple[float, float]] = _same,
                     measure: Callable[[Violation], float] | None = None) -> list[ViolationPlace]:
    """Group violations by place (:func:`place_key`), in the order first met.

    Parameters
    ----------
    found : iterable of (str, Violation)
        Each violation with the id of the movement it belongs to. Only those of
        severity ``"violation"`` count; design warnings are not places.
    to_grid : callable, optional
        Local metres of a worst point to the coordinates whose whole units are the
        grid (default: local metres themselves).
    measure : callable, optional
        The value compared to choose a place's worst violation, smallest first
        (default: ``Violation.worst``). The report passes the worst as it reports it
        (rounded, in drawing units), so that ties resolve the way the report reads.

    Returns
    -------
    list of ViolationPlace
    """
    measure = measure or (lambda v: v.worst)
    places: dict[tuple, ViolationPlace] = {}
    for movement, v in found:
        if v.severity != "violation":
            continue
        p = places.setdefault(place_key(v, to_grid), ViolationPlace(v.kind, v.part, v.side, v))
        if measure(v) < measure(p.worst):
            p.worst = v
        p.movements.append(movement)
    return list(places.values())
