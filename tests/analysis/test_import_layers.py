# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The import layers of the harness, read from the sources with ast: the sweep's core modules
(grid, store, core, local, and the package itself) never import a backend (partitions, slurm) or
the command line (cli), which import them; no module of analysis/ imports an analysis module
inside a function (the way to hide an import circle); and the module-level imports of analysis/
form no circle."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ANALYSIS = ROOT / "analysis"
SWEEP = "analysis.sweep"
CORE = [SWEEP] + [f"{SWEEP}.{m}" for m in ("grid", "store", "core", "local")]
ABOVE_CORE = [f"{SWEEP}.{m}" for m in ("partitions", "slurm", "cli")]


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(f): f for f in sorted(ANALYSIS.rglob("*.py"))}


def _absolute(module, level, here, is_package):
    """The absolute name of a (possibly relative) `from` import in module here."""
    if not level:
        return module
    base = here.split(".")
    base = base[: len(base) - level + (1 if is_package else 0)]
    return ".".join(base + ([module] if module else []))


def imports(source, here="analysis.x", is_package=False, known=MODULES):
    """(line, imported analysis module, inside a function?) for every import of source; a
    `from P import x` names the module P.x where x is one, else P. importlib.import_module and
    __import__ with a constant name count as imports."""
    tree = ast.parse(source)
    in_function = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
            in_function.update(id(n) for n in ast.walk(node) if n is not node)
    found = []
    for node in ast.walk(tree):
        names = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = _absolute(node.module, node.level, here, is_package)
            names = [
                f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names
            ]
        elif (
            isinstance(node, ast.Call)
            and node.args
            and isinstance(node.args[0], ast.Constant)
            and isinstance(node.args[0].value, str)
            and (
                (isinstance(node.func, ast.Name) and node.func.id == "__import__")
                or (isinstance(node.func, ast.Attribute) and node.func.attr == "import_module")
            )
        ):
            names = [node.args[0].value]
        for name in names:
            if name == "analysis" or name.startswith("analysis."):
                found.append((node.lineno, name, id(node) in in_function))
    return found


def backend_imports(source, here):
    """The imports of a backend or the command line in source (the module here)."""
    return [
        (line, name)
        for line, name, _ in imports(source, here, here == SWEEP)
        if any(name == m or name.startswith(m + ".") for m in ABOVE_CORE)
    ]


def function_imports(source, here="analysis.x"):
    return [(line, name) for line, name, inside in imports(source, here) if inside]


def circles(graph) -> list:
    """The groups of modules that import each other round a circle (strongly connected groups of
    more than one module, Tarjan's algorithm), each sorted."""
    index, low, stack, on_stack, groups = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                groups.append(sorted(group))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return groups


def import_graph():
    """{module: modules of analysis/ it imports at module level}."""
    graph = {}
    for name, path in MODULES.items():
        found = imports(path.read_text(), name, path.name == "__init__.py")
        graph[name] = {m for _, m, inside in found if not inside and m in MODULES and m != name}
    return graph


# ---------------------------------------------------------------------------------------------
# the checks can fail


@pytest.mark.parametrize(
    "source",
    [
        "from analysis.sweep import slurm\n",
        "from analysis.sweep import grid, partitions\n",
        "from analysis.sweep.partitions import run\n",
        "import analysis.sweep.cli\n",
        "from . import slurm\n",
        "def f():\n    from analysis.sweep.slurm import live_jobs\n",
    ],
)
def test_the_check_sees_a_backend_import(source):
    assert backend_imports(source, f"{SWEEP}.core"), source


def test_the_check_lets_the_core_import_its_floor():
    source = "from analysis import cost, engines\nfrom analysis.sweep import grid, store\n"
    assert not backend_imports(source, f"{SWEEP}.core")


@pytest.mark.parametrize(
    "source",
    [
        "def f():\n    from analysis import engines\n",
        "def f():\n    import analysis.sweep.slurm as s\n",
        "class A:\n    def m(self):\n        from analysis.sweep import core\n",
        "def f():\n    return importlib.import_module('analysis.sweep.slurm')\n",
        "g = lambda: __import__('analysis.engines')\n",
    ],
)
def test_the_check_sees_an_import_inside_a_function(source):
    assert function_imports(source), source


def test_the_check_lets_module_level_and_other_imports_pass():
    source = "from analysis import engines\n\ndef f():\n    import matplotlib\n"
    assert not function_imports(source)


def test_the_check_sees_a_circle():
    assert circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert circles({"a": {"b"}, "b": set()}) == []


# ---------------------------------------------------------------------------------------------
# the harness


def test_the_sweep_package_is_there():
    assert set(CORE + ABOVE_CORE) <= set(MODULES), sorted(MODULES)


def test_the_sweep_core_imports_no_backend():
    bad = [
        f"{MODULES[m].relative_to(ROOT)}:{line}: imports {name}"
        for m in CORE
        for line, name in backend_imports(MODULES[m].read_text(), m)
    ]
    assert not bad, "the sweep's core imports a backend or the command line:\n" + "\n".join(bad)


def test_no_analysis_module_imports_inside_a_function():
    bad = [
        f"{path.relative_to(ROOT)}:{line}: imports {name} inside a function"
        for m, path in MODULES.items()
        for line, name in function_imports(path.read_text(), m)
    ]
    assert not bad, "\n".join(bad)


def test_no_import_circle_in_analysis():
    assert circles(import_graph()) == []
