"""``evofql bench step``'s measurement: both clocks, nested parts, bare renders of the steps."""

import numpy as np

from evofql.bench.step import CLOCKS, measure


def test_every_step_is_timed_on_both_clocks_with_its_parts_inside_the_total():
    steps = 12
    by_clock = measure("curve", steps, seed=0)
    assert tuple(by_clock) == CLOCKS
    for parts in by_clock.values():
        assert {len(seconds) for seconds in parts.values()} == {steps}
        assert np.all(parts["bare render"] > 0)
        # The env step and the perception are intervals inside the step-to-step total.
        assert np.all(parts["total"] >= parts["env step"] + parts["perception"] - 1e-9)
        np.testing.assert_allclose(parts["fql + loop"],
                                   parts["total"] - parts["env step"] - parts["perception"])
