"""A worker process that dies does not stop the jobs after it."""

import os
from concurrent.futures.process import BrokenProcessPool

import pytest

from evofql.experiments.executor import RespawningPool


def die():
    os._exit(3)


def test_the_pool_starts_afresh_after_a_worker_dies():
    with RespawningPool(1) as pool:
        crashed = pool.submit(die)
        with pytest.raises(BrokenProcessPool):
            crashed.result(timeout=60)
        after = pool.submit(pow, 2, 10)
        assert after.result(timeout=60) == 1024
