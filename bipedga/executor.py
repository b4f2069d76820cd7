"""Where evaluations run: in this process, in a pool of worker processes, or on a Dask cluster.

An executor maps a picklable function over a list of argument tuples and returns the
results in order. It knows nothing of what it runs (no PyBullet here): each worker process
keeps whatever state the function caches (a PyBullet client, in practice) across tasks.
"""

from __future__ import annotations

import math
import multiprocessing as mp
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Callable, Protocol, Sequence

from bipedga.errors import BipedgaError
from bipedga.spec import RunSpec


class Executor(Protocol):
    def map(self, fn: Callable[..., Any], tasks: Sequence[tuple]) -> list[Any]: ...
    def close(self) -> None: ...
    @property
    def description(self) -> str: ...


class InlineExecutor:
    """Runs every task in this process (workers: 0); for debugging and small tests."""

    description = "inline (this process)"

    def map(self, fn: Callable[..., Any], tasks: Sequence[tuple]) -> list[Any]:
        return [fn(*t) for t in tasks]

    def close(self) -> None:
        pass


class LocalExecutor:
    """A pool of worker processes on this machine.

    A worker that dies (killed, or a crash inside the physics engine) breaks the pool; the
    pool is then rebuilt and the whole batch redone, which gives the same results because
    every task is deterministic. Workers are replaced after `recycle_tasks` tasks each, which
    bounds any memory a long-lived physics client may leak.
    """

    def __init__(self, workers: int, recycle_tasks: int = 0, max_restarts: int = 3) -> None:
        self.workers = workers
        self.recycle_tasks = recycle_tasks or None
        self.max_restarts = max_restarts
        self.restarts = 0
        self._pool: ProcessPoolExecutor | None = None

    @property
    def description(self) -> str:
        return f"local pool of {self.workers} worker process{'es' if self.workers != 1 else ''}"

    def _ensure_pool(self) -> ProcessPoolExecutor:
        if self._pool is None:
            # spawn, not fork: a forked child would inherit the parent's open HDF5 files and
            # threads, and max_tasks_per_child needs a non-fork context.
            self._pool = ProcessPoolExecutor(self.workers, mp_context=mp.get_context("spawn"),
                                             max_tasks_per_child=self.recycle_tasks)
        return self._pool

    def map(self, fn: Callable[..., Any], tasks: Sequence[tuple]) -> list[Any]:
        while True:
            pool = self._ensure_pool()
            try:
                futures = [pool.submit(fn, *t) for t in tasks]
                return [f.result() for f in futures]
            except BrokenProcessPool:
                self._pool.shutdown(wait=False, cancel_futures=True)
                self._pool = None
                self.restarts += 1
                if self.restarts > self.max_restarts:
                    raise BipedgaError(f"worker processes died {self.restarts} times; giving up "
                                       "(finished generations are saved; resume the run when the cause is fixed)") from None

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


class DaskExecutor:
    """Tasks sent to a dask.distributed cluster: an existing one at `scheduler`, or a local one."""

    def __init__(self, scheduler: str | None, workers: int, retries: int = 3) -> None:
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:
            raise BipedgaError("the dask executor needs dask.distributed: pip install 'bipedga[dask]'") from None
        self.retries = retries
        self._cluster = None
        try:
            if scheduler:
                self._client = Client(scheduler, timeout=10)
                self.description = f"Dask cluster at {scheduler}"
            else:
                self._cluster = LocalCluster(n_workers=max(1, workers), threads_per_worker=1, processes=True,
                                             host="127.0.0.1", dashboard_address=None)
                self._client = Client(self._cluster)
                self.description = f"local Dask cluster of {max(1, workers)} workers"
        except (OSError, TimeoutError) as exc:
            raise BipedgaError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None

    def map(self, fn: Callable[..., Any], tasks: Sequence[tuple]) -> list[Any]:
        # pure=False: the same task sent twice (a resumed run) must run, not hit a cache.
        futures = [self._client.submit(fn, *t, pure=False, retries=self.retries) for t in tasks]
        return self._client.gather(futures)

    def close(self) -> None:
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()


def make_executor(run: RunSpec) -> Executor:
    """The executor a run spec asks for."""
    if run.executor == "dask":
        return DaskExecutor(run.scheduler, run.workers)
    if run.workers == 0:
        return InlineExecutor()
    recycle = math.ceil(run.recycle_after / run.chunk_size) if run.recycle_after else 0
    return LocalExecutor(run.workers, recycle)
