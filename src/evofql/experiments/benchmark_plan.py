"""What ``evofql benchmark`` drives: its subjects, its layouts, and the plan file that makes a
stopped benchmark resume.

- A **subject** (:class:`Subject`) is a finished training run, its final Q-table greedy and
  frozen, or a PPO run's saved model (:func:`run_subject`), or a FQL run's table as one of
  its attempts began (a point of its learning curve), or a baseline of
  :data:`evofql.baselines.registry.BASELINES` (:func:`baseline_subject`). Its label comes from
  typed data, never from its path: a run's ``config.json`` (learner, preset, reward and
  evolution, the scenario or layouts it trained in, seed), a baseline's name. Two subjects
  with one label (or one directory name, :func:`directory_name`) are refused in one line: the
  label names the subject's row and its directory, so the same run given twice, or two runs
  of the same settings from two experiments, must be benchmarked apart.
- The **layouts** (:class:`BenchmarkLayout`) are the fixed suite of a split,
  ``suite_layouts(suite, per_family)`` of :mod:`evofql.world.layouts` (family-major), then
  the scenario files and shipped scenarios given with ``--scenario``, each the group of its
  own in the table (``scenario <name>``: a shipped one by its name, a file by its stem,
  :data:`SCENARIO_GROUP`), never part of a family or of the suite's overall figures.
- Every (subject, layout) is a **cell** of :data:`~BenchmarkPlan.num_episodes` episodes from
  the jittered starts of the layout (its ``start.jitter``, else
  :data:`evofql.evaluation.episodes.DEFAULT_JITTER`), seeded by :func:`layout_seed` from the
  benchmark's seed and the layout's name alone, so that every subject meets the same starts
  (a paired comparison).
- ``DIR/benchmark-plan.json`` (:data:`PLAN_FILE`) records the plan with the provenance of the
  code that started it. A rerun with the same arguments reads it and goes on; one with other
  subjects and the same settings adds them (:func:`save_plan`); one whose settings differ is
  refused in one line naming the first setting that differs. Scenario files are
  copied into ``DIR/scenarios/`` when the plan is made
  (:mod:`~evofql.experiments.scenario_files`), and the cells read the copies.
"""

from __future__ import annotations

import dataclasses
import json
import re
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from evofql.experiments.evaluations import has_started_table, run_env_config
from evofql.experiments.jobs import variant_name
from evofql.experiments.scenario_files import (
    check_scenarios,
    new_copies,
    run_scenario,
    scenario_group,
)
from evofql.learners.ppo.config import PPOConfig, is_ppo_settings
from evofql.training import files
from evofql.training.provenance import provenance
from evofql.training.run_dir import RunDir
from evofql.world.layouts import SPLITS, generate_layout, layout_name, suite_layouts
from evofql.world.scenario import Scenario, load_scenario

PLAN_FILE = "benchmark-plan.json"
"""The plan of a benchmark, in its directory (not ``plan.json``: that is a reproduction's)."""
PROVENANCE_KEY = "provenance"
OVERALL = "overall"
"""The group of every layout of the suite together (the scenario files left out)."""
SCENARIO_GROUP = "scenario "
"""How the group of a scenario given starts (``scenario maze``, ``scenario zigzag``): never a
family's name (the shipped ``maze`` is not the family ``maze``) nor :data:`OVERALL`."""
DEFAULT_EPISODES = 2
"""Episodes per (subject, layout): with the 100 layouts of the default suite, 200 episodes a
subject, so that a success rate's Wilson interval is at most ±7 points wide."""
DEFAULT_PER_FAMILY = 25
"""Layouts per family in the default suite: 100 layouts, 25 a family."""


@dataclass(frozen=True)
class Subject:
    """One policy benchmarked: a trained run or a baseline."""

    label: str
    """Its row in the tables (:func:`run_subject`, :func:`baseline_subject`)."""
    name: str
    """Its directory under ``DIR/cells/`` (:func:`directory_name` of the label)."""
    policy: str | None = None
    """A baseline's name (:data:`evofql.baselines.registry.BASELINES`); None for a run."""
    run_dir: str | None = None
    """A trained run's directory, as given; None for a baseline."""
    learner: str | None = None
    """``fql``, or a PPO run's :attr:`~evofql.learners.ppo.config.PPOConfig.learner_name`
    (``ppo-features``, ``ppo-lstm-features-goal`` ...)."""
    preset: str | None = None
    variant: str | None = None
    """The reward and evolution, e.g. ``r1-evo`` (:func:`~evofql.experiments.jobs.variant_name`);
    a PPO run's reward only."""
    trained_in: str | None = None
    """The scenario the run trained in (a shipped name, a file by its stem), or its layouts,
    e.g. ``layouts corridor,rooms (train)``."""
    seed: int | None = None
    safety_distance_m: float | None = None
    """The sonar safety routine of the run's config (None: off; for a PPO run unless it was
    trained with ``--safety-distance``); a baseline's with ``--guarded-policy`` (else off)."""
    safety_ring_m: float | None = None
    """A guarded baseline's ring of the safety routine (None: the central routine alone);
    a run's own ring is in its config."""
    attempt: int | None = None
    """A FQL run's table as attempt N began (its start record, ``starts/``): a point of its
    learning curve; None: the run's final table."""
    trained_steps: int | None = None
    """With :attr:`attempt`: the control steps of the attempts before it."""
    trained_s: float | None = None
    """With :attr:`attempt`: the wall time of the attempts before it on the machine that
    ran them (:func:`~evofql.experiments.wall_time.timing_before`, breaks left out); None
    where the files cannot time it."""

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Subject:
        return cls(**data)


def directory_name(label: str) -> str:
    """``label`` as a directory name: lower case, every run of characters other than
    letters, digits, ``.``, ``_`` and ``-`` one ``-``."""
    return re.sub(r"[^a-z0-9._-]+", "-", label.lower()).strip("-")


def baseline_subject(policy: str, safety_distance_m: float | None = None,
                     safety_ring_m: float | None = None) -> Subject:
    """The baseline ``policy``, labelled by its name; the default drive and camera. With
    ``safety_distance_m``, behind the navigator's safety routine
    (:mod:`evofql.evaluation.guarded`), named in its label and directory."""
    if safety_distance_m is None:
        if safety_ring_m is not None:
            raise ValueError("a safety ring needs the safety routine's distance as well")
        return Subject(label=f"{policy} (baseline)",
                       name=directory_name(f"baseline-{policy}"), policy=policy)
    ring = "" if safety_ring_m is None else f", ring {safety_ring_m:g} m"
    suffix = "" if safety_ring_m is None else f"-{safety_ring_m:g}"
    return Subject(label=f"{policy} (baseline, safety routine {safety_distance_m:g} m{ring})",
                   name=directory_name(f"baseline-{policy}-guarded-{safety_distance_m:g}"
                                       f"{suffix}"),
                   policy=policy, safety_distance_m=safety_distance_m,
                   safety_ring_m=safety_ring_m)


def run_subject(run_dir: Path, attempt: int | None = None) -> Subject:
    """The finished training run in ``run_dir``, labelled by its ``config.json``:
    ``<learner> <preset> <variant>, <trained in>, seed <seed>``, e.g. ``fql evofql r1-evo,
    curve, seed 3``; with ``attempt``, the table the FQL run began attempt N with (a point of
    its learning curve, ``..., seed 3, before attempt 51``; the run need not be finished).

    Raises
    ------
    ValueError
        No run there, its config damaged, the run not finished (no ``finished.json``:
        a benchmark drives a run's final table), or ``attempt`` given for a PPO run or one
        without that attempt's start record.
    """
    from evofql.experiments.wall_time import timing_before

    run = RunDir(run_dir)
    config = run_env_config(run)
    settings = run.read_settings()
    ppo = is_ppo_settings(settings)
    if attempt is not None and (ppo or not has_started_table(run, attempt)):
        raise ValueError(f"{run_dir}: no table as attempt {attempt} began (a FQL run's "
                         f"{run.start_file(attempt).relative_to(run.path)}, or the final "
                         "table of a finished run for the attempt after its last)")
    if attempt is None and not run.is_finished():
        raise ValueError(f"{run_dir}: not finished (no {RunDir.FINISHED}): a benchmark drives "
                         "a run's final table or model")
    if ppo:
        ppo_config = PPOConfig.from_dict(settings)
        learner, variant = ppo_config.learner_name, config.reward
        safety = ppo_config.safety_distance_m
    else:
        learner = "fql"
        variant = variant_name(config.reward, config.evolution.enabled)
        safety = config.safety_distance_m
    trained_in = (scenario_group(config.scenario) if config.layouts is None
                  else f"layouts {config.layouts} ({config.split})")
    label = f"{learner} {config.preset} {variant}, {trained_in}, seed {config.seed}"
    cost = {}
    if attempt is not None:
        label += f", before attempt {attempt}"
        before = [row for row in run.read_attempts() if int(row["attempt"]) < attempt]
        timing = timing_before(run, attempt) if before else None
        cost = {"attempt": attempt,
                "trained_steps": sum(int(row["num_steps"]) for row in before),
                "trained_s": 0.0 if not before else None if timing is None
                else timing["wall_time_s"]}
    return Subject(label=label, name=directory_name(label), run_dir=str(run_dir),
                   learner=learner, preset=config.preset, variant=variant,
                   trained_in=trained_in, seed=config.seed,
                   safety_distance_m=safety,
                   **cost)


def check_subjects(subjects: tuple[Subject, ...]) -> None:
    """Refuse no subject, or two with one label or one directory name, in one line."""
    if not subjects:
        raise ValueError("benchmark needs a subject: a trained run's directory or --policy NAME")
    for field in ("label", "name"):
        seen: dict[str, Subject] = {}
        for subject in subjects:
            key = getattr(subject, field)
            if key in seen:
                first = seen[key]
                raise ValueError(f"two subjects have the {field} {key!r} "
                                 f"({first.run_dir or first.policy} and "
                                 f"{subject.run_dir or subject.policy}): benchmark each once, "
                                 "or the two apart, with another --out")
            seen[key] = subject


@dataclass(frozen=True)
class BenchmarkLayout:
    """One layout of a benchmark: a generated one of the suite, or a scenario given."""

    name: str
    """Its directory in each subject's cells: :func:`~evofql.world.layouts.layout_name` for a
    generated layout, ``scenario-<group>`` for a scenario given."""
    group: str
    """The column of the tables it counts in: its family, or the scenario's own group
    (:data:`SCENARIO_GROUP`)."""
    family: str | None = None
    seed: int | None = None
    """A generated layout's seed (:func:`~evofql.world.layouts.generate_layout`)."""
    scenario: str | None = None
    """A scenario given: a shipped name, or the absolute path of the benchmark's copy of the
    file (:func:`~evofql.experiments.scenario_files.run_scenario`)."""

    @property
    def generated(self) -> bool:
        return self.family is not None

    def load(self, time_limit_s: float | None = None) -> Scenario:
        """The layout's scenario, its time limit replaced where ``time_limit_s`` is set."""
        scenario = (generate_layout(self.family, self.seed) if self.generated
                    else load_scenario(self.scenario))
        if time_limit_s is not None:
            scenario = dataclasses.replace(scenario, time_limit_s=time_limit_s)
        return scenario

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> BenchmarkLayout:
        return cls(**data)


def layout_seed(seed: int, name: str) -> int:
    """The seed of a cell's episodes (their starts, :func:`~evofql.environment.rollout.
    attempt_seed`) and of its policy's draws: from the benchmark's ``seed`` and the layout's
    ``name`` (its CRC-32) only, so every subject on that layout meets the same starts."""
    key = [seed, zlib.crc32(name.encode("utf-8"))]
    return int(np.random.SeedSequence(key).generate_state(1)[0])


@dataclass(frozen=True)
class BenchmarkPlan:
    """Everything a benchmark's files depend on; saved as :data:`PLAN_FILE`."""

    subjects: tuple[Subject, ...]
    suite: str = "test"
    """The split of :data:`evofql.world.layouts.SPLITS` whose fixed suite is driven."""
    per_family: int = DEFAULT_PER_FAMILY
    """Layouts of each family (0: the scenarios given only)."""
    num_episodes: int = DEFAULT_EPISODES
    scenarios: tuple[str, ...] = ()
    """Shipped scenarios and scenario files, as given (``--scenario``)."""
    seed: int = 0
    """The root of every cell's seed (:func:`layout_seed`)."""
    time_limit_s: float | None = None
    """Simulated seconds per episode on every layout; None: each layout's own (120 s for a
    generated one)."""

    def __post_init__(self) -> None:
        check_subjects(self.subjects)
        if self.suite not in SPLITS:
            raise ValueError(f"the suite must be one of {', '.join(SPLITS)}, got {self.suite!r}")
        if self.per_family < 0 or self.num_episodes < 1:
            raise ValueError(f"layouts per family must be >= 0 and episodes >= 1, got "
                             f"{self.per_family} and {self.num_episodes}")
        if self.per_family == 0 and not self.scenarios:
            raise ValueError("nothing to drive in: --per-family 0 needs --scenario")
        if self.per_family:
            suite_layouts(self.suite, self.per_family)  # a one-line error for too many
        if self.time_limit_s is not None and not self.time_limit_s > 0:
            raise ValueError(f"the time limit must be > 0 s, got {self.time_limit_s}")
        check_scenarios(self.scenarios)
        groups = [scenario_group(s) for s in self.scenarios]
        for group in groups:
            if groups.count(group) > 1:
                raise ValueError(f"scenario {group!r} is given twice (as a name or the stem "
                                 "of a file): give each scenario once")

    def layouts(self, root: Path) -> list[BenchmarkLayout]:
        """The suite's layouts (family-major), then the scenarios given, in order; the files
        named by their copies in the benchmark directory ``root``."""
        suite = suite_layouts(self.suite, self.per_family) if self.per_family else []
        layouts = [BenchmarkLayout(layout_name(family, seed), family, family, seed)
                   for family, seed in suite]
        for scenario in self.scenarios:
            group = scenario_group(scenario)
            layouts.append(BenchmarkLayout(f"scenario-{group}", f"{SCENARIO_GROUP}{group}",
                                           scenario=run_scenario(root, scenario)))
        return layouts

    def to_dict(self) -> dict[str, Any]:
        return {"subjects": [s.to_dict() for s in self.subjects], "suite": self.suite,
                "per_family": self.per_family, "num_episodes": self.num_episodes,
                "scenarios": list(self.scenarios), "seed": self.seed,
                "time_limit_s": self.time_limit_s}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> BenchmarkPlan:
        return cls(**{**data, "subjects": tuple(Subject.from_dict(s) for s in data["subjects"]),
                      "scenarios": tuple(data["scenarios"])})


def read_plan(root: Path) -> BenchmarkPlan:
    """The plan saved in the benchmark directory ``root``.

    Raises
    ------
    ValueError
        No plan there, or one that is damaged (one line naming the file).
    """
    path = Path(root) / PLAN_FILE
    if not path.is_file():
        raise ValueError(f"{root}: no {PLAN_FILE}; is it the --out of evofql benchmark?")
    data = files.read_json(path, "benchmark plan")
    data.pop(PROVENANCE_KEY, None)
    try:
        return BenchmarkPlan.from_dict(data)
    except (KeyError, TypeError) as error:
        raise ValueError(f"{path}: not a benchmark plan: {error}") from None


def read_provenance(root: Path) -> dict[str, Any]:
    """The provenance of the code that started the benchmark in ``root``."""
    return files.read_json(Path(root) / PLAN_FILE, "benchmark plan").get(PROVENANCE_KEY, {})


def save_plan(plan: BenchmarkPlan, root: Path) -> BenchmarkPlan:
    """Write ``plan`` into ``root`` with this process's provenance and copy its scenario
    files, and return the plan of ``root`` now. A plan already there may gain subjects: with
    every other setting the same, its subjects are kept, in their order, and ``plan``'s new
    ones follow (their cells meet the same starts, so a subject added later, PPO trained
    after the navigator say, is compared paired as one benchmarked at first); the plan's
    provenance stays the first's.

    Raises
    ------
    ValueError
        ``root`` holds another benchmark's plan: one line naming the first setting that
        differs; a new subject with the label of another; or a scenario file is no scenario,
        or differs from its copy.
    """
    root = Path(root)
    path = root / PLAN_FILE
    copies = new_copies(plan.scenarios, root)
    saved = read_plan(root) if path.exists() else None
    if saved is not None:
        if dataclasses.replace(saved, subjects=plan.subjects) != plan:
            mine, theirs = plan.to_dict(), saved.to_dict()
            key = next(k for k in mine if k != "subjects" and mine[k] != theirs[k])
            raise ValueError(f"{root} holds another benchmark ({key} differs from its "
                             f"{PLAN_FILE}): rerun it with its own arguments, or use another "
                             "--out")
        added = tuple(s for s in plan.subjects if s not in saved.subjects)
        plan = dataclasses.replace(saved, subjects=(*saved.subjects, *added))
    for copy, data in copies.items():
        files.write_atomic(copy, data)
    if saved is None or plan != saved:
        first = provenance() if saved is None else read_provenance(root)
        files.write_atomic(path, json.dumps({**plan.to_dict(), PROVENANCE_KEY: first},
                                            indent=1) + "\n")
    return plan
