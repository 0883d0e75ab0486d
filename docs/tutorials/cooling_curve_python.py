"""Tutorial: an equilibrium cooling curve from Python.

cooling_curve() solves ionization equilibrium on any array of (T, n_H) and
returns every heating and cooling process, the ionization state, f(T) and
the cooling time.
"""

import numpy as np

from coolkit import constants
from coolkit.cooling_function import cooling_curve

T = np.logspace(4, 8, 401)  # K
curve = cooling_curve(T, nH=1.0, z=0.0, rates="kwh96")  # CIE: no UV background
cols = curve.columns()  # the same named columns as `coolkit curve --format csv`

# Peak of Lambda / n_H^2 and the process that dominates there.
i = int(np.argmax(cols["cooling_over_nH2"]))
processes = {k: v[i] for k, v in cols.items() if k.startswith("cool_")}
top = max(processes, key=processes.get)
print(f"peak Lambda/nH^2 = {cols['cooling_over_nH2'][i]:.3e} erg cm^3 s^-1 at T = {T[i]:.3e} K")
print(f"dominant process there: {top} ({processes[top] / cols['cooling_over_nH2'][i]:.0%})")

# Both normalisations: Lambda/n_H^2 and f(T) = Lambda/(n_e n_i).
for Ti in (1e5, 1e6, 1e7):
    j = int(np.argmin(abs(T - Ti)))
    print(f"T = {T[j]:.2e} K: Lambda/nH^2 = {cols['cooling_over_nH2'][j]:.3e}, "
          f"f_T = {cols['f_T'][j]:.3e} erg cm^3 s^-1, ne/nH = {cols['ne_over_nH'][j]:.4f}, mu = {cols['mu'][j]:.4f}")

# Arrays of any shape: a (T, n_H) grid in one call. The cooling time is
# n_tot k_B T / ((gamma - 1) net), > 0 for net cooling.
grid = cooling_curve(np.array([1e5, 1e6])[:, None], np.array([1e-3, 1.0])[None, :], rates="hg97")
t_cool_Myr = grid.cooling_time() / (1e6 * constants.yr)
print("cooling time [Myr], rows T = 1e5, 1e6 K; columns n_H = 1e-3, 1 cm^-3:")
print(np.array2string(t_cool_Myr, precision=4))

# The three rate sets at the H peak and on the free-free branch.
for rates in ("kwh96", "hg97", "abel97"):
    c = cooling_curve(np.array([2e4, 1e7]), 1.0, rates=rates).columns()["cooling_over_nH2"]
    print(f"{rates:7s} Lambda/nH^2 at 2e4 K, 1e7 K: {c[0]:.3e}, {c[1]:.3e}")
