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

FLOW_FILE = "flow.json"
SOAK_FILE = "soak.json"
PAGE_COMMAND = "evofql bench page results/speed --markdown docs/speed.md"
FLOW_COMMAND = f"evofql bench flow --json results/speed/{FLOW_FILE}"
SOAK_COMMAND = f"evofql bench soak --attempts 5000 --time-limit 2 --json results/speed/{SOAK_FILE}"
CLASSIC_METHOD = "ours: horn_schunck defaults"
"""The row of ``bench flow`` that is the paper's classic HS (α = 1, 100 iterations, 256²)."""
DEFAULT_METHOD = "ours: pipeline default"


def _read(folder: Path, name: str) -> dict[str, Any] | None:
    path = folder / name
    return json.loads(path.read_text(encoding="utf-8")) if path.is_file() else None


def speed_markdown(folder: Path) -> str:
    """The page's text from the benchmarks' files in ``folder`` (``results/speed``)."""
    lines = [
        "# Speed and scale", "",
        "Generated from `results/speed/` by `" + PAGE_COMMAND + "`; every figure below was "
        "measured by the command named in its section, on the machine that ran it (the "
        "project's shared 2-core development machine unless the file says otherwise). "
        "Absolute times vary with the machine and its load; the ratios are measured in the "
        "same run against a peer.", ""]
    lines += _flow_section(_read(folder, FLOW_FILE))
    lines += _soak_section(_read(folder, SOAK_FILE))
    return "\n".join(lines).rstrip("\n") + "\n"


def _missing(command: str) -> list[str]:
    return ["Not measured yet: run", "", "```", command, "```", ""]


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
        "those files, so neither the time between attempts nor the checkpoint grows with the "
        "run; memory is "
        + ("within" if soak["rss_within_tolerance"] else "**beyond**")
        + " the soak's 10 % bound.", ""]
    return lines
