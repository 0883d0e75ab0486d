"""Neighbour pairs in 1D from sorted positions and binary search.

Sorting costs O(N log N) and each particle's neighbours are the contiguous
run of sorted positions found by ``searchsorted``; building the pair list
costs O(N log N + N_pairs). No Python loop over particles.
"""

from __future__ import annotations

import numpy as np


def gather_pairs(x, radius):
    """All ordered pairs ``(i, j)`` with ``|x_i - x_j| < radius_i`` (includes i = j).

    Parameters
    ----------
    x : ndarray, shape (n,)
        Positions, any order.
    radius : ndarray, shape (n,)
        Search radius of each particle.

    Returns
    -------
    i, j : ndarray of int
        Pair indices, sorted by ``i``.
    """
    n = x.size
    order = np.argsort(x, kind="stable")
    xs = x[order]
    lo = np.searchsorted(xs, x - radius, side="left")
    hi = np.searchsorted(xs, x + radius, side="right")
    count = hi - lo
    i = np.repeat(np.arange(n), count)
    start = np.cumsum(count) - count
    k = np.arange(count.sum()) - np.repeat(start - lo, count)
    j = order[k]
    keep = np.abs(x[i] - x[j]) < radius[i]
    return i[keep], j[keep]


def symmetric_pairs(x, radius):
    """Ordered pairs with ``|x_i - x_j| < max(radius_i, radius_j)``, sorted by ``i``.

    The union of the gather pairs and their transposes, so that both
    ``(i, j)`` and ``(j, i)`` are present (needed for pairwise-symmetric SPH
    forces when smoothing lengths differ).
    """
    n = x.size
    i, j = gather_pairs(x, radius)
    keys = np.unique(np.concatenate([i * n + j, j * n + i]))
    return keys // n, keys % n
