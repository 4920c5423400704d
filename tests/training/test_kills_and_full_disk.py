"""Kill a run at any moment, or fill its disk, and lose nothing (issue 13, items 2 and 3): the
same command with ``--resume`` ends with the files of a run never stopped, bit for bit."""

import dataclasses
import errno
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from evofql.cli import main
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.training import files
from evofql.training.run_dir import RunDir
from run_files import run_files

SRC = Path(__file__).resolve().parents[2] / "src"
TRAIN = ["train", "--scenario", "curve", "--seed", "5", "--attempts", "4", "--time-limit", "1",
         "--patience", "1", "--quiet"]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The files of the run of ``TRAIN``, never stopped (the figures included)."""
    out = tmp_path_factory.mktemp("reference") / "run"
    assert main([*TRAIN, "--out", str(out)]) == 0
    return run_files(out)


class Killed(BaseException):
    """Stands for a kill: nothing of the run handles it."""


def tiny_config(num_attempts=4):
    return preset_config("tuned", scenario="curve", seed=5, num_attempts=num_attempts,
                         time_limit_s=1.0)


def test_a_crash_before_each_write_then_resume_gives_the_files_of_a_run_never_stopped(
        tmp_path, monkeypatch):
    config = tiny_config(num_attempts=2)
    write_atomic, append_csv = files.write_atomic, files.append_csv
    written = []
    monkeypatch.setattr(files, "write_atomic", lambda path, text: (
        written.append(Path(path).name), write_atomic(path, text)))
    monkeypatch.setattr(files, "append_csv", lambda path, fields, rows: (
        written.append(Path(path).name), append_csv(path, fields, rows)))
    TrainingRun(config, tmp_path / "never-stopped").run()
    expected = run_files(tmp_path / "never-stopped")
    # The config first; each attempt's checkpoint after its other files; the marker last.
    first_checkpoint = written.index("checkpoint.json")
    assert written[0] == "config.json" and written[-2:] == ["summary.json", "finished.json"]
    assert written[1:first_checkpoint] == ["attempt-0001.json", "attempt-0001.csv",
                                           "attempts.csv", "evolution.csv", "qtable.json"]
    assert written.count("checkpoint.json") == 2
    for crash_at in range(1, len(written) + 1):
        calls = {"n": 0}

        def crash_at_write(path, text, crash_at=crash_at, calls=calls):
            calls["n"] += 1
            if calls["n"] == crash_at:
                # What a SIGKILL in the middle of this write leaves: its temporary file.
                Path(path).parent.mkdir(parents=True, exist_ok=True)
                (Path(path).parent / f".{Path(path).name}.killed").write_text(text[:10])
                raise Killed
            write_atomic(path, text)

        def crash_at_append(path, fields, rows, crash_at=crash_at, calls=calls):
            calls["n"] += 1
            if calls["n"] == crash_at:
                # What a SIGKILL in the middle of this append leaves: half of its rows.
                text = files.csv_text(fields, rows)
                with open(path, "a") as handle:
                    handle.write(text[:len(text) // 2])
                raise Killed
            append_csv(path, fields, rows)

        out = tmp_path / f"crash-{crash_at:02d}"
        monkeypatch.setattr(files, "write_atomic", crash_at_write)
        monkeypatch.setattr(files, "append_csv", crash_at_append)
        with pytest.raises(Killed):
            TrainingRun(config, out, resume=True).run()
        monkeypatch.setattr(files, "write_atomic", write_atomic)
        monkeypatch.setattr(files, "append_csv", append_csv)
        if crash_at == first_checkpoint + 1:  # attempt 1's files written, its checkpoint not
            assert (out / "attempts.csv").exists() and not (out / "checkpoint.json").exists()
        TrainingRun(config, out, resume=True).run()
        assert run_files(out) == expected, f"crash before write {crash_at}"


def test_the_checkpoint_does_not_grow_with_the_run_and_no_growing_file_is_rewritten(
        tmp_path, monkeypatch):
    """The checkpoint of attempt 30 holds as many values as attempt 5's (only their digits
    differ, as Q-values leave 0.0), and no attempt rewrites whole a file that grows."""
    config = preset_config("tuned", scenario="curve", seed=5, num_attempts=30,
                           time_limit_s=0.2)
    config = dataclasses.replace(config, evolution=dataclasses.replace(config.evolution,
                                                                      patience=1))
    states, whole = [], []
    save_checkpoint, write_atomic = RunDir.save_checkpoint, files.write_atomic

    def kept(self, state):
        save_checkpoint(self, state)
        states.append(json.loads(self.file(RunDir.CHECKPOINT).read_text()))

    monkeypatch.setattr(RunDir, "save_checkpoint", kept)
    monkeypatch.setattr(files, "write_atomic", lambda path, text: (
        whole.append(Path(path).name), write_atomic(path, text)))
    TrainingRun(config, tmp_path / "run").run()

    def values(node):
        if isinstance(node, dict):
            return sum(values(v) for v in node.values())
        if isinstance(node, list):
            return sum(values(v) for v in node)
        return 1

    assert len(states) == 30 and values(states[4]) == values(states[-1])
    assert len(RunDir(tmp_path / "run").read_evolution()) >= 5  # children bred, appended
    assert not {"attempts.csv", "evolution.csv", "layouts.csv"} & set(whole)


def test_a_version_2_checkpoint_resumes_bit_for_bit(tmp_path, monkeypatch):
    """A run stopped under version 2 (its rows and children in the checkpoint) resumes to
    the files of a run never stopped."""
    never_stopped = tmp_path / "never-stopped"
    TrainingRun(tiny_config(), never_stopped).run()
    out = tmp_path / "stopped"
    save_checkpoint = RunDir.save_checkpoint

    def stop_after_two(self, state):
        if state["attempts_done"] == 3:
            raise Killed
        save_checkpoint(self, state)

    monkeypatch.setattr(RunDir, "save_checkpoint", stop_after_two)
    with pytest.raises(Killed):
        TrainingRun(tiny_config(), out).run()
    monkeypatch.setattr(RunDir, "save_checkpoint", save_checkpoint)
    run = RunDir(out)
    checkpoint = run.load_checkpoint()
    rows = run.read_attempt_rows()[:2]
    events = [{"attempt": int(r["bred_after_attempt"]),
               "parent_attempts": [int(a) for a in r["parent_attempts"].split()],
               "parent_scores": [float(s) for s in r["parent_scores_m"].split()]}
              for r in run.read_evolution() if int(r["bred_after_attempt"]) <= 2]
    evolution = {k: v for k, v in checkpoint["evolution"].items() if k != "num_events"}
    version_2 = {**{k: v for k, v in checkpoint.items() if k not in ("attempts_done", "appended")},
                 "version": 2, "rows": rows, "evolution": {**evolution, "events": events}}
    (out / "checkpoint.json").write_text(json.dumps(version_2))
    TrainingRun(tiny_config(), out, resume=True).run()
    assert run_files(out) == run_files(never_stopped)


def start_train(out: Path) -> subprocess.Popen:
    environment = {**os.environ, "PYTHONPATH": str(SRC), "MUJOCO_GL": "egl"}
    return subprocess.Popen([sys.executable, "-m", "evofql.cli", *TRAIN, "--out", str(out),
                             "--resume"], env=environment, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)


def rows_in_checkpoint(out: Path) -> int:
    try:
        return RunDir(out).load_checkpoint()["attempts_done"]
    except files.RunFileError:
        return 0


KILL_POINTS = [
    ("while starting up", lambda out, age: age > 0.3),
    ("config written, during attempt 1", lambda out, age: (out / "config.json").exists()),
    ("attempt 1's trajectory written",
     lambda out, age: (out / "trajectories" / "attempt-0001.csv").exists()),
    ("attempt 1's rows written", lambda out, age: (out / "attempts.csv").exists()),
    ("attempt 1 checkpointed", lambda out, age: rows_in_checkpoint(out) >= 1),
    ("attempt 2's trajectory written",
     lambda out, age: (out / "trajectories" / "attempt-0002.csv").exists()),
    ("attempt 2 checkpointed", lambda out, age: rows_in_checkpoint(out) >= 2),
    ("attempt 3 checkpointed", lambda out, age: rows_in_checkpoint(out) >= 3),
    ("summary written", lambda out, age: (out / "summary.json").exists()),
    ("finished, drawing the figures", lambda out, age: (out / "finished.json").exists()),
]
"""Where the real process is killed: as soon as the test sees the run reach each point
(polling every millisecond, so the kill lands at or shortly after it)."""


def test_sigkill_at_ten_points_then_resume_gives_the_files_of_a_run_never_stopped(
        reference, tmp_path):
    out = tmp_path / "run"
    reached = []
    for name, reached_point in KILL_POINTS:
        process = start_train(out)
        started = time.monotonic()
        while process.poll() is None and not reached_point(out, time.monotonic() - started):
            time.sleep(0.001)
        if process.poll() is None:
            process.send_signal(signal.SIGKILL)
            reached.append(name)
        process.wait(timeout=120)
        assert process.returncode in (0, -signal.SIGKILL), process.stderr.read()
        process.stderr.close()
    # At least the points before the end are reached by a live process.
    assert len(reached) >= 8, reached
    final = start_train(out)
    assert final.wait(timeout=300) == 0, final.stderr.read()
    final.stderr.close()
    assert run_files(out) == reference


class FullDisk:
    """``os.write`` that fails with ENOSPC, after writing half, on the file ``name`` at its
    ``nth`` write (its temporary file, or the file itself when appended to); it keeps the
    bytes ``name`` held at that moment."""

    def __init__(self, monkeypatch, out: Path, name: str, nth: int):
        self.out, self.name, self.nth = out, name, nth
        self.count, self.before, self.doomed = 0, None, set()
        self._write, self._mkstemp, self._open = os.write, tempfile.mkstemp, os.open
        monkeypatch.setattr(os, "write", self.write)
        monkeypatch.setattr(tempfile, "mkstemp", self.mkstemp)
        monkeypatch.setattr(os, "open", self.open)

    def _opened(self, handle):
        self.count += 1
        if self.count == self.nth:
            self.doomed.add(handle)

    def mkstemp(self, *args, prefix="", **kwargs):
        handle, path = self._mkstemp(*args, prefix=prefix, **kwargs)
        if prefix == f".{Path(self.name).name}.":
            self._opened(handle)
        return handle, path

    def open(self, path, flags, *args, **kwargs):
        handle = self._open(path, flags, *args, **kwargs)
        if flags & os.O_APPEND and Path(path) == self.out / self.name:
            self._opened(handle)
        return handle

    def write(self, handle, data):
        if handle in self.doomed:
            self.doomed.discard(handle)
            target = self.out / self.name
            self.before = target.read_bytes() if target.exists() else None
            self._write(handle, bytes(data[:len(data) // 2]))
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return self._write(handle, data)


@pytest.mark.parametrize(("name", "nth"), [
    ("checkpoint.json", 2), ("attempts.csv", 3), ("trajectories/attempt-0004.csv", 1),
    ("summary.json", 1),
])
def test_a_full_disk_stops_the_run_in_one_line_and_resume_completes_it(
        reference, tmp_path, monkeypatch, capsys, name, nth):
    out = tmp_path / "run"
    with monkeypatch.context() as patch:
        disk = FullDisk(patch, out, name, nth)
        assert main([*TRAIN, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert f"{out / name}: cannot write (No space left on device)" in err
    assert "continue with the same command and --resume" in err
    target = out / name
    assert (target.read_bytes() if target.exists() else None) == disk.before
    if name == "checkpoint.json":
        assert files.load_checkpoint(target)["attempts_done"] == 1  # attempt 1's, intact
    assert not [p for p in out.rglob(".*") if p.is_file()]  # no temporary file left
    assert not RunDir(out).is_finished()
    assert main([*TRAIN, "--out", str(out), "--resume"]) == 0
    assert run_files(out) == reference
