"""Soft-DTW and the soft-DTW divergence between multivariate time series.

Shapes and units
----------------
A *series* is an array (T, d): T frames of d coordinates (for cc-drake, d = 3 cube
positions in metres, one frame every 4 ms). A *set* is an array (N, T, d). The frame
cost is the squared Euclidean distance ``|x_i - y_j|**2`` (m²), and γ is in the same
units (m²): it is compared with sums of frame costs.

The quantities
--------------
Soft-DTW (Cuturi & Blondel, 2017) replaces the minimum over monotone alignments of DTW
by a soft minimum, ``min^γ(a_1..a_k) = -γ log Σ exp(-a_i / γ)``::

    sdtw(x, y) = min^γ over alignment paths π of Σ_{(i, j) in π} |x_i - y_j|²

computed by the recursion ``R[i, j] = c[i, j] + min^γ(R[i-1, j], R[i, j-1], R[i-1, j-1])``.
sdtw(x, x) is not 0 (it is negative, about -γ log(number of paths)), so the divergence

    D(x, y) = sdtw(x, y) - ½ (sdtw(x, x) + sdtw(y, y))

is used as a dissimilarity: D(x, x) = 0 and D ≥ 0 (Blondel et al., 2021). It is what
tslearn calls ``cdist_soft_dtw_normalized``, and this module agrees with it to ~1e-12.

The algorithm (why it is fast)
------------------------------
The textbook recursion needs three exponentials and a logarithm per cell, each in a
chain that the CPU cannot overlap. Here each pair is computed in two coupled passes
over its (T_x, T_y) cost matrix, row by row:

1. the hard-DTW accumulated cost ``R0`` (the γ → 0 limit: a plain minimum), and
2. ``E = exp(-(R - R0) / γ)``, which obeys a *linear* recursion: with ``m`` the
   minimum of the three predecessors of a cell in ``R0``,
   ``E[i, j] = Σ_p exp(-(R0[p] - m) / γ) · E[p]`` over the three predecessors p.

Every weight is ≤ 1 (the best predecessor has weight exactly 1), and E is ≥ 1 and at
most the number of alignment paths (< exp(0.8814 (T_x + T_y))), so nothing
overflows for T_x + T_y ≤ 780 and nothing that matters underflows. The answer is
``sdtw = R0[-1, -1] - γ log E[-1, -1]``. Pairs are processed in batches of 32, with
the pair index as the innermost loop, so the compiler vectorises the exponentials
(``_exp_nonpositive``, a branch-free exp accurate to 1 ulp) across pairs. Longer
series take a plain log-domain kernel (same recursion as tslearn).
"""

from __future__ import annotations

import math

import numpy as np
from llvmlite import ir as llvm_ir
from numba import njit, types
from numba.extending import intrinsic

__all__ = [
    "DEFAULT_GAMMA",
    "ORIGINAL_GAMMA",
    "divergence_from_soft_dtw",
    "self_soft_dtw",
    "soft_dtw",
    "soft_dtw_divergence_matrix",
    "soft_dtw_matrix",
    "soft_dtw_matrix_and_cross",
]

DEFAULT_GAMMA = 1e-2
"""Default γ (m²), chosen by the study in docs/scoring.md."""
ORIGINAL_GAMMA = 0.5
"""The original system's γ: far above the frame costs of cube paths in metres."""

_BATCH = 32  # pairs per batch: the vectorised (innermost) loop length
_MAX_FAST_LENGTH = 780  # T_x + T_y above this: log-domain kernel (E could overflow)
_LN2_HI = 6.93147180369123816490e-01  # ln 2 split so that k * _LN2_HI is exact
_LN2_LO = 1.90821492927058770002e-10
_LOG2_E = 1.4426950408889634


@intrinsic
def _int64_bits_as_float64(typingctx, bits):
    """Reinterpret the 64 bits of an int64 as a float64 (no conversion)."""
    if bits != types.int64:
        return None

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], llvm_ir.DoubleType())

    return types.float64(types.int64), codegen


@njit(inline="always", fastmath={"contract"}, cache=True)
def _exp_nonpositive(x):
    """exp(x) for x ≤ 0, branch-free so that loops over it vectorise; 0 below -708.

    x = k ln2 + r with |r| ≤ ln2 / 2; exp(r) by a degree-11 polynomial (Chebyshev fit
    in 40 digits, error 3e-18), 2**k by writing k + 1023 into the exponent bits.
    """
    x = max(x, -709.0)  # also maps -inf to -709: k = -1023 gives the bit pattern of 0.0
    k = np.floor(x * _LOG2_E + 0.5)
    r = (x - k * _LN2_HI) - k * _LN2_LO
    p = 2.5110037605963777e-08
    p = p * r + 2.763263963904103e-07
    p = p * r + 2.755724091857897e-06
    p = p * r + 2.4801485482328494e-05
    p = p * r + 0.00019841269890047113
    p = p * r + 0.0013888888952314775
    p = p * r + 0.008333333333319601
    p = p * r + 0.0416666666664881
    p = p * r + 0.1666666666666668
    p = p * r + 0.5000000000000019
    p = p * r + 1.0
    p = p * r + 1.0
    return p * _int64_bits_as_float64((np.int64(k) + 1023) << 52)


@njit(inline="always", fastmath={"contract"}, cache=True)
def _cell(cost, diag, e_diag, up, e_up, left, e_left, inv_gamma):
    """(R0, E) of one cell from its predecessors' (R0, E): diagonal, up, left."""
    best, e_best = diag, e_diag
    if up < best:
        best, up = up, best
        e_best, e_up = e_up, e_best
    if left < best:
        best, left = left, best
        e_best, e_left = e_left, e_best
    e = (e_best + _exp_nonpositive((best - up) * inv_gamma) * e_up
         + _exp_nonpositive((best - left) * inv_gamma) * e_left)
    return cost + best, e


@njit(fastmath={"contract"}, cache=True, nogil=True)
def _advance_row(x_frame, y_batch, cost, r0_prev, e_prev, r0_cur, e_cur, left, inv_gamma):
    """One row of both recursions for a batch of B pairs.

    x_frame (d, B): frame i of each pair's x; y_batch (T_y, d, B); rows (T_y + 1, B);
    cost (T_y, B) scratch; left (2, B) scratch. The left neighbour lives in its own
    buffer: reading the row being written would make the compiler's alias check fail
    and fall back to scalar code. For d = 3 the frame cost is computed in the loop.
    """
    n_cols, dim, n_batch = y_batch.shape
    for b in range(n_batch):
        left[0, b] = np.inf
        left[1, b] = 0.0
        r0_cur[0, b] = np.inf
        e_cur[0, b] = 0.0
    if dim != 3:
        cost[:, :] = 0.0
        for j in range(n_cols):
            for k in range(dim):
                for b in range(n_batch):
                    diff = x_frame[k, b] - y_batch[j, k, b]
                    cost[j, b] += diff * diff
    for j in range(n_cols):
        for b in range(n_batch):
            if dim == 3:
                dx = x_frame[0, b] - y_batch[j, 0, b]
                dy = x_frame[1, b] - y_batch[j, 1, b]
                dz = x_frame[2, b] - y_batch[j, 2, b]
                c = dx * dx + dy * dy + dz * dz
            else:
                c = cost[j, b]
            r0, e = _cell(c, r0_prev[j, b], e_prev[j, b], r0_prev[j + 1, b],
                          e_prev[j + 1, b], left[0, b], left[1, b], inv_gamma)
            r0_cur[j + 1, b] = r0
            e_cur[j + 1, b] = e
            left[0, b] = r0
            left[1, b] = e


@njit(cache=True, nogil=True)
def _soft_dtw_batched(X, Y, rows, cols, gamma, out):
    """out[p] = sdtw(X[rows[p]], Y[cols[p]]) for all p; X (N, T_x, d), Y (M, T_y, d)."""
    n_rows, dim = X.shape[1], X.shape[2]
    n_cols = Y.shape[1]
    inv_gamma = 1.0 / gamma
    x_batch = np.empty((n_rows, dim, _BATCH))
    y_batch = np.empty((n_cols, dim, _BATCH))
    cost = np.empty((n_cols, _BATCH))
    r0_a, r0_b = np.empty((n_cols + 1, _BATCH)), np.empty((n_cols + 1, _BATCH))
    e_a, e_b = np.empty((n_cols + 1, _BATCH)), np.empty((n_cols + 1, _BATCH))
    left = np.empty((2, _BATCH))
    for start in range(0, rows.shape[0], _BATCH):
        count = min(_BATCH, rows.shape[0] - start)
        for b in range(_BATCH):  # a short last batch repeats its last pair
            p = start + min(b, count - 1)
            x_batch[:, :, b] = X[rows[p]]
            y_batch[:, :, b] = Y[cols[p]]
        r0_a[:, :] = np.inf
        e_a[:, :] = 0.0
        r0_a[0, :] = 0.0
        e_a[0, :] = 1.0
        for i in range(n_rows):
            if i % 2 == 0:
                _advance_row(x_batch[i], y_batch, cost, r0_a, e_a, r0_b, e_b, left, inv_gamma)
            else:
                _advance_row(x_batch[i], y_batch, cost, r0_b, e_b, r0_a, e_a, left, inv_gamma)
        r0_last, e_last = (r0_b, e_b) if n_rows % 2 == 1 else (r0_a, e_a)
        for b in range(count):
            out[start + b] = r0_last[n_cols, b] - gamma * np.log(e_last[n_cols, b])


@njit(cache=True, nogil=True)
def _soft_dtw_log_domain(x, y, gamma):
    """sdtw(x, y) by the textbook log-domain recursion (tslearn's); x (T_x, d), y (T_y, d)."""
    n_rows, n_cols = x.shape[0], y.shape[0]
    acc = np.full((n_rows + 1, n_cols + 1), np.inf)
    acc[0, 0] = 0.0
    for i in range(n_rows):
        for j in range(n_cols):
            cost = 0.0
            for k in range(x.shape[1]):
                diff = x[i, k] - y[j, k]
                cost += diff * diff
            a, b, c = -acc[i, j + 1] / gamma, -acc[i + 1, j] / gamma, -acc[i, j] / gamma
            top = max(max(a, b), c)
            total = np.exp(a - top) + np.exp(b - top) + np.exp(c - top)
            acc[i + 1, j + 1] = cost - gamma * (np.log(total) + top)
    return acc[n_rows, n_cols]


def _check_gamma(gamma) -> float:
    gamma = float(gamma)
    if not (math.isfinite(gamma) and gamma > 0.0 and math.isfinite(1.0 / gamma)):
        raise ValueError(f"gamma must be a finite number > 0 (in m²), got {gamma!r}")
    return gamma


def _check_set(X, name: str) -> np.ndarray:
    X = np.ascontiguousarray(X, dtype=np.float64)
    if X.ndim != 3 or 0 in X.shape:
        raise ValueError(f"{name} must be a non-empty array (N, T, d), got shape {X.shape}")
    if not np.all(np.isfinite(X)):
        raise ValueError(f"{name} contains NaN or inf")
    return X


def _soft_dtw_pairs(X, Y, rows, cols, gamma: float) -> np.ndarray:
    """sdtw for the index pairs (rows[p], cols[p]); validated float64 sets in, (P,) out."""
    rows = np.ascontiguousarray(rows, dtype=np.int64)
    cols = np.ascontiguousarray(cols, dtype=np.int64)
    out = np.empty(rows.shape[0])
    if X.shape[1] + Y.shape[1] <= _MAX_FAST_LENGTH:
        _soft_dtw_batched(X, Y, rows, cols, gamma, out)
        redo = np.flatnonzero(~np.isfinite(out))
    else:
        redo = np.arange(rows.shape[0])
    for p in redo:
        out[p] = _soft_dtw_log_domain(X[rows[p]], Y[cols[p]], gamma)
    return out


def soft_dtw(x, y, *, gamma: float) -> float:
    """Soft-DTW sdtw(x, y) of two series x (T_x, d) and y (T_y, d), γ in units of x².

    >>> x = np.array([[0.0], [1.0], [2.0]])
    >>> round(soft_dtw(x, x + 1.0, gamma=0.01), 6)  # hard DTW would give 2
    2.0
    >>> soft_dtw(x, x, gamma=1.0) < 0.0  # the soft minimum counts every alignment
    True
    """
    X = _check_set(np.asarray(x, dtype=np.float64)[None], "x")
    Y = _check_set(np.asarray(y, dtype=np.float64)[None], "y")
    _check_same_dim(X, Y)
    zero = np.zeros(1, dtype=np.int64)
    return float(_soft_dtw_pairs(X, Y, zero, zero, _check_gamma(gamma))[0])


def _check_same_dim(X, Y) -> None:
    if X.shape[2] != Y.shape[2]:
        raise ValueError(f"series have {X.shape[2]} and {Y.shape[2]} coordinates per frame")


def soft_dtw_matrix(X, Y=None, *, gamma: float) -> np.ndarray:
    """Raw soft-DTW values between sets: (N, M) for X (N, T_x, d), Y (M, T_y, d).

    With Y None, the symmetric (N, N) matrix of X with itself, its diagonal being the
    sdtw(x, x) terms of the divergence; only the upper triangle is computed.

    >>> X = np.zeros((2, 4, 3))
    >>> soft_dtw_matrix(X, gamma=0.1).shape
    (2, 2)
    """
    gamma = _check_gamma(gamma)
    X = _check_set(X, "X")
    if Y is None:
        rows, cols = np.triu_indices(X.shape[0])
        values = _soft_dtw_pairs(X, X, rows, cols, gamma)
        out = np.empty((X.shape[0], X.shape[0]))
        out[rows, cols] = values
        out[cols, rows] = values
        return out
    Y = _check_set(Y, "Y")
    _check_same_dim(X, Y)
    rows, cols = np.indices((X.shape[0], Y.shape[0])).reshape(2, -1)
    return _soft_dtw_pairs(X, Y, rows, cols, gamma).reshape(X.shape[0], Y.shape[0])


def soft_dtw_matrix_and_cross(X, Y, *, gamma: float):
    """``(soft_dtw_matrix(X), soft_dtw_matrix(X, Y))``, (N, N) and (N, M), in one batched
    call: fewer part-filled batches than two calls (the scorer's evaluation set and medoids).

    >>> XX, XY = soft_dtw_matrix_and_cross(np.zeros((3, 4, 3)), np.ones((2, 4, 3)), gamma=0.1)
    >>> XX.shape, XY.shape
    ((3, 3), (3, 2))
    """
    gamma = _check_gamma(gamma)
    X, Y = _check_set(X, "X"), _check_set(Y, "Y")
    _check_same_dim(X, Y)
    if X.shape[1] != Y.shape[1]:
        raise ValueError(f"X and Y must have equal lengths here, got {X.shape[1]} and {Y.shape[1]}")
    n, m = X.shape[0], Y.shape[0]
    rows, cols = np.triu_indices(n)
    cross_rows, cross_cols = np.indices((n, m)).reshape(2, -1)
    values = _soft_dtw_pairs(X, np.concatenate([X, Y]), np.concatenate([rows, cross_rows]),
                             np.concatenate([cols, n + cross_cols]), gamma)
    square = np.empty((n, n))
    square[rows, cols] = values[: rows.size]
    square[cols, rows] = values[: rows.size]
    return square, values[rows.size :].reshape(n, m)


def self_soft_dtw(X, *, gamma: float) -> np.ndarray:
    """sdtw(x, x) of every series of X (N, T, d): (N,), the self terms of D.

    >>> self_soft_dtw(np.zeros((2, 1, 3)), gamma=0.1).tolist()  # one frame: one path
    [0.0, 0.0]
    """
    X = _check_set(X, "X")
    index = np.arange(X.shape[0])
    return _soft_dtw_pairs(X, X, index, index, _check_gamma(gamma))


def divergence_from_soft_dtw(sdtw_xy, sdtw_xx, sdtw_yy) -> np.ndarray:
    """D = sdtw_xy - ½(sdtw_xx[:, None] + sdtw_yy[None, :]); (N, M), (N,), (M,) → (N, M).

    >>> divergence_from_soft_dtw(np.array([[1.0]]), np.array([0.5]), np.array([0.5]))
    array([[0.5]])
    """
    sdtw_xy = np.asarray(sdtw_xy, dtype=np.float64)
    return sdtw_xy - 0.5 * (np.asarray(sdtw_xx)[:, None] + np.asarray(sdtw_yy)[None, :])


def soft_dtw_divergence_matrix(X, Y=None, *, gamma: float) -> np.ndarray:
    """Soft-DTW divergence D(x, y) between sets X (N, T_x, d) and Y (M, T_y, d): (N, M).

    With Y None, the symmetric (N, N) matrix of X with itself (zero diagonal), using
    N (N + 1) / 2 soft-DTW evaluations. Equals tslearn's ``cdist_soft_dtw_normalized``.
    Values can be a little below 0 from rounding (about 1e-15 · |sdtw|).

    >>> t = np.linspace(0.0, 1.0, 50)[:, None]
    >>> X = np.stack([t * [0.1, 0.0, 0.0], t * [0.1, 0.0, 0.0], t * [0.0, 0.1, 0.0]])
    >>> D = soft_dtw_divergence_matrix(X, gamma=1e-4)  # metres, so γ in m²
    >>> D.shape, float(D[0, 1]), bool(D[0, 2] > 0.1)
    ((3, 3), 0.0, True)
    >>> soft_dtw_divergence_matrix(X[:1], X, gamma=1e-4).shape
    (1, 3)
    """
    gamma = _check_gamma(gamma)
    if Y is None:
        sdtw = soft_dtw_matrix(X, gamma=gamma)
        diagonal = np.diag(sdtw).copy()
        out = divergence_from_soft_dtw(sdtw, diagonal, diagonal)
        np.fill_diagonal(out, 0.0)
        return out
    cross = soft_dtw_matrix(X, Y, gamma=gamma)
    return divergence_from_soft_dtw(
        cross, self_soft_dtw(X, gamma=gamma), self_soft_dtw(Y, gamma=gamma))
