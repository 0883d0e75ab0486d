"""Interpolation of the default KWH96-UVB table against direct evaluation of the cooling curve.

Expected error (derived from the grid): linear interpolation of a smooth
g(u) on spacing h errs by at most h^2 max|g''| / 8 (Numerical Recipes, 3rd
ed., section 3.6); multilinear interpolation in (log10 T, log10 n_H, z)
errs by at most the sum of that bound over the three axes. Here g = log10 of
the quantity, and h^2 g'' is estimated per node by the table's own second
difference g[i+1] - 2 g[i] + g[i-1]. The bound for a query is the sum over
axes of max |second difference| over its cell's corners / 8, times
SAFETY for the variation of g'' inside a cell. Points are drawn where all
corners are positive (log interpolation applies) and outside 5 < z < 6,
where the KWH96 background switches off discontinuously (F(z) = 0 at
z >= 6), so no smoothness bound can hold.
"""

import numpy as np
import pytest

from coolkit.cooling_function import cooling_curve
from coolkit.network import Network
from coolkit.tables import CoolingTable, default_table_path
from coolkit.tables.schema import AXES

#: Allowance for g'' varying within a cell (the second difference samples it over 2h).
SAFETY = 2.0
#: Rounding floor of the comparison [dex].
FLOOR_DEX = 1e-9
NAMES = ("cooling_over_nH2", "heating_over_nH2", "ne_over_nH", "x_HI", "x_HeII", "mu", "cool_ce_HI", "f_T")
#: Values below this are physically irrelevant (cooling times beyond 1e20 Hubble times
#: at any table density) and reach the denormal range, where log10 loses precision.
RELEVANT = {"cooling_over_nH2": 1e-40, "heating_over_nH2": 1e-40, "cool_ce_HI": 1e-40, "f_T": 1e-40}
#: Off-grid redshifts (between nodes, away from the z = 6 switch-off).
REDSHIFTS = (0.3, 1.2, 2.6, 3.45, 4.8, 7.1)
POINTS_PER_Z = 1500


@pytest.fixture(scope="module")
def table():
    return CoolingTable.load(default_table_path("kwh96-uvb"))


def second_difference_bound(g: np.ndarray, axis: int) -> np.ndarray:
    """|g[i+1] - 2 g[i] + g[i-1]| per node along ``axis``; edge nodes take their neighbour's."""
    n = g.shape[axis]
    if n < 3:
        return np.zeros_like(g)
    d2 = np.abs(np.diff(g, n=2, axis=axis))
    first = np.take(d2, [0], axis=axis)
    last = np.take(d2, [-1], axis=axis)
    return np.concatenate([first, d2, last], axis=axis)


def corner_max(field: np.ndarray, table: CoolingTable, lnH, z, lT) -> np.ndarray:
    """Max of ``field`` over the 8 corners of each query's cell."""
    idx = []
    for name, q in zip(AXES, (lnH, z, lT)):
        nodes = table.axes[name]
        i = np.clip(np.searchsorted(nodes, q, side="right") - 1, 0, nodes.size - 2)
        idx.append((i, i + 1))
    out = np.full(lnH.shape, -np.inf)
    for a in idx[0]:
        for b in idx[1]:
            for c in idx[2]:
                out = np.maximum(out, field[a, b, c])
    return out


def test_interpolation_within_grid_error(table):
    rng = np.random.default_rng(42)
    network = Network("kwh96", "kwh96", table.X)
    worst, tested = {}, {}
    for z in REDSHIFTS:
        lT = rng.uniform(table.axes["log10_T"][0], table.axes["log10_T"][-1], POINTS_PER_Z)
        lnH = rng.uniform(table.axes["log10_nH"][0], table.axes["log10_nH"][-1], POINTS_PER_Z)
        T, nH = 10.0**lT, 10.0**lnH
        direct = cooling_curve(T, nH, z, network=network).columns()
        got = table.interpolate(NAMES, T, nH, z)
        zq = np.full(T.shape, z)
        for name in NAMES:
            values = table.data[name]
            with np.errstate(divide="ignore", invalid="ignore"):
                g = np.log10(values)
                bound = sum(corner_max(second_difference_bound(g, ax), table, lnH, zq, lT) for ax in range(3))
            bound = SAFETY * bound / 8.0 + FLOOR_DEX
            positive = corner_max(np.where(values > 0, 0.0, 1.0), table, lnH, zq, lT) == 0.0
            ok = positive & np.isfinite(bound) & (direct[name] > RELEVANT.get(name, 0.0))
            err = np.abs(np.log10(got[name][ok] / direct[name][ok]))
            tested[name] = tested.get(name, 0) + int(ok.sum())
            if not ok.any():  # e.g. heating above z = 6, where the background is off
                continue
            excess = err - bound[ok]
            assert excess.max() <= 0, (f"{name} at z = {z}: error {err[excess.argmax()]:.3g} dex exceeds the "
                                       f"grid bound {bound[ok][excess.argmax()]:.3g} dex")
            worst[name] = max(worst.get(name, 0.0), float(err.max()))
    assert all(tested[name] > POINTS_PER_Z for name in NAMES), tested
    print("worst interpolation error [dex]:", worst)
    # The grid (0.025 dex in T, 0.5 dex in n_H) keeps the total cooling within 0.07 dex (17%; 0.063 found);
    # the largest errors are in photoionized gas at T ~ 1e4.3-1e5 K, n_H < 1e-4 (n_H spacing).
    assert worst["cooling_over_nH2"] < 0.07, worst


def test_cooling_time_matches_direct(table):
    """Away from the equilibrium temperature (|net| > half the cooling), t_cool follows the cooling error."""
    rng = np.random.default_rng(7)
    z = 2.6
    T = 10.0 ** rng.uniform(4.3, 8.5, 2000)
    nH = 10.0 ** rng.uniform(-6, 2, 2000)
    curve = cooling_curve(T, nH, z, "kwh96", "kwh96", table.X)
    cols = curve.columns()
    far = np.abs(cols["net_over_nH2"]) > 0.5 * cols["cooling_over_nH2"]
    ratio = table.cooling_time(T, nH, z)[far] / curve.cooling_time()[far]
    # 0.05 dex on cooling and heating, amplified at most 3x by the cancellation allowed above.
    assert np.all(np.abs(np.log10(ratio)) < 0.15)
