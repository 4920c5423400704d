import os
import shutil
import subprocess
import tempfile

import numpy as np
import pytest
from matplotlib.image import imread

from evofql.report.page import write_report

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                  "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync"]

needs_chromium = pytest.mark.skipif(
    CHROMIUM is None and os.environ.get("CI") != "true",
    reason="chromium is not installed (scripts/setup.sh installs it); required in CI")


def _chromium(*args, profile):
    if CHROMIUM is None:
        pytest.fail("CI=true but chromium is missing: run scripts/setup.sh as root")
    return subprocess.run([CHROMIUM, *CHROMIUM_FLAGS, f"--user-data-dir={profile}", *args],
                          capture_output=True, text=True, timeout=120, check=True)


def test_report_is_self_contained(tiny_reproduction):
    out, _ = tiny_reproduction
    page = write_report(out)
    text = page.read_text()
    assert "Table III" in text and "Table IV" in text and "Table V" in text
    assert text.count("data:image/png;base64,") >= 8
    assert "http://" not in text and "https://" not in text and "<script" not in text
    assert (out / "report" / "flow-field.png").exists()


@needs_chromium
def test_report_renders_in_headless_chromium(tiny_reproduction, tmp_path):
    out, _ = tiny_reproduction
    page = write_report(out)
    url = page.resolve().as_uri()
    with tempfile.TemporaryDirectory() as profile:
        dom = _chromium("--dump-dom", url, profile=profile).stdout
    assert "Table III: attempts to reach a solution" in dom and "<table>" in dom
    assert "R1 evo" in dom
    shot = tmp_path / "report.png"
    with tempfile.TemporaryDirectory() as profile:
        _chromium(f"--screenshot={shot}", "--window-size=1280,2000", url, profile=profile)
    pixels = imread(shot)[..., :3]
    assert pixels.shape[:2] == (2000, 1280)
    assert float(np.var(pixels)) > 0.01  # not a blank page
    # The tables' grey borders and blue headers are in the top third, where they belong.
    top = pixels[:700]
    assert np.any(np.all(np.abs(top - [0.933, 0.933, 1.0]) < 0.02, axis=-1))
