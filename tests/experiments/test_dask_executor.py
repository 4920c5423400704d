from pathlib import Path

import pytest

from evofql.report.csv_tables import tables_csv
from evofql.report.reproduction import reproduce

distributed = pytest.importorskip("distributed")


def test_dask_cluster_gives_the_same_numbers_as_the_process_pool(tiny_reproduction,
                                                                tiny_settings, tmp_path,
                                                                dask_command_line):
    """On a worker started the usual way, one thread per job (here two), each job in a
    process of its own."""
    _, pool = tiny_reproduction
    address = dask_command_line.scheduler()
    dask_command_line.worker(nthreads=2)
    dask_command_line.wait_for_workers(1)
    dask = reproduce(tiny_settings, tmp_path / "out", scheduler=address)
    assert [r.status for r in dask.results] == ["done"] * len(pool.results)
    assert tables_csv(dask.tables) == tables_csv(pool.tables)
    for mine, theirs in zip(dask.results, pool.results, strict=True):
        assert mine.job.key == theirs.job.key
        for name in ("attempts.csv", "qtable.json"):
            assert (Path(mine.job.run_dir) / name).read_text() == \
                (Path(theirs.job.run_dir) / name).read_text()
