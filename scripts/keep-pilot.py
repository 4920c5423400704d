"""Copy a development run's compact files into the repository, finished or not.

    python scripts/keep-pilot.py RUN_DIR TARGET_DIR

``config.json`` (its provenance kept), ``attempts.csv``, ``layouts.csv`` and ``evolution.csv``
as they are, and ``actions.csv`` counted from the trajectories
(:mod:`evofql.training.action_counts`): what ``results/navigator-pilots`` keeps of a pilot,
a few kilobytes where the run directory is megabytes. ``evofql export`` does the same for
the finished runs of an experiment.
"""

import shutil
import sys
from pathlib import Path

from evofql.training.action_counts import copy_action_counts
from evofql.training.run_dir import RunDir

KEPT = (RunDir.CONFIG, RunDir.ATTEMPTS, RunDir.LAYOUTS, RunDir.EVOLUTION)


def main(source: Path, target: Path) -> None:
    target.mkdir(parents=True, exist_ok=True)
    for name in KEPT:
        if (source / name).exists():
            shutil.copyfile(source / name, target / name)
    copy_action_counts(RunDir(source), RunDir(target))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(Path(sys.argv[1]), Path(sys.argv[2]))
