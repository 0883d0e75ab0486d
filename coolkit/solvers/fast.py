"""Fast batched implicit solver: advance many cells by dt at once.

Method
------
Each cell integrates the network of :mod:`coolkit.solvers.odes` (three
ion abundances and the thermal energy; HI, HeI and electrons follow from
exact conservation) with the two-stage, second-order, L-stable Rosenbrock
method ROS2 of Verwer, Spee, Blom & Hundsdorfer (1999, SIAM J. Sci.
Comput. 20, 1456, eq. 2.3), gamma = 1 + 1/sqrt(2)::

    (I - gamma h J) k1 = f(t, s) + gamma h f_t
    (I - gamma h J) k2 = f(t + h, s + h k1) - 2 k1 - gamma h f_t
    s_new = s + (3/2) h k1 + (1/2) h k2

(the ``f_t`` terms are the non-autonomous form, Hairer & Wanner 1996,
Solving ODEs II, sect. IV.7, eq. 7.4', non-zero only for a prescribed
compression). ``J`` is the analytic Jacobian of the tabulated rates
(:class:`coolkit.solvers.table.RateTable`), one LU factorisation per step
and no Newton iteration. The embedded first-order solution ``s + h k1``
gives the local error estimate ``(h/2)(k1 + k2)``; the step is accepted when
``max_i |err_i| / (atol + rtol |x_i|) <= 1`` over all five species (the
derived HI and HeI included, so minority species are controlled relative to
their own abundance) and ``|err_w| / (rtol w) <= 1``; the next step is
``h * clip(0.9 err^(-1/2), 0.2, 5)`` (Hairer & Wanner 1996, sect. IV.8,
eq. 8.21; growth capped at 1 right after a rejection). A step that would
make any species negative by more than ``atol`` (or T <= 0, or anything
non-finite) is rejected and retried with h/4; tiny negative round-off is
then projected onto the physical simplex, which keeps H, He and charge
conservation exact (the conserved totals are never integrated).

Every cell has its own step size and finishes independently; each pass of
the loop advances all unfinished cells by one (attempted) step with numpy
array operations over that active set. A cell that exceeds ``max_steps``
or whose step falls below ``1e-14 t`` is *failed*: it keeps its input
state and is reported (:class:`ConvergenceError`, or ``result.failed``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..network import Abundances, Network
from .inputs import Cells, check, prepare, specific_energy_per_w
from .linalg import lu_factor, lu_solve
from .odes import ISOCHORIC, ISOTHERMAL, CellParams, derive, rhs
from .table import RateTable

#: ROS2 parameter gamma = 1 + 1/sqrt(2) (Verwer et al. 1999, L-stable choice).
GAMMA = 1.0 + 1.0 / np.sqrt(2.0)
#: Step-size controller (Hairer & Wanner 1996, IV.8): safety factor, limits
#: on the step ratio, and the shrink factor after an infeasible step.
SAFETY, FAC_MIN, FAC_MAX, FAC_INFEASIBLE = 0.9, 0.2, 5.0, 0.25
#: Error-estimate order q = 1 (embedded Euler): exponent -1/(q + 1).
ERR_EXPONENT = -0.5
#: A step shorter than this fraction of the time already advanced is taken
#: as a failure to progress (~100 units of round-off in t).
MIN_STEP_FRACTION = 1.0e-14
#: Defaults: relative tolerance (T and abundances), absolute tolerance on
#: abundances (relative to n_H), temperature floor [K] (the lowest
#: temperature where the rate sets are trusted, coolkit.equilibrium).
RTOL, ATOL, T_FLOOR = 3.0e-5, 1.0e-12, 10.0


class ConvergenceError(RuntimeError):
    """Some cells did not converge; ``indices`` (flat), their input ``state`` and the full ``result``."""

    def __init__(self, indices: np.ndarray, state: dict, result: "AdvanceResult"):
        self.indices, self.state, self.result = indices, state, result
        first = {k: float(v[0]) for k, v in state.items()}
        super().__init__(f"{indices.size} cell(s) failed to converge; first flat index {int(indices[0])} "
                         f"with input state {first}")


@dataclass(frozen=True)
class AdvanceResult:
    """State of every cell after :meth:`FastSolver.advance` (arrays of the input shape).

    Attributes
    ----------
    T : ndarray
        Temperature [K].
    n_H : ndarray
        Hydrogen density [cm^-3] (changes in isobaric mode and with compression).
    x : Abundances
        Abundances relative to n_H (exactly conserving H, He and charge).
    u : ndarray
        Specific internal energy [erg g^-1].
    steps, rejected : ndarray of int
        Accepted and rejected sub-steps per cell.
    failed : ndarray of bool
        Cells that did not converge (they hold their input state).
    """

    T: np.ndarray
    n_H: np.ndarray
    x: Abundances
    u: np.ndarray
    steps: np.ndarray
    rejected: np.ndarray
    failed: np.ndarray


class FastSolver:
    """Batched implicit non-equilibrium solver bound to a :class:`~coolkit.network.Network`.

    Parameters
    ----------
    network : Network
        Rate set, UV background and composition.
    rtol : float
        Relative tolerance of the local error (T and abundances), in (0, 0.1].
    atol : float
        Absolute tolerance on abundances (relative to n_H), > 0.
    T_floor : float
        Temperature floor [K]; cells reaching it stay there.
    max_steps : int
        Maximum sub-steps (accepted + rejected) per cell and call.
    table : RateTable, optional
        Tabulated rates (default: built from ``network``).

    Examples
    --------
    >>> from coolkit.network import Network
    >>> net = Network("kwh96")
    >>> solver = FastSolver(net)
    >>> x = Abundances.from_ionized(1.0, 0.0, net.y, net.y)  # fully ionized
    >>> r = solver.advance(1e13, n_H=[0.1, 1.0], x=x, T=1e6)
    >>> bool((r.T < 1e6).all())
    True
    """

    def __init__(self, network: Network, rtol: float = RTOL, atol: float = ATOL, T_floor: float = T_FLOOR,
                 max_steps: int = 100000, table: RateTable | None = None):
        self.network = network
        self.rtol = float(check("rtol", rtol, 0.0, 0.1, lo_open=True))
        self.atol = float(check("atol", atol, 0.0, 1.0, lo_open=True))
        self.table = RateTable(network) if table is None else table
        self.T_floor = float(check("T_floor", T_floor, self.table.T_min, self.table.T_max))
        self.max_steps = int(check("max_steps", max_steps, 1.0))

    def advance(self, dt, n_H, x, T=None, u=None, z: float = 0.0, mode: str = ISOCHORIC, dlnrho_dt=None,
                heating=None, photo=None, raise_on_failure: bool = True) -> AdvanceResult:
        """Advance every cell by ``dt``.

        Parameters
        ----------
        dt : array_like
            Time step [s], >= 0 (per cell or one value); any length, also
            many cooling times.
        n_H : array_like
            Hydrogen number density at the start [cm^-3], > 0.
        x : Abundances or mapping
            Abundances relative to n_H; only ``HII``, ``HeII``, ``HeIII`` are
            read (HI, HeI and e follow from conservation).
        T, u : array_like
            Temperature [K] or specific internal energy [erg g^-1]; exactly one.
        z : float
            Redshift (CMB, UV background).
        mode : {"isochoric", "isobaric", "isothermal"}
            Constant density (optionally with ``dlnrho_dt``), constant
            pressure, or fixed temperature (chemistry only).
        dlnrho_dt : array_like, optional
            Prescribed d ln(rho)/dt [s^-1] (isochoric mode only): adds the
            p dV work and ``n_H(t) = n_H exp(dlnrho_dt t)``.
        heating : array_like, optional
            Extra heating [erg cm^-3 s^-1] at the starting density, added to
            the energy equation at a fixed rate per unit mass over dt (an
            operator-split hydro source). Negative values cool.
        photo : PhotoRates, optional
            Per-cell photo rates (e.g. attenuated by self-shielding);
            default: the network's background at ``z``.
        raise_on_failure : bool
            Raise :class:`ConvergenceError` if any cell fails (default);
            otherwise report them in ``result.failed``.

        Returns
        -------
        AdvanceResult
            New state; inputs are not modified.
        """
        cells = prepare(self.network, dt, n_H, x, T, u, z, mode, dlnrho_dt, heating, photo)
        s, steps, rejected, failed = self._integrate(cells, mode)
        s = np.where(failed, cells.s0, s)
        result = self._result(cells, s, mode, steps, rejected, failed)
        if raise_on_failure and failed.any():
            idx = np.flatnonzero(failed)
            state = {"T": result.T.ravel()[idx], "n_H": result.n_H.ravel()[idx], "dt": cells.dt[idx],
                     "x_HII": cells.s0[0, idx], "x_HeII": cells.s0[1, idx], "x_HeIII": cells.s0[2, idx]}
            raise ConvergenceError(idx, state, result)
        return result

    # -- integration ---------------------------------------------------------------------------

    def _integrate(self, cells: Cells, mode: str):
        y = self.network.y
        s = cells.s0.copy()
        n = s.shape[1]
        t = np.zeros(n)
        steps = np.zeros(n, dtype=np.int64)
        rejected = np.zeros(n, dtype=np.int64)
        failed = np.zeros(n, dtype=bool)
        grow = np.full(n, FAC_MAX)
        active = np.flatnonzero(cells.dt > 0)
        h = self._initial_step(s[:, active], cells.params.take(active), cells.dt[active], mode)
        h_all = np.zeros(n)
        h_all[active] = h
        while active.size:
            p = cells.params.take(active)
            s_a, t_a, dt_a = s[:, active], t[active], cells.dt[active]
            h = np.minimum(h_all[active], dt_a - t_a)
            s_new, err, feasible = self._step(s_a, t_a, h, p, mode, y)
            accept = feasible & (err <= 1.0)
            ok = active[accept]
            s[:, ok] = s_new[:, accept]
            last = accept & (h >= dt_a - t_a)
            t[ok] = np.where(last[accept], dt_a[accept], t_a[accept] + h[accept])
            steps[ok] += 1
            rejected[active[~accept]] += 1
            with np.errstate(divide="ignore", invalid="ignore"):
                fac = np.clip(SAFETY * err**ERR_EXPONENT, FAC_MIN, grow[active])
            fac = np.where(feasible & np.isfinite(fac), fac, FAC_INFEASIBLE)
            h_all[active] = h * fac
            grow[active] = np.where(accept, FAC_MAX, 1.0)
            too_many = (steps[active] + rejected[active]) >= self.max_steps
            t_now = t[active]
            stalled = t_now + h * fac <= t_now * (1.0 + MIN_STEP_FRACTION)
            bad = ~last & (too_many | stalled)
            failed[active[bad]] = True
            active = active[~last & ~bad]
        return s, steps, rejected, failed

    def _initial_step(self, s, p: CellParams, dt, mode):
        """First trial step: the time over which f changes any component by rtol^-1/2
        tolerance units (a second-order local error of about one unit), capped at dt. The
        controller corrects it after one trial (measured cheaper than a curvature estimate
        from J f, Hairer, Norsett & Wanner 1993, sect. II.4, on the benchmark cells)."""
        if s.shape[1] == 0:
            return np.zeros(0)
        f = self._evaluate(s, np.zeros(s.shape[1]), p, mode, self.network.y, jac=False)
        rate = self._error_norm(f, s, s, self.network.y)
        with np.errstate(divide="ignore"):
            h0 = np.where(rate > 0, 1.0 / (np.sqrt(self.rtol) * rate), np.inf)
        return np.minimum(h0, dt)

    def _error_norm(self, err, s_old, s_new, y):
        """``max |err_i| / (atol + rtol |x_i|)`` over all five species and ``|err_w| / (rtol w)``.

        The HI and HeI errors are those of the derived species (err of x_HI = -err of x_HII,
        err of x_HeI = -(err x_HeII + err x_HeIII)): the minority species of each element
        is controlled relative to its own abundance, not to the element total.
        """
        def mag(v_old, v_new):
            return np.maximum(np.abs(v_old), np.abs(v_new))

        a0, b0, c0, w0 = s_old
        a1, b1, c1, w1 = s_new
        ratios = (
            np.abs(err[0]) / (self.atol + self.rtol * np.minimum(mag(a0, a1), mag(1.0 - a0, 1.0 - a1))),
            np.abs(err[1]) / (self.atol + self.rtol * mag(b0, b1)),
            np.abs(err[2]) / (self.atol + self.rtol * mag(c0, c1)),
            np.abs(err[1] + err[2]) / (self.atol + self.rtol * mag(y - b0 - c0, y - b1 - c1)),
            np.abs(err[3]) / (self.rtol * mag(w0, w1)),
        )
        return np.maximum.reduce(ratios)

    def _evaluate(self, s, t, p, mode, y, jac):
        d = derive(s, t, p, y, mode)
        k, dk = self.table(d.T)
        return rhs(s, t, p, k, y, mode, dk=dk if jac else None, d=d)

    def _step(self, s, t, h, p: CellParams, mode: str, y: float):
        """One ROS2 step of every cell: new states, error norms, feasibility."""
        f, J, f_t = self._evaluate(s, t, p, mode, y, jac=True)
        w = s[3]
        # Solve in variables scaled by (1, 1, 1, w) so every entry is O(1).
        Js = J.copy()
        Js[3] /= w
        Js[:, 3] *= w
        M = -GAMMA * h * Js
        M[np.arange(4), np.arange(4)] += 1.0
        LU, piv = lu_factor(M)
        gh_ft = GAMMA * h * f_t
        k1 = lu_solve(LU, piv, _scaled(f + gh_ft, w))
        k1[3] *= w
        with np.errstate(all="ignore"):
            s1 = s + h * k1
            f1 = self._evaluate(s1, t + h, p, mode, y, jac=False)
            k2 = lu_solve(LU, piv, _scaled(f1 - 2.0 * k1 - gh_ft, w))
            k2[3] *= w
            s_new = s + h * (1.5 * k1 + 0.5 * k2)
            err_vec = 0.5 * h * (k1 + k2)
            err = self._error_norm(err_vec, s, s_new, y)
        feasible, s_new = self._project(s_new, y, mode)
        feasible &= np.isfinite(err)
        return s_new, err, feasible

    def _project(self, s, y, mode):
        """Reject clearly unphysical states; clip round-off onto the simplex (conserving exactly)."""
        a, b, c, w = s
        tol = self.atol
        feasible = (np.isfinite(s).all(axis=0) & (a >= -tol) & (a <= 1.0 + tol) & (b >= -tol) & (c >= -tol)
                    & (b + c <= y + tol) & (w > 0))
        a = np.clip(a, 0.0, 1.0)
        b = np.maximum(b, 0.0)
        c = np.maximum(c, 0.0)
        he = b + c
        shrink = np.where(he > y, y / np.where(he > 0, he, 1.0), 1.0)
        b, c = b * shrink, c * shrink
        if mode != ISOTHERMAL:
            w = np.maximum(w, self.T_floor * (1.0 + y + a + b + 2.0 * c))
        return feasible, np.stack([a, b, c, w])

    def _result(self, cells: Cells, s, mode, steps, rejected, failed) -> AdvanceResult:
        y = self.network.y
        d = derive(s, cells.dt, cells.params, y, mode)
        x = Abundances.from_ionized(s[0], s[1], s[2], y)
        w = s[3] if mode != ISOTHERMAL else s[3] * (1.0 + y + d.xe)
        T, n_H, u = d.T, d.n_H, w * specific_energy_per_w(y)
        # Cells that did not move (dt = 0, or failed) return their input values bit for bit.
        same = failed | (cells.dt == 0)
        n_H = np.where(same, cells.params.n_H0, n_H)
        if cells.T_in is not None:
            T = np.where(same, cells.T_in, T)
        if cells.u_in is not None:
            u = np.where(same, cells.u_in, u)
        shp = cells.shape
        return AdvanceResult(
            T=T.reshape(shp), n_H=n_H.reshape(shp), x=Abundances(*(v.reshape(shp) for v in x)),
            u=u.reshape(shp), steps=steps.reshape(shp),
            rejected=rejected.reshape(shp), failed=failed.reshape(shp))


def _scaled(v, w):
    out = v.copy()
    out[3] = out[3] / w
    return out


def advance(dt, n_H, x, T=None, u=None, z: float = 0.0, rates="kwh96", uvb=None, X: float = 0.76,
            case: str | None = None, mode: str = ISOCHORIC, **kwargs) -> AdvanceResult:
    """One-call form of :meth:`FastSolver.advance` (builds the network and rate table each call).

    ``kwargs`` go to :meth:`FastSolver.advance` (``dlnrho_dt``, ``heating``,
    ``photo``, ``raise_on_failure``) or to :class:`FastSolver` (``rtol``,
    ``atol``, ``T_floor``, ``max_steps``).
    """
    solver_keys = {"rtol", "atol", "T_floor", "max_steps"}
    solver = FastSolver(Network(rates, uvb, X, case), **{k: v for k, v in kwargs.items() if k in solver_keys})
    return solver.advance(dt, n_H, x, T, u, z, mode, **{k: v for k, v in kwargs.items() if k not in solver_keys})


__all__ = ["AdvanceResult", "ConvergenceError", "FastSolver", "advance"]
