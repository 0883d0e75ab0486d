"""Table benchmarks (one core): default-table build times, a 1e6-cell build, interpolation
throughput against direct evaluation of the same quantity, and build cost vs grid size.

Run: python benchmarks/bench_tables.py
"""

from __future__ import annotations

import time

import numpy as np

from coolkit.cooling_function import cooling_curve
from coolkit.network import Network
from coolkit.tables import build_table, load_recipe, parse_recipe, presets

#: Equilibrium grid with a UV background; n_nH * n_z * 321 cells.
GRID = """
[table]
kind = "equilibrium"
rates = "kwh96"
uvb = "kwh96"
X = 0.76
[grid]
T = {{ min = 10.0, max = 1.0e9, n = 321 }}
nH = {{ min = 1.0e-8, max = 1.0e4, n = {n_nH} }}
z = {{ min = 0.0, max = 6.0, n = {n_z} }}
"""
QUERIES = 1_000_000


def timed(fn, repeat: int = 1):
    """Result and best wall time of ``repeat`` calls."""
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - start)
    return out, best


def main():
    print("default tables")
    for name in presets():
        recipe = load_recipe(preset=name)
        if recipe.kind != "equilibrium":
            print(f"  {name:16s} skipped (needs coolkit.solvers.tracks)")
            continue
        _, t = timed(lambda: build_table(recipe, progress=False))
        print(f"  {name:16s} {np.prod(recipe.shape):>9d} cells  {t:7.3f} s")

    print("cost vs grid size (equilibrium, KWH96 UVB)")
    for n_nH, n_z in ((10, 3), (10, 31), (100, 31)):
        recipe = parse_recipe(GRID.format(n_nH=n_nH, n_z=n_z))
        table, t = timed(lambda: build_table(recipe, progress=False))
        cells = int(np.prod(recipe.shape))
        print(f"  {cells:>9d} cells  {t:7.3f} s  {1e6 * t / cells:6.2f} us/cell")

    rng = np.random.default_rng(0)
    T = 10.0 ** rng.uniform(1.0, 9.0, QUERIES)
    nH = 10.0 ** rng.uniform(-8.0, 4.0, QUERIES)
    z = 3.3
    _, t_interp = timed(lambda: table.interpolate("cooling_over_nH2", T, nH, z), repeat=3)
    network = Network("kwh96", "kwh96", 0.76)
    _, t_direct = timed(lambda: cooling_curve(T, nH, z, network=network).terms.total_cooling, repeat=3)
    print(f"interpolation of cooling_over_nH2 at {QUERIES} points: {QUERIES / t_interp:.3g} cells/s; "
          f"direct cooling_curve: {QUERIES / t_direct:.3g} cells/s; ratio {t_direct / t_interp:.2f}x")
    _, t_table = timed(lambda: table.cooling_time(T, nH, z), repeat=3)
    _, t_curve = timed(lambda: cooling_curve(T, nH, z, network=network).cooling_time(), repeat=3)
    print(f"cooling time: table {QUERIES / t_table:.3g} cells/s (3 datasets), direct {QUERIES / t_curve:.3g} "
          f"cells/s; ratio {t_curve / t_table:.2f}x")


if __name__ == "__main__":
    main()
