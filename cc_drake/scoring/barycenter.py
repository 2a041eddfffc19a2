"""Soft-DTW barycentres: the objective Σ_n w_n sdtw(Z, X_n) and its gradient in Z.

The original system's clustering (tslearn's soft-DTW k-means, docs/design.md#scoring) spends about half
its time in tslearn's barycentre step: scipy's L-BFGS-B on this objective, for 5
iterations per cluster and k-means step. :func:`soft_dtw_barycenter` runs the same
optimisation (same start, same scipy call, same tolerance and iteration limit) on
:func:`barycenter_objective`, which gives tslearn's value and gradient to ~1e-12 in about
half the time (2.1× faster, measured under load), so the paper profile's scores are
unchanged and computed faster (tests/scoring/test_scoring_barycenter.py, docs/scoring.md).

The gradient is Cuturi & Blondel's (2017) backward recursion over the soft alignment
A (T_z, T_x) of each series: ``∂sdtw/∂Z_i = Σ_j A[i, j] · 2 (Z_i - X_j)``. Row by row,
the three transition weights of every cell depend only on the forward pass, so they are
computed for the whole row first (a loop with no dependency between cells; every
exponent is ≤ 0 because a soft minimum is ≤ each of its arguments), and only the linear
recursion of A runs cell after cell.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from cc_drake.scoring.divergence import (
    _cell,
    _check_gamma,
    _check_same_dim,
    _check_set,
    _exp_nonpositive,
)

__all__ = ["barycenter_objective", "soft_dtw_barycenter"]


@njit(cache=True, nogil=True, fastmath={"contract"})
def _accumulate(D, R0, E, inv_gamma):
    """The forward pass in the divergence module's form, all arrays (T + 2, S + 2) with
    D[i, j] the cost of frames i - 1, j - 1 (D's last row and column 0): R0 the hard-DTW
    accumulated cost, E = exp(-(R - R0) / γ) with R the soft one, so that sdtw =
    R0[T, S] - γ log E[T, S]. The top and left borders start the recursion (R0 +inf,
    E 0, R0[0, 0] = 0, E[0, 0] = 1); the bottom and right ones end the backward pass
    (R0 -inf, E 1, the corner a copy of cell (T, S)), so that it needs no branch."""
    n_rows, n_cols = D.shape[0] - 2, D.shape[1] - 2
    R0[:, :] = np.inf
    E[:, :] = 0.0
    R0[0, 0] = 0.0
    E[0, 0] = 1.0
    for i in range(1, n_rows + 1):
        for j in range(1, n_cols + 1):
            r0, e = _cell(D[i, j], R0[i - 1, j - 1], E[i - 1, j - 1], R0[i - 1, j],
                          E[i - 1, j], R0[i, j - 1], E[i, j - 1], inv_gamma)
            R0[i, j] = r0
            E[i, j] = e
    R0[n_rows + 1, :] = -np.inf
    R0[:, n_cols + 1] = -np.inf
    E[n_rows + 1, :] = 1.0
    E[:, n_cols + 1] = 1.0
    R0[n_rows + 1, n_cols + 1] = R0[n_rows, n_cols]
    E[n_rows + 1, n_cols + 1] = E[n_rows, n_cols]


@njit(cache=True, nogil=True, fastmath={"contract"})
def _alignment(D, R0, E, A, weights, inv_e, inv_gamma):
    """A (T + 2, S + 2): A[1:T+1, 1:S+1] = ∂sdtw/∂D (the soft alignment) from
    :func:`_accumulate`'s arrays. The weight of a cell c towards a successor p is
    exp((R[p] - R[c] - D[p]) / γ) = exp(-(R0[c] + D[p] - R0[p]) / γ) · E[c] / E[p],
    whose exponent is ≤ 0; the padded borders make it 0 outside the matrix (1 for the
    end cell). weights (3, S + 2) and inv_e (2, S + 2): scratch."""
    n_rows, n_cols = D.shape[0] - 2, D.shape[1] - 2
    A[:, :] = 0.0
    A[n_rows + 1, n_cols + 1] = 1.0
    below, here = 0, 1
    for j in range(n_cols + 2):
        inv_e[below, j] = 1.0 / E[n_rows + 1, j]
    for i in range(n_rows, 0, -1):
        for j in range(1, n_cols + 2):
            inv_e[here, j] = 1.0 / E[i, j]
        for j in range(1, n_cols + 1):  # the row's weights first: independent of each other
            r0, e = R0[i, j], E[i, j]
            weights[0, j] = _exp_nonpositive((R0[i + 1, j] - r0 - D[i + 1, j]) * inv_gamma) * (
                e * inv_e[below, j])
            weights[1, j] = _exp_nonpositive((R0[i, j + 1] - r0 - D[i, j + 1]) * inv_gamma) * (
                e * inv_e[here, j + 1])
            weights[2, j] = _exp_nonpositive((R0[i + 1, j + 1] - r0 - D[i + 1, j + 1]) * inv_gamma) * (
                e * inv_e[below, j + 1])
        for j in range(n_cols, 0, -1):
            A[i, j] = (weights[0, j] * A[i + 1, j] + weights[1, j] * A[i, j + 1]
                       + weights[2, j] * A[i + 1, j + 1])
        below, here = here, below


@njit(cache=True, nogil=True, fastmath={"contract"})
def _objective(Z, X, weights, gamma, gradient):
    """Σ_n w_n sdtw(Z, X_n); gradient (T, d) is overwritten with its gradient in Z."""
    n_rows, dim = Z.shape
    n_cols = X.shape[1]
    inv_gamma = 1.0 / gamma
    D = np.zeros((n_rows + 2, n_cols + 2))
    R0 = np.empty((n_rows + 2, n_cols + 2))
    E = np.empty((n_rows + 2, n_cols + 2))
    A = np.empty((n_rows + 2, n_cols + 2))
    scratch, inv_e = np.empty((3, n_cols + 2)), np.empty((2, n_cols + 2))
    gradient[:, :] = 0.0
    value = 0.0
    for n in range(X.shape[0]):
        Y = X[n]
        for i in range(n_rows):
            for j in range(n_cols):
                cost = 0.0
                for k in range(dim):
                    diff = Z[i, k] - Y[j, k]
                    cost += diff * diff
                D[i + 1, j + 1] = cost
        _accumulate(D, R0, E, inv_gamma)
        _alignment(D, R0, E, A, scratch, inv_e, inv_gamma)
        value += weights[n] * (R0[n_rows, n_cols] - gamma * np.log(E[n_rows, n_cols]))
        for i in range(n_rows):
            for k in range(dim):
                total = 0.0
                for j in range(n_cols):
                    total += A[i + 1, j + 1] * (Z[i, k] - Y[j, k])
                gradient[i, k] += weights[n] * 2.0 * total
    return value


def barycenter_objective(Z, X, *, gamma: float, weights=None):
    """(Σ_n w_n sdtw(Z, X_n), its gradient (T, d)) for Z (T, d), X (N, S, d).

    weights (N,), default all 1 (tslearn's default). Equals tslearn's soft-DTW
    barycentre objective to ~1e-12.

    >>> X = np.array([[[0.0], [1.0]], [[0.0], [2.0]]])
    >>> value, grad = barycenter_objective(X.mean(axis=0), X, gamma=0.1)
    >>> grad.shape
    (2, 1)
    """
    Z, X, gamma, weights = _validated(Z, "Z", X, gamma, weights)
    gradient = np.empty_like(Z)
    value = _objective(Z, X, weights, gamma, gradient)
    return float(value), gradient


def soft_dtw_barycenter(X, *, gamma: float, init, max_iter: int, tol: float = 1e-3, weights=None):
    """The soft-DTW barycentre (T, d) of X (N, S, d) from ``init`` (T, d), as tslearn's
    ``softdtw_barycenter`` computes it: scipy's L-BFGS-B with the given tolerance and at
    most ``max_iter`` iterations (0: ``init`` itself).

    >>> X = np.array([[[0.0], [1.0], [2.0]], [[0.0], [2.0], [4.0]]])
    >>> soft_dtw_barycenter(X, gamma=0.1, init=X.mean(axis=0), max_iter=5).shape
    (3, 1)
    """
    from scipy.optimize import minimize

    init, X, gamma, weights = _validated(init, "init", X, gamma, weights)
    if max_iter <= 0:
        return init.copy()
    shape = init.shape

    def objective(flat):
        Z = np.ascontiguousarray(flat.reshape(shape))
        gradient = np.empty(shape)
        value = _objective(Z, X, weights, gamma, gradient)
        return value, gradient.ravel()

    result = minimize(objective, init.ravel(), method="L-BFGS-B", tol=tol, jac=True,
                      options={"maxiter": max_iter})
    return result.x.reshape(shape)


def _validated(Z, name: str, X, gamma, weights):
    """(Z (T, d), X (N, S, d), γ, weights (N,)) as float64, checked; ValueError naming
    the argument otherwise."""
    gamma = _check_gamma(gamma)
    X = _check_set(X, "X")
    Z = _check_set(np.asarray(Z, dtype=np.float64)[None], name)[0]
    _check_same_dim(Z[None], X)
    return Z, X, gamma, _weights(weights, X.shape[0])


def _weights(weights, n: int) -> np.ndarray:
    if weights is None:
        return np.ones(n)
    weights = np.asarray(weights, dtype=np.float64)
    if weights.shape != (n,) or not np.all(np.isfinite(weights)):
        raise ValueError(f"weights must be {n} finite numbers, got shape {weights.shape}")
    return weights
