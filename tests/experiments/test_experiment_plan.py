"""The plan of runs behind the tables."""

from evofql.experiments.jobs import PlanSettings, plan_jobs


def test_both_presets_share_the_r0_runs(tmp_path):
    jobs = plan_jobs(PlanSettings(presets=("paper", "tuned"), scenarios=("curve",),
                                  tables=(3,), num_seeds=2), tmp_path)
    r0 = [job for job in jobs if job.config["reward"] == "r0"]
    r1 = [job for job in jobs if job.config["reward"] == "r1"]
    assert len(r0) == 2 * 2  # evo and non evo, two seeds, once for both presets
    assert len(r1) == 2 * 2 * 2  # and for each preset
    assert all(job.key.startswith("runs/r0/curve/") for job in r0)
    assert {job.config["preset"] for job in r1} == {"paper", "tuned"}


def test_table_five_waits_for_its_source(tmp_path):
    jobs = plan_jobs(PlanSettings(presets=("tuned",), scenarios=("curve", "s-curve"),
                                  tables=(5,), num_seeds=1), tmp_path)
    transfer = [job for job in jobs if job.depends_on]
    keys = {job.key for job in jobs}
    assert len(transfer) == 2 and all(job.depends_on in keys for job in transfer)
    for job in transfer:
        assert job.config["init_qtable"].endswith(f"{job.depends_on}/qtable.json")
        assert job.config["scenario"] == "s-curve"


def test_the_evofql_preset_has_its_own_r0_runs(tmp_path):
    # evofql changes the perception and the camera, so R0 under it is not paper's R0
    jobs = plan_jobs(PlanSettings(presets=("paper", "evofql"), scenarios=("curve",),
                                  tables=(3,), num_seeds=1), tmp_path)
    r0 = {job.key: job.config for job in jobs if job.config["reward"] == "r0"}
    assert sorted(r0) == ["runs/evofql/curve/r0-evo/seed-00", "runs/evofql/curve/r0-noevo/seed-00",
                          "runs/r0/curve/r0-evo/seed-00", "runs/r0/curve/r0-noevo/seed-00"]
    assert r0["runs/evofql/curve/r0-evo/seed-00"]["preset"] == "evofql"
    assert r0["runs/evofql/curve/r0-evo/seed-00"]["perception"]["densities"] == "translational"
    assert r0["runs/r0/curve/r0-evo/seed-00"]["perception"]["densities"] == "total"
