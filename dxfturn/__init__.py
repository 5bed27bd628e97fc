"""dxfturn: aircraft ground-manoeuvre analysis on DXF drawings.

``dxfturn.run(drawing, aircraft, ...)`` analyses a drawing and ``dxfturn.write(result,
out)`` writes the result (see :mod:`dxfturn.pipeline`); both are loaded on first use,
so that importing the core does not import the DXF adapters.
"""
__version__ = "0.2.0.dev0"

__all__ = ["run", "write", "Options", "__version__"]


def __getattr__(name):
    if name in ("run", "write", "Options", "Result"):
        from dxfturn import pipeline

        return getattr(pipeline, name)
    raise AttributeError(f"module 'dxfturn' has no attribute {name!r}")
