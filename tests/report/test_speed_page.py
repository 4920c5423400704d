"""``docs/speed.md``: generated from the benchmarks' JSON files in ``results/speed``, never
copied by hand; the committed page must be what the committed files generate."""

import json
from pathlib import Path

from evofql.cli import main
from evofql.report.speed_markdown import FLOW_COMMAND, PAGE_COMMAND, SOAK_COMMAND, speed_markdown

REPOSITORY = Path(__file__).resolve().parents[2]


def flow_document():
    epe = {"shift 0.5 px": 0.1, "shift 3 px": 0.5}
    return {"size": 256, "repeats": 5, "max_difference_from_pyoptflow_px": 3e-6, "methods": [
        {"name": "ours: horn_schunck defaults", "ms": 12.0, "ratio": 1.0, "epe": epe},
        {"name": "ours: pipeline default", "ms": 1.5, "ratio": 0.125, "epe": epe}]}


def soak_document():
    return {"num_attempts": 5000, "num_steps": 200000, "wall_s": 3600.0, "baseline_attempt": 50,
            "rss_baseline_mib": 380.0, "rss_end_mib": 390.0, "rss_growth": 10 / 380,
            "rss_within_tolerance": True, "step_ms_early": 6.0, "step_ms_late": 6.1,
            "step_ratio": 6.1 / 6, "peer_ms_early": 1.0, "peer_ms_late": 1.0,
            "relative_step_ratio": 1.02, "bookkeeping_ms_early": 4.0, "bookkeeping_ms_late": 4.1,
            "bookkeeping_ms_per_1000": 0.02, "checkpoint_kib_end": 3.0,
            "checkpoint_kib_per_1000": 0.001}


def test_the_page_shows_what_the_files_hold_and_names_the_commands(tmp_path):
    (tmp_path / "flow.json").write_text(json.dumps(flow_document()))
    (tmp_path / "soak.json").write_text(json.dumps(soak_document()))
    page = speed_markdown(tmp_path)
    assert FLOW_COMMAND in page and SOAK_COMMAND in page and PAGE_COMMAND in page
    assert "costs **8.0×** the pipeline's default flow (12.00 against 1.50 ms" in page
    assert "| Resident memory (MiB) | 380.0 | 390.0 | (+2.6% in all) |" in page
    assert "| 4.0 | 4.1 | +0.02 ms |" in page and "| 3.0 | +0.001 KiB |" in page
    assert "within the soak's 10 % bound" in page


def test_a_missing_file_says_how_to_make_it(tmp_path):
    page = speed_markdown(tmp_path)
    assert page.count("Not measured yet") == 7  # six benchmarks, the actors twice


def test_the_command_writes_the_page(tmp_path, capsys):
    (tmp_path / "flow.json").write_text(json.dumps(flow_document()))
    out = tmp_path / "speed.md"
    assert main(["bench", "page", str(tmp_path), "--markdown", str(out)]) == 0
    assert out.read_text() == speed_markdown(tmp_path)


def test_the_committed_page_is_what_the_committed_files_generate():
    page = REPOSITORY / "docs" / "speed.md"
    assert page.read_text(encoding="utf-8") == speed_markdown(REPOSITORY / "results" / "speed"), (
        f"docs/speed.md is stale: run {PAGE_COMMAND}")


def fake_run(directory: Path, outcomes: str) -> None:
    """A finished run whose attempts ended as ``outcomes`` says (s: success, c: collision)."""
    from evofql.training import files
    from evofql.training.run_dir import ATTEMPT_FIELDS

    rows = [{"attempt": k, "outcome": "success" if o == "s" else "collision", "num_steps": 10,
             "sim_time_s": 1.0, "path_length_m": 1.0, "min_target_distance_m": 0.5,
             "final_target_distance_m": 0.5, "reward_sum": 0.0, "evolved": 0,
             "num_safety_steps": 0} for k, o in enumerate(outcomes, start=1)]
    directory.mkdir(parents=True)
    (directory / "attempts.csv").write_text(files.csv_text(ATTEMPT_FIELDS, rows))
    (directory / "finished.json").write_text("{}")


def test_the_learning_comparison_follows_its_rule(tmp_path):
    from evofql.analysis.actors_comparison import compare_actors

    for seed in range(10):
        fake_run(tmp_path / "actors" / "one" / f"seed-{seed}", "ccsscs")
        fake_run(tmp_path / "actors" / "two" / f"seed-{seed}", "cssscs" if seed % 2 else "ccsscs")
    fake_run(tmp_path / "actors" / "one" / "seed-99", "ssssss")  # no pair: left out
    comparison = compare_actors(tmp_path / "actors")
    assert comparison.seeds == tuple(range(10)) and comparison.budget == 6
    assert comparison.successes["two"].values == (3, 4) * 5
    assert comparison.successes_test.rank_biserial == 1.0 and comparison.verdict == "not worse"
    page = speed_markdown(tmp_path / "speed", tmp_path / "actors")
    assert "Verdict by the rule: **not worse**" in page
    assert "10 pairs the Wilcoxon test detects (α = 0.05, 80 % power) only the largest " \
        "effect, |r| = 1" in page and "no effect is detectable" not in page
    for seed in range(10):  # now two actors succeed less, on every seed
        (tmp_path / "actors" / "two" / f"seed-{seed}").rename(tmp_path / f"old-{seed}")
        fake_run(tmp_path / "actors" / "two" / f"seed-{seed}", "cccccs")
    assert compare_actors(tmp_path / "actors").verdict == "worse"


def test_a_comparison_short_of_its_seeds_has_no_verdict(tmp_path):
    for seed in range(3):
        fake_run(tmp_path / "actors-replay" / "one" / f"seed-{seed}", "ccsscs")
        fake_run(tmp_path / "actors-replay" / "two" / f"seed-{seed}", "cccccs")
    page = speed_markdown(tmp_path / "speed", tmp_path / "no-actors")
    section = page.split("## Learning per attempt with two actors replaying")[1]
    assert "INCOMPLETE: 3 of the rule's 10 seeds, no verdict yet" in section
    assert "Verdict by the rule" not in section and "finished so far: 0–2" in section
    assert "no effect is detectable at this size" in section
