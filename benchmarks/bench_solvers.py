"""Fast solver vs per-cell CVODE vs Grackle ``solve_chemistry`` (issue 4, item 6).

Cells: log T uniform in [4, 8], n_H log-uniform in [1e-4, 1e2] cm^-3, in
collisional ionization equilibrium, X = 0.76, no UV background, the
Abel et al. 1997 network (rate set ``abel97``, = Grackle's
primordial_chemistry = 1). Each cell is advanced by dt = f t_cool (its own
isochoric cooling time) for f = 0.1 and 10.

Reported per method: time per cell, and the maximum relative T error on a
subsample against a reference: coolkit (fast, and CVODE at matched
accuracy) against a tight CVODE run (rtol 1e-10); Grackle against its own
solution with dt split into 200 calls (Grackle's exact rates differ from
coolkit's tabulation at the 1e-3 level, so its own converged solution is
the fair reference). Plus scaling of the fast solver from 1e3 to 1e6
cells and its peak memory per cell (tracemalloc).

Run: ``python benchmarks/bench_solvers.py [--cells 100000] [--sub 100]``.
"""

from __future__ import annotations

import argparse
import time
import tracemalloc

import numpy as np

from coolkit import constants
from coolkit.cooling_function import cooling_curve
from coolkit.network import Network
from coolkit.solvers import FastSolver, cvode

X = 0.76
RATES = "abel97"
GRACKLE_SUBSTEPS = 200


def cells(n, seed=0):
    rng = np.random.default_rng(seed)
    T = 10 ** rng.uniform(4, 8, n)
    nH = 10 ** rng.uniform(-4, 2, n)
    cc = cooling_curve(T, nH, rates=RATES, X=X)
    return T, nH, cc.x, cc.cooling_time()


def timed(fn, *args, **kw):
    t0 = time.perf_counter()
    out = fn(*args, **kw)
    return out, time.perf_counter() - t0


def grackle_setup():
    from gracklepy import chemistry_data
    chem = chemistry_data()
    chem.use_grackle = 1
    chem.with_radiative_cooling = 1
    chem.primordial_chemistry = 1
    chem.metal_cooling = 0
    chem.UVbackground = 0
    chem.HydrogenFractionByMass = X
    chem.comoving_coordinates = 0
    chem.a_units = 1.0
    chem.a_value = 1.0
    chem.density_units = constants.m_H  # code density = n_H-like number density
    chem.length_units = 1.0
    chem.time_units = 1.0
    chem.set_velocity_units()
    chem.initialize()
    return chem


def grackle_advance(chem, T, nH, x, dt, calls=1):
    """Grackle solve_chemistry on all cells with one dt (Grackle takes one dt per call), in
    ``calls`` equal calls; returns T [K]."""
    n = T.size
    fc = grackle_fc(chem, T, nH, x)
    for _ in range(calls):
        fc.solve_chemistry(dt / calls)
    fc.calculate_temperature()
    return np.array(fc["temperature"][:n])


def grackle_fc(chem, T, nH, x):
    from gracklepy import FluidContainer
    n = T.size
    fc = FluidContainer(chem, n)
    mH = constants.m_H
    rho_H = nH  # code units: m_H per cm^3
    fc["density"][:] = rho_H / X
    fc["HI_density"][:] = x.HI * rho_H
    fc["HII_density"][:] = x.HII * rho_H
    fc["HeI_density"][:] = x.HeI * rho_H * 4.0
    fc["HeII_density"][:] = x.HeII * rho_H * 4.0
    fc["HeIII_density"][:] = x.HeIII * rho_H * 4.0
    fc["e_density"][:] = x.e * rho_H
    mu = (1.0 + 4.0 * ((1 - X) / (4 * X))) / (1.0 + (1 - X) / (4 * X) + x.e)
    fc["internal_energy"][:] = 1.5 * constants.k_B * T / (mu * mH) / chem.velocity_units**2
    for v in ("x_velocity", "y_velocity", "z_velocity"):
        fc[v][:] = 0.0
    return fc


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cells", type=int, default=100_000)
    ap.add_argument("--sub", type=int, default=100, help="subsample for CVODE and errors")
    ap.add_argument("--scaling", default="1000,10000,100000,1000000")
    args = ap.parse_args()
    net = Network(RATES, None, X)
    T, nH, x, tc = cells(args.cells)
    sub = np.arange(args.sub)
    xs = {k: getattr(x, k) for k in ("HII", "HeII", "HeIII")}
    chem = grackle_setup()
    rows = []
    for f in (0.1, 10.0):
        dt = f * tc
        for rtol in (1e-3, 3e-5):
            solver = FastSolver(net, rtol=rtol)
            n_fast = args.cells if f < 1 else min(args.cells, 10_000)
            r, el = timed(solver.advance, dt[:n_fast], nH[:n_fast], {k: v[:n_fast] for k, v in xs.items()},
                          T=T[:n_fast])
            rows.append((f, f"fast rtol={rtol:g}", el / n_fast * 1e6, r.T[sub]))
        for rtol in (1e-4, 1e-10):
            out, el = timed(cvode.advance, net, dt[sub], nH[sub], {k: v[sub] for k, v in xs.items()}, T=T[sub],
                            rtol=rtol, atol=1e-12 if rtol > 1e-6 else 1e-16)
            rows.append((f, f"cvode rtol={rtol:g}", el / sub.size * 1e6, out["T"]))
        # Grackle takes one dt per call: all cells get dt = f median(t_cool) (the goal is
        # stated for this dt); coolkit is timed on the same dt for a like-for-like ratio.
        dt_med = f * np.median(tc)
        _, el = timed(grackle_advance, chem, T, nH, x, dt_med)
        T_g1 = grackle_advance(chem, T[sub], nH[sub], type(x)(*(v[sub] for v in x)), dt_med)
        T_g200 = grackle_advance(chem, T[sub], nH[sub], type(x)(*(v[sub] for v in x)), dt_med, GRACKLE_SUBSTEPS)
        rows.append((f, "grackle (dt = f median t_cool)", el / args.cells * 1e6,
                     np.max(np.abs(T_g1 / T_g200 - 1))))
        solver = FastSolver(net, rtol=1e-3)
        rm, el = timed(solver.advance, np.full(args.cells, dt_med), nH, xs, T=T)
        ref = cvode.advance(net, np.full(sub.size, dt_med), nH[sub], {k: v[sub] for k, v in xs.items()},
                            T=T[sub], rtol=1e-10, atol=1e-16)["T"]
        rows.append((f, "fast rtol=1e-3 (dt = f median t_cool)", el / args.cells * 1e6,
                     np.max(np.abs(rm.T[sub] / ref - 1))))
        ref_T = [r[3] for r in rows if r[0] == f and r[1] == "cvode rtol=1e-10"][0]
        print(f"\n## dt = {f:g} t_cool ({args.cells} cells; CVODE and errors on {sub.size})")
        print(f"{'method':42s} {'us/cell':>10s} {'max |dT/T|':>12s}")
        for rf, name, us, val in rows:
            if rf != f:
                continue
            err = val if np.isscalar(val) else np.max(np.abs(val / ref_T - 1))
            print(f"{name:42s} {us:10.2f} {err:12.2e}")
    print("\n## scaling of the fast solver (rtol 1e-3, dt = 0.1 t_cool)")
    solver = FastSolver(net, rtol=1e-3)
    for n in (int(v) for v in args.scaling.split(",")):
        Tn, nHn, xn, tcn = cells(n, seed=1)
        xsn = {k: getattr(xn, k) for k in ("HII", "HeII", "HeIII")}
        tracemalloc.start()
        _, el = timed(solver.advance, 0.1 * tcn, nHn, xsn, T=Tn)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        print(f"{n:>8d} cells: {el / n * 1e6:8.2f} us/cell, peak memory {peak / n:8.0f} B/cell")


if __name__ == "__main__":
    main()
