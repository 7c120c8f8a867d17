# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The test rooms share helpers through one home: a module under tests/<room>/ imports from
tests/ only its own room and tests/support/, and tests/support/ imports no test room, so that no
two rooms lean on each other's helpers."""

import ast
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parents[1]


def imported_test_modules(source, filename="<module>"):
    """(line, module) for every import of a module under tests."""
    found = []
    for node in ast.walk(ast.parse(source, filename)):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names if a.name.startswith("tests.")]
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("tests."):
            found.append((node.lineno, node.module))
    return found


def crossings(room, source, filename="<module>"):
    """The imports of a module of tests/<room>/ that reach into another room."""
    allowed = {"support"} if room == "support" else {room, "support"}
    return [
        (line, module)
        for line, module in imported_test_modules(source, filename)
        if module.split(".")[1] not in allowed
    ]


@pytest.mark.parametrize(
    "room, source",
    [
        ("plugin", "from tests.engines.pairs import place\n"),
        ("engines", "import tests.plugin.decks\n"),
        ("support", "from tests.inputs import scene\n"),
        ("inputs", "def f():\n    from tests.plugin import hosts\n"),
    ],
)
def test_the_check_sees_a_crossing(room, source):
    assert crossings(room, source), source


def test_the_check_lets_own_room_and_support_pass():
    source = "from tests.engines.crosscheck import MAKE_STATE\nfrom tests.support import hosts\n"
    assert not crossings("engines", source)


def test_no_room_reaches_into_another():
    modules = sorted(TESTS.rglob("*.py"))
    assert len(modules) > 50, f"tests/ not found at {TESTS}"
    bad = [
        f"{m.relative_to(TESTS.parent)}:{line}: {module}"
        for m in modules
        if m.parent != TESTS
        for line, module in crossings(m.relative_to(TESTS).parts[0], m.read_text(), str(m))
    ]
    assert not bad, "a test room uses another room's helpers:\n" + "\n".join(bad)
