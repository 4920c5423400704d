"""``evofql train``'s flags, generated from the settings dataclasses, ``--config`` and ``--set``:
every setting reaches the run's config by each, in the stated precedence, with the old flags'
meaning kept, and a bad one is reported in one line naming its key."""

import dataclasses
import json
import re
import types
import typing
from pathlib import Path

import pytest

from evofql.cli import build_parser, main
from evofql.commands import settings_flags
from evofql.commands.train import config_from_args, train_configs
from evofql.control.evolution import EvolutionSettings
from evofql.environment.rewards import R1Settings
from evofql.learners import preset_names
from evofql.learners.fql import config as fql_config
from evofql.learners.fql.config import TrainConfig
from evofql.learners.fql.presets import preset_config
from evofql.learners.ppo.config import ENV_FIELDS, PPOConfig, PPOSettings
from evofql.training.settings_loader import SettingsError

PARSER = build_parser()


def parse(*flags):
    return PARSER.parse_args(["train", *flags, "--out", "x"])


def flat(tree, prefix=""):
    out = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            out.update(flat(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


def leaves(cls, prefix=""):
    """(dotted key, annotation) of every leaf setting, walked here independently of the
    generator."""
    hints = typing.get_type_hints(cls)
    for field in dataclasses.fields(cls):
        hint = hints[field.name]
        if dataclasses.is_dataclass(hint):
            yield from leaves(hint, f"{prefix}{field.name}.")
        else:
            yield f"{prefix}{field.name}", hint


TRAIN_KEYS = [key for key, _ in leaves(TrainConfig) if key != "preset"]
PPO_KEYS = [key for key, _ in leaves(PPOConfig) if key not in ("preset", "learner")]
ANNOTATIONS = {**dict(leaves(TrainConfig)), **dict(leaves(PPOConfig))}
SPECIAL_VALUES = {"scenario": "maze", "reward": "r0", "backend": "coppeliasim",
                  "init_qtable": "q.json", "observation": "image", "time_limit_s": 30.0,
                  "safety_distance_m": 0.25, "perception.tol": 0.01, "r1.d_max_cap": 2.0,
                  "ppo.n_steps": 1024, "ppo.batch_size": 128, "evolution.low": 0.9,
                  "evolution.high": 1.1, "layouts": "maze,rooms", "perception.bearing_sets": 3,
                  "perception.sonar_sets": 3,
                  "coppeliasim.host": "10.0.0.7", "controller_actions": 3, "num_steps": 5000}
"""A valid value other than the default, where the rule of :func:`other_value` gives none."""
BASE_FLAGS = {"perception.warm_start": ["--perception.flow-method", "pyramid"],
              "split": ["--layouts", "corridor"],
              "perception.bearing_span_deg": ["--perception.bearing-sets", "3"],
              "perception.stall_margin_m": ["--perception.stall-window-s", "5"],
              **{f"perception.sonar_{name}_m": ["--perception.sonar-sets", "3"]
                 for name in ("near", "far")},
              "safety_ring_m": ["--safety-distance", "0.3"],
              "controller_actions": ["--safety-distance", "0.3"],
              **{f"coppeliasim.{name}": ["--backend", "coppeliasim"]
                 for name in ("host", "port", "timeout_s", "scene")}}
"""Flags that a setting needs beside it (warm_start does not go with the ego flow, a split
with no layouts, a bearing span with no bearing sets, sonar distances with no sonar sets, a
ring or a4 left to a safety routine that is off, how to reach CoppeliaSim with no
CoppeliaSim)."""


def other_value(key, default):
    if key in SPECIAL_VALUES:
        return SPECIAL_VALUES[key]
    annotation = ANNOTATIONS[key]
    options = (typing.get_args(annotation)
               if typing.get_origin(annotation) in (typing.Union, types.UnionType)
               else (annotation,))
    choices = [value for option in options if typing.get_origin(option) is typing.Literal
               for value in typing.get_args(option)]
    if choices:
        return next(choice for choice in choices if choice != default)
    if isinstance(default, bool):
        return not default
    if isinstance(default, int):
        return default + 1
    return default / 2 if default else 0.5


def flag_of(key):
    return "--" + key.replace("_", "-")


def nested(key, value):
    *sections, name = key.split(".")
    tree = {name: value}
    for section in reversed(sections):
        tree = {section: tree}
    return tree


def given_by(way, key, value, tmp_path):
    if way == "flag":
        if isinstance(value, bool):
            return [flag_of(key) if value else "--no-" + flag_of(key)[2:]]
        return [flag_of(key), "none" if value is None else str(value)]
    if way == "set":
        return ["--set", f"{key}={json.dumps(value)}"]
    path = tmp_path / "settings.yaml"
    path.write_text(json.dumps(nested(key, value)))
    return ["--config", str(path)]


def test_every_setting_has_a_flag_named_by_its_key():
    help_text = PARSER._subparsers._group_actions[0].choices["train"].format_help()
    flags = set(re.findall(r"--[\w.-]+", help_text))
    for key in {*TRAIN_KEYS, *PPO_KEYS, "preset"}:
        assert flag_of(key) in flags, key
    # the spellings from before the flags were generated
    assert {"--scenario", "--reward", "--preset", "--evo", "--no-evo", "--seed", "--attempts",
            "--time-limit", "--init-qtable", "--learning-rate", "--discount", "--exploration",
            "--d-max-cap", "--progress-gain", "--patience", "--flow", "--densities",
            "--ego-motion", "--regions", "--fov", "--safety-distance", "--learner",
            "--ppo-observation", "--ppo-reward-scale", "--config", "--set"} <= flags


@pytest.mark.parametrize("way", ["flag", "set", "config"])
@pytest.mark.parametrize("key", TRAIN_KEYS)
def test_each_train_setting_changes_exactly_its_field(key, way, tmp_path):
    base = BASE_FLAGS.get(key, [])
    before = flat(dataclasses.asdict(config_from_args(parse(*base))))
    value = other_value(key, before[key])
    given = given_by(way, key, value, tmp_path)
    after = flat(dataclasses.asdict(config_from_args(parse(*base, *given))))
    assert {k for k in after if after[k] != before[k]} == {key}
    assert after[key] == value


@pytest.mark.parametrize("way", ["flag", "set", "config"])
@pytest.mark.parametrize("key", PPO_KEYS)
def test_each_ppo_setting_changes_exactly_its_field(key, way, tmp_path):
    base = ["--learner", "ppo", *BASE_FLAGS.get(key, [])]
    before = flat(dataclasses.asdict(train_configs(parse(*base))[2]))
    value = other_value(key, before[key])
    learner, _, config = train_configs(parse(*base, *given_by(way, key, value, tmp_path)))
    after = flat(dataclasses.asdict(config))
    assert learner == "ppo"
    assert {k for k in after if after[k] != before[k]} == {key}
    assert after[key] == value


def test_the_help_shows_each_flags_default_per_preset_and_its_unit(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "2000")  # no wrapped lines
    with pytest.raises(SystemExit):
        main(["train", "--help"])
    blocks, flag = {}, None
    for line in capsys.readouterr().out.splitlines():
        if line.startswith("  -"):
            flag = line.split()[0].rstrip(",")
            blocks[flag] = line
        elif flag is not None and line.startswith("   "):
            blocks[flag] += " " + line.strip()
        else:
            flag = None
    presets = {name: flat(dataclasses.asdict(preset_config(name))) for name in preset_names.PRESETS}
    for key in TRAIN_KEYS:
        if key == "backend":  # add_backend_arguments's own flag, with its own help
            continue
        text = blocks[flag_of(key)]
        values = {name: column[key] for name, column in presets.items()}
        shown = {name: settings_flags.shown(value) for name, value in values.items()}
        if len(set(shown.values())) == 1:
            assert f"Default: {shown['tuned']}." in text, key
        else:
            listed = ", ".join(f"{name} {value}" for name, value in shown.items())
            assert f"Default: {listed}." in text, key
        name = key.rpartition(".")[2]
        if name.endswith(("_m", "_s", "_deg")) or key == "r1.d_max_cap":
            assert "Unit: " in text, key
    assert ("Default: paper none, tuned 1.0, evofql 1.0, paper-classic none."
            in blocks["--r1.d-max-cap"])
    assert "Unit: m." in blocks["--r1.d-max-cap"]
    assert "Unit: degrees." in blocks["--camera-fov-deg"]
    assert "Unit: rad/s." in blocks["--drive.forward-rad-s"]
    assert "Steps between updates" in blocks["--ppo.n-steps"]  # the attribute docstring
    assert "Default: 512." in blocks["--ppo.n-steps"]


@pytest.mark.parametrize(("flags", "expected"), [
    ([], preset_config("tuned")),
    (["--preset", "paper", "--scenario", "maze", "--reward", "r0", "--no-evo", "--seed", "7",
      "--attempts", "20", "--time-limit", "30"],
     dataclasses.replace(preset_config("paper", scenario="maze", reward="r0", seed=7,
                                       num_attempts=20, time_limit_s=30.0),
                         evolution=EvolutionSettings(enabled=False))),
    (["--d-max-cap", "0", "--progress-gain", "100", "--patience", "5"],
     dataclasses.replace(preset_config("tuned"),
                         r1=R1Settings(d_max_cap=None, progress_gain=100.0),
                         evolution=EvolutionSettings(patience=5))),
    (["--preset", "evofql", "--fov", "60", "--safety-distance", "0.2", "--learning-rate",
      "0.3", "--discount", "0.8", "--exploration", "0.05", "--d-max-cap", "2"],
     dataclasses.replace(
         preset_config("evofql", camera_fov_deg=60.0, safety_distance_m=0.2),
         fql=dataclasses.replace(preset_config("evofql").fql, learning_rate=0.3, discount=0.8,
                                 exploration=0.05),
         r1=dataclasses.replace(preset_config("evofql").r1, d_max_cap=2.0))),
    (["--flow", "classic", "--densities", "translational", "--ego-motion", "commanded",
      "--regions", "5", "--init-qtable", "./runs/a/qtable.json", "--backend", "coppeliasim"],
     dataclasses.replace(
         preset_config("tuned", init_qtable="runs/a/qtable.json", backend="coppeliasim"),
         perception=dataclasses.replace(preset_config("tuned").perception, flow_method="classic",
                                        densities="translational", ego_motion="commanded",
                                        num_regions=5))),
])
def test_the_old_flags_give_the_config_they_gave(flags, expected):
    config = config_from_args(parse(*flags))
    assert config == expected
    assert config.to_json() == expected.to_json()  # config.json byte for byte


@pytest.mark.parametrize(("flags", "expected"), [
    (["--learner", "ppo"], PPOConfig.from_train_config(preset_config("tuned"),
                                                       observation="features")),
    (["--learner", "ppo", "--ppo-observation", "image", "--ppo-reward-scale", "1e5",
      "--preset", "paper", "--scenario", "s-curve", "--no-evo"],
     PPOConfig.from_train_config(preset_config("paper", scenario="s-curve"), observation="image",
                                 ppo=PPOSettings(reward_scale=1e5))),
])
def test_the_old_ppo_flags_give_the_ppo_config_they_gave(flags, expected):
    learner, _, config = train_configs(parse(*flags))
    assert learner == "ppo" and config == expected
    assert json.dumps(config.to_dict(), sort_keys=True) == json.dumps(expected.to_dict(),
                                                                      sort_keys=True)


def test_the_preset_then_the_config_file_then_set_then_the_flags(tmp_path):
    path = tmp_path / "settings.yaml"
    path.write_text("preset: paper\nseed: 4\nfql:\n  learning_rate: 0.3\n  discount: 0.5\n")
    config = config_from_args(parse("--config", str(path)))
    assert (config.preset, config.seed, config.fql.learning_rate) == ("paper", 4, 0.3)
    assert config.r1 == R1Settings.paper()  # the file's preset is the base
    config = config_from_args(parse("--config", str(path), "--set", "seed=5",
                                    "--set", "fql.discount=0.6"))
    assert (config.seed, config.fql.learning_rate, config.fql.discount) == (5, 0.3, 0.6)
    config = config_from_args(parse("--config", str(path), "--set", "seed=5", "--seed", "6",
                                    "--set", "preset=evofql"))
    assert (config.seed, config.preset, config.fql.learning_rate) == (6, "evofql", 0.3)
    config = config_from_args(parse("--config", str(path), "--preset", "tuned"))
    assert config.r1 == R1Settings.tuned() and config.seed == 4


def test_set_reads_yaml_scalars_and_none():
    config = config_from_args(parse("--set", "r1.progress_gain=1e3", "--set",
                                    "time_limit_s=null", "--set", "safety_distance_m=none",
                                    "--set", "evolution.enabled=false", "--time-limit", "20"))
    assert config.r1.progress_gain == 1000.0 and config.safety_distance_m is None
    assert config.time_limit_s == 20.0 and not config.evolution.enabled
    assert config_from_args(parse("--r1.d-max-cap", "none")).r1.d_max_cap is None


def test_a_runs_config_json_gives_the_same_config(tmp_path):
    config = dataclasses.replace(preset_config("evofql", seed=3), fql=dataclasses.replace(
        preset_config("evofql").fql, exploration=0.2))
    path = tmp_path / "config.json"
    path.write_text(json.dumps({**config.to_dict(), "provenance": {"version": "0.1.0"}}))
    assert config_from_args(parse("--config", str(path))) == dataclasses.replace(
        config, backend="mujoco")


@pytest.mark.parametrize(("content", "flags", "message"), [
    ("fql:\n  learnig_rate: 0.3\n", [],
     "{path}: fql.learnig_rate: unknown setting (did you mean fql.learning_rate?)"),
    ("seeds: 3\n", [], "{path}: seeds: unknown setting (did you mean seed?)"),
    ("perception: {flow_method: fast}\n", [],
     "{path}: perception.flow_method: expected one of ego, pyramid, classic, got 'fast'"),
    ("fql: [1, 2\n", [], "{path}: not YAML:"),
    ("- 1\n", [], "{path}: expected a mapping of settings, got list"),
    ("", ["--set", "fql.learnig_rate=0.3"],
     "--set: fql.learnig_rate: unknown setting (did you mean fql.learning_rate?)"),
    ("", ["--set", "seed"], "--set 'seed': expected KEY=VALUE"),
    ("", ["--seed", "1.5"], "seed: expected an integer, got '1.5'"),
    ("", ["--fov", "200"], "camera_fov_deg: must be from 1 to 179, got 200"),
    ("", ["--flow", "fast"], "perception.flow_method: expected one of ego, pyramid, classic"),
    ("", ["--preset", "ours"],
     "preset: expected one of paper, tuned, evofql, paper-classic, got 'ours'"),
    ("", ["--learner", "svm"], "learner: expected one of fql, ppo, got 'svm'"),
    ("", ["--discount", "2"], "fql: discount must be in [0, 1], got 2.0"),
    ("", ["--ppo.n-steps", "1024"], "ppo.n_steps: only for --learner ppo"),
    ("", ["--learner", "ppo", "--ppo.n-steps", "100"],
     "ppo: PPO's n_steps (100) must be a multiple of its batch_size (64)"),
    ("", ["--learner", "ppo", "--learning-rate", "0.1", "--patience", "3"],
     "fql.learning_rate, evolution.patience: not for --learner ppo (FQL settings)"),
])
def test_bad_settings_fail_in_one_line_naming_the_key(content, flags, message, tmp_path,
                                                      capsys):
    path = tmp_path / "settings.yaml"
    path.write_text(content)
    out = tmp_path / "run"
    assert main(["train", "--config", str(path), *flags, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("evofql: error: " + message.format(path=path)), err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists()


def test_a_missing_config_file_fails_in_one_line(tmp_path, capsys):
    assert main(["train", "--config", str(tmp_path / "none.yaml"), "--out",
                 str(tmp_path / "run")]) == 2
    assert capsys.readouterr().err == (f"evofql: error: --config {tmp_path / 'none.yaml'}: "
                                       "No such file or directory\n")


def test_the_loader_raises_one_error_type_naming_the_key():
    with pytest.raises(SettingsError, match=r"^ppo\.n_stepz: unknown setting \(did you mean "
                                            r"ppo\.n_steps\?\)$") as caught:
        PPOConfig.from_dict({"ppo": {"n_stepz": 3}})
    assert caught.value.key == "ppo.n_stepz" and isinstance(caught.value, ValueError)
    with pytest.raises(SettingsError, match=r"^drive\.control_period_s: must be from"):
        PPOConfig.from_dict({"drive": {"control_period_s": 0.0}})
    with pytest.raises(SettingsError, match=r"^r1: d_max_cap must be > 0"):
        TrainConfig.from_dict({"r1": {"d_max_cap": -1.0}})
    with pytest.raises(SettingsError, match=r"^3: unknown setting"):
        TrainConfig.from_dict({3: 1})


def test_the_presets_are_named_once():
    from evofql.commands import train
    from evofql.experiments.jobs import PlanSettings
    assert train.PRESETS is fql_config.PRESETS is preset_names.PRESETS
    assert PlanSettings().presets is preset_names.REPRODUCED_PRESETS


def test_env_of_gives_ppo_a_runs_environment_under_the_flags(tmp_path):
    """``--env-of RUN``: PPO on the same terms as a navigator run, its environment,
    perception, preset, seed and safety routine, not its budget nor FQL's own settings; the
    flags still win."""
    navigator = dataclasses.replace(
        preset_config("evofql", layouts="corridor,maze", split="train", seed=7,
                      num_attempts=300, safety_ring_m=0.15, camera_fov_deg=80.0),
        fql=dataclasses.replace(preset_config("evofql").fql, exploration=0.2))
    run = tmp_path / "run"
    run.mkdir()
    (run / "config.json").write_text(json.dumps({**navigator.to_dict(),
                                                 "provenance": {"evofql": "0.1.0"}}))
    _, _, config = train_configs(parse("--learner", "ppo", "--env-of", str(run),
                                       "--num-steps", "3000000", "--attempts", "900"))
    shared = [name for name in ENV_FIELDS if name != "num_attempts"]
    assert {name: getattr(config, name) for name in shared} == {
        name: getattr(dataclasses.replace(navigator, backend="mujoco"), name) for name in shared}
    assert (config.safety_distance_m, config.safety_ring_m) == (
        navigator.safety_distance_m, navigator.safety_ring_m)
    assert (config.num_steps, config.num_attempts, config.seed) == (3_000_000, 900, 7)
    _, _, mine = train_configs(parse("--learner", "ppo", "--env-of", str(run / "config.json"),
                                     "--seed", "8", "--fov", "60"))
    assert (mine.seed, mine.camera_fov_deg, mine.layouts) == (8, 60.0, "corridor,maze")
    assert mine.num_attempts == PPOConfig().num_attempts  # the budget is never the run's


@pytest.mark.parametrize(("document", "flags", "message"), [
    (None, ["--learner", "ppo"], "--env-of {run}: no readable config.json of a run"),
    ("[1]", ["--learner", "ppo"], "--env-of {run}: {run}/config.json is not a run's"),
    ('{"seeds": 3}', ["--learner", "ppo"],
     "--env-of {run}/config.json: seeds: unknown setting"),
    ("{}", [], "--env-of gives a PPO run another run's environment: use it with "
               "--learner ppo"),
])
def test_env_of_fails_in_one_line(document, flags, message, tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    if document is not None:
        (run / "config.json").write_text(document)
    with pytest.raises(SettingsError) as caught:
        train_configs(parse(*flags, "--env-of", str(run)))
    assert str(caught.value).startswith(message.format(run=run)), caught.value
    assert "\n" not in str(caught.value)


def test_steps_times_budgets_a_multiple_of_the_run_s_steps(tmp_path):
    """``--env-of RUN --steps-times K``: PPO at K times a finished run's control steps."""
    run = Path(__file__).resolve().parents[2] / "results" / "navigator-round-2" / "runs" / \
        "layouts" / "full" / "seed-11"
    steps = sum(int(line.split(",")[2])
                for line in (run / "attempts.csv").read_text().splitlines()[1:])
    for times in (1, 10, 2.5):
        _, _, config = train_configs(parse("--learner", "ppo", "--env-of", str(run),
                                           "--steps-times", str(times)))
        assert config.num_steps == round(times * steps)
    with pytest.raises(SettingsError, match="give it or --num-steps, not both"):
        train_configs(parse("--learner", "ppo", "--env-of", str(run), "--steps-times", "1",
                            "--num-steps", "5"))
    with pytest.raises(SettingsError, match="give --env-of"):
        train_configs(parse("--learner", "ppo", "--steps-times", "1"))
    unfinished = tmp_path / "unfinished"
    unfinished.mkdir()
    (unfinished / "config.json").write_text((run / "config.json").read_text())
    with pytest.raises(SettingsError, match="is not a finished run"):
        train_configs(parse("--learner", "ppo", "--env-of", str(unfinished),
                            "--steps-times", "1"))
