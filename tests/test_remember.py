"""The memo kept for the last owner only (:class:`dxfturn.remember.ForLast`)."""
from __future__ import annotations

import threading

from dxfturn.remember import ForLast


def test_values_are_the_last_owners_and_the_least_recently_used_go_first():
    memo, made = ForLast(kept=2), []

    def make(owner, key):
        made.append((owner, key))
        return (owner, key)

    a, b = object(), object()
    assert memo.get(a, 1, lambda: make("a", 1)) == ("a", 1)
    assert memo.get(a, 1, lambda: make("a", 1)) == ("a", 1) and len(made) == 1
    memo.get(a, 2, lambda: make("a", 2))
    memo.get(a, 1, lambda: make("a", 1))          # 1 used last: 2 goes first
    memo.get(a, 3, lambda: make("a", 3))
    assert memo.get(a, 1, lambda: make("a", 1)) == ("a", 1) and len(made) == 3
    memo.get(a, 2, lambda: make("a", 2))
    assert len(made) == 4
    # another owner: the first one's values are let go, never handed to it
    assert memo.get(b, 1, lambda: make("b", 1)) == ("b", 1)
    assert memo.get(a, 1, lambda: make("a", 1)) == ("a", 1) and len(made) == 6
    nothing = ForLast(kept=0)
    nothing.get(a, 1, lambda: make("a", 1))
    nothing.get(a, 1, lambda: make("a", 1))
    assert len(made) == 8


def test_threads_with_two_owners_get_their_own_values():
    """A study's threaded workers may run two drawings in one process: each thread's
    values come from its own owner's memo, however the threads interleave."""
    memo = ForLast(kept=4)
    owners = [object(), object()]
    wrong = []

    def work(n: int) -> None:
        for i in range(2000):
            value = memo.get(owners[n], i % 7, lambda: (n, i % 7))
            if value != (n, i % 7):
                wrong.append(value)

    threads = [threading.Thread(target=work, args=(n,)) for n in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not wrong
