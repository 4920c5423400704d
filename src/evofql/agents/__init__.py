"""Policies that drive the robot through :func:`evofql.rollout.rollout`.

- :class:`~evofql.agents.fql.FQLAgent`: the paper's method, perception (Section II.B) and
  the fuzzy Q-learning controller (Section II.C), learning or greedy;
  :class:`~evofql.agents.fql.OnlineGreedyAgent`, greedy and learning within each episode;
- :class:`~evofql.agents.scripted.ScriptedAgent`: a fixed sequence of actions, perceived
  like the FQL agent's (for ``view-flow`` and recorded drives).

Any object with the methods of :class:`evofql.rollout.Policy` works too.
"""

from evofql.agents.fql import FQLAgent, OnlineGreedyAgent
from evofql.agents.scripted import ScriptedAgent, drive_and_perceive

__all__ = ["FQLAgent", "OnlineGreedyAgent", "ScriptedAgent", "drive_and_perceive"]
