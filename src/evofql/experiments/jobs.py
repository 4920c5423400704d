"""The training runs behind Tables III, IV and V (Section IV), and where each one lives.

- Tables III and IV share their runs: attempts to the first success (Table III) and the
  solutions within the budget (Table IV) are both read from the same ``attempts.csv``. One
  run per preset × scenario × reward (R0, R1) × evolution (evo, non evo) × seed, of
  ``num_attempts`` attempts, in ``runs/<preset>/<scenario>/<reward>-<evo|noevo>/seed-NN``.
  A scenario file's runs are in ``runs/<preset>/<stem>/…`` and name the experiment's copy of
  it as their scenario (:mod:`~evofql.experiments.scenario_files`).
  R0 reads none of the R1 settings that tell ``paper`` and ``tuned`` apart, so these two
  share one set of R0 runs, in ``runs/r0/…`` (saving 6 of the default plan's 48 sets); the
  ``evofql`` preset also changes the perception, the camera and more, so its R0 runs are
  its own, in ``runs/evofql/…``.
- Table V: R1 with and without evolution on scenario k+1, started from the final Q-table of
  the same preset, seed and variant's R1 run on scenario k (1 → 2, 2 → 3), of
  ``num_transfer_attempts`` attempts, in ``runs/<preset>/transfer-<from>-to-<to>/r1-<evo>/seed-NN``.
  Such a job depends on its source run and is scheduled after that one has finished. The
  transfers are the paper's: a scenario file is never a source or a target.
- Fidelity rows of Tables III and IV (:attr:`PlanSettings.fidelity`; ``reproduce``'s
  default where the ``paper`` preset's perception is not the paper's: it runs the
  ego-motion-compensated pyramid, the paper the classic single-scale Horn–Schunck on the
  full 256² frame, Section III-A): R1 with and without evolution of preset ``paper`` on
  every scenario (files too) and seed with ``flow_method`` :data:`PAPER_FLOW_METHOD` and
  every other setting the preset's, in
  ``runs/paper/<scenario>/r1-<evo|noevo>-classic-flow/seed-NN``; not in Table V.
- Preset ``paper-classic`` (:data:`CLASSIC_PRESET`, ``paper`` with the paper's own flow)
  has those fidelity rows as its R1 runs from scratch: the same settings, so the same runs,
  in the same directories and recorded as preset ``paper`` (as the shared R0 runs are),
  whether or not ``paper`` is in the plan; its R0 runs and its Table V runs are its own,
  in ``runs/paper-classic/…``.
- A trained navigator (:attr:`PlanSettings.navigator`,
  :mod:`~evofql.experiments.trained_navigator`): one run per scenario of Tables III and IV
  (files too) and seed, from the final Q-table of a run trained elsewhere and with that
  run's settings, in ``runs/navigator/<scenario>/<reward>-<evo|noevo>/seed-NN``.

A job carries its :class:`~evofql.learners.fql.config.TrainConfig` as a plain dict, so that it
can be sent to any worker (process pool or Dask) without importing the training code here.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from evofql.experiments.scenario_files import (
    TRANSFER_PREFIX,
    check_scenarios,
    is_scenario_file,
    run_scenario,
    scenario_group,
)
from evofql.experiments.trained_navigator import NAVIGATOR_OWNER, navigator_job_config
from evofql.learners.fql.presets import PAPER_FLOW_METHOD, preset_config
from evofql.learners.preset_names import REPRODUCED_PRESETS
from evofql.training.run_dir import RunDir

SCENARIOS = ("curve", "s-curve", "maze")
"""The paper's scenarios 1, 2 and 3, in order (Fig. 7)."""
TRANSFERS = (("curve", "s-curve"), ("s-curve", "maze"))
"""Table V's transfers: scenario 1 → 2 and 2 → 3."""
MODELS = (("r0", False), ("r1", False), ("r0", True), ("r1", True))
"""Table III's rows, in the paper's order: (reward, evolution)."""
MODEL_NAMES = tuple(f"{reward}-{'evo' if evolution else 'noevo'}" for reward, evolution in MODELS)
"""The models by name (``r0-noevo`` … ``r1-evo``), as :attr:`PlanSettings.models` takes them."""
FIDELITY_PRESET = "paper"
"""The preset whose Tables III and IV get the fidelity rows (:attr:`PlanSettings.fidelity`)."""
CLASSIC_PRESET = "paper-classic"
"""The preset whose R1 runs from scratch are :data:`FIDELITY_PRESET`'s fidelity rows."""


def variant_name(reward: str, evolution: bool, flow_method: str | None = None) -> str:
    """Directory name of a variant: ``r1-evo``, ``r0-noevo``…; with ``flow_method`` (a
    fidelity row, the preset's perception with another flow), ``r1-evo-classic-flow``."""
    name = f"{reward}-{'evo' if evolution else 'noevo'}"
    return name if flow_method is None else f"{name}-{flow_method}-flow"


@dataclass(frozen=True)
class RunPlace:
    """Where a run of a table sits among the others, as typed fields: its owner (the preset,
    or ``r0`` for the R0 runs that :data:`R0_SHARED_PRESETS` share), its group (a scenario's,
    :func:`~evofql.experiments.scenario_files.scenario_group`, or a transfer's,
    :func:`transfer_group`), its variant (:func:`variant_name`) and its seed."""

    owner: str
    group: str
    variant: str
    seed: int

    @property
    def key(self) -> str:
        """``runs/<owner>/<group>/<variant>/seed-NN``: the run's directory in its experiment."""
        return f"runs/{self.owner}/{self.group}/{self.variant}/seed-{self.seed:02d}"


@dataclass(frozen=True)
class Job:
    """One training run to do: its settings, its directory, and the run it starts from."""

    key: str
    """Run directory relative to the output directory; unique among jobs."""
    config: dict[str, Any]
    """:meth:`TrainConfig.to_dict` of the run."""
    run_dir: str
    """Absolute run directory."""
    depends_on: str | None = None
    """Key of the job whose final Q-table this one starts from (Table V), or None."""
    fidelity: bool = False
    """A run of a fidelity row (:attr:`PlanSettings.fidelity`): scheduled after the others."""
    place: RunPlace | None = None
    """Where a table's run sits (:func:`plan_jobs`); None for jobs of other plans."""

    @property
    def num_attempts(self) -> int:
        return int(self.config["num_attempts"])

    @property
    def seed(self) -> int:
        """The run's root seed."""
        return int(self.config["seed"])

    @property
    def is_main_model(self) -> bool:
        """A run of R1 with evolution from scratch (no fidelity row): the paper's proposed
        model (Section III), the row every preset is compared on first."""
        return (self.config["reward"] == "r1" and bool(self.config["evolution"]["enabled"])
                and self.config.get("init_qtable") is None and not self.fidelity)


@dataclass(frozen=True)
class PlanSettings:
    """What ``evofql reproduce`` runs; saved as ``plan.json`` beside the runs. The defaults
    are the full experiment committed in ``results/tables`` (every preset, 10
    seeds × 50 attempts, the fidelity rows)."""

    tables: tuple[int, ...] = (3, 4, 5)
    presets: tuple[str, ...] = REPRODUCED_PRESETS
    """The presets run (any of :data:`~evofql.learners.preset_names.PRESETS`)."""
    scenarios: tuple[str, ...] = SCENARIOS
    """The paper's (:data:`SCENARIOS`) and scenario files, as given (Tables III and IV only,
    :mod:`~evofql.experiments.scenario_files`)."""
    num_seeds: int = 10
    """Seeds per cell: the project asks at least 10 of a learning claim."""
    first_seed: int = 0
    """The first of the cells' seeds (:attr:`seeds`): e.g. 10, for seeds that took no part in
    an experiment of seeds 0–9, to confirm on fresh ones what was chosen there."""
    num_attempts: int = 50
    """Attempts per run for Tables III and IV (the budget)."""
    num_transfer_attempts: int = 50
    """Attempts per run for Table V."""
    time_limit_s: float | None = None
    """Simulated seconds per attempt; None: the scenario's (120 s)."""
    fidelity: bool = False
    """Add Tables III and IV's fidelity rows to preset ``paper`` (needs it among
    :attr:`presets`): its R1 runs with the paper's own flow, :data:`PAPER_FLOW_METHOD`.
    ``reproduce`` turns it on by default where that flow is not the preset's
    (:func:`fidelity_by_default`); a ``plan.json`` made before it existed has none."""
    models: tuple[str, ...] = MODEL_NAMES
    """The models of Tables III and IV that are run (:data:`MODEL_NAMES`; all by default):
    e.g. only ``r1-evo``, the paper's proposed model, to learn in many scenarios at a quarter
    of the cost. Table V's transfers are R1's and need both R1 models."""
    navigator: str | None = None
    """A finished training run (its directory, as given) whose final Q-table the navigator's
    runs start from, learning on with that run's settings, beside the presets from scratch
    (:mod:`~evofql.experiments.trained_navigator`); None: none. A plan without one may be
    given one later (:func:`~evofql.experiments.reproduction.save_plan`)."""

    def __post_init__(self) -> None:
        if min(self.num_seeds, self.num_attempts, self.num_transfer_attempts) < 1:
            raise ValueError("the numbers of seeds, attempts and transfer attempts must all "
                             "be >= 1")
        if self.first_seed < 0:
            raise ValueError(f"the first seed must be >= 0, got {self.first_seed}")
        if set(self.tables) - {3, 4, 5}:
            raise ValueError(f"tables must be among 3, 4, 5, got {self.tables}")
        check_scenarios(self.scenarios)
        files = [s for s in self.scenarios if is_scenario_file(s)]
        if files and not {3, 4} & set(self.tables):
            raise ValueError(f"scenario files ({', '.join(files)}) are for Tables III and IV: "
                             "Table V's transfers are between the paper's scenarios")
        unknown = sorted(set(self.models) - set(MODEL_NAMES))
        if unknown or not self.models:
            raise ValueError(f"models must be some of {', '.join(MODEL_NAMES)}, got "
                             f"{', '.join(self.models) or 'none'}")
        if self.navigator is not None and not {3, 4} & set(self.tables):
            raise ValueError(f"the navigator ({self.navigator}) runs in Tables III and IV's "
                             "scenarios: ask for table 3 or 4")
        if 5 in self.tables and not {"r1-evo", "r1-noevo"} <= set(self.models):
            raise ValueError("Table V's transfers need both R1 models (r1-evo, r1-noevo)")
        if self.fidelity and FIDELITY_PRESET not in self.presets:
            raise ValueError(f"the fidelity rows are preset {FIDELITY_PRESET}'s, which is not "
                             f"among the presets {', '.join(self.presets)}")

    @property
    def seeds(self) -> range:
        """The seeds of every cell: :attr:`num_seeds` from :attr:`first_seed` on."""
        return range(self.first_seed, self.first_seed + self.num_seeds)

    def transfers(self) -> list[tuple[str, str]]:
        """Table V's transfers whose two scenarios are both among :attr:`scenarios`."""
        if 5 not in self.tables:
            return []
        return [t for t in TRANSFERS if t[0] in self.scenarios and t[1] in self.scenarios]

    def to_dict(self) -> dict[str, Any]:
        """``plan.json``'s settings; ``models`` only where not all, ``first_seed`` only where
        not 0, ``navigator`` only where set (as before they existed)."""
        return {"tables": list(self.tables), "presets": list(self.presets),
                "scenarios": list(self.scenarios), "num_seeds": self.num_seeds,
                "num_attempts": self.num_attempts,
                "num_transfer_attempts": self.num_transfer_attempts,
                "time_limit_s": self.time_limit_s, "fidelity": self.fidelity,
                **({} if self.models == MODEL_NAMES else {"models": list(self.models)}),
                **({} if self.first_seed == 0 else {"first_seed": self.first_seed}),
                **({} if self.navigator is None else {"navigator": self.navigator})}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PlanSettings:
        """The settings of a ``plan.json`` document (its ``provenance`` key is ignored; a
        missing ``fidelity``, an older plan's, is False)."""
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in data.items()
                      if k != "provenance"})


QUICK = PlanSettings(num_seeds=2, num_attempts=2, num_transfer_attempts=2, time_limit_s=10.0)
"""``reproduce --quick``: every cell of every table and the fidelity rows, two seeds, two
attempts of at most 10 s each: the whole pipeline (plan, runs, transfers from the tables'
Q-tables, the tables, the claims, the report) in a few minutes on 2 cores; too short for a
cell to reach the target, so a check, not a result."""


def fidelity_by_default(presets: Sequence[str]) -> bool:
    """Whether ``reproduce`` adds the fidelity rows unless told: when preset
    :data:`FIDELITY_PRESET` is among ``presets`` and its flow is not the paper's."""
    return (FIDELITY_PRESET in presets
            and preset_config(FIDELITY_PRESET).perception.flow_method != PAPER_FLOW_METHOD)


R0_PRESET = "paper"
"""The preset recorded for the R0 runs that the presets of :data:`R0_SHARED_PRESETS` share."""
R0_SHARED_PRESETS = ("paper", "tuned")
"""The presets that differ only in R1's settings, so that their R0 runs are the same."""


def run_place(preset: str, group: str, reward: str, evolution: bool, seed: int,
              flow_method: str | None = None) -> RunPlace:
    """The :class:`RunPlace` of a table's run, the group a scenario's
    (:func:`~evofql.experiments.scenario_files.scenario_group`) or a transfer's
    (:func:`transfer_group`); R0 runs of the presets of :data:`R0_SHARED_PRESETS` are owned
    by ``r0``, and :data:`CLASSIC_PRESET`'s R1 runs from scratch are the fidelity rows of
    :data:`FIDELITY_PRESET` (they are the same runs)."""
    if _is_fidelity_row(preset, reward, group):
        preset, flow_method = FIDELITY_PRESET, PAPER_FLOW_METHOD
    owner = "r0" if reward == "r0" and preset in R0_SHARED_PRESETS else preset
    return RunPlace(owner, group, variant_name(reward, evolution, flow_method), seed)


def _is_fidelity_row(preset: str, reward: str, group: str) -> bool:
    """Whether a run of ``preset`` is one of :data:`FIDELITY_PRESET`'s fidelity rows: an R1
    run of :data:`CLASSIC_PRESET` from scratch (not a transfer's)."""
    return preset == CLASSIC_PRESET and reward == "r1" and not group.startswith(TRANSFER_PREFIX)


def run_key(preset: str, group: str, reward: str, evolution: bool, seed: int,
            flow_method: str | None = None) -> str:
    """``runs/<owner>/<group>/<variant>/seed-NN``: :attr:`RunPlace.key` of :func:`run_place`."""
    return run_place(preset, group, reward, evolution, seed, flow_method).key


def navigator_place(config: dict[str, Any]) -> RunPlace:
    """The :class:`RunPlace` of a run of the trained navigator (its
    :func:`~evofql.experiments.trained_navigator.navigator_job_config`), its variant named
    by its run's reward and evolution."""
    return RunPlace(NAVIGATOR_OWNER, scenario_group(config["scenario"]), variant_name(
        config["reward"], bool(config["evolution"]["enabled"])), int(config["seed"]))


def transfer_group(source: str, target: str) -> str:
    return f"{TRANSFER_PREFIX}{source}-to-{target}"


def job_config(preset: str, scenario: str, reward: str, evolution: bool, seed: int,
            num_attempts: int, time_limit_s: float | None,
            init_qtable: str | None = None, flow_method: str | None = None) -> dict[str, Any]:
    """The :class:`~evofql.learners.fql.config.TrainConfig` dict of one run of a table
    (``scenario`` its setting: a shipped name or the path of a scenario file);
    ``flow_method`` replaces the preset's (a fidelity row). :data:`CLASSIC_PRESET`'s R1 runs
    from scratch are fidelity rows of :data:`FIDELITY_PRESET` (:func:`run_place`)."""
    import dataclasses

    if reward == "r0" and preset in R0_SHARED_PRESETS:
        preset = R0_PRESET
    if preset == CLASSIC_PRESET and reward == "r1" and init_qtable is None:
        preset, flow_method = FIDELITY_PRESET, PAPER_FLOW_METHOD
    config = preset_config(preset, scenario=scenario, reward=reward, seed=seed,
                           num_attempts=num_attempts, time_limit_s=time_limit_s,
                           init_qtable=init_qtable)
    config = dataclasses.replace(
        config, evolution=dataclasses.replace(config.evolution, enabled=evolution))
    if flow_method is not None:
        config = dataclasses.replace(
            config, perception=dataclasses.replace(config.perception, flow_method=flow_method))
    return config.to_dict()


def plan_jobs(settings: PlanSettings, out_dir: Path) -> list[Job]:
    """Every job of ``settings``, sources before the Table V jobs that start from them;
    preset ``paper``'s fidelity runs after its others; the trained navigator's last.

    Table V's source runs (R1 on the earlier scenario) are planned even when only Table V
    is asked for: they are the same runs as Table III's.
    """
    out_dir = Path(out_dir).resolve()
    jobs: dict[str, Job] = {}

    def add(place: RunPlace, config: dict[str, Any], depends_on: str | None = None,
            fidelity: bool = False) -> None:
        jobs.setdefault(place.key, Job(place.key, config, str(out_dir / place.key), depends_on,
                                       fidelity, place))

    transfers = settings.transfers()
    seeds = settings.seeds
    for preset in settings.presets:
        sources = {source for source, _ in transfers}
        for scenario in settings.scenarios:
            if not ({3, 4} & set(settings.tables)) and scenario not in sources:
                continue
            for reward, evolution in MODELS:
                if not ({3, 4} & set(settings.tables)) and reward != "r1":
                    continue
                if variant_name(reward, evolution) not in settings.models:
                    continue
                for seed in seeds:
                    add(run_place(preset, scenario_group(scenario), reward, evolution, seed),
                        job_config(preset, run_scenario(out_dir, scenario), reward, evolution,
                                   seed, settings.num_attempts, settings.time_limit_s),
                        fidelity=_is_fidelity_row(preset, reward, scenario_group(scenario)))
        for source, target in transfers:
            for evolution in (False, True):
                for seed in seeds:
                    source_key = run_key(preset, source, "r1", evolution, seed)
                    qtable = str(out_dir / source_key / "qtable.json")
                    add(run_place(preset, transfer_group(source, target), "r1", evolution,
                                  seed),
                        job_config(preset, target, "r1", evolution, seed,
                                settings.num_transfer_attempts, settings.time_limit_s, qtable),
                        depends_on=source_key)
        if settings.fidelity and preset == FIDELITY_PRESET and {3, 4} & set(settings.tables):
            for scenario in settings.scenarios:
                for evolution in (False, True):
                    if variant_name("r1", evolution) not in settings.models:
                        continue
                    for seed in seeds:
                        add(run_place(preset, scenario_group(scenario), "r1", evolution, seed,
                                      PAPER_FLOW_METHOD),
                            job_config(preset, run_scenario(out_dir, scenario), "r1", evolution,
                                       seed, settings.num_attempts, settings.time_limit_s,
                                       flow_method=PAPER_FLOW_METHOD),
                            fidelity=True)
    if settings.navigator is not None:
        for scenario in settings.scenarios:
            for seed in seeds:
                config = navigator_job_config(out_dir, run_scenario(out_dir, scenario), seed,
                                              settings.num_attempts, settings.time_limit_s)
                add(navigator_place(config), config)
    return list(jobs.values())


def is_finished(job: Job) -> bool:
    """Whether ``job``'s directory holds its finished run, with the job's settings
    (:meth:`evofql.training.run_dir.RunDir.is_finished`)."""

    return RunDir(job.run_dir).is_finished(job.config)


def jobs_by_key(jobs: Sequence[Job]) -> dict[str, Job]:
    return {job.key: job for job in jobs}
