# The two commands of the README: `make demo` (a real training run with its results and
# figures) and `make test` (the whole test suite). Both set up a fresh machine first.
export MUJOCO_GL ?= egl
DEMO_OUT ?= runs/demo

.PHONY: setup demo test

setup:
	bash scripts/setup.sh

demo: setup
	.venv/bin/evofql view curve --out $(DEMO_OUT)
	.venv/bin/evofql train --scenario curve --reward r1 --evo --preset tuned --seed 0 \
		--attempts 20 --out $(DEMO_OUT)/train $(if $(wildcard $(DEMO_OUT)/train/checkpoint.json),--resume)
	.venv/bin/evofql benchmark $(DEMO_OUT)/train --policy bug2 --suite test --per-family 1 \
		--episodes 2 --out $(DEMO_OUT)/benchmark
	.venv/bin/evofql benchmark --report $(DEMO_OUT)/benchmark --markdown $(DEMO_OUT)/benchmark.md

test:
	bash scripts/setup.sh --tests
	.venv/bin/ruff check src tests
	.venv/bin/python -m pytest -n 2 -q
