"""The amortised joint posterior over the five factors: sbi's NPE, trained once.

The parameters are the factors' positions in their ranges, u in [0, 1]^5, under a
uniform prior (``BoxUniform``). The flow is trained on logit(u), under the uniform
prior carried to the logit axis (sbi's prior a ``TransformedDistribution`` of the box),
and its draws are mapped back with the sigmoid, so every draw lies inside the prior's
support: trained on u itself, 19 % of the held-out cubes of a 300-cube build had draws
outside [0, 1] that had to be clipped to the edge (a pile of probability there), and
the 50 % intervals covered 0.57-0.77 instead of 0.5 (0.44-0.68 on the logit axis, the
error unchanged). The observation is the summary of the K pushes
(:mod:`cc_drake.identify.summary`). Summary entries constant over the training set are
dropped (NPE z-scores its inputs) and cubes with a failed push are left out. Training
and sampling run on one torch thread with fixed seeds, so a build and its answers are
reproducible; sbi's TensorBoard logging is off (the estimation baseline's tracker).

Files: ``posterior.pt`` (the trained density estimator, ``torch.save``) and
``posterior.json`` (the kept summary entries, the estimator, epochs, training pairs, and
``space``: ``logit``; a posterior saved before the logit axis has none and is read as
trained on u, its draws clipped as they were then).
"""

from __future__ import annotations

import contextlib
import io
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cc_drake.estimation.baseline import SilentTracker, require_sbi
from cc_drake.files import read_json, write_json_atomic

__all__ = ["Posterior"]

NUM_FACTORS = 5
_EDGE = 1e-6
"""u is kept this far inside (0, 1) before the logit."""


def _prior(space: str):
    import torch
    from sbi.utils import BoxUniform
    from torch.distributions import SigmoidTransform, TransformedDistribution

    box = BoxUniform(torch.zeros(NUM_FACTORS), torch.ones(NUM_FACTORS))
    return TransformedDistribution(box, [SigmoidTransform().inv]) if space == "logit" else box


def to_logit(unit: np.ndarray) -> np.ndarray:
    """u in [0, 1] -> logit(u), u first kept _EDGE inside the box."""
    from scipy.special import logit

    return logit(np.clip(np.asarray(unit, np.float64), _EDGE, 1.0 - _EDGE))


def _quiet():
    stack = contextlib.ExitStack()
    stack.enter_context(contextlib.redirect_stdout(io.StringIO()))
    stack.enter_context(warnings.catch_warnings())
    warnings.simplefilter("ignore")
    return stack


@dataclass
class Posterior:
    """A trained NPE posterior q(u | x) over the unit cube of the five factors.

    Attributes:
        estimator: sbi's trained density estimator (a torch module).
        keep: (F,) bool, the summary entries it reads.
        info: estimator name, epochs, training pairs.
    """

    estimator: object
    keep: np.ndarray
    info: dict

    @classmethod
    def fit(cls, unit, x, *, estimator: str = "nsf", seed: int = 0) -> Posterior:
        """Train on ``unit`` (N, 5) in [0, 1] and summaries ``x`` (N, F); rows of x with
        NaN (failed pushes) are left out."""
        require_sbi()
        import torch
        from sbi.inference import NPE

        torch.set_num_threads(1)
        torch.manual_seed(int(seed))
        unit, x = np.asarray(unit, np.float64), np.asarray(x, np.float64)
        good = np.all(np.isfinite(x), axis=1)
        if good.sum() < 10:
            raise ValueError(f"only {int(good.sum())} training cubes without a failed push; "
                             "NPE needs at least 10")
        keep = np.ptp(x[good], axis=0) > 0.0
        if not keep.any():
            raise ValueError("no summary entry varies over the training cubes: the pushes "
                             "never move the cube nor the fingers differently")
        inference = NPE(prior=_prior("logit"), density_estimator=estimator,
                        show_progress_bars=False, tracker=SilentTracker())
        with _quiet():
            net = inference.append_simulations(
                torch.tensor(to_logit(unit[good]), dtype=torch.float32),
                torch.tensor(x[good][:, keep], dtype=torch.float32),
            ).train(show_train_summary=False)
        summary = inference._summary
        info = {"estimator": estimator, "space": "logit", "train_pairs": int(good.sum()),
                "train_failed": int((~good).sum()),
                "epochs": int(summary["epochs_trained"][-1]),
                "best_validation_loss": float(summary["best_validation_loss"][-1])}
        return cls(estimator=net.eval(), keep=keep, info=info)

    @property
    def space(self) -> str:
        """``logit`` (trained on logit(u)), or ``unit`` for a posterior saved before."""
        return self.info.get("space", "unit")

    def _direct(self):
        from sbi.inference.posteriors import DirectPosterior

        return DirectPosterior(posterior_estimator=self.estimator, prior=_prior(self.space))

    def sample(self, x, count: int = 1000, *, seed: int = 0) -> np.ndarray:
        """(M, count, 5) posterior draws of u for summaries ``x`` (M, F); NaN for rows
        of x with NaN (a failed push).

        The draws are the flow's on the logit axis mapped back with the sigmoid, inside
        (0, 1) by construction. (For a posterior trained on u itself, saved before, a
        draw outside [0, 1] is clipped to its edge; sbi's rejection sampling is not used:
        for a summary unlike the training set's it can accept none and never end.)
        ``last_leakage`` (M,) holds the fraction of each cube's draws that were outside
        [0, 1] before the clip (0 on the logit axis)."""
        import torch

        torch.set_num_threads(1)
        x = np.atleast_2d(np.asarray(x, np.float64))
        if x.shape[1] != len(self.keep):
            raise ValueError(f"summaries have {x.shape[1]} entries; this posterior reads "
                             f"{len(self.keep)} (another number of pushes?)")
        out = np.full((len(x), count, NUM_FACTORS), np.nan)
        good = np.all(np.isfinite(x), axis=1)
        self.last_leakage = np.full(len(x), np.nan)
        if good.any():
            torch.manual_seed(int(seed))
            with _quiet(), torch.no_grad():
                draws = self._direct().sample_batched(
                    (count,), x=torch.tensor(x[good][:, self.keep], dtype=torch.float32),
                    show_progress_bars=False, reject_outside_prior=False)
            draws = np.moveaxis(draws.detach().numpy().astype(np.float64), 0, 1)
            if self.space == "logit":
                from scipy.special import expit

                draws = expit(draws)  # no overflow warning for a far tail
            self.last_leakage[good] = np.mean(np.any((draws < 0) | (draws > 1), axis=2), axis=1)
            out[good] = np.clip(draws, 0.0, 1.0)
        return out

    def save(self, folder: Path) -> None:
        import torch

        folder = Path(folder)
        temporary = folder / ".posterior.tmp.pt"
        torch.save(self.estimator, temporary)
        temporary.replace(folder / "posterior.pt")
        write_json_atomic(folder / "posterior.json", {**self.info, "keep": self.keep.tolist()})

    @classmethod
    def load(cls, folder: Path) -> Posterior:
        require_sbi()
        import torch

        folder = Path(folder)
        info = read_json(folder / "posterior.json", what="posterior")
        keep = np.asarray(info.pop("keep"), dtype=bool)
        estimator = torch.load(folder / "posterior.pt", weights_only=False)
        return cls(estimator=estimator.eval(), keep=keep, info=info)
