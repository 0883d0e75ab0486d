"""Tutorial: call coolkit.Cooling from a (toy) Python hydro code.

A hydro code holds one ``Cooling`` object, configured once, and calls it on
whole arrays of cells every step. Here the "hydro code" is a loop over a few
cells of a galactic halo in code units of kpc, Myr and 1e10 M_sun; the hydro
update itself is replaced by a fixed compression heating term, so that the
cooling calls are what you see.

Run it yourself:  python docs/tutorials/cooling_in_hydro.py
"""

import numpy as np
from astropy import units as au

from coolkit import CodeUnits, Cooling, constants
from coolkit.tables import default_table_path

# --- 1. code units: state them once, as Quantities or CGS floats --------------
length = 1.0 * au.kpc
time = 1.0 * au.Myr
mass = 1e10 * au.M_sun
units = CodeUnits(density=mass / length**3, length=length, time=time)
print(f"code density unit    = {units.density_cgs:.4e} g cm^-3")
print(f"code velocity unit   = {units.velocity_cgs / 1e5:.2f} km s^-1")
print(f"code sp. energy unit = {units.specific_energy_cgs:.4e} erg g^-1")

X, gamma = 0.76, 5.0 / 3.0
# five cells, n_H = 1e-3 ... 10 cm^-3, all at T ~ 1e6 K (fully ionized mu ~ 0.59)
n_H = np.logspace(-3, 1, 5)
rho = n_H * constants.m_H / X / units.density_cgs                  # code density
u = constants.k_B * 1e6 / ((gamma - 1) * 0.59 * constants.m_H) / units.specific_energy_cgs
u = np.full(n_H.shape, u)                                          # code specific energy

# The stand-in for the hydro update: compression heating in code units
# (specific energy per code time), the same in every cell.
pdv_heating = 0.02 * u[0]


def hydro_step(u, dt):
    """Everything your code does except cooling (here: a fixed heating rate)."""
    return u + pdv_heating * dt


def report(step, t, T, t_cool):
    print(f"{step:4d} {t:5.1f} |" + " |".join(f"{a:9.3e} {b:9.2e}" for a, b in zip(T, t_cool)))


header = ("           |" + " |".join(f"   n_H = {n:<8g}  " for n in n_H) + "\n"
          "step t/Myr |" + " |".join(f"{'T [K]':>9s} {'t_cool':>9s}" for n in n_H))

# --- 2. network mode: non-equilibrium H/He chemistry, species carried per cell --
# Species are *mass* densities in code units keyed HI, HII, HeI, HeII, HeIII, e
# (e holds n_e m_H; He species carry 4 m_H), as in Grackle. Start in
# collisional ionization equilibrium at the cells' (rho, u):
net = Cooling(rates="kwh96", uvb="kwh96", redshift=0.0, X=X, mode="network", units=units)
species = net.equilibrium_species(rho, u)
print("\nnetwork mode (kwh96 rates, KWH96 UV background, z = 0); t_cool in Myr")
print(header)
dt, t = 1.0, 0.0                                                   # 1 Myr steps
report(0, t, net.temperature(rho, u, species=species), net.cooling_time(rho, u, species=species))
for step in range(1, 6):
    u = hydro_step(u, dt)
    net.solve(rho, u, dt, species=species)      # u and species updated in place, any dt
    t += dt
    report(step, t, net.temperature(rho, u, species=species), net.cooling_time(rho, u, species=species))
x_HI = species["HI"] / (species["HI"] + species["HII"])
print("x_HI after 5 Myr:", np.array2string(x_HI, precision=3))

# --- 3. table mode: tabulated equilibrium cooling, integrated exactly ----------
# The default table of the kwh96-uvb preset (same rates and background), or any
# table from `coolkit table build`. No species: the table holds equilibrium mu(T).
table = default_table_path("kwh96-uvb")
tab = Cooling(mode="table", table=table, redshift=0.0, units=units)
u = np.full(n_H.shape, constants.k_B * 1e6 / ((gamma - 1) * 0.59 * constants.m_H) / units.specific_energy_cgs)
print(f"\ntable mode ({table.name}); t_cool in Myr")
print(header)
t = 0.0
report(0, t, tab.temperature(rho, u), tab.cooling_time(rho, u))
for step in range(1, 6):
    u = hydro_step(u, dt)
    tab.solve(rho, u, dt)                      # exact over dt (Townsend 2009): no sub-cycling
    t += dt
    report(step, t, tab.temperature(rho, u), tab.cooling_time(rho, u))

# --- 4. heating hooks, floors and errors ----------------------------------------
# A heating hook is a number or f(density_cgs, u_cgs) -> array, in CGS
# (erg g^-1 s^-1 for specific_heating); it is part of the implicit energy
# equation in network mode and Strang-split around the exact step in table mode.
Myr_s = 1e6 * constants.yr
heated = Cooling(mode="table", table=table, units=units,
                 specific_heating=lambda rho_cgs, u_cgs: 0.5 * u_cgs / Myr_s)   # +50% of u per Myr
u0 = np.full(n_H.shape, constants.k_B * 1e6 / ((gamma - 1) * 0.59 * constants.m_H) / units.specific_energy_cgs)
u_plain, u_heated = u0.copy(), u0.copy()
tab.solve(rho, u_plain, 1.0)
heated.solve(rho, u_heated, 1.0)
print("\nT after 1 Myr from 1e6 K, table mode")
print("  no hook:                   ", np.array2string(tab.temperature(rho, u_plain), precision=4))
print("  specific_heating 0.5 u/Myr:", np.array2string(heated.temperature(rho, u_heated), precision=4))
u = u0.copy()

bad = u.copy()
bad[2] = -1.0
try:
    tab.solve(rho, bad, dt)
except ValueError as err:
    print("bad input raises ValueError:", err)
print("the arrays are untouched after the error:", bool(bad[0] == u[0]))
floored = Cooling(mode="table", table=table, units=units, bad_input="floor",
                  density_floor=1e-10, energy_floor=1e-3 * u[0])  # ~1e3 K: inside the table
floored.solve(rho, bad, dt)
print("with bad_input='floor' the cell is reset to the energy floor and advanced:", f"{bad[2]:.3e}")
