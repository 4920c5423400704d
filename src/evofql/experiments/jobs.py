"""The training runs behind Tables III, IV and V (Section IV), and where each one lives.

- Tables III and IV share their runs: attempts to the first success (Table III) and the
  solutions within the budget (Table IV) are both read from the same ``attempts.csv``. One
  run per preset × scenario × reward (R0, R1) × evolution (evo, non evo) × seed, of
  ``budget`` attempts, in ``runs/<preset>/<scenario>/<reward>-<evo|noevo>/seed-NN``.
  R0 reads none of the R1 settings that tell the presets apart, so both presets share one
  set of R0 runs, in ``runs/r0/…`` (saving a fifth of the default plan).
- Table V: R1 with and without evolution on scenario k+1, started from the final Q-table of
  the same preset, seed and variant's R1 run on scenario k (1 → 2, 2 → 3), of
  ``transfer_budget`` attempts, in ``runs/<preset>/transfer-<from>-to-<to>/r1-<evo>/seed-NN``.
  Such a job depends on its source run and is scheduled after that one has finished.

A job carries its :class:`~evofql.training.config.TrainConfig` as a plain dict, so that it
can be sent to any worker (process pool or Dask) without importing the training code here.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

SCENARIOS = ("curve", "s-curve", "maze")
"""The paper's scenarios 1, 2 and 3, in order (Fig. 7)."""
TRANSFERS = (("curve", "s-curve"), ("s-curve", "maze"))
"""Table V's transfers: scenario 1 → 2 and 2 → 3."""
MODELS = (("r0", False), ("r1", False), ("r0", True), ("r1", True))
"""Table III's rows, in the paper's order: (reward, evolution)."""


def variant_name(reward: str, evolution: bool) -> str:
    """Directory name of a variant: ``r1-evo``, ``r0-noevo``…"""
    return f"{reward}-{'evo' if evolution else 'noevo'}"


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

    @property
    def attempts(self) -> int:
        return int(self.config["attempts"])


@dataclass(frozen=True)
class PlanSettings:
    """What ``evofql reproduce`` runs; saved as ``plan.json`` beside the runs."""

    tables: tuple[int, ...] = (3, 4, 5)
    presets: tuple[str, ...] = ("paper", "tuned")
    scenarios: tuple[str, ...] = SCENARIOS
    seeds: int = 5
    budget: int = 50
    """Attempts per run for Tables III and IV."""
    transfer_budget: int = 50
    """Attempts per run for Table V."""
    time_limit_s: float | None = None
    """Simulated seconds per attempt; None: the scenario's (120 s)."""

    def __post_init__(self) -> None:
        if self.seeds < 1 or self.budget < 1 or self.transfer_budget < 1:
            raise ValueError("seeds, budget and transfer budget must all be >= 1")
        unknown = set(self.scenarios) - set(SCENARIOS)
        if unknown:
            raise ValueError(f"unknown scenarios {sorted(unknown)}; "
                             f"the paper's are {', '.join(SCENARIOS)}")
        if set(self.tables) - {3, 4, 5}:
            raise ValueError(f"tables must be among 3, 4, 5, got {self.tables}")

    def transfers(self) -> list[tuple[str, str]]:
        """Table V's transfers whose two scenarios are both among :attr:`scenarios`."""
        if 5 not in self.tables:
            return []
        return [t for t in TRANSFERS if t[0] in self.scenarios and t[1] in self.scenarios]

    def to_dict(self) -> dict[str, Any]:
        return {"tables": list(self.tables), "presets": list(self.presets),
                "scenarios": list(self.scenarios), "seeds": self.seeds, "budget": self.budget,
                "transfer_budget": self.transfer_budget, "time_limit_s": self.time_limit_s}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PlanSettings:
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in data.items()})


R0_PRESET = "paper"
"""The preset recorded for the R0 runs that both presets share."""


def run_key(preset: str, group: str, reward: str, evolution: bool, seed: int) -> str:
    """``runs/<preset>/<scenario or transfer>/<variant>/seed-NN``; R0 runs under
    ``runs/r0/`` whatever the preset (they are the same runs)."""
    owner = "r0" if reward == "r0" else preset
    return f"runs/{owner}/{group}/{variant_name(reward, evolution)}/seed-{seed:02d}"


def transfer_group(source: str, target: str) -> str:
    return f"transfer-{source}-to-{target}"


def job_config(preset: str, scenario: str, reward: str, evolution: bool, seed: int,
            attempts: int, time_limit_s: float | None,
            init_qtable: str | None = None) -> dict[str, Any]:
    """The :class:`~evofql.training.config.TrainConfig` dict of one run of a table."""
    import dataclasses

    from evofql.training.config import preset_config

    if reward == "r0":
        preset = R0_PRESET
    config = preset_config(preset, scenario=scenario, reward=reward, seed=seed,
                           attempts=attempts, time_limit_s=time_limit_s,
                           init_qtable=init_qtable)
    config = dataclasses.replace(
        config, evolution=dataclasses.replace(config.evolution, enabled=evolution))
    return config.to_dict()


def plan_jobs(settings: PlanSettings, out_dir: Path) -> list[Job]:
    """Every job of ``settings``, sources before the Table V jobs that start from them.

    Table V's source runs (R1 on the earlier scenario) are planned even when only Table V
    is asked for: they are the same runs as Table III's.
    """
    out_dir = Path(out_dir).resolve()
    jobs: dict[str, Job] = {}

    def add(key: str, config: dict[str, Any], depends_on: str | None = None) -> None:
        jobs.setdefault(key, Job(key, config, str(out_dir / key), depends_on))

    transfers = settings.transfers()
    seeds = range(settings.seeds)
    for preset in settings.presets:
        sources = {source for source, _ in transfers}
        for scenario in settings.scenarios:
            if not ({3, 4} & set(settings.tables)) and scenario not in sources:
                continue
            for reward, evolution in MODELS:
                if not ({3, 4} & set(settings.tables)) and reward != "r1":
                    continue
                for seed in seeds:
                    add(run_key(preset, scenario, reward, evolution, seed),
                        job_config(preset, scenario, reward, evolution, seed, settings.budget,
                                settings.time_limit_s))
        for source, target in transfers:
            for evolution in (False, True):
                for seed in seeds:
                    source_key = run_key(preset, source, "r1", evolution, seed)
                    qtable = str(out_dir / source_key / "qtable.json")
                    add(run_key(preset, transfer_group(source, target), "r1", evolution, seed),
                        job_config(preset, target, "r1", evolution, seed,
                                settings.transfer_budget, settings.time_limit_s, qtable),
                        depends_on=source_key)
    return list(jobs.values())


def read_attempts(run_dir: Path) -> list[dict[str, str]]:
    """Rows of a run's ``attempts.csv``; empty when the run has not written one yet."""
    from evofql.training.files import read_csv

    path = Path(run_dir) / "attempts.csv"
    return read_csv(path) if path.exists() else []


def stored_config(run_dir: Path) -> dict[str, Any] | None:
    path = Path(run_dir) / "config.json"
    return json.loads(path.read_text()) if path.exists() else None


def is_finished(job: Job) -> bool:
    """Whether ``job``'s directory holds its run, with the same settings, every attempt done."""
    stored = stored_config(Path(job.run_dir))
    same = stored == json.loads(json.dumps(job.config))
    return same and len(read_attempts(Path(job.run_dir))) >= job.attempts


def jobs_by_key(jobs: Sequence[Job]) -> dict[str, Job]:
    return {job.key: job for job in jobs}
