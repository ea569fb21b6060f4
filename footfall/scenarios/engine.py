"""Where many simulations run: in this process, on local processes, or on a Dask cluster.

Sweeps (:mod:`footfall.scenarios.sweep`) and push envelopes
(:mod:`footfall.scenarios.push_envelope`) hand an :class:`Engine` a module-level function
and a list of independent jobs (each a picklable scenario and its arguments). Every engine
returns the results in the order of the jobs, whatever order they finished in, and tells a
callback about each job as it finishes, so the numbers are those of a serial run and only
the progress lines come in another order.

- :class:`SerialEngine`: one job after another in this process (``--workers 1``).
- :class:`ProcessEngine`: a pool of local processes (``--workers N``, default all cores).
- :class:`DaskEngine`: the workers of a Dask cluster (``--scheduler tcp://host:port``),
  through Dask's ``distributed`` package (``pip install 'footfall[sweep]'``); footfall must
  be importable on the workers, in the version the client runs.

:func:`open_engine` picks one from those two options.
"""

from __future__ import annotations

import os
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from multiprocessing import get_context
from types import TracebackType
from typing import TYPE_CHECKING, Any, TypeVar

from footfall.errors import FootfallError

if TYPE_CHECKING:
    from distributed import Client

J = TypeVar("J")
R = TypeVar("R")

Finished = Callable[[int, Any], None]
"""Told the index of a job and its result, as each job finishes (in finishing order)."""


class EngineError(FootfallError):
    """An engine cannot run: Dask is not installed, or its scheduler cannot be reached."""


class Engine(ABC):
    """Runs independent jobs and returns their results in the jobs' order.

    An engine is a context manager: leaving the ``with`` block releases its processes or
    its connection to the cluster.
    """

    @property
    @abstractmethod
    def description(self) -> str:
        """Return where the jobs run, for a progress line (e.g. "2 local processes")."""

    @abstractmethod
    def map(
        self,
        function: Callable[[J], R],
        jobs: Sequence[J],
        finished: Finished | None = None,
    ) -> list[R]:
        """Return ``[function(job) for job in jobs]``, computed wherever the engine runs.

        ``function`` must be defined at module level (it is pickled by reference) and the
        jobs picklable. ``finished`` is told ``(index, result)`` as each job finishes. An
        exception raised by a job is raised here, and the jobs not started are cancelled.
        """

    @abstractmethod
    def close(self) -> None:
        """Release the engine's processes or connection."""

    def __enter__(self: EngineT) -> EngineT:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        self.close()


EngineT = TypeVar("EngineT", bound=Engine)


class SerialEngine(Engine):
    """Runs the jobs one after another in this process: the reference for the others."""

    @property
    def description(self) -> str:
        """Return "this process"."""
        return "this process"

    def map(
        self,
        function: Callable[[J], R],
        jobs: Sequence[J],
        finished: Finished | None = None,
    ) -> list[R]:
        """Return the results of the jobs, run in order here."""
        results = []
        for index, job in enumerate(jobs):
            result = function(job)
            if finished is not None:
                finished(index, result)
            results.append(result)
        return results

    def close(self) -> None:
        """Release nothing: the jobs ran here."""


class ProcessEngine(Engine):
    """Runs the jobs on a pool of ``workers`` local processes, started on first use.

    Each process keeps running between :meth:`map` calls until :meth:`close`, so a second
    batch of jobs (the next variant of a push envelope) pays no start-up again.
    """

    def __init__(self, workers: int) -> None:
        if workers < 1:
            raise EngineError(f"workers must be at least 1, got {workers}")
        self.workers = workers
        self._pool: ProcessPoolExecutor | None = None

    @property
    def description(self) -> str:
        """Return e.g. "2 local processes"."""
        return f"{self.workers} local process{'es' if self.workers > 1 else ''}"

    def map(
        self,
        function: Callable[[J], R],
        jobs: Sequence[J],
        finished: Finished | None = None,
    ) -> list[R]:
        """Return the results of the jobs, run on the pool, in the jobs' order."""
        if self._pool is None:
            self._pool = ProcessPoolExecutor(
                max_workers=self.workers, mp_context=get_context("forkserver")
            )
        futures: dict[Future[R], int] = {
            self._pool.submit(function, job): index for index, job in enumerate(jobs)
        }
        try:
            return _in_job_order(as_completed(futures), futures.__getitem__, len(jobs), finished)
        finally:
            for future in futures:
                future.cancel()

    def close(self) -> None:
        """Stop the pool's processes."""
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)
            self._pool = None


class DaskEngine(Engine):
    """Runs the jobs on the workers of a Dask cluster whose scheduler is at ``address``.

    Parameters
    ----------
    address
        The scheduler's address, e.g. ``tcp://10.0.0.5:8786`` (``dask scheduler`` prints
        it; a ``distributed.LocalCluster`` has it as ``scheduler_address``).
    timeout
        How long to try to reach the scheduler [s].

    Raises
    ------
    EngineError
        ``distributed`` is not installed, or no scheduler answers at ``address``.
    """

    def __init__(self, address: str, timeout: float = 10.0) -> None:
        try:
            from distributed import Client
        except ImportError as error:
            raise EngineError(
                "a Dask scheduler needs Dask's distributed package: "
                "pip install 'footfall[sweep]' (or 'dask[distributed]')"
            ) from error
        self.address = address
        try:
            self._client: Client = Client(address, timeout=timeout)
        except (OSError, ValueError, TypeError) as error:  # TimeoutError is an OSError
            raise EngineError(f"cannot reach a Dask scheduler at {address!r}: {error}") from error

    @property
    def description(self) -> str:
        """Return e.g. "the Dask cluster at tcp://10.0.0.5:8786 (4 worker threads)"."""
        threads = sum(self._client.nthreads().values())
        return f"the Dask cluster at {self.address} ({threads} worker threads)"

    def map(
        self,
        function: Callable[[J], R],
        jobs: Sequence[J],
        finished: Finished | None = None,
    ) -> list[R]:
        """Return the results of the jobs, run on the cluster, in the jobs' order."""
        from distributed import as_completed as dask_completed

        # pure=False: a job is a simulation to run, not a value Dask may deduplicate by hash.
        futures = self._client.map(function, list(jobs), pure=False)
        indices = {future.key: index for index, future in enumerate(futures)}
        try:
            done = dask_completed(futures)
            return _in_job_order(done, lambda f: indices[f.key], len(jobs), finished)
        finally:
            self._client.cancel([f for f in futures if not f.done()])

    def close(self) -> None:
        """Close the connection to the cluster (the cluster itself keeps running)."""
        self._client.close()


def _in_job_order(
    done: Iterable[Any], index_of: Callable[[Any], int], count: int, finished: Finished | None
) -> list[Any]:
    """Return the results of ``count`` futures, in job order, as ``done`` yields them.

    ``index_of`` gives a future's job index; ``finished`` is told each result as it comes.
    """
    results: dict[int, Any] = {}
    for future in done:
        index = index_of(future)
        results[index] = future.result()
        if finished is not None:
            finished(index, results[index])
    return [results[index] for index in range(count)]


def open_engine(workers: int | None = None, scheduler: str | None = None) -> Engine:
    """Return the engine for ``--workers`` and ``--scheduler``.

    A scheduler address gives a :class:`DaskEngine` (``workers`` is then the cluster's
    business and must be None); otherwise ``workers`` = 1 gives a :class:`SerialEngine`,
    more a :class:`ProcessEngine`, None one process per core.

    Raises
    ------
    EngineError
        Both options given, ``workers`` < 1, or a scheduler that cannot be used.
    """
    if scheduler is not None:
        if workers is not None:
            raise EngineError("give --workers or --scheduler, not both: a cluster has its own")
        return DaskEngine(scheduler)
    count = (os.cpu_count() or 1) if workers is None else workers
    if count < 1:
        raise EngineError(f"workers must be at least 1, got {count}")
    return SerialEngine() if count == 1 else ProcessEngine(count)
