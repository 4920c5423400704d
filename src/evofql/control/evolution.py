"""The evolutionary correction of the Q-tables (Section III.B, eq. (7)).

At the end of every attempt its q table is archived with its score, the smallest distance to
the target the robot reached in that attempt (smaller is better). When training stalls, the
live table is replaced by a child of the best archived tables: their element-wise mean times
a matrix of independent uniform factors in [0.95, 1.05] (eq. (7), :func:`breed`).

The paper triggers this "in the case that the system's performance during training
decreases" and says no more. Our trigger (docs/design.md, "What the paper leaves open"), as held by
:class:`EvolutionaryCorrection`: a counter of consecutive attempts whose score is no better
(not strictly smaller) than the best score of all earlier attempts. An attempt that improves
the best resets it to 0; any other adds 1. When it reaches ``patience`` (3) and the archive
holds at least ``parents`` (3) tables, the child of the ``parents`` best is bred, it becomes
the live table for the next attempt, and the counter restarts at 0. The first attempt
always improves on "no best yet".

The score saturates at the success radius: once an attempt has reached the target, later
successes can hardly improve the closest approach, so the counter above runs up through
successful attempts and breeding replaces tables that already succeed. With
``success_resets_patience`` (the ``evofql`` preset's trigger), a successful attempt counts
as no decrease: it resets the counter to 0 like an improvement, so a table whose last attempt
succeeded is never replaced at its end, and only ``patience`` failures in a row after the
last success or improvement breed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any, Literal, get_args

import numpy as np


def breed(
    parents: Sequence[np.ndarray],
    rng: np.random.Generator,
    *,
    low: float = 0.95,
    high: float = 1.05,
) -> np.ndarray:
    """The child of eq. (7): the parents' element-wise mean times uniform factors.

    child = (Q₁ + … + Qₙ)/n × R_rand, with every cell of R_rand drawn independently from
    U[low, high) (the paper: "a random value within the range of 0.95 and 1.05").

    Parameters
    ----------
    parents : sequence of ndarray, all of one shape
        The parent q tables (the paper's three best); not modified.
    rng : numpy.random.Generator
        Source of the mutation factors (one draw per cell).
    low, high : float
        Range of the mutation factors.

    Returns
    -------
    child : ndarray, the parents' shape
    """
    if len(parents) == 0:
        raise ValueError("breed needs at least one parent")
    stacked = np.stack([np.asarray(parent, dtype=float) for parent in parents])
    mean = stacked.mean(axis=0)
    return mean * rng.uniform(low, high, size=mean.shape)


Score = Literal["closest", "relative"]
SCORES: tuple[str, ...] = get_args(Score)
"""The scores an attempt can be archived with (:attr:`EvolutionSettings.score`)."""


def attempt_score(kind: str, closest_m: float, start_m: float) -> float:
    """An attempt's score of :attr:`EvolutionSettings.score` ``kind``: its closest approach to
    the target (m), or that over its start's distance to the target (``start_m`` > 0)."""
    if kind == "relative":
        return closest_m / start_m
    return closest_m


@dataclass(frozen=True)
class EvolutionSettings:
    """Settings of the evolutionary correction (Section III.B)."""

    enabled: bool = True
    """Whether children are bred at all ("evo" against "non evo" in Tables III–V)."""
    parents: int = 3
    """How many of the best archived tables are averaged (the paper's three)."""
    patience: int = 3
    """Consecutive attempts without a new best score that trigger a child (our default)."""
    success_resets_patience: bool = False
    """Count a successful attempt as no decrease: it resets the trigger's counter like a new
    best score (module docstring); False (the paper's presets): only a new best does."""
    low: float = 0.95
    """Smallest mutation factor of eq. (7)."""
    high: float = 1.05
    """Largest mutation factor of eq. (7)."""
    score: Score = "closest"
    """What an attempt scores, smaller being better: "closest", the paper's, its closest
    approach to the target (m); "relative", that over its start's distance to the target,
    a share comparable between layouts of other sizes (a run that draws a new layout every
    attempt), 0 at the target, 1 for no progress (:func:`attempt_score`)."""

    def __post_init__(self) -> None:
        if self.score not in SCORES:
            raise ValueError(f"evolution score must be one of {', '.join(SCORES)}, got "
                             f"{self.score!r}")
        if self.parents < 1:
            raise ValueError(f"parents must be >= 1, got {self.parents}")
        if self.patience < 1:
            raise ValueError(f"patience must be >= 1, got {self.patience}")
        if not self.low <= self.high:
            raise ValueError(f"low must be <= high, got {self.low} > {self.high}")


@dataclass(frozen=True)
class ArchiveEntry:
    """One archived attempt."""

    attempt: int
    """Index of the attempt (as the training loop counts them)."""
    score: float
    """Smallest distance to the target reached in the attempt (m); smaller is better."""
    q: np.ndarray
    """The q table at the end of the attempt, shape (num_rules, num_actions)."""


@dataclass(frozen=True)
class BreedEvent:
    """A child bred at the end of an attempt; it is the live table from the next attempt."""

    attempt: int
    """The attempt after which the child was bred."""
    parent_attempts: tuple[int, ...]
    """The attempts whose tables were the parents, best first."""
    parent_scores: tuple[float, ...]
    """Their scores (m), in the same order."""

    def to_dict(self) -> dict[str, Any]:
        """The event as plain lists and numbers, for the results."""
        return {
            "attempt": self.attempt,
            "parent_attempts": list(self.parent_attempts),
            "parent_scores": list(self.parent_scores),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> BreedEvent:
        return cls(
            attempt=int(data["attempt"]),
            parent_attempts=tuple(int(a) for a in data["parent_attempts"]),
            parent_scores=tuple(float(s) for s in data["parent_scores"]),
        )


def _rank(entry: ArchiveEntry) -> tuple[float, int]:
    """Smallest score first; ties go to the earlier attempt."""
    return (entry.score, entry.attempt)


class Archive:
    """The q tables at the end of each attempt, with their scores.

    With a ``capacity`` it keeps only that many, the best (:meth:`best`'s ranking): all that
    eq. (7) can use when it breeds from the ``capacity`` best. :meth:`best` of at most
    ``capacity`` entries then gives what an unbounded archive gives, and the archive, and a
    checkpoint holding it, stays the same size however long the run.
    """

    def __init__(self, capacity: int | None = None) -> None:
        self.capacity = capacity
        self._entries: list[ArchiveEntry] = []

    def __len__(self) -> int:
        return len(self._entries)

    def add(self, attempt: int, score: float, q: np.ndarray) -> None:
        """Archive a copy of ``q`` as attempt ``attempt`` with ``score`` (m)."""
        score = float(score)
        if np.isnan(score):
            raise ValueError(f"score of attempt {attempt} is NaN")
        self._entries.append(ArchiveEntry(int(attempt), score, np.array(q, dtype=float)))
        if self.capacity is not None and len(self._entries) > self.capacity:
            self._entries = sorted(self._entries, key=_rank)[:self.capacity]

    def best(self, k: int = 3) -> list[ArchiveEntry]:
        """The ``k`` entries of smallest score, best first; ties go to the earlier attempt.

        Fewer than ``k`` if fewer are archived. The entries' tables are copies.
        """
        if self.capacity is not None and k > self.capacity:
            raise ValueError(f"the archive keeps the {self.capacity} best, asked for {k}")
        ranked = sorted(self._entries, key=_rank)
        return [ArchiveEntry(e.attempt, e.score, e.q.copy()) for e in ranked[:k]]

    def state_dict(self) -> dict[str, Any]:
        """The archive as plain lists and numbers (JSON-safe, exact for float64)."""
        return {
            "attempts": [entry.attempt for entry in self._entries],
            "scores": [entry.score for entry in self._entries],
            "q_tables": [entry.q.tolist() for entry in self._entries],
        }

    @classmethod
    def from_state(cls, state: dict[str, Any], capacity: int | None = None) -> Archive:
        """Rebuild an archive saved with :meth:`state_dict` (one saved unbounded, by an
        earlier evofql, is cut to ``capacity`` as it is read)."""
        archive = cls(capacity)
        for attempt, score, q in zip(
            state["attempts"], state["scores"], state["q_tables"], strict=True
        ):
            archive.add(attempt, score, np.array(q, dtype=float))
        return archive


class EvolutionaryCorrection:
    """The archive and the trigger of Section III.B, called once at the end of each attempt.

    Parameters
    ----------
    settings : EvolutionSettings
    rng : numpy.random.Generator
        Source of the mutation factors; checkpoint its ``bit_generator.state`` beside
        :meth:`state_dict` to resume bit for bit.

    Attributes
    ----------
    archive : Archive
        The ``settings.parents`` best of the attempts' final tables, all eq. (7) breeds from
        (kept also when ``settings.enabled`` is False).
    best_score : float or None
        The best (smallest) score so far; None before the first attempt.
    attempts_without_improvement : int
        The trigger's counter (see the module docstring).
    events : list of BreedEvent
        Every child bred so far.
    """

    def __init__(self, settings: EvolutionSettings, rng: np.random.Generator) -> None:
        self.settings = settings
        self.rng = rng
        self.archive = Archive(capacity=settings.parents)
        self.best_score: float | None = None
        self.attempts_without_improvement = 0
        self.events: list[BreedEvent] = []

    def end_attempt(
        self, attempt: int, q: np.ndarray, score: float, *, succeeded: bool = False
    ) -> tuple[np.ndarray, BreedEvent | None]:
        """Archive the attempt and decide the live table for the next one.

        Parameters
        ----------
        attempt : int
            Index of the attempt that just ended.
        q : ndarray, shape (num_rules, num_actions)
            Its q table at the end; not modified.
        score : float
            The smallest distance to the target reached in it (m).
        succeeded : bool
            Whether it reached the goal (read only with ``success_resets_patience``).

        Returns
        -------
        q_next : ndarray
            The table to train with in the next attempt: a copy of ``q``, or the child.
        event : BreedEvent or None
            What was bred, if anything.
        """
        self.archive.add(attempt, score, q)
        if self.best_score is None or score < self.best_score:
            self.best_score = float(score)
            self.attempts_without_improvement = 0
        elif succeeded and self.settings.success_resets_patience:
            self.attempts_without_improvement = 0
        else:
            self.attempts_without_improvement += 1
        settings = self.settings
        if not (
            settings.enabled
            and self.attempts_without_improvement >= settings.patience
            and len(self.archive) >= settings.parents
        ):
            return np.array(q, dtype=float), None
        parents = self.archive.best(settings.parents)
        child = breed([p.q for p in parents], self.rng, low=settings.low, high=settings.high)
        event = BreedEvent(
            attempt=int(attempt),
            parent_attempts=tuple(p.attempt for p in parents),
            parent_scores=tuple(p.score for p in parents),
        )
        self.events.append(event)
        self.attempts_without_improvement = 0
        return child, event

    def state_dict(self, *, events: bool = True) -> dict[str, Any]:
        """The state as plain lists and numbers (JSON-safe, exact for float64); without
        ``events``, their number (``num_events``) instead of the list, which grows with the
        run (a run's checkpoint: the children are in its ``evolution.csv``)."""
        state = {
            "settings": asdict(self.settings),
            "archive": self.archive.state_dict(),
            "best_score": self.best_score,
            "attempts_without_improvement": self.attempts_without_improvement,
        }
        if events:
            return {**state, "events": [event.to_dict() for event in self.events]}
        return {**state, "num_events": len(self.events)}

    @classmethod
    def from_state(
        cls, state: dict[str, Any], *, rng: np.random.Generator
    ) -> EvolutionaryCorrection:
        """Rebuild from :meth:`state_dict` (restore ``rng``'s state separately)."""
        correction = cls(EvolutionSettings(**state["settings"]), rng)
        correction.archive = Archive.from_state(state["archive"],
                                                capacity=correction.settings.parents)
        correction.best_score = state["best_score"]
        correction.attempts_without_improvement = int(state["attempts_without_improvement"])
        correction.events = [BreedEvent.from_dict(event) for event in state["events"]]
        return correction
