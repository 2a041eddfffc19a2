"""Rollouts: plans run on many factor variations, by persistent workers (docs/rollout.md).

- :mod:`cc_drake.rollout.engine`: :class:`RolloutEngine` (one plan or a batch on N
  variations, backends serial/threads/processes/ray, dead workers restarted),
  :class:`RolloutResult`, :func:`simulate`.
- :mod:`cc_drake.rollout.workers`: a worker's :class:`Shard` of variations, the ways to
  run it (:class:`LocalWorker`, :class:`ProcessWorker`) and the typed requests a worker
  answers (:class:`WarmUp`, :class:`RunPlans`, :class:`Begin`, :class:`StepKnot`,
  :class:`Episodes`, :class:`SetFactorSets`).
- :mod:`cc_drake.rollout.pool`: :class:`EnginePool`, one engine reused for call after
  call on other cubes (its diagrams changed in place, not built again).
- :mod:`cc_drake.rollout.ray_actors`: the ``"ray"`` backend's workers, Ray actors.
- :mod:`cc_drake.rollout.ray_session`: Ray itself, optional (``pip install
  'cc-drake[ray]'``): :class:`RaySession` connects to a cluster or starts Ray here; the
  experiment executor uses it too.

Nothing here imports pydrake or Ray at import time: a worker builds its diagrams on its
first call, and Ray is imported only when it is used.
"""

from cc_drake.rollout.engine import (
    BACKENDS,
    DEFAULT_WORKERS,
    MAX_DEATHS_IN_A_ROW,
    RolloutEngine,
    RolloutResult,
    RolloutWorkerError,
    check_backend,
    simulate,
    validate_plans,
)
from cc_drake.rollout.pool import EnginePool
from cc_drake.rollout.ray_actors import RayWorker, check_ray_capacity
from cc_drake.rollout.ray_session import (
    RAY_MISSING,
    RaySession,
    check_address,
    death_summary,
    ensure_ray,
    import_ray,
)
from cc_drake.rollout.workers import (
    Begin,
    Episodes,
    LocalWorker,
    ProcessWorker,
    Request,
    RunPlans,
    SetFactorSets,
    Shard,
    StepKnot,
    Stopped,
    WarmUp,
    WorkerDied,
    describe_exit,
    this_process,
)

__all__ = [
    "BACKENDS",
    "DEFAULT_WORKERS",
    "EnginePool",
    "MAX_DEATHS_IN_A_ROW",
    "RAY_MISSING",
    "Begin",
    "Episodes",
    "LocalWorker",
    "ProcessWorker",
    "RaySession",
    "RayWorker",
    "Request",
    "RolloutEngine",
    "RolloutResult",
    "RolloutWorkerError",
    "RunPlans",
    "SetFactorSets",
    "Shard",
    "StepKnot",
    "Stopped",
    "WarmUp",
    "WorkerDied",
    "check_address",
    "check_backend",
    "check_ray_capacity",
    "death_summary",
    "describe_exit",
    "ensure_ray",
    "import_ray",
    "simulate",
    "this_process",
    "validate_plans",
]
