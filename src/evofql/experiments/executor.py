"""Run jobs on a local process pool or a Dask cluster, through the same code path.

Both :class:`concurrent.futures.ProcessPoolExecutor` (spawn context: MuJoCo's GL contexts
and ``fork`` do not mix) and ``distributed.Client(address).get_executor()`` are
:class:`concurrent.futures.Executor` s; :func:`run_jobs` only submits to one and waits on the
futures. At most ``slots`` jobs are in flight (one per worker core), so "running" is exact
and a Table V job is submitted only once its source run has finished.

Jobs are submitted in three groups, each seed-major (every job of seed 0, then of seed 1…):
first the runs of R1 with evolution from scratch, the paper's proposed model, of every preset
(:attr:`~evofql.experiments.jobs.Job.is_main_model`: the comparison of the presets, on all
the seeds, comes first); then every other run (a Table V job once its source has finished);
the fidelity rows' runs last. So whatever has finished when a long reproduction is stopped
covers the cells of a group with the same seeds. Finished
runs (:func:`~evofql.experiments.jobs.is_finished`) are skipped; a job that fails (its
worker returns "failed", or the worker process dies) is reported with its error, its
dependants are not started, and every other job goes on.

On Dask, every job runs in a fresh process of its own (:class:`ProcessPerJob`), so a worker
started the usual way (``dask worker tcp://HOST:PORT``, one thread per core) runs one
single-threaded job process per thread. A worker killed mid-run has its jobs rerun by the
scheduler on another worker, where they resume from their checkpoints; a scheduler that goes
away stops the command with :class:`SchedulerLost`, and the same command resumes.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import logging
import multiprocessing
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from typing import Any

from evofql.experiments.jobs import Job, is_finished
from evofql.experiments.own_process import call_in_own_process
from evofql.experiments.worker import run_training_job, single_threaded


@dataclass
class JobCounts:
    """Where a batch of jobs stands, for the progress display."""

    total: int
    skipped: int = 0
    done: int = 0
    failed: int = 0
    running: int = 0
    seconds_per_job: list[float] = field(default_factory=list)
    slots: int = 1

    @property
    def left(self) -> int:
        return self.total - self.skipped - self.done - self.failed - self.running

    def eta_s(self) -> float | None:
        """Time left: mean wall time of the jobs finished in this session × jobs still to
        finish (running ones count half) ÷ slots; None until one job has finished."""
        if not self.seconds_per_job:
            return None
        mean = sum(self.seconds_per_job) / len(self.seconds_per_job)
        return mean * (self.left + 0.5 * self.running) / self.slots


@dataclass(frozen=True)
class JobResult:
    """What became of one job."""

    job: Job
    status: str
    """"skipped" (finished before), "done", "failed"."""
    seconds: float = 0.0
    error: str | None = None


class RespawningPool(cf.Executor):
    """A local pool of single-threaded, spawned worker processes that starts afresh when
    one of them dies.

    A worker killed in the middle of a job (a crash in native code, the out-of-memory
    killer) breaks a :class:`~concurrent.futures.ProcessPoolExecutor`: the jobs it was
    running end with ``BrokenProcessPool`` (and are reported as failed; rerunning the
    command resumes them from their checkpoints), and every later ``submit`` would raise.
    This pool replaces the broken one, so the jobs still waiting run.
    """

    def __init__(self, workers: int):
        self.workers = workers
        self._pool = self._start()

    def _start(self) -> cf.ProcessPoolExecutor:
        return cf.ProcessPoolExecutor(max_workers=self.workers,
                                      mp_context=multiprocessing.get_context("spawn"),
                                      initializer=single_threaded)

    def submit(self, fn, /, *args, **kwargs) -> cf.Future:
        try:
            return self._pool.submit(fn, *args, **kwargs)
        except BrokenProcessPool:
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = self._start()
            return self._pool.submit(fn, *args, **kwargs)

    def stop(self) -> None:
        """End the workers now, their jobs with them (Ctrl-C): every write of a run is
        atomic, so a stopped job resumes from its last checkpoint when the command reruns."""
        # ProcessPoolExecutor has no public way to end its workers before Python 3.14.
        for process in list((self._pool._processes or {}).values()):
            process.terminate()
        self._pool.shutdown(wait=True, cancel_futures=True)

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        self._pool.shutdown(wait=wait, cancel_futures=cancel_futures)


class ProcessPerJob(cf.Executor):
    """Every call submitted to the wrapped executor runs in a fresh process of its own.

    This rather than refusing multi-threaded Dask workers: ``dask worker`` gives a worker
    one thread per core by default, which is the right number of jobs for it; what must not
    happen is that those jobs share one process (the numba kernels hold the GIL, and their
    MuJoCo GL contexts would share it too). A process per job keeps the usual command
    working, confines a crash in native code to its job, and frees each job's memory. Its
    cost, an interpreter's start, imports and a first scene, is paid once per training run
    (``evofql bench sweep --process-per-job`` measures it against a pool of warm processes).

    Parameters
    ----------
    executor : concurrent.futures.Executor
        Where the calls are sent, e.g. ``distributed.Client.get_executor()``.
    """

    def __init__(self, executor: cf.Executor):
        self._executor = executor

    def submit(self, fn, /, *args) -> cf.Future:
        """Submit :func:`~evofql.experiments.own_process.call_in_own_process` of ``fn``;
        ``fn`` is a module-level function, ``args`` and its result are plain JSON."""
        return self._executor.submit(call_in_own_process, fn, *args)

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        self._executor.shutdown(wait=wait)


class SchedulerLost(ConnectionError):
    """The Dask scheduler went away while jobs were running."""


@contextlib.contextmanager
def make_executor(workers: int, scheduler: str | None = None
                  ) -> Iterator[tuple[cf.Executor, int]]:
    """Yield an executor and its number of slots (concurrent single-threaded jobs).

    Parameters
    ----------
    workers : int
        Local pool size (ignored with a scheduler).
    scheduler : str, optional
        Address of a Dask scheduler, ``tcp://HOST:PORT``; its workers' threads are the slots,
        each running one job at a time in a process of its own (:class:`ProcessPerJob`).

    Raises
    ------
    OSError
        The scheduler cannot be reached, or (:class:`SchedulerLost`) it went away while the
        jobs ran.
    RuntimeError
        The cluster has no workers.
    """
    if scheduler is None:
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        with RespawningPool(workers) as pool:
            try:
                yield pool, workers
            except KeyboardInterrupt:
                pool.stop()
                raise
        return
    from distributed import Client

    try:
        client = Client(scheduler, timeout="20s")
    except OSError as error:
        raise OSError(f"cannot reach the Dask scheduler at {scheduler}: {error}") from error
    except ValueError as error:  # a malformed address
        raise ValueError(f"not a Dask scheduler address: {scheduler}: {error}") from None
    lost = False
    try:
        slots = sum(client.nthreads().values())
        if slots < 1:
            raise RuntimeError(f"the Dask cluster at {scheduler} has no workers")
        try:
            yield ProcessPerJob(client.get_executor(pure=False)), slots
        except cf.CancelledError:  # the client cancels every future when it loses the scheduler
            lost = True
            raise SchedulerLost(
                f"lost the Dask scheduler at {scheduler}; start it and its workers again and "
                "rerun the same command: finished runs are kept, interrupted ones resume"
            ) from None
    finally:
        with _quiet_client_log(lost):
            client.close()


@contextlib.contextmanager
def _quiet_client_log(quiet: bool) -> Iterator[None]:
    """Silence the client's log while it gives up on a lost scheduler (a traceback of its
    reconnection, after the one-line :class:`SchedulerLost`)."""
    logger = logging.getLogger("distributed.client")
    level = logger.level
    if quiet:
        logger.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        logger.setLevel(level)


def run_jobs(jobs: Sequence[Job], executor: cf.Executor, slots: int, *,
             on_change: Callable[[JobCounts, JobResult | None], None] | None = None
             ) -> list[JobResult]:
    """Do every unfinished job of ``jobs`` on ``executor``, ``slots`` at a time.

    ``on_change(counts, result)`` is called after every change (``result`` is the job that
    just ended, or None when jobs were submitted). Returns one result per job, in order.
    """
    counts = JobCounts(total=len(jobs), slots=slots)
    results: dict[str, JobResult] = {}
    waiting: list[Job] = []
    for job in jobs:
        if is_finished(job):
            results[job.key] = JobResult(job, "skipped")
            counts.skipped += 1
        else:
            waiting.append(job)
    # The main model's runs, then the others, then the fidelity rows', each seed-major, so
    # that a reproduction stopped early has the same seeds of a group's cells finished;
    # within a seed, Table V's sources first (their dependants start early).
    needed = {job.depends_on for job in waiting if job.depends_on}
    waiting.sort(key=lambda job: (job.fidelity, not job.is_main_model, job.seed,
                                  job.key not in needed))
    in_flight: dict[cf.Future, tuple[Job, float]] = {}

    def notify(result: JobResult | None) -> None:
        if on_change is not None:
            on_change(counts, result)

    def finish(job: JobResult) -> None:
        results[job.job.key] = job
        if job.status == "done":
            counts.done += 1
        else:
            counts.failed += 1
        notify(job)

    notify(None)
    while waiting or in_flight:
        for job in list(waiting):
            if len(in_flight) >= slots:
                break
            source = results.get(job.depends_on) if job.depends_on else None
            if job.depends_on and source is None:
                continue
            waiting.remove(job)
            if source is not None and source.status == "failed":
                finish(JobResult(job, "failed", error=f"its source run {job.depends_on} failed"))
                continue
            future = executor.submit(run_training_job, job.config, job.run_dir)
            in_flight[future] = (job, time.perf_counter())
            counts.running += 1
            notify(None)
        if not in_flight:
            if waiting:  # every waiting job depends on one that is not in this batch
                for job in waiting:
                    finish(JobResult(job, "failed", error=f"{job.depends_on} is not planned"))
                waiting.clear()
            break
        ended, _ = cf.wait(in_flight, return_when=cf.FIRST_COMPLETED)
        for future in ended:
            job, started = in_flight.pop(future)
            counts.running -= 1
            seconds = time.perf_counter() - started
            try:
                report: dict[str, Any] = future.result()
            except cf.CancelledError:  # the executor itself went away: stop, do not go on
                raise
            except Exception as error:  # e.g. a worker process that died
                report = {"status": "failed", "error": f"{type(error).__name__}: {error}"}
            if report["status"] == "done":
                counts.seconds_per_job.append(seconds)
            finish(JobResult(job, report["status"], seconds, report.get("error")))
    return [results[job.key] for job in jobs]
