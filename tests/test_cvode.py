"""Fast solver against the CVODE reference (exact rates, BDF, tight tolerances).

Problem of issue 4: isochoric cooling from 1e7 K at n_H = 0.1 cm^-3,
starting in collisional ionization equilibrium, down to 1e4 K.

At fixed *time* the comparison is ill-conditioned once the gas collapses
through the 1e5 K cooling peak (T(t) falls by 10x in ~0.2% of the elapsed
time, so a 1e-9 change of the CVODE tolerance moves T there by 5e-7): the
time-sampled test stops at 1e5 K, and the collapse down to 1e4 K is
compared as ion fractions at equal *temperature*, which is well
conditioned (and is what non-equilibrium tables report).
"""

import numpy as np
import pytest

from coolkit.equilibrium import equilibrium
from coolkit.network import Network
from coolkit.solvers import FastSolver, cvode

NET = Network("kwh96")
N_H, T0 = 0.1, 1.0e7
#: Sample times [s]: the track passes 1e5 K at ~5.98e15 s and 1e4 K at ~6.03e15 s.
TIMES = np.concatenate([[0.0], np.logspace(11, np.log10(5.97e15), 40)])
#: Times through the collapse 1e5 K -> 1e4 K.
COLLAPSE = np.linspace(5.975e15, 6.028e15, 40)
SPECIES = ("HI", "HII", "HeI", "HeII", "HeIII", "e")


@pytest.fixture(scope="module")
def reference():
    x0 = equilibrium(T0, N_H).x
    track = cvode.evolve(NET, TIMES, N_H, x0, T=T0, rtol=1e-11)
    assert track.T[-1] > 1e5
    return x0, track


#: Abundances are compared relative to max(x, FLOOR x element): a species below 1e-9 of its
#: element (x_HeI ~ 1e-12 at 1e7 K) is held only to round-off of the conservation sums.
FLOOR = 1e-9


def _max_errors(result, track):
    errs = {"T": np.max(np.abs(result.T / track.T - 1))}
    for s in SPECIES:
        element = NET.y if s.startswith("He") else 1.0
        ref = getattr(track.x, s)
        errs[s] = np.max(np.abs(getattr(result.x, s) - ref) / np.maximum(ref, FLOOR * element))
    return errs


@pytest.mark.parametrize("rtol, bound", [(None, 1e-3), (1e-6, 1e-4)])
def test_fast_matches_cvode_along_isochoric_cooling(reference, rtol, bound):
    x0, track = reference
    solver = FastSolver(NET) if rtol is None else FastSolver(NET, rtol=rtol)
    n = TIMES.size
    # every sample time as its own cell: one call integrates the whole track
    r = solver.advance(TIMES, np.full(n, N_H), {k: np.full(n, getattr(x0, k)) for k in ("HII", "HeII", "HeIII")},
                       T=np.full(n, T0))
    errs = _max_errors(r, track)
    assert max(errs.values()) < bound, errs


def test_fast_matches_cvode_through_the_collapse_at_equal_temperature():
    x0 = equilibrium(T0, N_H).x
    dense = np.concatenate([[0.0], np.linspace(5.9e15, 6.035e15, 8000)])
    track = cvode.evolve(NET, dense, N_H, x0, T=T0, rtol=1e-11)
    n = COLLAPSE.size
    r = FastSolver(NET).advance(COLLAPSE, np.full(n, N_H),
                                {k: np.full(n, getattr(x0, k)) for k in ("HII", "HeII", "HeIII")}, T=np.full(n, T0))
    assert r.T.min() < 1.2e4 and r.T.max() > 8e4
    lnT_ref = np.log(track.T[1:])[::-1]
    for s in SPECIES:
        ref = np.exp(np.interp(np.log(r.T), lnT_ref, np.log(getattr(track.x, s)[1:])[::-1]))
        err = np.max(np.abs(getattr(r.x, s) / ref - 1))
        assert err < 1e-3, (s, err)


def test_cvode_advance_many_cells_matches_evolve(reference):
    x0, track = reference
    out = cvode.advance(NET, TIMES[[5, 20]], [N_H, N_H], {k: [getattr(x0, k)] * 2 for k in ("HII", "HeII", "HeIII")},
                        T=[T0, T0], rtol=1e-11)
    np.testing.assert_allclose(out["T"], track.T[[5, 20]], rtol=1e-8)


def test_cvode_bad_times():
    with pytest.raises(ValueError, match="strictly increasing"):
        cvode.evolve(NET, [0.0, 2.0, 1.0], 1.0, {"HII": 1.0, "HeII": 0.0, "HeIII": NET.y}, T=1e6)


def test_two_output_times_give_two_states():
    """evolve(t=[0, t1]) returns the start and the state at t1 (not CVODE's internal steps)."""
    x0 = equilibrium(T0, N_H).x
    two = cvode.evolve(NET, [0.0, 1e14], N_H, x0, T=T0)
    three = cvode.evolve(NET, [0.0, 5e13, 1e14], N_H, x0, T=T0)
    assert two.t.size == 2 and two.t[-1] == 1e14
    assert two.T[0] == pytest.approx(T0, rel=1e-12) and two.T[-1] == pytest.approx(three.T[-1], rel=1e-8)
