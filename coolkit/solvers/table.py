"""Rate coefficients tabulated in log T, with their temperature derivatives.

The fast solver evaluates the twelve coefficient groups of
:data:`coolkit.solvers.odes.GROUPS` many times per step; evaluating every
published fit (exponentials, powers) each time costs more than the rest of
the step. :class:`RateTable` tabulates ``ln k`` against ``ln T`` on a
uniform grid and interpolates with cubic Hermite polynomials (e.g. Press
et al. 2007, Numerical Recipes 3rd ed., sect. 3.5), using node slopes
``d ln k / d ln T`` from central differences of the exact fits. The
interpolant and its derivative are continuous, so the Jacobian is the exact
derivative of the interpolated rates. The interpolation error scales as
``h^4 max|d^4 ln k / d (ln T)^4| / 384`` (h the grid step): with the
default 200 points per decade it is below 1e-8 relative for every built-in
rate set above 1e4 K (measured by the test suite), except within one table
interval of a discontinuity of a fit (e.g. the 5500 K switch of the
Abel et al. 1997 HII recombination), where the cubic bridges the jump.

The lookup is one fused numba kernel (one pass over the cells, no
temporaries); the pure-numpy path :meth:`RateTable.lookup_numpy` gives the
same numbers and is used when numba is not installed. The benchmark
(``benchmarks/bench_solvers.py``) measured the kernel ~8x faster than the
numpy path on 1e5 cells, where the lookup dominated a solver step.

Coefficients below :data:`K_FLOOR` (physically zero: Boltzmann factors
that underflow) are tabulated as ``K_FLOOR``. Temperatures outside the
table are evaluated at its edge.
"""

from __future__ import annotations

import numpy as np

try:
    import numba
except ImportError:  # pragma: no cover - numba is a soft dependency
    numba = None

from ..network import Network
from .odes import GROUPS, grouped_coefficients

#: Smallest tabulated coefficient; smaller values are set to it so that
#: ln k stays finite (any rate times any density below this is negligible:
#: 1e-300 cm^3 s^-1 x (1e10 cm^-3)^2 is far below every other term).
K_FLOOR = 1.0e-300
#: Default table range [K]: the range over which the rate sets are trusted.
T_MIN, T_MAX = 10.0, 1.0e9
#: Default number of grid points per decade of T.
POINTS_PER_DEX = 200
#: Relative step in ln T of the central difference for node slopes
#: (truncation ~ step^2, rounding ~ 1e-16 / step: both ~1e-10 here).
_SLOPE_STEP = 1.0e-5


class RateTable:
    """Cubic Hermite table of the coefficient groups in (ln T, ln k).

    Parameters
    ----------
    network : Network
        Source of the exact coefficients.
    T_min, T_max : float
        Table range [K].
    points_per_dex : int
        Grid density.
    """

    def __init__(self, network: Network, T_min: float = T_MIN, T_max: float = T_MAX,
                 points_per_dex: int = POINTS_PER_DEX):
        if not (0.0 < T_min < T_max):
            raise ValueError(f"T_min={T_min!r}, T_max={T_max!r}: need 0 < T_min < T_max")
        if int(points_per_dex) < 10:
            raise ValueError(f"points_per_dex={points_per_dex!r} is invalid: must be an integer >= 10")
        n = int(np.ceil(np.log10(T_max / T_min) * int(points_per_dex))) + 1
        self.lnT0 = np.log(T_min)
        self.h = (np.log(T_max) - self.lnT0) / (n - 1)
        self.T_min, self.T_max = float(T_min), float(T_max)
        lnT = self.lnT0 + self.h * np.arange(n)

        def lnk(x):
            return np.log(np.maximum(grouped_coefficients(network, np.exp(x)), K_FLOOR))

        f = lnk(lnT)
        m = (lnk(lnT + _SLOPE_STEP) - lnk(lnT - _SLOPE_STEP)) / (2.0 * _SLOPE_STEP) * self.h
        f0, f1, m0, m1 = f[:, :-1], f[:, 1:], m[:, :-1], m[:, 1:]
        # p(t) = f0 + m0 t + (3(f1-f0) - 2m0 - m1) t^2 + (2(f0-f1) + m0 + m1) t^3, t in [0, 1]
        coef = np.stack([f0, m0, 3.0 * (f1 - f0) - 2.0 * m0 - m1, 2.0 * (f0 - f1) + m0 + m1])
        # (power x group, interval): one gather along the last axis per lookup
        self._coef = np.ascontiguousarray(coef.reshape(4 * len(GROUPS), n - 1))
        self._coef_rows = np.ascontiguousarray(self._coef.T)  # one cache-friendly row per interval
        self._n_int = n - 1

    def __call__(self, T) -> tuple[np.ndarray, np.ndarray]:
        """Coefficients and dk/dT at T (1-D array), each of shape (len(GROUPS), n)."""
        if _lookup_kernel is None:  # pragma: no cover
            return self.lookup_numpy(T)
        T = np.ascontiguousarray(T, dtype=float)
        k = np.empty((len(GROUPS), T.size))
        dk = np.empty_like(k)
        _lookup_kernel(self._coef_rows, self.lnT0, self.h, self.T_min, self.T_max, T, k, dk)
        return k, dk

    def lookup_numpy(self, T) -> tuple[np.ndarray, np.ndarray]:
        """Same as calling the table, with numpy array operations only."""
        T = np.asarray(T, dtype=float)
        lnT = np.log(np.clip(T, self.T_min, self.T_max))
        u = (lnT - self.lnT0) / self.h
        i = np.minimum(u.astype(np.intp), self._n_int - 1)
        t = u - i
        c = self._coef[:, i].reshape(4, len(GROUPS), -1)
        p = c[0] + t * (c[1] + t * (c[2] + t * c[3]))
        dp = c[1] + t * (2.0 * c[2] + 3.0 * t * c[3])
        k = np.exp(p)
        inside = (T > self.T_min) & (T < self.T_max)
        return k, k * (dp / self.h) * np.where(inside, 1.0 / T, 0.0)


def _lookup(coef, lnT0, h, T_min, T_max, T, k, dk):  # pragma: no cover - compiled by numba
    n_groups = k.shape[0]
    n_int = coef.shape[0]
    for j in range(T.size):
        Tj = min(max(T[j], T_min), T_max)
        u = (np.log(Tj) - lnT0) / h
        i = min(int(u), n_int - 1)
        t = u - i
        inv = 1.0 / (T[j] * h) if (T[j] > T_min) and (T[j] < T_max) else 0.0
        for g in range(n_groups):
            c0 = coef[i, g]
            c1 = coef[i, n_groups + g]
            c2 = coef[i, 2 * n_groups + g]
            c3 = coef[i, 3 * n_groups + g]
            v = np.exp(c0 + t * (c1 + t * (c2 + t * c3)))
            k[g, j] = v
            dk[g, j] = v * (c1 + t * (2.0 * c2 + 3.0 * t * c3)) * inv


_lookup_kernel = None if numba is None else numba.njit(cache=True, fastmath=False)(_lookup)
