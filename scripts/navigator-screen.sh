#!/bin/bash
# The navigator's screen, each stage by the rule docs/navigator.md committed before its runs:
# the second round (seeds 11-15), the third (seeds 21-25, progress-closest over the second's
# choice), then the confirmation (seeds 100-109: the chosen variant against the control).
# Idempotent: every stage resumes from its checkpoints in RUNS (default runs/), or, on a fresh
# machine, from its export in results/; each stage is exported when it ends. A stage whose
# decision is not made yet (runs still to train or validate) stops the script: run it again.
# From the repository's root:   bash scripts/navigator-screen.sh [RUNS]
set -euo pipefail
runs=${1:-runs}
export MUJOCO_GL=${MUJOCO_GL:-egl}
evofql=.venv/bin/evofql
control="bearing-3 stall-mode safety-ring relative-score"

kept_starts=()  # the attempts whose start records the exports keep (export --starts)

ablate() {  # ablate NAME FLAGS...: run (or resume) the stage NAME, then export it
  local name=$1 out=$runs/$1
  shift
  local seed=()
  if [ ! -f "$out/navigator-ablation.json" ] && [ -d "results/$name" ]; then
    seed=(--from-results "results/$name")
  fi
  echo "== $name $(date)"
  $evofql ablate --study navigator --out "$out" "${seed[@]}" "$@" --quiet \
    || echo "$name stopped before its end (exit $?): what finished is exported"
  $evofql export "$out" "results/$name" ${kept_starts[@]+--starts "${kept_starts[@]}"}
}

chosen() {  # the chosen variant's ingredients in the stage $1, or nothing before its decision
  .venv/bin/python - "$runs/$1" <<'EOF'
import sys
from pathlib import Path

from evofql.analysis.navigator_ablation import ablation_validation, chosen_variant
from evofql.experiments.navigator_ablation import load_navigator_plan

out = Path(sys.argv[1])
settings = load_navigator_plan(out)
variant = chosen_variant(ablation_validation(settings, out))
print("" if variant is None else " ".join((*settings.base_ingredients, *variant.ingredients)))
EOF
}

beyond_control() {  # the ingredients of "$@" that the control has not
  for ingredient in "$@"; do
    case " $control " in *" $ingredient "*) ;; *) echo -n "$ingredient ";; esac
  done
}

ablate navigator-round-2
second=$(chosen navigator-round-2)
[ -n "$second" ] || { echo "the second round has not decided yet"; exit 1; }
echo "the second round chose: $second"

ablate navigator-round-3 --first-seed 21 --ingredients progress-closest \
  --base-ingredients $control $(beyond_control $second)
third=$(chosen navigator-round-3)
[ -n "$third" ] || { echo "the third round has not decided yet"; exit 1; }
echo "the third round chose: $third"

rest=$(beyond_control $third)
if [ -z "$rest" ]; then  # the control itself was chosen: against the first round's base
  base=() ingredients=($control)
else
  base=($control) ingredients=($rest)
fi
# The training cost is judged at these attempts' tables (docs/navigator.md): the export keeps
# them, so that it can be measured from results/ on another machine.
kept_starts=(1 51 101 151 201 251)
ablate navigator-confirmation --first-seed 100 --seeds 10 --base-ingredients "${base[@]}" \
  --ingredients "${ingredients[@]}" --variants base full
echo "== done $(date)"
