"""Checks of single numbers given by a user: command-line options and file values.

One helper, :func:`finite_number`, serves the command line (through
``dxfturn.pipeline.Options.validate``) and the aircraft loader, so that NaN, infinity,
out-of-range and absurd magnitudes are refused the same way everywhere, with a message
that names the option or the file and key.
"""
from __future__ import annotations

import math

from dxfturn.errors import DxfturnError


def finite_number(name: str, value: object, low: float | None = None, inclusive: bool = True,
                  high: float | None = None, *, magnitude: tuple[float, float] | None = None,
                  fix: str | None = None) -> float | None:
    """Check one value and return it as a float.

    Parameters
    ----------
    name : str
        What the value is, as the user wrote it: ``"--step"`` or
        ``"aircraft file B744.toml: 'wingspan'"``; every message starts with it.
    value : object
        The value; ``None`` (not given) passes and is returned.
    low : float, optional
        Smallest allowed value; equal is allowed when ``inclusive``.
    inclusive : bool
    high : float, optional
        Largest allowed value (inclusive).
    magnitude : (float, float), optional
        Range of ``abs(value)`` that can be meant at all (zero excepted), to catch
        1e-300 or 1e9 written for metres.
    fix : str, optional
        What the user should do, appended to every message (``"correct the file"``).

    Returns
    -------
    float or None

    Raises
    ------
    DxfturnError
        When the value is not a number (booleans are not numbers), is NaN or infinite,
        is outside ``[low, high]`` or has an absurd magnitude.
    """
    if value is None:
        return None
    tail = f"; {fix}" if fix else ""
    if isinstance(value, bool):
        raise DxfturnError(f"{name} {value!r}: give a number{tail}")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise DxfturnError(f"{name} {value!r}: give a number{tail}") from None
    if not math.isfinite(v):
        raise DxfturnError(f"{name} {value}: give a finite number{tail}")
    if low is not None and (v < low or (v == low and not inclusive)):
        raise DxfturnError(f"{name} {v:g}: must be {'at least' if inclusive else 'more than'} {low:g}{tail}")
    if high is not None and v > high:
        raise DxfturnError(f"{name} {v:g}: must be at most {high:g}{tail}")
    if magnitude is not None and v != 0 and not magnitude[0] <= abs(v) <= magnitude[1]:
        raise DxfturnError(f"{name} {v:g} cannot be meant: give a value between {magnitude[0]:g} and "
                           f"{magnitude[1]:g} in size{tail}")
    return v
