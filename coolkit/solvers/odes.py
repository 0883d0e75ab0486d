"""Right-hand side and analytic Jacobian of the non-equilibrium H/He network.

State of one cell (every solver in :mod:`coolkit.solvers` uses it)::

    s = (x_HII, x_HeII, x_HeIII, w)

with abundances relative to n_H and ``w = T (1 + y + x_e)`` [K], the
thermal energy per hydrogen nucleus in units of (3/2) k_B: the internal
energy density is ``(3/2) n_H k_B w`` for a monatomic ideal gas. The
other species follow exactly from conservation (:mod:`coolkit.species`):
``x_HI = 1 - x_HII``, ``x_HeI = y - x_HeII - x_HeIII``,
``x_e = x_HII + x_HeII + 2 x_HeIII``, so H, He and charge are conserved to
rounding by construction. In ``isothermal`` mode ``w`` is replaced by T
itself (held fixed).

Species equations (Cen 1992, ApJS 78, 341; KWH96 eqs. 28-32, Katz,
Weinberg & Hernquist 1996, ApJS 105, 19), per-particle rates
``ion_X = Gamma_eX n_e + Gamma_gamma,X`` and ``rec_X = alpha_X n_e``::

    dx_HII/dt   = ion_HI x_HI - rec_HII x_HII
    dx_HeIII/dt = ion_HeII x_HeII - rec_HeIII x_HeIII
    dx_HeII/dt  = ion_HeI x_HeI - rec_HeII x_HeII - dx_HeIII/dt

Energy (first law for an ideal monatomic gas, e.g. Shu 1992, The Physics
of Astrophysics II, eq. 1.27): with ``Q = (Lambda_net / n_H) / k_B``
[K s^-1] the net cooling per hydrogen nucleus (every radiative process
of the rate set, Compton, minus photoheating, KWH96 eq. 39, minus the
user's extra heating),

* isochoric, or a prescribed compression ``d ln rho/dt = s``:
  ``dw/dt = (2/3) (s w - Q)`` (the ``p dV`` work, ``p/n_H = k_B w``) with
  ``n_H(t) = n_H(0) exp(s t)``;
* isobaric (``n_H k_B w = p`` fixed, so ``d(u + p/rho) = dq``):
  ``dw/dt = -(2/5) Q`` and ``n_H = p / (k_B w)``.

The rate coefficients are combined into the twelve groups of
:data:`GROUPS` (every process that multiplies the same densities summed
once), which is all the equations need.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import constants
from ..network import Network
from ..rates import PROCESSES
from ..rates.photoionization import PhotoRates

#: Reaction-rate groups [cm^3 s^-1]: collisional ionization and total recombination.
RATE_GROUPS = ("ci_HI", "ci_HeI", "ci_HeII", "rec_HII", "rec_HeII", "rec_HeIII")
#: Cooling groups: ``c_X`` [erg cm^3 s^-1] multiplies n_e n_X; ``c_ee_HeII``
#: [erg cm^6 s^-1] multiplies n_e^2 n_HeII (Cen 1992 HeI 2^3S terms).
COOLING_GROUPS = ("c_HI", "c_HeI", "c_HII", "c_HeII", "c_HeIII", "c_ee_HeII")
GROUPS = RATE_GROUPS + COOLING_GROUPS
#: Which catalogue processes feed each reaction-rate group.
_RATE_SOURCES = {"ci_HI": ("ci_HI",), "ci_HeI": ("ci_HeI",), "ci_HeII": ("ci_HeII",),
                 "rec_HII": ("rr_HII",), "rec_HeII": ("rr_HeII", "dr_HeII"), "rec_HeIII": ("rr_HeIII",)}
#: Free-free cooling multiplies n_e sum_i Z_i^2 n_i (catalogue ``ff_ions``).
_FF_WEIGHTS = {"c_HII": 1.0, "c_HeII": 1.0, "c_HeIII": 4.0}

ISOCHORIC, ISOBARIC, ISOTHERMAL = "isochoric", "isobaric", "isothermal"
MODES = (ISOCHORIC, ISOBARIC, ISOTHERMAL)
#: Energy-equation factors 2/3 (constant volume) and 2/5 (constant pressure)
#: of a monatomic ideal gas: 1/c_v and 1/c_p per particle in units of k_B.
_CV_FACTOR, _CP_FACTOR = 2.0 / 3.0, 2.0 / 5.0


def grouped_coefficients(network: Network, T) -> np.ndarray:
    """The :data:`GROUPS` coefficients at T [K], shape ``(len(GROUPS),) + T.shape``.

    Sums of the rate set's coefficients (absent optional processes are 0);
    cooling processes are assigned to a group by the densities they
    multiply (:data:`coolkit.rates.PROCESSES`).
    """
    k = network.coefficients(T)
    out = {g: np.zeros_like(np.asarray(T, dtype=float)) for g in GROUPS}
    for group, names in _RATE_SOURCES.items():
        for name in names:
            out[group] = out[group] + k[name]
    for name, proc in PROCESSES.items():
        if proc.kind != "cooling":
            continue
        dens = proc.densities
        if dens == ("e", "ff_ions"):
            for group, weight in _FF_WEIGHTS.items():
                out[group] = out[group] + weight * k[name]
        elif dens == ("e", "e", "HeII"):
            out["c_ee_HeII"] = out["c_ee_HeII"] + k[name]
        elif len(dens) == 2 and dens[0] == "e":
            out[f"c_{dens[1]}"] = out[f"c_{dens[1]}"] + k[name]
        else:  # pragma: no cover - guards a catalogue extension
            raise NotImplementedError(f"cooling process {name} multiplies {dens}: no group for it")
    return np.stack([out[g] for g in GROUPS])


def compton_linear(network: Network, z: float) -> tuple[float, float]:
    """Compton cooling per electron as ``A + B T`` [erg s^-1] at redshift z.

    Both Compton forms of :mod:`coolkit.rates.compton` (Peebles 1993
    eq. 6.51; KWH96 eq. 24) are linear in T; the pair is read off the rate
    set and the linearity is verified.
    """
    T = np.array([1.0e2, 1.0e4, 1.0e6])
    c = network.rates.compton(T, z)
    B = (c[2] - c[0]) / (T[2] - T[0])
    A = c[0] - B * T[0]
    if not np.allclose(A + B * T, c, rtol=1e-10, atol=1e-12 * abs(c).max()):
        raise ValueError(f"Compton form {network.rates.compton_form!r} is not linear in T; unsupported")
    return float(A), float(B)


@dataclass
class CellParams:
    """Per-cell constants over one advance (all arrays of shape (n,)).

    ``n_H0``: hydrogen density at the start [cm^-3]; ``pressure``: ``n_H w``
    [K cm^-3] (isobaric: p / k_B); ``dlnrho_dt`` [s^-1]; ``q_extra``: extra
    heating per hydrogen nucleus [erg s^-1]; ``photo``: photo rates per
    cell; ``compton``: (A, B) of :func:`compton_linear`.
    """

    n_H0: np.ndarray
    pressure: np.ndarray
    dlnrho_dt: np.ndarray
    q_extra: np.ndarray
    photo: PhotoRates
    compton: tuple[float, float]

    def take(self, idx) -> "CellParams":
        """The parameters of the cells ``idx``."""
        return CellParams(self.n_H0[idx], self.pressure[idx], self.dlnrho_dt[idx], self.q_extra[idx],
                          PhotoRates(*(p[idx] for p in self.photo)), self.compton)


@dataclass
class Derived:
    """Quantities implied by a state: T [K], n_H [cm^-3] and the six abundances."""

    T: np.ndarray
    n_H: np.ndarray
    HI: np.ndarray
    HeI: np.ndarray
    xe: np.ndarray


def derive(s, t, p: CellParams, y: float, mode: str) -> Derived:
    """Temperature, density and derived abundances of states ``s`` (shape (4, n)) at times t."""
    a, b, c, w = s
    xe = a + b + 2.0 * c
    T = w if mode == ISOTHERMAL else w / (1.0 + y + xe)
    if mode == ISOBARIC:
        n_H = p.pressure / w
    else:
        n_H = p.n_H0 * np.exp(p.dlnrho_dt * t)
    return Derived(T, n_H, 1.0 - a, y - b - c, xe)


def energy_variable(T, x_HII, x_HeII, x_HeIII, y: float, mode: str):
    """The fourth state component (w, or T in isothermal mode) from T and abundances."""
    T = np.asarray(T, dtype=float)
    if mode == ISOTHERMAL:
        return T.copy()
    return T * (1.0 + y + x_HII + x_HeII + 2.0 * x_HeIII)


def rhs(s, t, p: CellParams, k, y: float, mode: str, dk=None, d: Derived | None = None):
    """Time derivative of states ``s`` (shape (4, n)); with ``dk`` also the Jacobian.

    Parameters
    ----------
    s : ndarray (4, n)
        States (see module docstring).
    t : ndarray (n,)
        Time since the start of the advance [s] (compression only).
    p : CellParams
    k : ndarray (len(GROUPS), n)
        Coefficients at the cells' temperatures.
    y : float
        He/H number ratio.
    mode : str
        One of :data:`MODES`.
    dk : ndarray, optional
        dk/dT of the groups; when given, the Jacobian is returned too.
    d : Derived, optional
        Precomputed :func:`derive` of ``s``.

    Returns
    -------
    f : ndarray (4, n)
    J, f_t : ndarray (4, 4, n), (4, n)
        Only with ``dk``: ``J[i, j] = d f_i / d s_j`` and the explicit time
        derivative ``d f / d t`` (non-zero only with compression).
    """
    a, b, c, w = s
    d = derive(s, t, p, y, mode) if d is None else d
    T, n_H, HI, HeI, xe = d.T, d.n_H, d.HI, d.HeI, d.xe
    ci_HI, ci_HeI, ci_HeII, r_HII, r_HeII, r_HeIII, c_HI, c_HeI, c_HII, c_HeII, c_HeIII, c_ee = k
    G = p.photo
    ne = xe * n_H
    ion_H, rec_H = ci_HI * ne + G.Gamma_HI, r_HII * ne
    ion_He1, rec_He2 = ci_HeI * ne + G.Gamma_HeI, r_HeII * ne
    ion_He2, rec_He3 = ci_HeII * ne + G.Gamma_HeII, r_HeIII * ne
    R1 = ion_H * HI - rec_H * a
    R3 = ion_He2 * b - rec_He3 * c
    R2 = ion_He1 * HeI - rec_He2 * b - R3
    S = c_HI * HI + c_HeI * HeI + c_HII * a + c_HeII * b + c_HeIII * c
    ee = c_ee * b
    A_c, B_c = p.compton
    psi = A_c + B_c * T
    heat = G.eps_HI * HI + G.eps_HeI * HeI + G.eps_HeII * b + p.q_extra
    Q = (n_H * xe * S + n_H**2 * xe**2 * ee + xe * psi - heat) / constants.k_B
    if mode == ISOTHERMAL:
        Fw = np.zeros_like(w)
    elif mode == ISOBARIC:
        Fw = -_CP_FACTOR * Q
    else:
        Fw = _CV_FACTOR * (p.dlnrho_dt * w - Q)
    f = np.stack([R1, R2, R3, Fw])
    if dk is None:
        return f
    dci_HI, dci_HeI, dci_HeII, dr_HII, dr_HeII, dr_HeIII, dc_HI, dc_HeI, dc_HII, dc_HeII, dc_HeIII, dc_ee = dk
    # d/dn_e of each reaction rate, and d/dT at fixed n_e.
    E1 = ci_HI * HI - r_HII * a
    E3 = ci_HeII * b - r_HeIII * c
    E2 = ci_HeI * HeI - r_HeII * b - E3
    D1 = (dci_HI * HI - dr_HII * a) * ne
    D3 = (dci_HeII * b - dr_HeIII * c) * ne
    D2 = (dci_HeI * HeI - dr_HeII * b) * ne - D3
    zero = np.zeros_like(a)
    # Partials at fixed T and n_H w.r.t. (a, b, c), including the n_e path
    # (d n_e / d(a, b, c) = n_H (1, 1, 2)).
    P = np.empty((4, 3) + a.shape)
    P[0] = (-ion_H - rec_H + E1 * n_H, E1 * n_H, 2.0 * E1 * n_H)
    P[2] = (E3 * n_H, ion_He2 + E3 * n_H, -rec_He3 + 2.0 * E3 * n_H)
    P[1] = (E2 * n_H, -ion_He1 - rec_He2 - ion_He2 + E2 * n_H, -ion_He1 + rec_He3 + 2.0 * E2 * n_H)
    dQ_a = n_H * (S + xe * (c_HII - c_HI)) + 2.0 * n_H**2 * xe * ee + psi + G.eps_HI
    dQ_b = (n_H * (S + xe * (c_HeII - c_HeI)) + n_H**2 * (2.0 * xe * ee + xe**2 * c_ee)
            + psi + G.eps_HeI - G.eps_HeII)
    dQ_c = n_H * (2.0 * S + xe * (c_HeIII - c_HeI)) + 4.0 * n_H**2 * xe * ee + 2.0 * psi + G.eps_HeI
    dQ_T = n_H * xe * (dc_HI * HI + dc_HeI * HeI + dc_HII * a + dc_HeII * b + dc_HeIII * c) \
        + n_H**2 * xe**2 * dc_ee * b + xe * B_c
    dQ_n = xe * S + 2.0 * n_H * xe**2 * ee
    dQ = np.stack([dQ_a, dQ_b, dQ_c]) / constants.k_B
    dQ_T, dQ_n = dQ_T / constants.k_B, dQ_n / constants.k_B
    if mode == ISOTHERMAL:
        wfac, direct_w = zero, zero
    elif mode == ISOBARIC:
        wfac, direct_w = -_CP_FACTOR + zero, zero
    else:
        wfac, direct_w = -_CV_FACTOR + zero, _CV_FACTOR * p.dlnrho_dt + zero
    P[3] = wfac * dQ
    dF_T = np.stack([D1, D2, D3, wfac * dQ_T])
    dF_n = np.stack([E1 * xe, E2 * xe, E3 * xe, wfac * dQ_n])
    J = np.empty((4, 4) + a.shape)
    if mode == ISOTHERMAL:
        J[:, :3] = P
        J[:, 3] = dF_T
    else:
        N = 1.0 + y + xe
        dT_ds = -T / N
        J[:, 0] = P[:, 0] + dF_T * dT_ds
        J[:, 1] = P[:, 1] + dF_T * dT_ds
        J[:, 2] = P[:, 2] + 2.0 * dF_T * dT_ds
        J[:, 3] = dF_T / N
    J[3, 3] += direct_w
    if mode == ISOBARIC:
        J[:, 3] += dF_n * (-n_H / w)
    f_t = dF_n * (n_H * p.dlnrho_dt) if mode != ISOBARIC else np.zeros_like(f)
    return f, J, f_t

