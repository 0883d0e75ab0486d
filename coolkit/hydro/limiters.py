"""Slope limiters for MUSCL reconstruction (Toro 2009, ch. 13.8 and 14.4).

Each limiter takes the backward and forward differences ``dl = W_i - W_{i-1}``
and ``dr = W_{i+1} - W_i`` and returns the limited slope (per cell), which is
zero at extrema (TVD region of Sweby 1984, Toro Fig. 13.12).
"""

from __future__ import annotations

import numpy as np


def minmod(dl, dr):
    """Minmod slope (Roe 1985; Toro eq. 14.44 with beta = 1)."""
    return np.where(dl * dr > 0.0, np.sign(dl) * np.minimum(np.abs(dl), np.abs(dr)), 0.0)


def van_leer(dl, dr):
    """Van Leer (1974) harmonic-mean slope ``2 dl dr / (dl + dr)`` (Toro eq. 14.54)."""
    prod = dl * dr
    return np.where(prod > 0.0, 2.0 * prod / np.where(prod > 0.0, dl + dr, 1.0), 0.0)


def monotonized_central(dl, dr):
    """Monotonized-central slope ``minmod(2 dl, (dl + dr)/2, 2 dr)`` (van Leer 1977)."""
    c = 0.5 * (dl + dr)
    m = np.minimum(np.minimum(2.0 * np.abs(dl), 2.0 * np.abs(dr)), np.abs(c))
    return np.where(dl * dr > 0.0, np.sign(c) * m, 0.0)


LIMITERS = {"minmod": minmod, "van_leer": van_leer, "mc": monotonized_central}
