"""``evofql generate`` writes ordinary scenario files that load to the layouts, and refuses
bad input in one line before it writes anything."""

import dataclasses

from evofql.cli import main
from evofql.world.layouts import FAMILIES, generate_layout
from evofql.world.scenario import load_scenario


def test_generate_writes_one_loadable_file_per_seed(tmp_path, capsys):
    assert main(["generate", "maze", "--seed", "2000005", "--count", "2",
                 "--out", str(tmp_path)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 2 and all(line.startswith("wrote ") for line in lines)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["maze-2000005.yaml",
                                                         "maze-2000006.yaml"]
    for seed in (2000005, 2000006):
        path = tmp_path / f"maze-{seed}.yaml"
        layout = generate_layout("maze", seed)
        assert dataclasses.replace(load_scenario(path), source=layout.source) == layout
        header = [line for line in path.read_text().splitlines() if line.startswith("#")]
        record = layout.layout
        assert f"family maze, seed {seed}, split test" in header[0]
        assert f"Shortest path {record.shortest_path_m:.2f} m" in header[2]
        assert f"{record.time_share:.0%} of the 120 s limit" in header[2]
        assert f"from {record.greedy_share:.0%} of the free space" in header[3]


def test_generate_all_writes_every_family(tmp_path):
    assert main(["generate", "all", "--seed", "3", "--out", str(tmp_path)]) == 0
    assert sorted(p.stem for p in tmp_path.iterdir()) == sorted(f"{f}-3" for f in FAMILIES)


def test_bad_input_fails_in_one_line_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    for argv, message in (
        (["generate", "mazes", "--seed", "1"], "unknown layout family 'mazes'; did you mean "
                                               "'maze'?"),
        (["generate", "maze", "--seed", "1099999", "--count", "2"], "layout seed 1100000 is in "
                                                                    "no split"),
        (["generate", "maze", "--seed", "1", "--count", "0"], "--count must be at least 1"),
    ):
        assert main([*argv, "--out", str(out)]) == 2
        error = capsys.readouterr().err
        assert error.startswith("evofql: error: ") and message in error
        assert error.count("\n") == 1
    assert not out.exists()


def test_view_shows_a_generated_file(tmp_path, capsys):
    assert main(["generate", "corridor", "--seed", "2000000", "--out", str(tmp_path)]) == 0
    assert main(["view", str(tmp_path / "corridor-2000000.yaml"), "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "shortest path" in out and (tmp_path / "corridor-2000000-camera.png").is_file()
