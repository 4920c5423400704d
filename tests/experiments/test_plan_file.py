"""``plan.json`` is read back strictly: any other bytes give one line naming the file."""

import json
import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from evofql.cli import main
from evofql.experiments.jobs import PlanSettings
from evofql.experiments.reproduction import PLAN_FILE, read_plan, save_plan

PLAN = PlanSettings(presets=("tuned",), scenarios=("curve",), num_seeds=1,
                    num_attempts=1, num_transfer_attempts=1, time_limit_s=3.0)
ANY_JSON = st.recursive(st.none() | st.booleans() | st.integers() | st.floats() | st.text(),
                        lambda inner: st.lists(inner, max_size=3)
                        | st.dictionaries(st.text(max_size=5), inner, max_size=3),
                        max_leaves=6)
FAST = settings(max_examples=60, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])


def read_or_refuse(path):
    """The plan in ``path``, or the message of the one error that ``read_plan`` may raise."""
    try:
        return read_plan(path)
    except ValueError as error:
        message = str(error)
        assert message.startswith(f"{path}: not a plan of evofql reproduce: "), message
        assert "\n" not in message
        return message


def test_a_saved_plan_is_read_back(tmp_path):
    save_plan(PLAN, tmp_path)
    assert read_plan(tmp_path / PLAN_FILE) == PLAN
    with_fidelity = PlanSettings(presets=("paper",), fidelity=True)
    save_plan(with_fidelity, tmp_path / "fidelity")
    assert json.loads((tmp_path / "fidelity" / PLAN_FILE).read_text())["fidelity"] is True
    assert read_plan(tmp_path / "fidelity" / PLAN_FILE) == with_fidelity


def test_a_plan_made_before_the_fidelity_rows_has_none(tmp_path):
    path = tmp_path / PLAN_FILE
    old = PlanSettings(presets=("paper", "tuned")).to_dict()
    del old["fidelity"]
    path.write_text(json.dumps(old | {"provenance": {}}))
    assert read_plan(path) == PlanSettings(presets=("paper", "tuned"), fidelity=False)
    path.write_text(json.dumps(old | {"fidelity": 1}))
    assert "fidelity: wrong type int" in read_or_refuse(path)
    path.write_text(json.dumps(old | {"num_seeds": True}))
    assert "num_seeds: wrong type bool" in read_or_refuse(path)


@FAST
@given(st.binary(max_size=200))
def test_any_bytes_are_a_plan_or_refused_in_one_line(tmp_path, data):
    path = tmp_path / PLAN_FILE
    path.write_bytes(data)
    read_or_refuse(path)


@FAST
@given(st.sampled_from(sorted(PLAN.to_dict())), ANY_JSON)
def test_any_value_in_any_field_is_a_valid_plan_or_refused_in_one_line(tmp_path, key, value):
    path = tmp_path / PLAN_FILE
    path.write_text(json.dumps(PLAN.to_dict() | {key: value}))
    read = read_or_refuse(path)
    if isinstance(read, PlanSettings):
        assert isinstance(read.num_seeds, int) and read.num_seeds >= 1
        assert read.time_limit_s is None or math.isfinite(read.time_limit_s)


def test_truncated_files_missing_keys_escaping_presets_and_directories_are_refused(tmp_path):
    path = tmp_path / PLAN_FILE
    text = json.dumps(PLAN.to_dict())
    path.write_text(text[: len(text) // 2])
    assert "not valid JSON" in read_or_refuse(path)
    path.write_text(json.dumps({k: v for k, v in PLAN.to_dict().items() if k != "num_seeds"}))
    assert "missing keys ['num_seeds']" in read_or_refuse(path)
    path.write_text(json.dumps(PLAN.to_dict() | {"presets": ["../../elsewhere"]}))
    assert "presets: unknown ['../../elsewhere']" in read_or_refuse(path)
    path.write_text(json.dumps(PLAN.to_dict() | {"time_limit_s": float("nan")}))
    assert "positive finite" in read_or_refuse(path)
    path.unlink()
    path.mkdir()
    assert "Is a directory" in read_or_refuse(path)


def test_reproduce_on_a_bad_plan_says_so_in_one_line_and_writes_nothing(tmp_path, capsys):
    path = tmp_path / PLAN_FILE
    path.write_bytes(b"\x97\x00binary")
    status = main(["reproduce", "--out", str(tmp_path), "--quick", "--quiet"])
    assert status == 2
    assert capsys.readouterr().err.splitlines() == [
        f"evofql: error: {path}: not a plan of evofql reproduce: not UTF-8 text"]
    assert path.read_bytes() == b"\x97\x00binary"
    assert sorted(p.name for p in tmp_path.iterdir()) == [PLAN_FILE]
