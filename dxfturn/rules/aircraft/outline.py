"""Plan outlines: mirroring a left half into the closed outline, and finding where one
crosses itself.

An outline is an ``(n, 2)`` array of body-frame points (metres), closed, counter-
clockwise, first point not repeated. The left half runs from the nose tip to the tail
end with y >= 0; only its two ends may lie on the axis.
"""
from __future__ import annotations

from typing import Iterable

import numpy as np


def full_outline(left: Iterable[Iterable[float]]) -> np.ndarray:
    """Mirror a left half (nose to tail) into a closed counter-clockwise outline.

    Points on the axis (y = 0) at either end are not duplicated.
    """
    return mirrored(left)[0]


def mirrored(left: Iterable[Iterable[float]]) -> tuple[np.ndarray, list[str]]:
    """:func:`full_outline` and, per vertex, which point of the left half it comes from."""
    pts = [(float(x), float(y)) for x, y in left]
    right = [(x, -y) for x, y in reversed(pts) if y != 0.0]
    labels = [f"outline.left[{i}]" for i in range(len(pts))]
    labels += [f"the mirror of outline.left[{i}]" for i in reversed(range(len(pts))) if pts[i][1] != 0.0]
    # Middle on-axis points would fold the polygon; only the ends may lie on the axis.
    out = np.array(pts + right, dtype=float)
    if signed_area(out) < 0:
        out = out[::-1].copy()
        labels = labels[::-1]
    return out, labels


def outline_crossing(poly: np.ndarray) -> tuple[int, int] | None:
    """First pair of edges of a closed polygon that cross or touch, else ``None``.

    Edge ``i`` runs from vertex ``i`` to vertex ``i + 1`` (the last back to vertex 0).
    Neighbouring edges share a vertex and do not count; a zero-length edge (a repeated
    vertex) counts as touching its neighbours' neighbours only.
    """
    p = np.asarray(poly, dtype=float)
    n = len(p)
    if n < 4:
        return None
    scale = float(np.max(np.abs(p)))
    eps = 1e-12 * max(scale, 1.0) ** 2
    # every pair of edges at once (an outline has tens of vertices): edge i = a->b,
    # edge j = c->d, for j >= i + 2 and not the closing pair (0, n - 1)
    i, j = np.triu_indices(n, k=2)
    keep = ~((i == 0) & (j == n - 1))
    i, j = i[keep], j[keep]
    a, b, c, d = p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]

    def orient(u: np.ndarray, v: np.ndarray, w: np.ndarray) -> np.ndarray:
        val = (v[:, 0] - u[:, 0]) * (w[:, 1] - u[:, 1]) - (v[:, 1] - u[:, 1]) * (w[:, 0] - u[:, 0])
        return np.where(np.abs(val) <= eps, 0, np.sign(val)).astype(int)

    def on_segment(u: np.ndarray, v: np.ndarray, w: np.ndarray) -> np.ndarray:
        return np.all((np.minimum(u, v) - 1e-12 <= w) & (w <= np.maximum(u, v) + 1e-12), axis=1)

    o1, o2, o3, o4 = orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)
    proper = (o1 != o2) & (o3 != o4) & (o1 != 0) & (o2 != 0) & (o3 != 0) & (o4 != 0)
    touch = (((o1 == 0) & on_segment(a, b, c)) | ((o2 == 0) & on_segment(a, b, d))
             | ((o3 == 0) & on_segment(c, d, a)) | ((o4 == 0) & on_segment(c, d, b)))
    hit = np.flatnonzero(proper | touch)
    # triu_indices runs row by row: the first hit is the loop's first pair
    return (int(i[hit[0]]), int(j[hit[0]])) if len(hit) else None


def signed_area(poly: np.ndarray) -> float:
    """Shoelace area of a closed polygon: positive when it runs counter-clockwise."""
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
