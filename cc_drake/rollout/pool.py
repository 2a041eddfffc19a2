"""One rollout engine for call after call on other cubes: :class:`EnginePool`.

Code that simulates many sets of cubes one after another (the identifier's training
chunks, its held-out cubes, a design's searches) takes a simulator of the shape
``engines(factor_sets) -> context manager -> engine``. A plain factory builds a new
:class:`~cc_drake.rollout.engine.RolloutEngine` (a diagram per cube) for every call;
an :class:`EnginePool` keeps one engine and gives it the next call's cubes with
:meth:`RolloutEngine.set_factor_sets <cc_drake.rollout.engine.RolloutEngine.set_factor_sets>`,
so the diagrams are built once, for the largest call, and changed in place after
that (the episodes bitwise those of new diagrams, tested). Leaving a call's ``with``
block keeps the engine; leaving it on an exception (Ctrl-C) closes it at once.
"""

from __future__ import annotations

from cc_drake.rollout.engine import RolloutEngine, check_backend

__all__ = ["EnginePool"]


class EnginePool:
    """``factor_sets -> engine``, one :class:`RolloutEngine` reused for every call.

    Args:
        backend, workers, config: as for :class:`RolloutEngine` (checked here, before
            anything is built).

    Use as a context manager (or call :meth:`close`) so the workers end.

    Attributes:
        diagrams_built: how many variations were built so far (the first call's cubes,
            plus any call's cubes beyond the number built).
    """

    def __init__(self, *, backend: str = "threads", workers: int | None = None, config=None):
        self._workers = check_backend(backend, workers)
        self._backend, self._config = backend, config
        self._engine: RolloutEngine | None = None
        self.diagrams_built = 0

    def __call__(self, factor_sets) -> _Lease:
        if self._engine is None:
            self._engine = RolloutEngine(factor_sets, backend=self._backend,
                                         workers=self._workers, config=self._config)
            self.diagrams_built = len(self._engine)
        else:
            self.diagrams_built += self._engine.set_factor_sets(factor_sets)
        return _Lease(self)

    def __enter__(self) -> EnginePool:
        return self

    def __exit__(self, exc_type, *exc) -> None:
        self.close(abort=exc_type is not None)

    def close(self, *, abort: bool = False) -> None:
        """Ends the engine's workers (a later call starts a new engine)."""
        if self._engine is not None:
            self._engine.close(abort=abort)
            self._engine = None


class _Lease:
    """One call's engine: ``with pool(cubes) as engine``; the engine stays open after
    the block unless the block raised."""

    def __init__(self, pool: EnginePool):
        self._pool = pool

    def __enter__(self) -> RolloutEngine:
        return self._pool._engine

    def __exit__(self, exc_type, *exc) -> None:
        if exc_type is not None:
            self._pool.close(abort=True)
