"""The function a worker runs for one job: one training run, single-threaded, never raising.

It takes plain data (the config dict and the run directory) and returns a small dict, so it
pickles to a spawned process-pool worker and to a Dask worker alike. Nothing heavy is
imported at module level: the thread-count variables must be set before numba, MuJoCo's GL
and BLAS are loaded in the worker.
"""

from __future__ import annotations

import os
import shutil
import time
import traceback
from pathlib import Path
from typing import Any

SINGLE_THREAD_ENV = {"OMP_NUM_THREADS": "1", "NUMBA_NUM_THREADS": "1", "LP_NUM_THREADS": "1",
                     "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
"""One job per core: every library that could start threads is held to one."""
ERROR_FILE = "error.txt"
"""Written into the run directory, with the traceback, when a job fails."""


def single_threaded() -> None:
    """Hold this process's libraries to one thread (the process pool's initializer)."""
    os.environ.update(SINGLE_THREAD_ENV)


def run_training_job(config: dict[str, Any], run_dir: str) -> dict[str, Any]:
    """Do (or finish) the training run of ``config`` in ``run_dir``; report, never raise.

    An interrupted run (a checkpoint, not every attempt) is resumed; a directory with a
    config but no checkpoint (stopped before its first attempt ended) is started afresh.

    Returns
    -------
    dict
        ``status`` ("done" or "failed"), ``run_dir``, ``seconds``, ``attempts_done`` (in this
        call), and for a failure ``error`` (one line; the traceback is in ``error.txt``).
    """
    single_threaded()
    start = time.perf_counter()
    out = Path(run_dir)
    try:
        from evofql.training.config import TrainConfig
        from evofql.training.run import TrainingRun
        from evofql.training.run_dir import RunDir

        train_config = TrainConfig.from_dict(config)
        out.mkdir(parents=True, exist_ok=True)
        (out / ERROR_FILE).unlink(missing_ok=True)
        if not RunDir(out).has_checkpoint() and RunDir(out).holds_run():
            RunDir(out).file(RunDir.CONFIG).unlink()  # stopped before its first attempt ended
            shutil.rmtree(out / RunDir.TRAJECTORIES, ignore_errors=True)
        training = TrainingRun(train_config, out, resume=RunDir(out).has_checkpoint())
        before = training.num_attempts_done
        summary = training.run()
        return {"status": "done", "run_dir": run_dir, "seconds": time.perf_counter() - start,
                "attempts_done": summary.num_attempts - before}
    except Exception as error:  # a failed job is reported, the others go on
        out.mkdir(parents=True, exist_ok=True)
        (out / ERROR_FILE).write_text(traceback.format_exc())
        return {"status": "failed", "run_dir": run_dir, "seconds": time.perf_counter() - start,
                "attempts_done": 0, "error": f"{type(error).__name__}: {error}"}
