# The two commands of the README: `make demo` (a real training run with its results and
# figures) and `make test` (the whole test suite). Both set up a fresh machine first.
export MUJOCO_GL ?= egl
DEMO_OUT ?= runs/demo

.PHONY: setup demo test

setup:
	bash scripts/setup.sh

demo: setup
	.venv/bin/evofql view curve --out $(DEMO_OUT)
	.venv/bin/python -m evofql.demo --out $(DEMO_OUT)

test: setup
	.venv/bin/ruff check src tests
	.venv/bin/python -m pytest -n 2 -q
