"""The regression check's public names at their first path (``dxfturn.regress.expect``).

The work is done by the modules of :mod:`dxfturn.regress`, one job each:
:mod:`~dxfturn.regress.expected` (what a designer signs off on, from a report; the
file's format is described there), :mod:`~dxfturn.regress.structure` (what a file must
hold), :mod:`~dxfturn.regress.recorded` (the options it records),
:mod:`~dxfturn.regress.store` (saving and loading), :mod:`~dxfturn.regress.moved`
(comparing: what moved) and :mod:`~dxfturn.regress.cases` (the regression suite's
cases file). This module only names them again, for the scripts and tests that import
them from here.
"""
from dxfturn.regress.cases import expected_from_case, load_cases
from dxfturn.regress.expected import (COLLECTIONS, COUNTS, DRAWING_ONLY, FILLET_FIELDS, INFORMATION, SCHEMA,
                                      TOLERANCES_M, expected_from_report, route_key, tolerances)
from dxfturn.regress.moved import Moved, Place, compare, input_notes
from dxfturn.regress.recorded import OPTION_KINDS, run_inputs, same_value
from dxfturn.regress.store import load_expected, save_expected
from dxfturn.regress.structure import NUMBER_KEYS, ROUTE_KEYS, TEXT_KEYS, TOLERANCE_CAP, VERDICTS

__all__ = ["COLLECTIONS", "COUNTS", "DRAWING_ONLY", "FILLET_FIELDS", "INFORMATION", "NUMBER_KEYS", "OPTION_KINDS",
           "ROUTE_KEYS", "SCHEMA", "TEXT_KEYS", "TOLERANCES_M", "TOLERANCE_CAP", "VERDICTS", "Moved", "Place",
           "compare", "expected_from_case", "expected_from_report", "input_notes", "load_cases", "load_expected",
           "route_key", "run_inputs", "same_value", "save_expected", "tolerances"]
