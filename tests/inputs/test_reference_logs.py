# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Every shipped deck has a known-good log (tests/golden/logs/, made by
tests/support/reference_logs.py): a fresh run of its reference command on the launcher gives the
same thermo table, column by column and row by row, within the tolerance; the comparison fails
on a table that differs."""

import pytest

from tests.support import reference_logs

DECKS = list(reference_logs.RUNS)


def test_every_shipped_deck_has_a_reference_log():
    shipped = {
        p.relative_to(reference_logs.INPUTS).as_posix()
        for p in reference_logs.INPUTS.rglob("*")
        if p.is_file() and (p.name.startswith("in.") or p.parent.name == "stability")
    }
    assert shipped == set(DECKS)
    for deck in DECKS:
        assert (reference_logs.LOGS / reference_logs.log_name(deck)).is_file(), deck


@pytest.mark.parametrize("deck", DECKS)
def test_fresh_run_matches_the_reference_log(tmp_path, deck):
    reference = reference_logs.thermo(reference_logs.LOGS / reference_logs.log_name(deck))
    assert len(reference["Step"]) >= 2
    got = reference_logs.thermo(reference_logs.run(deck, tmp_path))
    diff = reference_logs.differences(got, reference)
    assert not diff, f"{deck}: the thermo differs from its reference log, first: {diff[:5]}"


def test_comparison_fails_on_another_table():
    table = {"Step": [0.0, 400.0], "v_flow": [0.0, 0.16083864]}
    assert not reference_logs.differences(table, table)
    moved = {"Step": [0.0, 400.0], "v_flow": [0.0, 0.16083864 * (1 + 1e-5)]}
    assert reference_logs.differences(moved, table) == [
        ("v_flow", 1, moved["v_flow"][1], 0.16083864)
    ]
    assert reference_logs.differences({"Step": [0.0]}, table)
    assert reference_logs.differences({"Step": [0.0, 400.0], "v_T": [0.0, 1.0]}, table)
