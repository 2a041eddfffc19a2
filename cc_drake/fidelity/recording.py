"""Recordings of a scene's response to plans: the original's, and ours in the same format.

A recording is an ``.npz`` file (the format of ``record_runs.py`` beside the shared
recording of the original CausalWorld scene) holding, for F factor sets and P plans:

=========================  ==================  ==========================================
key                        shape               meaning
=========================  ==================  ==========================================
``plans``                  (P, 6, 9)           the plans, actions in [-1, 1]
``factors``                JSON text           a list of F ``{factor: value}`` dicts
``cube_position``          (F, P, 198, 3)      cube centre p_WC, m, table surface at z = 0
``cube_quaternion_xyzw``   (F, P, 198, 4)      cube orientation, Bullet order (x, y, z, w)
``q``                      (F, P, 198, 9)      joint positions, rad, actuator order
``v`` (optional)           (F, P, 198, 9)      joint velocities, rad/s
``tips`` (optional)        (F, P, 198, 9)      fingertip centres, m (3 fingers x xyz)
=========================  ==================  ==========================================

Frame ``k`` is the state at the end of the (k+1)-th 4 ms step. Missing factors in a
set take the *recording's* defaults (:data:`ORIGINAL_DEFAULTS`, CausalWorld's own,
which differ from :class:`cc_drake.Factors`' in mass and size).
"""

from __future__ import annotations

import dataclasses
import json
import zipfile
from pathlib import Path

import numpy as np

from cc_drake.episode import ACTION_DIM, HORIZON, NUM_FRAMES
from cc_drake.factors import FACTOR_NAMES, Factors

RECORDINGS_DIR = Path(__file__).resolve().parent / "recordings"
"""The recordings shipped with the package."""
DEFAULT_RECORDING = RECORDINGS_DIR / "original_runs.npz"
"""The shared recording of the original: 48 plans x 8 factor sets."""

ORIGINAL_DEFAULTS = {"mass": 0.1, "size": 0.065, "lateral_friction": 1.0,
                     "spinning_friction": 0.001, "gravity": -9.81}
"""CausalWorld's defaults, which the recordings' factor sets start from."""

_REQUIRED = ("plans", "factors", "cube_position", "cube_quaternion_xyzw", "q")
_OPTIONAL = ("v", "tips")
_WIDTH = {"cube_position": 3, "cube_quaternion_xyzw": 4, "q": 9, "v": 9, "tips": 9}


@dataclasses.dataclass(frozen=True)
class Recording:
    """Episodes of P plans under F factor sets, frame by frame (see the module docstring).

    Attributes:
        plans: (P, 6, 9).
        factor_sets: F validated :class:`~cc_drake.Factors`.
        cube_position: (F, P, 198, 3) m.
        cube_quaternion_xyzw: (F, P, 198, 4).
        q: (F, P, 198, 9) rad.
        v: (F, P, 198, 9) rad/s, or ``None``.
        tips: (F, P, 198, 9) m, or ``None``.
        source: where it was read from (for messages).
    """

    plans: np.ndarray
    factor_sets: tuple[Factors, ...]
    cube_position: np.ndarray
    cube_quaternion_xyzw: np.ndarray
    q: np.ndarray
    v: np.ndarray | None = None
    tips: np.ndarray | None = None
    source: str = "<memory>"

    @property
    def num_sets(self) -> int:
        return len(self.factor_sets)

    @property
    def num_plans(self) -> int:
        return int(self.plans.shape[0])

    def select(self, *, sets=None, plans=None) -> Recording:
        """The sub-recording of some factor sets and plans (indices, in the given order)."""
        sets = np.arange(self.num_sets) if sets is None else np.asarray(sets, dtype=int)
        plans = np.arange(self.num_plans) if plans is None else np.asarray(plans, dtype=int)
        for name, index, count in (("sets", sets, self.num_sets), ("plans", plans, self.num_plans)):
            if index.size == 0 or index.min() < 0 or index.max() >= count:
                raise ValueError(f"{self.source}: {name} {index.tolist()} not in 0..{count - 1}")

        def pick(array):
            return None if array is None else array[sets][:, plans]

        return dataclasses.replace(
            self, plans=self.plans[plans], factor_sets=tuple(self.factor_sets[i] for i in sets),
            cube_position=pick(self.cube_position),
            cube_quaternion_xyzw=pick(self.cube_quaternion_xyzw),
            q=pick(self.q), v=pick(self.v), tips=pick(self.tips),
        )

    def save(self, path: str | Path) -> Path:
        """Writes the recording as ``.npz`` in the format it is read in."""
        import io

        from cc_drake.files import write_bytes_atomic

        arrays = {"plans": self.plans, "factors": np.array(json.dumps(
            [f.as_dict() for f in self.factor_sets])),
            "cube_position": self.cube_position,
            "cube_quaternion_xyzw": self.cube_quaternion_xyzw, "q": self.q}
        arrays.update({k: getattr(self, k) for k in _OPTIONAL if getattr(self, k) is not None})
        buffer = io.BytesIO()
        np.savez_compressed(buffer, **arrays)
        return write_bytes_atomic(Path(path), buffer.getvalue())


def load_recording(path: str | Path | None = None) -> Recording:
    """Reads and checks a recording; every problem is a ``ValueError`` naming file and key.

    Args:
        path: an ``.npz`` in the format above; ``None`` for :data:`DEFAULT_RECORDING`.
    """
    path = Path(DEFAULT_RECORDING if path is None else path)
    if not path.is_file():
        raise FileNotFoundError(f"recording {path}: no such file")
    if not zipfile.is_zipfile(path):  # numpy would try it as a pickle and say so
        raise ValueError(f"recording {path}: not an .npz recording (not a zip archive: e.g. "
                         "a text file); give an .npz written by `cc-drake fidelity` "
                         "(ours.npz) or a recording of the original")
    try:
        with np.load(path, allow_pickle=False) as data:
            contents = {key: data[key] for key in data.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as error:
        raise ValueError(f"recording {path}: not a readable .npz file ({error})") from None
    missing = [key for key in _REQUIRED if key not in contents]
    if missing:
        raise ValueError(f"recording {path}: missing key(s) {missing}; "
                         f"a recording holds {list(_REQUIRED)} (+ optional {list(_OPTIONAL)})")
    plans = np.asarray(contents["plans"], dtype=float)
    if plans.ndim != 3 or plans.shape[1:] != (HORIZON, ACTION_DIM) or len(plans) == 0:
        raise ValueError(f"recording {path}: key 'plans' has shape {plans.shape}, "
                         f"expected (P, {HORIZON}, {ACTION_DIM})")
    if not np.all(np.isfinite(plans)) or np.any(np.abs(plans) > 1.0 + 1e-6):
        raise ValueError(f"recording {path}: key 'plans' has entries outside [-1, 1]")
    factor_sets = _FactorSets(path, contents["factors"])
    expected = (len(factor_sets), len(plans), NUM_FRAMES)
    arrays = {}
    for key in _REQUIRED[2:] + _OPTIONAL:
        if key not in contents:
            continue
        array = np.asarray(contents[key], dtype=float)
        if array.shape != expected + (_WIDTH[key],):
            raise ValueError(f"recording {path}: key {key!r} has shape {array.shape}, "
                             f"expected {expected + (_WIDTH[key],)} (sets, plans, frames, ...)")
        arrays[key] = array
    return Recording(plans=np.clip(plans, -1.0, 1.0), factor_sets=factor_sets,
                     source=str(path), **arrays)


def _FactorSets(path: Path, text) -> tuple[Factors, ...]:
    try:
        sets = json.loads(str(text))
    except json.JSONDecodeError as error:
        raise ValueError(f"recording {path}: key 'factors' is not JSON ({error})") from None
    if not isinstance(sets, list) or not sets:
        raise ValueError(f"recording {path}: key 'factors' must be a non-empty JSON list")
    factor_sets = []
    for index, values in enumerate(sets):
        if not isinstance(values, dict):
            raise ValueError(f"recording {path}: factors[{index}] is not a {{factor: value}} dict")
        unknown = sorted(set(values) - set(FACTOR_NAMES))
        if unknown:
            raise ValueError(f"recording {path}: factors[{index}] has unknown factor(s) {unknown}")
        try:
            factor_sets.append(Factors(**{**ORIGINAL_DEFAULTS, **values}))
        except ValueError as error:
            raise ValueError(f"recording {path}: factors[{index}]: {error}") from None
    return tuple(factor_sets)
