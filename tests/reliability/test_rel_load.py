"""Robustness under load: one ``Cooling`` object shared by threads; no memory growth over repeated calls.

``coolkit.cooling`` documents: "a Cooling object holds no mutable state
after construction; calls from several threads at once are safe". Checked
bit for bit against a serial run: table mode on 1e6 cells (split across 4
threads, and 2 threads each doing all cells), network mode on fewer cells.
Memory: tracemalloc over 1e4 repeated calls on small arrays (after a
warm-up) grows by less than a fixed budget, i.e. nothing accumulates per call.
"""

from __future__ import annotations

import gc
import threading
import tracemalloc
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from coolkit import Cooling, constants, equilibrium
from coolkit.tables import CoolingTable, default_table_path

from rel_helpers import tally


@pytest.fixture(scope="module")
def table():
    return CoolingTable.load(default_table_path("kwh96-uvb"))


def _table_cells(table, n, seed):
    rng = np.random.default_rng(seed)
    nH = 10.0 ** rng.uniform(table.axes["log10_nH"][0], table.axes["log10_nH"][-1], n)
    rho = nH * constants.m_H / table.X
    u = constants.k_B * 10.0 ** rng.uniform(1.5, 8.5, n) / ((5.0 / 3.0 - 1.0) * 0.6 * constants.m_H)
    dt = 10.0 ** rng.uniform(8.0, 16.0, n)
    return rho, u, dt


def _run_threads(jobs, n_threads):
    barrier = threading.Barrier(n_threads)

    def wrap(job):
        barrier.wait()  # start together: maximum overlap
        return job()

    with ThreadPoolExecutor(n_threads) as pool:
        return list(pool.map(wrap, jobs))


def test_table_mode_threads_identical_to_serial(table):
    c = Cooling(mode="table", table=table, redshift=1.7)
    n = 1_000_000
    rho, u, dt = _table_cells(table, n, 0)
    serial = u.copy()
    c.solve(rho, serial, dt)
    t_serial = c.cooling_time(rho, u)

    # 4 threads, each a quarter of the cells (views into one output array)
    split = u.copy()
    parts = np.array_split(np.arange(n), 4)

    def quarter(idx):
        def job():
            out = split[idx[0]:idx[-1] + 1]
            c.solve(rho[idx[0]:idx[-1] + 1], out, dt[idx[0]:idx[-1] + 1])
            return c.cooling_time(rho[idx[0]:idx[-1] + 1], u[idx[0]:idx[-1] + 1])
        return job

    t_split = np.concatenate(_run_threads([quarter(p) for p in parts], 4))
    tally("load:threaded table-mode cells", n)
    assert split.tobytes() == serial.tobytes()
    assert t_split.tobytes() == t_serial.tobytes()

    # 2 threads each doing all 1e6 cells at once
    outs = [u.copy(), u.copy()]

    def full(k):
        return lambda: c.solve(rho, outs[k], dt)

    _run_threads([full(0), full(1)], 2)
    tally("load:threaded table-mode cells", 2 * n)
    for o in outs:
        assert o.tobytes() == serial.tobytes()


def _network_cells(c, n, seed):
    rng = np.random.default_rng(seed)
    rho = 10.0 ** rng.uniform(-27.0, -23.0, n)
    u = 10.0 ** rng.uniform(11.5, 15.0, n)
    return rho, u, c.equilibrium_species(rho, u), 10.0 ** rng.uniform(8.0, 12.0, n)


def test_network_mode_threads_identical_to_serial():
    c = Cooling(mode="network", rates="kwh96", uvb="kwh96", redshift=2.0)
    n = 10_000
    rho, u, sp, dt = _network_cells(c, n, 1)
    serial, s_sp = u.copy(), {k: v.copy() for k, v in sp.items()}
    c.solve(rho, serial, dt, species=s_sp)

    def job(idx):
        def run():
            out, osp = u[idx].copy(), {k: v[idx].copy() for k, v in sp.items()}
            c.solve(rho[idx], out, dt[idx], species=osp)
            return out, osp
        return run

    # 4 threads: two on halves, two on the whole set
    halves = np.array_split(np.arange(n), 2)
    whole = np.arange(n)
    results = _run_threads([job(halves[0]), job(halves[1]), job(whole), job(whole)], 4)
    tally("load:threaded network-mode cells", 2 * n + n)
    joined = np.concatenate([results[0][0], results[1][0]])
    # a cell's result must not depend on which other cells share the call, or on other threads
    assert joined.tobytes() == serial.tobytes()
    for out, osp in results[2:]:
        assert out.tobytes() == serial.tobytes()
        for k in sp:
            assert osp[k].tobytes() == s_sp[k].tobytes()


def _growth(call, n_calls, warmup=200):
    """Traced-memory growth over the second half of ``n_calls`` calls (the first half absorbs
    one-time caches: numba dispatch, numpy's small-object caches, lazily built tables)."""
    for _ in range(warmup):
        call()
    tracemalloc.start()
    try:
        for _ in range(n_calls // 2):
            call()
        gc.collect()
        mid = tracemalloc.get_traced_memory()[0]
        for _ in range(n_calls - n_calls // 2):
            call()
        gc.collect()
        return tracemalloc.get_traced_memory()[0] - mid
    finally:
        tracemalloc.stop()


#: Allowed growth over the measured half: a leak of 64 B per call (less than one
#: 16-cell float64 array) over 1e3 calls already exceeds it.
BUDGET = 64 * 1024


def test_table_mode_memory_flat(table):
    c = Cooling(mode="table", table=table, redshift=0.5)
    rho, u, dt = _table_cells(table, 16, 2)

    def call():
        out = u.copy()
        c.solve(rho, out, dt)
        c.cooling_time(rho, out)

    grew = _growth(call, 10_000)
    tally("load:repeated calls (memory)", 10_000 * 2)
    assert grew < BUDGET, f"traced memory grew by {grew} B over 1e4 calls"


def test_interpolate_memory_flat(table):
    T = np.geomspace(20.0, 1e8, 16)
    nH = np.full(16, 1e-3)

    def call():
        table.interpolate(["cooling_over_nH2", "mu"], T, nH, 1.0)

    grew = _growth(call, 2_000, warmup=200)
    tally("load:repeated calls (memory)", 2_000)
    assert grew < BUDGET, f"traced memory grew by {grew} B over 2e3 calls"


def test_network_mode_memory_flat():
    c = Cooling(mode="network", rates="kwh96", uvb="kwh96", redshift=2.0)
    rho, u, sp, dt = _network_cells(c, 8, 3)

    def call():
        out, osp = u.copy(), {k: v.copy() for k, v in sp.items()}
        c.solve(rho, out, dt / 100, species=osp)

    grew = _growth(call, 1_000, warmup=100)
    tally("load:repeated calls (memory)", 1_000)
    assert grew < BUDGET, f"traced memory grew by {grew} B over 1e3 calls"


def test_equilibrium_memory_flat():
    from coolkit.network import Network

    T = np.geomspace(1e3, 1e8, 16)
    net = Network("kwh96", "kwh96")

    def call():
        equilibrium(T, 1e-2, 2.0, rates=net)

    grew = _growth(call, 1_000, warmup=100)
    tally("load:repeated calls (memory)", 1_000)
    assert grew < BUDGET, f"traced memory grew by {grew} B over 1e3 calls"


def test_memory_check_detects_a_leak():
    """The harness itself: a call that keeps one 16-cell array per call is caught."""
    kept = []

    def leaky():
        kept.append(np.ones(16))

    assert _growth(leaky, 1_000, warmup=10) > BUDGET
