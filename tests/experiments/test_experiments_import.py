"""The experiments (planning, running, tables) must not pull in matplotlib."""

import subprocess
import sys

PROBE = """
import importlib, pkgutil, sys
import evofql.experiments as experiments
names = [m.name for m in pkgutil.iter_modules(experiments.__path__)]
for name in names:
    importlib.import_module(f"evofql.experiments.{name}")
assert "tables" in names and "statistics" in names, names
print(sorted(m for m in sys.modules if m.split(".")[0] == "matplotlib"))
"""


def test_no_experiments_module_imports_matplotlib():
    done = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True,
                          timeout=120, check=True)
    assert done.stdout.strip() == "[]"
