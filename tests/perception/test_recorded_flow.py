"""The flow of frames the simulator recorded, pinned bit for bit: the committed results made
with a flow (the classic HS of the paper's perception, the pipeline's pyramid) stay valid only
while that flow is what it was, so a change of either kernel, however small, fails here and
must regenerate those results or keep the old arithmetic.

``data/curve-frames.npz`` holds two consecutive 256² camera frames of the robot weaving along
``curve`` (made by running this module: ``python tests/perception/test_recorded_flow.py``); the
expected flows are named by the SHA-256 of their float32 bytes, with their mean absolute
components to tell, when the digest fails, a change at float tolerance from a real one.
"""

import hashlib
from pathlib import Path

import numpy as np
import pytest

from evofql.perception import to_gray
from evofql.perception.pipeline import PerceptionSettings, estimate_flow

FRAMES = Path(__file__).with_name("data") / "curve-frames.npz"
EXPECTED = {
    "classic": ("c2b43221ddf2ae1f192e6e27e124ee426630c9fd50a7150f0d9ad9e61047d41b",
                (0.8413224816322327, 1.0155799388885498)),
    "pyramid": ("d89c22418b5210eaa986ab17c5b5d81ccbc5ed8dee125cbd7675169d7d1f1bb1",
                (1.3162622451782227, 0.6233726739883423)),
}
"""Flow method → (SHA-256 of the flow's float32 bytes, mean |u| and |v| in pixels)."""


def recorded_flow(method: str) -> np.ndarray:
    frames = np.load(FRAMES)["frames"]
    prev, curr = (to_gray(frame) for frame in frames)
    return estimate_flow(prev, curr, PerceptionSettings(flow_method=method))


def digest(flow: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(flow, dtype=np.float32).tobytes()).hexdigest()


@pytest.mark.parametrize("method", sorted(EXPECTED))
def test_the_flow_of_recorded_frames_is_what_the_committed_results_were_made_with(method):
    flow = recorded_flow(method)
    expected_digest, expected_means = EXPECTED[method]
    means = tuple(float(np.abs(component).mean()) for component in flow)
    assert means == pytest.approx(expected_means, rel=1e-5), "the flow itself changed"
    assert digest(flow) == expected_digest, (
        f"the {method} flow changed at float tolerance (mean |u|, |v| {means}): the committed "
        "results made with it no longer rerun bit for bit")


def record() -> None:
    """Drive ``curve`` weaving, save two consecutive frames, print the expected flows."""
    from evofql.sim.backend import apply_action
    from evofql.sim.mujoco_backend import MujocoBackend
    from evofql.world.robot import DriveSettings
    from evofql.world.scenario import load_scenario

    backend = MujocoBackend(load_scenario("curve"))
    drive, frames = DriveSettings(), []
    for step in range(12):
        apply_action(backend, (0, 1, 0, 2)[step % 4], drive)
        frames.append(backend.camera_frame().copy())
    backend.close()
    FRAMES.parent.mkdir(exist_ok=True)
    np.savez_compressed(FRAMES, frames=np.stack(frames[-2:]))
    for method in sorted(EXPECTED):
        flow = recorded_flow(method)
        means = tuple(float(np.abs(component).mean()) for component in flow)
        print(f'    "{method}": ("{digest(flow)}", {means}),')


if __name__ == "__main__":
    from evofql.sim.gl import choose_gl

    choose_gl()
    record()
