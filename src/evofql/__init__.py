"""evofql: vision-based robot navigation with evolutionary fuzzy Q-learning.

A reference implementation of "A Vision-based Robotic Navigation Method Using an
Evolutionary and Fuzzy Q-Learning Approach": a Pioneer P3-DX learns to avoid obstacles and
reach a target from Horn–Schunck optical flow (Section II.B), a fuzzy Q-learning controller
(Section II.C, Table I) and an evolutionary correction of its Q-tables (Section III.B).
"""

__version__ = "0.1.0"
"""The package version; ``pyproject.toml`` reads it from here."""

LAYERS = ("world", "sim", "perception", "control", "environment", "baselines", "training",
          "learners", "evaluation", "experiments", "analysis", "visualisation", "report",
          "bench", "commands", "cli")
"""The package's layers, bottom first: a module imports only from its own layer and those
below it (``tests/test_architecture.py`` reads every import and fails on any other).

- ``world``: the robot, the scenarios as data, their geometry (shortest paths, reach checks,
  SPL);
- ``sim``: the simulator backends behind one interface (MuJoCo, CoppeliaSim);
- ``perception``: Horn–Schunck flow, region densities, memberships, the ground truth;
- ``control``: fuzzy Q-learning and the evolutionary correction, pure over arrays;
- ``environment``: the Gymnasium env, the rewards, the one control loop;
- ``baselines``: policies that need no learning;
- ``training``: the run directory and what every learner's run shares;
- ``learners``: one package per learner (``fql``, ``ppo``): agent, settings, checkpoint, run;
- ``evaluation``: frozen policies from jittered starts, replays of recorded attempts;
- ``experiments``: plans, jobs, executors and workers; exports of results;
- ``analysis``: statistics, tables, claims and comparisons, as dataclasses;
- ``visualisation``: figures, frames and videos (the only layer, with ``report``, that
  imports matplotlib);
- ``report``: every document: Markdown, CSV, HTML;
- ``bench``: the benchmarks; ``commands`` and ``cli``: the command line.
"""


def _register() -> None:
    from evofql.environment.navigation_env import register_envs
    register_envs()


_register()
