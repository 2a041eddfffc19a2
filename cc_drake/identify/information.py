"""The ``info`` design: each next push the candidate plan that adds the most information
about the five factors to the pushes chosen before it.

The information a set of pushes S carries about the factors u (their positions in
their ranges, independent and uniform on [0, 1] under the prior) is bounded from below
by Barber and Agakov's variational bound, I(u; x_S) >= H(u) + E[log q(u | x_S)], for any
density q. With H(u) = 0 (a unit box), the factors independent a priori (so I(u; x) >=
sum_j I(u_j; x)) and q_j a Gaussian around a regressor's prediction of u_j from x_S with
its mean squared error as variance, the bound is

    B(S) = sum_j -1/2 log(2 pi e MSE_j(S))     (nats; no information: -0.175 per factor)

The MSE is measured by 5-fold cross-validation of an extra-trees regressor on a pool of
cubes drawn from the prior, each simulated with every candidate plan, so the bound is
estimated on cubes the regressor did not fit.

Any q that reads only part of x is a q too, so the bound of S + {m} is at least the
bound of S and the bound of {m} alone, factor by factor: B_j(S + {m}) = max(B_j(S),
B_j({m}), B^_j(S + {m})), B^ the regressor's on all of S + {m}. This matters: on a few
hundred cubes a regressor given more pushes loses some of what one push told it (on the
random design's 300 training cubes, size fell from 1.77 to 1.03 nats when the second
and third pushes' 126 numbers were added), so without the max a push that adds
information about one factor would look like a loss. (Choosing the best of three
estimates on the same folds flatters the bound a little; the comparison between
candidates, which all get the same treatment, is what the design uses.)

The design is greedy: S starts empty and the candidate that maximises B(S + {m}) is
added until S holds K plans.

The K plans are chosen before any cube is identified (the design is sequential over the
pushes, not adaptive to one cube's answers): they are fixed and saved as ``plans.npy``
like the other designs' plans.
"""

from __future__ import annotations

import math

import numpy as np

from cc_drake.identify.summary import PUSH_SUMMARY_SIZE

__all__ = ["NO_INFORMATION", "information_bound", "select_pushes"]

NO_INFORMATION = -0.5 * math.log(2 * math.pi * math.e / 12.0)
"""The bound's value per factor when the pushes say nothing: the MSE of the prior mean
of a unit uniform, 1/12."""
_MSE_FLOOR = 1e-8
FOLDS = 5


def information_bound(features: np.ndarray, unit: np.ndarray, *, seed: int) -> np.ndarray:
    """Per factor, the Barber-Agakov bound -1/2 log(2 pi e MSE_j) (nats), the MSE_j of a
    5-fold cross-validated extra-trees prediction of ``unit[:, j]`` from ``features``.

    features: (N, D) the pushes' summaries of N pool cubes; unit: (N, 5) their factors'
    positions in their ranges.

    >>> rng = np.random.default_rng(0)
    >>> u = rng.uniform(size=(60, 2))
    >>> bound = information_bound(np.c_[u[:, :1], rng.normal(size=(60, 3))], u, seed=0)
    >>> bool(bound[0] > 0.5 > NO_INFORMATION + 0.2 > bound[1])  # u_0 is seen, u_1 is not
    True
    """
    from sklearn.ensemble import ExtraTreesRegressor
    from sklearn.model_selection import KFold, cross_val_predict

    features = np.asarray(features, dtype=np.float64)
    unit = np.asarray(unit, dtype=np.float64)
    if len(features) < 2 * FOLDS:
        raise ValueError(f"information_bound: {len(features)} pool cubes are too few for "
                         f"{FOLDS}-fold cross-validation (at least {2 * FOLDS})")
    varying = np.ptp(features, axis=0) > 0
    if not varying.any():
        return np.full(unit.shape[1], NO_INFORMATION)
    regressor = ExtraTreesRegressor(n_estimators=100, min_samples_leaf=2, random_state=seed,
                                    n_jobs=1)
    folds = KFold(FOLDS, shuffle=True, random_state=seed)
    predicted = cross_val_predict(regressor, features[:, varying], unit, cv=folds)
    mse = np.maximum(np.mean((predicted - unit) ** 2, axis=0), _MSE_FLOOR)
    return -0.5 * np.log(2 * math.pi * math.e * mse)


def select_pushes(pool_summaries: np.ndarray, unit: np.ndarray, pushes: int, *,
                  seed: int) -> dict:
    """Greedy choice of ``pushes`` of the M candidates (see the module doc).

    pool_summaries: (N, 63 M) the N pool cubes' summaries of the M candidates, in candidate
    order; rows with a failed push (NaN) are left out. unit: (N, 5). Returns
    ``{"chosen": [m, ...], "steps": [{"chosen": m, "bound": B, "per_factor": [...],
    "candidates": {m: B}}, ...], "pool_cubes": n}``, the bounds in nats.
    """
    pool_summaries = np.asarray(pool_summaries, dtype=np.float64)
    candidates = pool_summaries.shape[1] // PUSH_SUMMARY_SIZE
    if pool_summaries.shape[1] != candidates * PUSH_SUMMARY_SIZE or not 1 <= pushes <= candidates:
        raise ValueError(f"select_pushes: {pool_summaries.shape[1]} summary columns are not "
                         f"{PUSH_SUMMARY_SIZE} per candidate for {pushes} of them")
    good = np.all(np.isfinite(pool_summaries), axis=1)
    per_push = pool_summaries[good].reshape(int(good.sum()), candidates, PUSH_SUMMARY_SIZE)
    unit = np.asarray(unit, dtype=np.float64)[good]
    alone = [information_bound(per_push[:, m], unit, seed=seed) for m in range(candidates)]
    so_far = np.full(unit.shape[1], -np.inf)
    chosen: list[int] = []
    steps = []
    for _ in range(pushes):
        bounds = {}
        for m in range(candidates):
            if m in chosen:
                continue
            together = alone[m] if not chosen else information_bound(
                per_push[:, chosen + [m]].reshape(len(unit), -1), unit, seed=seed)
            bounds[m] = np.maximum.reduce([so_far, alone[m], together])
        best = max(bounds, key=lambda m: (float(bounds[m].sum()), -m))
        chosen.append(best)
        so_far = bounds[best]
        steps.append({"chosen": best, "bound": float(bounds[best].sum()),
                      "per_factor": [float(b) for b in bounds[best]],
                      "candidates": {str(m): float(b.sum()) for m, b in bounds.items()}})
    return {"chosen": chosen, "steps": steps, "pool_cubes": int(good.sum()),
            "no_information": NO_INFORMATION * unit.shape[1]}
