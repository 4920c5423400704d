"""Figures docs/ppo.md quotes from the committed runs (`results/learners`, `results/ppo`, the
reproductions' R1-evo runs), checked against them: a changed run file, or a doc edited by
hand, fails here. The tables and test statistics the page links to are generated into
docs/results.md, which its own test checks."""

import csv
import dataclasses
import json
import re
import statistics
from functools import cache
from pathlib import Path

from doc_anchors import heading_anchors

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "results"
LEARNERS = RESULTS / "learners"
OLD = RESULTS / "ppo"
DOC = " ".join((ROOT / "docs" / "ppo.md").read_text().split())
CORRIDORS = ("curve", "s-curve")


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def _json(path: Path) -> dict:
    return json.loads(path.read_text())


def _outcomes(run: Path) -> list[str]:
    return [row["outcome"] for row in _rows(run / "attempts.csv")]


def _first(outcomes: list[str]) -> int | None:
    return next((i + 1 for i, o in enumerate(outcomes) if o == "success"), None)


def _span(values) -> str:
    return f"{min(values)}–{max(values)}"


def _percent(rate: float) -> str:
    return f"{round(100 * rate)} %"


def _runs(budget: int, learner: str, scenario: str) -> list[Path]:
    return sorted(p for p in (LEARNERS / f"attempts-{budget}" / learner / scenario).glob("seed-*")
                  if (p / "finished.json").is_file())


def _reproduction_runs(preset: str, scenario: str) -> list[Path]:
    return sorted(p for name in ("tables", "confirmation")
                  for p in (RESULTS / name / "runs" / preset / scenario / "r1-evo").glob("seed-*")
                  if (p / "finished.json").is_file())


def _scenarios() -> list[str]:
    from evofql.experiments.jobs import SCENARIOS
    return list(SCENARIOS)


def _ppo_configs() -> list[tuple[Path, dict]]:
    return [(path.parent, _json(path))
            for path in sorted([*LEARNERS.glob("attempts-*/ppo-*/*/seed-*/config.json"),
                                *OLD.glob("*/config.json")])
            if _json(path).get("learner") == "ppo"]


def test_ppo_has_no_safety_routine_and_fql_evofql_drives_with_it():
    from evofql.commands.train import PPO_SAFETY
    from evofql.learners.ppo.config import PPOConfig
    assert "safety_distance_m" in PPO_SAFETY
    assert PPOConfig().safety_distance_m is None  # off unless asked for, whatever the preset
    ppo = _ppo_configs()
    assert len(ppo) > 100 and all("safety_distance_m" not in config for _, config in ppo)
    assert all(row["num_safety_steps"] == "0" and row["evolved"] == "0"
               for run, _ in ppo for row in _rows(run / "attempts.csv"))
    assert ("every committed PPO run so far ran without it: its `config.json` has no "
            "`safety_distance_m` and its `attempts.csv` counts no safety step") in DOC
    assert "(`evolved` is 0, and so is `num_safety_steps` without the safety routine)" in DOC

    def distances(preset: str) -> set:
        runs = [*LEARNERS.glob(f"attempts-*/fql-{preset}/*/seed-*"),
                *(run for s in _scenarios() for run in _reproduction_runs(preset, s))]
        assert runs
        return {_json(run / "config.json").get("safety_distance_m") for run in runs}

    (evofql,) = distances("evofql")
    assert evofql > 0 and distances("paper") == {None}
    tuned = {_json(p).get("safety_distance_m")
             for p in (RESULTS / "tables" / "runs" / "tuned").glob("*/r1-evo/seed-*/config.json")}
    assert tuned == {None}
    assert (f"FQL `evofql` ran in the same environment with it on below {evofql:g} m, FQL "
            "`paper` and `tuned` each in its own preset's environment without it") in DOC
    assert (f"Again PPO drove without the safety routine, FQL `evofql` with it below "
            f"{evofql:g} m and FQL `paper` without") in DOC
    # The evofql runs drove with it: some of their attempts took safety steps.
    assert any(int(row["num_safety_steps"]) > 0
               for run in LEARNERS.glob("attempts-500/fql-evofql/*/seed-*")
               for row in _rows(run / "attempts.csv"))
    # The old runs: PPO has none, and the paper preset's is off.
    old_fql = [_json(p) for p in OLD.glob("curve-fql-paper-seed*/config.json")]
    assert old_fql and {c["preset"] for c in old_fql} == {"paper"}
    assert {c.get("safety_distance_m") for c in old_fql} == {None}
    assert ("neither drove with the sonar safety routine (PPO has none, and the `paper` "
            "preset's is off)") in DOC


def _sci(value: float) -> str:
    """``-3.8e-4`` as the page writes it: "−3.8e-4", "3e-4"."""
    mantissa, exponent = f"{abs(value):.1e}".split("e")
    return f"{'−' if value < 0 else ''}{mantissa.removesuffix('.0')}e{int(exponent)}"


def test_the_settings_and_versions_are_those_of_the_committed_runs():
    from evofql.learners.ppo.config import PPOSettings
    rerun = [config for run, config in _ppo_configs() if LEARNERS in run.parents]
    (ppo,) = {json.dumps(config["ppo"], sort_keys=True) for config in rerun}
    ppo = json.loads(ppo)
    defaults = dataclasses.asdict(PPOSettings())
    assert ppo == {key: defaults[key] for key in ppo}  # the runs used the defaults quoted
    assert ppo["ent_coef"] == 0 and ppo["num_threads"] == 1
    assert (f"(learning rate {_sci(ppo['learning_rate'])}, batch {ppo['batch_size']}, "
            f"{ppo['n_epochs']} epochs, γ {ppo['gamma']:g}, GAE λ {ppo['gae_lambda']:g}, "
            f"clip {ppo['clip_range']:g}, no entropy bonus) except `n_steps` {ppo['n_steps']} "
            "instead of 2048") in DOC
    assert f"PPO updates every `n_steps` = {ppo['n_steps']} steps" in DOC
    assert f"default {ppo['reward_scale']:g}): R1's unit α is " \
           f"{_sci(rerun[0]['r1']['reward_unit'])}" in DOC
    (versions,) = {(c["provenance"]["stable-baselines3"], c["provenance"]["torch"])
                   for _, c in _ppo_configs() if "torch" in c["provenance"]}
    sb3, torch = versions
    assert torch.endswith("+cpu")
    cpu = torch.removesuffix("+cpu")
    project = (ROOT / "pyproject.toml").read_text()
    # sb3-contrib (RecurrentPPO) came after the committed runs: its pin is the project's.
    (contrib,) = re.findall(r'"sb3-contrib==([0-9.]+)"', project.split("test = [")[0])
    assert f"# stable-baselines3 {sb3}, sb3-contrib {contrib}, torch {cpu} (a CPU wheel)" in DOC
    pins = f"`stable-baselines3=={sb3}`, `sb3-contrib=={contrib}` and `torch=={cpu}`"
    assert f"The `rl` extra pins {pins}" in DOC
    assert (f'rl = ["stable-baselines3=={sb3}", "sb3-contrib=={contrib}", "torch=={cpu}"]'
            in project)


def test_the_rerun_is_complete():
    scenarios = _scenarios()
    seeds, episodes = set(), set()
    for observation in ("ppo-features", "ppo-image"):
        assert sorted(p.name for p in (LEARNERS / "attempts-50" / observation).iterdir()
                      ) == sorted(scenarios)
        for scenario in scenarios:
            runs = _runs(50, observation, scenario)
            assert len(runs) == len(list((LEARNERS / "attempts-50" / observation / scenario)
                                         .glob("seed-*")))
            seeds.add(len(runs))
            episodes |= {_json(r / "evaluation" / "evaluation.json")["num_episodes"]
                         for r in runs}
    (n,), (per_run,) = seeds, episodes
    assert (f"({n} seeds of each PPO observation on each shipped scenario, all evaluated, "
            f"{per_run} jittered starts)") in DOC
    assert f"**The rerun on the current package** ({n} seeds, in the `evofql` preset's" in DOC
    shared = [c for run, c in _ppo_configs() if LEARNERS in run.parents] + [
        _json(run / "config.json") for run in LEARNERS.glob("attempts-*/fql-evofql/*/seed-*")]
    ((preset, reward, densities, fov),) = {
        (c["preset"], c["reward"], c["perception"]["densities"], c["camera_fov_deg"])
        for c in shared}
    (image,) = {c["image_size"] for run, c in _ppo_configs()
                if LEARNERS in run.parents and c["observation"] == "image"}
    assert (preset, reward) == ("evofql", "r1")
    assert (f"in the `{preset}` preset's environment: its reward, {densities} densities and "
            f"{fov:g}° camera;") in DOC
    assert f"block-averaged from 256² to {image}²" in DOC
    long = {(learner, scenario): _runs(500, learner, scenario)
            for learner in ("ppo-features", "ppo-image", "fql-paper", "fql-evofql")
            for scenario in CORRIDORS}
    assert {len(runs) for runs in long.values()} == {n}
    assert sorted(p.name for p in (LEARNERS / "attempts-500").iterdir()) == sorted(
        {learner for learner, _ in long})
    total = sum(len(runs) for runs in long.values())
    every = len(list(LEARNERS.glob("attempts-500/*/*/seed-*")))
    assert total == every
    assert (f"Within 500 attempts ({n} seeds of each learner on `curve` and `s-curve`, "
            f"{total} runs, all finished)") in DOC
    assert (f"so are the 500-attempt runs ({n} seeds of each learner on `curve` and "
            "`s-curve`)") in DOC
    fql_50 = {len(_reproduction_runs(p, s)) for p in ("paper", "evofql") for s in scenarios}
    (fql_seeds,) = fql_50
    assert f"`results/tables` and `results/confirmation`, {fql_seeds} seeds)" in DOC


def test_the_first_50_attempts_of_every_long_run_are_the_short_run_byte_for_byte():
    matching = compared = 0
    for run in sorted(LEARNERS.glob("attempts-500/*/*/seed-*")):
        learner, scenario = run.parts[-3], run.parts[-2]
        if learner.startswith("ppo-"):
            short = LEARNERS / "attempts-50" / learner / scenario / run.name
        else:
            short = (RESULTS / "tables" / "runs" / learner.removeprefix("fql-") / scenario
                     / "r1-evo" / run.name)
        lines = (short / "attempts.csv").read_bytes().splitlines(keepends=True)
        long = (run / "attempts.csv").read_bytes().splitlines(keepends=True)
        compared += 1
        matching += long[:len(lines)] == lines and len(lines) == 51
    assert (f"byte-identical to the 50-attempt run of its seed (the reproduction's, for FQL): "
            f"{matching} of {compared}") in DOC


def _share_with_success(runs: list[Path], horizon: int = 50) -> float:
    return sum("success" in _outcomes(run)[:horizon] for run in runs) / len(runs)


def _greedy(runs: list[Path]) -> float:
    return statistics.mean(_json(run / "evaluation" / "evaluation.json")["success_rate"]
                           for run in runs)


def test_within_50_attempts_ppo_is_behind_and_its_greedy_policies():
    for scenario in _scenarios():
        for observation in ("ppo-features", "ppo-image"):
            ppo = _share_with_success(_runs(50, observation, scenario))
            for preset in ("paper", "evofql"):
                assert ppo < _share_with_success(_reproduction_runs(preset, scenario))
    assert ("a smaller share of its seeds succeeds at all within 50 attempts than of FQL "
            "`paper`'s or `evofql`'s") in DOC
    image = [_json(run / "evaluation" / "evaluation.json")["success_rate"]
             for scenario in _scenarios() for run in _runs(50, "ppo-image", scenario)]
    assert max(image) == 0
    assert "(no episode of any run reaches the target)" in DOC
    for scenario in CORRIDORS:
        features = _greedy(_runs(50, "ppo-features", scenario))
        tables = {preset: _greedy(sorted((RESULTS / "tables" / "runs" / preset / scenario
                                          / "r1-evo").glob("seed-*")))
                  for preset in ("paper", "evofql")}
        assert tables["paper"] < features < tables["evofql"]
    assert ("on the flow features its final policies beat `paper`'s frozen tables on the "
            "corridors but not `evofql`'s") in DOC


def _per_seed(learner: str, scenario: str) -> list[tuple[int, int | None]]:
    return [(outcomes.count("success"), _first(outcomes))
            for outcomes in (_outcomes(run) for run in _runs(500, learner, scenario))]


def test_within_500_attempts_run_by_run():
    features = [r for s in CORRIDORS for r in _per_seed("ppo-features", s)]
    firsts = [first for _, first in features if first is not None]
    never = sum(first is None for _, first in features)
    assert (f"(a first success at attempts {_span(firsts)} where there is one), but in "
            f"{never} of its {len(features)} runs never") in DOC
    image = {s: _per_seed("ppo-image", s) for s in CORRIDORS}
    succeeded = {s: sum(count > 0 for count, _ in runs) for s, runs in image.items()}
    most = max(count for runs in image.values() for count, _ in runs)
    assert (f"in {succeeded['curve']} of {len(image['curve'])} `curve` runs and in "
            f"{succeeded['s-curve']} of {len(image['s-curve'])} `s-curve` runs, at most {most} "
            "times in 500") in DOC
    fql = {p: [r for s in CORRIDORS for r in _per_seed(f"fql-{p}", s)] for p in ("paper", "evofql")}
    fql_firsts = [first for runs in fql.values() for _, first in runs]
    assert None not in fql_firsts
    assert (f"first succeed within {_span(fql_firsts)} attempts in every one of their "
            f"{len(fql_firsts)} runs") in DOC
    counts = {p: [count for count, _ in runs] for p, runs in fql.items()}
    assert (f"`evofql` more often ({_span(counts['evofql'])} successes of 500 against "
            f"`paper`'s {_span(counts['paper'])})") in DOC
    best = {}
    for scenario in CORRIDORS:
        ceiling = max(count for count, _ in _per_seed("fql-evofql", scenario))
        better = [count for count, _ in _per_seed("ppo-features", scenario) if count > ceiling]
        best[scenario] = _span(better) if len(better) > 1 else str(better[0])
    assert (f"({best['curve']} of 500 on `curve`, {best['s-curve']} on `s-curve`, against "
            f"`evofql`'s {_span(counts['evofql'])})") in DOC
    paper_curve = {first for _, first in _per_seed("fql-paper", "curve")}
    assert (f"on `curve` `paper`'s first success comes at attempt {min(paper_curve)} or "
            f"{max(paper_curve)} in every run") in DOC and len(paper_curve) == 2


@cache
def _comparisons() -> dict[str, object]:
    from evofql.analysis.learners_table import navigator_comparisons
    from evofql.experiments.export import ABLATION, NAVIGATOR_ABLATION, open_experiment
    from evofql.experiments.learner_runs import runs_with_reproductions
    from evofql.report.results_doc import experiment_dirs
    # the reproductions docs/results.md lends the FQL runs of 50 attempts from
    reproductions = [path for path in experiment_dirs(RESULTS)
                     if open_experiment(path).kind not in (ABLATION, NAVIGATOR_ABLATION)]
    runs, _, scenarios = runs_with_reproductions(LEARNERS, reproductions)
    return {c.label: c for c in navigator_comparisons(runs, scenarios)}


def _within_500(scenario: str, other: str, what: str):
    return _comparisons()[f"`{scenario}` within 500: `fql-evofql` against `{other}`, {what}"]


def test_within_500_attempts_the_tests_say_what_the_page_says():
    for scenario in CORRIDORS:
        for other in ("ppo-features", "ppo-image"):
            sooner = _within_500(scenario, other, "first success")
            assert sooner.significant and sooner.effect > 1
        for other in ("ppo-image", "fql-paper"):
            more = _within_500(scenario, other, "successes")
            assert more.significant and more.effect > 0
        assert not _within_500(scenario, "fql-paper", "first success").significant
    s_curve = _within_500("s-curve", "ppo-features", "successes")
    assert s_curve.significant and s_curve.effect > 0 and s_curve.adjusted_p > 0.01  # narrowly
    assert not _within_500("curve", "ppo-features", "successes").significant
    assert ("`evofql` (with its safety routine) first succeeds sooner than either PPO (without "
            "one) on both corridors, and has more successes than PPO on the image and than "
            "`paper` on both. More successes than PPO on the features is significant on "
            "`s-curve`, narrowly, and not shown on `curve`") in DOC
    assert "Against `paper`, `evofql` is not shown to be sooner on either corridor" in DOC


# The runs of an earlier package (results/ppo), tabulated in the page.

OLD_ROWS = {
    "PPO features, `curve`": "curve-features-seed[0-9]",
    "PPO features, reward ×1e5, `curve`": "curve-features-x1e5-seed[0-9]",
    "PPO image, `curve`": "curve-image-seed[0-9]",
    "FQL `paper` + evolution, `curve`": "curve-fql-paper-seed[0-9]",
    "PPO features, `s-curve`": "scurve-features-seed[0-9]",
}


def _old(pattern: str) -> list[Path]:
    return sorted(OLD.glob(pattern))


def _km_median(firsts: list[int | None], horizon: int) -> str:
    """The Kaplan–Meier median of first successes censored only at the horizon: the
    smallest attempt by which at least half the runs have succeeded."""
    done = sorted(f for f in firsts if f is not None)
    half = (len(firsts) + 1) // 2
    return str(done[half - 1]) if len(done) >= half else f"> {horizon}"


def _old_row(label: str, runs: list[Path], horizon: int) -> str:
    outcomes = [_outcomes(run) for run in runs]
    assert {len(o) for o in outcomes} == {horizon}
    firsts = [_first(o) for o in outcomes]
    closest = [min(float(r["min_target_distance_m"]) for r in _rows(run / "attempts.csv"))
               for run in runs]
    cells = [label, str(len(runs)),
             ", ".join("none" if f is None else str(f) for f in firsts),
             _km_median(firsts, horizon),
             ", ".join(str(o.count("success")) for o in outcomes),
             f"{sum(o.count('collision') for o in outcomes)} / "
             f"{sum(o.count('timeout') for o in outcomes)}",
             ", ".join(f"{c:.2f}" for c in closest)]
    return "| " + " | ".join(cells) + " |"


def test_the_old_runs_table_row_by_row():
    for label, pattern in OLD_ROWS.items():
        assert _old_row(label, _old(pattern), 50) in DOC, label
    assert _old_row("PPO features, `curve`", _old("curve500-features-seed0"), 500) in DOC
    seeds = {label: [int(run.name[-1]) for run in _old(p)] for label, p in OLD_ROWS.items()}
    assert seeds["PPO features, `curve`"] == seeds["FQL `paper` + evolution, `curve`"] == [
        0, 1, 2, 3, 4]
    others = {tuple(s) for label, s in seeds.items() if "`curve`" not in label or
              "×1e5" in label or "image" in label}
    assert others == {(0, 1, 2)}
    assert "Commands (seeds 0–4 for `curve`, 0–2 otherwise" in DOC
    ppo = [_json(run / "config.json") for p in OLD_ROWS.values() for run in _old(p)
           if "fql" not in run.name]
    assert {c["preset"] for c in ppo} == {"tuned"}
    assert {(c["r1"]["d_max_cap"] is not None, c["r1"]["progress_gain"]) for c in ppo} == {
        (True, 500.0)}
    assert "PPO runs use the default `tuned` preset's reward (R1, d_max capped, progress ×500)" \
        in DOC


def test_what_the_old_runs_say():
    features = [_outcomes(run) for run in _old(OLD_ROWS["PPO features, `curve`"])]
    winners = [(run, _first(_outcomes(run))) for run in _old(OLD_ROWS["PPO features, `curve`"])
               if "success" in _outcomes(run)]
    ((winner, attempt),) = winners
    image = [_outcomes(run) for run in _old(OLD_ROWS["PPO image, `curve`"])]
    s_curve = [_outcomes(run) for run in _old(OLD_ROWS["PPO features, `s-curve`"])]
    long = _outcomes(OLD / "curve500-features-seed0")
    assert sum(o.count("success") for o in features) == 1
    assert (f"One success in {sum(map(len, features))} PPO-features attempts on `curve` (seed "
            f"{winner.name[-1]}, attempt {attempt}), none in {sum(map(len, image))} image "
            f"attempts, none on `s-curve` ({sum(map(len, s_curve))}), none in {len(long)} "
            "attempts of one seed") in DOC
    assert not any("success" in o for o in [*image, *s_curve, long])
    paper = [_outcomes(run) for run in _old(OLD_ROWS["FQL `paper` + evolution, `curve`"])]
    firsts = [_first(o) for o in paper]
    assert None not in firsts
    counts = [o.count("success") for o in paper]
    assert (f"succeeded in every seed (median first success {statistics.median(firsts):g}, "
            f"{_span(counts)} successes per 50)") in DOC

    rows = _rows(OLD / "curve500-features-seed0" / "attempts.csv")
    early, late = rows[:50], rows[-50:]
    reward = [statistics.mean(float(r["reward_sum"]) for r in part) for part in (early, late)]
    steps = [round(statistics.mean(int(r["num_steps"]) for r in part)) for part in (early, late)]
    closest = [min(float(r["min_target_distance_m"]) for r in part) for part in (rows, early)]
    assert closest[0] == closest[1]
    assert (f"raised its mean reward sum from {_sci(reward[0])} (attempts 1–50) to "
            f"{_sci(reward[1])} (attempts {len(rows) - 49}–{len(rows)}) by colliding sooner "
            f"({steps[0]} → {steps[1]} steps an attempt); its closest approach never bettered "
            f"the {closest[1]:.2f} m of its first 50 attempts") in DOC
    assert reward[1] > reward[0] and steps[1] < steps[0]

    scaled = _old(OLD_ROWS["PPO features, reward ×1e5, `curve`"])
    assert {_json(run / "config.json")["ppo"]["reward_scale"] for run in scaled} == {1e5}
    assert not any("success" in _outcomes(run) for run in scaled)
    near = [min(float(r["min_target_distance_m"]) for r in _rows(run / "attempts.csv"))
            for run in scaled]
    assert (f"Scaling the rewards by 1e5 (units of α) did not change that in {len(scaled)} "
            f"seeds (no success; closest {min(near):.1f}–{max(near):.1f} m)") in DOC


def test_the_old_greedy_evaluations():
    ppo = _json(OLD / "curve-features-seed3" / "evaluation" / "evaluation.json")
    fql = _json(OLD / "curve-fql-paper-seed2" / "evaluation" / "evaluation.json")
    assert ppo["num_episodes"] == 20 and ppo["policy"].startswith("ppo")
    assert _outcomes(OLD / "curve-features-seed3").count("success") == 1
    assert (f"(`evofql evaluate`, {ppo['num_episodes']} jittered starts) of the one PPO run that "
            f"succeeded once (features, `curve`, seed 3): {_percent(ppo['success_rate'])} "
            f"success, {_percent(ppo['collision_rate'])} collision, "
            f"{_percent(ppo['timeout_rate'])} time-out") in DOC
    assert (f"FQL `paper` seed 2: {_percent(fql['success_rate'])}, "
            f"{_percent(fql['collision_rate'])} collisions") in DOC


def test_the_old_paper_runs_against_the_reproductions():
    here = [_outcomes(run) for run in _old(OLD_ROWS["FQL `paper` + evolution, `curve`"])]
    seeds = [int(run.name[-1]) for run in _old(OLD_ROWS["FQL `paper` + evolution, `curve`"])]
    there = [_outcomes(RESULTS / "tables" / "runs" / "paper" / "curve" / "r1-evo" /
                       f"seed-{seed:02d}") for seed in seeds]
    def firsts(runs):
        return ", ".join(str(_first(o)) for o in runs)
    assert (f"the same seeds {_span(seeds)} on `curve` gave first successes {firsts(here)} and "
            f"{_span([o.count('success') for o in here])} successes per 50 here, against "
            f"{firsts(there)} and a median of "
            f"{statistics.median(o.count('success') for o in there):g} successes per 50 "
            "there") in DOC
    assert (statistics.median(o.count("success") for o in here)
            < statistics.median(o.count("success") for o in there))



def test_the_links_to_generated_sections_land():
    links = re.findall(r"\]\(([\w.-]+\.md)#([^)]+)\)", DOC)
    assert {page for page, _ in links} >= {"results.md", "speed.md"}
    for page, anchor in links:
        assert anchor in heading_anchors(ROOT / "docs" / page), (page, anchor)
