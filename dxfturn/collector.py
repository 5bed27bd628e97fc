"""Python's cyclic garbage collector during a run: ten times fewer of its collections.

A run makes millions of small objects, most of which live as long as the run does (the
drawing's entities, the network, the movements, the poses), and very few reference
cycles. With Python's default thresholds every 700 new container objects start a
collection and every hundredth of those a full one, which traverses the whole heap: on a
check of Krakow's network (A320, default fillets, nothing drawn) the collector took 1.5
of 26 CPU s, 1.25 s in full collections (measured with ``gc.callbacks``); with the first
threshold ten times higher it took 0.35 s, and the peak memory was the same (150 MB).
The results cannot change: the collector only frees objects that nothing can reach.
"""
from __future__ import annotations

import contextlib
import gc
import threading
from typing import Iterator

#: How many times the first generation's threshold is raised during a run.
FACTOR = 10


_lock = threading.Lock()
_open = [0, None]      # blocks open in this process, and the thresholds before the first


@contextlib.contextmanager
def fewer_collections() -> Iterator[None]:
    """The collector's first threshold :data:`FACTOR` times higher inside the block, and
    as it was after it. The thresholds are the process's: runs in several threads of one
    process (a study's threaded workers) or one inside another raise them once, and the
    last to end puts back what was there before the first."""
    with _lock:
        if _open[0] == 0:
            _open[1] = gc.get_threshold()
            gc.set_threshold(_open[1][0] * FACTOR, *_open[1][1:])
        _open[0] += 1
    try:
        yield
    finally:
        with _lock:
            _open[0] -= 1
            if _open[0] == 0:
                gc.set_threshold(*_open[1])


@contextlib.contextmanager
def no_collection() -> Iterator[None]:
    """No collection inside the block: for loading a stored object graph of tens of
    thousands of objects, which makes no garbage, while the heap is large."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()
