"""The analysis's public names at their first path (``dxfturn.analysis.analysis``).

The work is done by :mod:`dxfturn.analysis.settings`, :mod:`~.route`, :mod:`~.network`
and :mod:`~.widths`; what a result draws is :mod:`dxfturn.present.draw`. This module
only names them again, for the code and tests that import them from here.
"""
from dxfturn.analysis.network import CurveGroup, analyse_network, curve_groups
from dxfturn.analysis.route import (DirectionResult, RouteResult, analyse_route, curve_fillets, guideline_for,
                                    merge_unreached)
from dxfturn.analysis.settings import Settings
from dxfturn.analysis.widths import MAX_MEASURED_WIDTH, taxiway_band, taxiway_width_for

__all__ = ["Settings", "DirectionResult", "RouteResult", "CurveGroup", "analyse_route", "analyse_network",
           "curve_groups", "curve_fillets", "guideline_for", "merge_unreached", "taxiway_band",
           "taxiway_width_for", "MAX_MEASURED_WIDTH"]
