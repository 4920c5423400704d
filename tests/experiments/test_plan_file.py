"""A damaged ``plan.json`` gives one line naming it, from ``reproduce`` and ``report`` alike."""

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from evofql.cli import main
from evofql.experiments.jobs import PlanSettings
from evofql.experiments.reproduction import load_plan, save_plan
from evofql.training.files import RunFileError


@settings(max_examples=60, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.one_of(st.binary(max_size=200), st.sampled_from([
    b'{"num_seeds": "x"}', b'{"tables": 5}', b'{"unknown": 1}', b'{"num_seeds": NaN}',
    b'{"scenarios": [1, 2]}', b"[]"])))
def test_any_bytes_give_a_plan_or_a_one_line_error_naming_the_file(tmp_path, data):
    path = tmp_path / "plan.json"
    path.write_bytes(data)
    try:
        assert isinstance(load_plan(path), PlanSettings)
    except RunFileError as error:
        assert str(error).startswith(str(path)) and "\n" not in str(error)


def test_a_plan_round_trips_and_a_damaged_one_stops_the_commands(tmp_path, capsys):
    plan = PlanSettings(num_seeds=1, num_attempts=1, num_transfer_attempts=1)
    save_plan(plan, tmp_path)
    assert load_plan(tmp_path / "plan.json") == plan
    (tmp_path / "plan.json").write_bytes(b'{"num_seeds": 1, "tables": [3], "presets": 7}')
    for argv in (["report", str(tmp_path)],
                 ["reproduce", "--out", str(tmp_path), "--seeds", "1", "--quiet"]):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and f"{tmp_path / 'plan.json'}: damaged" in err, err


def test_load_plan_refuses_a_missing_file(tmp_path):
    with pytest.raises(RunFileError, match="no such reproduction plan file"):
        load_plan(tmp_path / "plan.json")
