"""Any scenario written as a file loads back to an equal scenario; the ``generated`` key is
read and checked like every other key."""

import dataclasses
from pathlib import Path

import pytest
import yaml

from evofql.world.robot import Pose
from evofql.world.scenario import (
    BUILTIN_NAMES,
    LayoutRecord,
    ScenarioError,
    Wall,
    load_scenario,
)
from evofql.world.scenario_writer import _exact_degrees, scenario_data, scenario_yaml

TEST_SCENARIOS = sorted((Path(__file__).parents[2] / "scenarios").glob("*.yaml"))
RECORD = LayoutRecord(family="maze", seed=17, split="train", draw=2, shortest_path_m=7.25,
                      time_share=0.31, greedy_share=0.42, start_trapped=True)


def reloaded(scenario, tmp_path, header=""):
    path = tmp_path / f"{scenario.name}.yaml"
    path.write_text(scenario_yaml(scenario, header))
    return load_scenario(path)


@pytest.mark.parametrize("name", [*BUILTIN_NAMES, *map(str, TEST_SCENARIOS)])
def test_a_loaded_scenario_is_written_back_exactly(name, tmp_path):
    scenario = load_scenario(name)
    back = reloaded(scenario, tmp_path, "a header\nof two lines")
    assert back.source != scenario.source
    assert dataclasses.replace(back, source=scenario.source) == scenario


def test_a_yaw_no_degrees_give_is_written_as_the_segment_that_gives_it(tmp_path):
    """About one segment in ten has a yaw (an atan2) that no float number of degrees turns
    into; the curve's arc has such pieces, and they come back exact all the same."""
    curve = load_scenario("curve")
    kinds = [("from" in entry, "center" in entry) for entry in scenario_data(curve)["walls"]]
    assert (True, False) in kinds and (False, True) in kinds
    assert dataclasses.replace(reloaded(curve, tmp_path), source="curve") == curve


def test_a_wall_neither_form_gives_is_refused():
    yaw = next(y for y in (0.001 * k for k in range(1, 2000)) if _exact_degrees(y) is None)
    square = Wall(center=(0.0, 0.0), length=0.1, thickness=0.1, yaw=yaw, height=0.5,
                  texture="noise")
    scenario = dataclasses.replace(load_scenario("maze"), walls=(square,))
    with pytest.raises(ValueError, match=r"walls\[0\]"):
        scenario_data(scenario)
    with pytest.raises(ValueError, match="start"):
        scenario_data(dataclasses.replace(scenario, start=Pose(0.0, 0.0, yaw)))


def test_the_layout_record_is_written_and_read(tmp_path):
    scenario = dataclasses.replace(load_scenario("s-curve"), layout=RECORD)
    text = scenario_yaml(scenario)
    assert "generated: {family: maze, seed: 17, split: train, draw: 2" in text
    assert reloaded(scenario, tmp_path).layout == RECORD


def test_files_without_the_key_are_not_generated():
    assert all(load_scenario(name).layout is None for name in BUILTIN_NAMES)


@pytest.mark.parametrize(("change", "message"), [
    ({"seed": -1}, r"generated.seed: expected an integer >= 0, got -1"),
    ({"seed": True}, r"generated.seed: expected an integer"),
    ({"greedy_share": 1.5}, r"generated.greedy_share: must be <= 1"),
    ({"start_trapped": "yes"}, r"generated.start_trapped: expected true or false"),
    ({"family": ""}, r"generated.family: expected a non-empty printable string"),
    ({"sead": 3}, r"generated.sead: unknown key; did you mean 'seed'\?"),
])
def test_a_bad_record_is_refused_in_one_line(change, message, tmp_path):
    data = scenario_data(dataclasses.replace(load_scenario("maze"), layout=RECORD))
    data["generated"].update(change)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ScenarioError, match=message) as error:
        load_scenario(path)
    assert str(error.value).startswith(str(path)) and "\n" not in str(error.value)


def test_a_record_missing_a_key_is_refused(tmp_path):
    data = scenario_data(dataclasses.replace(load_scenario("maze"), layout=RECORD))
    del data["generated"]["draw"]
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ScenarioError, match=r"generated.draw: missing required key"):
        load_scenario(path)
