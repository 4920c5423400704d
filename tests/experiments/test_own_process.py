"""A call in a process of its own: its result, its errors, its death, and its caller's."""

import os
import subprocess
import sys
import time

import psutil
import pytest

from evofql.experiments.own_process import JobProcessError, call_in_own_process
from evofql.experiments.worker import run_dir_lock


def test_the_call_runs_in_another_process_and_returns_its_json_result():
    assert call_in_own_process(os.getpid) != os.getpid()
    assert call_in_own_process(divmod, 7, 2) == [3, 1]


def test_an_exception_in_the_child_is_raised_with_its_type_and_message():
    with pytest.raises(JobProcessError, match="ZeroDivisionError"):
        call_in_own_process(divmod, 1, 0)


def test_a_child_killed_by_a_signal_is_reported_with_the_signal():
    with pytest.raises(JobProcessError, match="killed by SIGABRT"):
        call_in_own_process(os.abort)


def test_only_module_level_functions_can_be_sent():
    with pytest.raises(ValueError, match="not a module-level function"):
        call_in_own_process(lambda: 1)


def ended(process: psutil.Process) -> bool:
    try:
        return process.status() == psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return True


def test_the_child_ends_at_once_when_its_caller_is_killed():
    caller = subprocess.Popen([sys.executable, "-c",
                               "import time\n"
                               "from evofql.experiments.own_process import call_in_own_process\n"
                               "call_in_own_process(time.sleep, 120)"])
    try:
        deadline = time.monotonic() + 60
        while not psutil.Process(caller.pid).children() and time.monotonic() < deadline:
            time.sleep(0.05)
        [child] = psutil.Process(caller.pid).children()
        caller.kill()
        caller.wait(timeout=30)
        deadline = time.monotonic() + 10
        while not ended(child) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert ended(child), "the job process outlived its killed caller"
    finally:
        caller.kill()


def test_a_run_directory_is_trained_in_by_one_process_at_a_time(tmp_path):
    busy = pytest.raises(RuntimeError, match="another process is still training")
    with run_dir_lock(tmp_path / "run"), busy, run_dir_lock(tmp_path / "run", wait_s=0.3):
        pass
    with run_dir_lock(tmp_path / "run", wait_s=0.3):
        pass


def test_the_child_is_single_threaded_from_its_start():
    assert call_in_own_process(os.getenv, "OPENBLAS_NUM_THREADS") == "1"
    assert call_in_own_process(os.getenv, "NUMBA_NUM_THREADS") == "1"
