"""dxfturn: aircraft ground-manoeuvre analysis on DXF drawings.

``dxfturn.run(drawing, aircraft, ...)`` analyses a drawing and ``dxfturn.write(result,
out)`` writes the result (see :mod:`dxfturn.pipeline`); both are loaded on first use
(PEP 562), so that importing the core does not import the DXF adapters.
"""
from __future__ import annotations

__version__ = "0.2.0.dev0"

__all__ = ["run", "write", "Options", "Result", "FleetResult", "__version__"]


def __getattr__(name: str):
    if name in ("run", "write", "Options", "Result", "FleetResult"):
        from dxfturn import pipeline    # loaded lazily: it reads and writes DXF

        return getattr(pipeline, name)
    raise AttributeError(f"module 'dxfturn' has no attribute {name!r}")
