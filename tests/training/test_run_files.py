"""Any bytes in a run's files give the loader's result or one line naming the file and the
reason (issue 13, item 1): random bytes, and random mutations of the files a real run wrote."""

import dataclasses
import json
import math
import shutil

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from evofql.cli import main
from evofql.learners.fql.checkpoint import load_checkpoint
from evofql.learners.fql.config import TrainConfig, read_train_config
from evofql.learners.fql.presets import preset_config
from evofql.learners.fql.run import TrainingRun
from evofql.training.files import CheckpointError, RunFileError, load_qtable
from evofql.training.run_dir import RunDir
from tree_mutations import mutate, nodes_of

FUZZ = settings(max_examples=40, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])


def tiny_config(**overrides):
    config = preset_config("tuned", scenario="curve", num_attempts=5, seed=3, time_limit_s=1.0)
    config = dataclasses.replace(config, evolution=dataclasses.replace(
        config.evolution, patience=1, parents=1))  # breeds after any attempt without progress
    return dataclasses.replace(config, **overrides)


@pytest.fixture(scope="module")
def real_run(tmp_path_factory):
    """The files of a finished five-attempt run (with a child bred), by name, as bytes."""
    directory = tmp_path_factory.mktemp("real")
    TrainingRun(tiny_config(), directory).run()
    return {p.relative_to(directory).as_posix(): p.read_bytes()
            for p in directory.rglob("*") if p.is_file()}


LOADERS = {
    "config.json": lambda d: read_train_config(RunDir(d)),
    "checkpoint.json": lambda d: load_checkpoint(RunDir(d)),
    "qtable.json": lambda d: load_qtable(d / "qtable.json", num_rules=8, num_actions=4),
    "summary.json": lambda d: RunDir(d).read_summary(),
    "attempts.csv": lambda d: RunDir(d).read_attempts(),
    "evolution.csv": lambda d: RunDir(d).read_evolution(),
    "trajectories/attempt-0002.csv": lambda d: RunDir(d).read_trajectory(2),
}
"""Every loader of a run's files, by the file it reads, given the run directory."""
JSON_FILES = [name for name in LOADERS if name.endswith(".json")]
CSV_FILES = [name for name in LOADERS if name.endswith(".csv")]


def load(directory, name: str, data: bytes):
    """Put ``data`` as file ``name`` in a fresh ``directory`` and read it back."""
    shutil.rmtree(directory, ignore_errors=True)
    path = directory / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)
    return LOADERS[name](directory)


def assert_loads_or_refuses(directory, name: str, data: bytes):
    """The loader returns, or raises its own error: one line starting with the file."""
    try:
        return load(directory, name, data)
    except RunFileError as error:
        message = str(error)
        assert message.startswith(str(directory / name)), message
        assert "\n" not in message, message
        return None


def test_the_real_files_load(real_run, tmp_path):
    for name in LOADERS:
        assert load(tmp_path, name, real_run[name]) is not None
    assert len(load(tmp_path, "evolution.csv", real_run["evolution.csv"])) >= 1
    assert read_train_config(RunDir(tmp_path)) is None  # the last load left only the trajectory


@pytest.mark.parametrize(("name", "data", "reason"), [
    ("config.json", b"\x00\x97 binary", r"not UTF-8 text: byte 0x97 at position 1"),
    ("config.json", b'{"num_attempts": "x"}', r"num_attempts: expected an integer, got 'x'"),
    ("config.json", b'{"num_attempts": NaN}', r"not valid JSON: NaN is not a number"),
    ("config.json", b'{"time_limit_s": 1e999}', r"not valid JSON: 1e999 is too large"),
    ("config.json", b'{"seed": 1' + b"0" * 5000 + b"}", r"not valid JSON: .*digits"),
    ("config.json", b'{"perception": {"num_regions": 40}}',
     r"perception.num_regions: must be from 1 to 8, got 40"),
    ("config.json", b'{"fql": {"discount": 3}}', r"fql: discount must be in \[0, 1\]"),
    ("config.json", b'{"fql": {"gamma": 3}}', r"fql.gamma: unknown setting"),
    ("config.json", b'{"fql": {"a\\nb": 3}}', r"fql.'a\\nb': unknown setting"),
    ("config.json", b"[" * 100_000, r"nested too deeply|not valid JSON"),
    ("qtable.json", b'{"format": "evofql-qtable", "q": [["a"]]}',
     r"'q' is not a table of numbers"),
    ("qtable.json", b'{"format": "evofql-qtable", "q": [[1, 2], [3]]}', r"'q' is not a table"),
    ("qtable.json", b'{"format": "evofql-qtable", "q": [[1' + b"0" * 400 + b"]]}",
     r"'q' is not a table of numbers of at most"),
    ("qtable.json", b'{"format": "evofql-qtable", "q": [[true]]}', r"not a table of numbers"),
    ("qtable.json", b"", r"not valid JSON"),
    ("attempts.csv", b"attempt,outcome\n1,success\n", r"no column num_steps"),
    ("attempts.csv", b"", r"empty, no header"),
    ("evolution.csv", b"bred_after_attempt,parent_attempts,parent_scores_m\n2,1 x,0.5\n",
     r"line 2, parent_attempts: invalid literal"),
    ("trajectories/attempt-0002.csv", b"step,x\n1,2\n", r"no column sim_time_s"),
])
def test_bad_files_give_one_line_naming_the_file_and_the_reason(tmp_path, name, data, reason):
    with pytest.raises(RunFileError, match=reason) as error:
        load(tmp_path, name, data)
    assert str(error.value).startswith(str(tmp_path / name)) and "\n" not in str(error.value)


def test_damaged_rows_of_the_real_files(real_run, tmp_path):
    attempts = real_run["attempts.csv"].decode()
    header, first, *rest = attempts.splitlines()
    cases = {
        "nan": "\n".join([header, first.replace(first.split(",")[3], "nan", 1), *rest]),
        "order": "\n".join([header, *rest, first]),
        "outcome": "\n".join([header, first.replace(first.split(",")[1], "crashed"), *rest]),
        "short": "\n".join([header, first.rsplit(",", 1)[0], *rest]),
    }
    reasons = {"nan": "expected a finite number", "order": r"row 1 is attempt 2",
               "outcome": "expected one of success, collision, timeout",
               "short": "another number of fields"}
    for case, text in cases.items():
        with pytest.raises(RunFileError, match=reasons[case]):
            load(tmp_path, "attempts.csv", text.encode())


@pytest.mark.parametrize(("part", "value", "reason"), [
    ("attempts_done", "5", r"attempts_done: expected an integer from 0 to \d+, got '5'"),
    ("appended", {"attempts.csv": 10}, r"appended: missing layouts.csv, evolution.csv"),
    ("controller", {"settings": {}, "q": [["a"]], "pending": None}, r"controller.q: is not"),
    ("controller", {"settings": {}, "q": [[0.0] * 4] * 7, "pending": None},
     r"controller.q: a table of shape \(7, 4\), expected \(8, 4\)"),
    ("rng", {"controller": {"state": 5}, "evolution": {}}, r"rng.controller: not a PCG64"),
    ("config", {"num_attempts": "x"}, r"config: num_attempts: expected an integer"),
])
def test_a_checkpoint_with_wrong_types_is_refused_at_load(real_run, tmp_path, part, value,
                                                          reason):
    document = json.loads(real_run["checkpoint.json"])
    document[part] = value
    with pytest.raises(CheckpointError, match=reason):
        load(tmp_path, "checkpoint.json", json.dumps(document).encode())


@FUZZ
@given(name=st.sampled_from(list(LOADERS)), data=st.binary(max_size=300))
def test_random_bytes_give_a_result_or_the_loaders_error(tmp_path, name, data):
    assert_loads_or_refuses(tmp_path, name, data)


ODD_VALUES = st.sampled_from([
    None, True, False, 0, -1, 1e308, -1e308, 10**400, math.nan, math.inf, -math.inf, "", "x",
    [], [1], [[1.0, "a"]], ["a", "b"], {}, {"x": 1}, 0.5, 1e-300, 2**64,
])


@FUZZ
@given(name=st.sampled_from(JSON_FILES), choice=st.integers(min_value=0),
       action=st.sampled_from(["drop", "replace", "duplicate"]), value=ODD_VALUES)
def test_mutated_json_files_give_a_result_or_the_loaders_error(real_run, tmp_path, name,
                                                               choice, action, value):
    tree = json.loads(real_run[name])
    nodes = list(nodes_of(tree))
    path, _ = nodes[choice % len(nodes)]
    text = json.dumps(mutate(tree, path, action, value))  # NaN and Infinity as JS writes them
    loaded = assert_loads_or_refuses(tmp_path, name, text.encode())
    if name == "checkpoint.json" and loaded is not None:
        # Accepted at load: a resumed run (beside the run's other files) must then start,
        # refuse the other settings, or refuse files the checkpoint's counts do not fit.
        for other in ("attempts.csv", "evolution.csv"):
            (tmp_path / other).write_bytes(real_run[other])
        try:
            TrainingRun(TrainConfig.from_dict(loaded["config"]), tmp_path, resume=True)
        except CheckpointError as error:
            assert "other settings" in str(error) or "cannot be resumed" in str(error)
        except RunFileError as error:  # an initial Q-table that is not there, or damaged
            assert (str(error).startswith(f"{loaded['config']['init_qtable']}: ")
                    or "cannot be resumed" in str(error)), error


@FUZZ
@given(name=st.sampled_from(list(LOADERS)), cut=st.floats(min_value=0, max_value=1),
       position=st.integers(min_value=0), byte=st.integers(min_value=0, max_value=255),
       edit=st.sampled_from(["truncate", "replace byte", "drop line", "repeat line"]))
def test_cut_and_edited_files_give_a_result_or_the_loaders_error(real_run, tmp_path, name, cut,
                                                                 position, byte, edit):
    data = real_run[name]
    lines = data.splitlines(keepends=True)
    index = position % len(lines)
    if edit == "truncate":
        edited = data[:int(cut * len(data))]
    elif edit == "replace byte":
        at = position % len(data)
        edited = data[:at] + bytes([byte]) + data[at + 1:]
    elif edit == "drop line":
        edited = b"".join(lines[:index] + lines[index + 1:])
    else:
        edited = b"".join(lines[:index + 1] + lines[index:])
    assert_loads_or_refuses(tmp_path, name, edited)


@FUZZ
@given(name=st.sampled_from(CSV_FILES), position=st.integers(min_value=0),
       text=st.text(max_size=12))
def test_csv_cells_replaced_give_a_result_or_the_loaders_error(real_run, tmp_path, name,
                                                               position, text):
    lines = real_run[name].decode().splitlines()
    row = 1 + position % (len(lines) - 1)
    cells = lines[row].split(",")
    cells[position % len(cells)] = text
    lines[row] = ",".join(cells)
    assert_loads_or_refuses(tmp_path, name, "\n".join(lines).encode())


def test_a_directory_and_a_missing_file(tmp_path):
    (tmp_path / "config.json").mkdir()
    with pytest.raises(RunFileError, match="is a directory, not a run config file"):
        read_train_config(RunDir(tmp_path))
    with pytest.raises(RunFileError, match="no such Q-table file"):
        load_qtable(tmp_path / "none.json", num_rules=8, num_actions=4)


def copy_run(real_run, directory):
    for name, data in real_run.items():
        path = directory / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)


TRAIN = ["train", "--scenario", "curve", "--seed", "3", "--attempts", "3", "--time-limit",
         "1.5", "--patience", "1", "--quiet"]


def test_the_commands_refuse_bad_files_in_one_line_and_write_nothing(real_run, tmp_path,
                                                                     capsys):
    run = tmp_path / "run"
    copy_run(real_run, run)
    (run / "config.json").write_text('{"num_attempts": NaN}')
    assert main(["evaluate", str(run), "--episodes", "1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{run / 'config.json'}: damaged run config" in err
    assert not (run / "evaluation").exists()

    copy_run(real_run, run)
    checkpoint = json.loads(real_run["checkpoint.json"])
    checkpoint["attempts_done"] = -1
    bad = json.dumps(checkpoint).encode()
    (run / "checkpoint.json").write_bytes(bad)
    (run / "finished.json").unlink()
    before = {p: p.read_bytes() for p in run.rglob("*") if p.is_file()}
    assert main([*TRAIN, "--out", str(run), "--resume"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "attempts_done: expected an integer from 0 to" in err
    assert {p: p.read_bytes() for p in run.rglob("*") if p.is_file()} == before

    (tmp_path / "q.json").write_text('{"format": "evofql-qtable", "q": [[1, 2]]}')
    fresh = tmp_path / "fresh"
    assert main([*TRAIN, "--out", str(fresh), "--init-qtable", str(tmp_path / "q.json")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "q.json: Q-table of shape (1, 2)" in err
    assert not fresh.exists()
