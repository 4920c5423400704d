"""The three presets and the ingredients of the ``evofql`` preset."""

import dataclasses
import json

import pytest

from evofql.commands.train import PRESETS as TRAIN_PRESETS
from evofql.control.evolution import EvolutionSettings
from evofql.environment.rewards import R1Settings
from evofql.environment.rollout import Callback
from evofql.learners.fql.config import PRESETS, TrainConfig
from evofql.learners.fql.ingredients import (
    EVOFQL_INGREDIENTS,
    INGREDIENTS,
    ingredient,
    with_ingredients,
)
from evofql.learners.fql.presets import preset_config
from evofql.perception.pipeline import PerceptionSettings


def test_the_command_line_offers_every_preset():
    assert TRAIN_PRESETS == PRESETS == ("paper", "tuned", "evofql", "paper-classic")


def test_each_ingredient_changes_only_its_own_setting():
    paper = preset_config("paper")
    changed = {}
    for each in INGREDIENTS:
        after = each.apply(paper)
        changed[each.name] = {k for k, v in after.to_dict().items() if paper.to_dict()[k] != v}
    assert changed == {"tuned-reward": {"r1"}, "translational": {"perception"},
                       "regions-5": {"perception"}, "fov-90": {"camera_fov_deg"},
                       "safety": {"safety_distance_m"}, "success-patience": {"evolution"}}
    assert preset_config("paper") == paper  # the base is not modified


def test_the_ingredients_take_their_stated_values():
    config = with_ingredients(preset_config("paper"), [i.name for i in INGREDIENTS])
    assert config.r1 == R1Settings.tuned()
    assert config.perception == PerceptionSettings(densities="translational", num_regions=5)
    assert config.perception.num_rules == 32
    assert config.camera_fov_deg == 90.0
    assert config.safety_distance_m == 0.3
    assert config.evolution == EvolutionSettings(success_resets_patience=True)


def test_the_evofql_preset_is_paper_with_its_ingredients():
    evofql = preset_config("evofql")
    assert evofql.perception.num_regions == 3  # the ablation left regions-5 out
    assert evofql.camera_fov_deg == 90.0 and evofql.perception.densities == "translational"
    assert evofql.preset == "evofql"
    full = with_ingredients(preset_config("paper"), EVOFQL_INGREDIENTS)
    assert dataclasses.replace(full, preset="evofql") == evofql
    # it survives its own config.json
    assert TrainConfig.from_dict(evofql.to_dict()) == evofql


def test_overrides_replace_the_presets_values():
    config = preset_config("evofql", camera_fov_deg=60.0, seed=3)
    assert config.camera_fov_deg == 60.0 and config.seed == 3
    assert config.safety_distance_m == 0.3
    assert preset_config("tuned").r1 == R1Settings.tuned()
    assert preset_config("paper").r1 == R1Settings.paper()


def test_unknown_names_are_refused():
    with pytest.raises(ValueError, match="unknown ingredient 'wider'"):
        ingredient("wider")
    with pytest.raises(ValueError, match=r"unknown ingredients \['wider'\]"):
        with_ingredients(preset_config("paper"), ["wider"])
    with pytest.raises(ValueError, match="preset must be one of paper, tuned, evofql"):
        preset_config("ours")


def test_train_flags_keep_the_presets_values_unless_given():
    from evofql.cli import build_parser
    from evofql.commands.train import config_from_args

    parser = build_parser()
    config = config_from_args(parser.parse_args(["train", "--preset", "evofql", "--out", "x"]))
    assert config == dataclasses.replace(preset_config("evofql"), backend=config.backend)
    config = config_from_args(parser.parse_args(
        ["train", "--preset", "evofql", "--out", "x", "--fov", "60", "--safety-distance", "0.2"]))
    assert (config.camera_fov_deg, config.safety_distance_m) == (60.0, 0.2)
    config = config_from_args(parser.parse_args(["train", "--preset", "paper", "--out", "x"]))
    assert (config.camera_fov_deg, config.safety_distance_m) == (60.0, None)


class _Stop(Exception):
    pass


class _StopAfterOne(Callback):
    def on_attempt_end(self, result):
        if result.attempt == 1:
            raise _Stop


def _run_files(directory):
    return {p.relative_to(directory).as_posix(): p.read_bytes()
            for p in sorted(directory.rglob("*")) if p.is_file()}


def test_a_run_of_the_evofql_preset_is_bit_for_bit_reproducible(tmp_path, monkeypatch):
    from evofql.learners.fql.run import TrainingRun
    monkeypatch.setenv("MUJOCO_GL", "egl")
    config = preset_config("evofql", scenario="s-curve", num_attempts=3, seed=4,
                           time_limit_s=1.5)
    config = dataclasses.replace(config, evolution=dataclasses.replace(config.evolution,
                                                                       patience=1))
    TrainingRun(config, tmp_path / "a").run()
    TrainingRun(config, tmp_path / "b").run()
    with pytest.raises(_Stop):  # a third run, stopped after its first attempt and resumed
        TrainingRun(config, tmp_path / "c").run([_StopAfterOne()])
    TrainingRun(config, tmp_path / "c", resume=True).run()
    first = _run_files(tmp_path / "a")
    assert "trajectories/attempt-0003.csv" in first
    assert len(json.loads(first["qtable.json"])["q"]) == 8  # the paper's 3 regions
    assert first == _run_files(tmp_path / "b") == _run_files(tmp_path / "c")


def test_paper_classic_is_paper_with_the_paper_s_own_flow():
    paper, classic = preset_config("paper").to_dict(), preset_config("paper-classic").to_dict()
    differs = {k for k in paper if paper[k] != classic[k]}
    assert differs == {"preset", "perception"}
    assert classic["perception"] == {**paper["perception"], "flow_method": "classic"}
