"""Ionization equilibrium and equilibrium cooling curves against independent references.

* Sutherland & Dopita 1993 (ApJS 88, 253) CIE cooling of primordial gas,
  their published ``mzero.cie`` table (read from ../shared/reference/);
* the analytic photoionization equilibrium of pure hydrogen;
* the balance equations themselves (KWH96 eqs. 28-32 with d/dt = 0).
"""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from coolkit.cooling_function import cooling_curve, equilibrium_temperature
from coolkit.equilibrium import equilibrium
from coolkit.network import Network
from coolkit.rates.uvb import ConstantUVB

SD93 = Path(__file__).resolve().parents[1].parent / "shared" / "reference" / "sd93_mzero.cie"


def _read_sd93():
    if not SD93.is_file():
        pytest.skip(f"Sutherland & Dopita 1993 table not found at {SD93} (only in the developers' shared/ folder)")
    rows = []
    for line in SD93.read_text().splitlines():
        fields = line.split()
        try:
            rows.append([float(v) for v in fields])
        except ValueError:
            continue  # header lines
    table = np.array([r for r in rows if len(r) == 12])
    return table


# Agreement bands (dex) of log10(Lambda/n_H^2) with SD93, per rate set.
# T >= 1e6 K: bremsstrahlung and H/He recombination of fully ionized gas,
#   where every set and SD93 share the same physics: 0.05 dex.
# 10^5.4-10^6 K: He+ line cooling and recombination tails; the sets' He+
#   rates differ from SD93's atomic data by tens of percent (0.1-0.25 dex;
#   HG97's and abel97's He+ ionization/recombination put the He+ peak lower).
# 10^4.2-10^5.4 K: the H and He+ excitation peaks, where the ionization
#   fractions change by orders of magnitude per 0.1 dex in T, so a few %
#   difference in the collisional-ionization rates moves the curve a lot
#   (KWH96 ~0.25 dex high at 10^4.4, HG97/abel97 0.3-0.4 dex low at 10^5,
#   consistent with the independent KWH96 evaluation in PHYSICS.md sec. 5).
# 10^4.0-10^4.2: the ionization edge, where Lambda falls 4 dex in 0.2 dex
#   of T; compared only loosely (0.3 dex).
SD93_BANDS = [((6.0, 8.5), 0.05), ((5.4, 6.0), {"kwh96": 0.1, "hg97": 0.2, "abel97": 0.25}), ((4.2, 5.4), {"kwh96": 0.3, "hg97": 0.3, "abel97": 0.45}),
              ((4.0, 4.2), 0.3)]


@pytest.mark.parametrize("rates", ["kwh96", "hg97", "abel97"])
def test_cie_against_sutherland_dopita_1993(rates):
    table = _read_sd93()
    log_T, n_t, log_lambda_net = table[:, 0], table[:, 3], table[:, 4]
    y = n_t[0] - 1.0  # SD93 tabulate for n_H = 1: n_t = 1 + n_He
    X = 1.0 / (1.0 + 4.0 * y)
    ours = np.log10(cooling_curve(10**log_T, 1.0, rates=rates, X=X).columns()["cooling_over_nH2"])
    for (lo, hi), tol in SD93_BANDS:
        tol = tol[rates] if isinstance(tol, dict) else tol
        band = (log_T >= lo - 1e-9) & (log_T <= hi + 1e-9)
        worst = np.max(np.abs(ours[band] - log_lambda_net[band]))
        assert worst <= tol, f"{rates}: {lo}-{hi}: worst {worst:.3f} dex > {tol}"


def test_pure_hydrogen_photoionization_analytic():
    """X = 1, T = 3000 K (collisional ionization negligible): Gamma x_HI = alpha n_H x_HII^2."""
    gamma = 1e-12
    uvb = ConstantUVB(gamma, 0.0, 0.0, 0.0, 0.0, 0.0)
    T = 3000.0
    n_H = np.logspace(-6, 2, 9)
    state = equilibrium(T, n_H, uvb=uvb, X=1.0, rates="hg97")
    alpha = Network("hg97").coefficients(np.array([T]))["rr_HII"][0]
    a = alpha * n_H
    x_exact = 2.0 / (1.0 + np.sqrt(1.0 + 4.0 * a / gamma))  # stable root of a x^2 + G x - G = 0
    ci = Network("hg97").coefficients(np.array([T]))["ci_HI"][0]
    assert ci * n_H.max() < 1e-9 * gamma  # collisional term really negligible
    np.testing.assert_allclose(state.x.HII, x_exact, rtol=1e-9)


@pytest.mark.parametrize("uvb", [None, "kwh96", "powerlaw:J21=1,alpha=1"])
def test_balance_equations_hold(uvb):
    """Each ion's creation and destruction rates balance to 1e-10 of the gross rate."""
    net = Network("kwh96", uvb)
    T, n_H = np.meshgrid(np.logspace(1, 9, 60), np.logspace(-9, 4, 27))
    state = equilibrium(T, n_H, z=2.0, rates=net)
    k = net.coefficients(T)
    r = net.ionization_rates(k, state.x.e * n_H, net.photo_rates(2.0))
    x = state.x
    for gain, loss in [(r.ion_HI * x.HI, r.rec_HII * x.HII), (r.ion_HeI * x.HeI, r.rec_HeII * x.HeII),
                       (r.ion_HeII * x.HeII, r.rec_HeIII * x.HeIII)]:
        scale = np.maximum(gain + loss, 1e-300)
        assert np.max(np.abs(gain - loss) / scale) < 1e-10
    assert np.max(state.residual) <= 2e-13


@settings(max_examples=150, deadline=None)
@given(log_T=st.floats(1.0, 9.0), log_nH=st.floats(-9.0, 4.0), z=st.floats(0.0, 10.0),
       uvb=st.sampled_from([None, "kwh96", "powerlaw:J21=0.1,alpha=1.5"]), rates=st.sampled_from(["kwh96", "hg97", "abel97"]))
def test_conservation_and_bounds(log_T, log_nH, z, uvb, rates):
    state = equilibrium(10**log_T, 10**log_nH, z=z, uvb=uvb, rates=rates)
    x = state.x
    y = Network(rates).y
    values = np.array(list(x))
    assert np.isfinite(values).all() and (values >= 0).all()
    assert abs(x.HI + x.HII - 1.0) <= 1e-12
    assert abs(x.HeI + x.HeII + x.HeIII - y) <= 1e-12 * y
    assert abs(x.HII + x.HeII + 2 * x.HeIII - x.e) <= 1e-12 * max(x.e, 1e-300)


def test_collisional_limits():
    cold = equilibrium(3000.0, 1.0).x
    hot = equilibrium(1e8, 1.0).x
    assert cold.e < 1e-10 and cold.HII < 1e-10
    assert hot.HII > 1 - 1e-8 and hot.HeIII / (hot.HeI + hot.HeII + hot.HeIII) > 1 - 1e-6
    # without radiation the ionization state does not depend on density
    a, b = equilibrium(1e5, 1e-6).x, equilibrium(1e5, 1e3).x
    np.testing.assert_allclose(np.array(list(a)), np.array(list(b)), rtol=1e-14)


def test_photoionization_grows_with_lower_density():
    state = equilibrium(1e4, np.logspace(-6, 0, 7), uvb="kwh96", z=3.0)
    assert np.all(np.diff(state.x.HI) > 0)


def test_curve_columns_and_time():
    c = cooling_curve(np.logspace(4, 8, 5), 0.1, rates="kwh96")
    cols = c.columns()
    assert list(cols)[:14] == ["T", "nH", "z", "ne_over_nH", "x_HI", "x_HII", "x_HeI", "x_HeII", "x_HeIII", "mu",
                               "cooling_over_nH2", "heating_over_nH2", "net_over_nH2", "f_T"]
    np.testing.assert_allclose(cols["x_HeI"] + cols["x_HeII"] + cols["x_HeIII"], 1.0, rtol=1e-12)
    total = sum(v for k, v in cols.items() if k.startswith("cool_"))
    np.testing.assert_allclose(total, cols["cooling_over_nH2"], rtol=1e-12)
    assert np.all(c.cooling_time() > 0)
    hot = cooling_curve(1e8, 1.0)  # fully ionized: mu = (1 + 4y) / (2 + 3y)
    y = Network().y
    assert hot.mu == pytest.approx((1 + 4 * y) / (2 + 3 * y), rel=1e-6)


def test_equilibrium_temperature_balances():
    nH = np.array([1e-5, 1e-3, 1e-1])
    T_eq = equilibrium_temperature(nH, z=3.0, uvb="kwh96")
    assert np.all((T_eq > 5e3) & (T_eq < 1e5))
    below = cooling_curve(T_eq * 0.99, nH, 3.0, uvb="kwh96").terms.net
    above = cooling_curve(T_eq * 1.01, nH, 3.0, uvb="kwh96").terms.net
    assert np.all(below < 0) and np.all(above > 0)
    assert np.isnan(equilibrium_temperature(1.0, uvb=None, T_range=(1e4, 1e8)))


@pytest.mark.parametrize("name, value", [("T", -1.0), ("T", np.nan), ("nH", 0.0), ("nH", np.inf)])
def test_bad_input(name, value):
    args = {"T": [1e4, 1e5], "nH": [1.0, 1.0]}
    args[name] = [1.0, value]
    with pytest.raises(ValueError, match=rf"{name}\[1\]"):
        equilibrium(args["T"], args["nH"])
