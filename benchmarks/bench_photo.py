"""Benchmark of UV-background photo rates.

Times ``rates(z)`` on 1e6 redshifts for a TREECOOL table and for KWH96 (ns
per redshift for all six rates), the power-law quadrature (one
``photo_rates`` call = three species, six integrals), and compares the
quadrature with scipy.integrate.quad on the same integrals (time ratio and
largest relative difference).

Run: ``python benchmarks/bench_photo.py [TREECOOL_PATH]`` (default: the
FG20 table in ../shared/reference).
"""

import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import quad

from coolkit import constants
from coolkit.rates import photoionization as P
from coolkit.rates.uvb import KWH96UVB, TreecoolUVB

N_Z = 10**6
REPEATS = 5


def best_time(fn, repeats=REPEATS):
    """Best wall-clock time [s] of ``repeats`` calls of fn()."""
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def quad_rates(J, cs):
    """The same six integrals with scipy.integrate.quad in ln(nu)."""
    out = []
    for sigma, nu_th in zip((cs.HI, cs.HeI, cs.HeII), cs.nu_th):
        def f(x, heat):
            nu = np.exp(x)
            w = constants.h * (nu - nu_th) if heat else 1.0
            return 4 * np.pi * J(nu) * sigma(nu) / constants.h * w

        lims = (np.log(nu_th), np.log(P.NU_MAX_CALLABLE))
        out.append([quad(f, *lims, args=(h,), epsabs=0, epsrel=1e-12, limit=400)[0] for h in (0, 1)])
    g, e = zip(*out)
    return np.array(g + e)


def main():
    default = Path(__file__).resolve().parents[1].parent / "shared" / "reference" / "TREECOOL_fg20"
    path = Path(sys.argv[1]) if len(sys.argv) > 1 else default
    z = np.random.default_rng(0).uniform(0.0, 15.0, N_Z)

    print(f"rates(z) on {N_Z:.0e} redshifts (best of {REPEATS}; all six rates):")
    uvbs = [("KWH96", KWH96UVB())]
    if path.is_file():
        uvbs.insert(0, (f"TREECOOL {path.name}", TreecoolUVB(path)))
    else:
        print(f"  (TREECOOL file {path} not found: skipped)")
    for label, uvb in uvbs:
        t = best_time(lambda: uvb.rates(z))
        print(f"  {label:24s} {t * 1e3:8.1f} ms  {t / N_Z * 1e9:7.1f} ns/z")

    print("power-law quadrature (J21=1, alpha=1; 6 integrals):")
    J = lambda nu: 1e-21 * (nu / constants.nu_L) ** -1.0  # noqa: E731
    for name in ("verner96", "osterbrock"):
        cs = P.get_cross_sections(name)
        t_gl = best_time(lambda: P.photo_rates(None, J, cs))
        t_q = best_time(lambda: quad_rates(J, cs), repeats=1)
        diff = np.max(np.abs(np.array(P.photo_rates(None, J, cs)) / quad_rates(J, cs) - 1))
        print(f"  {name:10s} photo_rates {t_gl * 1e3:7.2f} ms; scipy quad {t_q * 1e3:8.1f} ms "
              f"(ratio {t_q / t_gl:6.0f}x); max rel diff {diff:.1e}")
    cf = np.array(P.powerlaw_rates_osterbrock(1.0, 1.0))
    gl = np.array(P.photo_rates(None, J, "osterbrock"))
    print(f"  osterbrock quadrature vs closed forms: max rel diff {np.max(np.abs(gl / cf - 1)):.1e}")


if __name__ == "__main__":
    main()
