"""The picture and benchmark commands run end to end and write what they say."""

import matplotlib.pyplot as plt
import numpy as np

from evofql.cli import main
from evofql.sim.gl import RenderingUnavailable


def test_view_writes_a_map_and_the_first_camera_frame(tmp_path, capsys):
    assert main(["view", "s-curve", "--out", str(tmp_path)]) == 0
    frame = plt.imread(tmp_path / "s-curve-camera.png")
    assert frame.shape[:2] == (256, 256) and frame.std() > 0.05
    picture = plt.imread(tmp_path / "s-curve-map.png")
    assert picture.std() > 0.05
    assert "s-curve-map.png" in capsys.readouterr().out


def test_view_of_a_mistyped_scenario_fails_in_one_line(tmp_path, capsys):
    assert main(["view", "mazee", "--out", str(tmp_path)]) == 2
    assert "Did you mean 'maze'" in capsys.readouterr().err


def test_view_flow_writes_the_overlay_and_the_memberships(tmp_path):
    assert main(["view-flow", "curve", "--out", str(tmp_path)]) == 0
    for name in ("curve-flow.png", "memberships.png"):
        assert np.asarray(plt.imread(tmp_path / name)).std() > 0.05


def test_benchmarks_run(capsys):
    assert main(["bench", "env", "--steps", "200"]) == 0
    assert "real-time factor" in capsys.readouterr().out
    assert main(["bench", "step", "--steps", "200"]) == 0
    assert "5 ms target" in capsys.readouterr().out


def test_rendering_error_says_what_to_install():
    message = str(RenderingUnavailable("egl", RuntimeError("no display")))
    assert "libegl1" in message and "libosmesa6" in message and "MUJOCO_GL" in message
