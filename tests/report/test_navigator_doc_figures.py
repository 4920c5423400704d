"""Figures docs/navigator.md quotes from the committed runs, checked against them: a changed
run file, or a doc edited by hand, fails here. A figure that a generated page's table holds
(docs/results.md, docs/speed.md) is not quoted there but linked to; what the page says of
such tables in words (which way an effect points, which target is met) is checked here."""

import csv
import filecmp
import json
import re
import statistics
from pathlib import Path

from doc_anchors import heading_anchors
from evofql.analysis import navigator_targets
from evofql.analysis.statistics import (
    first_success,
    first_success_km,
    holm_adjusted,
    logrank_test,
    mann_whitney_test,
    successes_within,
)
from evofql.evaluation.episodes import read_summary
from evofql.training.run_dir import RunDir

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "results"
DOC = " ".join((ROOT / "docs" / "navigator.md").read_text().split())
ABLATION = RESULTS / "ablation"
CORRIDORS = ("curve", "s-curve")
SHIPPED = ("curve", "s-curve", "maze")
HELDOUT = ("zigzag", "pillars")
BUDGET = 50
SIGNIFICANCE = 0.05
WORDS = {1: "one", 2: "two", 3: "three", 4: "four", 5: "five"}


def _text(text: str) -> str:
    return " ".join(text.split())


def _json(path: Path) -> dict:
    return json.loads(path.read_text())


def _runs(experiment: str, preset: str, scenario: str, model: str = "r1-evo") -> list[Path]:
    return sorted((RESULTS / experiment / "runs" / preset / scenario / model).glob("seed-*"))


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def _outcomes(path: Path) -> list[str]:
    return [row["outcome"] for row in _rows(path)]


def _span(values: list[int]) -> str:
    return f"{min(values)}–{max(values)}"


def _firsts(runs: list[Path]) -> list[int | None]:
    return [first_success(_rows(run / "attempts.csv"), BUDGET) for run in runs]


def _successes(runs: list[Path]) -> list[int]:
    return [successes_within(_rows(run / "attempts.csv"), BUDGET) for run in runs]


def _median(runs: list[Path]) -> float | None:
    return first_success_km(_firsts(runs), BUDGET).median


def _variant(scenario: str, variant: str) -> list[Path]:
    return sorted((ABLATION / "runs" / scenario / variant).glob("seed-*"))


def _compare(scenario: str, with_it: str, without: str):
    """Log-rank and Mann–Whitney of two of the ablation's variants, as its effects tables."""
    a, b = _variant(scenario, with_it), _variant(scenario, without)
    return (logrank_test(_firsts(a), BUDGET, _firsts(b), BUDGET),
            mann_whitney_test(_successes(a), _successes(b)))


def _ingredients() -> list[str]:
    return _json(ABLATION / "ablation.json")["ingredients"]


def _rate(run: Path, folder: str = "evaluation") -> float:
    return _json(run / folder / "evaluation.json")["success_rate"]


def _pooled(runs: list[Path], folder: str = "evaluation") -> float:
    return statistics.mean(_rate(run, folder) for run in runs)


def _percent(rate: float) -> str:
    return f"{round(100 * rate)}"


def _preset_runs(experiment: str, scenarios: tuple[str, ...]) -> dict:
    """The runs of :mod:`evofql.analysis.navigator_targets`, from the committed files."""
    found = {}
    for preset in (navigator_targets.NAVIGATOR, navigator_targets.REFERENCE):
        for scenario in scenarios:
            runs = found[(preset, scenario)] = navigator_targets.PresetRuns(BUDGET, {})
            for path in _runs(experiment, preset, scenario):
                seed, run = int(path.name.removeprefix("seed-")), RunDir(path)
                runs.attempts[seed] = run.read_attempts()
                for folder in RunDir.EVALUATION_FOLDERS:
                    document = read_summary(run.file(folder))
                    if document is not None:
                        runs.evaluations.setdefault(folder, {})[seed] = document
    return found


def _commits(runs: list[Path], file: str = "config.json") -> set[str]:
    return {(_json(run / file)["provenance"]["git_commit"] or "unknown")[:7] for run in runs}


def _finished(experiment: str) -> int:
    return sum(1 for _ in (RESULTS / experiment).rglob("finished.json"))


def test_the_s_curve_runs_succeed_late_in_training_and_fail_frozen():
    runs = _runs("tables", "evofql", "s-curve")
    last = [_outcomes(run / "attempts.csv")[-10:].count("success") for run in runs]
    assert f"`s-curve`: {_span(last)} of the last 10 attempts in every seed" in DOC
    frozen = [_outcomes(run / "evaluation" / "episodes.csv") for run in runs]
    collide = sum(all(o == "collision" for o in episodes) for episodes in frozen)
    none = sum("success" not in episodes for episodes in frozen)
    assert (f"collides in every episode for {collide} of the {len(runs)} seeds and reaches "
            f"the target in none for a fifth") in DOC and none == collide + 1


def test_the_held_out_successes_per_run():
    per_run = {scenario: [_outcomes(run / "attempts.csv").count("success")
                          for run in _runs("heldout", "evofql", scenario)]
               for scenario in HELDOUT}
    paper = [_outcomes(run / "attempts.csv").count("success")
             for scenario in per_run for run in _runs("heldout", "paper", scenario)]
    assert (f"{_span(per_run['zigzag'])} of the 50 attempts a run on `zigzag` and "
            f"{_span(per_run['pillars'])} on `pillars`") in DOC
    medians = [statistics.median(per_run[scenario]) for scenario in HELDOUT]
    assert f"(median {medians[0]:g} and {medians[1]:g}; `paper` {_span(paper)})" in DOC
    shipped = [_outcomes(run / "attempts.csv").count("success")
               for scenario in CORRIDORS for run in _runs("tables", "evofql", scenario)]
    assert f"against {_span(shipped)} on `curve` and `s-curve`" in DOC


def test_the_ablation_s_runs_are_counted():
    finished = _finished("ablation")
    assert f"from the complete ablation ({finished} runs, `results/ablation`" in DOC
    assert f"The whole ablation has run ({finished} runs)" in DOC


def test_the_selection_runs_are_the_ablation_s_byte_for_byte():
    for scenario in CORRIDORS:
        ablation = _variant(scenario, "drop-regions-5")
        tables = _runs("tables", "evofql", scenario)[:len(ablation)]
        assert [run.name for run in tables] == [run.name for run in ablation]
        for ours, theirs in zip(ablation, tables, strict=True):
            assert filecmp.cmp(ours / "attempts.csv", theirs / "attempts.csv", shallow=False)
    seeds = [int(run.name.removeprefix("seed-")) for run in _variant("curve", "drop-regions-5")]
    assert (f"seeds {min(seeds)}–{max(seeds)} of `evofql` on `curve` and `s-curve`" in DOC
            and "are the ablation's `drop-regions-5` runs" in DOC
            and "the same `attempts.csv` byte for byte" in DOC)


def test_no_effect_of_the_ablation_survives_holm():
    full, alone = [], []
    for scenario in CORRIDORS:
        for name in _ingredients():
            for tests, pair in ((full, ("full", f"drop-{name}")),
                                (alone, (f"add-{name}", "base"))):
                survival, counts = _compare(scenario, *pair)
                tests += [survival.p_value, counts.p_value]
    assert min(full + alone) < SIGNIFICANCE  # unadjusted, some are
    assert min(holm_adjusted(full)) >= SIGNIFICANCE
    assert min(holm_adjusted(full + alone)) >= SIGNIFICANCE
    assert "with a Holm correction over its own tests, no effect in it is significant" in DOC


def _overlap(a: tuple, b: tuple) -> bool:
    high_a = float("inf") if a[1] is None else a[1]
    high_b = float("inf") if b[1] is None else b[1]
    return a[0] <= high_b and b[0] <= high_a


def test_the_rule_first_written_separated_nothing_on_curve():
    names = ["full", *(f"drop-{name}" for name in _ingredients())]
    km = {name: first_success_km(_firsts(_variant("curve", name)), BUDGET) for name in names}
    medians = [int(k.median) for k in km.values()]
    assert all(_overlap(k.median_interval, km["full"].median_interval) for k in km.values())
    assert (f"on `curve` every `full` and `drop-` median is {_span(medians)} attempts, each "
            "interval overlapping `full`'s") in DOC
    base = [_median(_variant(scenario, "base")) for scenario in CORRIDORS]
    assert max(base) <= 3
    assert "made `paper` itself learn both corridors within a few attempts" in DOC


def _effects(name: str, *, against: bool, significant: bool) -> str:
    """The decision table's cell: the measures and scenarios where the comparison in `full`
    points for the ingredient (or against it), at p < 0.05 or whatever its p."""
    parts = []
    for scenario in CORRIDORS:
        survival, counts = _compare(scenario, "full", f"drop-{name}")
        found = [measure for measure, estimate, p in
                 (("HR", survival.hazard_ratio - 1, survival.p_value),
                  ("r", counts.rank_biserial, counts.p_value))
                 if (estimate < 0 if against else estimate > 0)
                 and (p < SIGNIFICANCE or not significant)]
        if found:
            parts.append(f"{' and '.join(found)} on `{scenario}`")
    return "; ".join(parts) or "none"


def test_the_decision_table_follows_from_the_effects():
    dropped = []
    for name in _ingredients():
        assert _effects(name, against=True, significant=True) == "none"  # none disfavours
        for_it, against = (_effects(name, against=False, significant=True),
                           _effects(name, against=True, significant=False))
        stays = for_it != "none" or against == "none"
        if not stays:
            dropped.append(name)
        decision = "stays" if stays else "**dropped**"
        assert f"| `{name}` | {for_it} | {against} | {decision}" in DOC, name
    assert dropped == ["regions-5"]
    assert "`drop-regions-5` is within noise of `full` on every figure" in DOC
    curve = _firsts(_variant("curve", "drop-translational"))
    assert sum(first is not None for first in curve) < len(curve)
    assert "without it not every `curve` seed succeeds" in DOC
    for scenario in CORRIDORS:
        survival, _ = _compare(scenario, "full", "drop-success-patience")
        assert survival.hazard_ratio == 1.0
        children = {variant: statistics.mean(_json(run / "summary.json")["num_children_bred"]
                                             for run in _variant(scenario, variant))
                    for variant in ("full", "drop-success-patience")}
        assert children["full"] < children["drop-success-patience"]
    assert ("HR is 1 by construction, it acts only after a first success; it cuts the "
            "children bred a run: `full` against `drop-success-patience`") in DOC


def test_three_ingredients_hurt_alone():
    hurt = [name for name in _ingredients()
            if all((survival := _compare(scenario, f"add-{name}", "base")[0]).hazard_ratio < 1
                   and survival.p_value < SIGNIFICANCE for scenario in CORRIDORS)]
    assert hurt == ["tuned-reward", "translational", "fov-90"]
    assert ("`tuned-reward`, `translational` and `fov-90` each *hurt* on their own, "
            "significantly on both corridors (`add-` against `base`: HR < 1 at p < 0.05") in DOC


def test_the_chosen_combination_against_paper_in_the_ablation():
    p_values = []
    for scenario in CORRIDORS:
        survival, _ = _compare(scenario, "drop-regions-5", "base")
        p_values.append(f"{survival.p_value:.2f}")
        chosen, base = _variant(scenario, "drop-regions-5"), _variant(scenario, "base")
        assert statistics.median(_successes(chosen)) > statistics.median(_successes(base))
        spl = [statistics.mean(_json(run / "summary.json")["spl"] for run in runs)
               for runs in (chosen, base)]
        assert spl[0] > spl[1]
    assert (f"learns no sooner on these corridors (log-rank, `drop-regions-5` against `base`: "
            f"p {p_values[0]} and {p_values[1]}) but succeeds more often, with a higher "
            "SPL") in DOC


def test_the_ablation_s_provenance():
    configs = sorted((ABLATION / "runs").glob("*/*/seed-*/config.json"))
    known = [path for path in configs if _json(path)["provenance"]["git_commit"] is not None]
    assert {path.relative_to(ABLATION / "runs").parts[0] for path in known} == {"s-curve"}
    assert (f"(its last {len(known)}, all on `s-curve`: those whose `git_commit` is known)"
            in DOC and f"The `git_commit` in the `config.json` of those {len(known)} runs"
            in DOC)
    worker = _json(ABLATION / "ablation.json")["provenance"]["git_commit"][:7]
    assert f"to {worker} (its last" in DOC and f"the long-lived worker that ran it, {worker}" in DOC
    first = re.search(r"commits (\w{7}) \(the first, on `curve`\) to (\w{7})",
                      _text((ABLATION / "README.md").read_text()))
    assert first is not None and first[2] == worker
    assert f"commits {first[1]} (its first runs, on `curve`, as results/ablation/README.md" in DOC


def test_translational_densities_rank_nearness_better():
    bench = _json(RESULTS / "speed" / "perception.json")["scenarios"]
    assert set(bench) == set(SHIPPED)
    for rows in bench.values():
        for row in rows:
            if row["name"].startswith("ego"):
                assert row["nearness_translational"] > row["nearness_total"], row["name"]
    assert ("with `ego` it ranks nearness better than the total flow does on every shipped "
            "scenario (near ρ, [docs/speed.md]") in DOC


def test_the_targets_on_the_shipped_scenarios():
    targets = {t.name: t.verdict for t in navigator_targets.targets_of(
        _preset_runs("tables", SHIPPED), list(SHIPPED))}
    met, medians, missed = (navigator_targets.MET, navigator_targets.MET_NOT_SIGNIFICANT,
                            navigator_targets.MISSED)
    assert targets == {
        "first success ≥ 2× fewer attempts on `s-curve`": medians,
        "first success ≥ 2× fewer attempts on `maze`": met,
        "`maze`'s target disc reached in ≥ 50% of the seeds": missed,
        "no worse on `curve`": missed,
        "greedy evaluation reaches the target in ≥ 80% of the episodes": missed,
    }
    counts = [list(targets.values()).count(verdict) for verdict in (met, medians, missed)]
    assert (f"of {WORDS[len(targets)]} targets {WORDS[counts[0]]} is met, {WORDS[counts[1]]} "
            f"met by the medians only, {WORDS[counts[2]]} missed") in DOC
    assert ("One target is met, the maze's first success; one by the medians only, not "
            "significantly, `s-curve`'s; three are missed: the maze's target disc, no worse on "
            "`curve`") in DOC
    ours, theirs = (_runs("tables", preset, "curve") for preset in ("evofql", "paper"))
    survival = logrank_test(_firsts(ours), BUDGET, _firsts(theirs), BUDGET)
    counts = mann_whitney_test(_successes(ours), _successes(theirs))
    assert survival.hazard_ratio < 1 and survival.p_value < SIGNIFICANCE
    assert counts.rank_biserial > 0 and counts.p_value < SIGNIFICANCE
    assert ("(significantly slower to the first success, though with significantly more "
            "successes a run)") in DOC
    runs = [run for preset in ("evofql", "paper") for scenario in SHIPPED
            for run in _runs("tables", preset, scenario)]
    assert len(runs) == 60 and _commits(runs) == {"9757dad"}
    evaluations = [_json(run / folder / "evaluation.json") for run in runs
                   for folder in ("evaluation", "evaluation-disc")
                   if (run / folder / "evaluation.json").exists()]
    assert {(e["num_episodes"], e["seed"], e["provenance"]["git_commit"][:7])
            for e in evaluations} == {(20, 0, "85f7755")}
    assert ("(`results/tables`, code of 9757dad: `paper` and `evofql` on the same 10 seeds, 50 "
            "attempts) and their greedy evaluations (20 jittered starts, seed 0, code of "
            "85f7755)") in DOC


def test_the_online_evaluations_on_the_shipped_scenarios():
    runs = _runs("tables", "evofql", "s-curve")
    frozen, online = _pooled(runs), _pooled(runs, "evaluation-online")
    assert round(online / frozen) == 2
    assert ("the 10 `evofql` runs reach the target in **twice** as many of the episodes "
            "online as frozen") in DOC
    zero = [run for run in runs if _rate(run) == 0]
    reached = [_percent(_rate(run, "evaluation-online")) for run in zero]
    assert (f"the {WORDS[len(zero)]} seeds at 0 % frozen reach {', '.join(reached[:-1])} and "
            f"{reached[-1]} % online") in DOC
    worse = [run for run in runs if _rate(run, "evaluation-online") < _rate(run)]
    assert len(worse) == 1
    seed = int(worse[0].name.removeprefix("seed-"))
    assert (f"only seed {seed} does worse online ({_percent(_rate(worse[0]))} → "
            f"{_percent(_rate(worse[0], 'evaluation-online'))} %)") in DOC
    curve = _runs("tables", "evofql", "curve")
    assert 0 < _pooled(curve) - _pooled(curve, "evaluation-online") < 0.05
    maze = _runs("tables", "evofql", "maze")
    assert max(_pooled(maze), _pooled(maze, "evaluation-online")) <= 0.1
    assert ("on `curve` `evofql` does a little worse online than frozen, and on the maze both "
            "stay low") in DOC
    for scenario in CORRIDORS:
        paper = _runs("tables", "paper", scenario)
        ours = _pooled(_runs("tables", "evofql", scenario), "evaluation-online")
        assert _pooled(paper) < _pooled(paper, "evaluation-online") < ours
    assert "`paper`'s tables gain online on `curve` and `s-curve` but stay below `evofql`'s" in DOC


def test_the_held_out_targets_and_evaluations():
    judged = [run for preset in ("evofql", "paper") for scenario in HELDOUT
              for run in _runs("heldout", preset, scenario)]
    others = [run for path in sorted((RESULTS / "heldout" / "runs").glob("*/*/*"))
              if path.name != "r1-evo" for run in sorted(path.glob("seed-*"))]
    assert _commits(judged) == {"85f7755"} and _commits(others) == {"66dfa5d"}
    assert len(judged) + len(others) == _finished("heldout")
    assert ("(`results/heldout`, the command in docs/results.md; code of 85f7755)" in DOC
            and "code of 66dfa5d, the same training bit for bit" in DOC
            and f"{_finished('heldout')} runs in all" in DOC)
    for scenario in HELDOUT:
        ours, theirs = (_runs("heldout", preset, scenario) for preset in ("evofql", "paper"))
        survival = logrank_test(_firsts(ours), BUDGET, _firsts(theirs), BUDGET)
        counts = mann_whitney_test(_successes(ours), _successes(theirs))
        assert survival.hazard_ratio > 1 and survival.p_value < SIGNIFICANCE
        assert counts.rank_biserial > 0 and counts.p_value < SIGNIFICANCE
    assert ("(the log-rank test of the first success and the Mann–Whitney test of the "
            "successes per run, each significant on both files)") in DOC
    targets = {t.name: t.verdict for t in navigator_targets.targets_of(
        _preset_runs("heldout", HELDOUT), [], list(HELDOUT))}
    assert targets["first success ≥ 2× fewer attempts on `pillars`"] == navigator_targets.MET
    assert targets["first success ≥ 2× fewer attempts on `zigzag`"] == navigator_targets.MISSED
    assert _median(_runs("heldout", "paper", "zigzag")) is None
    assert ("The factor of 2 is shown on `pillars` and not on `zigzag`, where `paper`'s median "
            "is censored at the budget") in DOC
    ours = [run for scenario in HELDOUT for run in _runs("heldout", "evofql", scenario)]
    assert max(_rate(run) for run in ours) < navigator_targets.GREEDY_SHARE
    assert "(none reaches the target in 80 % of its episodes" in DOC
    assert all(_pooled(_runs("heldout", "evofql", scenario), "evaluation-online") < 0.15
               for scenario in HELDOUT)
    paper = [_outcomes(run / "evaluation-online" / "episodes.csv")
             for scenario in HELDOUT for run in _runs("heldout", "paper", scenario)]
    episodes = sum(len(outcomes) for outcomes in paper)
    assert {len(outcomes) for outcomes in paper} == {20} and len(paper) == 2 * 10
    assert (f"`evofql` still reaches the target in few of the episodes of either file, `paper` "
            f"in {sum(o.count('success') for o in paper)} of its {episodes} (10 seeds × 20 "
            "episodes on each file)") in DOC


def test_the_held_out_models_without_r1_or_evolution():
    def succeeded(runs: list[Path]) -> int:
        return sum(first is not None for first in _firsts(runs))

    r0 = [succeeded(_runs("heldout", preset, scenario, model))
          for preset in ("r0", "evofql") for scenario in HELDOUT
          for model in ("r0-evo", "r0-noevo")]
    paper = [succeeded(_runs("heldout", "r0", scenario, model))
             for scenario in HELDOUT for model in ("r0-evo", "r0-noevo")]
    paper += [succeeded(_runs("heldout", "paper", scenario, model))
              for scenario in HELDOUT for model in ("r1-evo", "r1-noevo")]
    assert (f"either preset first succeeds in {_span(r0)} of 10 seeds on either file, with or "
            f"without evolution, as `paper` does with every model ({_span(paper)} of 10)") in DOC
    evo = {s: _runs("heldout", "evofql", s) for s in HELDOUT}
    noevo = {s: _runs("heldout", "evofql", s, "r1-noevo") for s in HELDOUT}
    assert _median(noevo["zigzag"]) < _median(evo["zigzag"])
    assert _median(noevo["pillars"]) > _median(evo["pillars"])
    assert "without it the first success comes sooner on `zigzag` and later on `pillars`" in DOC
    without, with_it = ([f"{statistics.median(_successes(runs[s])):g}" for s in HELDOUT]
                        for runs in (noevo, evo))
    assert (f"(median {without[0]} and {without[1]} without, {with_it[0]} and {with_it[1]} "
            "with)") in DOC
    survival = [logrank_test(_firsts(evo[s]), BUDGET, _firsts(noevo[s]), BUDGET).p_value
                for s in HELDOUT]
    counts = [mann_whitney_test(_successes(evo[s]), _successes(noevo[s])).p_value
              for s in HELDOUT]
    assert min(survival + counts) >= SIGNIFICANCE
    assert (f"(log-rank p {survival[0]:.2f} and {survival[1]:.2f}, Mann–Whitney p "
            f"{counts[0]:.2f} and {counts[1]:.2f}, unadjusted") in DOC


def test_evolution_on_the_shipped_scenarios():
    evo = {s: _runs("tables", "evofql", s) for s in SHIPPED}
    noevo = {s: _runs("tables", "evofql", s, "r1-noevo") for s in SHIPPED}
    for scenario in CORRIDORS:
        assert _median(evo[scenario]) == _median(noevo[scenario])
        assert abs(statistics.median(_successes(evo[scenario]))
                   - statistics.median(_successes(noevo[scenario]))) <= 2
    assert _median(evo["maze"]) < _median(noevo["maze"])
    assert ("first succeeds after as many attempts on `curve` and on `s-curve` (KM medians), "
            "with about as many successes a run, and only on the maze sooner with it") in DOC


def test_the_pilots_without_the_ring():
    pilots = RESULTS / "navigator-pilots"
    runs = [_outcomes(pilots / name / "attempts.csv")
            for name in ("bearing-3+relative-score", "relative-score")]
    shares = [round(100 * outcomes[start:start + 50].count("success") / 50)
              for outcomes in runs for start in range(0, 200, 50)]
    collisions = [round(100 * outcomes.count("collision") / len(outcomes)) for outcomes in runs]
    assert (f"no trend in training success over 200 attempts ({_span(shares)} % of each 50, "
            f"{collisions[0]} and {collisions[1]} % collisions") in DOC



def test_the_links_to_generated_sections_land():
    links = re.findall(r"\]\(([\w.-]*\.md)?#([^)]+)\)", DOC)
    assert {page for page, _ in links} >= {"results.md", "speed.md"}
    assert ("results.md", "navigator-ablation-navigator-ablation") in links
    for page, anchor in links:
        assert anchor in heading_anchors(ROOT / "docs" / (page or "navigator.md")), (page, anchor)


def _successes_per(path: Path, size: int, limit: int) -> list[int]:
    outcomes = _outcomes(path)[:limit]
    return [outcomes[i:i + size].count("success") for i in range(0, len(outcomes), size)]


def test_the_screens_training_and_the_second_rounds_pilots():
    screen = sorted((RESULTS / "navigator-ablation" / "runs" / "layouts").glob("*/seed-*"))
    firsts_lasts = [(_outcomes(run / "attempts.csv")[:50].count("success"),
                     _outcomes(run / "attempts.csv")[-50:].count("success")) for run in screen]
    no_better = sum(last <= first for first, last in firsts_lasts)
    assert no_better > len(screen) / 2
    assert ("most of its finished runs reach the target no more often in their last 50 "
            "attempts than in their first 50") in DOC
    pilots = RESULTS / "navigator-pilots" / "round-2"

    def blocks(path: Path) -> str:
        return ", ".join(map(str, _successes_per(path / "attempts.csv", 25, 100)))

    full = RESULTS / "navigator-ablation" / "runs" / "layouts" / "full" / "seed-01"
    assert f"`full` (the screen's own run): {blocks(full)};" in DOC
    assert f"(a4 the routine's alone): {blocks(pilots / 'a1-a3' / 'seed-01')};" in DOC
    gamma = pilots / "a1-a3+gamma-0.99" / "seed-01"
    assert (f"γ = 0.99 ({len(_outcomes(gamma / 'attempts.csv'))} attempts): "
            f"{blocks(gamma)};") in DOC
    assert f"no evolution: {blocks(pilots / 'a1-a3+no-evolution' / 'seed-01')};" in DOC
    assert (f"a learning rate of 0.05: "
            f"{blocks(pilots / 'a1-a3+no-evolution+lr-0.05' / 'seed-01')};") in DOC
    frozen = pilots / "a1-a3+no-learning" / "seed-01"
    assert (f"{len(_outcomes(frozen / 'attempts.csv'))} attempts): {blocks(frozen)}.") in DOC
    assert (f"Seed 2: `full` (the screen's run) {blocks(full.parent / 'seed-02')}; with "
            f"`controller_actions` 3: {blocks(pilots / 'a1-a3' / 'seed-02')}.") in DOC
    learning = [run.parent for run in pilots.glob("*/seed-*/attempts.csv")
                if run.parent.parent.name != "a1-a3+no-learning"]
    assert all(max(b[:-1]) >= b[-1] for b in (
        _successes_per(run / "attempts.csv", 25, 100) for run in learning))
    assert ("in none of the learning pilots are the last 25 of their first 100 attempts better "
            "than the best 25 before them") in DOC
    configs = {path.parent.parent.name: _json(path)
               for path in pilots.glob("*/seed-01/config.json")}
    assert configs["a1-a3"]["controller_actions"] == 3
    assert configs["a1-a3+gamma-0.99"]["fql"]["discount"] == 0.99
    assert not configs["a1-a3+no-evolution"]["evolution"]["enabled"]
    assert configs["a1-a3+no-evolution+lr-0.05"]["fql"]["learning_rate"] == 0.05
    assert configs["a1-a3+no-learning"]["fql"]["learning_rate"] == 0.0


def _frozen(name: str, attempt: int | None = None) -> str:
    document = _json(RESULTS / "navigator-pilots" / "frozen-train-suite" / name
                     / "benchmark.json")
    assert (document["suite"], document["per_family"], document["num_episodes"],
            document["seed"]) == ("train", 5, 2, 7)
    cells = [c for c in document["cells"] if c["group"] == "overall"
             and (attempt is None or c["subject"].endswith(f"before attempt {attempt}"))]
    assert len(cells) == 1 and cells[0]["num_episodes"] == 40
    cell = cells[0]
    return (f"{100 * cell['success_rate']:.0f} % (SPL {cell['spl']:.2f}, collisions "
            f"{100 * cell['collision_rate']:.0f} %)")


def test_the_frozen_tables_on_the_train_suite():
    assert f"Bug2: {_frozen('bug2')};" in DOC
    assert (f"frozen before its attempt 101: {_frozen('full-seed-01', 101)}; after its 300 "
            f"attempts: {_frozen('full-seed-01', 301)};") in DOC
    assert f"seek {_frozen('hand-seek')}, follow {_frozen('hand-follow')};" in DOC
    assert f"seek {_frozen('hand-sonar-seek')}, follow {_frozen('hand-sonar-follow')}." in DOC
    assert "from none at attempt 101" in DOC and _frozen("full-seed-01", 101).startswith("0 %")
    tables = RESULTS / "navigator-pilots" / "frozen-train-suite" / "tables"
    sonar = _json(tables / "hand-sonar-seek" / "config.json")["perception"]
    assert (sonar["sonar_sets"], sonar["sonar_near_m"], sonar["sonar_far_m"]) == (3, 0.3, 0.8)
    assert len(_json(tables / "hand-sonar-seek" / "qtable.json")["rules"]) == 384
    assert len(_json(tables / "hand-seek" / "qtable.json")["rules"]) == 48
    bug2 = _frozen("bug2").split(" %")[0]
    assert int(_frozen("hand-sonar-seek").split(" %")[0]) > int(bug2)
    assert int(_frozen("hand-seek").split(" %")[0]) < int(bug2)

    learned = {attempt: _frozen("sonar-seed-01", attempt) for attempt in (51, 101)}
    assert (f"frozen before its attempt 51: {learned[51]}; after its 100 attempts: "
            f"{learned[101]}.") in DOC
    percent = {name: int(text.split(" %")[0]) for name, text in learned.items()}
    assert max(percent.values()) < int(_frozen("hand-sonar-seek").split(" %")[0]) / 1.5
    assert percent[51] > percent[101]  # "better before its attempt 51 than at its end"
    collisions = [int(_frozen(name, attempt).split("collisions ")[1].split(" %")[0])
                  for name, attempt in (("sonar-seed-01", 51), ("sonar-seed-01", 101),
                                        ("full-seed-01", 101), ("full-seed-01", 301))]
    assert max(collisions[:2]) < min(collisions[2:])  # "collides less than the first round's"
    pilot = RESULTS / "navigator-pilots" / "sonar" / "seed-01"
    assert _json(pilot / "config.json")["perception"]["sonar_sets"] == 3
    assert len(_outcomes(pilot / "attempts.csv")) == 100

    table = _json(pilot / "qtable.json")
    clear = [row for rule, row in zip(table["rules"], table["q"], strict=True)
             if rule.split("/")[1:] == ["FFF", "A", "S"]]
    hand = _json(tables / "hand-sonar-seek" / "qtable.json")
    hand_clear = [row for rule, row in zip(hand["rules"], hand["q"], strict=True)
                  if rule.split("/")[1:] == ["FFF", "A", "S"]]
    assert len(clear) == 8 and all(row.index(max(row)) == 0 for row in hand_clear)
    forward = sum(row.index(max(row)) == 0 for row in clear)
    assert f"the learned one values a1 highest in {WORDS[forward]} of them" in DOC


def _quarters(path: Path) -> str:
    outcomes = _outcomes(path)[:100]
    return ", ".join(str(outcomes[i:i + 25].count("success")) for i in range(0, 100, 25))


def test_the_later_frozen_figures_on_the_train_suite():
    full = {attempt: _frozen("round-2-full-seed-11", attempt) for attempt in (101, 301)}
    approach = {attempt: _frozen("approach-seed-11", attempt) for attempt in (51, 101)}
    assert (f"frozen before its attempt 101: {full[101]}; after its 300 attempts: "
            f"{full[301]};") in DOC
    assert (f"before its attempt 51: {approach[51]}; after its 100 attempts: "
            f"{approach[101]};") in DOC
    assert f"Bug2 choosing every other step): {_frozen('bug2-guarded')}." in DOC

    def success(text):
        return int(text.split(" %")[0])

    assert success(full[101]) == success(full[301])  # "as good frozen at 101 as at 301"
    assert max(map(success, approach.values())) < min(map(success, full.values()))
    pilot = RESULTS / "navigator-pilots" / "approach-range" / "seed-11"
    screen = RESULTS / "navigator-round-2" / "runs" / "layouts" / "full" / "seed-11"
    config = _json(pilot / "config.json")
    assert config["r1"]["approach_range_m"] == 0.8 == config["perception"]["sonar_far_m"]
    assert {k: v for k, v in config.items() if k not in ("r1", "num_attempts", "provenance")} \
        == {k: v for k, v in _json(screen / "config.json").items()
            if k not in ("r1", "num_attempts", "provenance")}
    assert (pilot / "layouts.csv").read_text().splitlines()[:101] == (
        screen / "layouts.csv").read_text().splitlines()[:101]  # the same layouts
    assert len(_outcomes(pilot / "attempts.csv")) == 100
    assert (f"successes in each 25 of its 100 attempts {_quarters(pilot / 'attempts.csv')}, "
            f"against the same seed's `full` on the same layouts and starts, "
            f"{_quarters(screen / 'attempts.csv')})") in DOC
    plain, guarded = _frozen("bug2"), _frozen("bug2-guarded")

    def collisions(text):
        return int(text.split("collisions ")[1].split(" %")[0])

    assert collisions(guarded) < collisions(plain) / 2 and success(guarded) >= success(plain)
    baselines = " ".join((ROOT / "docs" / "baselines.md").read_text().split())
    assert f"Bug2 alone reaches the target in {plain} and behind the routine in {guarded}." \
        in baselines
    plan = _json(RESULTS / "navigator-pilots" / "frozen-train-suite" / "bug2-guarded"
                 / "benchmark-plan.json")
    assert [(s["policy"], s["safety_distance_m"], s["safety_ring_m"])
            for s in plan["subjects"]] == [("bug2", 0.3, 0.15)]


def test_the_progress_from_the_closest_approach_on_the_train_suite():
    closest = {attempt: _frozen("closest-seed-11", attempt) for attempt in (51, 101)}
    assert (f"before its attempt 51: {closest[51]}; after its 100 attempts: "
            f"{closest[101]};") in DOC
    pilot = RESULTS / "navigator-pilots" / "progress-closest" / "seed-11"
    screen = RESULTS / "navigator-round-2" / "runs" / "layouts" / "full" / "seed-11"
    config = _json(pilot / "config.json")
    assert config["r1"]["progress_from"] == "closest" and "approach_range_m" not in config["r1"]
    assert (pilot / "layouts.csv").read_text().splitlines()[:101] == (
        screen / "layouts.csv").read_text().splitlines()[:101]
    assert f"(successes in each 25 of its 100 attempts {_quarters(pilot / 'attempts.csv')})" \
        in DOC
    ours = [int(q) for q in _quarters(pilot / "attempts.csv").split(", ")]
    theirs = [int(q) for q in _quarters(screen / "attempts.csv").split(", ")]
    assert ours[0] < theirs[0] and ours[-1] > theirs[-1]  # "started slower and ended above"

    def figures(text):
        return int(text.split(" %")[0]), float(text.split("SPL ")[1].split(",")[0])

    best = figures(closest[101])
    others = [figures(_frozen(name, attempt)) for name, attempt in (
        ("round-2-full-seed-11", 101), ("round-2-full-seed-11", 301),
        ("approach-seed-11", 101), ("sonar-seed-01", 101), ("full-seed-01", 301),
        ("hand-sonar-seek", None), ("hand-sonar-follow", None), ("bug2", None),
        ("bug2-guarded", None))]
    assert all(best[0] > success for success, _ in others)  # "the best frozen one so far"
    timeouts = {name: _json(RESULTS / "navigator-pilots" / "frozen-train-suite" / name
                            / "benchmark.json") for name in ("closest-seed-11",
                                                             "hand-sonar-seek", "bug2-guarded")}

    def timeout_rate(name, attempt=None):
        cells = [c for c in timeouts[name]["cells"] if c["group"] == "overall"
                 and (attempt is None or c["subject"].endswith(f"before attempt {attempt}"))]
        return cells[0]["timeout_rate"]

    assert timeout_rate("closest-seed-11", 101) < min(timeout_rate("hand-sonar-seek"),
                                                      timeout_rate("bug2-guarded"))
