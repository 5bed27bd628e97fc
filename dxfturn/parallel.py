"""Independent pieces of a run on several cores (``--jobs``), with the same results.

The work is forked, not pickled: the function and its inputs (drawing geometry,
pavement indexes, aircraft) reach the workers through the fork's copy of memory, and
only each piece's result is sent back. Pieces are handed out one at a time and
their results kept in input order, so a run with ``jobs=4`` returns exactly what it
returns with ``jobs=1`` (each piece is computed by the same code on the same inputs).
Where fork is not available the pieces run one after the other.
"""
from __future__ import annotations

import multiprocessing
import os
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Callable, Iterable, Iterator
    from typing import Any

_work = None     # (function, items) of the map in progress, inherited by the workers


def _one(i: int) -> object:
    fn, items = _work
    return fn(items[i])


def available_jobs(jobs: int | None) -> int:
    """The number of workers for ``--jobs``: 0 or None means every core."""
    if not jobs:
        return max(1, os.cpu_count() or 1)
    return max(1, int(jobs))


def map_jobs(fn: Callable[[Any], Any], items: Iterable, jobs: int = 1,
             progress: Callable[[int, int], None] | None = None) -> list:
    """``[fn(x) for x in items]`` on up to ``jobs`` processes.

    Parameters
    ----------
    fn : callable
        Any function (a closure is fine: it is not pickled); its results must pickle.
    items : sequence
    jobs : int
    progress : callable, optional
        Called with (done, total) as results arrive.
    """
    return list(each_job(fn, items, jobs, progress))


def each_job(fn: Callable[[Any], Any], items: Iterable, jobs: int = 1,
             progress: Callable[[int, int], None] | None = None) -> Iterator[Any]:
    """:func:`map_jobs`, each result handed on in input order as it arrives and kept
    nowhere here: the workers are forked once, at the first result asked for, and go on
    with the next pieces while the caller takes one (a fleet's aircraft, each reduced
    as it comes, :func:`dxfturn.pipeline.running.run_each`)."""
    items = list(items)
    jobs = min(available_jobs(jobs), len(items))
    if jobs <= 1 or "fork" not in multiprocessing.get_all_start_methods():
        for n, x in enumerate(items):
            out = fn(x)
            if progress:
                progress(n + 1, len(items))
            yield out
            del out
        return
    global _work
    _work = (fn, items)
    try:
        with multiprocessing.get_context("fork").Pool(jobs) as pool:
            for n, r in enumerate(pool.imap(_one, range(len(items)), chunksize=1)):
                if progress:
                    progress(n + 1, len(items))
                yield r
                del r
    finally:
        _work = None
