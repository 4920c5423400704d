"""``docs/speed.md``: the speed and scale figures, generated from the JSON files the benchmarks
write into ``results/speed/`` (``evofql bench flow --json``, ``evofql bench soak --json``), so
that no speed figure in the docs is copied by hand.

Each section names the command that measured it; a file not there yet gives a section that
says so and how to make it.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from evofql.analysis.actors_comparison import ActorsComparison, compare_actors

FLOW_FILE = "flow.json"
SOAK_FILE = "soak.json"
TRAINING_FILE = "training.json"
PERCEPTION_FILE = "perception.json"
STEP_FILE = "step.json"
ACTORS_FILES = ("actors.json", "actors-lockstep.json")
"""``bench actors``'s files: the rounds (``--actor-updates sum``), and the lockstep."""
PAGE_COMMAND = "evofql bench page results/speed --markdown docs/speed.md"
FLOW_COMMAND = f"evofql bench flow --json results/speed/{FLOW_FILE}"
SOAK_COMMAND = f"evofql bench soak --attempts 5000 --time-limit 2 --json results/speed/{SOAK_FILE}"
PERCEPTION_COMMAND = f"evofql bench perception --json results/speed/{PERCEPTION_FILE}"
STEP_COMMAND = f"evofql bench step --json results/speed/{STEP_FILE}"
TRAINING_COMMAND = f"evofql bench training --json results/speed/{TRAINING_FILE}"
ACTORS_COMMANDS = ("evofql bench actors --actor-updates sum --json "
                   f"results/speed/{ACTORS_FILES[0]}",
                   f"evofql bench actors --json results/speed/{ACTORS_FILES[1]}")
CLASSIC_METHOD = "ours: horn_schunck defaults"
"""The row of ``bench flow`` that is the paper's classic HS (α = 1, 100 iterations, 256²)."""
DEFAULT_METHOD = "ours: pipeline default"


def _read(folder: Path, name: str) -> dict[str, Any] | None:
    path = folder / name
    return json.loads(path.read_text(encoding="utf-8")) if path.is_file() else None


ACTORS_COMPARISONS = (
    ("actors", "Learning per attempt with two actors", "`--actors 2 --actor-updates sum`"),
    ("actors-replay", "Learning per attempt with two actors replaying each other's steps",
     "`--actors 2 --actor-updates replay`"),
    ("actors-lockstep", "Learning per attempt with two actors in lockstep",
     "`--actors 2 --actor-updates lockstep`"))
"""The learning comparisons of two actors with one robot: the folder beside
``results/speed`` that holds the runs, the section's title, and the actors' flags."""
ACTORS_RULE_SEEDS = 10
"""The seeds each comparison's rule names (its README): with fewer finished in both cells,
the figures so far are shown and no verdict."""


def speed_markdown(folder: Path, actors_runs: Path | None = None) -> str:
    """The page's text from the benchmarks' files in ``folder`` (``results/speed``) and the
    learning comparisons of two actors (:data:`ACTORS_COMPARISONS`) in the folders beside
    it, or the first of them in ``actors_runs``."""
    lines = [
        "# Speed and scale", "",
        "Generated from `results/speed/` by `" + PAGE_COMMAND + "`; every figure below was "
        "measured by the command named in its section, on the machine that ran it (the "
        "project's shared 2-core development machine unless the file says otherwise). "
        "Absolute times vary with the machine and its load; the ratios are measured in the "
        "same run against a peer.", ""]
    lines += _flow_section(_read(folder, FLOW_FILE))
    lines += _perception_section(_read(folder, PERCEPTION_FILE))
    lines += _step_section(_read(folder, STEP_FILE))
    lines += _training_section(_read(folder, TRAINING_FILE))
    lines += _soak_section(_read(folder, SOAK_FILE))
    lines += ["## Many actors, one learner", ""]
    for name, command in zip(ACTORS_FILES, ACTORS_COMMANDS, strict=True):
        lines += _actors_section(_read(folder, name), command)
    for index, (name, title, flags) in enumerate(ACTORS_COMPARISONS):
        runs = actors_runs if actors_runs is not None and index == 0 else folder.parent / name
        lines += _actors_learning_section(compare_actors(runs), name, title, flags)
    return "\n".join(lines).rstrip("\n") + "\n"


def _missing(command: str) -> list[str]:
    return ["Not measured yet: run the command above.", ""]


def _flow_section(flow: dict[str, Any] | None) -> list[str]:
    lines = ["## Optical flow, one frame", "", "```", FLOW_COMMAND, "```", ""]
    if flow is None:
        return lines + _missing(FLOW_COMMAND)
    motions = list(flow["methods"][0]["epe"])
    lines += [
        f"{flow['size']}×{flow['size']} synthetic textured pairs, median of "
        f"{flow['repeats']} timed calls, one thread. EPE: mean endpoint error (px) against "
        "the known motion. × classic: time over the classic HS's (the paper's variant: "
        "single scale, α = 1, 100 Jacobi iterations on the full frame).", "",
        "| Method | ms / frame | × classic | " + " | ".join(f"EPE {m}" for m in motions) + " |",
        "|---|---:|---:|" + "---:|" * len(motions)]
    for row in flow["methods"]:
        lines.append(f"| {row['name']} | {row['ms']:.2f} | {row['ratio']:.2f} | "
                     + " | ".join(f"{row['epe'][m]:.3f}" for m in motions) + " |")
    by_name = {row["name"]: row for row in flow["methods"]}
    classic, default = by_name[CLASSIC_METHOD], by_name[DEFAULT_METHOD]
    lines += ["",
              f"The classic HS costs **{classic['ms'] / default['ms']:.1f}×** the pipeline's "
              f"default flow ({classic['ms']:.2f} against {default['ms']:.2f} ms a frame). "
              "With zero boundaries it agrees with pyoptflow to "
              f"{flow['max_difference_from_pyoptflow_px']:.1e} px.", ""]
    return lines


def _soak_section(soak: dict[str, Any] | None) -> list[str]:
    lines = ["## A long run in one process", "", "```", SOAK_COMMAND, "```", ""]
    if soak is None:
        return lines + _missing(SOAK_COMMAND)
    base, end = soak["baseline_attempt"], soak["num_attempts"]
    lines += [
        f"One real training run (preset `tuned`, R1 with the evolutionary correction) of "
        f"{end} attempts and {soak['num_steps']} control steps, writing its files after every "
        f"attempt, {soak['wall_s'] / 60:.0f} min. Early: attempts 2–{base}; late: the last "
        f"{base - 1}. Slopes: least squares over the attempts from {base} on.", "",
        "| Measure | Early | Late | Slope per 1000 attempts |", "|---|---:|---:|---:|",
        f"| Resident memory (MiB) | {soak['rss_baseline_mib']:.1f} | {soak['rss_end_mib']:.1f}"
        f" | ({soak['rss_growth']:+.1%} in all) |",
        f"| Time per control step (ms) | {soak['step_ms_early']:.2f} | "
        f"{soak['step_ms_late']:.2f} | ({soak['relative_step_ratio']:.2f}× relative to a "
        "bare render timed beside it) |",
        f"| Between attempts: evolution and files (ms) | {soak['bookkeeping_ms_early']:.1f} |"
        f" {soak['bookkeeping_ms_late']:.1f} | {soak['bookkeeping_ms_per_1000']:+.2f} ms |",
        f"| Checkpoint (KiB) | | {soak['checkpoint_kib_end']:.1f} | "
        f"{soak['checkpoint_kib_per_1000']:+.3f} KiB |", "",
        "The rows of `attempts.csv`, `evolution.csv` and `layouts.csv` are appended, and the "
        "checkpoint holds the archive of the tables eq. (7) breeds from and the lengths of "
        "those files, not the rows: over these attempts the time between attempts changed by "
        f"{soak['bookkeeping_ms_per_1000']:+.2f} ms and the checkpoint by "
        f"{soak['checkpoint_kib_per_1000']:+.3f} KiB per 1000 attempts (least squares), "
        f"against {soak['bookkeeping_ms_early']:.1f} ms and {soak['checkpoint_kib_end']:.1f} "
        "KiB in all; memory is "
        + ("within" if soak["rss_within_tolerance"] else "**beyond**")
        + " the soak's 10 % bound.", ""]
    return lines


def _training_section(timing: dict[str, Any] | None) -> list[str]:
    lines = ["## Where a training run's time goes", "", "```", TRAINING_COMMAND, "```", ""]
    if timing is None:
        return lines + _missing(TRAINING_COMMAND)
    verdict = "within" if timing["within_target"] else "**beyond**"
    lines += [
        f"A real training run (preset `{timing['preset']}`, {timing['scenario']}, "
        f"{timing['num_attempts']} attempts, {timing['num_steps']} steps, its files written "
        "after every attempt) clocked part by part, against the bare loop of `evofql bench "
        "step` timed in the same process between its attempts. Wall ms per control step "
        "(means: what a run pays).", "",
        "| Part | ms / step |", "|---|---:|",
        f"| Steps (env step, perception, FQL, the loop) | {timing['steps_ms']:.3f} |",
        f"| Attempt ends (evolution, files) | {timing['ends_ms']:.3f} |",
        f"| Attempt starts (resets) | {timing['starts_ms']:.3f} |",
        f"| **The run** | **{timing['run_ms']:.3f}** |",
        f"| `bench step`'s loop (the peer) | {timing['peer_ms']:.3f} |", "",
        f"Gap: **{timing['gap']:+.1%}** ({verdict} the 15 % target). An attempt's end takes "
        f"{timing['end_ms_per_attempt']:.1f} ms, a start {timing['start_ms_per_attempt']:.1f} "
        f"ms; the run's set-up and end, once, {timing['setup_s']:.1f} s.", ""]
    return lines


def _actors_section(actors: dict[str, Any] | None, command: str) -> list[str]:
    lines = ["```", command, "```", ""]
    if actors is None:
        return lines + _missing(command)
    n = actors["actors"]
    updates = actors.get("actor_updates", "sum")
    flags = f"--actors {n} --actor-updates {updates}"
    copies = "steps_per_s_copies" in actors
    lines += [
        f"The same run (preset `{actors['preset']}`, {actors['scenario']}, "
        f"{actors['attempts']} attempts of at most {actors['time_limit_s']:g} s) with one robot "
        f"and with `{flags}`"
        + (f", and {n} copies of the one-robot run at once in {n} processes (what the machine "
           f"gives {n} robots with nothing shared), each twice in the order 1, {n} actors, "
           "copies, copies, actors, 1"
           if copies else f", each twice in the order 1, {n}, {n}, 1")
        + "; wall time including the processes' start.", "",
        "| | Attempts / s | Steps / s |", "|---|---:|---:|",
        f"| One robot | {actors['attempts_per_s_one']:.2f} | {actors['steps_per_s_one']:.0f} |"]
    if copies:
        lines.append(f"| {n} one-robot runs at once | {actors['attempts_per_s_copies']:.2f} | "
                     f"{actors['steps_per_s_copies']:.0f} |")
    lines += [
        f"| `{flags}` | {actors['attempts_per_s_actors']:.2f} | "
        f"{actors['steps_per_s_actors']:.0f} |",
        f"| Ratio to one robot | **{actors['attempts_ratio']:.2f}×** | "
        f"{actors['steps_ratio']:.2f}× |", ""]
    if copies:
        lines += [
            f"{n} independent runs at once make {actors['copies_steps_ratio']:.2f}× one robot's "
            f"steps per second on this machine; the actors, sharing one table, "
            f"{actors['steps_of_copies']:.0%} of that.", ""]
    return lines


def _actors_learning_section(comparison: ActorsComparison | None, name: str, title: str,
                             flags: str) -> list[str]:
    lines = [f"## {title}", "",
             "The rule, written before the runs, and the commands are in "
             f"`results/{name}/README.md`: preset `evofql`, s-curve, 50 attempts, fresh seeds, "
             f"one robot against {flags}.", ""]
    if comparison is None:
        return [*lines, "Not run yet (no seed finished in both cells).", ""]
    done = f"{comparison.seeds[0]}–{comparison.seeds[-1]}"
    lines[-2] = lines[-2].replace("fresh seeds", f"fresh seeds {done}"
                                  if len(comparison.seeds) >= ACTORS_RULE_SEEDS
                                  else f"fresh seeds (finished so far: {done})")
    one, two = comparison.successes["one"], comparison.successes["two"]
    first_one, first_two = comparison.first["one"], comparison.first["two"]
    test, survival = comparison.successes_test, comparison.first_test
    lines += [
        f"Seeds finished in both: {len(comparison.seeds)}. Successes per run: median "
        "[bootstrap 95 % interval] seeds with one / seeds; first success: Kaplan–Meier "
        "median [95 % interval] of the attempts, censored at the budget.", "",
        "| | Successes per run | First success |", "|---|---|---|",
        f"| One robot | {one.text()} | {first_one.text()} |",
        f"| Two actors | {two.text()} | {first_two.text()} |", "",
        f"Two actors against one robot: successes, Wilcoxon signed-rank paired by seed, "
        f"p = {test.p_value:.3g}, r = {test.rank_biserial:+.2f}; first success, log-rank "
        f"p = {survival.p_value:.3g}"
        + ("" if survival.hazard_ratio is None else f", hazard ratio {survival.hazard_ratio:.2f}")
        + (f". Verdict by the rule: **{comparison.verdict}**. With "
           if len(comparison.seeds) >= ACTORS_RULE_SEEDS else
           f". INCOMPLETE: {len(comparison.seeds)} of the rule's {ACTORS_RULE_SEEDS} seeds, "
           "no verdict yet. With ")
        + f"{len(comparison.seeds)} pairs "
        + ("no effect is detectable at this size (α = 0.05, 80 % power)"
           if round(comparison.detectable_r, 2) > 1 else
           "the Wilcoxon test detects (α = 0.05, 80 % power) only the largest effect, "
           "|r| = 1 (every pair the same way)"
           if round(comparison.detectable_r, 2) == 1 else
           f"the Wilcoxon test detects (α = 0.05, 80 % power) only |r| ≥ "
           f"{comparison.detectable_r:.2f}")
        + ".", ""]
    return lines


def _perception_section(perception: dict[str, Any] | None) -> list[str]:
    lines = ["## The perception against the true image motion", "",
             "```", PERCEPTION_COMMAND, "```", ""]
    if perception is None:
        return lines + _missing(PERCEPTION_COMMAND)
    targets = perception["targets"]
    lines += [
        f"The scripted drive of a1–a4 ({perception['steps']} frames, a4 also before a wall "
        "ahead), every method perceiving the same frames, scored against the image motion "
        "that MuJoCo's depth buffer and the camera poses give. rel EPE: median over the steps "
        "of the mean endpoint error over the mean true flow, on textured wall pixels; sign u: "
        "share of region-steps whose mean u has the true sign; r: correlation of a region's "
        "‖flow‖ with the truth's; near ρ: Spearman correlation of a region's density with "
        "1 / its nearest wall's depth, total and translational densities; ms: the whole "
        f"perception of a frame, one core, and its ratio to `{perception['peer']}` in the same "
        f"run. Targets of the default: sign u ≥ {100 * targets['sign_agreement']:.0f} %, "
        f"r ≥ {targets['magnitude_correlation']}, rel EPE ≤ {targets['relative_epe']}, "
        f"≤ {targets['ms']} ms.", ""]
    for scenario, rows in perception["scenarios"].items():
        lines += [f"**{scenario}**", "",
                  "| Method | rel EPE | sign u | r | near ρ total / transl. | ms | × "
                  f"{perception['peer']} | targets |", "|---|---:|---:|---:|---:|---:|---:|---|"]
        for row in rows:
            truth = row["name"] == "truth"
            near = f"{_fixed(row['nearness_total'])} / {_fixed(row['nearness_translational'])}"
            if truth:
                lines.append(f"| {row['name']} | | | | {near} | | | |")
                continue
            lines.append(
                f"| {row['name']} | {_fixed(row['relative_epe'])} | "
                f"{_percent(row['sign_agreement'])} | {_fixed(row['magnitude_correlation'])} | "
                f"{near} | {row['ms']:.2f} | {row['ratio']:.2f} | "
                f"{'meets' if row['meets'] else 'misses'} |")
        lines.append("")
    return lines


def _fixed(value: float | None) -> str:
    return "–" if value is None else f"{value:.2f}"


def _percent(share: float | None) -> str:
    return "–" if share is None else f"{100 * share:.0f} %"


def _step_section(step: dict[str, Any] | None) -> list[str]:
    lines = ["## One control step of training, part by part", "",
             "```", STEP_COMMAND, "```", ""]
    if step is None:
        return lines + _missing(STEP_COMMAND)
    lines += [
        f"{step['steps']} learning steps of FQL on {step['scenario']} (flow grid "
        f"1/{step['downsample']}), each part timed on the wall clock and on the process's CPU "
        "clock (what it costs, whoever else runs on the machine); beside them a bare 256² "
        f"render of the same states, timed every {step['pair_every']} steps. Milliseconds, "
        "median [10th–90th percentile].", "",
        "| Part | Wall ms | CPU ms |", "|---|---:|---:|"]
    wall, cpu = step["clocks"]["wall"], step["clocks"]["cpu"]
    for part in wall["parts_ms"]:
        cells = [f"{c['parts_ms'][part]['median']:.3f} [{c['parts_ms'][part]['p10']:.3f}–"
                 f"{c['parts_ms'][part]['p90']:.3f}]" for c in (wall, cpu)]
        lines.append(f"| {part} | {cells[0]} | {cells[1]} |")
    lines += ["", "The total in units of a bare render, by blocks of steps (the median of the "
              "blocks' ratios, then their range): "
              + "; ".join(f"{name} {c['block_ratio_median']:.2f}× ({c['block_ratio_min']:.2f}–"
                          f"{c['block_ratio_max']:.2f}×, {c['blocks']} blocks)"
                          for name, c in (("wall", wall), ("CPU", cpu))) + ".", ""]
    return lines
