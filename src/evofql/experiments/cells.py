"""The typed rows and columns of Tables III–V (Section IV): what a cell is, apart from how it
is shown.

A table cell is keyed by a :class:`ModelRow` (reward, evolution, and whether it is our
from-scratch baseline beside a transfer) and a column, either a :class:`ScenarioColumn`
(Tables III–IV) or a :class:`TransferColumn` (Table V). Each has a ``label`` for display;
nothing reads a label back: lookups (the paper's values, the claims) use the typed keys.
"""

from __future__ import annotations

from dataclasses import dataclass

from evofql.experiments.jobs import SCENARIOS


def scenario_number(scenario: str) -> int:
    """The paper's number (Fig. 7) of one of :data:`~evofql.experiments.jobs.SCENARIOS`:
    2 for ``s-curve``."""
    if scenario not in SCENARIOS:
        raise ValueError(f"unknown scenario {scenario!r}; the paper's are "
                         f"{', '.join(SCENARIOS)}")
    return SCENARIOS.index(scenario) + 1


def scenario_name(scenario: str) -> str:
    """``Scenario 2`` for ``s-curve``: the paper's name of a scenario."""
    return f"Scenario {scenario_number(scenario)}"


@dataclass(frozen=True)
class ModelRow:
    """A row: one model of Table III, or in Table V our from-scratch baseline of one."""

    reward: str
    """``r0`` or ``r1`` (Section III-C)."""
    evolution: bool
    """Whether the evolutionary layer breeds Q-tables (Section III-D)."""
    scratch_baseline: bool = False
    """A Table V row of runs from scratch on the target scenario (Table III's runs), beside
    the transferred ones: ours, the paper's Table V has no such rows."""

    @property
    def label(self) -> str:
        """``R1 evo``, ``R0 non evo``, ``R1 evo, from scratch (ours)``."""
        label = f"{self.reward.upper()} {'evo' if self.evolution else 'non evo'}"
        return label + ", from scratch (ours)" if self.scratch_baseline else label


@dataclass(frozen=True)
class ScenarioColumn:
    """A column of Tables III–IV: one scenario."""

    scenario: str

    @property
    def label(self) -> str:
        """``Scenario 1 (curve)``."""
        return f"{scenario_name(self.scenario)} ({self.scenario})"


@dataclass(frozen=True)
class TransferColumn:
    """A column of Table V: runs on ``target`` started from the final Q-table of a run on
    ``source``."""

    source: str
    target: str

    @property
    def label(self) -> str:
        """``Scenario 1 to 2``."""
        return f"{scenario_name(self.source)} to {scenario_number(self.target)}"


Column = ScenarioColumn | TransferColumn
