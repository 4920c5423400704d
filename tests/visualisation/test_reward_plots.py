"""Reward response plots (Figs. 5 and 6) for both presets."""

import pytest

from evofql.environment.rewards import R1Settings
from evofql.visualisation.reward_responses import write_reward_plots

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    ("name", "settings"), [("paper", R1Settings.paper()), ("tuned", R1Settings.tuned())]
)
def test_write_reward_plots(tmp_path, name, settings):
    paths = write_reward_plots(tmp_path / "figures", settings, name=name)
    assert [p.name for p in paths] == [f"{name}-fig5.png", f"{name}-fig6.png"]
    for path in paths:
        data = path.read_bytes()
        assert data.startswith(PNG_SIGNATURE) and len(data) > 10_000
