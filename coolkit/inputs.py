"""Input checks shared by the public array functions."""

from __future__ import annotations

import numpy as np


def positive_array(name: str, value) -> np.ndarray:
    """``value`` as a float array; ValueError naming the first element that is not finite and > 0."""
    a = np.asarray(value, dtype=float)
    bad = ~(np.isfinite(a) & (a > 0))
    if bad.any():
        i = int(np.flatnonzero(bad.ravel())[0])
        raise ValueError(f"{name}[{i}] = {float(a.ravel()[i])!r} is invalid: must be finite and > 0")
    return a
