"""The ICAO and FAA tables: ``standards.toml`` parsed once, and matching a row's bands.

The numbers live in ``dxfturn/rules/standards.toml`` (installed with the package:
``package_data`` in setup.cfg), each table with a ``status`` (``seed``, ``book`` or
``unverified``) and a ``citation``. A row's band for a quantity ``q`` is
``[q_min, q_max)``, half-open as the tables are written ("15 to < 24"); either end may
be missing.
"""
from __future__ import annotations

import functools
import tomllib
from pathlib import Path
from typing import Any

from dxfturn.units import FOOT as FT

#: The tables' file, in ``dxfturn/rules`` beside this package.
DATA_FILE = Path(__file__).resolve().parent.parent / "standards.toml"


@functools.lru_cache(maxsize=None)
def tables() -> dict[str, Any]:
    """The parsed ``standards.toml`` (cached; treat as read-only)."""
    with open(DATA_FILE, "rb") as fh:
        return tomllib.load(fh)


def in_band(value: float | None, lo: float | None, hi: float | None) -> bool:
    # Bands are half-open [lo, hi) as the tables are written ("15 to < 24").
    if lo is None and hi is None:
        return True
    if value is None:
        return False
    if lo is not None and value < lo:
        return False
    if hi is not None and value >= hi:
        return False
    return True


def matches(row: dict, quantities: dict[str, float | None]) -> bool:
    for name, value in quantities.items():
        if not in_band(value, row.get(f"{name}_min"), row.get(f"{name}_max")):
            return False
    return True


def band_text(row: dict, name: str, label: str, unit: str) -> str | None:
    lo, hi = row.get(f"{name}_min"), row.get(f"{name}_max")
    if lo is None and hi is None:
        return None
    if lo is None:
        return f"{label} < {hi:g} {unit}"
    if hi is None:
        return f"{label} >= {lo:g} {unit}"
    return f"{label} {lo:g} to < {hi:g} {unit}"


def row_text(row: dict, names: dict[str, tuple[str, str]], head: str = "") -> str:
    parts = [head] if head else []
    for name, (label, unit) in names.items():
        text = band_text(row, name, label, unit)
        if text:
            parts.append(text)
    return ", ".join(parts)


def to_ft(metres: float | None) -> float | None:
    # Round away the last bits of the ft -> m -> ft round trip so that a database value
    # of exactly 15.0 ft lands in the band that starts at 15 ft.
    return None if metres is None else round(metres / FT, 6)
