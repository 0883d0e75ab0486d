"""Batched dense LU factorisation for many small systems at once (numpy).

Matrices are stored as ``(m, m, n)`` arrays (n independent m x m systems,
cells last so every operation is a vectorised row operation over cells).
Gaussian elimination with partial pivoting (Golub & Van Loan 2013, Matrix
Computations 4th ed., Algorithm 3.4.1); a zero pivot leaves inf/nan in the
solution of that system only, which callers treat as a failed step.
"""

from __future__ import annotations

import numpy as np


def lu_factor(M: np.ndarray) -> tuple[np.ndarray, list[np.ndarray]]:
    """LU factors (L below the diagonal, unit diagonal implied) and row pivots of ``M``."""
    A = np.array(M, dtype=float)
    m = A.shape[0]
    pivots = []
    with np.errstate(divide="ignore", invalid="ignore"):
        for k in range(m):
            p = np.argmax(np.abs(A[k:, k]), axis=0) + k
            for r in range(k + 1, m):
                swap = p == r
                if swap.any():
                    row_k = A[k].copy()
                    A[k] = np.where(swap, A[r], A[k])
                    A[r] = np.where(swap, row_k, A[r])
            pivots.append(p)
            for r in range(k + 1, m):
                factor = A[r, k] / A[k, k]
                A[r, k] = factor
                A[r, k + 1:] -= factor * A[k, k + 1:]
    return A, pivots


def lu_solve(A: np.ndarray, pivots: list[np.ndarray], b: np.ndarray) -> np.ndarray:
    """Solve ``M x = b`` (b of shape (m, n)) from :func:`lu_factor` output."""
    x = np.array(b, dtype=float)
    m = A.shape[0]
    for k, p in enumerate(pivots):
        for r in range(k + 1, m):
            swap = p == r
            if swap.any():
                x_k = x[k].copy()
                x[k] = np.where(swap, x[r], x[k])
                x[r] = np.where(swap, x_k, x[r])
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for r in range(1, m):
            for j in range(r):
                x[r] -= A[r, j] * x[j]
        for r in range(m - 1, -1, -1):
            for j in range(r + 1, m):
                x[r] -= A[r, j] * x[j]
            x[r] /= A[r, r]
    return x
