"""``evofql view-flow --backend coppeliasim``: no ground truth there, so the estimate is drawn
alone and the command says why."""

import matplotlib.pyplot as plt
import pytest

pytest.importorskip("coppeliasim_zmqremoteapi_client")

from fake_coppeliasim import FakeCoppeliaSim, stock_world

from evofql.cli import main


def test_coppeliasim_draws_the_estimate_alone_and_says_why(tmp_path, capsys):
    with FakeCoppeliaSim(stock_world(with_walls=True)) as fake:
        status = main(["view-flow", "curve", "--backend", "coppeliasim", "--host", "127.0.0.1",
                       "--port", str(fake.port), "--coppeliasim-timeout", "2", "--steps", "2",
                       "--out", str(tmp_path)])
    assert status == 0
    out = capsys.readouterr().out
    assert "no ground truth with --backend coppeliasim" in out and "; truth " not in out
    picture = plt.imread(tmp_path / "curve-flow.png")
    assert picture.shape[1] < 1.2 * picture.shape[0]  # one panel
