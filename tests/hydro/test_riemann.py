"""Exact Riemann solver against Toro (2009), Table 4.3 (exact star values, tests 1-5)."""

import numpy as np
import pytest

from coolkit.hydro.riemann import solve, star_state

# (left, right, p*, u*, rho*L, rho*R) -- Toro 2009, Tables 4.1 (data) and 4.3 (solution)
TORO = [
    ((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 0.30313, 0.92745, 0.42632, 0.26557),
    ((1.0, -2.0, 0.4), (1.0, 2.0, 0.4), 0.00189, 0.00000, 0.02185, 0.02185),
    ((1.0, 0.0, 1000.0), (1.0, 0.0, 0.01), 460.894, 19.5975, 0.57506, 5.99924),
    ((1.0, 0.0, 0.01), (1.0, 0.0, 100.0), 46.0950, -6.19633, 5.99242, 0.57511),
    ((5.99924, 19.5975, 460.894), (5.99242, -6.19633, 46.0950), 1691.64, 8.68975, 14.2823, 31.0426),
]


@pytest.mark.parametrize("left,right,ps,us,rl,rr", TORO)
def test_star_states_match_toro(left, right, ps, us, rl, rr):
    s = solve(left, right, 1.4)
    # Toro prints 5-6 significant figures: compare to half a unit in the last digit
    assert s.p_star == pytest.approx(ps, rel=2e-4, abs=6e-6)
    assert s.v_star == pytest.approx(us, rel=2e-4, abs=6e-6)
    assert s.rho_star_left == pytest.approx(rl, rel=2e-4)
    assert s.rho_star_right == pytest.approx(rr, rel=2e-4)


def test_star_state_vectorized_matches_scalar():
    arrs = [np.array([t[0][k] for t in TORO]) for k in range(3)] + \
           [np.array([t[1][k] for t in TORO]) for k in range(3)]
    p, v, _, _ = star_state(*arrs, 1.4)
    assert np.allclose(p, [solve(t[0], t[1], 1.4).p_star for t in TORO], rtol=1e-12)


def test_star_pressure_satisfies_rankine_hugoniot_and_isentrope():
    """Star pressure makes both the left shock/rarefaction relations consistent (Toro eq. 4.5)."""
    s = solve((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 1.4)
    # left rarefaction: isentropic p/rho^gamma
    assert s.p_star / s.rho_star_left**1.4 == pytest.approx(1.0, rel=1e-12)
    # right shock: mass flux through the shock, rho_R (S - u_R) = rho*R (S - u*)
    S = s.wave_speeds()["right_head"]
    assert 0.125 * S == pytest.approx(s.rho_star_right * (S - s.v_star), rel=1e-10)


def test_vacuum_generation_rejected():
    with pytest.raises(ValueError, match="vacuum"):
        solve((1.0, -10.0, 0.1), (1.0, 10.0, 0.1), 1.4)


def test_cell_average_conserves_mass_and_matches_fine_sampling():
    s = solve((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 1.4)
    edges = np.linspace(0.0, 1.0, 51)
    rho, _, _ = s.cell_average(edges, 0.2, 0.5)
    # exact total mass: nothing has left [0, 1] by t = 0.2
    assert rho.sum() * 0.02 == pytest.approx(0.5 * 1.0 + 0.5 * 0.125, rel=1e-12)
    fine = np.linspace(0.0, 1.0, 50 * 4000 + 1)
    xf = 0.5 * (fine[1:] + fine[:-1])
    brute = s.profile(xf, 0.2, 0.5)[0].reshape(50, 4000).mean(axis=1)
    assert np.max(np.abs(rho - brute)) < 1e-3   # midpoint sampling error ~ jump/4000


def test_bad_arguments():
    with pytest.raises(ValueError, match="left density"):
        solve((-1.0, 0.0, 1.0), (1.0, 0.0, 1.0), 1.4)
    with pytest.raises(ValueError, match="gamma"):
        solve((1.0, 0.0, 1.0), (1.0, 0.0, 1.0), 1.0)
