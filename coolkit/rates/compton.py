"""Compton cooling (T > T_CMB) or heating (T < T_CMB) of electrons by the CMB.

Returned per free electron, in erg s^-1: the volumetric rate is ``n_e``
times this value (positive = cooling).
"""

from __future__ import annotations

import numpy as np

from .. import constants

#: Compton coupling ``4 sigma_T a_rad k_B / (m_e c)`` [erg s^-1 K^-5]
#: (Peebles 1993, Principles of Physical Cosmology, eq. 6.51; Weymann 1965,
#: Phys. Fluids 8, 2112), from the CODATA constants in :mod:`coolkit.constants`.
COMPTON_COEFFICIENT = 4.0 * constants.sigma_T * constants.a_rad * constants.k_B / (constants.m_e * constants.c)


def compton_general(T, z, T_cmb0=constants.T_CMB0):
    """Compton cooling per electron ``4 sigma_T a T_CMB^4 k_B (T - T_CMB) / (m_e c)``.

    ``T_CMB = T_cmb0 (1 + z)``. Negative (heating) when T < T_CMB.
    Source: Weymann 1965, Phys. Fluids 8, 2112; Peebles 1993 eq. 6.51;
    the form used by Grackle, GIZMO/Arepo and SWIFT. Non-relativistic
    (valid for k_B T << m_e c^2, i.e. T << 6e9 K).

    Parameters
    ----------
    T : array_like
        Gas (electron) temperature [K].
    z : float or array_like
        Redshift, >= 0.
    T_cmb0 : float
        CMB temperature today [K]; default 2.7255 K (Fixsen 2009).
    """
    T = np.asarray(T, dtype=float)
    T_cmb = T_cmb0 * (1.0 + np.asarray(z, dtype=float))
    return COMPTON_COEFFICIENT * T_cmb**4 * (T - T_cmb)


def compton_kwh96(T, z, A=5.41e-36):
    """KWH96 Compton cooling per electron ``A T (1 + z)^4`` (no heating term).

    Source: Katz, Weinberg & Hernquist 1996, ApJS 105, 19, eq. 24;
    ``A = 5.41e-36`` erg s^-1 K^-1 equals the general coefficient times
    (2.7 K)^4, and the ``- T_CMB`` term is omitted, so it never heats.
    """
    T = np.asarray(T, dtype=float)
    return A * T * (1.0 + np.asarray(z, dtype=float)) ** 4
