"""Fillets' public names in one place, for callers that import them from here.

The work is done by job in :mod:`dxfturn.fillets.proposal` (the proposals as data),
:mod:`dxfturn.fillets.design` (the construction and proof one curve's methods share),
:mod:`dxfturn.fillets.curve` (each method's proposal for one curve),
:mod:`dxfturn.fillets.route` (every method's fillets proved together on a route) and
:mod:`dxfturn.fillets.calculator` (a textbook turn without a drawing); this module
only re-exports their names.
"""
from __future__ import annotations

from dxfturn.fillets.calculator import MAX_RADIUS, MAX_WIDTH, calculate
from dxfturn.fillets.curve import (AREA_FLOOR, AREA_MULTIPLE, curve_runs, envelope_fill, matching_curve,
                                   propose, validity)
from dxfturn.fillets.design import CurveDesign
from dxfturn.fillets.proposal import (METHODS, PAVE_CLEARANCE, Correction, CurveFillets, FilletProposal,
                                      paving)
from dxfturn.fillets.route import (PATCH_PAD, RouteProof, design_route, disjoint_pave, prove_route,
                                   route_patches, route_runs, serving_curve)

#: The per-curve design under its former name (the tests patch its fast check).
_Design = CurveDesign

__all__ = ["AREA_FLOOR", "AREA_MULTIPLE", "MAX_RADIUS", "MAX_WIDTH", "METHODS", "PATCH_PAD", "PAVE_CLEARANCE",
           "Correction", "CurveDesign", "CurveFillets", "FilletProposal", "RouteProof", "calculate",
           "curve_runs", "design_route", "disjoint_pave", "envelope_fill", "matching_curve", "paving",
           "propose", "prove_route", "route_patches", "route_runs", "serving_curve", "validity"]
