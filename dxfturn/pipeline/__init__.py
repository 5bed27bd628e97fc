"""One dxfturn run as a library call: read, sweep, check, design and prove, then write.

>>> import dxfturn
>>> result = dxfturn.run("in.dxf", "B744", fillets="exact")    # doctest: +SKIP
>>> result.failed, result.report()["routes"][0]["fillet_proofs"]  # doctest: +SKIP
>>> dxfturn.write(result, "out.dxf")                              # doctest: +SKIP

:func:`run` does all the analysis and returns a :class:`Result`; :func:`write` puts
its layers into the drawing, and the JSON report and the preview beside it. The command
line only parses options, calls these two and prints: whatever a test of the pipeline
proves holds for the command line too.

The package by job: :mod:`~.options` (what is asked), :mod:`~.reading` (reading the
drawing), :mod:`~.running` (each aircraft's analysis), :mod:`~.result` (what was found),
:mod:`~.writing` (the files). Its names load on first use (PEP 562), so that importing
``dxfturn.pipeline`` for :class:`Options` does not load the DXF adapters.
"""
from __future__ import annotations

import importlib

#: Public name -> the module of this package defining it.
_NAMES = {"Options": "options", "DEFAULT_STEP": "options", "DEFAULT_SNAPSHOT_EVERY": "options",
          "DEFAULT_SNAP": "options", "SIZE_LIMITS": "options", "finite_number": "options",
          "run": "running", "Result": "result", "FleetResult": "result", "write": "writing",
          "fleet_aircraft": "fleet", "_is_fleet_file": "fleet", "Reading": "reading"}

__all__ = sorted(n for n in _NAMES if not n.startswith("_"))


def __getattr__(name: str):
    if name in _NAMES:
        # the modules are named by job (running, writing), never like a name they
        # export, so that importing one does not shadow the name it defines
        value = getattr(importlib.import_module(f"dxfturn.pipeline.{_NAMES[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'dxfturn.pipeline' has no attribute {name!r}")
