"""The ``"ray"`` backend of :class:`cc_drake.rollout.engine.RolloutEngine`: one actor per worker.

Each actor is a :class:`cc_drake.rollout.workers.Shard` living in a Ray worker process
(one CPU each, anywhere in the cluster); it builds its variations once, on its first
call, exactly as a "processes" worker does, so the episodes are bitwise those of the
"serial" backend. The nodes need cc-drake installed (the same version), nothing else:
plans go to the actors and episodes come back through Ray's object store.
"""

from __future__ import annotations

from cc_drake.rollout.ray_session import death_summary, ensure_ray, import_ray
from cc_drake.rollout.workers import Answer, Request, Shard, WorkerDied

__all__ = ["RayWorker", "check_ray_capacity"]

_ACTOR_CLASS = None


def _ActorClass():
    global _ACTOR_CLASS
    if _ACTOR_CLASS is None:
        _ACTOR_CLASS = import_ray().remote(Shard)
    return _ACTOR_CLASS


def check_ray_capacity(workers: int) -> None:
    """Start a local Ray if none runs; ValueError if the cluster has fewer CPUs than
    ``workers`` (the actors would wait for them for ever)."""
    ray = ensure_ray()
    cpus = int(ray.cluster_resources().get("CPU", 0))
    if cpus < workers:
        raise ValueError(f"workers: {workers} Ray actors need {workers} CPUs but the Ray "
                         f"cluster has {cpus}; use fewer workers or a larger cluster")


class RayWorker:
    """A shard in a Ray actor; ``call`` blocks until the actor answers."""

    def __init__(self, factor_sets, config):
        self._ray = import_ray()
        self._actor = _ActorClass().options(num_cpus=1, max_restarts=0).remote(
            list(factor_sets), config)
        self._where = self._actor.where.remote()

    @property
    def where(self) -> str:
        if not isinstance(self._where, str):
            try:
                self._where = f"Ray actor, {self._ray.get(self._where, timeout=5)}"
            except Exception:  # noqa: BLE001 (dead or unreachable: say so)
                self._where = "Ray actor, process unknown"
        return self._where

    def call(self, request: Request[Answer]) -> Answer:
        exceptions = self._ray.exceptions
        try:
            value = self._ray.get(self._actor.serve.remote(request))
        except exceptions.RayTaskError as error:
            raise RuntimeError(f"rollout worker actor failed: {error.cause!r}") from None
        except (exceptions.RayActorError, exceptions.WorkerCrashedError,
                exceptions.ObjectLostError) as error:
            raise WorkerDied(death_summary(error)) from None
        self.where  # noqa: B018 (answered before this call: resolve it while alive)
        return value

    def close(self, *, abort: bool = False) -> None:
        try:
            self._ray.kill(self._actor)
        except Exception:  # noqa: BLE001 (already dead, or Ray shut down)
            pass
