"""Issue 17, finding 5: a Dask campaign survives losing the worker that holds its data.

A real cluster on 127.0.0.1, as separate processes started with distributed's own CLIs
(``dask scheduler``, ``dask worker``). Worker A is alone when the campaign starts, so the
scattered campaign data live on A only. Mid-campaign, worker B is started and A is killed
(SIGKILL) before B connects: the scheduler forgets the data and cancels every task that
needs them. This used to end the campaign (``FutureCancelledError ... already forgotten``,
exit 1); now the engine sends the data again and the campaign finishes on B with exactly
the rows of a local process-pool run.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

BIN = Path(sys.executable).parent
BASE = """name: base
seed: 5
flight: {duration: 25.0}
fdi:
  thresholds: {calibration_flights: 2}
"""
CAMPAIGN = """name: lossy
base: base.yaml
root_seed: 17
runs: {faulty: 12, fault_free: 4}
calibration: {flights: 2}
faults:
  - {kind: propeller_damage, target: propeller, magnitude: [0.3, 0.5], onset: {uniform: [20.0, 22.0]}}
dispersions:
  wind: {speed: {uniform: [0.0, 2.0]}, direction: {uniform: [0.0, 6.283185]}}
"""
KILL_AFTER = 3  # run files stored before worker A is killed


def _spawn(args: list[str], log: Path) -> subprocess.Popen[bytes]:
    with log.open("wb") as err:  # the child keeps its own descriptor
        return subprocess.Popen(
            args, stdout=subprocess.DEVNULL, stderr=err, start_new_session=True, cwd=log.parent
        )


def _worker(address: str, log: Path) -> subprocess.Popen[bytes]:
    return _spawn(
        [
            str(BIN / "dask"),
            "worker",
            address,
            "--nthreads",
            "1",
            "--no-nanny",
            "--no-dashboard",
            "--host",
            "127.0.0.1",
        ],
        log,
    )


def _campaign(folder: Path, out: str, *extra: str) -> subprocess.CompletedProcess[str]:
    cmd = [sys.executable, "-m", "testbed.cli", "campaign", str(folder / "c.yaml"), "--out", out]
    return subprocess.run(
        [*cmd, "--quiet", "--no-report", *extra], cwd=folder, capture_output=True, text=True, timeout=300
    )


def _rows(out: Path) -> dict[str, dict]:
    return {p.stem: json.loads(p.read_text())["row"] for p in sorted((out / "runs").glob("*.json"))}


def test_losing_the_worker_holding_the_data_costs_no_row(tmp_path: Path) -> None:
    (tmp_path / "base.yaml").write_text(BASE, encoding="utf-8")
    (tmp_path / "c.yaml").write_text(CAMPAIGN, encoding="utf-8")
    procs: list[subprocess.Popen[bytes]] = []
    try:
        sched_file = tmp_path / "scheduler.json"
        procs.append(
            _spawn(
                [
                    str(BIN / "dask"),
                    "scheduler",
                    "--host",
                    "127.0.0.1",
                    "--port",
                    "0",
                    "--no-dashboard",
                    "--scheduler-file",
                    str(sched_file),
                ],
                tmp_path / "scheduler.log",
            )
        )
        t0 = time.monotonic()
        while not sched_file.is_file() or not sched_file.read_text().strip():
            assert time.monotonic() - t0 < 60 and procs[0].poll() is None, "the scheduler did not start"
            time.sleep(0.05)
        address = json.loads(sched_file.read_text())["address"]
        a = _worker(address, tmp_path / "worker_a.log")
        procs.append(a)
        ref = _campaign(tmp_path, "pool", "--workers", "1")  # the reference, while A starts
        assert ref.returncode == 0, ref.stderr
        want = _rows(tmp_path / "pool")
        assert len(want) == 16
        from distributed import Client

        with Client(address, timeout=60) as watch:
            watch.wait_for_workers(1, timeout=60)
            (a_address,) = watch.scheduler_info()["workers"]
            seen: dict[str, object] = {}

            def kill_a_mid_campaign() -> None:
                runs = tmp_path / "dask" / "runs"
                while len(list(runs.glob("*.json")) if runs.is_dir() else []) < KILL_AFTER:
                    if time.monotonic() - t0 > 300:
                        return
                    time.sleep(0.01)
                holders = {
                    k: set(v)
                    for k, v in watch.who_has().items()
                    if str(k).startswith(("Campaign-", "Calibration-"))
                }
                procs.append(_worker(address, tmp_path / "worker_b.log"))  # B joins ...
                os.kill(a.pid, signal.SIGKILL)  # ... and A, the only holder, dies before B connects
                seen.update(holders=holders, stored=len(list(runs.glob("*.json"))))

            killer = threading.Thread(target=kill_a_mid_campaign, daemon=True)
            killer.start()
            run = _campaign(tmp_path, "dask", "--scheduler", address)
            killer.join(timeout=10)
        assert run.returncode == 0, run.stderr
        assert "Traceback" not in run.stderr
        assert a.poll() is not None, "worker A was not killed"
        holders = seen["holders"]
        assert holders and all(v == {a_address} for v in holders.values()), holders  # A held the data
        assert KILL_AFTER <= seen["stored"] < 16, seen  # the kill landed mid-campaign
        got = _rows(tmp_path / "dask")
        assert got == want  # every run, the same rows as the process pool, none crashed
    finally:
        for p in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(timeout=10)


def test_a_cluster_without_workers_is_a_clear_error() -> None:
    """No worker to send the data to within the client's timeout: a SimulationError (exit 2
    through the CLI, the stored runs kept), not a TimeoutError traceback."""
    from campaign_tasks import square
    from distributed import Client, LocalCluster

    from testbed.campaign.execute import DaskEngine
    from testbed.errors import SimulationError

    with (
        LocalCluster(n_workers=0, processes=False, dashboard_address=":0") as cluster,
        Client(cluster, timeout=1) as client,
    ):
        engine = DaskEngine(client=client)
        with pytest.raises(SimulationError, match="no worker to send the campaign to"):
            list(engine.imap(square, (1,), [(2,)]))
