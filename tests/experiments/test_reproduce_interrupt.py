"""Ctrl-C on ``evofql reproduce`` (SIGINT to its process group, as a terminal sends it) stops
its workers, says how to resume, and the same command resumes to the runs' exact files."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from evofql.learners.fql.config import read_train_config
from evofql.learners.fql.run import TrainingRun
from evofql.training.files import RunFileError, load_checkpoint
from evofql.training.run_dir import RunDir
from run_files import run_files

SRC = Path(__file__).resolve().parents[2] / "src"
REPRODUCE = ["reproduce", "--table", "3", "--presets", "tuned", "--scenarios", "curve",
             "s-curve", "--seeds", "1", "--budget", "6", "--time-limit", "2", "--workers", "2",
             "--quiet"]


def checkpointed_runs(out: Path) -> dict[Path, int]:
    """The run directories under ``out`` with a checkpoint, and its number of attempts."""
    found = {}
    for checkpoint in (out / "runs").rglob("checkpoint.json"):
        try:
            found[checkpoint.parent] = load_checkpoint(checkpoint)["attempts_done"]
        except RunFileError:
            continue
    return found


def _default_sigint() -> None:
    """In the child, SIGINT's default action, as under a terminal: a process started in the
    background of a non-interactive shell inherits SIGINT ignored, and Ctrl-C would do
    nothing."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def unfinished_runs(out: Path) -> dict[Path, int]:
    """:func:`checkpointed_runs` that have not finished."""
    return {run: rows for run, rows in checkpointed_runs(out).items()
            if not RunDir(run).is_finished()}


def process_group_is_gone(group: int, timeout_s: float) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            os.killpg(group, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.1)
    return False


def test_ctrl_c_stops_the_workers_says_how_to_resume_and_resumes(tmp_path):
    out = tmp_path / "reproduction"
    command = [sys.executable, "-m", "evofql.cli", *REPRODUCE, "--out", str(out)]
    environment = {**os.environ, "PYTHONPATH": str(SRC), "MUJOCO_GL": "egl"}
    process = subprocess.Popen(command, env=environment, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, start_new_session=True,
                               preexec_fn=_default_sigint)
    deadline = time.monotonic() + 300
    # A run under way: checkpointed, not finished (a finished run keeps its checkpoint, and a
    # test process starved by a busy machine could see one only after the command ended).
    while not unfinished_runs(out) and time.monotonic() < deadline:
        assert process.poll() is None, process.communicate()
        time.sleep(0.05)
    os.killpg(process.pid, signal.SIGINT)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 130, err
    assert "resume with the same command" in err
    assert "Traceback" not in err
    assert process_group_is_gone(process.pid, 30), "a worker outlived Ctrl-C"
    unfinished = unfinished_runs(out)
    assert unfinished, "Ctrl-C came after every run had finished"

    again = subprocess.run(command, env=environment, capture_output=True, text=True,
                           timeout=600)
    assert again.returncode == 0, again.stderr
    runs = [p.parent for p in (out / "runs").rglob("config.json")]
    assert len(runs) == 8 and all(RunDir(run).is_finished() for run in runs)
    # An interrupted run ends with the files of the same run never stopped.
    run = min(unfinished, key=lambda r: unfinished[r])
    never_stopped = tmp_path / "never-stopped"
    TrainingRun(read_train_config(RunDir(run)), never_stopped).run()
    assert run_files(run) == run_files(never_stopped)
