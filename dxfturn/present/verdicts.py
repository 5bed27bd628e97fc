"""A run's verdict, from its typed route results.

Route results in (each direction's violations), the verdict, the failing route
entries and the reasons the run is incomplete out (:class:`RunVerdict`): what the
report says of a run, and what a fleet's report combines, without reading a report.
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from dxfturn.present.entries import entry_id
from dxfturn.model import RunVerdict
from dxfturn.present.wording import verdict

if TYPE_CHECKING:
    from dxfturn.analysis.route import RouteResult


def run_verdict(results: Sequence[RouteResult], incomplete: Sequence[str] = ()) -> RunVerdict:
    """The verdict of a run from its route results and what it could not check."""
    failing = tuple(entry_id(r.route, dr.direction) for r in results for dr in r.directions if dr.violations)
    return RunVerdict(verdict(len(failing), incomplete), failing, tuple(incomplete))
