# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The product never depends on its tests: no module under analysis/ imports a module of tests/
or names a path under tests/ (to load, open or run it). Physics both need lives in the product
(analysis/contact_physics.py) and the tests import it from there."""

import ast
from pathlib import Path

import pytest

ANALYSIS = Path(__file__).resolve().parents[2] / "analysis"


def docstrings(tree):
    """The string nodes that are docstrings (prose may mention tests/)."""
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                out.add(id(body[0].value))
    return out


def names_tests(text):
    return text == "tests" or text.startswith(("tests.", "tests/")) or "/tests/" in text


def uses_of_tests(source, filename="<module>"):
    """(line, what) for every import of a tests module and every string naming tests/."""
    tree = ast.parse(source, filename)
    skip = docstrings(tree)
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, f"import {a.name}") for a in node.names if names_tests(a.name)]
        elif isinstance(node, ast.ImportFrom) and node.module and names_tests(node.module):
            found.append((node.lineno, f"from {node.module} import ..."))
        elif (
            isinstance(node, ast.Constant)
            and isinstance(node.value, str)
            and id(node) not in skip
            and names_tests(node.value)
        ):
            found.append((node.lineno, repr(node.value)))
    return found


@pytest.mark.parametrize(
    "source",
    [
        "from tests.plugin import normal_ode\n",
        "import tests.plugin.normal_ode as ode\n",
        "path = REPO / 'tests' / 'plugin' / 'normal_ode.py'\n",
        "spec = spec_from_file_location('x', '/repo/tests/plugin/normal_ode.py')\n",
        "mod = importlib.import_module('tests.plugin.normal_ode')\n",
    ],
)
def test_the_check_sees_a_dependency(source):
    assert uses_of_tests(source), source


def test_the_check_lets_prose_and_other_names_pass():
    source = '"""Checked by tests/analysis/test_x.py."""\nlatest = "contests"\n'
    assert not uses_of_tests(source)


def test_no_module_under_analysis_uses_tests():
    modules = sorted(ANALYSIS.rglob("*.py"))
    assert len(modules) > 10, f"analysis/ not found at {ANALYSIS}"
    bad = [
        f"{m.relative_to(ANALYSIS.parent)}:{line}: {what}"
        for m in modules
        for line, what in uses_of_tests(m.read_text(), str(m))
    ]
    others = [f for f in ANALYSIS.rglob("*") if f.is_file() and f.suffix not in (".py", ".pyc")]
    bad += [
        f"{f.relative_to(ANALYSIS.parent)}: names tests/"
        for f in others
        if "tests/" in f.read_text(errors="replace")
    ]
    assert not bad, "the product depends on its tests:\n" + "\n".join(bad)
