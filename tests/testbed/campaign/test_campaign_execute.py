"""The local process pool: results, a worker that dies, an exception, worker reuse."""

from __future__ import annotations

import pytest
from campaign_tasks import die_on, fail_on, pid, square

from testbed.campaign.execute import Crashed, ProcessEngine, make_engine
from testbed.config.campaign import ExecutorConfig


@pytest.fixture(scope="module")
def engine():
    e = ProcessEngine(2)
    yield e
    e.close()


def test_results_in_completion_order_cover_every_task(engine: ProcessEngine) -> None:
    got = dict(engine.imap(square, (100,), [(x,) for x in range(12)]))
    assert got == {i: 100 + i * i for i in range(12)}


def test_workers_are_reused_across_maps(engine: ProcessEngine) -> None:
    first = set(dict(engine.imap(pid, (), [(x,) for x in range(8)])).values())
    pool = engine._pool
    assert pool is not None
    workers = set(pool._processes)  # the pool's worker processes (pid -> process)
    second = set(dict(engine.imap(pid, (), [(x,) for x in range(8)])).values())
    # the same pool and the same two processes serve both maps (a new pool per map would
    # spawn new processes, with new pids); which of them takes a task depends on the load
    assert engine._pool is pool and set(pool._processes) == workers and len(workers) == 2
    assert first | second <= workers


def test_a_dying_worker_crashes_only_its_own_task() -> None:
    e = ProcessEngine(2)
    try:
        got = dict(e.imap(die_on, (5,), [(x,) for x in range(10)]))
        assert set(got) == set(range(10))
        assert isinstance(got[5], Crashed) and "worker process died" in got[5].reason
        assert {i: v for i, v in got.items() if i != 5} == {i: i for i in range(10) if i != 5}
        # the engine keeps working after the crash
        assert dict(e.imap(square, (0,), [(3,)])) == {0: 9}
    finally:
        e.close()


def test_an_exception_in_a_task_propagates(engine: ProcessEngine) -> None:
    with pytest.raises(ValueError, match="task 2 failed"):
        dict(engine.imap(fail_on, (2,), [(x,) for x in range(4)]))


def test_make_engine() -> None:
    e = make_engine(ExecutorConfig(workers=3))
    assert isinstance(e, ProcessEngine) and e.workers == 3 and "3 worker" in e.description
    e.close()
