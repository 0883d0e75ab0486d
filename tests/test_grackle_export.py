"""The ``grackle`` export: layout, and read by Grackle itself (gracklepy) at off-grid points.

Grackle settings (from Grackle's source, ``initialize_chemistry_data.c``,
``initialize_cloudy_data.c``, ``cool1d_cloudy_g.F``): ``primordial_chemistry
= 0`` makes Grackle read ``/CoolingRates/Primordial`` (``metal_cooling = 0``
is enough: the metal table is read only with metal cooling on; the
``UVBRates`` group is not read in this mode); ``UVbackground = 1`` makes it
read and apply ``Heating``; ``cmb_temperature_floor = 0`` stops it
subtracting Lambda(T_CMB). ``HydrogenFractionByMass`` must stay unset: Grackle
3.4 fixes it to 0.7158 in this mode, so densities are chosen here to give
Grackle the intended n_H. Grackle adds its own Compton term, which the export
leaves out (see :func:`coolkit.tables.export.export_grackle`).

Grackle's cooling time gives its net rate: Lambda_net/n_H^2 = -e rho / (t_cool n_H^2).
"""

import h5py
import numpy as np
import pytest

from coolkit import constants
from coolkit.cooling_function import cooling_curve
from coolkit.tables import CoolingTable, default_table_path
from coolkit.tables.export import GRACKLE_TABULATED_X, export_grackle

#: Grackle's hydrogen mass (phys_const.def, mass_h) [g], for its n_H = rho X / m_h.
GRACKLE_MH = 1.67262171e-24
#: Grackle converts the table to code units with m_H = 1.67e-24 g (initialize_cloudy_data.c)
#: but its densities with 1.67262171e-24 g: its rates come out (1.67262171/1.67)^2 higher.
GRACKLE_UNIT_BIAS = (GRACKLE_MH / 1.67e-24) ** 2
#: Grackle and coolkit interpolate the same nodes the same way (log10 values, linear in
#: log T, log n_H, z). Measured: median ratio = GRACKLE_UNIT_BIAS to 1e-4; scatter <= 0.7%
#: where F(z) is flat (2 < z < 3) and up to 4% between the z nodes below z = 2, where the
#: KWH96 background changes fastest (a difference in Grackle's z interpolation not traced).
SAME_SCHEME_RTOL = 0.05
MEDIAN_RTOL = 1e-3
#: Direct evaluation vs Grackle: the table's interpolation error (tests/test_tables_interp.py
#: bounds cooling and heating by 0.07 dex on this grid), at points where |net| > cooling / 2.
DIRECT_DEX = 0.15
#: Grackle's own Compton term is stronger than KWH96's; allowed excess relative to KWH96 Compton.
COMPTON_EXCESS = 0.2


@pytest.fixture(scope="module")
def uvb_table():
    return CoolingTable.load(default_table_path("kwh96-uvb"))


@pytest.fixture(scope="module")
def exported(uvb_table, tmp_path_factory):
    path = tmp_path_factory.mktemp("grackle") / "coolkit_kwh96.h5"
    export_grackle(uvb_table, path)
    return path


def test_layout(uvb_table, exported):
    with h5py.File(exported) as f:
        group = f["CoolingRates/Primordial"]
        assert set(group) == {"Cooling", "Heating", "MMW"}
        for name in group:
            ds = group[name]
            assert ds.shape == uvb_table.shape  # (n_H, z, T)
            assert ds.attrs["Rank"] == 3 and ds.attrs["Rank"].dtype == np.int64
            assert list(ds.attrs["Dimension"]) == list(uvb_table.shape)
            np.testing.assert_array_equal(ds.attrs["Parameter1"], uvb_table.axes["log10_nH"])
            assert ds.attrs["Parameter1_Name"] == b"hden"
            np.testing.assert_array_equal(ds.attrs["Parameter2"], uvb_table.z)
            np.testing.assert_array_equal(ds.attrs["Temperature"], uvb_table.T)
        d = uvb_table.data
        np.testing.assert_allclose(group["Cooling"][()], d["cooling_over_nH2"] - d["cool_compton"],
                                   rtol=1e-12, atol=0)
        np.testing.assert_array_equal(group["MMW"][()], d["mu"])
        assert "old_style" not in f.attrs  # would switch Grackle to its old table format


def test_layout_without_uvb(tmp_path):
    tab = CoolingTable.load(default_table_path("cie"))
    export_grackle(tab, tmp_path / "cie.h5")
    with h5py.File(tmp_path / "cie.h5") as f:
        group = f["CoolingRates/Primordial"]
        assert set(group) == {"Cooling", "MMW"}
        assert group["Cooling"].attrs["Rank"] == 2 and "Parameter2" not in group["Cooling"].attrs
        assert group["Cooling"].shape == (tab.nH.size, tab.T.size)


def grackle_net(path, T, nH, z, uvb: bool, mu):
    """Grackle's net Lambda/n_H^2 [erg cm^3 s^-1] and temperature at (T, n_H, z)."""
    gp = pytest.importorskip("gracklepy")
    c = gp.chemistry_data()
    c.use_grackle, c.with_radiative_cooling = 1, 1
    c.primordial_chemistry, c.metal_cooling = 0, 0
    c.UVbackground, c.cmb_temperature_floor = int(uvb), 0
    c.grackle_data_file = str(path).encode()
    c.comoving_coordinates = 0
    c.a_units, c.a_value = 1.0, 1.0 / (1.0 + z)
    c.density_units, c.length_units, c.time_units = GRACKLE_MH, 1.0, 1.0
    c.set_velocity_units()
    assert c.initialize() == 1
    assert c.HydrogenFractionByMass == pytest.approx(GRACKLE_TABULATED_X, rel=1e-15)
    fc = gp.FluidContainer(c, T.size)
    rho = nH * GRACKLE_MH / c.HydrogenFractionByMass
    e = constants.k_B * T / ((5.0 / 3.0 - 1.0) * mu * constants.m_H)
    fc["density"][:] = rho / c.density_units
    fc["internal_energy"][:] = e / c.velocity_units**2
    fc.calculate_temperature()
    fc.calculate_cooling_time()
    t_cool = fc["cooling_time"] * c.time_units
    return -e * rho / (t_cool * nH**2), fc["temperature"].copy()


def sample(rng, table, n, z):
    T = 10.0 ** rng.uniform(3.0, 8.7, n)
    nH = 10.0 ** rng.uniform(table.axes["log10_nH"][0] + 0.01, table.axes["log10_nH"][-1] - 0.01, n)
    return T, nH


@pytest.mark.parametrize("z", [0.7, 2.3, 4.4])
def test_grackle_reads_the_export(uvb_table, exported, z):
    rng = np.random.default_rng(int(10 * z))
    T, nH = sample(rng, uvb_table, 400, z)
    mu = uvb_table.interpolate("mu", T, nH, z)
    net_g, T_g = grackle_net(exported, T, nH, z, uvb=True, mu=mu)
    v = uvb_table.interpolate(["cooling_over_nH2", "heating_over_nH2", "cool_compton", "heat_compton"],
                              T_g, nH, z)
    radiative = (v["cooling_over_nH2"] - v["cool_compton"]) - (v["heating_over_nH2"] - v["heat_compton"])
    compton = v["cool_compton"] - v["heat_compton"]
    # 1. same scheme: Grackle's net minus its Compton equals coolkit's interpolated radiative net.
    far = np.abs(radiative) > 0.5 * (v["cooling_over_nH2"] - v["cool_compton"])
    quiet = far & (np.abs(compton) < 1e-3 * np.abs(radiative))
    assert quiet.sum() > 50
    ratio = net_g[quiet] / (GRACKLE_UNIT_BIAS * radiative[quiet])
    assert np.median(ratio) == pytest.approx(1.0, abs=MEDIAN_RTOL)
    np.testing.assert_allclose(ratio, 1.0, rtol=SAME_SCHEME_RTOL)
    # 2. against direct evaluation, every point away from thermal balance (Compton included).
    cols = cooling_curve(T_g, nH, z, "kwh96", "kwh96", uvb_table.X).columns()
    direct = cols["net_over_nH2"]
    ok = np.abs(direct) > 0.5 * cols["cooling_over_nH2"]
    slack = COMPTON_EXCESS * np.abs(cols["cool_compton"] - cols["heat_compton"]) / np.abs(direct)
    ratio = net_g[ok] / (GRACKLE_UNIT_BIAS * direct[ok])
    assert np.all(ratio > 10.0 ** -DIRECT_DEX - slack[ok])
    assert np.all(ratio < 10.0 ** DIRECT_DEX + slack[ok])
