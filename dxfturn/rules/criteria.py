"""When a requirement is met, and what a run's verdict is.

One tolerance decides every check and every fillet proof, so that pavement proved to
pass passes the check too (:data:`TOLERANCE`, :func:`passes`); :func:`verdict` turns
violations and what could not be checked into ``pass``, ``fail`` or ``incomplete``.
"""
from __future__ import annotations

#: A requirement is met within this (metres for margins and clearances, degrees for
#: steering): below drawing precision. Shared by the checks and the fillet proofs.
TOLERANCE = 5e-3


def passes(value: float, required: float) -> bool:
    """A margin meets its requirement: at least ``required - TOLERANCE``."""
    return value >= required - TOLERANCE


def verdict(violations: int, incomplete) -> str:
    """``fail`` when anything violates, else ``incomplete`` when something could not be
    checked (a refused entity, a check without its input), else ``pass``."""
    return "fail" if violations else ("incomplete" if incomplete else "pass")
