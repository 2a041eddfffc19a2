"""The numbers a push gives the estimator: where the cube went, how it turned, the fingers.

Per push (one episode of 198 frames) the summary holds, at every 22nd frame (9 frames,
t = 88 ms ... 792 ms):

- the cube centre p_WC in mm, rounded to the scorer's 0.1 mm (27 numbers): the push
  (mass, lateral friction), and the height at rest, which is half the edge;
- the cube's turn about the vertical since the start, in rad, unwrapped over all frames
  (9 numbers): spinning friction resists exactly this;
- the joint angles at the end of knots 2, 4 and 6, in rad (27 numbers): gravity loads
  the fingers, and a cube in the way stops them.

63 numbers a push, ``63 K`` for K pushes, in push order. A failed episode's summary is
NaN. Why these: they keep what each factor acts on, with ~10^2 inputs for ~10^3
training cubes (the estimation baseline's 54 displacements per push keep only the
first of the three, and can not tell gravity or spinning friction).
"""

from __future__ import annotations

import numpy as np

from cc_drake.episode import CUBE_POSITION, NUM_FRAMES

__all__ = ["FRAMES", "JOINT_FRAMES", "PUSH_SUMMARY_SIZE", "push_summaries",
           "summaries_from_results"]

FRAMES = np.arange(21, NUM_FRAMES, 22)
"""The 9 frames the cube is sampled at (the end of frames 22, 44, ..., 198)."""
JOINT_FRAMES = np.array([65, 131, 197])
"""The ends of knots 2, 4 and 6 (33 frames a knot)."""
PUSH_SUMMARY_SIZE = 3 * len(FRAMES) + len(FRAMES) + 9 * len(JOINT_FRAMES)
_QUATERNION_WXYZ = slice(0, 4)
_JOINTS = slice(0, 9)


def _yaw_matrix_entries(quaternion_wxyz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """R[0, 0] and R[1, 0] of the rotations (..., 4) wxyz: the x axis's heading."""
    w, x, y, z = np.moveaxis(quaternion_wxyz, -1, 0)
    return 1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + w * z)


def _turn(quaternion_wxyz: np.ndarray) -> np.ndarray:
    """(N, 198) the turn about world z since frame 0, unwrapped, rad."""
    q = np.asarray(quaternion_wxyz, dtype=np.float64)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w0, v0 = q[:, :1, 0], -q[:, :1, 1:]  # the start's inverse, conjugate
    w1, v1 = q[..., 0], q[..., 1:]
    # relative rotation R_t R_0^T as the quaternion q_t * conj(q_0)
    w = w1 * w0 - np.sum(v1 * v0, axis=-1)
    v = w1[..., None] * v0 + w0[..., None] * v1 + np.cross(v1, v0)
    cos_entry, sin_entry = _yaw_matrix_entries(np.concatenate([w[..., None], v], axis=-1))
    return np.unwrap(np.arctan2(sin_entry, cos_entry), axis=1)


def push_summaries(cube_position, cube_quaternion_wxyz, joint_angles, *,
                   resolution: float = 1e-4) -> np.ndarray:
    """(N, 63) summaries of N episodes of one push (see the module doc).

    Args:
        cube_position: (N, 198, 3) p_WC, m.
        cube_quaternion_wxyz: (N, 198, 4) the cube's orientation, w first.
        joint_angles: (N, 198, 9) rad, actuator order.
    Rows with any non-finite input are NaN.

    >>> frames = np.zeros((1, 198, 3)); frames[..., 2] = 0.0325
    >>> quaternion = np.tile([1.0, 0, 0, 0], (1, 198, 1))
    >>> s = push_summaries(frames, quaternion, np.zeros((1, 198, 9)))
    >>> s.shape, float(s[0, 2])
    ((1, 63), 32.5)
    """
    position = np.asarray(cube_position, dtype=np.float64)
    if resolution > 0.0:
        position = np.round(position / resolution) * resolution
    turn = _turn(cube_quaternion_wxyz)
    joints = np.asarray(joint_angles, dtype=np.float64)
    n = len(position)
    out = np.concatenate([1000.0 * position[:, FRAMES].reshape(n, -1), turn[:, FRAMES],
                          joints[:, JOINT_FRAMES].reshape(n, -1)], axis=1)
    bad = ~(np.all(np.isfinite(out), axis=1)
            & np.all(np.isfinite(np.asarray(cube_position, dtype=np.float64)), axis=(1, 2))
            & np.all(np.isfinite(np.asarray(cube_quaternion_wxyz, dtype=np.float64)), axis=(1, 2))
            & np.all(np.isfinite(joints), axis=(1, 2)))
    out[bad] = np.nan
    return out


def summaries_from_results(results) -> np.ndarray:
    """(N, 63 K) summaries from K rollout results (one per push) over the same N cubes:
    each result has ``cube_states`` (N, 198, 13) and ``robot_states`` (N, 198, 18);
    a failed episode (``failures``) makes its cube's row NaN."""
    parts = []
    for result in results:
        cube = np.asarray(result.cube_states, dtype=np.float64)
        summary = push_summaries(cube[:, :, CUBE_POSITION], cube[:, :, _QUATERNION_WXYZ],
                                 np.asarray(result.robot_states)[:, :, _JOINTS])
        summary[np.array([f is not None for f in result.failures], dtype=bool)] = np.nan
        parts.append(summary)
    out = np.concatenate(parts, axis=1)
    out[~np.all(np.isfinite(out), axis=1)] = np.nan
    return out
