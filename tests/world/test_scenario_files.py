"""Any bytes in a scenario file give a Scenario or one line naming the file and the reason."""

import math
from importlib import resources

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from evofql.world.scenario import BUILTIN_NAMES, Scenario, ScenarioError, load_scenario
from tree_mutations import mutate, nodes_of

SHIPPED = {name: resources.files("evofql.world.scenarios").joinpath(f"{name}.yaml").read_text()
           for name in BUILTIN_NAMES}
FUZZ = settings(max_examples=60, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])


def load_bytes(tmp_path, data: bytes) -> Scenario:
    path = tmp_path / "fuzz.yaml"
    path.write_bytes(data)
    return load_scenario(path)


def assert_one_line_naming(error: ScenarioError, path) -> None:
    message = str(error)
    assert message.startswith(str(path)), message
    assert "\n" not in message


@pytest.mark.parametrize(("data", "reason"), [
    (b"\x00\x97\xff binary", r"not UTF-8 text \(byte 0x97 at position 1\)"),
    ("start: {x: 1.0, y: caf\u00e9}".encode("latin-1"), r"not UTF-8 text \(byte 0xe9"),
    (b"start: {x: 0, y: 0\nwalls: [", r"not valid YAML at line \d+, column \d+"),
    (b"", r"expected a mapping at the top level, got NoneType"),
    (b"- just\n- a list\n", r"expected a mapping at the top level, got list"),
    (b"start: {x: .nan, y: 0}\ntarget: {x: 1, y: 1}\nwalls: [{from: [0, 0], to: [1, 0]}]",
     r"start.x: must be finite, got nan"),
    (b"start: {x: 0, y: -.inf}\ntarget: {x: 1, y: 1}\nwalls: [{from: [0, 0], to: [1, 0]}]",
     r"start.y: must be finite, got -inf"),
    (b"start: {x: 0, y: 0}\ntarget: {x: 1" + b"0" * 400 + b", y: 1}\nwalls: [{from: [0, 0], "
     b"to: [1, 0]}]", r"target.x: must be at most 100000 in size, got 1000"),
    (b"start: {x: 0, y: 0}\ntarget: {x: 1, y: 1}\nwalls: [{arc: {center: [0, 0], radius: 1, "
     b"start_deg: 0, end_deg: 90, pieces: 100000000}}]",
     r"walls\[0\].arc.pieces: expected an integer from 1 to 1000"),
    (b"start: {x: 0, y: 0}\ntarget: {x: 1, y: 1}\nwalls: {from: [0, 0], to: [1, 0]}",
     r"walls: expected a non-empty list of walls"),
    (b"name: ../../elsewhere\nstart: {x: 0, y: 0}\ntarget: {x: 1, y: 1}\nwalls: [{from: [0, 0],"
     b" to: [1, 0]}]", r"name: expected a non-empty printable string without /"),
    (b"? !!python/tuple [a, b]\n: 1\n", r"not valid YAML"),
])
def test_bad_bytes_give_one_line_naming_the_file_and_the_reason(tmp_path, data, reason):
    with pytest.raises(ScenarioError, match=reason) as error:
        load_bytes(tmp_path, data)
    assert_one_line_naming(error.value, tmp_path / "fuzz.yaml")


def test_yaml_is_read_with_the_safe_loader(tmp_path):
    # The full loader would run this; the safe loader refuses the tag.
    marker = tmp_path / "ran"
    data = f"!!python/object/apply:os.system ['touch {marker}']\n".encode()
    with pytest.raises(ScenarioError, match=r"not valid YAML .*python/object/apply"):
        load_bytes(tmp_path, data)
    assert not marker.exists()


def test_a_directory_and_a_missing_file(tmp_path):
    with pytest.raises(ScenarioError, match="is a directory, not a scenario file") as error:
        load_scenario(tmp_path)
    assert_one_line_naming(error.value, tmp_path)
    missing = tmp_path / "nothing.yaml"
    with pytest.raises(ScenarioError, match="no such scenario file") as error:
        load_scenario(missing)
    assert_one_line_naming(error.value, missing)


def test_deep_nesting_is_refused_not_crashed(tmp_path):
    with pytest.raises(ScenarioError):
        load_bytes(tmp_path, b"[" * 100_000)


@FUZZ
@given(data=st.binary(max_size=400))
def test_random_bytes_give_a_scenario_or_a_scenario_error(tmp_path, data):
    try:
        load_bytes(tmp_path, data)
    except ScenarioError as error:
        assert_one_line_naming(error, tmp_path / "fuzz.yaml")


ODD_VALUES = st.sampled_from([
    None, True, 0, -1, 1e308, -1e308, 10**400, math.nan, math.inf, -math.inf, "", "x",
    [], [1], [1, 2, 3], ["a", "b"], {}, {"x": 1}, 0.0, 1e-300,
])


@FUZZ
@given(name=st.sampled_from(BUILTIN_NAMES), choice=st.integers(min_value=0),
       action=st.sampled_from(["drop", "replace", "duplicate"]), value=ODD_VALUES)
def test_mutated_shipped_files_give_a_scenario_or_a_scenario_error(tmp_path, name, choice,
                                                                    action, value):
    tree = yaml.safe_load(SHIPPED[name])
    nodes = list(nodes_of(tree))
    path, _ = nodes[choice % len(nodes)]
    mutated = mutate(tree, path, action, value)
    try:
        text = yaml.safe_dump(mutated, allow_unicode=True)
    except (yaml.YAMLError, OverflowError, ValueError):
        return
    try:
        load_bytes(tmp_path, text.encode())
    except ScenarioError as error:
        assert_one_line_naming(error, tmp_path / "fuzz.yaml")


@FUZZ
@given(name=st.sampled_from(BUILTIN_NAMES), cut=st.floats(min_value=0, max_value=1),
       line=st.integers(min_value=0), edit=st.sampled_from(["truncate", "drop", "repeat"]))
def test_cut_and_edited_shipped_files_give_a_scenario_or_a_scenario_error(tmp_path, name, cut,
                                                                           line, edit):
    text = SHIPPED[name]
    lines = text.splitlines(keepends=True)
    index = line % len(lines)
    if edit == "truncate":
        edited = text[:int(cut * len(text))]
    elif edit == "drop":
        edited = "".join(lines[:index] + lines[index + 1:])
    else:  # a repeated line: a duplicate key or a duplicate wall
        edited = "".join(lines[:index + 1] + lines[index:])
    try:
        load_bytes(tmp_path, edited.encode())
    except ScenarioError as error:
        assert_one_line_naming(error, tmp_path / "fuzz.yaml")
