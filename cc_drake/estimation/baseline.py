"""The baseline: sbi's neural posterior estimation (NPE) at the tree's simulation budget.

What a user would pick instead of a tree of experiments: simulate ``n_train`` cubes with
the factor drawn from a uniform prior over the tree's root interval (the nuisance
factors drawn from their ranges, as for the held-out cubes) under *one fixed plan*,
and train sbi's ``NPE`` (a neural spline flow, see :data:`DENSITY_ESTIMATOR`) on
(value, summary) pairs. ``n_train`` equals the episodes the tree's build simulated, so both
methods spend the same simulation budget. Two plans (variants): the tree's root plan
(searched to split the whole range, so informative), and a random fixed plan (seeded
uniform in [-1, 1]: what one gets without any search).

Summary statistics: the trajectory itself, downsampled: the cube's displacement from
its first frame, in mm, rounded to the scorer's resolution (0.1 mm, what q_M sees too),
every 11th frame (18 frames x 3 axes = 54 numbers). Why: it keeps everything the tree's
q_M compares (the whole path, not a few features chosen by hand that might miss what a
plan does), and 54 inputs are few enough for ~10^3 training pairs; NPE z-scores them.

Per held-out cube: the posterior mean (the point estimate), the 5 % and 95 % quantiles
of 1000 posterior samples (the 90 % credible interval), its coverage and width.
Torch runs on the CPU with one thread and a fixed seed; sbi is imported only here, and
only when asked (``pip install 'cc-drake[sbi]'``).
"""

from __future__ import annotations

import contextlib
import io
import warnings
from dataclasses import dataclass

import numpy as np

__all__ = ["SUMMARY_STRIDE", "NPEResult", "SilentTracker", "require_sbi", "summaries",
           "train_and_infer"]

SUMMARY_STRIDE = 11
"""Every 11th frame of 198: 18 frames."""

DENSITY_ESTIMATOR = "nsf"
"""A neural spline flow: sbi's default (MAF) is only a Gaussian for a one-dimensional
parameter (sbi warns so), and a posterior near a range's end is not Gaussian."""


def require_sbi():
    """The sbi module; ValueError with the install command when it is missing."""
    try:
        import sbi  # noqa: F401
        import torch  # noqa: F401
    except ModuleNotFoundError as error:
        raise ValueError(
            f"the sbi baseline needs the package {error.name!r}: install the extra with "
            "pip install -e '.[sbi]' (torch's CPU build first, see the Makefile), or run "
            "with --baseline none") from None
    import sbi

    return sbi


def summaries(trajectories, *, resolution: float = 1e-4) -> np.ndarray:
    """(N, 54) summaries of trajectories (N, 198, 3) in metres (see the module doc);
    rows of failed (NaN) episodes are NaN."""
    x = np.asarray(trajectories, dtype=np.float64)
    if resolution > 0.0:
        x = np.round(x / resolution) * resolution
    displacement = (x - x[:, :1, :])[:, SUMMARY_STRIDE - 1 :: SUMMARY_STRIDE, :]
    return 1000.0 * displacement.reshape(len(x), -1)


@dataclass(frozen=True)
class NPEResult:
    """Posterior summaries of M held-out cubes: mean (M,), low and high (M,) the 5 % and
    95 % quantiles; NaN where the cube's episode failed. n_train: the pairs trained on
    (failed training episodes are left out); epochs: training epochs. uninformative:
    no summary varied over the training set, so the result is the prior."""

    mean: np.ndarray
    low: np.ndarray
    high: np.ndarray
    n_train: int
    epochs: int
    uninformative: bool = False


class SilentTracker:
    """sbi's Tracker protocol doing nothing: by default sbi writes TensorBoard logs into
    ./sbi-logs of the working directory."""

    log_dir = None

    def log_metric(self, name, value, step=None) -> None:
        pass

    def log_metrics(self, metrics, step=None) -> None:
        pass

    def log_params(self, params) -> None:
        pass

    def add_figure(self, name, figure, step=None) -> None:
        pass

    def flush(self) -> None:
        pass


def _prior_result(interval, count: int, n_train: int) -> NPEResult:
    """The prior as the posterior: what a summary that never varies (a plan that never
    moves the cube) allows; NPE can not be trained on it."""
    low, high = float(interval[0]), float(interval[1])
    full = np.full(count, 1.0)
    return NPEResult(mean=full * 0.5 * (low + high), low=full * (low + 0.05 * (high - low)),
                     high=full * (low + 0.95 * (high - low)), n_train=n_train, epochs=0,
                     uninformative=True)


def train_and_infer(theta, x_train, x_test, *, interval, seed: int, samples: int = 1000,
                    quiet: bool = True) -> NPEResult:
    """Train NPE on (theta (N,), x_train (N, F)) with a uniform prior over ``interval``;
    posterior summaries for x_test (M, F)."""
    require_sbi()
    import torch
    from sbi.inference import NPE
    from sbi.utils import BoxUniform

    torch.set_num_threads(1)
    torch.manual_seed(int(seed))
    theta = np.asarray(theta, dtype=np.float64)
    x_train, x_test = np.asarray(x_train, np.float64), np.asarray(x_test, np.float64)
    good = np.all(np.isfinite(x_train), axis=1)
    varying = np.ptp(x_train[good], axis=0) > 0.0 if good.any() else np.zeros(0, bool)
    if not varying.any():
        return _prior_result(interval, len(x_test), int(good.sum()))
    x_train, x_test = x_train[:, varying], x_test[:, varying]
    prior = BoxUniform(torch.tensor([float(interval[0])]), torch.tensor([float(interval[1])]))
    inference = NPE(prior=prior, density_estimator=DENSITY_ESTIMATOR,
                    show_progress_bars=False, tracker=SilentTracker())
    with contextlib.ExitStack() as stack:
        if quiet:
            stack.enter_context(contextlib.redirect_stdout(io.StringIO()))
            stack.enter_context(warnings.catch_warnings())
            warnings.simplefilter("ignore")
        inference.append_simulations(
            torch.tensor(theta[good, None], dtype=torch.float32),
            torch.tensor(x_train[good], dtype=torch.float32),
        ).train(show_train_summary=False)
        posterior = inference.build_posterior()
        mean, low, high = (np.full(len(x_test), np.nan) for _ in range(3))
        for index, row in enumerate(x_test):
            if not np.all(np.isfinite(row)):
                continue
            draws = posterior.sample((samples,), x=torch.tensor(row, dtype=torch.float32),
                                     show_progress_bars=False).numpy()[:, 0]
            mean[index] = draws.mean()
            low[index], high[index] = np.quantile(draws, [0.05, 0.95])
    epochs = int(inference._summary["epochs_trained"][-1])
    return NPEResult(mean=mean, low=low, high=high, n_train=int(good.sum()), epochs=epochs)
