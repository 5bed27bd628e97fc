"""Values remembered for the last owner only: the one implementation of a run's memos
of a network (its corner fits by radius, its drivable states, its joined paths).

A fleet's aircraft ask the same network for the same things again and again; a memo
that held every network a process ever saw would grow with a study's drawings. So a
memo keeps the values of one owner, held (so that it is known by identity, never
mistaken for a later object at the same address) and let go when another is asked for.
It is thread-safe: a study's threaded workers may run two drawings in one process, and
each value goes into, and comes out of, its own owner's memo only.
"""
from __future__ import annotations

import threading
from collections import OrderedDict
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Callable, Hashable
    from typing import Any


class ForLast:
    """A memo of ``key -> value`` for the last owner asked for.

    Parameters
    ----------
    kept : int, optional
        At most this many values are kept, the least recently used let go first;
        None: all of the owner's. 0 keeps nothing (every value made afresh).
    """

    def __init__(self, kept: int | None = None) -> None:
        self.kept = kept
        self._lock = threading.Lock()
        self._held: tuple[Any, OrderedDict] = (None, OrderedDict())

    def get(self, owner: Any, key: Hashable, make: Callable[[], Any]) -> Any:
        """The value of ``key`` for ``owner``, made by ``make()`` (outside the lock: it
        may be long) when it is not remembered."""
        with self._lock:
            held = self._held
            if held[0] is not owner:
                held = self._held = (owner, OrderedDict())
            memo = held[1]
            if key in memo:
                memo.move_to_end(key)
                return memo[key]
        value = make()
        with self._lock:
            memo[key] = value
            while self.kept is not None and len(memo) > self.kept:
                memo.popitem(last=False)
        return value

    def clear(self) -> None:
        """Forget the owner and its values."""
        with self._lock:
            self._held = (None, OrderedDict())
