"""The package's layers import only downwards, and no two modules import each other.

Read from the source of every module of ``src/evofql`` (imports inside functions and under
``if TYPE_CHECKING:`` included): the layers are ``evofql.LAYERS``'s packages, bottom first,
and the package root (``evofql/__init__.py``: the version and the Gymnasium registration) is
importable from anywhere.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import evofql

PACKAGE = Path(evofql.__file__).parent


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module_name(path): path for path in sorted(PACKAGE.rglob("*.py"))}


def _resolve(name: str) -> str:
    while name not in MODULES and "." in name:
        name = name.rsplit(".", 1)[0]
    return name


def internal_imports() -> set[tuple[str, str, int]]:
    """(importer, imported module, line) for every import of an evofql module."""
    found = set()
    for name, path in MODULES.items():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("evofql"):
                assert node.level == 0, f"{path}:{node.lineno}: a relative import"
                for alias in node.names:
                    full = f"{node.module}.{alias.name}"
                    found.add((name, _resolve(full if full in MODULES else node.module),
                               node.lineno))
            elif isinstance(node, ast.Import):
                found |= {(name, _resolve(a.name), node.lineno) for a in node.names
                          if a.name.startswith("evofql")}
    return found


def _layer(module: str, *, importer: bool = False) -> int:
    parts = module.split(".")
    if len(parts) == 1:  # the package root: imported by all, itself above all
        return len(evofql.LAYERS) if importer else -1
    assert parts[1] in evofql.LAYERS, f"{module}: in no layer of evofql.LAYERS"
    return evofql.LAYERS.index(parts[1])


def test_every_module_is_in_a_layer():
    for module in MODULES:
        _layer(module)
    assert set(evofql.LAYERS) == {m.split(".")[1] for m in MODULES if "." in m}


def test_no_import_points_upward():
    upward = sorted(f"{a} (line {line}) imports {b}" for a, b, line in internal_imports()
                    if _layer(b) > _layer(a, importer=True))
    assert not upward, "\n".join(upward)


def test_an_upward_import_would_be_found():
    """The test above can fail: an import of the CLI from the world is upward."""
    imports = internal_imports() | {("evofql.world.robot", "evofql.cli", 1)}
    assert [a for a, b, _ in imports
            if _layer(b) > _layer(a, importer=True)] == ["evofql.world.robot"]


def _cycles(edges: set[tuple[str, str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    graph = defaultdict(set)
    for a, b in edges:
        if a != b:
            graph[a].add(b)
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted({m for edge in edges for m in edge}):
        if v not in index:
            visit(v)
    return found


def test_no_two_modules_import_each_other():
    edges = {(a, b) for a, b, _ in internal_imports() if b != "evofql"}
    assert _cycles(edges) == []
    assert _cycles({("a", "b"), ("b", "c"), ("c", "a"), ("c", "d")}) == [["a", "b", "c"]]


def test_only_the_pictures_import_matplotlib():
    """Below the visualisation layer nothing loads matplotlib, even when imported whole."""
    below = [m for m in MODULES
             if _layer(m) < evofql.LAYERS.index("visualisation") and "coppeliasim" not in m]
    code = ("import importlib, sys\n"
            f"for name in {below!r}:\n"
            "    importlib.import_module(name)\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'matplotlib'))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"
