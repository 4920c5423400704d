"""Fuzzy Q-learning (Section II.C, Section III.A, Table I, eqs. (2), (4)–(6)).

The FQL of Jouffe (1998) as the paper uses it, over a q table ``q`` of shape
``(num_rules, num_actions)`` (Table I: 8 rules, one per thin/dense combination of the three
image regions, × the 4 actions a1–a4). A state x is given by the rules' normalised firing
strengths ``phi`` (φᵢ = αᵢ(x) / Σⱼ αⱼ(x), shape ``(num_rules,)``, summing to 1), computed by
the fuzzy inference elsewhere. Then:

- each rule i picks an action kᵢ, ε-greedy on its row ``q[i]`` (:func:`choose_rule_actions`);
- the global action is the φ-weighted vote of the rules, argmaxₐ Σᵢ φᵢ [kᵢ = a]
  (:func:`global_action`);
- Q(x, a) = Σᵢ φᵢ q[i, kᵢ] (:func:`q_value`);
- V(x) = Σᵢ φᵢ maxⱼ q[i, j] (:func:`state_value`), the fuzzy form of eq. (2)'s maxₐ Q;
- ΔQ = r + γ V(x′) − Q(x, a), eq. (4), with γ V(x′) dropped on a terminal step
  (:func:`td_error`);
- q[i, kᵢ] ← q[i, kᵢ] + ε ΔQ φᵢ, eqs. (5)–(6) (:func:`td_update`).

The paper writes ε for the learning rate of eqs. (2) and (6); here it is ``learning_rate``,
and ``exploration`` is the ε of ε-greedy. Exploration, γ and the initial q are not given by
the paper; our defaults are in docs/design.md ("What the paper leaves open").

All functions are pure: they never change their inputs and return new arrays. Randomness
comes only from the ``numpy.random.Generator`` passed in, and every call draws the same
number of variates whatever the outcome, so a run is reproducible bit for bit.
:class:`FQLController` holds the live q table and the step awaiting its reward.

References
----------
L. Jouffe, "Fuzzy inference system learning by reinforcement methods," IEEE Trans. Systems,
Man, and Cybernetics, Part C, 28(3), 338–355, 1998.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class FQLSettings:
    """Settings of the fuzzy Q-learning controller."""

    learning_rate: float = 0.2
    """ε in eqs. (2) and (6): step size of the q update (the paper's 0.2)."""
    discount: float = 0.9
    """γ in eqs. (2) and (4): discount of the next state's value (our default)."""
    exploration: float = 0.1
    """Probability that a rule picks a uniformly random action instead of its best (ours)."""
    initial_q: float = 0.0
    """Value of every q entry at the start of training (our default)."""

    def __post_init__(self) -> None:
        if self.learning_rate < 0:
            raise ValueError(f"learning_rate must be >= 0, got {self.learning_rate}")
        if not 0 <= self.discount <= 1:
            raise ValueError(f"discount must be in [0, 1], got {self.discount}")
        if not 0 <= self.exploration <= 1:
            raise ValueError(f"exploration must be in [0, 1], got {self.exploration}")


def _argmax_random_ties(values: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Index of the largest entry along the last axis, uniform at random among exact ties."""
    keys = rng.random(values.shape)
    is_max = values == values.max(axis=-1, keepdims=True)
    return np.argmax(np.where(is_max, keys, -1.0), axis=-1)


def _check_step(q: np.ndarray, phi: np.ndarray, chosen: np.ndarray | None = None) -> None:
    if q.ndim != 2:
        raise ValueError(f"q must have shape (num_rules, num_actions), got {q.shape}")
    if phi.shape != (q.shape[0],):
        raise ValueError(f"phi must have shape ({q.shape[0]},) for q of {q.shape}, got {phi.shape}")
    if chosen is not None:
        if chosen.shape != (q.shape[0],):
            raise ValueError(f"chosen must have shape ({q.shape[0]},), got {chosen.shape}")
        if chosen.min() < 0 or chosen.max() >= q.shape[1]:
            raise ValueError(f"chosen actions must be in 0..{q.shape[1] - 1}, got {chosen}")


def choose_rule_actions(
    q: np.ndarray, *, exploration: float, rng: np.random.Generator
) -> np.ndarray:
    """Each rule's action kᵢ, ε-greedy on its row of q (Section III.A, Table I "max").

    Parameters
    ----------
    q : ndarray, shape (num_rules, num_actions)
        The q table.
    exploration : float
        Probability that a rule takes a uniformly random action (any of them, its best
        included) instead of its best one.
    rng : numpy.random.Generator
        Source of all randomness. Each call draws ``num_rules`` exploration coins,
        ``num_rules`` random actions and ``num_rules × num_actions`` tie-break keys.

    Returns
    -------
    chosen : ndarray of int, shape (num_rules,)
        kᵢ for every rule. The greedy choice is argmaxⱼ q[i, j], uniform at random among
        exact ties (so an all-zero row picks any action with equal chance). Every rule
        chooses, those with φᵢ = 0 too (they weigh nothing in the vote or the update), so
        the number of draws never depends on the state.
    """
    q = np.asarray(q, dtype=float)
    if q.ndim != 2:
        raise ValueError(f"q must have shape (num_rules, num_actions), got {q.shape}")
    num_rules, num_actions = q.shape
    explore = rng.random(num_rules) < exploration
    random_actions = rng.integers(num_actions, size=num_rules)
    greedy_actions = _argmax_random_ties(q, rng)
    return np.where(explore, random_actions, greedy_actions)


def global_action(
    phi: np.ndarray, chosen: np.ndarray, *, num_actions: int, rng: np.random.Generator
) -> int:
    """The global discrete action: the φ-weighted vote of the rules' actions.

    a = argmaxₐ Σᵢ φᵢ [kᵢ = a]. Exact ties between actions (e.g. two rules firing at 0.5 each
    with different actions) are broken uniformly at random; each call draws
    ``num_actions`` tie-break keys from ``rng``.

    Parameters
    ----------
    phi : ndarray, shape (num_rules,)
        Normalised firing strengths φᵢ = αᵢ / Σα.
    chosen : ndarray of int, shape (num_rules,)
        Each rule's action kᵢ (:func:`choose_rule_actions`).
    num_actions : int
        Number of actions (4 in Table I).
    rng : numpy.random.Generator
        Source of the tie-break keys.

    Returns
    -------
    action : int
        Index of the action, 0 = a1 … 3 = a4.
    """
    votes = np.bincount(
        np.asarray(chosen), weights=np.asarray(phi, dtype=float), minlength=num_actions
    )
    return int(_argmax_random_ties(votes, rng))


def select_action(
    q: np.ndarray, phi: np.ndarray, *, exploration: float, rng: np.random.Generator
) -> tuple[int, np.ndarray]:
    """Rules' actions and the global action for one state, in one call.

    Returns
    -------
    action : int
        The global action (:func:`global_action`).
    chosen : ndarray of int, shape (num_rules,)
        Each rule's action kᵢ (:func:`choose_rule_actions`), needed by :func:`td_update`.
    """
    q = np.asarray(q, dtype=float)
    phi = np.asarray(phi, dtype=float)
    _check_step(q, phi)
    chosen = choose_rule_actions(q, exploration=exploration, rng=rng)
    return global_action(phi, chosen, num_actions=q.shape[1], rng=rng), chosen


def q_value(q: np.ndarray, phi: np.ndarray, chosen: np.ndarray) -> float:
    """Q(x, a) = Σᵢ φᵢ q[i, kᵢ]: the value of the rules' chosen actions in state x.

    Parameters
    ----------
    q : ndarray, shape (num_rules, num_actions)
    phi : ndarray, shape (num_rules,)
        Normalised firing strengths of state x.
    chosen : ndarray of int, shape (num_rules,)
        Each rule's action kᵢ.
    """
    q = np.asarray(q, dtype=float)
    phi = np.asarray(phi, dtype=float)
    chosen = np.asarray(chosen)
    _check_step(q, phi, chosen)
    return float(phi @ q[np.arange(q.shape[0]), chosen])


def state_value(q: np.ndarray, phi: np.ndarray) -> float:
    """V(x) = Σᵢ φᵢ maxⱼ q[i, j]: the value of state x under the greedy rules (eq. (4)).

    Parameters
    ----------
    q : ndarray, shape (num_rules, num_actions)
    phi : ndarray, shape (num_rules,)
        Normalised firing strengths of state x.
    """
    q = np.asarray(q, dtype=float)
    phi = np.asarray(phi, dtype=float)
    _check_step(q, phi)
    return float(phi @ q.max(axis=1))


def td_error(
    q: np.ndarray,
    phi: np.ndarray,
    chosen: np.ndarray,
    reward: float,
    phi_next: np.ndarray | None,
    *,
    discount: float = 0.9,
    terminal: bool,
) -> float:
    """ΔQ = r + γ V(x′) − Q(x, a), eq. (4); on a terminal step ΔQ = r − Q(x, a).

    Parameters
    ----------
    q : ndarray, shape (num_rules, num_actions)
        The q table before the update: both Q(x, a) and V(x′) are taken from it.
    phi : ndarray, shape (num_rules,)
        Normalised firing strengths of the state x the action was taken in.
    chosen : ndarray of int, shape (num_rules,)
        Each rule's action kᵢ in x.
    reward : float
        r, the reward observed after the action.
    phi_next : ndarray, shape (num_rules,), or None
        Firing strengths of the next state x′; ignored (and may be None) when ``terminal``.
    discount : float
        γ in eq. (4).
    terminal : bool
        The step ended the task (collision or target): the next state has no value.
        A time-limit truncation is not terminal.
    """
    value_now = q_value(q, phi, chosen)
    if terminal:
        return float(reward) - value_now
    if phi_next is None:
        raise ValueError("phi_next is needed unless the step is terminal")
    return float(reward) + discount * state_value(q, phi_next) - value_now


def td_update(
    q: np.ndarray,
    phi: np.ndarray,
    chosen: np.ndarray,
    reward: float,
    phi_next: np.ndarray | None,
    *,
    learning_rate: float = 0.2,
    discount: float = 0.9,
    terminal: bool,
) -> np.ndarray:
    """The q table after one step: q[i, kᵢ] += ε ΔQ φᵢ, eqs. (4)–(6).

    Only each rule's chosen entry moves, in proportion to how strongly the rule fired.

    Parameters
    ----------
    q : ndarray, shape (num_rules, num_actions)
        The q table before the step; not modified.
    phi, chosen, reward, phi_next, discount, terminal
        As in :func:`td_error`.
    learning_rate : float
        ε in eq. (6) (the paper's 0.2).

    Returns
    -------
    q_next : ndarray, shape (num_rules, num_actions)
        A new array.
    """
    q = np.asarray(q, dtype=float)
    phi = np.asarray(phi, dtype=float)
    chosen = np.asarray(chosen)
    delta = td_error(q, phi, chosen, reward, phi_next, discount=discount, terminal=terminal)
    return _apply_td_error(q, phi, chosen, delta, learning_rate=learning_rate)


def _apply_td_error(
    q: np.ndarray, phi: np.ndarray, chosen: np.ndarray, delta: float, *, learning_rate: float
) -> np.ndarray:
    """A copy of q with q[i, kᵢ] += ε ΔQ φᵢ (eqs. (5)–(6))."""
    q_next = q.copy()
    q_next[np.arange(q.shape[0]), chosen] += learning_rate * delta * phi
    return q_next


@dataclass(frozen=True)
class Transitions:
    """The steps an agent learned from, in order, as :meth:`FQLController.learn` saw them:
    each step's firing strengths ``phi`` and rules' actions ``chosen`` (shape (T, rules)),
    its ``reward`` and ``terminal`` flag (T,), and the next state's firing strengths
    ``phi_next`` (T, rules; a terminal step's row is not read)."""

    phi: np.ndarray
    chosen: np.ndarray
    reward: np.ndarray
    phi_next: np.ndarray
    terminal: np.ndarray

    def __len__(self) -> int:
        return len(self.reward)


def replay(q: np.ndarray, transitions: Transitions, *, learning_rate: float,
           discount: float) -> np.ndarray:
    """The table after learning from ``transitions`` in order from ``q``, each step as
    :meth:`FQLController.learn` does it (eqs. (4)–(6), ΔQ against the table as it is then):
    from the table an agent started with, its own steps give the table it ended with, bit
    for bit."""
    q = np.array(q, dtype=float)
    for k in range(len(transitions)):
        terminal = bool(transitions.terminal[k])
        phi, chosen = transitions.phi[k], transitions.chosen[k]
        delta = td_error(q, phi, chosen, float(transitions.reward[k]),
                         None if terminal else transitions.phi_next[k], discount=discount,
                         terminal=terminal)
        q = _apply_td_error(q, phi, chosen, delta, learning_rate=learning_rate)
    return q


class FQLController:
    """The live q table and the step awaiting its reward, for a training loop.

    One control step is ``action = act(phi_t)``, then the environment step, then
    ``learn(reward, phi_next, terminal=...)``: :meth:`learn` updates q with the reward and
    the next state's V taken from q as it was before the update. :meth:`act` refuses to run
    while a step awaits its reward, and :meth:`learn` refuses to run without one, so the
    order cannot be got wrong silently. An attempt ends with :meth:`end_attempt`, which
    returns the q table to archive (:mod:`evofql.control.evolution`); the live table may then be
    replaced with :meth:`set_q`.

    Parameters
    ----------
    num_rules, num_actions : int
        Shape of the q table (8 × 4 for Table I).
    settings : FQLSettings
    rng : numpy.random.Generator
        Source of the exploration and tie-break draws; checkpoint its
        ``bit_generator.state`` beside :meth:`state_dict` to resume bit for bit.
    q : ndarray, shape (num_rules, num_actions), optional
        Starting table (e.g. one trained in another scenario, Table V); default all
        ``settings.initial_q``.
    """

    def __init__(
        self,
        num_rules: int,
        num_actions: int,
        *,
        settings: FQLSettings,
        rng: np.random.Generator,
        q: np.ndarray | None = None,
    ) -> None:
        self.num_rules = num_rules
        self.num_actions = num_actions
        self.settings = settings
        self.rng = rng
        self._q = np.full((num_rules, num_actions), settings.initial_q, dtype=float)
        if q is not None:
            self.set_q(q)
        self._pending: tuple[np.ndarray, np.ndarray] | None = None

    @property
    def q(self) -> np.ndarray:
        """A copy of the live q table, shape (num_rules, num_actions)."""
        return self._q.copy()

    @property
    def pending(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The step awaiting its reward: its state's firing strengths and the rules'
        actions (copies), or None."""
        if self._pending is None:
            return None
        return self._pending[0].copy(), self._pending[1].copy()

    @property
    def awaiting_reward(self) -> bool:
        """Whether :meth:`act` has chosen an action that :meth:`learn` has not yet seen."""
        return self._pending is not None

    def set_q(self, q: np.ndarray) -> None:
        """Replace the live q table (a copy of ``q`` is kept)."""
        q = np.array(q, dtype=float)
        if q.shape != (self.num_rules, self.num_actions):
            raise ValueError(
                f"q must have shape ({self.num_rules}, {self.num_actions}), got {q.shape}"
            )
        self._q = q

    def act(self, phi: np.ndarray) -> int:
        """Choose the global action in the state with firing strengths ``phi``.

        Remembers ``phi`` and the rules' actions for the next :meth:`learn`.
        """
        if self._pending is not None:
            raise RuntimeError("act() called again before learn() was given the reward")
        phi = np.array(phi, dtype=float)
        action, chosen = select_action(
            self._q, phi, exploration=self.settings.exploration, rng=self.rng
        )
        self._pending = (phi, chosen)
        return action

    def learn(self, reward: float, phi_next: np.ndarray | None, *, terminal: bool) -> float:
        """Update q with the outcome of the last :meth:`act`, eqs. (4)–(6).

        Parameters
        ----------
        reward : float
            The reward observed after the action.
        phi_next : ndarray, shape (num_rules,), or None
            Firing strengths of the state reached; may be None when ``terminal``.
        terminal : bool
            Collision or target reached (γ V(x′) dropped); False for a time-limit truncation.

        Returns
        -------
        td_error : float
            ΔQ of eq. (4), for logging.
        """
        if self._pending is None:
            raise RuntimeError("learn() called without an act() awaiting its reward")
        phi, chosen = self._pending
        delta = td_error(
            self._q,
            phi,
            chosen,
            reward,
            phi_next,
            discount=self.settings.discount,
            terminal=terminal,
        )
        self._q = _apply_td_error(
            self._q, phi, chosen, delta, learning_rate=self.settings.learning_rate
        )
        self._pending = None
        return delta

    def end_attempt(self) -> np.ndarray:
        """End the attempt and return a copy of the q table reached.

        A step acted on but never learned from (an attempt cut off before its reward came)
        is discarded, so the next attempt starts clean.
        """
        self._pending = None
        return self.q

    def state_dict(self) -> dict[str, Any]:
        """The controller's state as plain lists and numbers (JSON-safe, exact for float64)."""
        pending = None
        if self._pending is not None:
            phi, chosen = self._pending
            pending = {"phi": phi.tolist(), "chosen": chosen.tolist()}
        return {"settings": asdict(self.settings), "q": self._q.tolist(), "pending": pending}

    @classmethod
    def from_state(cls, state: dict[str, Any], *, rng: np.random.Generator) -> FQLController:
        """Rebuild a controller saved with :meth:`state_dict` (restore ``rng`` separately)."""
        q = np.array(state["q"], dtype=float)
        settings = FQLSettings(**state["settings"])
        controller = cls(q.shape[0], q.shape[1], settings=settings, rng=rng, q=q)
        if state["pending"] is not None:
            controller._pending = (
                np.array(state["pending"]["phi"], dtype=float),
                np.array(state["pending"]["chosen"], dtype=np.int64),
            )
        return controller
