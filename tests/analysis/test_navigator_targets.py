"""Issue 11's targets judged on hand-made runs (evofql.analysis.navigator_targets)."""

from __future__ import annotations

from evofql.analysis import navigator_targets as nt
from evofql.analysis.navigator_targets import PresetRuns


def rows(first: int | None, budget: int = 50, successes: int = 1) -> list[dict[str, str]]:
    """A run's attempts: failures, then ``successes`` successes from attempt ``first``."""
    outcomes = ["collision"] * budget
    if first is not None:
        for attempt in range(first - 1, min(budget, first - 1 + successes)):
            outcomes[attempt] = "success"
    return [{"attempt": str(i + 1), "outcome": o} for i, o in enumerate(outcomes)]


def runs(firsts, *, successes=1, evaluation=None, disc=None, online=None) -> PresetRuns:
    evaluations = {folder: dict(enumerate(documents)) for folder, documents in (
        (nt.FROZEN, evaluation), (nt.DISC, disc), (nt.ONLINE, online)) if documents}
    return PresetRuns(50, {seed: rows(f, successes=successes) for seed, f in enumerate(firsts)},
                      evaluations)


def evaluation(rate: float, episodes: int = 20) -> dict:
    return {"success_rate": rate, "num_episodes": episodes}


def test_a_median_half_the_papers_meets_the_factor_and_a_third_more_misses_it():
    fast = runs([2, 2, 3, 2, 2, 3, 2, 2, 3, 2])  # KM median 2
    half = runs([4, 4, 5, 4, 4, 5, 4, 4, 5, 4])  # KM median 4
    slow = runs([3, 3, 3, 3, 3, 3, 3, 3, 3, 3])  # KM median 3
    met = nt.fewer_attempts({("evofql", "s-curve"): fast, ("paper", "s-curve"): half}, "s-curve")
    missed = nt.fewer_attempts({("evofql", "s-curve"): fast, ("paper", "s-curve"): slow},
                               "s-curve")
    assert met.verdict == nt.MET and "factor 2×" in met.detail
    assert missed.verdict == nt.MISSED and "factor 1.5×" in missed.detail


def test_a_paper_median_beyond_the_budget_is_a_lower_bound_on_the_factor():
    ours = runs([7] * 10)
    never = runs([None] * 6 + [10] * 4)  # KM median not reached within 50
    target = nt.fewer_attempts({("evofql", "maze"): ours, ("paper", "maze"): never}, "maze")
    assert target.verdict == nt.MET
    assert "> 50 " in target.detail and "factor > 7.14×" in target.detail
    # a navigator median above half the budget cannot show the factor against "> 50"
    late = runs([30] * 10)
    assert nt.fewer_attempts({("evofql", "maze"): late, ("paper", "maze"): never},
                             "maze").verdict == nt.MISSED


def test_a_factor_met_by_one_lucky_median_is_said_not_significant():
    ours = runs([1, 1, 1, 1, 1, 2, 2, 3, 4, 5])
    theirs = runs([1, 1, 1, 1, 2, 2, 2, 3, 4, 5])
    target = nt.fewer_attempts({("evofql", "curve"): ours, ("paper", "curve"): theirs},
                               "curve")
    assert target.verdict == nt.MET_NOT_SIGNIFICANT


def test_only_the_seeds_both_presets_finished_are_compared():
    ours = runs([1] * 10)
    theirs = runs([4] * 3)
    target = nt.fewer_attempts({("evofql", "maze"): ours, ("paper", "maze"): theirs}, "maze")
    assert "(3 seeds;" in target.detail


def test_no_worse_misses_on_a_larger_median_even_with_more_successes():
    ours = runs([2] * 10, successes=30)
    theirs = runs([1] * 10, successes=20)
    target = nt.no_worse({("evofql", "curve"): ours, ("paper", "curve"): theirs})
    assert target.verdict == nt.MISSED
    assert "significantly slower" in target.detail and "r +1.00" in target.detail
    same = nt.no_worse({("evofql", "curve"): theirs, ("paper", "curve"): theirs})
    assert same.verdict == nt.MET


def test_the_disc_target_counts_seeds_with_one_disc_episode_and_waits_for_every_seed():
    disc = [evaluation(0.05)] * 5 + [evaluation(0.0)] * 5
    met = nt.disc_reached({("evofql", "maze"): runs([7] * 10, disc=disc)})
    assert met.verdict == nt.MET and "5/10 seeds" in met.detail and "5 of 200" in met.detail
    missed = nt.disc_reached({("evofql", "maze"): runs([7] * 10, disc=[*disc[1:],
                                                                           evaluation(0.0)])})
    assert missed.verdict == nt.MISSED
    partial = nt.disc_reached({("evofql", "maze"): runs([7] * 10, disc=disc[:4])})
    assert partial.verdict == nt.NOT_MEASURED and "4 of 10 runs" in partial.detail
    assert nt.disc_reached({}).verdict == nt.NOT_MEASURED


def test_greedy_success_pools_the_episodes_and_needs_every_scenario():
    good = runs([1] * 2, evaluation=[evaluation(1.0), evaluation(0.6)])  # 80 % pooled
    poor = runs([1] * 2, evaluation=[evaluation(0.9), evaluation(0.6)])  # 75 %
    unevaluated = runs([1] * 2, evaluation=[evaluation(1.0)])
    assert nt.greedy_success({("evofql", "curve"): good}, ["curve"]).verdict == nt.MET
    both = nt.greedy_success({("evofql", "curve"): good, ("evofql", "maze"): poor},
                             ["curve", "maze"])
    assert both.verdict == nt.MISSED and "`maze`: 75%" in both.detail
    waiting = nt.greedy_success({("evofql", "curve"): good, ("evofql", "maze"): unevaluated},
                                ["curve", "maze"])
    assert waiting.verdict == nt.NOT_MEASURED and "1 of 2 runs evaluated" in waiting.detail


def test_the_markdown_has_one_row_per_target():
    targets = [nt.Target("a", nt.MET, "x"), nt.Target("b", nt.MISSED, "y")]
    lines = nt.targets_markdown(targets)
    assert "| a | **met** | x |" in lines and "| b | **missed** | y |" in lines


def test_the_online_evaluation_is_shown_beside_the_frozen_one_and_not_judged():
    frozen = runs([1] * 2, evaluation=[evaluation(0.5), evaluation(0.5)],
                  online=[evaluation(1.0), evaluation(1.0)])
    target = nt.greedy_success({("evofql", "s-curve"): frozen}, ["s-curve"])
    assert target.verdict == nt.MISSED
    assert "`s-curve`: 50%; learning within each episode" in target.detail
    assert "100% of 2 runs" in target.detail


def test_a_held_out_file_is_judged_by_the_factor_no_worse_and_the_greedy_share():
    ours = runs([2] * 10, evaluation=[evaluation(0.9)] * 10)
    theirs = runs([3] * 10, evaluation=[evaluation(0.5)] * 10)
    targets = nt.targets_of({("evofql", "zigzag"): ours, ("paper", "zigzag"): theirs},
                            [], ["zigzag"])
    assert [t.name for t in targets] == [
        "first success ≥ 2× fewer attempts on `zigzag`", "no worse on `zigzag`",
        "greedy evaluation reaches the target in ≥ 80% of the episodes"]
    assert [t.verdict for t in targets] == [nt.MISSED, nt.MET, nt.MET]
    assert "`zigzag`: 90% (`paper`: 50%)" in targets[2].detail
