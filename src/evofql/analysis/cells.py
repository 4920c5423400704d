"""The typed rows and columns of Tables III–V (Section IV): what a cell is, apart from how it
is shown.

A table cell is keyed by a :class:`ModelRow` (reward, evolution, whether it is our
from-scratch baseline beside a transfer, and the flow of a fidelity row) and a column,
either a :class:`ScenarioColumn` (Tables III–IV) or a :class:`TransferColumn` (Table V).
Each has a ``label`` for display; nothing reads a label back: lookups (the paper's values,
the claims) use the typed keys.
"""

from __future__ import annotations

from dataclasses import dataclass

from evofql.experiments.jobs import PAPER_FLOW_METHOD, SCENARIOS
from evofql.experiments.scenario_files import is_scenario_file, scenario_group


def scenario_number(scenario: str) -> int:
    """The paper's number (Fig. 7) of one of :data:`~evofql.experiments.jobs.SCENARIOS`:
    2 for ``s-curve``."""
    if scenario not in SCENARIOS:
        raise ValueError(f"unknown scenario {scenario!r}; the paper's are "
                         f"{', '.join(SCENARIOS)}")
    return SCENARIOS.index(scenario) + 1


def scenario_name(scenario: str) -> str:
    """``Scenario 2`` for ``s-curve``: the paper's name of a scenario; a scenario file's
    stem (``zigzag`` for ``heldout/zigzag.yaml``)."""
    if is_scenario_file(scenario):
        return scenario_group(scenario)
    return f"Scenario {scenario_number(scenario)}"


@dataclass(frozen=True)
class ModelRow:
    """A row: one model of Table III, or in Table V our from-scratch baseline of one, or in
    Tables III–IV a fidelity row: the preset's model with another flow method."""

    reward: str
    """``r0`` or ``r1`` (Section III-C)."""
    evolution: bool
    """Whether the evolutionary layer breeds Q-tables (Section III-D)."""
    scratch_baseline: bool = False
    """A Table V row of runs from scratch on the target scenario (Table III's runs), beside
    the transferred ones: ours, the paper's Table V has no such rows."""
    flow_method: str | None = None
    """The flow method of a fidelity row's runs (``classic``: the paper's own perception,
    Section III-A); None: the preset's own."""

    @property
    def label(self) -> str:
        """``R1 evo``, ``R0 non evo``, ``R1 evo, from scratch (ours)``, ``R1 evo, classic HS
        flow (the paper's perception)``."""
        label = f"{self.reward.upper()} {'evo' if self.evolution else 'non evo'}"
        if self.scratch_baseline:
            label += ", from scratch (ours)"
        if self.flow_method is not None:
            label += f", {self.flow_method} HS flow"
            if self.flow_method == PAPER_FLOW_METHOD:
                label += " (the paper's perception)"
        return label


@dataclass(frozen=True)
class ScenarioColumn:
    """A column of Tables III–IV: one scenario, the paper's or a scenario file as the plan
    gives it."""

    scenario: str

    @property
    def label(self) -> str:
        """``Scenario 1 (curve)``; a file's: ``zigzag (heldout/zigzag.yaml)``."""
        return f"{scenario_name(self.scenario)} ({self.scenario})"

    @property
    def group(self) -> str:
        """The directory of the column's runs under ``runs/<preset>/``."""
        return scenario_group(self.scenario)

    @property
    def in_paper(self) -> bool:
        """Whether the column is one of the paper's scenarios, not a scenario file."""
        return not is_scenario_file(self.scenario)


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
