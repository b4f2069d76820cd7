"""Where evaluations run: in this process, in a pool of worker processes, or on a Dask cluster.

An executor maps a picklable function over a list of argument tuples and returns the
results in order. It knows nothing of what it runs (no PyBullet here): each worker process
keeps whatever state the function caches (a PyBullet client, in practice) across tasks.
"""

from __future__ import annotations

import logging
import math
import multiprocessing as mp
import multiprocessing.connection
import os
import signal
import threading
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_EXCEPTION, CancelledError, ProcessPoolExecutor, ThreadPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from multiprocessing import resource_tracker
from typing import Any, Protocol, TypeVar

from bipedga.errors import BipedgaError
from bipedga.spec import RunSpec


class Pending(Protocol):
    def result(self) -> list[Any]: ...


class Executor(Protocol):
    def map(self, fn: Callable[..., Any], tasks: Sequence[tuple]) -> list[Any]: ...
    def submit(self, fn: Callable[..., Any], tasks: Sequence[tuple]) -> Pending: ...
    def close(self) -> None: ...
    @property
    def description(self) -> str: ...


class _Deferred:
    """A batch that runs when its result is asked for."""

    def __init__(self, run: Callable[[], list[Any]]) -> None:
        self._run = run

    def result(self) -> list[Any]:
        return self._run()


class InlineExecutor:
    """Runs every task in this process (workers: 0); for debugging and small tests."""

    description = "inline (this process)"

    def map(self, fn: Callable[..., Any], tasks: Sequence[tuple]) -> list[Any]:
        return [fn(*t) for t in tasks]

    def submit(self, fn: Callable[..., Any], tasks: Sequence[tuple]) -> _Deferred:
        """`map`, started later: here, when the result is asked for."""
        return _Deferred(lambda: self.map(fn, tasks))

    def close(self) -> None:
        pass


@contextmanager
def _sigint_blocked() -> Iterator[None]:
    """Block SIGINT in this thread; processes and threads started meanwhile inherit the block.

    Ctrl-C at a terminal goes to the whole process group. Workers started inside this block
    never see it (from their first instruction, before they import anything), so only the main
    process reacts: it stops the run cleanly, with no tracebacks from workers.
    """
    # The resource tracker, started on first need, unblocks SIGINT after starting (CPython 3.11's
    # resource_tracker uses SIG_UNBLOCK, not the previous mask): start it before blocking.
    resource_tracker.ensure_running()
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


class _WorkerProcess(mp.context.SpawnProcess):
    """A spawned worker that starts with SIGINT blocked (see _sigint_blocked)."""

    @staticmethod
    def _Popen(process_obj):
        with _sigint_blocked():
            return mp.context.SpawnProcess._Popen(process_obj)


def _exit_with_parent() -> None:
    """Pool initializer: end this worker when the main process dies. A main process killed with
    SIGKILL cannot stop its workers, and they would wait forever on a queue whose write end
    they hold themselves."""
    sentinel = mp.parent_process().sentinel

    def watch() -> None:
        mp.connection.wait([sentinel])
        os._exit(1)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


class _WorkerContext(mp.context.SpawnContext):
    # spawn, not fork: a forked child would inherit the parent's open HDF5 files and threads.
    Process = _WorkerProcess


#: How often a wait on a local pool checks whether the pool broke (see LocalExecutor._wait).
POLL_SECONDS = 0.5


class LocalExecutor:
    """A pool of worker processes on this machine.

    A worker that dies (killed, or a crash inside the physics engine) breaks the pool; the
    pool is then rebuilt and the whole batch redone, which gives the same results because
    every task is deterministic. A batch that breaks the pool more than `max_restarts` times
    in a row ends the run.

    After about `recycle_tasks` tasks per worker the whole pool is replaced between two
    batches, which bounds any memory a long-lived physics client may leak. (Not with
    ProcessPoolExecutor's max_tasks_per_child: on Python 3.11 to 3.14 a pool using it can stop
    replacing exited workers and hang, CPython issue gh-115634.)
    """

    def __init__(self, workers: int, recycle_tasks: int = 0, max_restarts: int = 3) -> None:
        self.workers = workers
        self.recycle_tasks = recycle_tasks
        self.max_restarts = max_restarts
        self.restarts = 0  # pools rebuilt after a worker died, over the executor's life
        self.recycled = 0  # pools replaced for having run recycle_tasks per worker
        self._pool: ProcessPoolExecutor | None = None
        self._pool_tasks = 0
        # Several threads may share one executor (a sweep runs a few replicates at once): the
        # pool is replaced, discarded and counted under this lock; waiting for results is not.
        self._lock = threading.RLock()

    @property
    def description(self) -> str:
        return f"local pool of {self.workers} worker process{'es' if self.workers != 1 else ''}"

    def _ensure_pool(self) -> ProcessPoolExecutor:
        if self._pool is not None and self.recycle_tasks and self._pool_tasks >= self.recycle_tasks * self.workers:
            self._pool.shutdown(wait=True)
            self._pool = None
            self.recycled += 1
        if self._pool is None:
            self._pool = ProcessPoolExecutor(self.workers, mp_context=_WorkerContext(), initializer=_exit_with_parent)
            self._pool_tasks = 0
        return self._pool

    def _discard_pool(self) -> None:
        """Stop the pool at once, killing busy workers rather than waiting for their tasks."""
        pool, self._pool = self._pool, None
        if pool is None:
            return
        # No public way to stop busy workers before Python 3.14 (ProcessPoolExecutor.kill_workers).
        processes = list((getattr(pool, "_processes", None) or {}).values())
        results = getattr(pool, "_result_queue", None)  # shutdown() drops it
        pool.shutdown(wait=False, cancel_futures=True)
        for p in processes:
            p.kill()
        for p in processes:
            p.join()
        # The pool's manager thread may be blocked on half a result from a worker killed while
        # sending it (see _wait); with every worker gone, closing this process's own write end of
        # the pipe (CPython never writes to it here) ends that read, so the thread finishes and
        # the interpreter, which joins it at exit, does not hang.
        if results is not None:
            results._writer.close()

    def map(self, fn: Callable[..., Any], tasks: Sequence[tuple]) -> list[Any]:
        return self.submit(fn, tasks).result()

    def submit(self, fn: Callable[..., Any], tasks: Sequence[tuple]) -> _PoolBatch:
        """Queue the tasks on the workers now; `result()` waits for them (and redoes the batch if
        a worker died meanwhile). Several batches may be in flight; they run in submission order."""
        return _PoolBatch(self, fn, tasks)

    def _queue(self, batch: _PoolBatch) -> None:
        with self._lock:
            batch.pool = self._ensure_pool()
            try:
                batch.futures = [batch.pool.submit(batch.fn, *t) for t in batch.tasks]
            except (BrokenProcessPool, RuntimeError):
                # Found broken while queueing (a pool that breaks also refuses new work as "shut down"):
                # result() rebuilds the pool and queues the batch again.
                batch.futures = []

    @staticmethod
    def _wait(batch: _PoolBatch) -> list[Any]:
        """The batch's results, in order, or BrokenProcessPool if the pool broke, also where
        CPython 3.11's pool itself would wait forever:
        - a worker killed while sending its result leaves half a message in the result pipe,
          and the pool's manager thread blocks reading the rest (the other workers hold the pipe
          open), so it never sees the death (found in a hung test run);
        - work submitted as the pool breaks can keep a future that is never resolved
          (terminate_broken fails pending work without the submit lock).
        So a wait checks twice a second for a dead worker or a broken pool."""
        while True:
            done, pending = wait(batch.futures, timeout=POLL_SECONDS, return_when=FIRST_EXCEPTION)
            for f in batch.futures:  # the first failure in task order, as f.result() would give
                if f in done and (f.cancelled() or f.exception() is not None):
                    return [f.result()]  # raises
            if not pending:
                return [f.result() for f in batch.futures]
            workers = list((getattr(batch.pool, "_processes", None) or {}).values())
            if getattr(batch.pool, "_broken", False) or any(p.exitcode is not None for p in workers):
                raise BrokenProcessPool("a worker died with work still pending")

    def _collect(self, batch: _PoolBatch) -> list[Any]:
        failures = 0
        while True:
            try:
                if len(batch.futures) != len(batch.tasks):
                    raise BrokenProcessPool("the pool broke while the batch was queued")
                results = self._wait(batch)
                with self._lock:
                    self._pool_tasks += len(batch.tasks)
                return results
            except (BrokenProcessPool, CancelledError) as exc:
                # A batch queued on a pool that another batch's failure has since replaced was
                # cancelled or broken with it: queue it again, without counting a failure of its own.
                with self._lock:
                    if batch.pool is self._pool:
                        self._discard_pool()
                        if isinstance(exc, BrokenProcessPool):
                            failures += 1
                            self.restarts += 1
                if failures > self.max_restarts:
                    raise BipedgaError(f"worker processes died {failures} times in a row on the same evaluations; giving up "
                                       "(finished generations are saved; resume the run when the cause is fixed)") from None
                self._queue(batch)
            except BaseException:
                # Ctrl-C, or an error raised inside a task: the batch is abandoned, so stop its workers now.
                with self._lock:
                    self._discard_pool()
                raise

    def close(self) -> None:
        with self._lock:
            if self._pool is not None:
                self._pool.shutdown(wait=True, cancel_futures=True)
                self._pool = None


class _PoolBatch:
    """One submitted batch of a LocalExecutor."""

    def __init__(self, executor: LocalExecutor, fn: Callable[..., Any], tasks: Sequence[tuple]) -> None:
        self.executor, self.fn, self.tasks = executor, fn, list(tasks)
        self.pool: ProcessPoolExecutor | None = None
        self.futures: list = []
        executor._queue(self)

    def result(self) -> list[Any]:
        return self.executor._collect(self)


_EVALUATION_LOCK = threading.Lock()


def _batch_one_at_a_time(fn: Callable[..., Any], batch: Sequence[tuple]) -> list[Any]:
    """Several tasks as one Dask task, run in order holding this process's lock. A Dask worker may
    run tasks in several threads, but a process has one physics client (sim.process_world),
    which two threads must not drive at once."""
    with _EVALUATION_LOCK:
        return [fn(*t) for t in batch]


#: Dask tasks per worker thread in one map: enough to balance uneven episodes, few enough
#: that Dask's per-task overhead (milliseconds) stays small against the evaluations.
DASK_TASKS_PER_THREAD = 16


#: Dask's own monitoring, slowed down for the local cluster bipedga starts: by default its event loops
#: check themselves every 20 ms, a system monitor runs every 0.5 s, each nanny reads its worker's
#: memory every 0.1 s and a statistical profiler samples every worker's stack every 10 ms. Idle, that
#: took 0.27 of a core on a 2-core machine (0.03 with these settings), taken from the evaluations
#: beside it. Nothing here changes what runs or where; a cluster of one's own keeps its own settings.
QUIET_LOCAL_CLUSTER = {"distributed.admin.tick.interval": "1s", "distributed.admin.system-monitor.interval": "2s",
                       "distributed.worker.memory.monitor-interval": "1s", "distributed.worker.profile.enabled": False}


class DaskExecutor:
    """Tasks sent to a dask.distributed cluster: an existing one at `scheduler`, or a local one.

    Dask reruns the tasks of a worker that dies elsewhere; a task that kills workers
    repeatedly (KilledWorker) ends the run.
    """

    def __init__(self, scheduler: str | None, workers: int, retries: int = 3, timeout: float = 10) -> None:
        try:
            import dask
            from dask.distributed import Client, LocalCluster
        except ImportError:
            raise BipedgaError("the dask executor needs dask.distributed: pip install 'bipedga[dask]'") from None
        self.retries = retries
        self._cluster = None
        if scheduler:
            try:
                self._client = Client(scheduler, timeout=timeout)
            except Exception as exc:  # noqa: BLE001 (OSError, TimeoutError, ValueError for a malformed address, ...)
                raise BipedgaError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
            self.description = f"Dask cluster at {scheduler}"
        else:
            n = max(1, workers)
            try:
                # Started with SIGINT blocked, so its worker processes (and its event-loop thread) leave Ctrl-C to us.
                with _sigint_blocked(), dask.config.set(QUIET_LOCAL_CLUSTER):
                    self._cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                                                 dashboard_address=None, silence_logs=logging.ERROR)
                    self._client = Client(self._cluster)
            except Exception as exc:  # noqa: BLE001 (whatever stops a cluster starting is reported in one line)
                raise BipedgaError(f"cannot start a local Dask cluster: {exc}") from None
            self.description = f"local Dask cluster of {n} worker{'s' if n != 1 else ''} on 127.0.0.1"

    def map(self, fn: Callable[..., Any], tasks: Sequence[tuple]) -> list[Any]:
        return self.submit(fn, tasks).result()

    def submit(self, fn: Callable[..., Any], tasks: Sequence[tuple]) -> _DaskBatch:
        """Send the tasks to the cluster now; `result()` gathers them in order."""
        # Consecutive tasks are grouped so that each worker thread gets a few Dask tasks per map;
        # results come back in the order of `tasks` whatever the grouping.
        threads = max(1, sum(self._client.nthreads().values()))
        size = max(1, math.ceil(len(tasks) / (threads * DASK_TASKS_PER_THREAD)))
        batches = [list(tasks[i : i + size]) for i in range(0, len(tasks), size)]
        # pure=False: the same task sent twice (a resumed run) must run, not hit a cache.
        return _DaskBatch(self, [self._client.submit(_batch_one_at_a_time, fn, b, pure=False, retries=self.retries)
                                 for b in batches])

    def _gather(self, futures: list) -> list[Any]:
        from dask.distributed import KilledWorker

        try:
            return [r for batch in self._client.gather(futures) for r in batch]
        except KilledWorker as exc:
            raise BipedgaError(f"Dask workers kept dying on one evaluation ({exc}); giving up "
                               "(finished generations are saved; resume the run when the cause is fixed)") from None
        except BaseException:
            # The interrupted gather leaves waiting tasks on the client's event loop whose AllExit
            # asyncio would log as "Task exception was never retrieved": expected, so not shown.
            logging.getLogger("asyncio").setLevel(logging.CRITICAL)
            self._client.cancel(futures)
            raise

    def close(self) -> None:
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()


class _DaskBatch:
    """One submitted batch of a DaskExecutor."""

    def __init__(self, executor: DaskExecutor, futures: list) -> None:
        self.executor, self.futures = executor, futures

    def result(self) -> list[Any]:
        return self.executor._gather(self.futures)


#: Replicates evolved at once per worker: while one waits for the last episode of its generation,
#: its champion's recording or its re-run, or breeds and writes a generation, another keeps the
#: workers busy. Results never depend on it (replicate r draws only from (seed, r, generation)).
REPLICATES_PER_WORKER = 2


def replicates_at_once(run: RunSpec) -> int:
    """Replicates to evolve at once under these run settings: one when evaluations run in the main
    process (its one physics client, make_executor's InlineExecutor), else two per worker."""
    if run.executor == "local" and run.workers == 0:
        return 1
    return max(2, REPLICATES_PER_WORKER * run.workers)


class _Stoppable:
    """The shared executor as the jobs of `run_together` see it: once they stop (Ctrl-C, or an error in
    another job) each job's next hand-off raises KeyboardInterrupt, so its replicate is closed as
    interrupted, with every complete generation kept."""

    def __init__(self, inner: Executor, stop: threading.Event) -> None:
        self.inner, self.stop = inner, stop

    @property
    def description(self) -> str:
        return self.inner.description

    def submit(self, fn: Callable[..., Any], tasks: Sequence[tuple]):
        if self.stop.is_set():
            raise KeyboardInterrupt("stopping")
        return self.inner.submit(fn, tasks)

    def map(self, fn: Callable[..., Any], tasks: Sequence[tuple]) -> list[Any]:
        return self.submit(fn, tasks).result()

    def close(self) -> None:  # the owner of run_together closes the real executor
        pass


T = TypeVar("T")


def run_together(jobs: Sequence[Callable[[Executor], T]], executor: Executor, threads: int) -> list[T]:
    """Run the jobs, `threads` at a time in threads of this process, each handing its evaluations to
    the one shared `executor` (passed to it); their results in the order of `jobs`. Once a job fails,
    every other stops at its next hand-off, and then the first failure in the order of `jobs` is
    raised (a job stopped by another's failure is not one), whichever happened first.
    One thread (or one job) runs them one after another in this thread."""
    if isinstance(executor, InlineExecutor):
        threads = 1  # its evaluations share this process's one physics client
    if threads <= 1 or len(jobs) <= 1:
        return [job(executor) for job in jobs]  # in this thread: Ctrl-C stops the wait at once
    stop = threading.Event()
    shared = _Stoppable(executor, stop)
    pool = ThreadPoolExecutor(min(threads, len(jobs)), thread_name_prefix="replicate")
    futures = [pool.submit(job, shared) for job in jobs]

    def halt() -> None:
        """Stop every job: the queued ones never start, each running one stops at its next hand-off."""
        stop.set()
        for f in futures:
            f.cancel()
        pending = set(futures)
        while pending:  # in slices, as below
            _, pending = wait(pending, timeout=POLL_SECONDS)

    try:
        # In slices: the OS may deliver Ctrl-C or SIGTERM to a job's thread, and Python runs the
        # handler only when this (the main) thread next executes, which an unbounded wait would
        # put off until every job is done.
        pending = set(futures)
        while pending:
            done, pending = wait(pending, timeout=POLL_SECONDS, return_when=FIRST_EXCEPTION)
            if any(f.exception() is not None for f in done):
                break
        if pending:  # a job failed: stop the others, then raise the first failure in the order of jobs,
            halt()  # not whichever thread failed first (two replicates in use: name replicate 0's)
        failures = [f.exception() for f in futures if not f.cancelled() and f.exception() is not None]
        # A job stopped because another failed ends in KeyboardInterrupt (_Stoppable): a consequence, not the cause.
        causes = [e for e in failures if not isinstance(e, KeyboardInterrupt)] or failures
        if causes:
            raise causes[0]
        return [f.result() for f in futures]
    except BaseException:
        halt()
        raise
    finally:
        pool.shutdown(wait=True)


def make_executor(run: RunSpec) -> Executor:
    """The executor a run spec asks for. Its executor and scheduler are the command line's: a spec read from a
    file cannot hold any but the defaults (refused in a spec or sweep file, dropped from a stored one)."""
    if run.executor == "dask":
        return DaskExecutor(run.scheduler, run.workers)
    if run.workers == 0:
        return InlineExecutor()
    recycle = math.ceil(run.recycle_after / run.chunk_size) if run.recycle_after else 0
    return LocalExecutor(run.workers, recycle)
