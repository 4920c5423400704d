"""evofql: vision-based robot navigation with evolutionary fuzzy Q-learning.

A reference implementation of "A Vision-based Robotic Navigation Method Using an
Evolutionary and Fuzzy Q-Learning Approach": a Pioneer P3-DX learns to avoid obstacles and
reach a target from Horn–Schunck optical flow (Section II.B), a fuzzy Q-learning controller
(Section II.C, Table I) and an evolutionary correction of its Q-tables (Section III.B).
"""

__version__ = "0.1.0"
"""The package version; ``pyproject.toml`` reads it from here."""


def _register() -> None:
    from evofql.env import register_envs

    register_envs()


_register()
