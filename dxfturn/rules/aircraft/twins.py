"""Aircraft whose analyses are one: the same data wherever an analysis reads it.

A fleet often holds types that differ only in name: variants filed under two ICAO
designators with the same gear, outline, span, steering, heights and towing (the
library has 12 such on its 385 types). An analysis is a function of the drawing, the
options and the aircraft's *analysis data*: every field of
:class:`~dxfturn.rules.aircraft.model.Aircraft` except those that only name it or say
where its values come from (:data:`IDENTITY`). Nothing in the core reads those:
the standards' look-ups take the code letter from ``classification`` (kept), the tow
defaults from the code letter and ``tow`` (kept), and the names are put on a result
only when it is presented (layer names, the report's ``aircraft`` entry).

So two aircraft with equal :func:`analysis_key` have equal results, number for number,
and a fleet run analyses the first and presents its results as the other's
(:func:`twins`); the report says so on each route entry (``bounded_by``: the type
whose analysis it is). The proof is this determinism; ``tests/test_twins.py`` checks it
against full runs of library twins, key by key.

A wider bound, that a type smaller in every dimension has no smaller margin on the same
guideline, is not used, because it is false. The gear check measures each leg's outer
tyre edges against every edge of the pavement, a hole's too, and a narrower type's tyres
run where a wider one has none: on a straight with an unpaved strip 3.5 to 4.2 m left
of the centerline, the A320 (outer tyre edge at 4.475 m) comes 0.275 m from it, the
B744 (body gear 2.70 m, wing gear 6.3 m) 0.8 m, though the A320 is smaller in span,
gear width, datum length and wheelbase (``tests/test_twins.py``). Even on pavement
without holes it need not hold station by station: on an S-bend the longer type's lag
from the first curve still holds its gear to one side when the second begins, so which
type is nearer an edge can change along the bend. A bound would need the smaller type's
tyre tracks proved to lie within the larger one's swept gear area and no hole within
it; that proof is not made here.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from dxfturn.digest import digest

if TYPE_CHECKING:
    from collections.abc import Sequence
    from dxfturn.rules.aircraft.model import Aircraft

#: Fields that name an aircraft or say where its values come from: no analysis reads them.
IDENTITY = frozenset({"name", "icao_code", "faa_designator", "manufacturer", "aliases", "sources", "estimated",
                      "warnings", "path", "provenance", "corrections", "wingspan_basis"})


def analysis_key(ac: Aircraft) -> str:
    """Everything of ``ac`` an analysis reads, hashed exactly (:func:`dxfturn.digest.digest`:
    floats by their bits): equal keys, equal results."""
    return digest(ac, skip=tuple(sorted(IDENTITY)))


def twins(fleet: Sequence[Aircraft]) -> list[int | None]:
    """For each aircraft of ``fleet``, the index of the first earlier one whose analysis
    is the same (:func:`analysis_key`), or None: it is analysed itself."""
    first: dict = {}
    out: list[int | None] = []
    for i, ac in enumerate(fleet):
        try:
            key = analysis_key(ac)
        except ValueError:          # data with no canonical form (an aircraft built in code): its own
            key = ("own", i)
        out.append(first.get(key))
        first.setdefault(key, i)
    return out
