"""Exact references: planar Sedov, Zel'dovich pancake, Field growth rates, gravity."""

import numpy as np
import pytest

from coolkit.constants import k_B, m_H
from coolkit.hydro.analytic_cooling import PowerLawCooling
from coolkit.hydro.field import growth_rate, isobaric_growth_rate
from coolkit.hydro.frames import SupercomovingEdS
from coolkit.hydro.gravity import PlanarGravity
from coolkit.hydro.sedov import PlanarSedov
from coolkit.hydro.zeldovich import ZeldovichPancake


def test_planar_sedov_alpha_matches_kamm_timmes():
    # Kamm & Timmes 2007 (LA-UR-07-2849) tabulate alpha = 0.5385 for planar gamma = 1.4 with
    # E = alpha rho0 r_s^3 / t^2 counting the energy on one side; ours counts both sides.
    assert PlanarSedov(1.4).xi0 ** -3 / 2 == pytest.approx(0.5385, rel=5e-4)


def test_sedov_profiles_satisfy_jump_conditions():
    R, V, P = PlanarSedov(5 / 3).profiles(np.array([1.0, 1.5]))
    assert R[0] == pytest.approx(4.0) and V[0] == pytest.approx(0.75) and P[0] == pytest.approx(0.75)
    assert R[1] == 1.0 and V[1] == 0.0


def test_grid_sedov_shock_position(validation):
    sedov = validation.sedov
    sim = sedov.make("grid", 100)
    sim.evolve(0.5)
    xs = sedov.shock_position(sim.x, sim.rho)
    # a captured shock is located to ~1 cell (dx = 0.01 vs x_s = 0.61): within 2%
    assert xs == pytest.approx(sedov.EXACT.shock_position(0.5, sedov.E, sedov.RHO0), rel=0.02)


def test_sph_sedov_shock_position(validation):
    sedov = validation.sedov
    sim = sedov.make("sph", 100)
    sim.evolve(0.5)
    xs = sedov.shock_position(sim.x, sim.rho)
    # SPH spreads the front over ~2h = 2.4 dx ahead: within 4%
    assert xs == pytest.approx(sedov.EXACT.shock_position(0.5, sedov.E, sedov.RHO0), rel=0.04)


def test_zeldovich_mass_conservation_and_caustic():
    z = ZeldovichPancake(1.0, 1.0, H0=1.0)
    a = 0.4  # D = 0.8
    q = np.linspace(-0.5, 0.5, 20001)
    x, rho, _ = z.lagrangian(q, a)
    # mass between Lagrangian points equals rho_bar dq: integral of rho dx = 1
    assert np.trapezoid(rho, x) == pytest.approx(1.0, rel=1e-6)
    assert rho.max() == pytest.approx(1 / (1 - 0.8))
    with pytest.raises(ValueError, match="caustic"):
        z.lagrangian_coordinate(np.zeros(1), 0.5)


def test_grid_pancake_precaustic(validation):
    pancake = validation.pancake
    sim, frame, zel = pancake.make("grid", 64)
    K0 = np.median(pancake.entropy(sim))
    sim.evolve(frame.tau(1 / (1 + pancake.Z_PRE)))
    err = pancake.precaustic_errors(sim, frame, zel, K0)
    # at z = 3 (D = 0.5) the density contrast is 2: second-order scheme at 64 cells, < 2%;
    # velocity < 3% of its maximum; entropy conserved in smooth flow (dual energy) to 1e-3
    assert err["rho_max_rel"] < 0.02
    assert err["v_max_rel"] < 0.03
    assert err["entropy_max_rel"] < 1e-3


def test_field_growth_rate_power_law():
    # L = n_H^2 Lambda0 T^beta / rho - n_H Gamma / rho, in equilibrium at T0:
    # T L_T - rho L_rho = (beta - 1) n_H Gamma / rho  ->  n_p = (gamma-1)(1-beta) n_H Gamma / (gamma rho s)
    gamma, mu, X, beta = 5 / 3, 0.6, 0.76, 0.5
    rho0, T0 = 1e-24, 1e6
    n_H = X * rho0 / m_H
    cool = PowerLawCooling(Lambda0=1e-23, beta=beta, T_ref=T0, X=X, mu=mu, gamma=gamma,
                           Gamma=n_H * 1e-23)
    L = cool.loss_per_mass
    s = k_B * T0 / (mu * m_H)
    n_exact = (gamma - 1) * (1 - beta) * n_H * cool.Gamma / (gamma * rho0 * s)
    assert isobaric_growth_rate(L, rho0, T0, gamma, mu) == pytest.approx(n_exact, rel=1e-6)
    # short wavelengths approach the isobaric limit, long ones are slower
    k_short = 1e4 * n_exact / np.sqrt(s)
    assert growth_rate(L, rho0, T0, k_short, gamma, mu) == pytest.approx(n_exact, rel=1e-3)
    assert growth_rate(L, rho0, T0, 0.1 * n_exact / np.sqrt(s), gamma, mu) < 0.5 * n_exact


def test_power_law_cooling_exact_isochoric():
    cool = PowerLawCooling(Lambda0=1e-22, beta=0.5, T_ref=1e6)
    rho = np.array([1e-24])
    u0 = k_B * 1e6 / ((cool.gamma - 1) * cool.mu * m_H)
    u = np.array([u0])
    tc = cool.cooling_time(rho, u)[0]
    cool.solve(rho, u, 0.5 * tc)
    # du/dt = -A u^(1/2): u^(1/2) = u0^(1/2) - A t/2 with A u0^(1/2) = u0/tc
    assert u[0] == pytest.approx(u0 * (1 - 0.25) ** 2, rel=1e-12)


def test_planar_gravity_uniform_and_sheet():
    g = PlanarGravity(G=1.0)
    x = (np.arange(100) + 0.5) / 100
    m = np.full(100, 0.01)
    assert np.allclose(g.acceleration(x, m, (0, 1), periodic=True), 0.0, atol=1e-14)
    # isolated: field of a slab of surface density 1 is -2 pi G sign(x - centre) outside
    acc = g.acceleration(np.array([0.0, 0.5, 1.0]), np.array([1e-12, 1.0, 1e-12]), (0, 1), False)
    assert acc[0] == pytest.approx(2 * np.pi) and acc[2] == pytest.approx(-2 * np.pi)


def test_supercomoving_frame_roundtrip():
    f = SupercomovingEdS(H0=1.0)
    for a in (0.01, 0.25, 1.0):
        assert f.scale_factor(f.tau(a)) == pytest.approx(a, rel=1e-14)
    with pytest.raises(ValueError, match="tau"):
        f.scale_factor(1.0)
