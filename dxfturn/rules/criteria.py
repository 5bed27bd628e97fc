"""When a requirement is met, and what a run's verdict is.

One tolerance decides every check and every fillet proof, so that pavement proved to
pass passes the check too (:data:`TOLERANCE`, :func:`passes`, :func:`short_by`);
:func:`verdict` turns violations and what could not be checked into ``pass``,
``fail`` or ``incomplete``; :func:`raise_target` is the one "design, prove, raise the
target" loop of the fillet designs.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Callable, TypeVar

if TYPE_CHECKING:
    from collections.abc import Sequence

#: A requirement is met within this (metres for margins and clearances, degrees for
#: steering): below drawing precision. Shared by the checks and the fillet proofs.
TOLERANCE = 5e-3

#: What :func:`raise_target` designs and proves.
Design = TypeVar("Design")


def passes(value: float, required: float) -> bool:
    """A margin meets its requirement: at least ``required - TOLERANCE``."""
    return value >= required - TOLERANCE


def short_by(value: float, required: float) -> float:
    """How far ``value`` falls below what :func:`passes` accepts (<= 0 when it passes)."""
    return required - TOLERANCE - value


def verdict(violations: int, incomplete: Sequence[str]) -> str:
    """``fail`` when anything violates, else ``incomplete`` when something could not be
    checked (a refused entity, a check without its input), else ``pass``."""
    return "fail" if violations else ("incomplete" if incomplete else "pass")


def raise_target(design: Callable[[float], Design], shortfall: Callable[[Design], float | None],
                 start: float, step: float, rounds: int = 4) -> Design:
    """Design to a target, prove the design, and raise the target until the proof passes.

    A design searched on a sampled (fast) check can be proved short by the refined
    proof, because sampling can only overestimate a minimum. The target is then raised
    by what the proof missed, plus ``step``, and the design redone: at most ``rounds``
    designs in all, the last one returned whether its proof passes or not.

    Parameters
    ----------
    design : callable
        Target -> the design made to it, proved.
    shortfall : callable
        Design -> how far its proof falls short of what it needs (metres), or None
        when it passes.
    start : float
        The first target (a margin, or a safety above one: whatever ``design`` takes).
    step : float
        Added to each raise beyond the shortfall (metres), so that a proof that falls
        short by its sampling is not designed to again.
    rounds : int
        Designs at most.

    Returns
    -------
    The last design.
    """
    target = start
    out = design(target)
    for _ in range(rounds - 1):
        missed = shortfall(out)
        if missed is None:
            break
        target += missed + step
        out = design(target)
    return out
