"""HLLC approximate Riemann solver (Toro 2009, ch. 10.4-10.6).

Wave speeds from the pressure-based estimate (Toro eqs. 10.59-10.62) with
the PVRS star pressure (eq. 10.67); contact speed S* (eq. 10.37); star
states (eq. 10.39); the flux (eqs. 10.38, 10.71).
"""

from __future__ import annotations

import numpy as np

from .euler import conserved, flux, sound_speed


def hllc_flux(rho_l, v_l, p_l, rho_r, v_r, p_r, gamma):
    """HLLC numerical flux at interfaces with left/right primitive states.

    Parameters
    ----------
    rho_l, v_l, p_l, rho_r, v_r, p_r : ndarray
        Primitive states on either side of each interface, shape ``(M,)``.
    gamma : float
        Ratio of specific heats.

    Returns
    -------
    ndarray, shape ``(3, M)``
        Flux of ``(rho, rho v, E)``.
    """
    a_l = sound_speed(rho_l, p_l, gamma)
    a_r = sound_speed(rho_r, p_r, gamma)
    p_pvrs = 0.5 * (p_l + p_r) - 0.125 * (v_r - v_l) * (rho_l + rho_r) * (a_l + a_r)  # eq. 10.67
    p_star = np.maximum(0.0, p_pvrs)
    gq = (gamma + 1.0) / (2.0 * gamma)
    q_l = np.where(p_star > p_l, np.sqrt(1.0 + gq * (p_star / p_l - 1.0)), 1.0)  # eq. 10.61
    q_r = np.where(p_star > p_r, np.sqrt(1.0 + gq * (p_star / p_r - 1.0)), 1.0)
    s_l = v_l - a_l * q_l   # eq. 10.60
    s_r = v_r + a_r * q_r
    m_l = rho_l * (s_l - v_l)
    m_r = rho_r * (s_r - v_r)
    s_star = (p_r - p_l + v_l * m_l - v_r * m_r) / (m_l - m_r)  # eq. 10.37

    U_l = conserved(rho_l, v_l, p_l, gamma)
    U_r = conserved(rho_r, v_r, p_r, gamma)
    F_l = flux(rho_l, v_l, p_l, gamma)
    F_r = flux(rho_r, v_r, p_r, gamma)

    def star(U, rho, v, p, s, m):  # eq. 10.39
        fac = m / (s - s_star)
        return fac * np.array([np.ones_like(rho), s_star,
                               U[2] / rho + (s_star - v) * (s_star + p / m)])

    Fs_l = F_l + s_l * (star(U_l, rho_l, v_l, p_l, s_l, m_l) - U_l)  # eq. 10.38
    Fs_r = F_r + s_r * (star(U_r, rho_r, v_r, p_r, s_r, m_r) - U_r)
    return np.where(s_l >= 0.0, F_l,
                    np.where(s_star >= 0.0, Fs_l,
                             np.where(s_r > 0.0, Fs_r, F_r)))
