"""Where a campaign's tasks run: a local process pool (default) or a Dask cluster.

Both engines map a task function over independent tasks and yield ``(task index, result)``
in completion order; the caller writes each result as it arrives. Nothing here distributes
work by itself: the local engine is :class:`concurrent.futures.ProcessPoolExecutor` (spawned
workers, every core by default), the Dask engine is a :class:`distributed.Client` on a
scheduler address or on a :class:`distributed.LocalCluster`, with ``Client.submit`` and
``distributed.as_completed``.

Worker processes build their own JSBSim instances and residual banks
(:mod:`testbed.campaign.setup`); only the campaign (frozen dataclasses), the calibration
and task indices travel.

Robustness of the local pool:

* at most ``2 * workers`` tasks are in flight, so a Ctrl-C cancels quickly and a worker that
  dies can only have taken a few tasks down with it;
* a worker that dies (a segmentation fault in JSBSim or the C bank, the OOM killer) breaks
  the pool: the tasks that were in flight are re-run one at a time in a single-worker pool,
  and a task that kills that pool too is reported as :class:`Crashed` (the others complete
  normally). The campaign then continues in a fresh pool;
* workers ignore SIGINT (the main process handles Ctrl-C and shuts the pool down) and exit
  on their own when the main process disappears (SIGKILL), instead of lingering.

On Dask:

* the shared data (the campaign and its calibrations) are scattered once to every worker
  (``broadcast``); a worker that joins later fetches them from a peer with its first task;
* a task whose worker dies is retried by the scheduler and reported as :class:`Crashed`
  when it has killed ``distributed.scheduler.allowed-failures`` workers;
* when every worker holding the scattered data is lost (the one worker that was connected
  when they were sent, say), the scheduler forgets the data and cancels the tasks that need
  them (``FutureCancelledError ... already forgotten``). The engine then sends the data
  again, to the workers present, and resubmits those tasks: a lost worker costs at most the
  runs in flight, and the campaign finishes with all its rows. A task cancelled more than
  :data:`MAX_RESENDS` times is reported as :class:`Crashed`; a cluster left without workers
  for the client's timeout ends the campaign with a :class:`~testbed.errors.SimulationError`
  (the stored runs are kept: run again to resume).
"""

from __future__ import annotations

import os
import signal
import threading
import time
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from multiprocessing import get_context
from typing import Any, Protocol

from testbed.config.campaign import ExecutorConfig

#: Seconds between checks of a worker that its parent process is still alive.
PARENT_POLL = 0.5
#: Times a Dask task may lose its input data (and be resubmitted) before it counts as crashed.
MAX_RESENDS = 5


@dataclass(frozen=True)
class Crashed:
    """A task whose worker process died while running it."""

    reason: str


class Engine(Protocol):
    """What the campaign runner needs from an executor."""

    workers: int
    description: str

    def imap(
        self, fn: Callable[..., Any], shared: tuple[Any, ...], tasks: Sequence[tuple[Any, ...]]
    ) -> Iterator[tuple[int, Any]]:
        """Yield ``(i, fn(*shared, *tasks[i]))`` (or ``(i, Crashed)``) as tasks finish."""
        ...

    def close(self) -> None: ...


# --------------------------------------------------------------------------- local pool


def _watch_parent(parent: int) -> None:
    while True:
        time.sleep(PARENT_POLL)
        if os.getppid() != parent:
            os._exit(1)


def _init_worker(parent: int) -> None:
    """Worker initializer: leave Ctrl-C to the main process; die with it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True, name="parent-watch").start()


class ProcessEngine:
    """A local :class:`~concurrent.futures.ProcessPoolExecutor` (spawned workers)."""

    def __init__(self, workers: int | None = None) -> None:
        self.workers = workers or os.cpu_count() or 1
        self.description = f"local process pool, {self.workers} worker(s)"
        self._pool: ProcessPoolExecutor | None = None

    def _new_pool(self, n: int) -> ProcessPoolExecutor:
        return ProcessPoolExecutor(
            max_workers=n, mp_context=get_context("spawn"), initializer=_init_worker, initargs=(os.getpid(),)
        )

    def _pool_or_new(self) -> ProcessPoolExecutor:
        if self._pool is None:
            self._pool = self._new_pool(self.workers)
        return self._pool

    def _drop_pool(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = None

    def _one_by_one(
        self,
        fn: Callable[..., Any],
        shared: tuple[Any, ...],
        tasks: Sequence[tuple[Any, ...]],
        ids: list[int],
    ) -> Iterator[tuple[int, Any]]:
        """Run ``ids`` one at a time in a single-worker pool: a task that breaks it is the culprit."""
        pool = None
        try:
            for i in ids:
                pool = pool or self._new_pool(1)
                try:
                    result = pool.submit(fn, *shared, *tasks[i]).result()
                except BrokenProcessPool as exc:
                    pool.shutdown(wait=False, cancel_futures=True)
                    pool = None
                    result = Crashed(f"worker process died while running this task ({exc})")
                yield i, result
        finally:
            if pool is not None:
                pool.shutdown(wait=False, cancel_futures=True)

    def imap(
        self, fn: Callable[..., Any], shared: tuple[Any, ...], tasks: Sequence[tuple[Any, ...]]
    ) -> Iterator[tuple[int, Any]]:
        pending = deque(range(len(tasks)))
        suspects: list[int] = []
        while pending or suspects:
            yield from self._one_by_one(fn, shared, tasks, suspects)
            suspects = []
            pool = self._pool_or_new()
            inflight: dict[Future[Any], int] = {}
            broken = False
            while (pending or inflight) and not broken:
                while pending and len(inflight) < 2 * self.workers:
                    i = pending.popleft()
                    try:
                        inflight[pool.submit(fn, *shared, *tasks[i])] = i
                    except BrokenProcessPool:
                        pending.appendleft(i)
                        broken = True
                        break
                if not inflight:
                    break
                done, _ = wait(inflight, return_when=FIRST_COMPLETED)
                for f in sorted(done, key=lambda f: inflight[f]):
                    i = inflight.pop(f)
                    try:
                        result = f.result()
                    except BrokenProcessPool:
                        suspects.append(i)
                        broken = True
                        continue
                    yield i, result
            if broken:
                suspects.extend(inflight.values())
                suspects.sort()
                self._drop_pool()

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


# --------------------------------------------------------------------------- dask


class DaskEngine:
    """A Dask distributed client: on ``scheduler`` (``tcp://HOST:PORT``), on a given
    ``client``, or on a fresh :class:`~distributed.LocalCluster` (``scheduler="local"``)."""

    def __init__(
        self, *, scheduler: str | None = None, client: Any = None, workers: int | None = None
    ) -> None:
        from fdi.extras import require

        distributed = require("distributed", "cluster", "a campaign on a Dask cluster (--scheduler)")
        Client, LocalCluster = distributed.Client, distributed.LocalCluster
        self._cluster = None
        self._own_client = client is None
        if client is None:
            if scheduler in (None, "local"):
                self._cluster = LocalCluster(
                    n_workers=workers or os.cpu_count() or 1,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=":0",
                )
                client = Client(self._cluster)
            else:
                client = Client(scheduler)
        self.client = client
        info = client.scheduler_info()
        self.workers = max(1, sum(w.get("nthreads", 1) for w in info.get("workers", {}).values()))
        self.description = (
            f"dask cluster at {info.get('address', scheduler)}, {self.workers} worker thread(s)"
        )

    def _send(self, shared: tuple[Any, ...]) -> list[Any]:
        """Scatter each shared object to every connected worker (waits for one to connect)."""
        from testbed.errors import SimulationError

        try:
            return [self.client.scatter(s, broadcast=True, hash=False) for s in shared]
        except TimeoutError as exc:
            raise SimulationError(
                f"the dask cluster has no worker to send the campaign to ({exc}); "
                "the stored runs are kept: run the campaign again to resume"
            ) from None

    def imap(
        self, fn: Callable[..., Any], shared: tuple[Any, ...], tasks: Sequence[tuple[Any, ...]]
    ) -> Iterator[tuple[int, Any]]:
        from concurrent.futures import CancelledError

        from distributed import as_completed
        from distributed.scheduler import KilledWorker

        if not tasks:
            return
        sent = self._send(shared)
        generation = 0  # how many times the shared data were (re)sent
        index: dict[str, tuple[int, int]] = {}  # future key -> (task, generation of its data)
        resends = [0] * len(tasks)
        submitted: list[Any] = []
        old_sends: list[Any] = []

        def submit(i: int) -> Any:
            f = self.client.submit(fn, *sent, *tasks[i], pure=False)
            index[f.key] = (i, generation)
            submitted.append(f)
            return f

        queue = as_completed([submit(i) for i in range(len(tasks))])
        try:
            for f in queue:
                i, gen = index.pop(f.key)
                try:
                    if f.status == "error":
                        exc = f.exception()
                        if isinstance(exc, KilledWorker):
                            yield i, Crashed(f"dask worker died while running this task ({exc})")
                            continue
                        raise exc
                    result = f.result()
                except CancelledError:  # its input data were lost with their last worker
                    resends[i] += 1
                    if resends[i] > MAX_RESENDS:
                        yield i, Crashed(f"dask lost this task's input data {resends[i]} times")
                        continue
                    if gen == generation:  # the first loss of this generation: send them again
                        old_sends.append(sent)
                        sent = self._send(shared)
                        generation += 1
                    queue.add(submit(i))
                    continue
                yield i, result
                f.release()
        finally:
            left = [f for f in submitted if not f.done()]
            if left:
                self.client.cancel(left)
            for s in (*old_sends, sent):
                self.client.cancel(s)

    def close(self) -> None:
        if self._own_client:
            self.client.close()
        if self._cluster is not None:
            self._cluster.close()


def make_engine(config: ExecutorConfig, *, client: Any = None) -> Engine:
    """The engine an :class:`ExecutorConfig` (or a given Dask ``client``) asks for."""
    if client is not None:
        return DaskEngine(client=client)
    if config.kind == "dask":
        return DaskEngine(scheduler=config.scheduler, workers=config.workers)
    return ProcessEngine(config.workers)
