"""Rewards: R0 of the earlier work [31] and R1 of Table II (Section III.A).

A reward function sees one control step as a :class:`SensorStep` (the sonars and the
distance to the target before and after the step, and whether the step ended in a collision
or at the target) and returns a float. The Gymnasium environment and the training loop take
any :class:`RewardFunction`; :func:`make_reward` builds one by name.

- R0 (:func:`r0`, :class:`R0Reward`): −2α on a collision, +α otherwise; it "judges only if
  the robot has collided or not" (docs/design.md, "What the paper leaves open").
- R1 (:func:`r1`, :class:`R1Reward`): Table II, from the four central sonars
  (:data:`evofql.world.robot.CENTRAL_SONARS`) and the distance to the target. Its defaults are the
  table exactly as written (preset ``paper``); ``d_max_cap`` and ``progress_gain`` are the
  two changes of preset ``tuned`` (docs/design.md, "Two presets"): :meth:`R1Settings.paper`,
  :meth:`R1Settings.tuned`.

Neither reward gives a bonus for reaching the target as the paper writes them (reaching it
only ends the attempt); ``R1Settings.success_bonus`` adds one, a setting of ours (0 in every
preset), the only reader of ``SensorStep.success``. ``R1Settings.approach_range_m``, ours
too (None in every preset), limits condition 3 to readings below a distance;
``R1Settings.progress_from`` "closest" (ours; "previous", Table II's, in every preset) pays
the progress term for new closest approaches only.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, Protocol, get_args

import numpy as np

from evofql.world.robot import CENTRAL_SONARS, NO_DETECTION, SONAR_RANGE_M

ALPHA = 1e-5
"""α of Table II, the unit of both rewards."""
COLLISION_DISTANCE_M = 0.14
"""d_l of Table II: a central sonar at or below it is a collision."""
TUNED_PROGRESS_GAIN = 500.0
"""Gain on R1's progress term in preset ``tuned``: one step of progress is then worth ≈ α."""
TARGET_DISTANCE_FLOOR_M = 1e-3
"""Smallest dt used as the divisor of R1's progress term (pdt − dt)/dt.

At dt = 0 (the robot exactly on the target) the term is undefined; dividing by this floor
instead keeps the reward finite and positive for a step onto the target. Every success
radius (0.3 m, or 10 % of the start distance) is far above it, so it never changes a reward
of the paper's scenarios.
"""


ProgressReference = Literal["previous", "closest"]
"""The values of :attr:`R1Settings.progress_from`."""
PROGRESS_REFERENCES = get_args(ProgressReference)


@dataclass(frozen=True)
class SensorStep:
    """What a reward may look at for one control step."""

    sonar_prev: np.ndarray
    """The 16 sonar ranges before the step (m; 999 = nothing detected)."""
    sonar: np.ndarray
    """The 16 sonar ranges after the step."""
    target_distance_prev: float
    """Distance from the robot to the target before the step (m): pdt in Table II."""
    target_distance: float
    """Distance to the target after the step (m): dt in Table II."""
    collision: bool
    """The step ended in a collision (central sonar ≤ d_l, or the body touched a wall)."""
    success: bool
    """The step ended at the target (the scenario's success rule)."""
    collision_distance_m: float = COLLISION_DISTANCE_M
    """d_l of Table II, as the env that flagged ``collision`` used it (one owner:
    :attr:`evofql.learners.fql.config.TrainConfig.collision_distance_m`)."""
    closest_distance_prev: float | None = None
    """The closest the robot had come to the target in the attempt before the step (m; the
    start's distance at the first step); None where the caller does not track it."""


class RewardFunction(Protocol):
    """Anything that turns one control step into a scalar reward."""

    def __call__(self, step: SensorStep) -> float: ...


def r0(collision: bool, *, alpha: float = ALPHA) -> float:
    """Reward R0 of [31]: −2α on a collision, +α otherwise.

    Parameters
    ----------
    collision : bool
        The step ended in a collision.
    alpha : float
        α, the reward unit (Table II's 1e-5, so that R0 and R1 share a scale).
    """
    return -2.0 * alpha if collision else alpha


def r1(
    d_min: float,
    pd_min: float,
    d_max: float,
    target_distance: float,
    target_distance_prev: float,
    *,
    alpha: float = ALPHA,
    d_l: float = COLLISION_DISTANCE_M,
    d_max_cap: float | None = None,
    progress_gain: float = 1.0,
    approach_range_m: float | None = None,
) -> float:
    """Reward R1 of Table II, its three conditions checked in the table's order.

    1. d_min ≤ d_l: −2α.
    2. d_min ≥ pd_min or d_min ≥ 999: α + g α (pdt − dt)/dt.
    3. d_min ≤ pd_min: −α d_max/d_min + g α (pdt − dt)/dt.

    (Table II's dt and pdt are the distances to the target after and before the step, not a
    time step: ``target_distance`` and ``target_distance_prev`` here.)

    g is ``progress_gain`` (1 in the paper). A tie d_min = pd_min meets condition 2 first,
    so condition 3 is reached only when d_min < pd_min; for numbers it always holds then.

    Parameters
    ----------
    d_min : float
        Smallest reading of the four central sonars after the step (m; 999 = nothing).
    pd_min : float
        The same before the step ("on the previous execution loop").
    d_max : float
        Largest reading of the four central sonars after the step (m; 999 if one of them
        sees nothing, as the paper writes it).
    target_distance, target_distance_prev : float
        dt and pdt of Table II: the distance to the target after and before the step (m),
        both ≥ 0. The divisor dt is floored at :data:`TARGET_DISTANCE_FLOOR_M`, so dt = 0
        gives a finite reward.
    alpha : float
        α of Table II.
    d_l : float
        Collision threshold d_l of Table II (m).
    d_max_cap : float or None
        If set, every reading is capped at this value before d_max is taken, i.e.
        d_max ← min(d_max, cap) (preset ``tuned``: the 1 m sonar range). The cap touches only
        d_max: the comparisons of d_min with d_l, pd_min and 999 use the readings as given,
        so condition 2's "nothing detected" clause keeps its meaning. For real readings
        (≤ the sonar range, or 999) capping d_min and pd_min as well would pick the same
        condition, except a reading of exactly the range against a previous 999.
    progress_gain : float
        g, the factor on the progress term α (pdt − dt)/dt (preset ``tuned``: 500).
    approach_range_m : float or None
        If set, condition 3 applies only where d_min is below this distance (m): a nearest
        reading at or beyond it meets condition 2, as "nothing detected" does. None (the
        paper's): condition 3 for any reading less than pd_min.

    Returns
    -------
    reward : float
    """
    dt, pdt = target_distance, target_distance_prev
    if not (dt >= 0 and pdt >= 0):
        raise ValueError(f"target distances must be >= 0, got dt={dt}, pdt={pdt}")
    if d_min <= d_l:
        return -2.0 * alpha
    progress = progress_gain * alpha * (pdt - dt) / max(dt, TARGET_DISTANCE_FLOOR_M)
    out_of_range = approach_range_m is not None and d_min >= approach_range_m
    if d_min >= pd_min or d_min >= NO_DETECTION or out_of_range:
        return alpha + progress
    if d_min <= pd_min:
        if d_max_cap is not None:
            d_max = min(d_max, d_max_cap)
        return -alpha * d_max / d_min + progress
    raise ValueError(f"sonar distances must be numbers, got d_min={d_min}, pd_min={pd_min}")


@dataclass(frozen=True)
class R0Settings:
    """Settings of reward R0."""

    reward_unit: float = ALPHA
    """α of Table II: the reward unit."""


@dataclass(frozen=True)
class R1Settings:
    """Settings of reward R1 (Table II); the defaults are preset ``paper``."""

    reward_unit: float = ALPHA
    """α of Table II: the reward unit (not the flow's smoothness α of eq. (1))."""
    d_max_cap: float | None = None
    """Cap on every reading before d_max is taken (m); None = uncapped, 999 included."""
    progress_gain: float = 1.0
    """Factor on the progress term α (pdt − dt)/dt."""
    success_bonus: float = 0.0
    """Added to the reward of the step that reaches the target, in units of α (0, the
    paper's: none). R1 pays a step for not nearing a wall, so an attempt that goes on
    earns more than one that ends at the target; learning across layouts, the tables got
    worse at reaching it the longer they learned (docs/navigator.md)."""

    progress_from: ProgressReference = "previous"
    """What R1's progress term measures the step's approach from: ``"previous"``, Table II's
    pdt, the distance before the step (a step away from the target is charged as much as
    one toward it is paid); ``"closest"``, the closest distance of the attempt before the
    step: only a new closest approach is paid, and nothing is charged for moving away, so a
    detour round an obstacle between the robot and the target costs no progress (the
    record Bug2 leaves a boundary by, and the stall mode's seek and follow are told by)."""
    approach_range_m: float | None = None
    """Condition 3 only where the nearest central sonar reads below this distance (m);
    None, the paper's: at any reading. Table II charges every step that brings the
    nearest reading down, a wall 0.9 m away as much as one 0.2 m away, so a robot that
    drives on toward the target past walls in range is charged where one turning on the
    spot is paid (docs/navigator.md, "Condition 3 within a range")."""

    def __post_init__(self) -> None:
        if self.progress_from not in PROGRESS_REFERENCES:
            raise ValueError(f"progress_from must be one of {', '.join(PROGRESS_REFERENCES)}, "
                             f"got {self.progress_from!r}")
        if self.approach_range_m is not None and not self.approach_range_m > 0:
            raise ValueError(f"approach_range_m must be > 0 or None, got "
                             f"{self.approach_range_m}")
        if self.d_max_cap is not None and not self.d_max_cap > 0:
            raise ValueError(f"d_max_cap must be > 0 or None, got {self.d_max_cap}")
        if not self.success_bonus >= 0:
            raise ValueError(f"success_bonus must be >= 0, got {self.success_bonus}")

    @classmethod
    def paper(cls) -> R1Settings:
        """Table II exactly as written."""
        return cls()

    @classmethod
    def tuned(cls) -> R1Settings:
        """Readings capped at the sonar range and the progress term × 500 (docs/design.md)."""
        return cls(d_max_cap=SONAR_RANGE_M, progress_gain=TUNED_PROGRESS_GAIN)


@dataclass(frozen=True)
class R0Reward:
    """R0 over a :class:`SensorStep`: −2α if ``step.collision``, +α otherwise."""

    settings: R0Settings = field(default_factory=R0Settings)

    def __call__(self, step: SensorStep) -> float:
        return r0(step.collision, alpha=self.settings.reward_unit)


@dataclass(frozen=True)
class R1Reward:
    """R1 over a :class:`SensorStep`, from the four central sonars (indices 2–5).

    d_min and d_max are the smallest and largest of ``step.sonar[CENTRAL_SONARS]``, pd_min the
    smallest of ``step.sonar_prev[CENTRAL_SONARS]``, dt and pdt the target distances after and
    before the step. A step flagged ``collision`` gets −2α even when the central sonars read
    more than d_l (a body contact the sonars cannot see): condition 1 of Table II, extended
    to every collision. A step flagged ``success`` gets ``success_bonus`` α on top.
    """

    settings: R1Settings = field(default_factory=R1Settings)

    def __call__(self, step: SensorStep) -> float:
        if step.collision:
            return -2.0 * self.settings.reward_unit
        central = list(CENTRAL_SONARS)
        readings = np.asarray(step.sonar, dtype=float)[central]
        readings_prev = np.asarray(step.sonar_prev, dtype=float)[central]
        reward = r1(
            float(readings.min()),
            float(readings_prev.min()),
            float(readings.max()),
            float(step.target_distance),
            self._progress_reference(step),
            alpha=self.settings.reward_unit, d_l=step.collision_distance_m,
            d_max_cap=self.settings.d_max_cap, progress_gain=self.settings.progress_gain,
            approach_range_m=self.settings.approach_range_m,
        )
        if step.success and self.settings.success_bonus:
            reward += self.settings.success_bonus * self.settings.reward_unit
        return reward

    def _progress_reference(self, step: SensorStep) -> float:
        """pdt of the progress term: the distance before the step, or (``progress_from``
        "closest") the attempt's closest before it where the step comes nearer, else dt
        itself (no progress, no charge)."""
        if self.settings.progress_from == "previous":
            return float(step.target_distance_prev)
        if step.closest_distance_prev is None:
            raise ValueError("progress_from 'closest' needs the step's "
                             "closest_distance_prev (the env tracks it)")
        return max(float(step.closest_distance_prev), float(step.target_distance))


REWARD_NAMES = ("r0", "r1")


def make_reward(name: str, **settings: float | None) -> R0Reward | R1Reward:
    """The reward called ``name`` ("r0" or "r1"), its settings given by keyword.

    The keywords are the fields of :class:`R0Settings` or :class:`R1Settings`; e.g.
    ``make_reward("r1", **asdict(R1Settings.tuned()))``.
    """
    if name == "r0":
        return R0Reward(R0Settings(**settings))
    if name == "r1":
        return R1Reward(R1Settings(**settings))
    raise ValueError(f"unknown reward {name!r}; expected one of {', '.join(REWARD_NAMES)}")
