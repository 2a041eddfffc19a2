"""Synthetic cube trajectories like the simulator's, for the scoring's tests, its
benchmark (:mod:`cc_drake.bench.scoring`) and the γ study (:mod:`cc_drake.studies.gamma`).
"""

from __future__ import annotations

import numpy as np

from cc_drake.episode import FRAME_PERIOD, START_HEIGHT

__all__ = ["CUBE_START", "draw_fit_and_eval", "synthetic_trajectories"]

CUBE_START = np.array([0.0, 0.0, START_HEIGHT])  # m, the default cube's centre on the table


def synthetic_trajectories(
    n_per_group: int,
    *,
    rng: np.random.Generator,
    n_frames: int = 198,
    noise: float = 5e-4,
    amplitudes_mm=((40.0, 150.0), (5.0, 40.0)),
    onsets_s=((0.10, 0.25), (0.15, 0.35)),
    heading: float = 0.6,
    heading_spread: float = 0.15,
    same_groups: bool = False,
):
    """Cube paths pushed by one plan: (2n, n_frames, 3) in metres and groups (2n,).

    Every cube starts near CUBE_START (±1 mm) and is pushed in about the same direction,
    ``heading`` (rad from x) with a normal spread ``heading_spread`` (rad; 0.15 ≈ 9°), as
    one plan pushes every cube. Group 0 ("light") slides a log-uniform distance in
    ``amplitudes_mm[0]`` with a smooth ramp of 0.25–0.45 s; group 1 ("heavy") jerks a
    distance in ``amplitudes_mm[1]`` and stops, 1 - exp(-t/τ) with τ 30–80 ms (the
    original's cubes moved 188 mm median at 0.01 kg, 13 mm at 0.34 kg). Motion starts at a uniform time in ``onsets_s[group]``. Gaussian
    noise ``noise`` (m) on every coordinate of every frame. ``same_groups``: both halves
    drawn from group 0, so the labels carry no information (a null case).

    >>> X, z = synthetic_trajectories(3, rng=np.random.default_rng(0))
    >>> X.shape, z.tolist()
    ((6, 198, 3), [0, 0, 0, 1, 1, 1])
    """
    t = np.arange(1, n_frames + 1) * FRAME_PERIOD
    groups = np.repeat([0, 1], n_per_group)
    paths = np.empty((2 * n_per_group, n_frames, 3))
    for index, group in enumerate(groups):
        kind = 0 if same_groups else int(group)
        low, high = amplitudes_mm[kind]
        amplitude = 1e-3 * np.exp(rng.uniform(np.log(low), np.log(high)))
        onset = rng.uniform(*onsets_s[kind])
        if kind == 0:
            phase = np.clip((t - onset) / rng.uniform(0.25, 0.45), 0.0, 1.0)
            profile = phase * phase * (3.0 - 2.0 * phase)
        else:
            profile = 1.0 - np.exp(-np.maximum(t - onset, 0.0) / rng.uniform(0.03, 0.08))
        angle = heading + rng.normal(0.0, heading_spread)
        direction = np.array([np.cos(angle), np.sin(angle), 0.0])
        start = CUBE_START + np.append(rng.normal(0.0, 1e-3, 2), 0.0)
        paths[index] = start + amplitude * profile[:, None] * direction
    paths += rng.normal(0.0, noise, paths.shape)
    return paths, groups


def draw_fit_and_eval(seed: int, n_per_group: int = 10, **variant):
    """(fit_x, fit_z, eval_x, eval_z) of one seed: two independent draws of
    :func:`synthetic_trajectories` (``variant``: its keyword arguments).

    >>> fit_x, fit_z, eval_x, eval_z = draw_fit_and_eval(0, 2)
    >>> fit_x.shape, eval_z.tolist()
    ((4, 198, 3), [0, 0, 1, 1])
    """
    rng = np.random.default_rng(seed)
    fit_x, fit_z = synthetic_trajectories(n_per_group, rng=rng, **variant)
    eval_x, eval_z = synthetic_trajectories(n_per_group, rng=rng, **variant)
    return fit_x, fit_z, eval_x, eval_z
