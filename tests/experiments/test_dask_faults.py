"""Faults of a real Dask cluster (``dask scheduler``, ``dask worker`` on loopback): a job
process per job whatever the worker's threads, a worker killed mid-run, a scheduler lost."""

import json
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import psutil
import pytest

from evofql.experiments.executor import make_executor
from evofql.experiments.jobs import PlanSettings, jobs_by_key, plan_jobs
from evofql.experiments.worker import LOCK_FILE
from evofql.report.reproduction import reproduce

distributed = pytest.importorskip("distributed")

FOUR_RUNS = PlanSettings(tables=(3,), presets=("tuned",), scenarios=("curve",),
                         num_seeds=1, num_attempts=3, time_limit_s=3.0)
"""Table III on scenario 1 only: four runs of three attempts of at most 3 s (a worker is
killed after the first or second attempt of a run)."""
DEADLINE_S = 120.0


@pytest.fixture(scope="module")
def never_stopped(tmp_path_factory) -> Path:
    """:data:`FOUR_RUNS` done on the local pool, never stopped: the reference."""
    out = tmp_path_factory.mktemp("never-stopped")
    assert [r.status for r in reproduce(FOUR_RUNS, out, workers=2).results] == ["done"] * 4
    return out


def same_as_never_stopped(out: Path, reference: Path) -> None:
    """Every run file and the tables of ``out`` are those of ``reference``."""
    assert (out / "tables/tables.csv").read_text() == \
        (reference / "tables/tables.csv").read_text()
    theirs = jobs_by_key(plan_jobs(FOUR_RUNS, reference))
    for job in plan_jobs(FOUR_RUNS, out):
        same_run_files(Path(job.run_dir), Path(theirs[job.key].run_dir))


def same_run_files(mine: Path, theirs: Path) -> None:
    for name in ("attempts.csv", "qtable.json", "checkpoint.json"):
        assert (mine / name).read_text() == (theirs / name).read_text(), mine / name


def test_every_job_has_a_process_of_its_own_on_a_worker_of_two_threads(dask_command_line):
    address = dask_command_line.scheduler()
    dask_command_line.worker(nthreads=2)
    dask_command_line.wait_for_workers(1)
    with distributed.Client(address) as client:
        [worker_pid] = client.run(os.getpid).values()
    with make_executor(1, address) as (executor, slots):
        pids = [future.result(timeout=DEADLINE_S)
                for future in [executor.submit(os.getpid) for _ in range(4)]]
    assert slots == 2
    assert len(set(pids)) == 4 and worker_pid not in pids


def training_in(process: psutil.Process) -> str | None:
    """The run directory whose lock ``process`` or one of its children holds, if any."""
    try:
        for each in [process, *process.children(recursive=True)]:
            for held in each.open_files():
                if held.path.endswith("/" + LOCK_FILE):
                    return str(Path(held.path).parent)
    except psutil.Error:
        pass
    return None


def attempts_checkpointed(run_dir: Path) -> int:
    try:
        return json.loads((run_dir / "checkpoint.json").read_text())["attempts_done"]
    except FileNotFoundError:
        return 0


def test_a_worker_killed_mid_run_has_its_jobs_rerun_elsewhere(dask_command_line, tmp_path,
                                                              never_stopped):
    address = dask_command_line.scheduler()
    doomed = dask_command_line.worker(nthreads=1)
    dask_command_line.worker(nthreads=1)
    dask_command_line.wait_for_workers(2)
    killed: dict[str, str] = {}

    def kill_mid_run() -> None:
        deadline = time.monotonic() + DEADLINE_S
        while time.monotonic() < deadline:
            run_dir = training_in(psutil.Process(doomed.pid))
            if run_dir and 0 < attempts_checkpointed(Path(run_dir)) < FOUR_RUNS.num_attempts:
                dask_command_line.kill(doomed)  # nanny, worker and job process, mid-run
                killed["run_dir"] = run_dir
                return
            time.sleep(0.02)

    killer = threading.Thread(target=kill_mid_run, daemon=True)
    killer.start()
    outcome = reproduce(FOUR_RUNS, tmp_path / "dask", scheduler=address)
    killer.join(timeout=DEADLINE_S)
    assert "run_dir" in killed, "no job was caught between two attempts on the worker to kill"
    assert [r.status for r in outcome.results] == ["done"] * 4
    same_as_never_stopped(tmp_path / "dask", never_stopped)


def test_a_lost_scheduler_stops_reproduce_in_one_line_and_the_same_command_resumes(
        dask_command_line, tmp_path, never_stopped):
    out = tmp_path / "dask"
    command = [sys.executable, "-m", "evofql.cli", "reproduce", "--out", str(out), "--table",
               "3", "--presets", "tuned", "--scenarios", "curve", "--seeds", "1", "--budget",
               "3", "--time-limit", "3", "--quiet", "--scheduler"]
    first = dask_command_line.scheduler()
    dask_command_line.worker(nthreads=2)
    dask_command_line.wait_for_workers(1)
    stopped = subprocess.Popen([*command, first], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + DEADLINE_S
        while not list(out.glob("runs/**/checkpoint.json")) and time.monotonic() < deadline:
            time.sleep(0.02)
        dask_command_line.kill(dask_command_line.scheduler_process)
        _, stderr = stopped.communicate(timeout=DEADLINE_S)
    finally:
        stopped.kill()
    assert stopped.returncode == 2
    assert stderr.splitlines() == [f"evofql: error: lost the Dask scheduler at {first}; start "
                                   "it and its workers again and rerun the same command: "
                                   "finished runs are kept, interrupted ones resume"]
    second = dask_command_line.scheduler()
    dask_command_line.worker(nthreads=2)
    dask_command_line.wait_for_workers(1)
    resumed = subprocess.run([*command, second], capture_output=True, text=True,
                             timeout=DEADLINE_S)
    assert resumed.returncode == 0, resumed.stderr
    same_as_never_stopped(out, never_stopped)


def test_a_malformed_scheduler_address_is_refused_in_one_line():
    with pytest.raises(ValueError, match=r"^not a Dask scheduler address: foo: ") as refused, \
            make_executor(1, "foo"):
        pass
    assert "\n" not in str(refused.value)
