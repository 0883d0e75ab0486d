"""Free-free (bremsstrahlung) cooling [erg cm^3 s^-1] per ``n_e sum_i Z_i^2 n_i``.

For H+He gas the ion sum is ``n_HII + n_HeII + 4 n_HeIII``.
"""

from __future__ import annotations

import numpy as np


def gaunt_kwh96(T):
    """Frequency-averaged free-free Gaunt factor ``1.1 + 0.34 exp(-(5.5 - log10 T)^2 / 3)``.

    Source: Katz, Weinberg & Hernquist 1996, ApJS 105, 19, eq. 23 (after
    Spitzer 1978 and Black 1981). Between 1.1 and 1.44 for all T > 0;
    fitted for 1e4–1e9 K.
    """
    log_T = np.log10(np.asarray(T, dtype=float))
    return 1.1 + 0.34 * np.exp(-((5.5 - log_T) ** 2) / 3.0)


def kwh96(T, A):
    """Free-free cooling ``A g_ff(T) T^1/2`` with the KWH96 Gaunt factor.

    Source: KWH96 Table 1 (Katz, Weinberg & Hernquist 1996, ApJS 105, 19)
    with ``A = 1.42e-27``; Cen 1992 and the codes derived from GADGET and
    Grackle use ``A = 1.43e-27`` (see rate-set files). Valid for T >~ 1e4 K
    where the ions exist; finite and positive for every T > 0.
    """
    T = np.asarray(T, dtype=float)
    return A * gaunt_kwh96(T) * np.sqrt(T)
