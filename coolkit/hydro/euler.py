"""Ideal-gas 1D Euler equations: variables, fluxes, sound speed.

Conserved variables ``U = (rho, rho v, E)`` with total energy density
``E = rho (u + v^2/2)`` and primitive variables ``W = (rho, v, p)``; the
ideal-gas closure ``p = (gamma - 1) rho u`` (Toro 2009, *Riemann Solvers and
Numerical Methods for Fluid Dynamics*, 3rd ed., ch. 1.2 and eqs. 3.1-3.3).
Arrays have shape ``(3, N)``.
"""

from __future__ import annotations

import numpy as np


def conserved(rho, v, p, gamma):
    """Conserved ``U = (rho, rho v, E)`` from primitives (Toro eq. 1.66)."""
    rho = np.asarray(rho, dtype=float)
    return np.array([rho, rho * v, p / (gamma - 1.0) + 0.5 * rho * v * v])


def primitive(U, gamma):
    """Primitives ``(rho, v, p)`` from conserved ``U`` (Toro eq. 1.66)."""
    rho = U[0]
    v = U[1] / rho
    p = (gamma - 1.0) * (U[2] - 0.5 * rho * v * v)
    return rho, v, p


def flux(rho, v, p, gamma):
    """Physical flux ``F(U) = (rho v, rho v^2 + p, v (E + p))`` (Toro eq. 3.2)."""
    E = p / (gamma - 1.0) + 0.5 * rho * v * v
    return np.array([rho * v, rho * v * v + p, v * (E + p)])


def sound_speed(rho, p, gamma):
    """Adiabatic sound speed ``a = sqrt(gamma p / rho)`` (Toro eq. 1.36)."""
    return np.sqrt(gamma * p / rho)
