"""The ``dxfturn`` command line: a thin adapter over :mod:`dxfturn.pipeline`."""
from dxfturn.cli.main import cli, main

__all__ = ["cli", "main"]
