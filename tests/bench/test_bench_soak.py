"""``evofql bench soak`` runs a real training run in one process and reports growth; tiny here
(the fields are checked, not the timings: those are for the bench itself)."""

import json
import math

from evofql.cli import main
from evofql.training.run_dir import RunDir


def test_soak_reports_memory_and_time_per_step_early_against_late(tmp_path, capsys):
    report_path, out = tmp_path / "soak.json", tmp_path / "run"
    assert main(["bench", "soak", "--attempts", "20", "--time-limit", "0.5", "--out", str(out),
                 "--json", str(report_path)]) == 0
    printed = capsys.readouterr().out
    assert "RSS" in printed and "relative to the peer" in printed
    report = json.loads(report_path.read_text())
    assert report["num_attempts"] == 20 and report["baseline_attempt"] == 10
    assert 20 <= report["num_steps"] <= 20 * 5  # 0.5 s at 0.1 s a step
    for key in ("rss_baseline_mib", "rss_end_mib", "step_ms_early", "step_ms_late",
                "peer_ms_early", "peer_ms_late", "bookkeeping_ms_early", "bookkeeping_ms_late"):
        assert math.isfinite(report[key]) and report[key] > 0, key
    assert report["rss_growth"] == (report["rss_end_mib"] - report["rss_baseline_mib"]
                                    ) / report["rss_baseline_mib"]
    assert report["rss_within_tolerance"] == (report["rss_growth"] <= 0.10)
    assert report["checkpoint_kib_end"] == (out / "checkpoint.json").stat().st_size / 1024
    assert math.isfinite(report["checkpoint_kib_per_1000"]) and report[
        "checkpoint_kib_per_1000"] > 0  # its rows still grow with every attempt
    assert math.isfinite(report["bookkeeping_ms_per_1000"])
    assert math.isclose(report["relative_step_ratio"],
                        report["step_ratio"] * report["peer_ms_early"] / report["peer_ms_late"])
    # It was a real run of 20 attempts, finished, its files where --out said.
    assert len(RunDir(out).read_attempts()) == 20 and RunDir(out).is_finished()


def test_soak_refuses_a_run_too_short_to_compare(capsys):
    assert main(["bench", "soak", "--attempts", "3"]) == 2
    assert "--attempts must be at least 4" in capsys.readouterr().err
