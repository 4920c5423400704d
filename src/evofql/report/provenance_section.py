"""The report's provenance section: which versions made the reproduction and its runs.

``plan.json`` holds the provenance (:func:`evofql.training.provenance.provenance`) of the last
``evofql reproduce`` on its directory, and every run's ``config.json`` that of the process
that started the run, read through :meth:`evofql.training.run_dir.RunDir.read_provenance`.
A reproduction resumed with another version of the package or of a library mixes runs of
both; results are bit-for-bit reproducible only between equal versions, so the report says
which runs differ, and in what.
"""

from __future__ import annotations

import html
import json
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from evofql.training.run_dir import RunDir

LABELS = {"evofql": "evofql", "git_commit": "commit", "python": "Python", "mujoco": "MuJoCo",
          "numpy": "NumPy", "numba": "numba", "gymnasium": "Gymnasium", "renderer": "OpenGL"}
"""Display names of the provenance keys, in display order; other keys follow by name."""
MAX_KEYS_SHOWN = 3
"""Run keys named per group of runs that differ from the reproduction."""


@dataclass(frozen=True)
class ProvenanceCheck:
    """The reproduction's provenance, and the runs whose provenance differs from it."""

    plan: dict[str, Any] | None
    """``plan.json``'s provenance; None where it records none."""
    num_runs: int
    """Runs compared."""
    differing: tuple[tuple[dict[str, Any] | None, tuple[str, ...]], ...]
    """(a provenance, the keys of the runs made with it), for every provenance other than
    :attr:`plan`'s, most runs first; None: the run's ``config.json`` records none."""


def check_provenance(plan: dict[str, Any] | None, runs: Mapping[str, RunDir]
                     ) -> ProvenanceCheck:
    """Group ``runs`` (key → run directory) by provenance and keep the groups that differ
    from ``plan``."""
    groups: dict[str, tuple[dict[str, Any] | None, list[str]]] = {}
    for key, run in runs.items():
        found = run.read_provenance()
        groups.setdefault(json.dumps(found, sort_keys=True), (found, []))[1].append(key)
    differing = sorted(((found, tuple(keys)) for found, keys in groups.values()
                        if found != plan), key=lambda group: -len(group[1]))
    return ProvenanceCheck(plan, len(runs), tuple(differing))


def _shown(value: Any) -> str:
    """A recorded value; None (no git checkout, a library not installed) as ``unknown``."""
    return "unknown" if value is None else str(value)


def _ordered(provenance: dict[str, Any]) -> list[str]:
    return [k for k in LABELS if k in provenance] + sorted(set(provenance) - set(LABELS))


def _differences(found: dict[str, Any] | None, plan: dict[str, Any] | None) -> str:
    if found is None:
        return "no provenance recorded"
    if plan is None:
        return ", ".join(f"{LABELS.get(k, k)} {_shown(found[k])}" for k in _ordered(found))
    keys = _ordered({**plan, **found})
    return ", ".join(f"{LABELS.get(k, k)} {_shown(found.get(k))} "
                     f"(reproduction: {_shown(plan.get(k))})"
                     for k in keys if found.get(k) != plan.get(k))


def provenance_html(check: ProvenanceCheck) -> str:
    """The section: the reproduction's versions, then agreement or the runs that differ."""
    parts = ["<h2>Provenance</h2>"]
    if check.plan is None:
        parts.append("<p>plan.json records no provenance (made by an evofql that did not "
                     "record it).</p>")
    else:
        cells = "".join(f"<tr><th>{html.escape(LABELS.get(k, k))}</th>"
                        f"<td>{html.escape(_shown(check.plan[k]))}</td></tr>"
                        for k in _ordered(check.plan))
        parts.append(f"<p>The reproduction (plan.json) was made with:</p><table>{cells}</table>")
    if not check.differing:
        parts.append(f"<p>All {check.num_runs} finished runs were made with these versions."
                     "</p>")
    else:
        count = sum(len(keys) for _, keys in check.differing)
        parts.append(f'<p class="disagrees">{count} of {check.num_runs} finished runs differ '
                     "in provenance from the reproduction:</p><ul>")
        for found, keys in check.differing:
            named = ", ".join(keys[:MAX_KEYS_SHOWN]) + (", …" if len(keys) > MAX_KEYS_SHOWN
                                                         else "")
            runs = "1 run" if len(keys) == 1 else f"{len(keys)} runs"
            parts.append(f"<li>{runs} ({html.escape(named)}): "
                         f"{html.escape(_differences(found, check.plan))}</li>")
        parts.append("</ul>")
    parts.append("<p>Runs are bit-for-bit reproducible only between equal versions of these.</p>")
    return "".join(parts)


def provenance_markdown(check: ProvenanceCheck) -> str:
    """The Markdown of :func:`provenance_html`: the versions, then agreement or the runs
    that differ (``docs/results.md``, :mod:`evofql.report.results_doc`)."""
    if check.plan is None:
        lines = ["The plan records no provenance (made by an evofql that did not record it)."]
    else:
        lines = ["Started with: " + ", ".join(f"{LABELS.get(k, k)} {_shown(check.plan[k])}"
                                             for k in _ordered(check.plan)) + "."]
    if not check.differing:
        lines.append(f"All {check.num_runs} finished runs were made with these versions.")
    else:
        count = sum(len(keys) for _, keys in check.differing)
        lines.append(f"{count} of {check.num_runs} finished runs differ in provenance:")
        for found, keys in check.differing:
            named = ", ".join(keys[:MAX_KEYS_SHOWN]) + (", …" if len(keys) > MAX_KEYS_SHOWN
                                                         else "")
            runs = "1 run" if len(keys) == 1 else f"{len(keys)} runs"
            lines.append(f"- {runs} ({named}): {_differences(found, check.plan)}")
    return "\n".join(lines) + "\n"
