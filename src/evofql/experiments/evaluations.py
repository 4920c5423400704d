"""Greedy evaluation of trained runs, one or many: what ``evofql evaluate RUN_DIR ...`` does.

Each run's final Q-table (or a PPO run's saved model) is driven greedily (no learning) in the
run's scenario, drive and camera, from the jittered starts of :mod:`evofql.evaluation.episodes`, and
its ``episodes.csv`` and ``evaluation.json`` are written into the run's ``evaluation/`` (or
another directory). With ``learning="online"`` a FQL table learns within each episode as in
training, still without exploration, from the trained table at every episode's start
(``evaluation-online/``): the paper's controller changes its table as it drives, and a table
that only succeeds while it learns is told apart from one that succeeds frozen. With
:attr:`EvaluationOptions.in_scenario` the run is evaluated in another scenario, with its own
perception, drive, camera, safety routine and time limit, into ``evaluation-<scenario name>/``
(:meth:`EvaluationOptions.folder_in`); its ``evaluation.json`` names the scenario evaluated
in (``scenario``) and the one trained in (``trained_scenario``). :func:`trained_agent`
builds the policy of a trained run, for these evaluations and for ``evofql benchmark``.
:func:`plan_evaluations` says what each run needs:

- a run without ``finished.json`` (still training, or stopped) is skipped, ``not finished``;
- a run whose ``evaluation.json`` was made with the same settings (episodes, seed, jitter,
  success rule, learning, scenario) is skipped, ``evaluated before`` (unless forced), so that a
  stopped command resumes;
- the others are evaluated by :func:`evaluate_runs`: one after another in this process, or
  with ``workers`` > 1 that many at a time, each in a fresh process of its own
  (:func:`~evofql.experiments.own_process.call_in_own_process`). An evaluation depends only
  on its run and :class:`EvaluationOptions` (every episode is seeded from the seed), so its
  files are the same, bit for bit, whatever the number of workers.

:func:`pool_evaluations` pools the evaluations of several runs: the success rate over runs
and how many reach the target in at least :data:`SUCCESS_CRITERION` of the episodes.
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import functools
import statistics
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from evofql.environment.rollout import Policy
from evofql.environment.settings import EnvSettings, make_env
from evofql.evaluation.episodes import (
    evaluate_policy,
    evaluation_scenario,
    read_summary,
    write_evaluation,
)
from evofql.experiments.own_process import JobProcessError, call_in_own_process
from evofql.learners.fql.agent import FQLAgent, OnlineGreedyAgent, agent_settings
from evofql.learners.fql.config import TrainConfig, read_train_config
from evofql.learners.ppo.config import PPOConfig, is_ppo_settings
from evofql.sim.factory import CoppeliaSimSettings, make_backend
from evofql.training.run_dir import RunDir
from evofql.world.scenario import StartJitter

SUCCESS_CRITERION = 0.8
"""The success rate a trained run's greedy evaluation should reach (the criterion of the
navigator's targets: the target in at least 80 % of the episodes, on the scenario trained)."""
LEARNING_MODES = ("frozen", "online")
"""How a trained FQL table is driven (:attr:`EvaluationOptions.learning`)."""
TO_DO, DONE, EVALUATED_BEFORE, NOT_FINISHED, FAILED = (
    "to do", "done", "evaluated before", "not finished", "failed")
"""What became of a run (:attr:`RunEvaluation.status`)."""


@dataclass(frozen=True)
class EvaluationOptions:
    """How runs are evaluated: the flags of ``evofql evaluate`` (plain data, so that they go
    as JSON to a process of its own)."""

    num_episodes: int = 20
    seed: int = 0
    jitter_xy_m: float | None = None
    """Starts within this radius; None: the scenario's ``start.jitter``, else the default
    (:func:`evofql.evaluation.episodes.evaluation_scenario`)."""
    jitter_yaw_deg: float | None = None
    success_rule: str | None = None
    """``"disc"``: an episode succeeds only inside the target disc, whatever the scenario's
    rule (the maze's is 10 % of the initial distance: the navigator's targets ask whether the disc
    itself is reached); None: the scenario's own rule."""
    learning: str = "frozen"
    """``"frozen"``: ε = 0 and no learning; ``"online"`` (FQL runs only): ε = 0, the table
    learning within each episode as in training and restored to the trained one at each
    episode's start (:class:`~evofql.learners.fql.agent.OnlineGreedyAgent`)."""
    in_scenario: str | None = None
    """The scenario a trained run is evaluated in (a shipped name or a file, as given), its
    other settings the run's; None: the run's own scenario."""
    backend: str = "mujoco"
    coppeliasim: CoppeliaSimSettings = dataclasses.field(default_factory=CoppeliaSimSettings)
    """How to reach CoppeliaSim, with backend "coppeliasim"."""

    def __post_init__(self) -> None:
        if isinstance(self.coppeliasim, dict):  # sent to a worker as plain data
            object.__setattr__(self, "coppeliasim", CoppeliaSimSettings(**self.coppeliasim))
        if self.num_episodes < 1:
            raise ValueError(f"the number of episodes must be >= 1, got {self.num_episodes}")
        if self.success_rule not in (None, "disc"):
            raise ValueError(f"the success rule must be the scenario's or 'disc', got "
                             f"{self.success_rule!r}")
        if self.learning not in LEARNING_MODES:
            raise ValueError(f"learning must be one of {', '.join(LEARNING_MODES)}, got "
                             f"{self.learning!r}")

    @property
    def folder(self) -> str:
        """The run's folder these options write into in its own scenario
        (:meth:`RunDir.evaluation_folder`)."""
        return RunDir.evaluation_folder(disc=self.success_rule == "disc",
                                        online=self.learning == "online")

    def folder_in(self, scenario_name: str) -> str:
        """The run's folder these options write into when the run is evaluated in the
        scenario named ``scenario_name``: :attr:`folder` in its own scenario, else
        ``evaluation-<name>`` (``evaluation-<name>-disc``, ``-online``, ``-online-disc``).

        Raises
        ------
        ValueError
            The folder would be one of the run's own (:attr:`RunDir.EVALUATION_FOLDERS`: a
            scenario named ``disc``, ``online`` or ``online-disc``).
        """
        if self.in_scenario is None:
            return self.folder
        named = self.folder.replace(RunDir.EVALUATION, f"{RunDir.EVALUATION}-{scenario_name}",
                                    1)
        if named in RunDir.EVALUATION_FOLDERS:
            raise ValueError(f"scenario {scenario_name!r}: its folder {named} is that of "
                             "another evaluation in the run's own scenario; give --out")
        return named

    def env_settings(self, config) -> EnvSettings:
        """The environment of the run whose settings are ``config`` in the scenario these
        options evaluate it in: the run's own, or :attr:`in_scenario` (without the layouts
        the run may have drawn from in training)."""
        settings = EnvSettings.of(config)
        if self.in_scenario is None:
            return settings
        return dataclasses.replace(settings, scenario=self.in_scenario, layouts=None)

    @classmethod
    def from_args(cls, args) -> EvaluationOptions:
        """The options that the parsed flags of ``evofql evaluate`` ask for."""
        return cls(num_episodes=args.episodes, seed=args.seed, jitter_xy_m=args.jitter_xy,
                   jitter_yaw_deg=args.jitter_yaw,
                   success_rule=None if args.success == "scenario" else args.success,
                   learning=args.learning,
                   in_scenario=args.scenario if args.run_dirs else None,
                   backend=args.backend,
                   coppeliasim=CoppeliaSimSettings.from_args(args))

    def scenario(self, scenario):
        """``scenario`` with the jitter these options ask for (the flags left out: the
        scenario's own, else the default) and their success rule."""
        import dataclasses

        if self.success_rule is not None:
            scenario = dataclasses.replace(scenario, success_rule=self.success_rule)
        if self.jitter_xy_m is None and self.jitter_yaw_deg is None:
            return evaluation_scenario(scenario)
        base = evaluation_scenario(scenario).jitter
        return evaluation_scenario(scenario, StartJitter(
            xy_m=base.xy_m if self.jitter_xy_m is None else self.jitter_xy_m,
            yaw_deg=base.yaw_deg if self.jitter_yaw_deg is None else self.jitter_yaw_deg))

    def make_backend(self, scenario, *, camera_fov_deg: float):

        return make_backend(self.backend, scenario, coppeliasim=self.coppeliasim,
                            camera_fov_deg=camera_fov_deg)

    def matches(self, document: dict[str, Any], scenario) -> bool:
        """Whether ``document`` (an ``evaluation.json``) was made with these episodes, seed,
        jitter, success rule and learning, in ``scenario`` (the one evaluated in, without the
        jitter; a document without ``success`` used the scenario's rule, one without
        ``learning`` a frozen table, one without ``trained_scenario`` the run's own
        scenario)."""
        evaluated = self.scenario(scenario)
        elsewhere = "trained_scenario" in document
        if self.in_scenario is None:
            same_place = not elsewhere
        else:
            same_place = elsewhere and document.get("scenario") == self.in_scenario
        return (same_place and document.get("num_episodes") == self.num_episodes
                and document.get("seed") == self.seed
                and document.get("jitter_xy_m") == evaluated.jitter.xy_m
                and document.get("jitter_yaw_deg") == evaluated.jitter.yaw_deg
                and document.get("success", "scenario") == (self.success_rule or "scenario")
                and document.get("learning", "frozen") == self.learning)


@dataclass(frozen=True)
class RunEvaluation:
    """One run of a batch and what became of it."""

    run_dir: Path
    out: Path
    """Where its evaluation is (or goes)."""
    status: str = TO_DO
    """:data:`TO_DO`, :data:`DONE`, :data:`EVALUATED_BEFORE`, :data:`NOT_FINISHED` or
    :data:`FAILED`."""
    document: dict[str, Any] | None = None
    """Its ``evaluation.json`` (done or evaluated before)."""
    error: str | None = None
    """Why it failed."""


def run_env_config(run: RunDir) -> TrainConfig:
    """The :class:`~evofql.learners.fql.config.TrainConfig` whose environment the run trained
    in (a PPO run's too).

    Raises
    ------
    ValueError
        The directory holds no run, or its config is damaged (one line naming the file).
    """
    settings = run.read_settings()
    if settings is None:
        raise ValueError(f"{run.path}: no config.json; is it the --out of 'evofql train'?")
    if is_ppo_settings(settings):
        return PPOConfig.from_dict(settings).env_config()
    return read_train_config(run)


def plan_evaluations(run_dirs: Sequence[Path], options: EvaluationOptions, *,
                     out: Path | None = None, force: bool = False) -> list[RunEvaluation]:
    """What each of ``run_dirs`` needs (:data:`TO_DO`, or skipped: :data:`NOT_FINISHED`,
    :data:`EVALUATED_BEFORE`); ``out`` replaces ``RUN_DIR/evaluation`` for a single run.

    Raises
    ------
    ValueError
        ``out`` with more than one run, a directory that holds no run, or a damaged config
        or ``evaluation.json`` (``force`` does not read the latter): one line, before
        anything is evaluated.
    """
    if out is not None and len(run_dirs) > 1:
        raise ValueError(f"--out takes a single RUN_DIR, got {len(run_dirs)}: each run's "
                         "evaluation goes into its own RUN_DIR/evaluation")
    planned = []
    for run_dir in dict.fromkeys(Path(r) for r in run_dirs):  # each once, in order
        run = RunDir(run_dir)
        scenario = options.env_settings(run_env_config(run)).load_scenario()
        if options.learning == "online" and is_ppo_settings(run.read_settings() or {}):
            raise ValueError(f"{run.path}: a PPO run; --learning online evaluates FQL "
                             "tables only")
        where = Path(out) if out is not None else run.file(options.folder_in(scenario.name))
        prior = None if force or not run.is_finished() else read_summary(where)
        if not run.is_finished():
            planned.append(RunEvaluation(run.path, where, NOT_FINISHED))
        elif prior is not None and options.matches(prior, scenario):
            planned.append(RunEvaluation(run.path, where, EVALUATED_BEFORE, prior))
        else:
            planned.append(RunEvaluation(run.path, where))
    return planned


def trained_agent(run: RunDir, *, seed: int, learning: str = "frozen",
                  attempt: int | None = None) -> tuple[Policy, str]:
    """The policy of the trained run in ``run`` and its evaluation's label: a FQL run's final
    Q-table (with ``attempt``: the table it began attempt N with, its start record) greedy
    (ε = 0; frozen, or learning within each episode with ``learning="online"``,
    :data:`LEARNING_MODES`), with the run's perception, drive, camera and safety routine, its
    ties broken by ``numpy.random.default_rng(seed)``; or a PPO run's saved model, greedy.
    What ``evofql evaluate`` and ``evofql benchmark`` drive.

    Raises
    ------
    ValueError
        The directory holds no run, its config or its table is damaged, or ``learning`` is
        ``"online"`` for a PPO run.
    """
    import numpy as np

    config = run_env_config(run)
    run_settings = run.read_settings()
    if is_ppo_settings(run_settings):
        if learning != "frozen":
            raise ValueError(f"{run.path}: a PPO run; --learning online evaluates FQL "
                             "tables only")
        from evofql.learners.ppo.run import greedy_ppo_agent
        ppo_config = PPOConfig.from_dict(run_settings)
        return greedy_ppo_agent(run, ppo_config), f"{ppo_config.learner_name}-greedy"
    num_rules, num_actions = config.qtable_shape
    if attempt is None:
        q = run.load_qtable(num_rules=num_rules, num_actions=num_actions)
    else:
        q = _started_table(run, attempt, config.qtable_shape)
    common = dict(agent_settings(config), rng=np.random.default_rng(seed), q=q)
    if learning == "online":
        return OnlineGreedyAgent(**common), "fql-greedy-online"
    return FQLAgent(**common, greedy=True), "fql-greedy"


def _is_final(run: RunDir, attempt: int) -> bool:
    """Whether ``attempt`` is the one after a finished run's last."""
    return run.is_finished() and attempt == len(run.read_attempts()) + 1


def has_started_table(run: RunDir, attempt: int) -> bool:
    """Whether ``run`` has the table it began ``attempt`` with: a start record, or the final
    table of a finished run for the attempt after its last."""
    return run.start_file(attempt).exists() or _is_final(run, attempt)


def _started_table(run: RunDir, attempt: int, shape: tuple[int, int]):
    """The Q-table ``run`` began ``attempt`` with (its start record; the attempt after a
    finished run's last: its final table), of ``shape``."""
    import numpy as np

    if not run.start_file(attempt).exists() and _is_final(run, attempt):
        return run.load_qtable(num_rules=shape[0], num_actions=shape[1])
    record = run.read_start(attempt)
    if record is None:
        raise ValueError(f"{run.path}: no start record of attempt {attempt}")
    q = np.asarray(record["q"], dtype=float)
    if q.shape != shape:
        raise ValueError(f"{run.start_file(attempt)}: a table of shape {q.shape}, the run's "
                         f"rules and actions make {shape}")
    return q


def evaluate_run(run_dir: str, options: dict[str, Any], out: str) -> dict[str, Any]:
    """Evaluate the run in ``run_dir`` greedily with ``options``
    (:class:`EvaluationOptions` as a dict), write its files into ``out``, and return its
    ``evaluation.json``. Plain data in and out: it runs in a process of its own."""
    settings = EvaluationOptions(**options)
    run = RunDir(run_dir)
    config = run_env_config(run)
    agent, label = trained_agent(run, seed=settings.seed, learning=settings.learning)
    env_settings = settings.env_settings(config)
    scenario = settings.scenario(env_settings.load_scenario())
    backend = settings.make_backend(scenario, camera_fov_deg=config.camera_fov_deg)
    env = make_env(env_settings, backend, scenario=scenario)
    try:
        rows, summary = evaluate_policy(env, agent, num_episodes=settings.num_episodes,
                                        seed=settings.seed)
    finally:
        env.close()
    where = ({"scenario": config.scenario} if settings.in_scenario is None else
             {"scenario": settings.in_scenario, "trained_scenario": config.scenario})
    return write_evaluation(Path(out), rows, summary, {
        "policy": label, "run_dir": str(run_dir), **where,
        "success": settings.success_rule or "scenario", "learning": settings.learning})


def evaluate_runs(planned: Sequence[RunEvaluation], options: EvaluationOptions, *,
                  workers: int = 1,
                  on_change: Callable[[RunEvaluation], None] | None = None
                  ) -> list[RunEvaluation]:
    """Evaluate the runs of ``planned`` that are :data:`TO_DO`, ``workers`` at a time (1:
    in this process); return every run with what became of it, in the order given.
    ``on_change`` sees each run as it is skipped, done or failed. A run that fails is
    reported with its error and the others go on."""
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    results = {run.run_dir: run for run in planned}

    def settle(run: RunEvaluation) -> None:
        results[run.run_dir] = run
        if on_change is not None:
            on_change(run)

    for run in planned:
        if run.status != TO_DO:
            settle(run)
    todo = [run for run in planned if run.status == TO_DO]
    settings = dataclasses.asdict(options)
    if workers == 1:
        for run in todo:
            settle(_evaluated(run, functools.partial(evaluate_run, str(run.run_dir), settings,
                                                     str(run.out))))
        return [results[run.run_dir] for run in planned]

    threads = cf.ThreadPoolExecutor(max_workers=workers)
    try:
        futures = {threads.submit(call_in_own_process, evaluate_run, str(run.run_dir),
                                  settings, str(run.out)): run for run in todo}
        for future in cf.as_completed(futures):
            settle(_evaluated(futures[future], future.result))
    except KeyboardInterrupt:
        threads.shutdown(wait=False, cancel_futures=True)
        raise
    threads.shutdown()
    return [results[run.run_dir] for run in planned]


def _evaluated(run: RunEvaluation, evaluate: Callable[[], dict[str, Any]]) -> RunEvaluation:
    """``run`` done with the document ``evaluate()`` returns, or failed with its error."""

    try:
        return dataclasses.replace(run, status=DONE, document=evaluate())
    except JobProcessError as error:  # its message names the error raised in the process
        return dataclasses.replace(run, status=FAILED, error=str(error))
    except Exception as error:  # reported with the run; the other runs go on
        return dataclasses.replace(run, status=FAILED, error=f"{type(error).__name__}: {error}")


@dataclass(frozen=True)
class PooledEvaluations:
    """The evaluations of several runs, pooled: one success rate per run."""

    num_runs: int
    mean_success_rate: float
    median_success_rate: float
    min_success_rate: float
    max_success_rate: float
    mean_spl: float
    num_reaching: int
    """Runs whose success rate is at least :data:`SUCCESS_CRITERION`."""


def pool_evaluations(documents: Sequence[dict[str, Any]]) -> PooledEvaluations:
    """Pool ``evaluation.json`` documents (at least one)."""
    if not documents:
        raise ValueError("no evaluation to pool")
    rates = [float(document["success_rate"]) for document in documents]
    return PooledEvaluations(
        num_runs=len(rates), mean_success_rate=statistics.fmean(rates),
        median_success_rate=statistics.median(rates), min_success_rate=min(rates),
        max_success_rate=max(rates),
        mean_spl=statistics.fmean(float(document["spl"]) for document in documents),
        num_reaching=sum(rate >= SUCCESS_CRITERION for rate in rates))


def evaluation_line(document: dict[str, Any], *, kind: str = "greedy",
                    scenario: str | None = None) -> str:
    """One line of what an ``evaluation.json`` found: ``kind`` episodes (a baseline's name;
    "greedy, learning" for a table that learned within each episode) on ``scenario``
    (default: the document's)."""
    time = ("no success" if document["median_time_to_target_s"] is None
            else f"median time to target {document['median_time_to_target_s']:.1f} s")
    if document.get("learning", "frozen") == "online":
        kind += ", learning"
    return (f"{document['num_episodes']} {kind} episodes on "
            f"{scenario or document['scenario']} (starts within {document['jitter_xy_m']:g} m, "
            f"±{document['jitter_yaw_deg']:g}°): success {document['success_rate']:.0%}, "
            f"collision {document['collision_rate']:.0%}, SPL {document['spl']:.2f}, {time}")
