"""A learned controller as a picture: each fuzzy rule's greedy action (``evofql view-table``).

A Q-table's rows are the controller's rules (Section II.C), named by ``qtable.json``'s
``rules`` (:attr:`~evofql.perception.pipeline.PerceptionSettings.rule_labels`): Table I's
flow rule (``TDT``: thin / dense per region, left to right), then, where the perception has
them, the front sonars' pattern (``FNF``: far / near on the left, ahead, right), the target's
bearing set (``L``, ``A``, ``R``) and the seek / follow mode (``S``, ``F``), joined by ``/``.
The picture has a panel per mode (rows) and bearing set (columns); in each, the flow rules
run down and the sonar patterns across, and a cell is coloured by its rule's greedy action
(the largest Q, the choice of eq. (5) at ε = 0 when that rule alone fires) and marked with
the action's number. A rule whose actions all still have one value (the start's: a state
the run never learned in, or one whose values stayed tied) is grey: the controller has no
preference there.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.patches import Patch

from evofql.perception.sonar_sets import SONAR_SET_LABELS
from evofql.perception.stall import STALL_LABELS

ACTION_COLOURS = ("#2ca02c", "#1f77b4", "#ff7f0e", "#d62728")
"""a1 forward, a2 left, a3 right, a4 back then turn right."""
NO_PREFERENCE = "#d9d9d9"
BEARING_NAMES = {"LL": "far left", "L": "left", "A": "ahead", "R": "right", "RR": "far right"}
MODE_NAMES = {"S": "seek", "F": "follow"}


@dataclass(frozen=True)
class RuleGrid:
    """A table's rules arranged by their parts; each part's values in the table's order."""

    flow: tuple[str, ...]
    sonar: tuple[str, ...]
    """The sonar patterns; ``("",)`` where the rules have none (so for the bearing and
    mode)."""
    bearing: tuple[str, ...]
    mode: tuple[str, ...]
    index: dict[tuple[str, str, str, str], int]
    """Each (flow, sonar, bearing, mode) rule's row in the table."""


def _kind(values: set[str]) -> str:
    """Which part of a rule's label holds ``values`` (the label's parts after the flow's)."""
    if values <= set(STALL_LABELS):
        return "mode"
    if values <= set(BEARING_NAMES):
        return "bearing"
    if all(len(v) == 3 and set(v) <= set(SONAR_SET_LABELS) for v in values):
        return "sonar"
    raise ValueError(f"rule labels with parts {sorted(values)}: neither sonar patterns, "
                     "bearing sets nor modes")


def rule_grid(rules: list[str]) -> RuleGrid:
    """The rules' parts (module docstring); ``ValueError`` for labels of another shape."""
    split = [rule.split("/") for rule in rules]
    if len({len(parts) for parts in split}) != 1:
        raise ValueError("the rules' labels do not all have the same parts")
    kinds = ["flow", *(_kind({parts[k] for parts in split}) for k in range(1, len(split[0])))]
    if len(set(kinds)) != len(kinds):
        raise ValueError(f"rule labels with the parts {'/'.join(kinds)}")
    ordered = {kind: [] for kind in ("flow", "sonar", "bearing", "mode")}
    index = {}
    for row, parts in enumerate(split):
        named = dict.fromkeys(("flow", "sonar", "bearing", "mode"), "")
        named.update(zip(kinds, parts, strict=True))
        for kind, value in named.items():
            if value not in ordered[kind]:
                ordered[kind].append(value)
        key = (named["flow"], named["sonar"], named["bearing"], named["mode"])
        if key in index:
            raise ValueError(f"the rule {rules[row]} is named twice")
        index[key] = row
    if len(index) != np.prod([len(values) for values in ordered.values()]):
        raise ValueError("the rules are not every combination of their parts")
    return RuleGrid(*(tuple(ordered[kind]) for kind in ("flow", "sonar", "bearing", "mode")),
                    index=index)


def greedy_actions(q: np.ndarray) -> np.ndarray:
    """Each rule's greedy action (its largest Q, the first of ties), or −1 where every
    action has the same value (no preference)."""
    q = np.asarray(q, dtype=float)
    return np.where(q.max(axis=1) > q.min(axis=1), q.argmax(axis=1), -1)


def plot_qtable(rules: list[str], actions: list[str], q: np.ndarray, path: Path,
                title: str) -> Path:
    """Draw the table (module docstring) into ``path``; return it."""
    grid = rule_grid(rules)
    greedy = greedy_actions(q)
    rows, cols = len(grid.mode), len(grid.bearing)
    width = max(4.0, 1.2 + cols * (0.32 * len(grid.sonar) + 0.9))
    height = 2.4 + rows * (0.3 * len(grid.flow) + 0.8)
    fig, axes = plt.subplots(rows, cols, figsize=(width, height), dpi=120, squeeze=False)
    colours = ListedColormap([NO_PREFERENCE, *ACTION_COLOURS[:len(actions)]])
    for r, mode in enumerate(grid.mode):
        for c, bearing in enumerate(grid.bearing):
            ax = axes[r, c]
            cell = np.array([[greedy[grid.index[(flow, sonar, bearing, mode)]]
                              for sonar in grid.sonar] for flow in grid.flow])
            ax.imshow(cell + 1, cmap=colours, vmin=0, vmax=len(actions), aspect="equal")
            for (i, j), action in np.ndenumerate(cell):
                if action >= 0:
                    ax.text(j, i, str(action + 1), ha="center", va="center", fontsize=6,
                            color="white")
            ax.set_yticks(range(len(grid.flow)), grid.flow, fontsize=6, family="monospace")
            ax.set_xticks(range(len(grid.sonar)), grid.sonar, fontsize=6, family="monospace",
                          rotation=90)
            if c:
                ax.set_yticklabels([])
            if r < rows - 1:
                ax.set_xticklabels([])
            parts = [f"target {BEARING_NAMES[bearing]}"] if bearing else []
            parts += [MODE_NAMES[mode]] if mode else []
            ax.set_title(", ".join(parts), fontsize=8)
    if grid.sonar != ("",):
        fig.supxlabel("front sonars, left / ahead / right (F far, N near)", fontsize=8,
                      y=0.05)
    fig.supylabel("flow, regions left to right (T thin, D dense)", fontsize=8)
    learned = int(np.sum(greedy >= 0))
    fig.suptitle(f"{title}\ngreedy action of each rule; {learned} of {len(rules)} rules "
                 "with a preference", fontsize=9)
    handles = [Patch(color=colour, label=f"{k + 1}: {name}")
               for k, (colour, name) in enumerate(zip(ACTION_COLOURS, actions, strict=False))]
    handles.append(Patch(color=NO_PREFERENCE, label="no preference"))
    one_line = width >= 8
    fig.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 0.0),
               ncol=len(handles) if one_line else 2, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, 0.07 if one_line else 0.14, 1, 1))
    fig.savefig(path)
    plt.close(fig)
    return path

