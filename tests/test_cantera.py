"""Fast solver against a Cantera reactor network built from the same rate-set file (fixed T)."""

import numpy as np
import pytest

from coolkit.network import Network
from coolkit.solvers import FastSolver
from coolkit.solvers.cantera_net import evolve, mechanism_yaml

SPECIES = ("HI", "HII", "HeI", "HeII", "HeIII", "e")


@pytest.mark.parametrize("rates, uvb, T, nH", [
    ("kwh96", None, 3e4, 1.0),
    ("hg97", None, 2e5, 0.1),
    ("abel97", "powerlaw:J21=0.1,alpha=1", 1.5e4, 1e-2),
])
def test_cantera_matches_fast_solver_at_fixed_T(rates, uvb, T, nH):
    net = Network(rates, uvb)
    x0 = {"HII": 0.5, "HeII": net.y / 3, "HeIII": net.y / 3}
    ne = nH * (0.5 + net.y)
    t = np.array([0.0, 0.03, 0.3, 3.0, 30.0]) / (1e-12 * ne)  # spans the relaxation
    ref = evolve(net, t, T, nH, x0)
    solver = FastSolver(net, rtol=1e-5, atol=1e-14)
    r = solver.advance(t, np.full(t.size, nH), {k: np.full(t.size, v) for k, v in x0.items()},
                       T=np.full(t.size, T), mode="isothermal")
    for s in SPECIES:
        a, b = getattr(r.x, s), getattr(ref, s)
        big = b > 1e-10  # round-off floor of the derived species
        np.testing.assert_allclose(a[big], b[big], rtol=1e-4, err_msg=s)


def test_mechanism_lists_every_reaction_of_the_set():
    text = mechanism_yaml(Network("kwh96", "powerlaw:J21=1,alpha=1"))
    for process in ("ci_HI", "ci_HeI", "ci_HeII", "rr_HII", "rr_HeII", "dr_HeII", "rr_HeIII"):
        assert f"process: {process}" in text
    assert text.count("rate-constant") == 3
