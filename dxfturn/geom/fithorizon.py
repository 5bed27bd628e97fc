"""Corner fits remembered by what decided them: the pieces nearer the corner than the
pair that fitted.

:func:`dxfturn.geom.joints.fit_corner` tries the pairs of pieces near a corner (one
before it, one after) in order of their distance from it, ``back[i] + ahead[j]``
(``back[i]``: where piece ``i`` of the way back begins, measured from the corner;
``ahead[j]`` the same ahead), ties in the order of ``(i, j)``; the first pair that takes
the arc gives the joint. A push-back path is joined and eased again for every taxilane
piece added at its end (:func:`dxfturn.motion.stands.eased`), and each time the pieces
read ahead of a corner near that end grow by the new piece: the exact memo of the fit
(its whole input) misses, though the same pair fits again.

**Claim.** Let a fit of pieces ``(A, back, B, ahead)`` find pair ``(i*, j*)`` at distance
``D = back[i*] + ahead[j*]``. Let ``I`` be the number of pieces of ``A`` that begin at
most ``D`` from the corner, ``J`` the same of ``B``. A fit (same radius, reach, tries) of
any ``(A', back', B', ahead')`` with ``A'[:I] == A[:I]``, ``back'[:I+1] == back[:I+1]``,
``B'[:J] == B[:J]``, ``ahead'[:J+1] == ahead[:J+1]`` finds the same joint, provided that
``back[I] > D`` or ``A'`` has no piece beyond ``I`` (and the same for ``B``).

**Proof.** The distances grow along each side (``back`` and ``ahead`` add lengths, which
are not negative; IEEE sums of non-negative terms do not decrease). So any pair of the
second fit with ``i >= I`` is at ``back'[i] + ahead'[j] >= back'[I] = back[I] > D``, and
the same for ``j >= J``: every pair at most ``D`` away, in either fit, has ``i < I`` and
``j < J``, the same pieces and the same distance (the same float sum) in both. The
order among those pairs is the same too: a tie is broken by the flat index ``i * n + j``
(a stable sort of the ``(i, j)`` grid, ``n`` the number of pieces ahead), and for
``j < n`` that orders the pairs by ``i`` then ``j`` whatever ``n`` is. So the pairs tried
before ``(i*, j*)`` are the same, in the same order, in both fits; each was refused by
:func:`dxfturn.geom.joints.corner_arc`, a function of its two pieces and of the reach
(only the pair (0, 0) is given it), and so is refused again; the screen
(:mod:`dxfturn.geom.cornerscreen`) only skips pairs ``corner_arc`` would refuse. The pair
``(i*, j*)`` then fits again at the same place in the order, below the same ``tries``
cap, and its joint (its cuts offset by ``back[i*]`` and ``ahead[j*]``) is the same. A fit
that found nothing depends on every pair: it is not kept here (the exact memo keeps it).

Nothing here knows about DXF or aircraft; tests/test_fithorizon.py checks the claim
against fits made afresh.
"""
from __future__ import annotations

from bisect import bisect_right
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from dxfturn.geom.joints import Joint

#: How many corners are remembered (each with up to :data:`PER_CORNER` fits): a fleet's
#: network, its push-backs and their taxilanes, several times over.
CORNERS = 8192
#: How many fits are remembered for one corner (its nearest pieces and the radius).
PER_CORNER = 8


class FitHorizons:
    """Fits that found a joint, each kept with the prefixes of its pieces that decided it
    (the module docstring)."""

    def __init__(self, corners: int = CORNERS, per_corner: int = PER_CORNER) -> None:
        self.corners, self.per_corner = corners, per_corner
        self._kept: dict[tuple, list] = {}

    def clear(self) -> None:
        self._kept.clear()

    def known(self, near_a: tuple, back: tuple, near_b: tuple, ahead: tuple, how: tuple) -> Joint | None:
        """The joint of a fit kept whose deciding prefixes these pieces share; None if none.
        ``how`` is what else the fit reads (radius, reach, tries)."""
        if not near_a or not near_b:
            return None
        for i, j, closed_a, closed_b, pa, pback, pb, pahead, joint in self._kept.get((near_a[0], near_b[0], how), ()):
            if ((closed_a or len(near_a) == i) and (closed_b or len(near_b) == j)
                    and len(near_a) >= i and len(near_b) >= j
                    and back[:i + 1] == pback and ahead[:j + 1] == pahead
                    and near_a[:i] == pa and near_b[:j] == pb):
                return joint
        return None

    def keep(self, near_a: tuple, back: tuple, near_b: tuple, ahead: tuple, how: tuple,
             pair: tuple[int, int], joint: Joint) -> None:
        """Keep the joint found at ``pair`` of these pieces."""
        d = back[pair[0]] + ahead[pair[1]]
        # the pieces that begin at most d from the corner (the distances do not decrease)
        i = bisect_right(back, d, 0, len(near_a))
        j = bisect_right(ahead, d, 0, len(near_b))
        entry = (i, j, back[i] > d, ahead[j] > d, near_a[:i], back[:i + 1], near_b[:j], ahead[:j + 1], joint)
        key = (near_a[0], near_b[0], how)
        fits = self._kept.pop(key, None)
        if fits is None and len(self._kept) >= self.corners:
            del self._kept[next(iter(self._kept))]      # the corner kept longest ago
        fits = [entry] + (fits or [])[:self.per_corner - 1]
        self._kept[key] = fits
