"""A tiny reproduction shared by the experiment tests: preset tuned, scenarios 1 and 2,
one seed, one attempt of at most 3 s per run (8 Table III/IV runs and 2 Table V runs)."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

from evofql.experiments.jobs import PlanSettings
from evofql.report.reproduction import reproduce

TINY = PlanSettings(presets=("tuned",), scenarios=("curve", "s-curve"), num_seeds=1,
                    num_attempts=1,
                    num_transfer_attempts=1, time_limit_s=3.0)


@pytest.fixture(scope="session")
def tiny_settings():
    return TINY


@pytest.fixture(scope="session")
def tiny_reproduction(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduction")
    return out, reproduce(TINY, out, workers=2)


class DaskCommandLine:
    """A Dask cluster on loopback, started with Dask's own CLI (``dask scheduler``, ``dask
    worker``) as subprocesses, each in a session of its own so that :meth:`stop` ends it
    with everything it started. It is stopped after ``limit_s`` whatever happens, so that a
    test waiting on it fails (the scheduler is lost) instead of hanging."""

    def __init__(self, workdir, limit_s: float = 300.0):
        self.workdir = workdir
        self.processes: list[subprocess.Popen] = []
        self.address: str | None = None
        self.scheduler_process: subprocess.Popen | None = None
        self.limit = threading.Timer(limit_s, self.stop)
        self.limit.daemon = True
        self.limit.start()

    def _start(self, name: str, *args: str) -> subprocess.Popen:
        log = open(self.workdir / f"{name}-{len(self.processes)}.log", "w")  # noqa: SIM115
        process = subprocess.Popen([sys.executable, "-m", "dask", *args], stdout=log,
                                   stderr=subprocess.STDOUT, start_new_session=True)
        log.close()
        self.processes.append(process)
        return process

    def scheduler(self, timeout_s: float = 60.0) -> str:
        """Start a scheduler on 127.0.0.1 (a free port); its address."""
        address_file = self.workdir / f"scheduler-{len(self.processes)}.json"
        process = self._start("scheduler", "scheduler", "--host", "127.0.0.1", "--port", "0",
                              "--no-dashboard", "--scheduler-file", str(address_file))
        self.scheduler_process = process
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and process.poll() is None:
            with contextlib.suppress(FileNotFoundError, json.JSONDecodeError):
                self.address = json.loads(address_file.read_text())["address"]
                return self.address
            time.sleep(0.1)
        raise RuntimeError(f"dask scheduler did not start (see {self.workdir})")

    def worker(self, nthreads: int) -> subprocess.Popen:
        """Start one ``dask worker`` (with its nanny) of ``nthreads`` threads."""
        return self._start("worker", "worker", self.address, "--nthreads", str(nthreads),
                           "--no-dashboard", "--host", "127.0.0.1",
                           "--local-directory", str(self.workdir))

    def wait_for_workers(self, count: int, timeout_s: float = 60.0) -> None:
        from distributed import Client

        with Client(self.address, timeout="20s") as client:
            client.wait_for_workers(count, timeout=timeout_s)

    def kill(self, process: subprocess.Popen) -> None:
        """SIGKILL ``process``'s whole session."""
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGKILL)
        process.wait(timeout=30)

    def stop(self) -> None:
        self.limit.cancel()
        for process in self.processes:
            self.kill(process)


@pytest.fixture
def dask_command_line(tmp_path):
    """A :class:`DaskCommandLine` in ``tmp_path/dask``, always torn down."""
    pytest.importorskip("distributed")
    workdir = tmp_path / "dask"
    workdir.mkdir()
    cluster = DaskCommandLine(workdir)
    try:
        yield cluster
    finally:
        cluster.stop()
