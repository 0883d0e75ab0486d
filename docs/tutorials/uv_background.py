"""Tutorial: choosing a UV background.

Three kinds of optically thin background: a power-law spectrum, the KWH96
background (a redshift-dependent power law), and tabulated rates from a
GADGET-format TREECOOL file. Each gives the six rates per ion
(Gamma_HI, Gamma_HeI, Gamma_HeII [s^-1], eps_HI, eps_HeI, eps_HeII [erg s^-1])
that enter ionization balance and photoheating.
"""

import os
from pathlib import Path

import numpy as np

from coolkit.cooling_function import cooling_curve, equilibrium_temperature
from coolkit.equilibrium import equilibrium
from coolkit.rates.uvb import KWH96UVB, PowerLawUVB, TreecoolUVB, parse_uvb

# 1. A power law J_nu = J21 1e-21 (nu/nu_L)^-alpha erg s^-1 cm^-2 sr^-1 Hz^-1.
for sigma in ("verner96", "osterbrock"):
    r = PowerLawUVB(J21=1.0, alpha=1.0, cross_sections=sigma).rates(0.0)
    print(f"power law J21=1 alpha=1, {sigma:10s}: Gamma_HI={r.Gamma_HI:.4e} Gamma_HeI={r.Gamma_HeI:.4e} "
          f"Gamma_HeII={r.Gamma_HeII:.4e} s^-1")

# 2. KWH96: J = 1e-22 F(z) (nu_L/nu); off for z >= 6.
kwh = KWH96UVB()
z = np.array([0.0, 1.0, 2.0, 3.0, 5.0, 6.0])
print("\nKWH96 Gamma_HI(z):", dict(zip(z.tolist(), np.round(kwh.rates(z).Gamma_HI * 1e12, 4).tolist())),
      "x 1e-12 s^-1")

# 3. A TREECOOL file (here Faucher-Giguere 2020). The docs build looks for it in
#    $COOLKIT_DOCS_REFERENCE, else in ../shared/reference next to the repository.
root = Path(__file__).resolve().parents[2]
reference = Path(os.environ.get("COOLKIT_DOCS_REFERENCE", root.parent / "shared" / "reference"))
treecool_path = reference / "TREECOOL_fg20"
backgrounds = {"powerlaw J21=0.1": "powerlaw:J21=0.1,alpha=1", "kwh96": "kwh96"}
if treecool_path.is_file():
    fg20 = TreecoolUVB(treecool_path)
    print(f"\n{treecool_path.name}: z range {fg20.z_range[0]:.3f} .. {fg20.z_range[1]:.3f}, "
          f"sha256 {fg20.sha256[:12]}...")
    r = fg20.rates(3.0)
    print(f"FG20 at z = 3: Gamma_HI={r.Gamma_HI:.4e} s^-1, eps_HI={r.eps_HI:.4e} erg s^-1")
    z_off = fg20.z_range[1] + 1.0
    print(f"above the last row the background is off: Gamma_HI(z={z_off:.1f}) =", fg20.rates(z_off).Gamma_HI)
    backgrounds["treecool FG20"] = f"treecool:{treecool_path}"
else:
    print(f"\nNOTE: {treecool_path} not found; skipping the TREECOOL part of this tutorial.")

# 4. The same strings work everywhere a background is accepted (API and CLI --uvb).
print("\nparse_uvb('powerlaw:J21=0.1,alpha=1') ->", parse_uvb("powerlaw:J21=0.1,alpha=1"))

# 5. Effect on the gas at z = 3, n_H = 1e-4 cm^-3, T = 2e4 K: neutral fraction,
#    heating and the temperature where heating balances cooling.
nH, T = 1e-4, 2e4
x_cie = equilibrium(T, nH, z=3.0, rates="kwh96").x.HI
print(f"\nz = 3, nH = {nH:g} cm^-3, T = {T:g} K; no UVB: x_HI = {float(x_cie):.3e}")
for label, spec in backgrounds.items():
    state = equilibrium(T, nH, z=3.0, rates="kwh96", uvb=spec)
    c = cooling_curve(T, nH, 3.0, rates="kwh96", uvb=spec).columns()
    T_eq = equilibrium_temperature(nH, 3.0, rates="kwh96", uvb=spec)
    print(f"{label:17s}: x_HI = {float(state.x.HI):.3e} (residual {float(state.residual):.1e}), "
          f"heating/nH^2 = {float(c['heating_over_nH2']):.3e} erg cm^3 s^-1, T_eq = {float(T_eq):.4g} K")
