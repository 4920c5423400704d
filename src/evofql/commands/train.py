"""``evofql train``: one training run of the evolutionary FQL controller.

Example::

    evofql train --scenario curve --reward r1 --evo --seed 0 --attempts 50 --out runs/curve

Ctrl-C or a kill leaves the checkpoint of the last finished attempt; the same command with
``--resume`` continues the run and ends with the same results as one that never stopped. A
write that fails (a full disk) stops the run with one line; the checkpoint before it is
intact, and ``--resume`` continues from it.

Every setting of the run has a flag, generated from the settings dataclasses
(:mod:`evofql.commands.settings_flags`): ``--fql.learning-rate``, ``--r1.progress-gain``,
``--ppo.n-steps`` ... (``evofql train --help`` lists them with their defaults per preset),
the older short spellings (``--learning-rate``, ``--flow``, ``--fov`` ...) as aliases.
``--config FILE`` (YAML or JSON, nested as a run's ``config.json``) and ``--set KEY=VALUE``
give settings too; the preset < ``--config`` < ``--set`` < the flags. Every value is read
through :func:`evofql.training.settings_loader.settings_from_dict`, which names the key of a
bad one.
"""

from __future__ import annotations

import dataclasses
import functools
import sys
from pathlib import Path
from typing import Any, Literal

from evofql.commands.settings_flags import (
    Setting,
    add_config_arguments,
    add_settings_flags,
    flat_keys,
    flattened,
    leaf_settings,
    merged,
    overrides_from_args,
    source_of,
)
from evofql.learners.preset_names import DEFAULT_PRESET, PRESETS
from evofql.sim.factory import add_backend_arguments
from evofql.training.settings_loader import SettingsError, settings_from_dict


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "train", help="train the FQL controller in a scenario",
        usage="%(prog)s --out DIR [--config FILE] [--set KEY=VALUE ...] [--SETTING VALUE ...]")
    add_train_arguments(parser)
    parser.add_argument("--out", type=Path, required=True, help="run directory")
    parser.add_argument("--resume", action="store_true",
                        help="continue the run in --out from its checkpoint")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--live", type=Path, default=None, metavar="DIR",
                        help="keep DIR/live.png a picture of the current attempt")
    parser.add_argument("--live-every", type=float, default=5.0, metavar="SECONDS",
                        help="refresh --live's picture at most this often (default: 5)")
    parser.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                        help="with --actors above 1: the actors live on this Dask "
                             "scheduler's workers (start them with --nthreads 1), not in "
                             "local processes")
    parser.add_argument("--env-of", type=Path, default=None, metavar="RUN",
                        help="with --learner ppo: PPO on the same terms as the run in RUN "
                             "(its config.json): its environment, perception, preset, seed "
                             "and safety routine, under --config, --set and the flags; the "
                             "budget stays this command's (--num-steps, --attempts)")
    parser.add_argument("--steps-times", type=float, default=None, metavar="K",
                        help="with --env-of: a budget of K times the control steps of the "
                             "finished run in RUN (its attempts.csv), as --num-steps; e.g. 1 "
                             "and 10 for PPO at equal and at 10x a navigator's experience")
    add_backend_arguments(parser, connection=False)
    parser.set_defaults(run=run, backend=None)  # None: the --config's, --set's or preset's


@dataclasses.dataclass(frozen=True)
class LearnerChoice:
    """The learner (PPO needs: pip install 'evofql[rl]')."""

    learner: Literal["fql", "ppo"] = "fql"
    """"fql": the paper's evolutionary FQL; "ppo": Stable-Baselines3 PPO, with the same
    attempts, reward and files."""


FLAG_ALIASES = {
    "num_attempts": ("--attempts",), "time_limit_s": ("--time-limit",),
    "camera_fov_deg": ("--fov",), "safety_distance_m": ("--safety-distance",),
    "fql.learning_rate": ("--learning-rate",), "fql.discount": ("--discount",),
    "fql.exploration": ("--exploration",), "r1.d_max_cap": ("--d-max-cap",),
    "r1.progress_gain": ("--progress-gain",), "evolution.enabled": ("--evo",),
    "evolution.patience": ("--patience",), "perception.flow_method": ("--flow",),
    "perception.densities": ("--densities",), "perception.ego_motion": ("--ego-motion",),
    "perception.num_regions": ("--regions",), "observation": ("--ppo-observation",),
    "ppo.reward_scale": ("--ppo-reward-scale",), "ppo.recurrent": ("--ppo-recurrent",),
    "coppeliasim.host": ("--host",), "coppeliasim.port": ("--port",),
    "coppeliasim.timeout_s": ("--coppeliasim-timeout",),
    "coppeliasim.scene": ("--coppeliasim-scene",),
}
"""The spellings of the flags from before they were generated (README, docs), by key."""
EXTERNAL_FLAGS = {"backend": "backend"}
"""Settings whose flag another module adds (:func:`~evofql.sim.factory.add_backend_arguments`'s
``--backend``), by dest."""
PPO_ONLY = ("observation", "image_size", "ppo", "num_steps")
"""The settings of :class:`~evofql.learners.ppo.config.PPOConfig` that a FQL run has not."""


def train_settings() -> list[Setting]:
    """Every leaf setting that ``evofql train`` takes: :class:`TrainConfig`'s, PPO's own and
    the learner (:class:`LearnerChoice`)."""
    from evofql.learners.fql.config import TrainConfig
    from evofql.learners.ppo.config import PPOConfig
    settings = [*leaf_settings(LearnerChoice), *leaf_settings(TrainConfig)]
    return settings + [s for s in leaf_settings(PPOConfig) if s.key.split(".")[0] in PPO_ONLY]


def preset_defaults() -> dict[str, dict[str, Any]]:
    """Each preset's value of every setting of :func:`train_settings`, by dotted key."""
    from evofql.learners.fql.presets import preset_config
    from evofql.learners.ppo.config import PPOConfig
    ppo = {key: value for key, value in flattened(PPOConfig().to_dict()).items()
           if key.split(".")[0] in PPO_ONLY}
    return {name: {**flattened(dataclasses.asdict(preset_config(name))), "preset": DEFAULT_PRESET,
                   "learner": LearnerChoice().learner, **ppo} for name in PRESETS}


def add_train_arguments(parser) -> None:
    """The flags that make a :class:`~evofql.learners.fql.config.TrainConfig` (and a PPO
    run's :class:`~evofql.learners.ppo.config.PPOConfig`): one per setting, and
    ``--config`` and ``--set``."""
    from evofql.environment.settings import REWARDS, EnvSettings
    from evofql.learners.fql.config import TrainConfig
    from evofql.learners.ppo.config import OBSERVATIONS, PPOConfig, PPOSettings
    add_settings_flags(
        parser, [s for s in train_settings() if s.key not in EXTERNAL_FLAGS],
        defaults=preset_defaults, aliases=FLAG_ALIASES,
        choices={"reward": REWARDS, "preset": PRESETS, "observation": OBSERVATIONS},
        convert={"r1.d_max_cap": lambda cap: None if isinstance(cap, float) and cap <= 0
                 else cap,
                 "init_qtable": lambda path: str(Path(path)) if isinstance(path, str) else path},
        notes={"r1.d_max_cap": "On the command line 0 is none too.",
               "observation": "'features': the flow densities and the central sonars (MLP); "
                              "'image': the gray camera frame at image_size² (CNN).",
               "preset": "The run starts from this preset's settings: 'paper' Table II as "
                         "written; 'tuned' d_max capped at 1 m and the progress term x500 "
                         "(docs/design.md); 'evofql' our navigator (docs/navigator.md)."},
        titles={LearnerChoice: "the learner (PPO needs: pip install 'evofql[rl]')",
                EnvSettings: "the environment (every learner's; defaults: the preset's, "
                             "each preset's listed where they differ)",
                TrainConfig: "the run (defaults: the preset's; evofql train --help lists "
                             "each preset's where they differ)",
                PPOConfig: "PPO's input (--learner ppo)",
                PPOSettings: "ppo: Stable-Baselines3 PPO's hyperparameters (--learner ppo)"})
    add_config_arguments(parser)


def train_configs(args):
    """``(learner, config, ppo_config)`` that the flags, ``--config`` and ``--set`` describe:
    the learner ("fql" or "ppo"), the :class:`~evofql.learners.fql.config.TrainConfig` and,
    for PPO, the :class:`~evofql.learners.ppo.config.PPOConfig` (None for FQL);
    :class:`~evofql.training.settings_loader.SettingsError` naming the key of a bad setting
    (and the file, for one from ``--config``)."""
    overrides, sources = overrides_from_args(args, train_settings(), EXTERNAL_FLAGS)
    if getattr(args, "env_of", None) is not None:
        overrides, sources = _under_the_run(args.env_of, overrides, sources)
        if args.steps_times is not None:
            if "num_steps" in overrides:
                raise SettingsError("--steps-times sets the step budget from --env-of's run: "
                                    "give it or --num-steps, not both", "num_steps")
            overrides["num_steps"] = _run_steps(args.env_of, args.steps_times)
    elif getattr(args, "steps_times", None) is not None:
        raise SettingsError("--steps-times counts the steps of --env-of's run: give --env-of")
    try:
        return _configs(overrides)
    except SettingsError as error:
        source = source_of(error.key, sources)
        if source is not None and source != "flag":
            raise SettingsError(f"{source}: {error}", error.key) from None
        raise


def _under_the_run(run: Path, overrides: dict[str, Any], sources: dict[str, str]
                   ) -> tuple[dict[str, Any], dict[str, str]]:
    """``overrides`` over the settings a PPO run shares with the run in ``run``
    (:func:`~evofql.learners.ppo.config.settings_shared_with`), and where each came from."""
    import json

    from evofql.learners.ppo.config import settings_shared_with
    from evofql.training.run_dir import PROVENANCE_KEY
    if overrides.get("learner", LearnerChoice().learner) != "ppo":
        raise SettingsError("--env-of gives a PPO run another run's environment: use it with "
                            "--learner ppo (a FQL run takes a run's settings with --config "
                            "RUN/config.json)")
    path = run / "config.json" if run.is_dir() else run
    try:
        document = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as error:
        raise SettingsError(f"--env-of {run}: no readable config.json of a run ({error})"
                            ) from None
    if not isinstance(document, dict):
        raise SettingsError(f"--env-of {run}: {path} is not a run's config.json")
    document.pop(PROVENANCE_KEY, None)
    try:
        shared = settings_shared_with(document)
    except SettingsError as error:
        raise SettingsError(f"--env-of {path}: {error}", error.key) from None
    return merged(shared, overrides), {**dict.fromkeys(flat_keys(shared), str(path)), **sources}


def _run_steps(run: Path, times: float) -> int:
    """``times`` the control steps of the finished run in ``run`` (the sum of its
    ``attempts.csv``'s ``num_steps``), rounded; a one-line error for an unfinished run."""
    from evofql.training.run_dir import RunDir

    directory = RunDir(run if run.is_dir() else run.parent)
    if not times > 0:
        raise SettingsError(f"--steps-times must be > 0, got {times:g}")
    if not directory.is_finished():
        raise SettingsError(f"--steps-times: {directory.path} is not a finished run (its steps "
                            "are not final)")
    return max(1, round(times * sum(int(row["num_steps"]) for row in directory.read_attempts())))


def _configs(overrides: dict[str, Any]):
    from evofql.learners.fql.config import TrainConfig
    from evofql.learners.fql.presets import preset_config
    from evofql.learners.ppo.config import ENV_FIELDS, PPOConfig
    overrides = dict(overrides)
    learner = settings_from_dict(LearnerChoice, {key: overrides.pop(key) for key in ("learner",)
                                                 if key in overrides}).learner
    ppo_own = {key: overrides.pop(key) for key in PPO_ONLY if key in overrides}
    preset = overrides.get("preset", DEFAULT_PRESET)
    if preset not in PRESETS:
        raise SettingsError(f"preset: expected one of {', '.join(PRESETS)}, got {preset!r}",
                            "preset")
    base = preset_config(preset)
    # actor_updates said outright, so that --actors alone means today's default, not the
    # "sum" that a config with actors and without actor_updates means (TrainConfig.from_dict)
    config = TrainConfig.from_dict(merged({**base.to_dict(), "actor_updates": base.actor_updates},
                                          overrides))
    if learner == "fql":
        if ppo_own:
            keys = list(flat_keys(ppo_own))
            raise SettingsError(f"{', '.join(keys)}: only for --learner ppo",
                                keys[0] if len(keys) == 1 else None)
        return learner, config, None
    safety = {key: overrides.pop(key) for key in PPO_SAFETY if key in overrides}
    fql_only = [key for key in flat_keys(overrides) if key in FQL_ONLY or (
        key.split(".")[0] in FQL_ONLY and key not in ALSO_FOR_PPO)]
    if fql_only:
        raise SettingsError(f"{', '.join(fql_only)}: not for --learner ppo (FQL settings)",
                            fql_only[0] if len(fql_only) == 1 else None)
    environment = config.to_dict()
    ppo_config = PPOConfig.from_dict({**{name: environment[name] for name in ENV_FIELDS
                                         if name in environment}, **ppo_own, **safety})
    return learner, config, ppo_config


def config_from_args(args):
    """The :class:`~evofql.learners.fql.config.TrainConfig` that the flags describe
    (:func:`train_configs`)."""
    return train_configs(args)[1]


def report_finished_run(scenario, out: Path, summary, *, learned: str, files: str) -> None:
    """Draw a finished run's figures and print its summary and where its files are
    (``learned``: what the learner did, e.g. children bred; ``files``: its own files);
    ``scenario`` None for a run that draws its layouts (no map of its paths)."""
    from evofql.visualisation.run_figures import plot_learning_curve, plot_trajectories
    figures = [plot_learning_curve(out, out / "learning-curve.png")]
    if scenario is not None:  # a run that draws its layouts has no one map to draw on
        figures.insert(0, plot_trajectories(scenario, out, out / "trajectories.png"))
    first = summary.first_success if summary.first_success is not None else "none"
    print(f"{summary.num_attempts} attempts: {summary.num_successes} successes, first "
          f"success at attempt {first}, closest approach {summary.best_distance_m:.2f} m, "
          f"SPL {summary.spl:.2f} (shortest path {summary.shortest_path_m:.2f} m), {learned}")
    print(f"results in {out}: attempts.csv, summary.json, {files}, trajectories/, "
          f"config.json; figures: {', '.join(str(f) for f in figures)}")


def open_run(make_run, backend):
    """``make_run()``, the training run on ``backend``; a directory or checkpoint it refuses
    releases the simulator before the error goes on."""
    try:
        return make_run()
    except BaseException:
        backend.close()
        raise


def run_attempts(training, label: str, args, watchers=()):
    """Do ``training``'s remaining attempts with a progress bar (and ``watchers``); return its
    summary, or the exit status when the run stopped: 130 interrupted (Ctrl-C), 2 a write
    failed. Either way the last checkpoint is intact and ``--resume`` continues."""
    from evofql.training.attempt_progress import attempt_progress
    if training.step_budget is not None:  # the bar counts attempts, up to their cap
        label += f", until {training.step_budget} steps"
    try:
        with attempt_progress(label, training.config.num_attempts, training.rows,
                              disable=args.quiet) as progress:
            return training.run([progress, *watchers])
    except KeyboardInterrupt:
        print(f"\nstopped after attempt {training.num_attempts_done}; the checkpoint is in "
              f"{args.out}; continue with the same command and --resume")
        return 130
    except OSError as error:  # a write that failed, e.g. a full disk (files.write_atomic)
        print(f"evofql: error: {error.strerror or error}; the last checkpoint is intact: free "
              "some space, then continue with the same command and --resume", file=sys.stderr)
        return 2
    finally:
        for watcher in watchers:
            watcher.close()


def run(args) -> int:
    learner, config, ppo_config = train_configs(args)
    if args.scheduler is not None and (learner == "ppo" or config.actors < 2):
        raise SettingsError("--scheduler places the actors of --actors N (N above 1) on a "
                            "Dask cluster; a one-robot run has none")
    if learner == "ppo":
        from evofql.learners.ppo.run import PPOTrainingRun
        return _train(args, ppo_config, PPOTrainingRun, kind=ppo_config.learner_name,
                      learned=lambda training, _: f"{training.agent.num_updates} PPO updates",
                      files="ppo-model.zip", final="model")
    from evofql.learners.fql.run import TrainingRun
    run_class = TrainingRun
    if config.actors > 1:
        from evofql.learners.fql.actors import ActorsTrainingRun
        if args.live is not None:
            raise SettingsError("--live follows one robot's steps; it is not offered with "
                                "--actors above 1")
        if config.backend != "mujoco":
            raise SettingsError(f"--actors above 1 needs the embedded simulator (each actor "
                                f"builds its own), not backend {config.backend!r}")
        if config.actor_updates == "lockstep":
            from evofql.learners.fql.lockstep import LockstepTrainingRun
            if args.scheduler is not None:
                raise SettingsError("--actor-updates lockstep runs its actors on this "
                                    "machine (a message each step); --scheduler places "
                                    "the rounds' actors only")
            run_class = LockstepTrainingRun
        else:
            run_class = functools.partial(ActorsTrainingRun, scheduler=args.scheduler)
    return _train(args, config, run_class,
                  kind="evo" if config.evolution.enabled else "non-evo",
                  learned=lambda _, summary: f"{summary.num_children_bred} children bred",
                  files="evolution.csv, qtable.json", final="table", live=True)


def _train(args, config, run_class, *, kind: str, learned, files: str, final: str,
           live: bool = False) -> int:
    """Do the run of ``run_class`` (a FQL or a PPO run) with ``config`` in ``args.out``: its
    progress (and, with ``live``, ``--live``'s picture), then its figures and summary;
    ``learned(training, summary)`` says what the learner did, ``files`` names its own files
    and ``final`` what ``evofql evaluate`` freezes."""
    from evofql.environment.settings import EnvSettings
    from evofql.sim.factory import make_backend
    scenario = EnvSettings.of(config).load_scenario()
    backend = make_backend(config.backend, scenario, coppeliasim=config.coppeliasim,
                           camera_fov_deg=config.camera_fov_deg)
    training = open_run(lambda: run_class(config, args.out, resume=args.resume,
                                          backend=backend), backend)
    place = (scenario.name if config.layouts is None
             else f"layouts {config.layouts} ({config.split})")
    label = f"{place} {config.reward} {kind} {config.preset} seed {config.seed}"
    watchers = []
    if live and args.live is not None:
        from evofql.visualisation.live import LiveView
        watchers.append(LiveView(training.agent, config, args.live,
                                 interval_s=args.live_every, caption=label))
    summary = run_attempts(training, label, args, watchers)
    if isinstance(summary, int):
        return summary
    report_finished_run(scenario if config.layouts is None else None, args.out, summary,
                        learned=learned(training, summary),
                        files=files if config.layouts is None else f"{files}, layouts.csv")
    print(f"evaluate the final {final} greedily with: evofql evaluate {args.out}")
    return 0


FQL_ONLY = ("init_qtable", "fql", "evolution")
"""Settings (and sections) that a PPO run cannot honour: the FQL method's."""
PPO_SAFETY = ("safety_distance_m", "safety_ring_m")
"""The sonar safety routine: a PPO run has it only where given (``--safety-distance``),
never from the preset, whose routine is the FQL method's."""
ALSO_FOR_PPO = ("evolution.enabled",)
"""Settings of :data:`FQL_ONLY`'s sections that ``--learner ppo`` takes and ignores
(``--no-evo``, as before the flags were generated)."""
