"""Callbacks the training-run tests share: what a run's loop rewarded, and a stop after a
chosen attempt as Ctrl-C makes one."""

from evofql.environment.rollout import Callback


class Rewards(Callback):
    """Keeps every step's reward."""

    def __init__(self):
        self.rewards = []

    def on_step(self, step):
        self.rewards.append(step.transition.reward)


class StopAfter(Callback):
    """Stops the run (as Ctrl-C does) once attempt ``attempt`` has ended and been written."""

    def __init__(self, attempt):
        self.attempt = attempt

    def on_attempt_end(self, result):
        if result.attempt == self.attempt:
            raise KeyboardInterrupt
