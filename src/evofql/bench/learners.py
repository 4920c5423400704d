"""``evofql bench learners``: milliseconds per training step of each learner, on the real loop.

Each learner drives the same scenario through :func:`evofql.environment.rollout.rollout` while it
learns, exactly as ``evofql train`` runs it, all in one preset's environment (``--preset``,
default ``evofql``: the environment of the learners' comparison, ``results/learners``): the
paper's FQL agent with that preset's settings, and
Stable-Baselines3 PPO on the flow features (MLP) and on the 64² gray image (CNN), with
PPO's update every ``n_steps`` (512) steps inside the timed steps. The learners take turns
(rounds of 512 steps each), so that the machine's load falls on all alike. Per learner: the
median step (a step without a PPO update), the 90th percentile, the mean (updates
amortised), the environment step's median (physics, render, sonars, reward: the same work
for all), the mean less the env step (the learner's own cost: perception, network, update),
and both means as ratios of FQL's in the same run. Every library is held to one thread
(:data:`evofql.experiments.worker.SINGLE_THREAD_ENV`: torch's OpenMP, llvmpipe's renderer),
as in the reproduction's jobs; without that, torch's and the renderer's threads compete for
the cores and the env step of the PPO learners measured several times slower. Needs the ``rl``
extra.
"""

from __future__ import annotations

import time

import gymnasium as gym
import numpy as np

from evofql.environment.rollout import Callback, Step, rollout
from evofql.environment.settings import EnvSettings, make_env
from evofql.experiments.worker import single_threaded
from evofql.learners.fql.agent import FQLAgent, agent_settings
from evofql.learners.fql.presets import preset_config
from evofql.learners.ppo.config import PPOConfig
from evofql.learners.preset_names import PRESETS

LEARNERS = ("fql", "ppo-features", "ppo-image")


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "learners", help="ms per training step: FQL against PPO (features, image)")
    parser.add_argument("--scenario", default="curve", help="scenario name or file")
    parser.add_argument("--rounds", type=int, default=3,
                        help="rounds in which the learners take turns (default: 3)")
    parser.add_argument("--steps", type=int, default=512,
                        help="learning steps per learner and round (>= 512: each round "
                             "holds one PPO update)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--preset", choices=PRESETS, default="evofql",
                        help="the environment (reward, perception, camera) and FQL's "
                             "settings (default: evofql)")
    parser.set_defaults(run=run)


class _TimedEnv(gym.Wrapper):
    """Records the seconds of every ``step``."""

    def __init__(self, env: gym.Env):
        super().__init__(env)
        self.seconds: list[float] = []

    def step(self, action):
        t0 = time.perf_counter()
        outcome = self.env.step(action)
        self.seconds.append(time.perf_counter() - t0)
        return outcome


class _StepClock(Callback):
    """The wall time of each step (from one step to the next, the loop included); stops the
    rollout after ``num_steps``."""

    def __init__(self, num_steps: int):
        self.num_steps = num_steps
        self.seconds: list[float] = []
        self._last = 0.0

    def on_attempt_start(self, attempt, observation, info) -> None:
        self._last = time.perf_counter()

    def on_step(self, step: Step) -> bool:
        now = time.perf_counter()
        self.seconds.append(now - self._last)
        self._last = now
        return len(self.seconds) < self.num_steps


def _agent(learner: str, config, env):
    """A learning agent of ``learner`` for the env of ``config`` (its perception warmed up:
    the flow kernels compiled before the timing)."""
    if learner == "fql":

        agent = FQLAgent(**agent_settings(config), rng=np.random.default_rng(config.seed))
    else:
        from evofql.learners.ppo.agent import PPOAgent
        agent = PPOAgent(PPOConfig.from_train_config(
            config, observation=learner.removeprefix("ppo-")))
    agent.reset(*env.reset(seed=config.seed))
    return agent


def measure(scenario: str, num_rounds: int, steps_per_round: int, seed: int, *,
            preset: str = "evofql") -> dict[str, dict[str, np.ndarray]]:
    """Seconds of each learner's learning steps and of their env steps.

    The learners take turns, ``steps_per_round`` steps each per round, so that a change in
    the machine's load falls on all of them alike; each keeps its env and agent (and PPO its
    rollout buffer) from round to round, its attempts restarting as they end.
    """
    import evofql.learners.ppo.agent  # noqa: F401  (fails early, with the extra's name, without it)
    config = preset_config(preset, scenario=scenario, seed=seed)
    envs = {learner: _TimedEnv(make_env(EnvSettings.of(config))) for learner in LEARNERS}
    agents = {learner: _agent(learner, config, envs[learner]) for learner in LEARNERS}
    seconds: dict[str, dict[str, list[float]]] = {
        learner: {"step": [], "env step": []} for learner in LEARNERS}
    for round_ in range(num_rounds):
        for learner in LEARNERS:
            env = envs[learner]
            env.seconds.clear()
            clock = _StepClock(steps_per_round)
            rollout(env, agents[learner], num_attempts=10**6, seed=seed + round_,
                    callbacks=[clock])
            seconds[learner]["step"] += clock.seconds
            seconds[learner]["env step"] += env.seconds[:len(clock.seconds)]
    for env in envs.values():
        env.close()
    return {learner: {part: np.asarray(values) for part, values in parts.items()}
            for learner, parts in seconds.items()}


def run(args) -> int:
    from rich.console import Console
    from rich.table import Table


    single_threaded()  # one core per learner, as the reproduction's jobs run
    if args.steps < 512 or args.rounds < 1:
        raise ValueError(f"--steps must be at least 512 (one PPO update) and --rounds at "
                         f"least 1, got {args.steps} and {args.rounds}")
    seconds = measure(args.scenario, args.rounds, args.steps, args.seed, preset=args.preset)
    fql = seconds["fql"]
    table = Table(title=f"learning step (evofql.environment.rollout), {args.scenario}, preset "
                        f"{args.preset}, {args.rounds} rounds of {args.steps} steps per learner")
    for column in ("learner", "median ms", "p90 ms", "mean ms", "env step median ms",
                   "mean − env ms", "mean / FQL's", "(mean − env) / FQL's"):
        table.add_column(column, justify="left" if column == "learner" else "right")
    fql_own = float(np.mean(fql["step"] - fql["env step"]))
    for learner, parts in seconds.items():
        step, own = parts["step"], parts["step"] - parts["env step"]
        table.add_row(learner, f"{np.median(step) * 1e3:.2f}",
                      f"{np.percentile(step, 90) * 1e3:.2f}", f"{step.mean() * 1e3:.2f}",
                      f"{np.median(parts['env step']) * 1e3:.2f}", f"{own.mean() * 1e3:.2f}",
                      f"{step.mean() / fql['step'].mean():.2f}x",
                      f"{own.mean() / fql_own:.2f}x")
    Console().print(table)
    return 0
