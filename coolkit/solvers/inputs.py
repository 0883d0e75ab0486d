"""Validation and conversion of the cell arrays every solver accepts.

Bad input raises ``ValueError`` naming the argument, the first bad (flat)
index, its value and the accepted range. Inputs are never modified.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import constants
from ..network import Abundances, Network
from ..rates.photoionization import PhotoRates
from .odes import ISOBARIC, ISOCHORIC, ISOTHERMAL, MODES, CellParams, compton_linear, energy_variable

#: Slack on ``x_HeII + x_HeIII <= y`` and ``x_HII <= 1`` (rounding of the caller's arithmetic).
_CONSERVATION_SLACK = 1.0e-12


def check(name: str, value, lo=-np.inf, hi=np.inf, lo_open=False, accepted: str = "") -> np.ndarray:
    """``value`` as a float array; ValueError at the first element outside [lo, hi] or non-finite."""
    a = np.asarray(value, dtype=float)
    ok = np.isfinite(a) & (a <= hi) & ((a > lo) if lo_open else (a >= lo))
    if not ok.all():
        i = int(np.flatnonzero(~ok.ravel())[0])
        rng = accepted or f"{'(' if lo_open else '['}{lo:g}, {hi:g}]"
        raise ValueError(f"{name}[{i}] = {float(a.ravel()[i])!r} is invalid: accepted range {rng}")
    return a


def specific_energy_per_w(y: float) -> float:
    """``u / w`` [erg g^-1 K^-1]: u = (3/2) k_B w / (m_H (1 + 4 y)) (mass per H nucleus, He = 4 m_H)."""
    return 1.5 * constants.k_B / (constants.m_H * (1.0 + 4.0 * y))


def ionized_abundances(x) -> tuple:
    """(x_HII, x_HeII, x_HeIII) from an :class:`Abundances` or a mapping with those keys."""
    if isinstance(x, Abundances):
        return x.HII, x.HeII, x.HeIII
    try:
        return x["HII"], x["HeII"], x["HeIII"]
    except (KeyError, TypeError, IndexError):
        raise ValueError("x must be an Abundances or a mapping with keys 'HII', 'HeII', 'HeIII' "
                         "(abundances relative to n_H)") from None


@dataclass
class Cells:
    """Flattened, validated cells: initial states, per-cell constants, step lengths."""

    shape: tuple
    s0: np.ndarray  # (4, n)
    params: CellParams
    dt: np.ndarray
    T_in: np.ndarray | None = None
    u_in: np.ndarray | None = None


def prepare(network: Network, dt, n_H, x, T=None, u=None, z=0.0, mode=ISOCHORIC, dlnrho_dt=None,
            heating=None, photo: PhotoRates | None = None) -> Cells:
    """Validate and broadcast solver inputs (see :meth:`coolkit.solvers.FastSolver.advance`)."""
    if mode not in MODES:
        raise ValueError(f"mode={mode!r} is invalid; accepted: {', '.join(MODES)}")
    if (T is None) == (u is None):
        raise ValueError("give exactly one of T (temperature [K]) or u (specific internal energy [erg/g])")
    if dlnrho_dt is not None and mode != ISOCHORIC:
        raise ValueError(f"dlnrho_dt is only accepted with mode='isochoric' (got mode={mode!r})")
    z = float(check("z", z, lo=0.0))
    y = network.y
    x_HII, x_HeII, x_HeIII = ionized_abundances(x)
    arrays = {
        "dt": check("dt", dt, lo=0.0),
        "n_H": check("n_H", n_H, lo=0.0, lo_open=True),
        "x_HII": check("x_HII", x_HII, 0.0, 1.0 + _CONSERVATION_SLACK),
        "x_HeII": check("x_HeII", x_HeII, 0.0, y * (1 + _CONSERVATION_SLACK) + _CONSERVATION_SLACK),
        "x_HeIII": check("x_HeIII", x_HeIII, 0.0, y * (1 + _CONSERVATION_SLACK) + _CONSERVATION_SLACK),
        "heat": check("heating", 0.0 if heating is None else heating, accepted="finite [erg cm^-3 s^-1]"),
        "s": check("dlnrho_dt", 0.0 if dlnrho_dt is None else dlnrho_dt, accepted="finite [s^-1]"),
    }
    if T is not None:
        arrays["T"] = check("T", T, lo=0.0, lo_open=True)
    else:
        arrays["u"] = check("u", u, lo=0.0, lo_open=True)
    photo = network.photo_rates(z) if photo is None else photo
    names = ("Gamma_HI", "Gamma_HeI", "Gamma_HeII", "eps_HI", "eps_HeI", "eps_HeII")
    for name, value in zip(names, photo):
        arrays[name] = check(f"photo.{name}", value, lo=0.0)
    try:
        b = np.broadcast_arrays(*arrays.values())
    except ValueError:
        shapes = {k: np.shape(v) for k, v in arrays.items()}
        raise ValueError(f"cell arrays do not broadcast to one shape: {shapes}") from None
    shape = b[0].shape
    a = {k: np.ascontiguousarray(v).ravel() for k, v in zip(arrays, b)}
    he_total = a["x_HeII"] + a["x_HeIII"]
    bad = he_total > y * (1 + _CONSERVATION_SLACK) + _CONSERVATION_SLACK
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(f"x_HeII + x_HeIII [{i}] = {float(he_total[i])!r} is invalid: accepted range [0, y = {y:g}]")
    x_HII = np.minimum(a["x_HII"], 1.0)
    scale = np.where(bad, 1.0, np.minimum(1.0, y / np.where(he_total > 0, he_total, 1.0)))
    x_HeII, x_HeIII = a["x_HeII"] * scale, a["x_HeIII"] * scale
    if "T" in a:
        w = energy_variable(a["T"], x_HII, x_HeII, x_HeIII, y, mode)
    else:
        w = a["u"] / specific_energy_per_w(y)
        if mode == ISOTHERMAL:
            w = w / (1.0 + y + x_HII + x_HeII + 2.0 * x_HeIII)
    s0 = np.stack([x_HII, x_HeII, x_HeIII, w])
    params = CellParams(
        n_H0=a["n_H"], pressure=a["n_H"] * w if mode == ISOBARIC else np.zeros_like(w),
        dlnrho_dt=a["s"], q_extra=a["heat"] / a["n_H"],
        photo=PhotoRates(*(a[nm] for nm in names)), compton=compton_linear(network, z))
    return Cells(shape, s0, params, a["dt"], a.get("T"), a.get("u"))
