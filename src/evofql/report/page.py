"""``DIR/report/index.html``: one self-contained page (images inlined as base64 PNG data
URIs and videos as WebM ones, no scripts, no network) with the tables, the claims, the
figures and the videos (:mod:`evofql.report.videos`); the PNGs and videos are also written
beside it."""

from __future__ import annotations

import base64
import html
import json
from collections.abc import Callable
from pathlib import Path

from evofql.analysis.claims import MANN_WHITNEY, NO_CLAIMS, check_claims
from evofql.analysis.failure_modes import OVERSHOOT, SIDE_SCRAPE, find_failure_examples
from evofql.analysis.fidelity import fidelity_comparisons
from evofql.analysis.tables import CELL_LEGEND, Table, build_tables, has_trajectories
from evofql.environment.rewards import R1Settings
from evofql.experiments.export import EXPORT_FILE, is_exported_finished
from evofql.experiments.jobs import PlanSettings, is_finished, jobs_by_key, plan_jobs
from evofql.experiments.reproduction import PLAN_FILE
from evofql.experiments.reproduction import read_plan as read_plan_settings
from evofql.experiments.wall_time import (
    METHOD,
    WALL_TIME_HEADER,
    job_groups,
    run_timing,
    wall_time_rows,
)
from evofql.experiments.worker import ERROR_FILE
from evofql.perception.pipeline import PerceptionSettings
from evofql.report import figures
from evofql.report.provenance_section import check_provenance, provenance_html
from evofql.report.videos import MAX_VIDEOS, VideoResult, videos_section
from evofql.training.run_dir import RunDir

STYLE = """
body { font-family: sans-serif; max-width: 1250px; margin: 1em auto; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.3em 0.6em; text-align: left; }
th { background: #eef; } td.paper { color: #555; background: #f7f7f7; }
video { max-width: 100%; display: block; }
img { max-width: 100%; border: 1px solid #ddd; margin: 0.3em 0; }
.agrees { color: #1a7f37; } .disagrees { color: #b42318; } .mixed { color: #9a6700; }
"""


def read_plan(out_dir: Path) -> tuple[PlanSettings, dict]:
    """The :class:`PlanSettings` of the reproduction in ``out_dir`` (checked strictly,
    :func:`evofql.experiments.reproduction.read_plan`) and its ``plan.json`` document (for
    the ``provenance`` the reproduction was started with)."""

    path = Path(out_dir) / PLAN_FILE
    if not path.exists():
        raise OSError(f"{path} not found: is {out_dir} the --out of 'evofql reproduce'?")
    settings = read_plan_settings(path)
    return settings, json.loads(path.read_text())


def _image(path: Path | None, caption: str) -> str:
    if path is None:
        return f"<p><em>{html.escape(caption)}: none found in these runs.</em></p>"
    data = base64.b64encode(Path(path).read_bytes()).decode("ascii")
    return (f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def table_html(table: Table) -> str:
    head = "".join(f"<th>{html.escape(c.label)}</th><th>paper</th>" for c in table.columns)
    rows = []
    for row in table.rows:
        cells = "".join(f"<td>{html.escape(table.ours(row, c))}</td>"
                        f'<td class="paper">{html.escape(table.paper(row, c))}</td>'
                        for c in table.columns)
        rows.append(f"<tr><th>{html.escape(row.label)}</th>{cells}</tr>")
    return (f'<h3 id="table{table.number}-{table.preset}">{html.escape(table.title)}</h3>'
            f"<table><tr><th>Model</th>{head}</tr>{''.join(rows)}</table>")


def _fidelity_html(tables) -> list[str]:
    """The fidelity rows against the preset's own (:mod:`evofql.analysis.fidelity`), one
    item per comparison; nothing without fidelity rows."""
    items = []
    for table in tables:
        for c in fidelity_comparisons(table) if table.number in (3, 4) else []:
            if c.result is None:
                items.append(f"<li>{html.escape(c.label)}: no runs</li>")
                continue
            effect = (f"r = {c.effect:+.2f}" if c.test == MANN_WHITNEY else
                      "HR —" if c.effect is None else f"HR {c.effect:.2f}")
            items.append(f"<li>Table {table.number}, {html.escape(c.label)}: {effect}, "
                         f"{html.escape(c.test)} p {c.result.p_value:.3g}, Holm p "
                         f"{c.adjusted_p:.3g}</li>")
    if not items:
        return []
    return ["<h2>The paper’s perception against the preset’s (fidelity rows)</h2><p>Not a "
            "claim of the paper: HR &gt; 1 or r &gt; 0 where the paper’s classic Horn–Schunck "
            "does better (<code>evofql.analysis.fidelity</code>).</p><ul>", *items,
            "</ul>"]


def _wall_time_html(finished) -> list[str]:
    """The wall time of the finished runs by kind (:mod:`evofql.experiments.wall_time`), as
    a table; nothing when no run is timed."""
    groups = job_groups(finished)
    rows = wall_time_rows({label: [run_timing(RunDir(job.run_dir)) for job in jobs]
                           for label, jobs in groups.items()})
    if not rows:
        return []
    head = "".join(f"<th>{html.escape(name)}</th>" for name in WALL_TIME_HEADER)
    cells = "".join("<tr>" + "".join(f"<td>{html.escape(cell)}</td>" for cell in row)
                    + "</tr>" for row in rows)
    return [f"<h2>Wall time</h2><p>From the runs' {html.escape(METHOD)}, breaks where a run "
            "was stopped and resumed left out; with W runs at a time the experiment took "
            "about run-hours / W on the machine that ran them, under its load then.</p>",
            f"<table><tr>{head}</tr>{cells}</table>"]


def write_report(out_dir: Path, *, max_videos: int = MAX_VIDEOS, workers: int = 1,
                 on_video: Callable[[VideoResult], None] | None = None) -> Path:
    """Write ``out_dir/report/index.html``, its PNGs and videos from the runs in ``out_dir``.

    Parameters
    ----------
    out_dir : Path
        The ``--out`` of ``evofql reproduce``.
    max_videos : int
        Videos of the cells' best runs to make at most; 0: none
        (:func:`evofql.report.videos.videos_section`).
    workers : int
        Processes that make the videos in parallel.
    on_video : callable, optional
        Called with each video made, as it is made (progress).
    """
    out_dir = Path(out_dir)
    settings, plan = read_plan(out_dir)
    jobs = plan_jobs(settings, out_dir)
    by_key = jobs_by_key(jobs)
    report = out_dir / "report"
    report.mkdir(parents=True, exist_ok=True)
    if (out_dir / EXPORT_FILE).exists():  # an exported copy (results/NAME): no trajectories
        def finished_of(job):
            return is_exported_finished(job, out_dir)
    else:
        finished_of = is_finished
    finished = [j for j in jobs if finished_of(j)]
    with_trajectories = bool(finished) and all(has_trajectories(j) for j in finished)
    tables = build_tables(settings, jobs, distinct=with_trajectories, finished=finished_of)
    claims = check_claims(tables)
    failed = [j for j in jobs if (Path(j.run_dir) / ERROR_FILE).exists()]
    body = [f"<h1>evofql: Tables III–V reproduced</h1><p>{len(finished)} of {len(jobs)} runs "
            f"finished; {len(failed)} failed. Seeds: {settings.num_seeds}; budget "
            f"{settings.num_attempts} attempts (Tables III–IV share these runs), "
            f"{settings.num_transfer_attempts} for Table V; time limit per attempt: "
            f"{settings.time_limit_s or 'the scenario’s'} s.</p>",
            provenance_html(check_provenance(plan.get("provenance"),
                                             {j.key: RunDir(j.run_dir) for j in finished})),
            *_wall_time_html(finished),
            f"<p>{html.escape(CELL_LEGEND)}</p>", "<h2>Tables</h2>"]
    body += [table_html(t) for t in tables]
    body.append(_image(figures.plot_first_successes(tables, report / "first-success.png"),
                       "Table III as a picture: the share of runs with a first success by "
                       "each attempt (Kaplan–Meier, censored at the budget)"))
    body.append("<h2>The paper’s claims against ours</h2><ul>")
    body += [f'<li><b>{html.escape(c.preset)}</b>: {html.escape(c.claim)}: '
             f'<b class="{c.verdict.split()[0]}">{html.escape(c.verdict)}</b> '
             f"({html.escape(c.detail)})</li>" for c in claims]
    body.append("</ul>" if claims else f"</ul><p>{html.escape(NO_CLAIMS)}</p>")
    body += _fidelity_html(tables)
    if failed:
        body.append("<h2>Failed runs</h2><ul>")
        body += [f"<li>{html.escape(j.key)}: "
                 f"{html.escape((Path(j.run_dir) / ERROR_FILE).read_text().splitlines()[-1])}"
                 "</li>" for j in failed]
        body.append("</ul>")
    body.append("<h2>Learning curves</h2>")
    for preset in settings.presets:
        path = figures.plot_learning_curves(by_key, preset, settings.scenarios, settings.seeds,
                                            report / f"learning-{preset}.png",
                                            finished=finished_of)
        body.append(_image(path, f"closest approach so far, median and 25–75 % band over "
                                 f"seeds, preset '{preset}'"))
    if not with_trajectories:
        body.append("<p><em>These runs carry no trajectories (an exported copy, "
                    "<code>evofql export</code>): Table IV's distinct solutions, the successful "
                    "attempts (Fig. 8), the videos and the failure modes (Fig. 9) are left "
                    "out.</em></p>")
        return _write_page(report, body + _fixed_figures(report))
    body.append("<h2>Successful attempts (Fig. 8)</h2>")
    for preset in settings.presets:
        path = figures.plot_successes(by_key, preset, settings.scenarios, settings.seeds,
                                      report / f"successes-{preset}.png", root=out_dir)
        body.append(_image(path, f"successful attempts, preset '{preset}'"))
    body.append(videos_section(settings, by_key, report, max_videos=max_videos,
                               workers=workers, on_done=on_video))
    body.append("<h2>Failure modes (Fig. 9)</h2><p>Found by the heuristics of "
                "<code>evofql.analysis.failure_modes</code>.</p>")
    examples = find_failure_examples((j.config["scenario"], Path(j.run_dir)) for j in finished)
    for number, kind in enumerate((OVERSHOOT, SIDE_SCRAPE)):
        body.append(_image(figures.plot_failures(examples, kind,
                                                 report / f"failure-{'ab'[number]}.png"), kind))
    return _write_page(report, body + _fixed_figures(report))


def _fixed_figures(report: Path) -> list[str]:
    """The figures that depend on no run: R1's responses, the memberships, a flow field."""
    from evofql.visualisation.perception import plot_memberships
    from evofql.visualisation.reward_responses import write_reward_plots
    body = []
    body.append("<h2>Reward responses of R1 (Figs. 5–6)</h2>")
    for preset in ("paper", "tuned"):
        r1 = R1Settings.paper() if preset == "paper" else R1Settings.tuned()
        for path in write_reward_plots(report, r1, name=f"{preset}-r1"):
            body.append(_image(path, f"{path.stem}, preset '{preset}'"))
    body.append("<h2>Membership functions (Fig. 3) and a flow field (Fig. 1b)</h2>")
    perception = PerceptionSettings()
    body.append(_image(plot_memberships(report / "memberships.png",
                                        thin_full=perception.thin_full,
                                        thin_zero=perception.thin_zero,
                                        shape=perception.membership_shape),
                       "thin and dense memberships"))
    body.append(_image(figures.plot_flow_field(report / "flow-field.png"),
                       "estimated and true optical flow after three steps of a2 (left) in "
                       "scenario 1"))
    return body


def _write_page(report: Path, body: list[str]) -> Path:
    page = report / "index.html"
    page.write_text("<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
                    f"<title>evofql report</title><style>{STYLE}</style></head><body>"
                    + "\n".join(body) + "</body></html>\n", encoding="utf-8")
    return page
