"""The shared construction and proof of one curve's fillet edges.

:class:`CurveDesign` holds what every method's construction on one curve shares (the
turn frame, the runs the curve is proved over, the pavement near them): it builds an
arc-and-tangent edge and its fill, proves it on the run's motions
(:mod:`dxfturn.fillets.proof`) and, for a handbook edge that falls short, finds the
smallest verifying correction (longer tangents or a smaller arc).

Metres, local coordinates and radians; core: no DXF, no click.
"""
from __future__ import annotations

import copy
import math
from typing import TYPE_CHECKING

import numpy as np
import shapely
from shapely.geometry import Polygon

from dxfturn import checks
from dxfturn.errors import DxfturnError
from dxfturn.fillets import proof
from dxfturn.fillets.proof import MarginResult, Tracks
from dxfturn.fillets.proposal import Correction, FilletProposal, paving
from dxfturn.fillets.turnframe import TurnFrame
from dxfturn.rules.criteria import TOLERANCE, passes, raise_target, short_by

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence
    from dxfturn.fillets.proof import Run
    from dxfturn.geom.segments import Segment
    from dxfturn.rules.aircraft import Aircraft


class CurveDesign:
    """Everything the constructions and proofs of one curve share.

    Parameters
    ----------
    frame : TurnFrame
    runs : list of Run
        The curve's stretch in every direction analysed, inner side.
    aircraft : Aircraft
    margin : float
    existing : shapely geometry, optional
        The drawing's pavement; None proves against the reference taxiway.
    extension : float
        Length the reference taxiway's straights run on beyond the drawn ones.
    """

    def __init__(self, frame: TurnFrame, runs: Sequence[Run], aircraft: Aircraft, margin: float,
                 existing: shapely.Geometry | None = None, extension: float = 0.0,
                 room: tuple[float, float] = (math.inf, math.inf)) -> None:
        self.frame = frame
        self.room = room
        self.runs = runs
        self.aircraft = aircraft
        self.margin = float(margin)
        self.reference = frame.reference_taxiway(extension)
        self.tracks = Tracks(runs, aircraft)
        # the proofs only need the pavement near the tyre edges (see dxfturn.fillets.proof)
        self.base = proof.window(existing if existing is not None else self.reference, self.tracks.points)
        self.existing = None if existing is None else self.base
        self._fast = None

    def sibling(self, runs: Sequence[Run]) -> "CurveDesign":
        """The same turn, pavement and reference proved over other runs (the outer side).

        The pavement window is kept: it reaches 60 m beyond the inner tracks, which
        the outer ones, a taxiway width away, lie well within."""
        other = copy.copy(self)
        other.runs, other.tracks, other._fast = runs, Tracks(runs, self.aircraft), None
        return other

    def beyond_straights(self, length: float) -> str:
        """Why a tangent of ``length`` from the curve's ends leaves the straights either
        side (it would run past the previous or next curve, or the taxiway's end), or ''."""
        entry, exit = self.room
        for what, room in (("before", entry), ("after", exit)):
            if length > room + 1e-6:
                return (f"runs beyond the {room:.1f} m of straight {what} the curve (to the "
                        f"{'previous' if what == 'before' else 'next'} curve or the taxiway's end)")
        return ""

    @property
    def legs_y(self) -> float:
        return max(abs(p[3]) for p in checks.tyre_edges(self.aircraft))

    def build(self, r: float, l_entry: float, l_exit: float, mids_entry: Sequence[tuple[float, float]] = (),
              mids_exit: Sequence[tuple[float, float]] = ()) -> tuple[list[Segment], Polygon, list[str]]:
        """(edge segments, fill polygon, notes) of an arc-and-tangent edge."""
        f = self.frame
        before = [f.edge_point("entry", l_entry)] + [f.edge_point("entry", l, dep) for l, dep in mids_entry]
        after = [f.edge_point("exit", l, dep) for l, dep in mids_exit] + [f.edge_point("exit", l_exit)]
        coords, segments, notes = f.fillet_edge(r, before, after)
        return segments, f.fill_polygon(coords, l_entry, l_exit), notes

    def pavement(self, fill: shapely.Geometry | None) -> shapely.Geometry:
        """The base (existing or reference) united with a fill."""
        if fill is None or fill.is_empty:
            return self.base
        return shapely.union_all([self.base, fill])

    def fast_margin(self, fill: shapely.Geometry | None) -> float:
        """:meth:`dxfturn.fillets.proof.Tracks.min_margin` of the base united with ``fill``."""
        if self._fast is None:
            self._fast = proof.FastMargin(self.tracks, self.base)
        return self._fast(fill)

    def prove(self, fill: shapely.Geometry | None) -> MarginResult:
        return proof.measure(self.runs, self.aircraft, self.pavement(fill))

    def added(self, fill: shapely.Geometry) -> Polygon:
        return TurnFrame.added_part(fill, self.reference)

    def with_fill(self, prop: "FilletProposal") -> "FilletProposal":
        """Set a proposal's ``pave`` and ``missing_area`` from its fill."""
        prop.existing_given = self.existing is not None
        if prop.existing_given:
            prop.missing_area = float(prop.fill.difference(self.existing).area) if not prop.fill.is_empty else 0.0
            prop.pave = paving(prop.fill, self.existing)
        return prop

    def no_fillet(self, method: str, quantities: dict, notes: Sequence[str]) -> FilletProposal:
        """A proposal that adds nothing, proved on the pavement as it is."""
        res = self.prove(None)
        return self.with_fill(FilletProposal(method, None, Polygon(), Polygon(), quantities,
                                             passes(res.min_margin, self.margin), res.min_margin, res,
                                             notes=list(notes)))

    def proposal(self, method: str, r: float, l_entry: float, l_exit: float, quantities: dict,
                 notes: Sequence[str], mids_entry: Sequence[tuple[float, float]] = (),
                 mids_exit: Sequence[tuple[float, float]] = (), correct: bool = True) -> FilletProposal:
        try:
            segments, fill, edge_notes = self.build(r, l_entry, l_exit, mids_entry, mids_exit)
        except DxfturnError as exc:
            return self.no_fillet(method, quantities, list(notes) + [f"no fillet edge built: {exc}"])
        res = self.prove(fill)
        prop = self.with_fill(FilletProposal(method, segments, fill, self.added(fill), quantities,
                                             passes(res.min_margin, self.margin), res.min_margin, res,
                                             notes=list(notes) + edge_notes))
        if not prop.verified:
            prop.notes.append(
                f"falls short: smallest margin {res.min_margin:.3f} m < M {self.margin:g} m "
                f"({res.leg}, station {res.station:.2f}, {res.direction})")
            if correct:
                prop.correction = self.correction(r, l_entry, l_exit, mids_entry, mids_exit)
                if prop.correction is None:
                    prop.notes.append("no correction of r or l verifies: see the exact fillet")
        return prop

    def correction(self, r: float, l_entry: float, l_exit: float, mids_entry: Sequence[tuple[float, float]],
                   mids_exit: Sequence[tuple[float, float]]) -> Correction | None:
        """Smallest verifying change: longer tangents (all distances scaled) or smaller r.

        The bisections use the fast sampled check; the winner is then proved, and if the
        proof finds it short the target is raised by the shortfall and the search redone
        (sampling can only overestimate a minimum).
        """
        # aim 2 mm above what the proof accepts (M - TOLERANCE), for the sampling of the
        # fast check, and not at M: a handbook arc gives exactly M at its deepest point,
        # so M itself may be out of reach
        def shortfall(out: Correction | None) -> float | None:
            return None if out is None or out.verified else short_by(out.min_margin, self.margin)

        return raise_target(lambda target: self._correction(r, l_entry, l_exit, mids_entry, mids_exit, target),
                            shortfall, self.margin - TOLERANCE + 0.002, 0.001)

    def _correction(self, r: float, l_entry: float, l_exit: float, mids_entry: Sequence[tuple[float, float]],
                    mids_exit: Sequence[tuple[float, float]], target: float) -> Correction | None:
        f = self.frame
        options = []
        cap = max(0.0, min(f.exit_len, f.entry_len) - f.width)

        def scaled(k: float) -> tuple[tuple[list[Segment], Polygon, list[str]], tuple[float, float]]:
            le, lx = min(l_entry * k, cap), min(l_exit * k, cap)
            return self.build(r, le, lx, [(l * k, dep) for l, dep in mids_entry],
                              [(l * k, dep) for l, dep in mids_exit]), (le, lx)

        def ok_scaled(k: float) -> bool:
            return self.fast_margin(scaled(k)[0][1]) >= target

        lmax = max(l_entry, l_exit)
        kmax = cap / lmax if lmax > 0 else 1.0
        if kmax > 1.0 and ok_scaled(kmax):
            k = bisect(ok_scaled, 1.0, kmax, tol=0.01 / lmax)
            (segments, fill, _), (le, lx) = scaled(k)
            options.append(("longer tangents", {"l_entry": le, "l_exit": lx, "r": r, "scale": k}, segments, fill))

        def ok_r(rr: float) -> bool:
            return self.fast_margin(self.build(rr, l_entry, l_exit, mids_entry, mids_exit)[1]) >= target

        if r > 0 and ok_r(0.0):
            rr = r - bisect(lambda x: ok_r(r - x), 0.0, r, tol=0.01)
            segments, fill, _ = self.build(rr, l_entry, l_exit, mids_entry, mids_exit)
            options.append(("smaller arc radius", {"r": rr, "l_entry": l_entry, "l_exit": l_exit, "was_r": r},
                            segments, fill))
        if not options:
            return None
        added = [self.added(o[3]) for o in options]
        best = int(np.argmin([a.area for a in added]))
        kind, params, segments, fill = options[best]
        res = self.prove(fill)
        # drawn like a proposal: the pieces to pave keep clear of the existing outlines
        return Correction(kind, params, segments, fill, added[best], res.min_margin,
                          passes(res.min_margin, self.margin),
                          [{"kind": o[0], "added_area": float(a.area), **o[1]} for o, a in zip(options, added)],
                          pave=[] if self.existing is None else paving(fill, self.existing),
                          existing_given=self.existing is not None)


def bisect(ok: Callable[[float], bool], lo: float, hi: float, tol: float) -> float:
    """Smallest x in [lo, hi] with ok(x), for ok monotone (False then True); ok(hi) holds."""
    if ok(lo):
        return lo
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if ok(mid):
            hi = mid
        else:
            lo = mid
    return hi
