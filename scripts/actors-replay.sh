#!/bin/bash
# The runs of results/actors-replay/README.md (two actors replaying each other's steps
# against one robot, seeds 110-119), one run at a time: finished runs are skipped, stopped
# ones resumed. Each finished run's files are copied into results/actors-replay/, and
# docs/speed.md is regenerated from them. Run from the repository's root:
#   bash scripts/actors-replay.sh [RUNS_DIR]   (default runs/actors-replay)
set -euo pipefail
runs=${1:-runs/actors-replay}
export MUJOCO_GL=${MUJOCO_GL:-egl}
for seed in $(seq 110 119); do
  for cell in one two; do
    out=$runs/$cell/seed-$seed
    if [ ! -f "$out/finished.json" ]; then
      flags=()
      [ "$cell" = two ] && flags+=(--actors 2 --actor-updates replay)
      [ -d "$out" ] && flags+=(--resume)
      .venv/bin/evofql train --preset evofql --scenario s-curve --seed "$seed" --attempts 50 \
        --quiet "${flags[@]}" --out "$out"
    fi
    kept=results/actors-replay/$cell/seed-$seed
    mkdir -p "$kept"
    for name in attempts.csv config.json evolution.csv finished.json summary.json; do
      cp "$out/$name" "$kept/$name"
    done
  done
done
.venv/bin/evofql bench page results/speed --markdown docs/speed.md
