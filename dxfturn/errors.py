"""Errors a designer can act on.

Everything that is the user's to fix (a missing layer, an unknown aircraft, a broken
file) is a :class:`DxfturnError` whose message says what to do; the command line
prints it and exits with status 2. Anything else escaping is a bug in dxfturn.
"""


class DxfturnError(Exception):
    """A problem with the input or the options, explained for the user."""


class AircraftNotFound(DxfturnError):
    """No aircraft in the library matches the name given."""


class DrawingError(DxfturnError):
    """The drawing cannot be read or lacks what the analysis needs."""
