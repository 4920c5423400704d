"""The function a worker runs for one job: one training run, single-threaded, never raising.

It takes plain data (the config dict and the run directory) and returns a small dict, so it
pickles to a spawned process-pool worker and to a Dask worker alike, and goes as JSON to a
process of its own (:mod:`~evofql.experiments.own_process`). Nothing heavy is imported at
module level: the thread-count variables must be set before numba, MuJoCo's GL and BLAS are
loaded in the worker.

Only one process trains in a run directory at a time: a job holds an exclusive lock on the
directory's :data:`LOCK_FILE` while it runs, so a job rerun elsewhere (its worker was killed,
or its scheduler went away while the worker finished it) waits for the earlier process to end
and then resumes from the checkpoint that process left.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import shutil
import time
import traceback
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from evofql.learners.fql.config import TrainConfig
from evofql.learners.fql.run import TrainingRun
from evofql.training.run_dir import RunDir

SINGLE_THREAD_ENV = {"OMP_NUM_THREADS": "1", "NUMBA_NUM_THREADS": "1", "LP_NUM_THREADS": "0",
                     "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
"""One job per core: every library that could start threads is held to one; Mesa's
llvmpipe draws in the calling thread (``LP_NUM_THREADS=0``, :mod:`evofql.sim.gl`)."""
ERROR_FILE = "error.txt"
"""Written into the run directory, with the traceback, when a job fails."""
LOCK_FILE = ".lock"
"""Locked (``flock``) by the process training in the run directory; the lock goes with it."""
LOCK_WAIT_S = 60.0
"""How long a job waits for another process to leave its run directory before failing."""


def single_threaded() -> None:
    """Hold this process's libraries to one thread (the process pool's initializer)."""
    os.environ.update(SINGLE_THREAD_ENV)


@contextlib.contextmanager
def run_dir_lock(run_dir: Path, wait_s: float = LOCK_WAIT_S) -> Iterator[None]:
    """Hold the exclusive lock of ``run_dir``; wait up to ``wait_s`` for another holder.

    Raises
    ------
    RuntimeError
        Another process still holds the lock after ``wait_s`` seconds.
    """
    run_dir.mkdir(parents=True, exist_ok=True)
    lock_fd = os.open(run_dir / LOCK_FILE, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o666)
    with os.fdopen(lock_fd, "r+") as lock:
        deadline = time.monotonic() + wait_s
        while True:
            try:
                fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                if time.monotonic() >= deadline:
                    raise RuntimeError(
                        f"{run_dir}: another process is still training in this directory "
                        f"(it holds {LOCK_FILE}); stop it, or run again once it ends") from None
                time.sleep(0.2)
        yield  # closing the file releases the lock


def run_training_job(config: dict[str, Any], run_dir: str) -> dict[str, Any]:
    """Do (or finish) the training run of ``config`` in ``run_dir``; report, never raise.

    An interrupted run (a checkpoint, not every attempt) is resumed; a directory with a
    config but no checkpoint (stopped before its first attempt ended) is started afresh.

    Returns
    -------
    dict
        ``status`` ("done" or "failed"), ``run_dir``, ``seconds``, ``attempts_done`` (in this
        call), ``pid`` (of the process that trained), and for a failure ``error`` (one line;
        the traceback is in ``error.txt``).
    """
    single_threaded()
    start = time.perf_counter()
    out = Path(run_dir)
    report = {"run_dir": run_dir, "pid": os.getpid(), "attempts_done": 0}
    try:

        train_config = TrainConfig.from_dict(config)
        with run_dir_lock(out):
            (out / ERROR_FILE).unlink(missing_ok=True)
            run = RunDir(out)
            if not run.has_checkpoint() and run.holds_run():
                run.file(RunDir.CONFIG).unlink()  # stopped before its first attempt ended
                shutil.rmtree(out / RunDir.TRAJECTORIES, ignore_errors=True)
            training = TrainingRun(train_config, out, resume=run.has_checkpoint())
            before = training.num_attempts_done
            summary = training.run()
        return report | {"status": "done", "seconds": time.perf_counter() - start,
                         "attempts_done": summary.num_attempts - before}
    except Exception as error:  # a failed job is reported, the others go on
        out.mkdir(parents=True, exist_ok=True)
        (out / ERROR_FILE).write_text(traceback.format_exc())
        return report | {"status": "failed", "seconds": time.perf_counter() - start,
                         "error": f"{type(error).__name__}: {error}"}
