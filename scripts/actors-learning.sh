#!/bin/bash
# The runs of results/actors-UPDATES/README.md (two actors with --actor-updates UPDATES
# against one robot, ten seeds from FIRST_SEED), one run at a time: finished runs are skipped,
# stopped ones resumed. Each finished run's files are copied into results/actors-UPDATES/, and
# docs/speed.md is regenerated from them. Run from the repository's root:
#   bash scripts/actors-learning.sh UPDATES FIRST_SEED [RUNS_DIR]
#   (e.g. lockstep 120; replay 110; RUNS_DIR default runs/actors-UPDATES)
set -euo pipefail
updates=$1 first=$2
runs=${3:-runs/actors-$updates}
export MUJOCO_GL=${MUJOCO_GL:-egl}
for seed in $(seq "$first" $((first + 9))); do
  for cell in one two; do
    out=$runs/$cell/seed-$seed
    if [ ! -f "$out/finished.json" ]; then
      flags=()
      [ "$cell" = two ] && flags+=(--actors 2 --actor-updates "$updates")
      [ -d "$out" ] && flags+=(--resume)
      .venv/bin/evofql train --preset evofql --scenario s-curve --seed "$seed" --attempts 50 \
        --quiet "${flags[@]}" --out "$out"
    fi
    kept=results/actors-$updates/$cell/seed-$seed
    mkdir -p "$kept"
    for name in attempts.csv config.json evolution.csv finished.json summary.json; do
      cp "$out/$name" "$kept/$name"
    done
  done
done
.venv/bin/evofql bench page results/speed --markdown docs/speed.md
