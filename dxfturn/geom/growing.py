"""Arrays that grow by appending: a buffer doubled when full, so that many small appends
cost what one large one does (the pavement's cells, a route's remembered poses)."""
from __future__ import annotations

import numpy as np


def put(buf: np.ndarray, at: int, values: np.ndarray) -> np.ndarray:
    """``values`` written into ``buf`` from row ``at`` on, the buffer (of any number of
    columns) doubled when full; the buffer, grown or not. Rows past ``at + len(values)``
    are not the caller's."""
    end = at + len(values)
    if end > len(buf):
        grown = np.zeros((max(2 * len(buf), end, 1024),) + buf.shape[1:], buf.dtype)
        grown[:at] = buf[:at]
        buf = grown
    buf[at:end] = values
    return buf
